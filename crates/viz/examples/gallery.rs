//! Writes sample pictures (a p̄–t̄ figure, a ⟨v₂⟩/v₀ profile, a snapshot) and a
//! report into a folder, to look at what the crate draws.
//!
//! Run: `cargo run -p sandslug-viz --example gallery -- OUT_DIR`

use std::path::PathBuf;

use viz::plot::Marker;
use viz::{
    dump_text, line_figure, pvd_bytes, report_html, snapshot_png, vtp_target_bytes, vtu_bytes,
    Colormap, DumpBox, DumpParticles, Figure, FigureRef, LegendPosition, Report, Series, Snapshot,
    Style, SummaryRow, VtuParticles,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "gallery".into()));
    std::fs::create_dir_all(out.join("figures"))?;

    // Fig. 5b-like: p̄ vs t̄, DEM markers, foam line, steady value dashed.
    let mut fig = Figure::new("Problem A: ρ̄ = 0.2, v̄₀ = 0.304", "t̄", "p̄");
    let foam: Vec<(f64, f64)> = (0..=400)
        .map(|k| k as f64 * 10.0)
        .map(|t| (t, 1.2 + 3.0 * (-t / 60.0).exp()))
        .collect();
    let dem: Vec<(f64, f64)> = (1..=40)
        .map(|k| k as f64 * 100.0)
        .map(|t| (t, 1.2 + 0.8 * (-t / 400.0).exp() + 0.05 * (t / 37.0).sin()))
        .collect();
    fig.series.push(Series {
        style: Style::Markers {
            shape: Marker::Circle,
            size_px: 4,
        },
        ..Series::markers("DEM", dem)
    });
    fig.series.push(Series::line("foam FE", foam));
    fig.series.push(Series::dashed(
        "p̄_ss ε_D = 0.9775",
        vec![(0.0, 1.2), (4000.0, 1.2)],
    ));
    fig.y_range = Some((0.0, 4.0));
    fig.caption = Some("quick scale: W = 100 D".into());
    std::fs::write(out.join("figures/pressure.png"), line_figure(&fig)?)?;

    // Fig. 7-like: ⟨v₂⟩/v₀ vs x₂/D at three times.
    let mut fig = Figure::new("Shock profiles (e = 0.99)", "x₂/D", "⟨v₂⟩/v₀");
    for (k, t) in [500.0, 1000.0, 1500.0].iter().enumerate() {
        let front = t / 10.0;
        let pts = (0..300)
            .map(|i| (i as f64, -0.5 - 0.5 * ((i as f64 - front) / 4.0).tanh()))
            .collect();
        fig.series.push(Series::line(format!("t̄ = {t}"), pts));
        let _ = k;
    }
    fig.legend = LegendPosition::LowerRight;
    fig.y_range = Some((-1.1, 0.1));
    std::fs::write(out.join("figures/profile.png"), line_figure(&fig)?)?;

    // Fig. 6-like snapshot.
    let (n, d) = (20_000usize, 1e-3);
    let (w, h) = (100.0 * d, 400.0 * d);
    let mut s: u64 = 7;
    let mut u = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let x: Vec<f64> = (0..n).map(|_| u() * w).collect();
    let y: Vec<f64> = (0..n).map(|_| u() * h).collect();
    let v: Vec<f64> = y
        .iter()
        .map(|&y| 0.5 + 0.5 * ((y - 0.1) / (5.0 * d)).tanh())
        .collect();
    let snap = Snapshot {
        x: &x,
        y: &y,
        diameter: d,
        values: &v,
        value_range: (0.0, 1.0),
        colormap: Colormap::Jet,
        view: (0.0, w, -10.0 * d, h),
        target_y: Some(0.0),
        width_px: 300,
        title: "t̄ = 1000",
        colorbar_label: "|v₂|/v₀",
    };
    std::fs::write(out.join("figures/snapshot.png"), snapshot_png(&snap)?)?;
    let snap = Snapshot {
        colormap: Colormap::Viridis,
        ..snap
    };
    std::fs::write(
        out.join("figures/snapshot_viridis.png"),
        snapshot_png(&snap)?,
    )?;

    // ParaView and LAMMPS files of the same particles (velocities made up).
    let vx: Vec<f64> = x.iter().map(|x| (x * 1e4).sin()).collect();
    let vy: Vec<f64> = v.iter().map(|v| -500.0 * v).collect();
    let spin: Vec<f64> = y.iter().map(|y| (y * 1e3).cos() * 1e4).collect();
    let id: Vec<u64> = (1..=n as u64).collect();
    let p = VtuParticles {
        x: &x,
        y: &y,
        diameter: d,
        vx: &vx,
        vy: &vy,
        spin: &spin,
        id: &id,
    };
    std::fs::write(out.join("particles_000000.vtu"), vtu_bytes(&p)?)?;
    std::fs::write(out.join("target.vtp"), vtp_target_bytes(0.0, 0.0, w)?)?;
    std::fs::write(
        out.join("particles.pvd"),
        pvd_bytes(&[(0.0, "particles_000000.vtu")])?,
    )?;
    let dp = DumpParticles {
        ids: &id,
        x: &x,
        y: &y,
        vx: &vx,
        vy: &vy,
        radius: d / 2.0,
    };
    std::fs::write(
        out.join("particles.dump"),
        dump_text(0, &DumpBox::plane((0.0, w), (0.0, h), d), &dp)?,
    )?;

    let report = Report {
        title: "sandslug gallery".into(),
        notes: vec!["quick scale: W = 100 D (synthetic data)".into()],
        summary: vec![SummaryRow {
            symbol: "p̄_ss".into(),
            description: "steady pressure".into(),
            value: "1.2".into(),
            unit: "–".into(),
        }],
        figures: ["pressure", "profile", "snapshot"]
            .iter()
            .map(|f| FigureRef {
                file: format!("figures/{f}.png"),
                caption: f.to_string(),
            })
            .collect(),
        case_text: "[case]\nrho_bar = 0.2\n".into(),
    };
    std::fs::write(out.join("report.html"), report_html(&report))?;
    println!("wrote {}", out.display());
    Ok(())
}
