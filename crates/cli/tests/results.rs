//! The verdicts committed under `results/` are what the tool gives on the committed runs: each
//! folder, re-judged in a copy, runs nothing and writes the same claims and tables. A change
//! to a check, a tolerance or an estimator that alters a verdict fails here until the folder is
//! regenerated with the command in docs/paper.md.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sandslug"))
}

fn results() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../results")
}

fn copy(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        let target = to.join(e.file_name());
        if e.file_type().unwrap().is_dir() {
            copy(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), &target).unwrap();
        }
    }
}

/// Re-judge `results/<folder>` with `paper <figs> --scale <scale>` in a copy: nothing runs, and
/// every committed claims.md (`figures` of them) comes out the same.
fn rejudge(folder: &str, figs: &str, scale: &str, figures_expected: usize) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join(scale);
    copy(&results().join(folder), &dir);
    let o = bin()
        .args(["paper", figs, "--scale", scale, "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let sweeps: Vec<&str> = err
        .lines()
        .filter(|l| l.contains("finished before"))
        .collect();
    assert!(sweeps.len() >= figures_expected.min(10) / 4, "{err}");
    assert!(
        sweeps.iter().all(|l| l.contains(" 0 to run")),
        "a committed run is missing: {err}"
    );
    let mut figures = 0;
    for e in std::fs::read_dir(results().join(folder)).unwrap() {
        let fig = e.unwrap().path();
        let md = fig.join("claims.md");
        if md.exists() {
            let name = fig.file_name().unwrap();
            let now = std::fs::read_to_string(dir.join(name).join("claims.md")).unwrap();
            assert!(
                now == std::fs::read_to_string(&md).unwrap(),
                "results/{folder}/{}/claims.md is not what the tool gives now: regenerate it (docs/paper.md)",
                name.to_string_lossy()
            );
            figures += 1;
        }
    }
    assert_eq!(
        figures, figures_expected,
        "every figure's claims are committed"
    );
    let summary = |d: &Path| std::fs::read_to_string(d.join("claims.md")).unwrap();
    let table = |t: String| t[..t.find("Wall time:").unwrap_or(t.len())].to_string();
    assert!(
        table(summary(&dir)) == table(summary(&results().join(folder))),
        "results/{folder}/claims.md is not what the tool gives now"
    );
}

#[test]
fn the_committed_quick_scale_verdicts_rejudge_to_themselves() {
    rejudge("quick", "all", "quick", 16);
}

#[test]
fn the_committed_quick_walls_verdicts_rejudge_to_themselves() {
    rejudge("quick-walls", "all", "quick-walls", 16);
}

#[test]
fn the_committed_paper_scale_verdicts_rejudge_to_themselves() {
    rejudge("paper-scale", "5b,7,8a,8b,8c,13,14a,14b,15,16", "paper", 10);
}

/// Re-run the sweep `file` on a copy of the committed folder `src`: all `points` finished,
/// nothing runs, and sweep.csv comes out the same.
fn rejudge_sweep(src: &Path, file: impl Fn(&Path) -> PathBuf, points: usize) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("sweep");
    copy(src, &dir);
    let o = bin()
        .arg("sweep")
        .arg(file(&dir))
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains(&format!("{points} finished before, 0 to run")),
        "{err}"
    );
    let read = |d: &Path| std::fs::read_to_string(d.join("sweep.csv")).unwrap();
    assert_eq!(read(&dir), read(src));
}

#[test]
fn the_committed_sandwich_study_rejudges_to_itself() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/sweeps/sandwich-core-strength.toml");
    rejudge_sweep(
        &results().join("sandwich-core-strength"),
        |_| file.clone(),
        20,
    );
}

#[test]
fn the_committed_width_series_rejudges_to_itself() {
    rejudge_sweep(
        &results().join("paper-scale/width-series"),
        |d| d.join("width-series.toml"),
        8,
    );
}
