//! The foam models run from a case file (`model.kind = "foam-fe"` / `"foam-analytic"`), their
//! agreement with the closed forms, the shared output format, `sandslug compare`, and the
//! steady-state end with sand riding on a free target.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sandslug"))
}

fn good(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/fixtures/good/{name}.toml"))
}

fn run(case: &Path, out: &Path, sets: &[&str]) -> serde_json::Value {
    let mut cmd = bin();
    cmd.arg("run")
        .arg(case)
        .arg("--out")
        .arg(out)
        .arg("--no-foam");
    for s in sets {
        cmd.args(["--set", s]);
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

fn f(s: &serde_json::Value, key: &str) -> f64 {
    s[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number: {s}"))
}

#[test]
fn foam_analytic_fixed_target_gives_eq15() {
    let tmp = tempfile::tempdir().unwrap();
    let s = run(
        &good("problem_a_quick"),
        &tmp.path().join("a"),
        &["model.kind=foam-analytic"],
    );
    assert_eq!(s["model"], "foam-analytic");
    let eq15 = foam::closed::normalised_steady_pressure(0.2, f(&s, "v_bar0"), 0.9).unwrap();
    let p = f(&s, "p_bar_ss");
    assert!((p / eq15 - 1.0).abs() < 1e-9, "p̄_ss = {p}, Eq. 15 = {eq15}");
    assert!((f(&s, "p_bar_ss_eq15") / eq15 - 1.0).abs() < 1e-12);
    // I_t = p t.
    let text = std::fs::read_to_string(tmp.path().join("a/timeseries.csv")).unwrap();
    let last: Vec<f64> = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap_or(f64::NAN))
        .collect();
    let norm = 0.2 * 2700.0 * 500.0 * 500.0;
    assert!((last[4] / (eq15 * norm * last[0]) - 1.0).abs() < 1e-9);
}

#[test]
fn foam_fe_problem_a_steady_pressure_within_1_percent_of_eq15() {
    let tmp = tempfile::tempdir().unwrap();
    let s = run(
        &good("problem_a_quick"),
        &tmp.path().join("a"),
        &["model.kind=foam-fe"],
    );
    assert_eq!(s["model"], "foam-fe");
    assert_eq!(s["n_particles"].as_u64(), Some(2000));
    let (p, eq15) = (f(&s, "p_bar_ss"), f(&s, "p_bar_ss_eq15"));
    assert!((p / eq15 - 1.0).abs() < 0.01, "p̄_ss = {p}, Eq. 15 = {eq15}");
}

#[test]
fn foam_fe_free_target_stiff_foam_gives_eq22() {
    let tmp = tempfile::tempdir().unwrap();
    let s = run(
        &good("free_quick"),
        &tmp.path().join("b"),
        &[
            "model.kind=foam-fe",
            "foam.modulus_scale=1e4",
            "foam.elements=500",
        ],
    );
    let mbar = f(&s, "mass_ratio");
    assert!((mbar - 1.0).abs() < 1e-12);
    let eq22 = foam::closed::plastic_collision_impulse_ratio(mbar).unwrap();
    let it = f(&s, "It_ss_over_I0");
    assert!(
        (it / eq22 - 1.0).abs() < 0.01,
        "Ī_t^ss = {it}, Eq. 22 = {eq22}"
    );
    // The plastic-collision ODE gives Eq. 22 to round-off, and t̂_ss near Eq. 23.
    let a = run(
        &good("free_quick"),
        &tmp.path().join("c"),
        &["model.kind=foam-analytic"],
    );
    assert!((f(&a, "It_ss_over_I0") / eq22 - 1.0).abs() < 1e-9);
    let eq23 = foam::closed::plastic_collision_time(f(&a, "eps_d"), mbar).unwrap();
    let t = f(&a, "t_hat_ss");
    assert!(
        t <= eq23 * 1.001 && t > 0.9 * eq23,
        "t̂_ss = {t}, Eq. 23 = {eq23}"
    );
}

fn keys(s: &serde_json::Value) -> BTreeSet<String> {
    s.as_object().unwrap().keys().cloned().collect()
}

fn header(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("timeseries.csv"))
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string()
}

#[test]
fn foam_runs_write_the_same_keys_and_columns_as_dem() {
    let tmp = tempfile::tempdir().unwrap();
    for case in ["tiny", "free_quick"] {
        let dem_dir = tmp.path().join(format!("{case}-dem"));
        let dem = run(&good(case), &dem_dir, &[]);
        assert_eq!(dem["model"], "dem");
        for m in ["foam-fe", "foam-analytic"] {
            let dir = tmp.path().join(format!("{case}-{m}"));
            let s = run(&good(case), &dir, &[&format!("model.kind={m}")]);
            assert_eq!(s["model"], m);
            assert_eq!(keys(&s), keys(&dem), "{case} {m}");
            assert_eq!(header(&dir), header(&dem_dir), "{case} {m}");
            assert!(s["neighbor_rebuilds"].is_null() && s["particle_steps_per_second"].is_null());
            assert!(s["It_ss_over_I0"].is_f64() && s["I0"].is_f64());
            assert!((f(&s, "I0") / f(&dem, "I0") - 1.0).abs() < 0.05);
            // The resolved case records the model and the [foam] table.
            let resolved = std::fs::read_to_string(dir.join("case.toml")).unwrap();
            assert!(resolved.contains(&format!("kind = \"{m}\"")), "{resolved}");
            for k in ["rho_max", "shock_width_D", "elements", "modulus_scale"] {
                assert!(resolved.contains(k), "case.toml lacks foam.{k}");
            }
        }
        if case == "tiny" {
            let s = run(
                &good(case),
                &tmp.path().join("t"),
                &["model.kind=foam-analytic"],
            );
            assert_eq!(s["n_particles"].as_u64(), Some(0));
        }
    }
}

#[test]
fn compare_writes_its_files() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cmp");
    let o = bin()
        .arg("compare")
        .arg(good("tiny"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for m in ["dem", "foam-fe", "foam-analytic"] {
        let s: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(out.join(m).join("summary.json")).unwrap(),
        )
        .unwrap();
        assert_eq!(s["model"], m);
        assert!(stdout.contains(m));
    }
    let csv = std::fs::read_to_string(out.join("compare.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 4, "{csv}");
    assert!(lines[0].starts_with("model,p_bar_ss,"));
    assert!(lines[0].contains("It_ss_over_I0,t_hat_ss,IR_ss_over_I0,shock_width_over_D"));
    assert!(lines[0].ends_with("wall_seconds"));
    let img = image::load_from_memory(&std::fs::read(out.join("compare.png")).unwrap()).unwrap();
    assert_eq!((img.width(), img.height()), (900, 600));
    assert!(stdout.contains("Ī_t^ss"));
}

#[test]
fn compare_validates_before_writing() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cmp");
    let o = bin()
        .arg("compare")
        .arg(good("tiny"))
        .arg("--out")
        .arg(&out)
        .args(["--set", "foam.elements=1"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("foam.elements = 1"));
    assert!(!out.exists());
}

#[test]
fn steady_end_triggers_with_sand_riding_on_a_free_target() {
    // M̄ = 1: the compacted sand moves on with the target; the run must still end as steady.
    let tmp = tempfile::tempdir().unwrap();
    let s = run(&good("free_quick"), &tmp.path().join("b"), &[]);
    let end_t_bar = f(&s, "end_t_bar");
    let h = f(&s, "H_over_D");
    let t_hat_end = end_t_bar / h;
    assert!(
        t_hat_end < 2.5,
        "ran to t̂ = {t_hat_end}: steady end not detected"
    );
    assert!(t_hat_end > f(&s, "t_hat_ss"));
    let v = f(&s, "target_final_velocity_over_v0");
    assert!((v - 0.5).abs() < 0.05, "v_t/v0 = {v}");
}
