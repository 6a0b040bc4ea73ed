//! `sandslug export lammps` and `sandslug compare-lammps`: the same case in LAMMPS (the code
//! the paper used), from the same initial state, and the comparison of the momentum the sand
//! has given up over time.
//!
//! The deck `in.sandslug` is a LAMMPS granular deck with every value written in:
//! `pair gran/hooke/history` and `fix wall/gran hooke/history` with K_n, K_s, the γ_n of each
//! contact type (disc–disc with m_eff = m_p/2, disc–target and disc–side-wall with m_eff = m_p,
//! each from its own e), μ of each contact type, no tangential damping; `fix nve/sphere disc`
//! (I = m r²/2, as sandslug); the disc mass set explicitly; the same Δt and step count; side
//! walls at x = 0 and W (`sides = "walls"`), a periodic x boundary (`"periodic"`), or none with
//! a shrink-wrapped x boundary (`"open"`, problem C: the target plane is unbounded in x). The
//! thermo output every output interval prints `c_pys`, the sand's total y momentum, so the
//! momentum it gave up, c_pys(t) − c_pys(0), is the impulse of the target plus the side walls
//! (the target's alone with frictionless walls).

use crate::config::{initial_positions, load_case, InputError};
use crate::driver::Observer;
use crate::execute::{execute_with, p_dt, RunOptions};
use crate::interrupt::Interrupt;
use crate::output::write_atomic;
use anyhow::{Context, Result};
use case::spec::{Case, Height, ModelKind, Sides, TargetSpec};
use case::CaseError;
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;
use std::time::Instant;

/// (steps per output row, total steps) as [`case::Run`] computes them.
fn step_counts(c: &Case, dt: f64) -> (u64, u64) {
    let per = ((c.output_interval / dt).round() as u64).max(1);
    let total = (c.end_time / dt).round().max(1.0) as u64;
    (per, total)
}

/// The LAMMPS input deck of a case.
pub fn deck(c: &Case, dt: f64, source: &str) -> Result<String> {
    let f = &c.file;
    let pair = case::setup::pair_model(c).map_err(InputError::Case)?;
    let tw = case::setup::wall_model(c, f.target.restitution, f.target.friction)
        .map_err(InputError::Case)?;
    let sw = case::setup::wall_model(c, f.side_walls.restitution, f.side_walls.friction)
        .map_err(InputError::Case)?;
    let (every, steps) = step_counts(c, dt);
    let d = c.diameter;
    let xb = match c.sides {
        Sides::Walls | Sides::Open => "m",
        Sides::Periodic => "p",
    };
    let h = match c.height {
        Height::Finite(h) => format!("H = {} D", h / d),
        Height::SemiInfinite => format!(
            "semi-infinite column ({:.1} D simulated)",
            c.simulated_height() / d
        ),
    };
    let (kn, ks) = (c.kn, c.ks);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# sandslug {} export of {source}: W = {} D, {h}, rel. density {}, v0 = {} m/s, fixed target, sides = {:?}",
        env!("CARGO_PKG_VERSION"),
        c.width / d,
        c.rel_density,
        c.v0,
        c.sides
    );
    let _ = writeln!(
        s,
        "# Run from this folder: lmp -in in.sandslug   (or: sandslug compare-lammps .)\n\
         # Thermo: c_pys is the sand's total y momentum [kg m/s]; (c_pys(t) - c_pys(0))/(W b) is the\n\
         # areal impulse of the target plus the side walls, W = {:e} m, b = {:e} m.",
        c.width, c.thickness
    );
    let _ = writeln!(
        s,
        "units si\ndimension 2\nboundary {xb} fm p\natom_style sphere"
    );
    let _ = writeln!(s, "comm_modify vel yes\nread_data column.data");
    let _ = writeln!(s, "set type 1 mass {:e}", c.disc_mass());
    let _ = writeln!(
        s,
        "# disc-disc: e = {}, m_eff = m_p/2\npair_style gran/hooke/history {kn:e} {ks:e} {:e} 0.0 {:e} 0\npair_coeff * *",
        f.particles.restitution, pair.gamma_n, f.particles.friction
    );
    let _ = writeln!(
        s,
        "neighbor {:e} bin\nneigh_modify delay 0 every 1 check yes",
        f.run.skin * d
    );
    let _ = writeln!(
        s,
        "velocity all set 0.0 {:e} 0.0\nfix integ all nve/sphere disc",
        -c.v0
    );
    let _ = writeln!(
        s,
        "# target: e = {}, m_eff = m_p\nfix target all wall/gran hooke/history {kn:e} {ks:e} {:e} 0.0 {:e} 0 yplane 0.0 NULL",
        f.target.restitution, tw.gamma_n, f.target.friction
    );
    match c.sides {
        Sides::Walls => {
            let _ = writeln!(
                s,
                "# side walls: e = {}, m_eff = m_p\nfix sides all wall/gran hooke/history {kn:e} {ks:e} {:e} 0.0 {:e} 0 xplane 0.0 {:e}",
                f.side_walls.restitution, sw.gamma_n, f.side_walls.friction, c.width
            );
        }
        Sides::Periodic => {
            let _ = writeln!(s, "# periodic in x with period W (no side walls)");
        }
        Sides::Open => {
            let _ = writeln!(
                s,
                "# problem C: no side walls; the target plane is unbounded in x"
            );
        }
    }
    let _ = writeln!(s, "fix 2d all enforce2d\ntimestep {dt:e}");
    let _ = writeln!(
        s,
        "variable mvy atom mass*vy\nvariable mvx atom mass*vx\ncompute pys all reduce sum v_mvy\ncompute pxs all reduce sum v_mvx"
    );
    let _ = writeln!(
        s,
        "thermo_style custom step time atoms c_pys c_pxs ke\nthermo {every}\nthermo_modify norm no lost ignore flush yes format float %.15g"
    );
    let _ = writeln!(
        s,
        "# dump snap all custom {every} dump.*.txt id type x y z vx vy vz radius"
    );
    let _ = writeln!(s, "run {steps}");
    Ok(s)
}

/// `sandslug export lammps CASE DIR`.
pub fn export(path: &Path, dir: &Path, sets: &[String]) -> Result<()> {
    let loaded = load_case(path, sets)?;
    let c = &loaded.case;
    if let TargetSpec::Free { .. } = c.target {
        return Err(InputError::Case(CaseError::Conflict {
            keys: "target.kind = \"free\" with sandslug export lammps",
            hint: "the LAMMPS deck supports fixed targets only (problems A and C): fix wall/gran \
                   cannot be moved by the sand's force",
        })
        .into());
    }
    let dt = p_dt(c)?;
    let pos = initial_positions(&loaded)?;
    let d = c.diameter;
    let (mut x0, mut x1) = (0.0, c.width);
    if c.sides == Sides::Open {
        for p in &pos {
            x0 = f64::min(x0, p[0] - d);
            x1 = f64::max(x1, p[0] + d);
        }
    }
    let top = pos.iter().fold(0.0f64, |a, p| a.max(p[1])) + 5.0 * d;
    let data = case::write_lammps_data(&pos, d, c.density, [x0, x1], [-2.0 * d, top]);
    let deck = deck(c, dt, &path.display().to_string())?;
    let mut file = c.file.clone();
    file.column.initial = Some("column.data".into());
    file.model.kind = ModelKind::Dem;
    let case_text = toml::to_string(&file)?;
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    write_atomic(&dir.join("column.data"), data.as_bytes())?;
    write_atomic(&dir.join("in.sandslug"), deck.as_bytes())?;
    write_atomic(&dir.join("case.toml"), case_text.as_bytes())?;
    let (_, steps) = step_counts(c, dt);
    println!(
        "{} discs, Δt = {dt:e} s, {steps} steps (t̄ = {:.1})",
        pos.len(),
        c.end_time / c.t_bar_unit()
    );
    println!(
        "wrote {0}/column.data, {0}/in.sandslug, {0}/case.toml (column.initial = \"column.data\")",
        dir.display()
    );
    println!(
        "run: (cd {} && lmp -in in.sandslug), or sandslug compare-lammps {}",
        dir.display(),
        dir.display()
    );
    Ok(())
}

/// One thermo row: step, atoms, c_pys [kg m/s], ke [J].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thermo {
    /// Step.
    pub step: u64,
    /// Atoms.
    pub atoms: u64,
    /// Total y momentum of the sand.
    pub pys: f64,
    /// Kinetic energy.
    pub ke: f64,
}

/// The thermo rows of a LAMMPS log written by the exported deck.
pub fn parse_thermo(log: &str) -> Vec<Thermo> {
    let mut out = vec![];
    let mut cols: Option<(usize, usize, usize, usize)> = None;
    for line in log.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        if words.first() == Some(&"Step") && words.contains(&"c_pys") {
            let find = |n: &str| words.iter().position(|w| *w == n);
            if let (Some(a), Some(b), Some(p), Some(k)) =
                (find("Step"), find("Atoms"), find("c_pys"), find("KinEng"))
            {
                cols = Some((a, b, p, k));
            }
            continue;
        }
        if line.starts_with("Loop time") {
            cols = None;
            continue;
        }
        let Some((a, b, p, k)) = cols else { continue };
        let num = |i: usize| words.get(i).and_then(|w| w.parse::<f64>().ok());
        if let (Some(st), Some(at), Some(py), Some(ke)) = (num(a), num(b), num(p), num(k)) {
            out.push(Thermo {
                step: st as u64,
                atoms: at as u64,
                pys: py,
                ke,
            });
        }
    }
    out
}

fn need(dir: &Path, name: &str) -> Result<(), InputError> {
    if dir.join(name).is_file() {
        Ok(())
    } else {
        Err(InputError::Folder {
            path: dir.display().to_string(),
            message: format!(
                "has no {name}: write the folder with `sandslug export lammps CASE.toml {}`",
                dir.display()
            ),
        })
    }
}

/// `sandslug compare-lammps DIR`: sandslug's run (stopped when `interrupt` is raised, its
/// progress reported to `observer`), then LAMMPS with `np` MPI ranks, then the comparison.
pub fn compare(
    dir: &Path,
    np: usize,
    interrupt: &Interrupt,
    observer: &mut dyn Observer,
) -> Result<()> {
    for f in ["in.sandslug", "column.data", "case.toml"] {
        need(dir, f)?;
    }
    if np == 0 {
        return Err(InputError::Set {
            arg: "--np 0".into(),
            message: "give at least 1 MPI rank".into(),
        }
        .into());
    }
    let (prog, pre): (&str, Vec<String>) = if np == 1 {
        ("lmp", vec![])
    } else {
        (
            "mpirun",
            vec![
                "--allow-run-as-root".into(),
                "-np".into(),
                np.to_string(),
                "lmp".into(),
            ],
        )
    };
    for tool in std::iter::once("lmp").chain((np > 1).then_some("mpirun")) {
        let probe = Command::new(tool).arg("-h").output();
        if let Err(e) = probe {
            return Err(InputError::Tool {
                tool: tool.into(),
                message: format!(
                    "{e}: install LAMMPS (Debian/Ubuntu: apt-get install -y lammps) so that `lmp` is on the PATH"
                ),
            }
            .into());
        }
    }
    let loaded = load_case(&dir.join("case.toml"), &[])?;
    let c = loaded.case.clone();
    if c.model != ModelKind::Dem {
        return Err(InputError::Folder {
            path: dir.join("case.toml").display().to_string(),
            message: "model.kind must be \"dem\"".into(),
        }
        .into());
    }
    let dt = p_dt(&c)?;
    println!("== sandslug ==");
    let s_out = execute_with(
        &loaded,
        &dir.join("sandslug"),
        &RunOptions {
            foam_overlay: false,
            resume: false,
            interrupt: interrupt.clone(),
            ..RunOptions::default()
        },
        observer,
    )?;
    println!("== LAMMPS ({prog}, {np} rank(s)) ==");
    let ldir = dir.join("lammps");
    std::fs::create_dir_all(&ldir)?;
    let t0 = Instant::now();
    let status = Command::new(prog)
        .args(&pre)
        .args([
            "-in",
            "in.sandslug",
            "-log",
            "lammps/log.lammps",
            "-screen",
            "none",
        ])
        .current_dir(dir)
        .status()
        .with_context(|| format!("cannot start {prog}"))?;
    let l_secs = t0.elapsed().as_secs_f64();
    let log = std::fs::read_to_string(ldir.join("log.lammps"))
        .with_context(|| format!("LAMMPS wrote no log in {}", ldir.display()))?;
    if !status.success() {
        let tail: Vec<&str> = log.lines().rev().take(10).collect();
        anyhow::bail!(
            "LAMMPS failed ({status}); the end of {}:\n{}",
            ldir.join("log.lammps").display(),
            tail.into_iter().rev().collect::<Vec<_>>().join("\n")
        );
    }
    let thermo = parse_thermo(&log);
    if thermo.len() < 2 {
        anyhow::bail!(
            "no thermo rows in {}: did the run start?",
            ldir.join("log.lammps").display()
        );
    }
    report(dir, &c, dt, &s_out.rows, &s_out.summary, &thermo, l_secs)
}

/// One time at which both codes reported.
#[derive(Clone, Copy)]
struct Matched {
    t_bar: f64,
    /// ΔP of LAMMPS [N·s/m²].
    dl: f64,
    /// ΔP of sandslug [N·s/m²].
    ds: f64,
    ke_l: f64,
    ke_s: f64,
    atoms: u64,
}

/// Compare and write `lammps_compare.csv` and `lammps_compare.png`.
fn report(
    dir: &Path,
    c: &Case,
    dt: f64,
    rows: &[case::series::Row],
    summary: &case::Summary,
    thermo: &[Thermo],
    l_secs: f64,
) -> Result<()> {
    let area = c.width * c.thickness;
    // ΔP in units of ρ̄ρ_s v0 D: ∫ p̄ dt̄ when only the target takes momentum.
    let norm = c.rel_density * c.density * c.v0 * c.diameter;
    let p0 = thermo[0].pys;
    let s0 = rows[0].sand_momentum;
    let i0 = summary.I0;
    let mut csv = String::from(
        "step,t_bar,dP_lammps,dP_sandslug,It_sandslug,J_lammps,J_sandslug,rel_diff,ke_lammps,ke_sandslug,atoms_lammps\n",
    );
    let mut pairs = vec![];
    for th in thermo {
        let Some(r) = rows.iter().find(|r| (r.t / dt).round() as u64 == th.step) else {
            continue;
        };
        let dl = (th.pys - p0) / area;
        let ds = s0 - r.sand_momentum;
        let rel = if dl.abs() > 0.0 { (ds - dl) / dl } else { 0.0 };
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{},{},{}",
            th.step,
            r.t_bar,
            dl,
            ds,
            r.it,
            dl / norm,
            ds / norm,
            rel,
            th.ke,
            r.ke,
            th.atoms
        );
        pairs.push(Matched {
            t_bar: r.t_bar,
            dl,
            ds,
            ke_l: th.ke,
            ke_s: r.ke,
            atoms: th.atoms,
        });
    }
    write_atomic(&dir.join("lammps_compare.csv"), csv.as_bytes())?;
    let Some(&last) = pairs.last() else {
        anyhow::bail!("no LAMMPS thermo step matches a sandslug output row");
    };
    let scale = last.dl.abs().max(1e-300);
    let max_dev = pairs
        .iter()
        .map(|p| (p.ds - p.dl).abs())
        .fold(0.0, f64::max);
    // Mean p̄ over the steady window (clipped to the run), from the momentum records.
    let [a, b] = c.file.run.steady_window_t_bar;
    let win: Vec<_> = pairs
        .iter()
        .filter(|p| p.t_bar >= a - 1e-9 && p.t_bar <= b + 1e-9)
        .collect();
    let p_win = |sel: fn(&Matched) -> f64| -> Option<f64> {
        let (f, l) = (win.first()?, win.last()?);
        (l.t_bar > f.t_bar).then(|| (sel(l) - sel(f)) / ((l.t_bar - f.t_bar) * norm))
    };
    let pl = p_win(|p| p.dl);
    let ps = p_win(|p| p.ds);
    println!();
    println!(
        "sand momentum given up, ΔP(t) = P_y(t) − P_y(0) per unit area, at {} matching times (t̄ ≤ {:.1}):",
        pairs.len(),
        last.t_bar
    );
    println!(
        "  final:   LAMMPS {:.6e}  sandslug {:.6e} N·s/m²   difference {:+.3}%",
        last.dl,
        last.ds,
        100.0 * (last.ds - last.dl) / scale
    );
    if let Some(i0) = i0 {
        println!(
            "           Ī = ΔP/I₀: LAMMPS {:.4}  sandslug {:.4}",
            last.dl / i0,
            last.ds / i0
        );
    }
    println!(
        "  largest |ΔP_sandslug − ΔP_LAMMPS| over the run: {:.3}% of the final ΔP",
        100.0 * max_dev / scale
    );
    let fmt = |v: Option<f64>| v.map_or("—".to_string(), |x| format!("{x:.4}"));
    println!(
        "  mean p̄ over {a} ≤ t̄ ≤ {b} (from ΔP): LAMMPS {}  sandslug {}",
        fmt(pl),
        fmt(ps)
    );
    println!(
        "  final kinetic energy: LAMMPS {:.6e} J  sandslug {:.6e} J ({:+.2}%)",
        last.ke_l,
        last.ke_s,
        100.0 * (last.ke_s - last.ke_l) / last.ke_l.abs().max(1e-300)
    );
    println!(
        "  LAMMPS atoms at the end: {} (sandslug: {})",
        last.atoms, summary.n_particles
    );
    if c.sides == Sides::Walls && c.file.side_walls.friction > 0.0 {
        println!(
            "  note: side walls with μ = {} take momentum too; ΔP is target + walls in both codes",
            c.file.side_walls.friction
        );
    }
    println!(
        "  wall time: LAMMPS {l_secs:.2} s, sandslug {:.2} s",
        summary.wall_seconds
    );
    // Figure: p̄ from both momentum records.
    let mut fig = viz::Figure::new(
        "sandslug and LAMMPS on the same initial state",
        "t̄ = t v₀/D  [–]",
        "p̄ from the sand's momentum  [–]",
    );
    fig.caption = Some(crate::figures::caption(c));
    let pbar = |sel: fn(&Matched) -> f64| -> Vec<(f64, f64)> {
        pairs
            .windows(2)
            .filter(|w| w[1].t_bar > w[0].t_bar)
            .map(|w| {
                (
                    0.5 * (w[0].t_bar + w[1].t_bar),
                    (sel(&w[1]) - sel(&w[0])) / ((w[1].t_bar - w[0].t_bar) * norm),
                )
            })
            .collect()
    };
    fig.series
        .push(viz::Series::line("LAMMPS", pbar(|p| p.dl)).with_colour([0, 114, 178]));
    fig.series.push(
        viz::Series {
            style: viz::Style::Markers {
                shape: viz::Marker::Circle,
                size_px: 3,
            },
            ..viz::Series::markers("sandslug", pbar(|p| p.ds))
        }
        .with_colour([0, 0, 0]),
    );
    write_atomic(&dir.join("lammps_compare.png"), &viz::line_figure(&fig)?)?;
    println!(
        "wrote {0}/lammps_compare.csv, {0}/lammps_compare.png, {0}/sandslug/, {0}/lammps/log.lammps",
        dir.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thermo_rows_are_read_from_a_log() {
        let log = "LAMMPS (29 Sep 2021)\nPer MPI rank memory allocation\n\
            Step Time Atoms c_pys c_pxs KinEng \n\
            0 0 5166 -0.21908811 0 54.772027 \n\
            WARNING: something (src/x.cpp:1)\n\
            167 4.0090319e-06 5166 -0.21247375 1.2e-07 52.117 \n\
            Loop time of 3.12017 on 1 procs for 3999 steps with 5166 atoms\n\
            1000 junk after the loop\n";
        let t = parse_thermo(log);
        assert_eq!(t.len(), 2);
        assert_eq!(t[0].step, 0);
        assert_eq!(t[1].step, 167);
        assert_eq!(t[1].atoms, 5166);
        assert_eq!(t[1].pys, -0.21247375);
        assert_eq!(t[1].ke, 52.117);
    }
}
