//! What `sandslug run` writes besides the tables (figures, snapshots in PNG, ParaView and LAMMPS
//! formats, the HTML report), and `sandslug export lammps`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sandslug"))
}

fn good(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/fixtures/good/{name}.toml"))
}

fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let img = image::load_from_memory(&bytes)
        .unwrap_or_else(|e| panic!("{} does not decode: {e}", path.display()));
    (img.width(), img.height())
}

/// The tiny case with snapshots at t̄ = 20 and 75 and three frames (t̄ = 0, 75, 150).
fn run_tiny(out: &Path) -> serde_json::Value {
    let o = bin()
        .arg("run")
        .arg(good("tiny"))
        .arg("--out")
        .arg(out)
        .args([
            "--set",
            "run.snapshot_times_t_bar=[20, 75]",
            "--frames",
            "3",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("report.html") && stdout.contains("figures/"));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

#[test]
fn run_writes_figures_snapshots_and_a_report() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r");
    let s = run_tiny(&out);
    let n = s["n_particles"].as_u64().unwrap() as usize;

    // Figures: the tiny case is a finite column on a fixed target.
    for f in ["pressure", "impulse", "profiles"] {
        assert_eq!(
            png_size(&out.join(format!("figures/{f}.png"))),
            (900, 600),
            "{f}"
        );
    }
    assert!(!out.join("figures/target_velocity.png").exists());

    // One snapshot per distinct requested time: 0, 20, 75, 150 (75 twice).
    let case = std::fs::read_to_string(out.join("case.toml")).unwrap();
    assert!(
        case.contains("snapshot_times_t_bar = [0.0, 20.0, 75.0, 150.0]"),
        "{case}"
    );
    let mut pngs: Vec<PathBuf> = std::fs::read_dir(out.join("snapshots"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
        .collect();
    pngs.sort();
    assert_eq!(pngs.len(), 4, "{pngs:?}");
    for p in &pngs {
        let (w, h) = png_size(p);
        assert!(w > 100 && h > 100, "{}: {w}×{h}", p.display());
    }

    // The .pvd lists every .vtu, and each exists and holds every disc.
    let pvd = std::fs::read_to_string(out.join("snapshots.pvd")).unwrap();
    let files: Vec<&str> = pvd
        .split("file=\"")
        .skip(1)
        .map(|r| r.split('"').next().unwrap())
        .collect();
    assert_eq!(files.len(), 4, "{pvd}");
    for f in &files {
        assert!(f.ends_with(".vtu"));
        let text = std::fs::read(out.join(f)).unwrap();
        let head = String::from_utf8_lossy(&text[..text.len().min(400)]).to_string();
        assert!(
            head.contains(&format!("NumberOfPoints=\"{n}\"")),
            "{f}: {head}"
        );
    }
    let vtu_count = std::fs::read_dir(out.join("snapshots"))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "vtu")
        })
        .count();
    assert_eq!(vtu_count, files.len());
    let tpvd = std::fs::read_to_string(out.join("target.pvd")).unwrap();
    for f in tpvd
        .split("file=\"")
        .skip(1)
        .map(|r| r.split('"').next().unwrap())
    {
        assert!(out.join(f).is_file(), "{f}");
    }

    // LAMMPS dumps round-trip to the run's disc count, ids 1..=N.
    let mut dumps = 0;
    for e in std::fs::read_dir(out.join("snapshots")).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if !(name.starts_with("dump.") && name.ends_with(".txt")) {
            continue;
        }
        dumps += 1;
        let frames = viz::parse_dump(&std::fs::read_to_string(&p).unwrap()).unwrap();
        assert_eq!(frames.len(), 1);
        let fr = &frames[0];
        assert_eq!(fr.atoms.len(), n, "{name}");
        assert_eq!(name, format!("dump.{}.txt", fr.timestep));
        let mut ids: Vec<u64> = fr.atoms.iter().map(|a| a.id).collect();
        ids.sort();
        assert_eq!(ids, (1..=n as u64).collect::<Vec<_>>());
        assert!(fr.atoms.iter().all(|a| (a.radius - 1e-4).abs() < 1e-12));
    }
    assert_eq!(dumps, 4);

    // The report references only files that exist, and shows the figures and snapshots.
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    let refs = viz::referenced_files(&html);
    assert!(refs.len() >= 4, "{refs:?}");
    assert!(
        refs.contains(&"figures/snapshots.png".to_string()),
        "{refs:?}"
    );
    assert_eq!(png_size(&out.join("figures/snapshots.png")).1, 900);
    for r in &refs {
        assert!(out.join(r).is_file(), "report.html references missing {r}");
    }
    for sym in [
        "p̄<sub>ss</sub>",
        "Ī<sub>t</sub><sup>ss</sup>",
        "t̂<sub>ss</sub>",
        "[foam]",
    ] {
        assert!(html.contains(sym), "report lacks {sym}");
    }
}

#[test]
fn free_target_run_draws_the_target_velocity() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("b");
    let o = bin()
        .arg("run")
        .arg(good("free_quick"))
        .arg("--out")
        .arg(&out)
        .args(["--set", "model.kind=foam-analytic"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["pressure", "impulse", "target_velocity"] {
        assert_eq!(
            png_size(&out.join(format!("figures/{f}.png"))),
            (900, 600),
            "{f}"
        );
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    for r in viz::referenced_files(&html) {
        assert!(out.join(&r).is_file(), "{r}");
    }
}

#[test]
fn export_lammps_writes_the_generated_state_exactly() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("lmp");
    let o = bin()
        .args(["export", "lammps"])
        .arg(good("tiny"))
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // The same case, validated here, generates the same column.
    let text = std::fs::read_to_string(good("tiny")).unwrap();
    let file: case::CaseFile = toml::from_str(&text).unwrap();
    let c = file.validate().unwrap();
    let pos = case::setup::generate_positions(&c).unwrap();
    let data = std::fs::read_to_string(dir.join("column.data")).unwrap();
    let back = case::parse_lammps_data(&data, c.diameter).unwrap();
    assert_eq!(back.len(), pos.len());
    for (a, b) in back.iter().zip(&pos) {
        assert_eq!(a.pos, *b, "positions differ");
    }
    // The deck carries the case's physics.
    let deck = std::fs::read_to_string(dir.join("in.sandslug")).unwrap();
    let pair = case::setup::pair_model(&c).unwrap();
    let dt = case::setup::time_step(&c).unwrap();
    for line in [
        "read_data column.data".to_string(),
        format!(
            "pair_style gran/hooke/history 7.3e6 {:e} {:e} 0.0 7e-1 0",
            c.ks, pair.gamma_n
        ),
        format!("timestep {dt:e}"),
        format!("run {}", (c.end_time / dt).round()),
        "thermo_style custom step time atoms c_pys c_pxs ke".to_string(),
        "fix 2d all enforce2d".to_string(),
        "xplane 0.0 6e-3".to_string(),
    ] {
        assert!(deck.contains(&line), "in.sandslug lacks {line:?}:\n{deck}");
    }
    // sandslug reads the exported case and state.
    let resolved = std::fs::read_to_string(dir.join("case.toml")).unwrap();
    assert!(resolved.contains("initial = \"column.data\""));
    let o = bin()
        .arg("check")
        .arg(dir.join("case.toml"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    // Problem C: no side walls in the deck.
    let dir_c = tmp.path().join("lmp_c");
    let o = bin()
        .args(["export", "lammps"])
        .arg(good("tiny"))
        .arg(&dir_c)
        .args(["--set", "column.sides=open"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let deck = std::fs::read_to_string(dir_c.join("in.sandslug")).unwrap();
    assert!(!deck.contains("xplane") && deck.contains("boundary m fm p"));
}

#[test]
fn export_and_compare_lammps_refuse_what_they_cannot_do() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("free");
    let o = bin()
        .args(["export", "lammps"])
        .arg(good("free_quick"))
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("fixed targets only"));
    assert!(!dir.exists());
    // A folder that was not exported.
    let o = bin()
        .arg("compare-lammps")
        .arg(tmp.path())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("has no in.sandslug"));
    // No `lmp` on the PATH.
    let ok = tmp.path().join("ok");
    assert!(bin()
        .args(["export", "lammps"])
        .arg(good("tiny"))
        .arg(&ok)
        .output()
        .unwrap()
        .status
        .success());
    let o = bin()
        .arg("compare-lammps")
        .arg(&ok)
        .env("PATH", tmp.path().join("empty"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("cannot run `lmp`") && err.contains("apt-get install -y lammps"),
        "{err}"
    );
}
