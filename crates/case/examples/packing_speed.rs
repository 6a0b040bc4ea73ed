//! Time `generate_column` for 10⁶ discs at ρ̄ = 0.5 and 0.2 (W = 1000 D, walls), then the
//! LAMMPS data round trip and `validate_column` on the first packing.
//!
//! Run: `cargo run --release -p sandslug-case --example packing_speed`
//! Optional arguments: disc count and densities, e.g. `-- 200000 0.5 0.55`.

use std::time::Instant;

use case::initial::{parse_lammps_data, validate_column, write_lammps_data};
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
    let mut first = None;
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
                first.get_or_insert((pos, width));
            }
            Err(e) => println!("rho={rel_density}: error: {e}"),
        }
    }
    if let Some((pos, width)) = first {
        let d = 2e-4;
        let metres: Vec<[f64; 2]> = pos.iter().map(|p| [p[0] * d, p[1] * d]).collect();
        let t = Instant::now();
        let text = write_lammps_data(&metres, d, 2700.0, [0.0, width * d], [-2.0 * d, 1.0]);
        let t_write = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let discs = parse_lammps_data(&text, d).expect("round trip parses");
        let t_parse = t.elapsed().as_secs_f64();
        let t = Instant::now();
        validate_column(&discs, d, width * d, Lateral::Walls).expect("valid column");
        let t_validate = t.elapsed().as_secs_f64();
        let exact = discs.iter().zip(&metres).all(|(a, b)| a.pos == *b);
        println!(
            "LAMMPS data of {} discs ({:.0} MB): write {t_write:.2} s, parse {t_parse:.2} s, \
             validate {t_validate:.2} s, round trip exact: {exact}",
            discs.len(),
            text.len() as f64 / 1e6
        );
    }
}
