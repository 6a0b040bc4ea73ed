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
    let (km, kr, kt) = (col("model"), col("target.mass_ratio"), col("t_hat_ss"));
    let models: Vec<&str> = rows.iter().map(|r| r[km]).collect();
    assert_eq!(models.iter().filter(|m| **m == "dem").count(), 9);
    assert_eq!(models.iter().filter(|m| **m == "foam-fe").count(), 9);
    let fits = std::fs::read_to_string(out.join("runs/B_M/fits.csv")).unwrap();
    assert_eq!(fits.lines().count(), 7, "{fits}");

    // claims.md: the claims of Fig. 16 with a verdict each, by a stated tolerance.
    let md = std::fs::read_to_string(out.join("16/claims.md")).unwrap();
    assert!(md.contains("**P9**") && md.contains("also P13"), "{md}");
    assert!(md.contains("paper says"));
    let verdicts = md.matches("**holds**").count() + md.matches("**does not hold**").count();
    assert_eq!(verdicts, 3, "{md}");
    assert!(
        md.contains("W = 20 D"),
        "the caption states the sizes: {md}"
    );

    // The P9 value is recomputed here from the runs: max |t̂_ss foam FE/DEM − 1| over the
    // DEM runs, each against the foam FE run of its density and mass ratio.
    let kd = col("column.relative_density");
    let mut worst: f64 = 0.0;
    for r in rows.iter().filter(|r| r[km] == "dem") {
        let fe = rows
            .iter()
            .find(|q| q[km] == "foam-fe" && q[kr] == r[kr] && q[kd] == r[kd])
            .expect("a foam FE run beside each DEM run");
        let (t, f): (f64, f64) = (r[kt].parse().unwrap(), fe[kt].parse().unwrap());
        worst = worst.max((f / t - 1.0).abs());
    }
    let shown = format!("{:+.1}%", 100.0 * worst);
    let p9 = md
        .lines()
        .find(|l| l.starts_with("| P9 |") && l.contains("foam FE/DEM"))
        .unwrap();
    assert!(p9.contains(&shown), "expected {shown} in {p9}");
    assert!(
        p9.contains("largely"),
        "the tolerance's reason is printed: {p9}"
    );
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

    // A foam FE run that gave no t̂_ss: the check it feeds is not evaluated (not judged on the
    // other runs), and the command fails naming it.
    let points = out.join("runs/B_M/points");
    let fe_point = std::fs::read_dir(&points)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| {
            std::fs::read_to_string(p.join("summary.json")).is_ok_and(|s| s.contains("\"foam-fe\""))
        })
        .expect("a foam FE point");
    let summary = fe_point.join("summary.json");
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&summary).unwrap()).unwrap();
    json["t_hat_ss"] = serde_json::Value::Null;
    std::fs::write(&summary, json.to_string()).unwrap();
    let o = bin()
        .args(["paper", "16", "--scale", "tiny", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success(),
        "a check without its inputs must fail the command"
    );
    assert!(
        stderr.contains("could not be evaluated") && stderr.contains("P9"),
        "{stderr}"
    );
    let md = std::fs::read_to_string(out.join("16/claims.md")).unwrap();
    let p9 = md
        .lines()
        .find(|l| l.starts_with("| P9 |") && l.contains("foam FE/DEM"))
        .unwrap();
    assert!(p9.contains("**not evaluated**"), "{p9}");
}

#[test]
fn every_run_of_every_figure_validates_at_each_scale() {
    for scale in ["tiny", "quick", "quick-walls", "paper"] {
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
