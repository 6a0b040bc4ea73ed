//! `sandslug sweep`: grid and zip expansion, key validation before any run, resume, and
//! independence of `--jobs`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sandslug"))
}

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/sweeps")
}

/// A tiny problem-B base (W = 20 D, H = 30 D, ~150 discs, a fraction of a second per point).
const BASE: &str = r#"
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
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn sweep(file: &Path, out: &Path, extra: &[&str]) -> Output {
    bin()
        .arg("sweep")
        .arg(file)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// (ran, reused) from the final line.
fn counts(o: &Output) -> (usize, usize) {
    let (out, err) = text(o);
    assert!(o.status.success(), "sweep failed: {err}\n{out}");
    let line = out
        .lines()
        .find(|l| l.starts_with("sweep done:"))
        .unwrap_or_else(|| panic!("no summary line in {out}"));
    let num = |key: &str| -> usize {
        let i = line.find(key).unwrap() + key.len();
        line[i..]
            .trim_start()
            .split(|c: char| !c.is_ascii_digit())
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    (num("ran"), num("reused"))
}

/// Point lines of a dry run: the plan CSV after the first line.
fn plan(o: &Output) -> Vec<String> {
    let (out, err) = text(o);
    assert!(o.status.success(), "dry run failed: {err}");
    out.lines()
        .skip(2)
        .take_while(|l| !l.starts_with("about"))
        .map(str::to_string)
        .collect()
}

#[test]
fn grid_expands_row_major_with_the_last_axis_fastest() {
    let o = bin()
        .arg("sweep")
        .arg(fixtures().join("small_b.toml"))
        .arg("--dry-run")
        .output()
        .unwrap();
    let rows = plan(&o);
    let cells: Vec<String> = rows
        .iter()
        .map(|r| r.split(',').skip(2).collect::<Vec<_>>().join(" "))
        .collect();
    assert_eq!(
        cells,
        ["0.2 1", "0.2 4", "0.2 inf", "0.3 1", "0.3 4", "0.3 inf"]
    );
    assert!(rows[2].contains("002-relative_density=0.2_mass_ratio=inf"));
}

#[test]
fn zip_pairs_the_lists_and_refuses_unequal_lengths() {
    let tmp = tempfile::tempdir().unwrap();
    let f = write(
        tmp.path(),
        "zip.toml",
        &format!(
            "mode = \"zip\"\n{BASE}\n[axes]\n\"column.width\" = [20, 30, 40]\n\"column.height\" = [40, 30, 20]\n"
        ),
    );
    let o = bin()
        .arg("sweep")
        .arg(&f)
        .arg("--dry-run")
        .output()
        .unwrap();
    let cells: Vec<String> = plan(&o)
        .iter()
        .map(|r| r.split(',').skip(2).collect::<Vec<_>>().join(" "))
        .collect();
    assert_eq!(cells, ["20 40", "30 30", "40 20"]);

    let f = write(
        tmp.path(),
        "bad_zip.toml",
        &format!("mode = \"zip\"\n{BASE}\n[axes]\n\"column.width\" = [20, 30]\n\"column.height\" = [40, 30, 20]\n"),
    );
    let out = tmp.path().join("out_bad_zip");
    let o = sweep(&f, &out, &[]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("equal length"), "{err}");
    assert!(!out.exists());
}

#[test]
fn an_unknown_or_invalid_axis_is_an_error_before_any_run() {
    let tmp = tempfile::tempdir().unwrap();
    // The misspelled key is only reached at the second value of the first axis: the whole
    // sweep is still validated before anything runs.
    for (name, axes, needle) in [
        (
            "unknown",
            "\"column.relative_densty\" = [0.2]\n\"target.mass_ratio\" = [1, 2]\n",
            "relative_densty",
        ),
        ("unknown_table", "\"colum.width\" = [20]\n", "colum"),
        (
            "out_of_range",
            "\"column.relative_density\" = [0.2, 0.7]\n\"target.mass_ratio\" = [1]\n",
            "sweep point 1",
        ),
        (
            "wrong_type",
            "\"column.width\" = [20, \"wide\"]\n",
            "sweep point 1",
        ),
        ("not_a_list", "\"column.width\" = 20\n", "must be a list"),
        ("bad_key", "\"width\" = [20]\n", "table.key"),
    ] {
        let f = write(
            tmp.path(),
            &format!("{name}.toml"),
            &format!("{BASE}\n[axes]\n{axes}"),
        );
        let out = tmp.path().join(format!("out_{name}"));
        let o = sweep(&f, &out, &[]);
        let (stdout, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}{stdout}");
        assert!(
            err.contains(needle),
            "{name}: expected {needle:?} in {err:?}"
        );
        assert!(!out.exists(), "{name}: an output folder was made");
        // A dry run says the same.
        let d = bin()
            .arg("sweep")
            .arg(&f)
            .arg("--dry-run")
            .output()
            .unwrap();
        assert_eq!(d.status.code(), Some(2), "{name}");
    }
    // An unknown key of the sweep file itself.
    let f = write(tmp.path(), "top.toml", &format!("axis = 1\n{BASE}"));
    let o = sweep(&f, &tmp.path().join("out_top"), &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("unknown key `axis`"));
}

fn resume_file(dir: &Path) -> PathBuf {
    write(
        dir,
        "resume.toml",
        &format!(
            "{BASE}\n[axes]\n\"column.relative_density\" = [0.2, 0.3]\n\"target.mass_ratio\" = [1, 4, inf]\n"
        ),
    )
}

#[test]
fn a_resumed_sweep_runs_only_the_missing_points_and_writes_the_same_table() {
    let tmp = tempfile::tempdir().unwrap();
    let f = resume_file(tmp.path());
    // Uninterrupted, two jobs of one thread.
    let full = tmp.path().join("full");
    assert_eq!(
        counts(&sweep(&f, &full, &["--jobs", "2", "--threads", "2"])),
        (6, 0)
    );
    let reference = std::fs::read_to_string(full.join("sweep.csv")).unwrap();
    assert_eq!(reference.lines().count(), 7);
    assert!(full.join("fits.csv").exists());
    assert!(full
        .join("figures/It_ss_over_I0_vs_mass_ratio.png")
        .exists());

    // Interrupted after 2 points (--limit), one job of one thread; the table then holds only
    // the finished points.
    let part = tmp.path().join("part");
    assert_eq!(
        counts(&sweep(&f, &part, &["--limit", "2", "--threads", "1"])),
        (2, 0)
    );
    let partial = std::fs::read_to_string(part.join("sweep.csv")).unwrap();
    assert_eq!(partial.lines().count(), 3);
    // Resumed: only the 4 missing points run, and the table is byte-identical.
    assert_eq!(counts(&sweep(&f, &part, &["--threads", "1"])), (4, 2));
    assert_eq!(
        std::fs::read_to_string(part.join("sweep.csv")).unwrap(),
        reference
    );

    // A point whose summary is gone, and a leftover partial folder of a killed run: only that
    // point runs again.
    let points = part.join("points");
    let victim = std::fs::read_dir(&points)
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.file_name().unwrap().to_string_lossy().starts_with("003-"))
        .unwrap();
    std::fs::remove_file(victim.join("summary.json")).unwrap();
    std::fs::create_dir_all(points.join(".partial-003-relative_density=0.3_mass_ratio=1")).unwrap();
    assert_eq!(counts(&sweep(&f, &part, &[])), (1, 5));
    assert_eq!(
        std::fs::read_to_string(part.join("sweep.csv")).unwrap(),
        reference
    );
    assert!(!points
        .join(".partial-003-relative_density=0.3_mass_ratio=1")
        .exists());

    // Nothing left to do.
    assert_eq!(counts(&sweep(&f, &part, &[])), (0, 6));

    // A point whose case.toml differs from the point's case (the base changed) is redone.
    let o = sweep(&f, &part, &["--set", "run.end_t_hat=2.4"]);
    assert_eq!(counts(&o), (6, 0));
}

#[test]
fn the_table_has_the_axes_then_every_summary_scalar_and_no_clock() {
    let tmp = tempfile::tempdir().unwrap();
    let f = write(
        tmp.path(),
        "one.toml",
        &format!("{BASE}\n[axes]\n\"target.mass_ratio\" = [2]\n\"model.kind\" = [\"dem\", \"foam-analytic\"]\n"),
    );
    let out = tmp.path().join("o");
    assert_eq!(counts(&sweep(&f, &out, &[])), (2, 0));
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(
        &header[..4],
        ["index", "point", "target.mass_ratio", "model.kind"]
    );
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("points/000-mass_ratio=2_kind=dem/summary.json"))
            .unwrap(),
    )
    .unwrap();
    for (k, _) in summary.as_object().unwrap() {
        let timing = k == "wall_seconds" || k == "particle_steps_per_second";
        assert_eq!(header.contains(&k.as_str()), !timing, "{k}");
    }
    let timings = std::fs::read_to_string(out.join("timings.csv")).unwrap();
    assert!(timings.starts_with("index,point,ran_now,wall_seconds"));
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert!(rows[0].contains(",dem,dem,") && rows[1].contains(",foam-analytic,foam-analytic,"));
}

#[test]
fn a_damaged_checkpoint_of_an_interrupted_point_is_redone_afresh() {
    let tmp = tempfile::tempdir().unwrap();
    let f = resume_file(tmp.path());
    let out = tmp.path().join("o");
    assert_eq!(counts(&sweep(&f, &out, &["--limit", "1"])), (1, 0));
    let partial = out.join("points/.partial-001-relative_density=0.2_mass_ratio=4");
    std::fs::create_dir_all(&partial).unwrap();
    std::fs::write(partial.join("checkpoint.bin"), b"not a checkpoint").unwrap();
    assert_eq!(counts(&sweep(&f, &out, &[])), (5, 1));
    assert!(!partial.exists());
    let full = tmp.path().join("full");
    assert_eq!(counts(&sweep(&f, &full, &[])), (6, 0));
    assert_eq!(
        std::fs::read_to_string(out.join("sweep.csv")).unwrap(),
        std::fs::read_to_string(full.join("sweep.csv")).unwrap()
    );
}

/// A short point (333 steps), then a longer one (about 3000 discs for 2500 steps).
const TWO_POINTS: &str = "mode = \"zip\"\n[case.column]\nnormalised_velocity = 0.304\nwidth = 30\n[case.side_walls]\nfriction = 0.0\n[case.run]\noutput_interval_t_bar = 5\ncheckpoint_every_t_bar = 1\n[axes]\n\"column.height\" = [30, 400]\n\"run.end_t_bar\" = [20, 150]\n";

/// The step of the `(step N)` in a resume message.
fn resumed_step(stdout: &str) -> u64 {
    stdout
        .split("resuming from ")
        .nth(1)
        .and_then(|r| r.split("(step ").nth(1))
        .and_then(|r| r.split(')').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no resume message in {stdout}"))
}

/// `sweep.csv` of the uninterrupted sweep.
fn reference_table(f: &Path, tmp: &Path) -> String {
    let full = tmp.join("full");
    assert_eq!(counts(&sweep(f, &full, &["--threads", "1"])), (2, 0));
    std::fs::read_to_string(full.join("sweep.csv")).unwrap()
}

#[test]
fn an_interrupted_sweep_stops_with_130_and_resumes_to_the_same_table() {
    let tmp = tempfile::tempdir().unwrap();
    let f = write(tmp.path(), "int.toml", TWO_POINTS);
    let out = tmp.path().join("o");
    // The interrupt SIGINT raises, raised by the long point at step 1000 (the short one ends
    // at step 333).
    let o = bin()
        .arg("sweep")
        .arg(&f)
        .arg("--out")
        .arg(&out)
        .args(["--threads", "1"])
        .env("SANDSLUG_INTERRUPT_AT_STEP", "1000")
        .output()
        .unwrap();
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(
        err.contains("sweep interrupted: 1 of 2 points finished"),
        "{err}"
    );
    assert!(err.contains("interrupted; its checkpoint is kept"), "{err}");
    assert!(out
        .join("points/000-height=30_end_t_bar=20/summary.json")
        .exists());
    let partial = out.join("points/.partial-001-height=400_end_t_bar=150");
    assert!(partial.join("checkpoint.bin").exists());
    assert!(!partial.join("summary.json").exists());
    assert_eq!(
        std::fs::read_to_string(out.join("sweep.csv"))
            .unwrap()
            .lines()
            .count(),
        2
    );
    // Only the interrupted point runs, from its checkpoint: at the first chunk boundary (an
    // output interval, 83 steps) at or after step 1000.
    let o = sweep(&f, &out, &["--threads", "1"]);
    assert_eq!(counts(&o), (1, 1));
    let step = resumed_step(&text(&o).0);
    assert!((1000..1083).contains(&step), "resumed from step {step}");
    assert!(!partial.exists());
    assert_eq!(
        std::fs::read_to_string(out.join("sweep.csv")).unwrap(),
        reference_table(&f, tmp.path())
    );
}

/// A real SIGINT, sent once the long point has written a checkpoint. Either it lands while the
/// point runs (130, the point continues from its checkpoint) or, on a machine fast enough to
/// finish the point first, after the last point has finished (0, nothing to resume); both end
/// with the table of the uninterrupted sweep.
#[test]
fn sigint_during_a_sweep_keeps_the_checkpoint_of_the_running_point() {
    let tmp = tempfile::tempdir().unwrap();
    let f = write(tmp.path(), "int.toml", TWO_POINTS);
    let out = tmp.path().join("o");
    let child = bin()
        .arg("sweep")
        .arg(&f)
        .arg("--out")
        .arg(&out)
        .args(["--threads", "1"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let partial = out.join("points/.partial-001-height=400_end_t_bar=150");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while !partial.join("checkpoint.bin").exists()
        && !out.join("points/001-height=400_end_t_bar=150").exists()
    {
        assert!(
            std::time::Instant::now() < deadline,
            "no checkpoint appeared"
        );
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let _ = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status();
    let o = child.wait_with_output().unwrap();
    let (stdout, err) = text(&o);
    match o.status.code() {
        Some(130) => {
            eprintln!("the SIGINT landed while the point ran");
            assert!(
                err.contains("sweep interrupted: 1 of 2 points finished"),
                "{err}"
            );
            assert!(partial.join("checkpoint.bin").exists());
            assert_eq!(counts(&sweep(&f, &out, &["--threads", "1"])), (1, 1));
        }
        Some(0) => {
            eprintln!("the point finished before the SIGINT");
            assert!(stdout.contains("sweep done: ran 2 points"), "{stdout}{err}");
            assert!(!partial.exists());
        }
        other => panic!("exit status {other:?}: {err}"),
    }
    assert_eq!(
        std::fs::read_to_string(out.join("sweep.csv")).unwrap(),
        reference_table(&f, tmp.path())
    );
}

#[test]
fn every_example_sweep_validates() {
    let mut n = 0;
    for e in std::fs::read_dir(fixtures()).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            let o = bin()
                .arg("sweep")
                .arg(&p)
                .arg("--dry-run")
                .output()
                .unwrap();
            assert!(
                o.status.success(),
                "{}: {}",
                p.display(),
                String::from_utf8_lossy(&o.stderr)
            );
            n += 1;
        }
    }
    assert!(n >= 2);
}

/// `sandslug sweep S --dry-run | head -1`: a reader that goes away ends the listing quietly
/// (the SIGPIPE status 141), not with a panic message on stderr.
#[test]
fn a_closed_stdout_ends_quietly() {
    let mut child = bin()
        .arg("sweep")
        .arg(fixtures().join("paper_14a_subset.toml"))
        .arg("--dry-run")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Close the read end before the child writes anything.
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        matches!(o.status.code(), Some(141) | Some(0)),
        "{:?}",
        o.status
    );
}

#[test]
fn a_built_in_sweep_runs_without_a_file_and_a_missing_file_names_them() {
    let tmp = tempfile::tempdir().unwrap();
    // The built-in text is the example file's: the same points.
    let example = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/sweeps/sandwich-core-strength.toml");
    let dry = |what: &Path| {
        let o = bin()
            .current_dir(tmp.path())
            .arg("sweep")
            .arg(what)
            .arg("--dry-run")
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let out = String::from_utf8_lossy(&o.stdout).into_owned();
        out.lines().skip(1).collect::<Vec<_>>().join("\n")
    };
    assert_eq!(dry(Path::new("sandwich-core-strength")), dry(&example));
    let o = bin()
        .current_dir(tmp.path())
        .args(["sweep", "no-such-sweep", "--dry-run"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no-such-sweep") && err.contains("sandwich-core-strength"),
        "{err}"
    );
}
