//! Running a case into an output folder: the DEM run or a foam model, then every file of the
//! run (`summary.json`, `timeseries.csv`, `profiles.csv`, `case.toml`, `figures/`, snapshots,
//! `report.html`) and the printed summary.

use crate::config::{initial_positions, InputError, Loaded};
use crate::driver::{Driver, Observer};
use crate::figures::{self, Curve};
use crate::interrupt::Interrupt;
use crate::output::{profiles_csv, timeseries_csv, write_atomic};
use crate::report;
use crate::snapshots::SnapshotFiles;
use anyhow::{Context, Result};
use case::foam_model::{self, FoamRun};
use case::profile::Profile;
use case::series::Row;
use case::spec::{CaseFile, HeightFile, ModelKind};
use case::Case;
use std::path::{Path, PathBuf};

/// Options of a run beyond its case.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Draw the foam FE curve beside a DEM run's results when it is cheap (at most
    /// [`OVERLAY_MAX_WORK`] element-steps).
    pub foam_overlay: bool,
    /// Continue from the output folder's checkpoint.
    pub resume: bool,
    /// Stops a DEM run (after writing its checkpoint) when raised.
    pub interrupt: Interrupt,
    /// The engine's passes (the same results with any; `--kernel`).
    pub kernel: dem::Kernel,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            foam_overlay: true,
            resume: false,
            interrupt: Interrupt::new(),
            kernel: dem::Kernel::best(),
        }
    }
}

/// Largest FE run (element-steps) drawn beside a DEM run: about a second.
pub const OVERLAY_MAX_WORK: f64 = 3e8;

/// Elements of the FE curve drawn beside a DEM run.
const OVERLAY_ELEMENTS: usize = 1000;

/// What a finished run leaves besides its files.
pub struct RunOutput {
    /// `summary.json`.
    pub summary: case::Summary,
    /// The time series.
    pub rows: Vec<Row>,
}

/// `--frames N`: N snapshot times evenly spaced over [0, end] (the end alone for N = 1),
/// added to `run.snapshot_times_t_bar` and recorded in the resolved case.
pub fn add_frames(loaded: &mut Loaded, n: usize) -> Result<(), InputError> {
    if n == 0 {
        return Err(InputError::Set {
            arg: "--frames 0".into(),
            message: "give at least 1 frame".into(),
        });
    }
    if n > 10_000 {
        return Err(InputError::Set {
            arg: format!("--frames {n}"),
            message: "at most 10000 frames".into(),
        });
    }
    let c = &loaded.case;
    let end = c.end_time / c.t_bar_unit();
    let mut file = c.file.clone();
    for k in 0..n {
        // Ten significant digits: the end in t̄ often carries round-off (t̂ H/D).
        let t = if n == 1 || k + 1 == n {
            end
        } else {
            let t = end * k as f64 / (n - 1) as f64;
            format!("{t:.9e}").parse::<f64>().unwrap_or(t).min(end)
        };
        file.run.snapshot_times_t_bar.push(t);
    }
    loaded.case = file.validate()?;
    Ok(())
}

/// Check everything a run of `loaded` needs before any output is written (user errors are
/// [`InputError`]s): the time step, the initial state for DEM, the FE set-up for foam-fe.
pub fn preflight(loaded: &Loaded) -> Result<()> {
    let c = &loaded.case;
    match c.model {
        ModelKind::Dem => {
            p_dt(c)?;
            if c.file.column.initial.is_some() {
                initial_positions(loaded)?;
            }
        }
        ModelKind::FoamFe => {
            foam_model::fe_check(c, None).map_err(InputError::Case)?;
        }
        ModelKind::FoamAnalytic => {}
    }
    Ok(())
}

/// Run a loaded case into `out`; a DEM run reports its progress to `observer`.
pub fn execute_with(
    loaded: &Loaded,
    out: &Path,
    opts: &RunOptions,
    observer: &mut dyn Observer,
) -> Result<RunOutput> {
    match loaded.case.model {
        ModelKind::Dem => execute_dem(loaded, out, opts, observer),
        m => execute_foam(loaded, out, m),
    }
}

fn execute_dem(
    loaded: &Loaded,
    out: &Path,
    opts: &RunOptions,
    observer: &mut dyn Observer,
) -> Result<RunOutput> {
    let fin =
        Driver::new(loaded, out, opts.resume, opts.kernel)?.drive(&opts.interrupt, observer)?;
    let summary = fin.run.summary(fin.wall_seconds);
    let c = &fin.run.case;
    let foam_runs = foam_curves(c, opts.foam_overlay);
    let others: Vec<Curve> = foam_runs
        .iter()
        .map(|r| Curve {
            model: r.model,
            rows: &r.rows,
        })
        .collect();
    let requested = c.snapshot_times.len();
    if fin.snapshots.png.len() < requested {
        println!(
            "note: {} of {requested} snapshots taken: the run ended at t̄ = {:.1} (steady state)",
            fin.snapshots.png.len(),
            summary.end_t_bar
        );
    }
    write_outputs(
        out,
        c,
        &summary,
        &fin.run.rows,
        &fin.run.profiles,
        &others,
        Some(&fin.snapshots),
    )?;
    Ok(RunOutput {
        summary,
        rows: fin.run.rows,
    })
}

/// The foam curves drawn beside a DEM run's results: the closed forms always, the FE model
/// (with at most [`OVERLAY_ELEMENTS`] elements) when `fe` and it is cheap.
fn foam_curves(c: &Case, fe: bool) -> Vec<FoamRun> {
    let mut runs = vec![];
    if fe {
        let elements = Some(c.file.foam.elements.min(OVERLAY_ELEMENTS));
        match foam_model::fe_work(c, elements) {
            Ok(w) if w <= OVERLAY_MAX_WORK => {
                if let Ok(r) = foam_model::run_foam(c, ModelKind::FoamFe, elements) {
                    runs.push(r);
                }
            }
            _ => println!(
                "note: the foam FE curve is left out of the figures (more than {OVERLAY_MAX_WORK:.0e} element-steps); `sandslug compare` runs it"
            ),
        }
    }
    if let Ok(r) = foam_model::run_foam(c, ModelKind::FoamAnalytic, None) {
        runs.push(r);
    }
    runs
}

fn execute_foam(loaded: &Loaded, out: &Path, model: ModelKind) -> Result<RunOutput> {
    let c = &loaded.case;
    preflight(loaded)?;
    if !c.snapshot_times.is_empty() {
        println!(
            "note: run.snapshot_times_t_bar is ignored by {} (snapshots need discs)",
            model.name()
        );
    }
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the output folder {}", out.display()))?;
    let fr = foam_model::run_foam(c, model, None)
        .with_context(|| format!("the {} run stopped", model.name()))?;
    let summary = fr.summary(c);
    // The closed forms beside the FE results.
    let analytic = if model == ModelKind::FoamFe {
        foam_model::run_foam(c, ModelKind::FoamAnalytic, None).ok()
    } else {
        None
    };
    let others: Vec<Curve> = analytic
        .iter()
        .map(|r| Curve {
            model: r.model,
            rows: &r.rows,
        })
        .collect();
    write_outputs(out, c, &summary, &fr.rows, &[], &others, None)?;
    Ok(RunOutput {
        summary,
        rows: fr.rows,
    })
}

/// Write every file of a finished run and say where they are.
fn write_outputs(
    out: &Path,
    c: &Case,
    summary: &case::Summary,
    rows: &[Row],
    profiles: &[Profile],
    others: &[Curve],
    snaps: Option<&SnapshotFiles>,
) -> Result<()> {
    let json = serde_json::to_string_pretty(summary)? + "\n";
    let case_text = toml::to_string(&c.file)?;
    write_atomic(&out.join("timeseries.csv"), timeseries_csv(rows).as_bytes())?;
    write_atomic(&out.join("profiles.csv"), profiles_csv(profiles).as_bytes())?;
    write_atomic(&out.join("case.toml"), case_text.as_bytes())?;
    write_atomic(&out.join("summary.json"), json.as_bytes())?;
    let main = Curve {
        model: c.model,
        rows,
    };
    let mut figs = figures::run_figures(c, main, others, profiles)?;
    if let Some(s) = snaps {
        figs.extend(crate::snapshots::strip(out, s)?);
    }
    std::fs::create_dir_all(out.join("figures"))
        .with_context(|| format!("cannot create {}", out.join("figures").display()))?;
    for f in &figs {
        write_atomic(&out.join(&f.file), &f.png)?;
    }
    let pvds = match snaps {
        Some(s) => s.finish(out)?,
        None => vec![],
    };
    let fig_list: Vec<(String, String)> = figs
        .iter()
        .map(|f| (f.file.clone(), f.caption.clone()))
        .collect();
    let empty = vec![];
    let html = report::report(
        c,
        summary,
        &figures::caption(c),
        &fig_list,
        snaps.map_or(&empty, |s| &s.png),
        &case_text,
    );
    write_atomic(&out.join("report.html"), html.as_bytes())?;
    print_summary(c, summary);
    let shown = out.display();
    println!("wrote {shown}/");
    println!("  summary.json, timeseries.csv, profiles.csv, case.toml, report.html");
    println!(
        "  figures/: {}",
        figs.iter()
            .map(|f| f.file.trim_start_matches("figures/"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    if let Some(s) = snaps.filter(|s| !s.png.is_empty()) {
        println!(
            "  snapshots/: {} snapshots (snapshot.<step>.png, particles.<step>.vtu, target.<step>.vtp, dump.<step>.txt); {}",
            s.png.len(),
            pvds.join(", ")
        );
    }
    Ok(())
}

pub(crate) fn fmt_opt(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.4}")).unwrap_or_else(|| "—".into())
}

fn print_summary(case: &Case, s: &case::Summary) {
    match s.particle_steps_per_second {
        Some(ps) => println!(
            "{} discs, {} steps (Δt = {:.4e} s) in {:.2} s: {:.3e} particle-steps/s",
            s.n_particles, s.steps, s.dt, s.wall_seconds, ps
        ),
        None => println!(
            "{}: {} elements, {} steps in {:.2} s",
            s.model, s.n_particles, s.steps, s.wall_seconds
        ),
    }
    let [a, b] = case.file.run.steady_window_t_bar;
    println!(
        "p̄_ss (mean over {a} ≤ t̄ ≤ {b}) = {}   foam, Eq. 15: {}",
        fmt_opt(s.p_bar_ss),
        fmt_opt(s.p_bar_ss_eq15)
    );
    if s.It_ss_over_I0.is_some() {
        println!(
            "Ī_t^ss = {}  t̂_ss = {}  Ī_R^ss = {}  Ī_b^ss = {}  v_t/v0 = {:.4}",
            fmt_opt(s.It_ss_over_I0),
            fmt_opt(s.t_hat_ss),
            fmt_opt(s.IR_ss_over_I0),
            fmt_opt(s.Ib_ss_over_I0),
            s.target_final_velocity_over_v0
        );
    }
    if let Some(w) = s.shock_width_over_D {
        match s.shock_width_se_over_D {
            Some(se) => println!("steady shock width w = {w:.2} ± {se:.2} D"),
            None => println!("steady shock width w = {w:.2} D"),
        }
    }
    if let Some(d) = s.max_overlap_over_D {
        println!("largest contact overlap δ/D = {d:.3}");
        if d > 0.5 {
            println!(
                "  note: a contact overlapped by more than D/2; the linear contact law is far outside its range there (overlaps grow with v̄0: lower column.normalised_velocity)"
            );
        }
    }
}

pub fn p_dt(c: &Case) -> Result<f64> {
    let dt = case::setup::time_step(c).map_err(InputError::Case)?;
    let limit = dem::world::stability_limit(&case::setup::pair_model(c).map_err(InputError::Case)?);
    if dt > limit {
        return Err(
            InputError::Case(case::CaseError::Engine(dem::DemError::UnstableTimeStep {
                dt,
                limit,
            }))
            .into(),
        );
    }
    Ok(dt)
}

/// The demonstration case file.
pub fn demo_case() -> CaseFile {
    let mut f = CaseFile::default();
    f.column.width = 100.0;
    f.column.relative_density = 0.2;
    f.column.velocity = Some(500.0);
    f.column.height = Some(HeightFile::Word("semi-infinite".into()));
    f.side_walls.friction = 0.0;
    f.run.end_t_bar = 600.0;
    f.run.steady_window_t_bar = [300.0, 600.0];
    f
}

/// `sandslug demo`: [`demo_case`] run into `out`.
pub fn demo(out: &Path, interrupt: &Interrupt, observer: &mut dyn Observer) -> Result<()> {
    let file = demo_case();
    println!("demo: problem A (fixed target, semi-infinite column), W = 100 D, ρ̄ = 0.2, v0 = 500 m/s, frictionless side walls, to t̄ = 600");
    let case = file.validate().map_err(InputError::Case)?;
    let loaded = Loaded {
        case,
        base: PathBuf::new(),
    };
    let opts = RunOptions {
        interrupt: interrupt.clone(),
        ..RunOptions::default()
    };
    execute_with(&loaded, out, &opts, observer)?;
    Ok(())
}
