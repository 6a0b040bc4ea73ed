//! `sandslug paper 16` end to end at the test scale: DEM and foam FE runs of problem B, the
//! figure, claims.md with its verdicts, and measured values that come from the runs.

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sandslug"))
}

#[test]
fn fig16_at_tiny_scale_runs_draws_and_judges_its_claims() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("paper");
    let t0 = std::time::Instant::now();
    let o = bin()
        .args(["paper", "16", "--scale", "tiny", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}\n{stdout}");
    eprintln!("paper 16 --scale tiny: {:.1} s", t0.elapsed().as_secs_f64());

    // The figure.
    let png = std::fs::read(out.join("16/fig16.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    let img = image::load_from_memory(&png).unwrap();
    assert!(img.width() >= 900);

    // The runs: 3 densities × 3 mass ratios × (DEM, foam FE), with the fits of Eq. 20.
    let csv = std::fs::read_to_string(out.join("runs/B_M/sweep.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 18);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (km, kr, kt, ke) = (
        col("model"),
        col("target.mass_ratio"),
        col("t_hat_ss"),
        col("eps_d"),
    );
    let models: Vec<&str> = rows.iter().map(|r| r[km]).collect();
    assert_eq!(models.iter().filter(|m| **m == "dem").count(), 9);
    assert_eq!(models.iter().filter(|m| **m == "foam-fe").count(), 9);
    let fits = std::fs::read_to_string(out.join("runs/B_M/fits.csv")).unwrap();
    assert_eq!(fits.lines().count(), 7, "{fits}");

    // claims.md: the claims of Fig. 16 with a verdict each, by a stated tolerance.
    let md = std::fs::read_to_string(out.join("16/claims.md")).unwrap();
    assert!(md.contains("**P9**") && md.contains("**P13**"), "{md}");
    assert!(md.contains("paper says"));
    let verdicts = md.matches("**holds**").count() + md.matches("**does not hold**").count();
    assert_eq!(verdicts, 3, "{md}");
    assert!(
        md.contains("W = 20 D"),
        "the caption states the sizes: {md}"
    );

    // The P9 value is recomputed here from the runs: max |t̂_ss/Eq. 23 − 1| over the DEM runs.
    let mut worst: f64 = 0.0;
    for r in rows.iter().filter(|r| r[km] == "dem") {
        let m: f64 = r[kr].parse().unwrap();
        let eps: f64 = r[ke].parse().unwrap();
        let t: f64 = r[kt].parse().unwrap();
        let eq23 = if m.is_infinite() {
            eps
        } else {
            eps * (1.0 + 0.5 / m)
        };
        worst = worst.max((t / eq23 - 1.0).abs());
    }
    let shown = format!("{:+.1}%", 100.0 * worst);
    let p9 = md
        .lines()
        .find(|l| l.starts_with("| P9 |") && l.contains("Eq. 23"))
        .unwrap();
    assert!(p9.contains(&shown), "expected {shown} in {p9}");
    // The printed table names every check.
    assert!(stdout.contains("| P9 | 16 |"), "{stdout}");

    // Running the figure again reuses every run.
    let o = bin()
        .args(["paper", "16", "--scale", "tiny", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("18 finished before, 0 to run"), "{stderr}");
}

#[test]
fn every_run_of_every_figure_validates_at_each_scale() {
    for scale in ["tiny", "quick", "paper"] {
        let o = bin()
            .args(["paper", "all", "--dry-run", "--scale", scale])
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success(),
            "{scale}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        for fig in ["5b", "7", "9a", "13", "14a", "16", "17a", "19b"] {
            assert!(stdout.contains(&format!("| {fig} |")), "{scale}: {stdout}");
        }
        assert!(stdout.contains("in all:"), "{stdout}");
    }
}

#[test]
fn unknown_figures_and_scales_are_input_errors() {
    let o = bin().args(["paper", "12"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("14a"));
    let o = bin()
        .args(["paper", "16", "--scale", "huge"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
}
