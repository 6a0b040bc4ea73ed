//! End-to-end tests of the `sandslug` binary: bad inputs, determinism, problem A at quick scale.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sandslug"))
}

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

#[test]
fn every_bad_fixture_fails_with_its_message_and_leaves_no_output() {
    let dir = fixtures().join("bad");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        n += 1;
        let expected = std::fs::read_to_string(path.with_extension("expected")).unwrap();
        let expected = expected.trim();
        let tmp = tempfile::tempdir().unwrap();
        let out = tmp.path().join("out");
        let o = bin()
            .arg("run")
            .arg(&path)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{}: exit code {:?}, stderr {stderr}",
            path.display(),
            o.status.code()
        );
        assert!(
            stderr.contains(expected),
            "{}: expected {expected:?} in {stderr:?}",
            path.display()
        );
        assert!(
            !out.exists(),
            "{}: an output folder was left behind",
            path.display()
        );
        // `check` reports the same.
        let c = bin().arg("check").arg(&path).output().unwrap();
        assert_eq!(c.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&c.stderr).contains(expected));
    }
    assert!(n >= 15, "only {n} bad fixtures");
}

#[test]
fn bad_set_override_is_refused() {
    let case = fixtures().join("good/tiny.toml");
    let o = bin()
        .arg("check")
        .arg(&case)
        .args(["--set", "column.relative_density=0.9"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("column.relative_density = 0.9"));
    let o = bin()
        .arg("check")
        .arg(&case)
        .args(["--set", "column.no_such_key=1"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no_such_key"));
}

#[test]
fn good_fixtures_check() {
    for name in ["tiny", "problem_a_quick", "from_csv", "from_lammps"] {
        let o = bin()
            .arg("check")
            .arg(fixtures().join(format!("good/{name}.toml")))
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{name}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let s = String::from_utf8_lossy(&o.stdout);
        for key in [
            "m_p",
            "γ_n disc–disc",
            "t_c",
            "Δt",
            "v̄0",
            "discs",
            "steps",
            "memory",
        ] {
            assert!(s.contains(key), "{name}: check output lacks {key}: {s}");
        }
    }
}

fn run_case(case: &Path, out: &Path, threads: usize, sets: &[&str]) -> serde_json::Value {
    let mut cmd = bin();
    cmd.arg("run")
        .arg(case)
        .arg("--out")
        .arg(out)
        .arg("--threads")
        .arg(threads.to_string());
    for s in sets {
        cmd.args(["--set", s]);
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn threads_1_and_2_write_identical_outputs() {
    let tmp = tempfile::tempdir().unwrap();
    let case = fixtures().join("good/tiny.toml");
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    let sa = run_case(&case, &a, 1, &[]);
    run_case(&case, &b, 2, &[]);
    assert!(sa["n_particles"].as_u64().unwrap() > 1000);
    for f in ["timeseries.csv", "profiles.csv", "case.toml"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f} differs"
        );
    }
    // The resolved case records every default, and re-running it gives the same result.
    let resolved = std::fs::read_to_string(a.join("case.toml")).unwrap();
    for key in [
        "stiffness_ratio",
        "dt_fraction",
        "steady_window_t_bar",
        "velocity",
        "normalised_velocity",
        "skin",
    ] {
        assert!(resolved.contains(key), "case.toml lacks {key}");
    }
    let c = tmp.path().join("c");
    run_case(&a.join("case.toml"), &c, 2, &[]);
    assert_eq!(
        std::fs::read(a.join("timeseries.csv")).unwrap(),
        std::fs::read(c.join("timeseries.csv")).unwrap()
    );
}

#[test]
fn timeseries_integrates_to_the_momentum_record() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r");
    run_case(&fixtures().join("good/tiny.toml"), &out, 2, &[]);
    let text = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "t",
        "t_bar",
        "p",
        "p_bar",
        "It",
        "It_over_I0",
        "ke",
        "ke_rot",
        "t_hat",
        "target_velocity",
    ] {
        assert!(header.contains(&col), "missing column {col}");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    // Σ p Δt = I_t at every row (the pressure is the interval average of the impulse).
    let mut acc = 0.0;
    for k in 1..rows.len() {
        acc += rows[k][2] * (rows[k][0] - rows[k - 1][0]);
        assert!(
            (acc - rows[k][4]).abs() <= 1e-9 * rows[k][4].abs().max(1e-12),
            "row {k}"
        );
    }
    // With frictional side walls off? No: default walls have μ = 0.7; sand + target + walls
    // momentum is checked in the engine tests. Here the sand momentum must fall monotonically
    // in magnitude from I_0 only via the target and the walls.
    assert!(rows.last().unwrap()[4] > 0.0);
}

#[test]
fn input_files_are_read_relative_to_the_case() {
    let tmp = tempfile::tempdir().unwrap();
    for (name, n) in [("from_csv", 3), ("from_lammps", 2)] {
        let out = tmp.path().join(name);
        let s = run_case(&fixtures().join(format!("good/{name}.toml")), &out, 1, &[]);
        assert_eq!(s["n_particles"].as_u64(), Some(n));
    }
}

#[test]
fn problem_a_quick_scale_matches_eq15_within_8_percent() {
    let tmp = tempfile::tempdir().unwrap();
    let s = run_case(
        &fixtures().join("good/problem_a_quick.toml"),
        &tmp.path().join("a"),
        2,
        &[],
    );
    let p = s["p_bar_ss"].as_f64().unwrap();
    let eq15 = s["p_bar_ss_eq15"].as_f64().unwrap();
    assert!((eq15 - 1.257).abs() < 1e-3, "Eq. 15 gives {eq15}");
    assert!((p / eq15 - 1.0).abs() < 0.08, "p̄_ss = {p}, Eq. 15 = {eq15}");
}

#[test]
fn bench_runs_a_small_case_and_refuses_a_bad_override() {
    let out = bin()
        .args([
            "bench",
            "--case",
            "dense",
            "--steps",
            "50",
            "--threads",
            "1",
        ])
        .args(["--set", "column.height=20", "--set", "column.width=20"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    for key in [
        "discs",
        "steps        50",
        "ns/p-step",
        "rebuilds",
        "stages",
        "integrate",
    ] {
        assert!(text.contains(key), "missing {key:?} in\n{text}");
    }
    let bad = bin()
        .args(["bench", "--steps", "5", "--set", "run.skin=5"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("run.skin"), "{err}");
}
