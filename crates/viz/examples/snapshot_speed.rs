//! Times `snapshot_png` for 500 000 discs (a ρ̄ = 0.2 column, W = 500 D).
//!
//! Run: `cargo run --release -p sandslug-viz --example snapshot_speed [N] [WIDTH_PX]`

use std::time::Instant;

use viz::{render_snapshot, Colormap, Snapshot};

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(500_000);
    let width_px: u32 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1000);

    // Column of width W = 500 D at relative density 0.2: height from area.
    let d = 1e-3; // m
    let w = 500.0 * d;
    let area = n as f64 * std::f64::consts::PI * d * d / 4.0 / 0.2;
    let h = area / w;
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut uniform = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let x: Vec<f64> = (0..n).map(|_| uniform() * w).collect();
    let y: Vec<f64> = (0..n).map(|_| uniform() * h).collect();
    // |v2|/v0: 0 in a densified zone near the target, 1 above a shock at h/3
    let values: Vec<f64> = y
        .iter()
        .map(|&y| ((y - h / 3.0) / (20.0 * d)).tanh() * 0.5 + 0.5)
        .collect();

    let snap = Snapshot {
        x: &x,
        y: &y,
        diameter: d,
        values: &values,
        value_range: (0.0, 1.0),
        colormap: Colormap::Jet,
        view: (0.0, w, -5.0 * d, h),
        target_y: Some(0.0),
        width_px,
        title: "snapshot_speed",
        colorbar_label: "|v₂|/v₀",
    };
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..5 {
        let t0 = Instant::now();
        let out = render_snapshot(&snap).expect("render");
        times.push(t0.elapsed().as_secs_f64());
        last = Some(out);
    }
    times.sort_by(f64::total_cmp);
    let out = last.unwrap();
    println!(
        "{n} discs, column {:.0} D × {:.0} D, image {}×{} px (panel {}×{}), PNG {} KiB",
        w / d,
        h / d,
        out.layout.image_px.0,
        out.layout.image_px.1,
        out.layout.panel_px.2,
        out.layout.panel_px.3,
        out.png.len() / 1024
    );
    println!(
        "render + encode: min {:.3} s, median {:.3} s (5 runs)",
        times[0], times[2]
    );
}
