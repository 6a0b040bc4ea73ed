//! Time `generate_column` for 10⁶ discs at ρ̄ = 0.5 and 0.2 (W = 1000 D, walls).
//!
//! Run: `cargo run --release -p sandslug-case --example packing_speed`
//! Optional arguments: disc count and densities, e.g. `-- 200000 0.5 0.55`.

use std::time::Instant;

use case::packing::{generate_column_with_stats, Lateral, PackingSpec};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let count: f64 = args.first().and_then(|a| a.parse().ok()).unwrap_or(1e6);
    let densities: Vec<f64> = if args.len() > 1 {
        args[1..].iter().filter_map(|a| a.parse().ok()).collect()
    } else {
        vec![0.5, 0.2]
    };
    let width = 1000.0;
    for rel_density in densities {
        let height = count * std::f64::consts::FRAC_PI_4 / (rel_density * width);
        let spec = PackingSpec {
            width,
            height,
            rel_density,
            seed: 1,
            lateral: Lateral::Walls,
        };
        let start = Instant::now();
        match generate_column_with_stats(&spec) {
            Ok((pos, s)) => {
                let secs = start.elapsed().as_secs_f64();
                println!(
                    "rho={rel_density} W={width} H={height:.1}: {} discs in {secs:.2} s \
                     ({:?}, {} rounds, {:.1} moves/disc); lattice {}x{} spacing {:.4} D; \
                     rms displacement {:.2} D; lattice order {:.3} -> {:.2e} (limit {:.2e})",
                    pos.len(),
                    s.relaxation,
                    s.rounds,
                    s.moves as f64 / s.count as f64,
                    s.lattice_nx,
                    s.lattice_ny,
                    s.lattice_spacing,
                    s.rms_displacement,
                    s.order_initial,
                    s.order_final,
                    s.order_limit
                );
            }
            Err(e) => println!("rho={rel_density}: error: {e}"),
        }
    }
}
