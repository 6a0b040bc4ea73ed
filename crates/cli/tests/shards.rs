//! `sweep --shard`: shards that run concurrently into one folder, one killed and rerun, and a
//! launch under `mpirun`, each merged by a plain rerun into the tables one plain run writes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sandslug"))
}

/// Problem B at test scale over 2 densities × 4 mass ratios (8 points of a fraction of a
/// second each), with the mass-ratio axis, so that fits.csv is written too.
const SWEEP: &str = r#"
[case.column]
normalised_velocity = 0.304
width = 20
height = 30

[case.side_walls]
friction = 0.0

[case.run]
end = "steady"
end_t_hat = 2.5
output_interval_t_bar = 2.0

[axes]
"column.relative_density" = [0.2, 0.3]
"target.mass_ratio" = [1, 2, 4, inf]
"#;

fn sweep_file(dir: &Path) -> PathBuf {
    let p = dir.join("shards.toml");
    std::fs::write(&p, SWEEP).unwrap();
    p
}

fn sweep(file: &Path, out: &Path, extra: &[&str]) -> Command {
    let mut c = bin();
    c.arg("sweep")
        .arg(file)
        .arg("--out")
        .arg(out)
        .args(["--threads", "1"])
        .args(extra);
    c
}

fn ok(o: &Output) -> String {
    let (out, err) = (
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
    );
    assert!(o.status.success(), "{err}\n{out}");
    format!("{out}{err}")
}

/// sweep.csv and fits.csv of a folder.
fn tables(dir: &Path) -> (String, String) {
    let read = |n: &str| std::fs::read_to_string(dir.join(n)).unwrap();
    (read("sweep.csv"), read("fits.csv"))
}

/// The tables of one plain run of the sweep.
fn plain(tmp: &Path, file: &Path) -> (String, String) {
    let dir = tmp.join("plain");
    ok(&sweep(file, &dir, &[]).output().unwrap());
    tables(&dir)
}

/// Merge a folder the shards filled: the plain command runs nothing and writes the tables.
fn merge(file: &Path, dir: &Path) -> (String, String) {
    let log = ok(&sweep(file, dir, &[]).output().unwrap());
    assert!(log.contains("8 finished before, 0 to run"), "{log}");
    tables(dir)
}

#[test]
fn two_concurrent_shards_then_a_merge_give_the_plain_runs_tables() {
    let tmp = tempfile::tempdir().unwrap();
    let file = sweep_file(tmp.path());
    let dir = tmp.path().join("sharded");
    let shards: Vec<_> = ["0/2", "1/2"]
        .iter()
        .map(|s| {
            sweep(&file, &dir, &["--shard", s])
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    let mut ran = 0;
    for s in shards {
        let log = ok(&s.wait_with_output().unwrap());
        assert!(
            log.contains("merge with the same command without --shard"),
            "{log}"
        );
        let n: usize = log
            .split("ran ")
            .nth(1)
            .and_then(|t| t.split(' ').next())
            .and_then(|t| t.parse().ok())
            .unwrap();
        ran += n;
    }
    assert_eq!(ran, 8, "every point ran in exactly one shard");
    // The shards wrote their points only.
    assert!(!dir.join("sweep.csv").exists() && !dir.join("fits.csv").exists());
    assert_eq!(merge(&file, &dir), plain(tmp.path(), &file));
}

#[test]
fn a_killed_shard_rerun_resumes_and_the_merge_is_unchanged() {
    let tmp = tempfile::tempdir().unwrap();
    let file = sweep_file(tmp.path());
    let dir = tmp.path().join("sharded");
    let points = dir.join("points");
    // Taller columns (a few tenths of a second per point), so that the kill lands mid-way.
    let tall = ["--set", "column.height=400"];
    let with = |extra: &[&'static str]| [&tall[..], extra].concat();
    // Shard 0 of 2, killed (SIGKILL) once its first point is in place.
    let mut s = sweep(&file, &dir, &with(&["--shard", "0/2"]))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let finished = || {
        std::fs::read_dir(&points).map_or(0, |d| {
            d.filter(|e| {
                e.as_ref().is_ok_and(|e| {
                    !e.file_name().to_string_lossy().starts_with('.')
                        && e.path().join("summary.json").exists()
                })
            })
            .count()
        })
    };
    let t0 = std::time::Instant::now();
    while finished() == 0 && s.try_wait().unwrap().is_none() {
        assert!(
            t0.elapsed().as_secs() < 120,
            "no point finished in 2 minutes"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let _ = s.kill();
    let _ = s.wait();
    let before = finished();
    eprintln!("shard 0/2 killed with {before} points finished");
    // Rerun with the same I/N: it takes up its own remaining points only.
    let log = ok(&sweep(&file, &dir, &with(&["--shard", "0/2"]))
        .output()
        .unwrap());
    assert!(log.contains("(shard 0/2: its share)"), "{log}");
    assert!(log.contains(&format!("{before} finished before")), "{log}");
    ok(&sweep(&file, &dir, &with(&["--shard", "1/2"]))
        .output()
        .unwrap());
    let merged = ok(&sweep(&file, &dir, &tall).output().unwrap());
    assert!(merged.contains("8 finished before, 0 to run"), "{merged}");
    let whole = tmp.path().join("plain");
    ok(&sweep(&file, &whole, &tall).output().unwrap());
    assert_eq!(tables(&dir), tables(&whole));
}

#[test]
fn shards_under_mpirun_then_a_merge_give_the_plain_runs_tables() {
    let Ok(v) = Command::new("mpirun").arg("--version").output() else {
        eprintln!("skipped: shards_under_mpirun (mpirun is not installed)");
        return;
    };
    assert!(v.status.success());
    let tmp = tempfile::tempdir().unwrap();
    let file = sweep_file(tmp.path());
    let dir = tmp.path().join("sharded");
    let o = Command::new("mpirun")
        .args(["-np", "2", "--oversubscribe"])
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .arg(env!("CARGO_BIN_EXE_sandslug"))
        .arg("sweep")
        .arg(&file)
        .arg("--out")
        .arg(&dir)
        .args(["--threads", "1", "--shard", "auto"])
        .output()
        .unwrap();
    let log = ok(&o);
    assert!(
        log.contains("shard 0/2 done") && log.contains("shard 1/2 done"),
        "{log}"
    );
    assert_eq!(merge(&file, &dir), plain(tmp.path(), &file));
}

#[test]
fn bad_shards_are_input_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let file = sweep_file(tmp.path());
    for (arg, says) in [
        ("2/2", "must be below N = 2"),
        ("auto", "no scheduler in sight"),
    ] {
        let o = sweep(&file, &tmp.path().join("x"), &["--shard", arg])
            .env_remove("SLURM_ARRAY_TASK_ID")
            .env_remove("SLURM_PROCID")
            .env_remove("OMPI_COMM_WORLD_RANK")
            .env_remove("PMI_RANK")
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{arg}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(says) && err.contains("--shard"),
            "{arg}: {err}"
        );
    }
}

#[test]
fn paper_shards_then_a_merge_draw_the_plain_runs_figure() {
    let tmp = tempfile::tempdir().unwrap();
    let paper = |out: &Path, extra: &[&str]| {
        let mut c = bin();
        c.args(["paper", "16", "--scale", "tiny", "--threads", "1", "--out"])
            .arg(out)
            .args(extra);
        c
    };
    let dir = tmp.path().join("sharded");
    let shards: Vec<_> = ["0/2", "1/2"]
        .iter()
        .map(|s| {
            paper(&dir, &["--shard", s])
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for s in shards {
        let log = ok(&s.wait_with_output().unwrap());
        assert!(
            log.contains("merge with the same command without --shard"),
            "{log}"
        );
    }
    assert!(!dir.join("16/claims.md").exists(), "a shard draws nothing");
    let merged = ok(&paper(&dir, &[]).output().unwrap());
    assert!(merged.contains("18 finished before, 0 to run"), "{merged}");
    let whole = tmp.path().join("plain");
    ok(&paper(&whole, &[]).output().unwrap());
    for f in ["runs/B_M/sweep.csv", "runs/B_M/fits.csv", "16/claims.md"] {
        let read = |d: &Path| std::fs::read_to_string(d.join(f)).unwrap();
        assert_eq!(read(&dir), read(&whole), "{f}");
    }
}
