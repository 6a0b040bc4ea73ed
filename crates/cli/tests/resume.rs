//! Long runs that survive: a run killed part-way (SIGKILL) or interrupted (SIGINT) resumes from
//! its checkpoint to the same outputs; damaged or mismatched checkpoints are refused; thread
//! counts do not change results; the guards stop unstable runs with a message.

use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sandslug"))
}

/// A case that runs for a few seconds, with checkpoints every 5 t̄.
fn write_case(dir: &Path, name: &str, extra: &str) -> PathBuf {
    let p = dir.join(format!("{name}.toml"));
    let text = format!(
        "[column]\nrelative_density = 0.3\nwidth = 40\nheight = 150\nseed = 4\n{extra}\n[run]\nend_t_bar = 200\noutput_interval_t_bar = 2\ncheckpoint_every_t_bar = 5\nprofile_times_t_bar = [50, 150]\nsnapshot_times_t_bar = [40, 120, 190]\n"
    );
    std::fs::write(&p, text).unwrap();
    p
}

fn run(case: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    bin()
        .arg("run")
        .arg(case)
        .arg("--out")
        .arg(out)
        .arg("--no-foam")
        .args(extra)
        .output()
        .unwrap()
}

/// Every output file, with the wall-clock fields of summary.json and report.html left out.
fn outputs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v = vec![];
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let name = p.strip_prefix(dir).unwrap().display().to_string();
            if name == "report.html" || name.starts_with('.') {
                continue;
            }
            let mut bytes = std::fs::read(&p).unwrap();
            if name == "summary.json" {
                let mut j: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                for k in ["wall_seconds", "particle_steps_per_second"] {
                    j.as_object_mut().unwrap().remove(k);
                }
                bytes = serde_json::to_vec(&j).unwrap();
            }
            v.push((name, bytes));
        }
    }
    v.sort();
    v
}

fn kill_after_checkpoint(case: &Path, out: &Path, signal: &str) {
    let mut child = bin()
        .arg("run")
        .arg(case)
        .arg("--out")
        .arg(out)
        .arg("--no-foam")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let ckpt = out.join("checkpoint.bin");
    let start = Instant::now();
    // Wait for the second checkpoint so the kill lands part-way. Each checkpoint is a new file
    // renamed over the last one: a new inode (the old file still exists when it is made), and
    // usually a new modification time.
    let mut seen = None;
    loop {
        if let Ok(m) = std::fs::metadata(&ckpt) {
            let t = (m.ino(), m.modified().unwrap());
            match seen {
                None => seen = Some(t),
                Some(s) if s != t => break,
                _ => {}
            }
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no checkpoint appeared"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run finished before it could be killed"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    let status = Command::new("kill")
        .arg(signal)
        .arg(child.id().to_string())
        .status()
        .unwrap();
    assert!(status.success());
    let out_status = child.wait_with_output().unwrap();
    if signal == "-INT" {
        assert_eq!(out_status.status.code(), Some(130));
        let err = String::from_utf8_lossy(&out_status.stderr);
        assert!(err.contains("--resume"), "{err}");
    }
    assert!(
        !out.join("summary.json").exists(),
        "the killed run finished anyway"
    );
}

fn check_resume(extra: &str, signal: &str) {
    let tmp = tempfile::tempdir().unwrap();
    let case = write_case(tmp.path(), "c", extra);
    let full = tmp.path().join("full");
    let o = run(&case, &full, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        !full.join("checkpoint.bin").exists(),
        "a finished run leaves no checkpoint"
    );
    let part = tmp.path().join("part");
    kill_after_checkpoint(&case, &part, signal);
    let o = run(&case, &part, &["--resume"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    let step: u64 = stdout
        .split("(step ")
        .nth(1)
        .and_then(|r| r.split(')').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no resume message in {stdout}"));
    assert!(
        step > 100,
        "resumed from step {step}: the kill must land part-way"
    );
    let (a, b) = (outputs(&full), outputs(&part));
    let names = |v: &[(String, Vec<u8>)]| v.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b));
    for ((n, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{extra}: {n} differs after resume");
    }
}

#[test]
fn sigkill_then_resume_is_byte_identical_problem_a() {
    check_resume("", "-KILL");
}

#[test]
fn sigkill_then_resume_is_byte_identical_problem_b() {
    check_resume("[target]\nkind = \"free\"\nmass_ratio = 2.0\n", "-KILL");
}

#[test]
fn sigkill_then_resume_is_byte_identical_problem_c() {
    check_resume("sides = \"open\"\n", "-KILL");
}

#[test]
fn sigint_writes_a_checkpoint_that_resumes_exactly() {
    check_resume("sides = \"periodic\"\n", "-INT");
}

#[test]
fn damaged_or_mismatched_checkpoints_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let case = write_case(tmp.path(), "c", "");
    let out = tmp.path().join("o");
    kill_after_checkpoint(&case, &out, "-KILL");
    let ckpt = out.join("checkpoint.bin");
    let good = std::fs::read(&ckpt).unwrap();
    // A changed case names the key.
    let o = run(
        &case,
        &out,
        &["--resume", "--set", "particles.friction=0.5"],
    );
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("particles.friction"), "{err}");
    // A flipped byte is detected and the checkpoint not used.
    let mut bad = good.clone();
    let k = bad.len() / 3;
    bad[k] ^= 0x01;
    std::fs::write(&ckpt, &bad).unwrap();
    let o = run(&case, &out, &["--resume"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("corrupt"));
    // A truncated one too.
    std::fs::write(&ckpt, &good[..good.len() / 2]).unwrap();
    let o = run(&case, &out, &["--resume"]);
    assert_eq!(o.status.code(), Some(2));
    // No checkpoint at all.
    std::fs::remove_file(&ckpt).unwrap();
    let o = run(&case, &out, &["--resume"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("without --resume"));
}

#[test]
fn threads_1_and_4_are_byte_identical_with_thousands_of_contacts() {
    let tmp = tempfile::tempdir().unwrap();
    let case = write_case(tmp.path(), "c", "");
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    assert!(run(&case, &a, &["--threads", "1"]).status.success());
    assert!(run(&case, &b, &["--threads", "4"]).status.success());
    let s: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("summary.json")).unwrap()).unwrap();
    assert!(s["n_particles"].as_u64().unwrap() > 2000);
    let ts = std::fs::read_to_string(a.join("timeseries.csv")).unwrap();
    let max_contacts: u64 = ts
        .lines()
        .skip(1)
        .filter_map(|l| l.rsplit(',').next()?.parse().ok())
        .max()
        .unwrap();
    assert!(max_contacts > 20, "target contacts {max_contacts}");
    assert_eq!(outputs(&a), outputs(&b));
}

#[test]
fn a_time_step_ten_times_too_large_is_caught() {
    let tmp = tempfile::tempdir().unwrap();
    let case = write_case(tmp.path(), "c", "");
    let o = run(
        &case,
        &tmp.path().join("o"),
        &["--set", "run.dt_fraction=1.0"],
    );
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("exceeds the stability limit") && err.contains("lower run.dt_fraction"),
        "{err}"
    );
    // Contacts a hundred times too soft for a 500 m/s impact: the run-time overlap guard stops
    // the run at the first impact, exit code 1, with a message naming the step, the disc and
    // what to change, and the state kept in checkpoint.bin.
    let out = tmp.path().join("p");
    let o = run(&case, &out, &["--set", "particles.stiffness=7.3e4"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("step 1: disc")
            && err.contains("lower run.dt_fraction or raise particles.stiffness"),
        "{err}"
    );
    assert!(
        out.join("checkpoint.bin").exists(),
        "no checkpoint after the guard"
    );
    assert!(!out.join("summary.json").exists());
}

#[test]
fn bench_times_the_steps_after_a_checkpoint_and_leaves_it_alone() {
    let tmp = tempfile::tempdir().unwrap();
    let case = write_case(tmp.path(), "c", "");
    let part = tmp.path().join("part");
    kill_after_checkpoint(&case, &part, "-KILL");
    let ckpt = part.join("checkpoint.bin");
    let before = std::fs::read(&ckpt).unwrap();
    let o = bin()
        .args(["bench", "--threads", "1", "--steps", "30", "--from"])
        .arg(&ckpt)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout);
    for key in [
        "checkpoint ",
        "30 steps from",
        "steps        30",
        " to ",
        "stages",
    ] {
        assert!(text.contains(key), "missing {key:?} in\n{text}");
    }
    assert_eq!(
        std::fs::read(&ckpt).unwrap(),
        before,
        "the bench wrote the checkpoint"
    );
    // Its case is the checkpoint's: overrides are refused, naming the option.
    let bad = bin()
        .args(["bench", "--set", "run.skin=0.5", "--from"])
        .arg(&ckpt)
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(err.contains("--set"), "{err}");
    // A missing checkpoint is named as such, not as a case key.
    let missing = tmp.path().join("none").join("checkpoint.bin");
    let o = bin()
        .args(["bench", "--from"])
        .arg(&missing)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&*missing.display().to_string()) && err.contains("cannot read the checkpoint"),
        "{err}"
    );
}
