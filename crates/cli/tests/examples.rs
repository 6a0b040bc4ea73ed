//! Every case file in the repository's examples/ validates with `sandslug check`, and every sweep
//! in examples/sweeps/ with `sandslug sweep --dry-run` (which validates each point's case).

use std::path::{Path, PathBuf};
use std::process::Command;

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn tomls(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

fn run(args: &[&str], file: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_sandslug"))
        .args(args)
        .arg(file)
        .output()
        .unwrap()
}

#[test]
fn every_example_case_checks() {
    let cases = tomls(&examples());
    // Problems A, B and C and the LAMMPS-data import at least.
    for want in ["problem-a", "problem-b", "problem-c", "lammps-import"] {
        assert!(
            cases
                .iter()
                .any(|p| p.file_stem().is_some_and(|s| s == want)),
            "examples/{want}.toml is missing"
        );
    }
    for p in &cases {
        let o = run(&["check"], p);
        assert!(
            o.status.success(),
            "{}: {}",
            p.display(),
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(String::from_utf8_lossy(&o.stdout).contains("discs"));
    }
}

#[test]
fn every_example_sweep_validates() {
    let sweeps = tomls(&examples().join("sweeps"));
    assert!(!sweeps.is_empty(), "no sweep in examples/sweeps");
    for p in &sweeps {
        let o = run(&["sweep", "--dry-run"], p);
        assert!(
            o.status.success(),
            "{}: {}",
            p.display(),
            String::from_utf8_lossy(&o.stderr)
        );
    }
}
