//! The subcommands.

use crate::checkpoints;
use crate::config::{initial_positions, load_case, InputError, Loaded};
use crate::figures::{self, Curve};
use crate::output::{profiles_csv, timeseries_csv, write_atomic};
use crate::report;
use crate::snapshots::SnapshotFiles;
use anyhow::{Context, Result};
use case::foam_model;
use case::profile::Profile;
use case::series::Row;
use case::spec::{CaseFile, Height, HeightFile, ModelKind, TargetSpec};
use case::{Case, Run};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub fn set_threads(threads: Option<usize>) -> Result<()> {
    if let Some(n) = threads {
        if n == 0 {
            return Err(InputError::Set {
                arg: "--threads 0".into(),
                message: "give at least 1 thread".into(),
            }
            .into());
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
            .context("cannot set up the thread pool")?;
    }
    Ok(())
}

/// Options of a run beyond its case.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Draw the foam FE curve beside a DEM run's results when it is cheap (at most
    /// [`OVERLAY_MAX_WORK`] element-steps).
    pub foam_overlay: bool,
    /// Continue from the output folder's checkpoint.
    pub resume: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            foam_overlay: true,
            resume: false,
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

/// `sandslug run`.
pub fn run(
    path: &Path,
    out: Option<PathBuf>,
    sets: &[String],
    threads: Option<usize>,
    frames: Option<usize>,
    no_foam: bool,
    resume: bool,
) -> Result<()> {
    set_threads(threads)?;
    let mut loaded = load_case(path, sets)?;
    if let Some(n) = frames {
        add_frames(&mut loaded, n)?;
    }
    let out = out.unwrap_or_else(|| {
        PathBuf::from("out").join(
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or("run".into()),
        )
    });
    let opts = RunOptions {
        foam_overlay: !no_foam,
        resume,
    };
    execute_with(&loaded, &out, &opts).map(|_| ())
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

/// Run a loaded case into `out`, returning its summary.
pub fn execute(loaded: &Loaded, out: &Path) -> Result<case::Summary> {
    execute_with(loaded, out, &RunOptions::default()).map(|o| o.summary)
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

/// Run a loaded case into `out` with options.
pub fn execute_with(loaded: &Loaded, out: &Path, opts: &RunOptions) -> Result<RunOutput> {
    match loaded.case.model {
        ModelKind::Dem => execute_dem(loaded, out, opts),
        m => execute_foam(loaded, out, m),
    }
}

fn execute_dem(loaded: &Loaded, out: &Path, opts: &RunOptions) -> Result<RunOutput> {
    let positions = initial_positions(loaded)?;
    let case = loaded.case.clone();
    let mut run = Run::new(case, &positions).map_err(InputError::Case)?;
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create the output folder {}", out.display()))?;
    let total = run.total_steps();
    let bar = indicatif::ProgressBar::new(total);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {percent}% t̄ {msg} ETA {eta}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let start = Instant::now();
    let chunk = run.steps_per_output().clamp(1, 1000);
    let case_toml = toml::to_string(&run.case.file)?;
    let mut snaps = if opts.resume {
        let s = checkpoints::resume(out, &mut run, &case_toml)?;
        println!(
            "resuming from {} at t̄ = {:.1} (step {})",
            checkpoints::path(out).display(),
            run.world.time / run.case.t_bar_unit(),
            run.world.step
        );
        s
    } else {
        SnapshotFiles::default()
    };
    let mut snap_seconds = 0.0;
    for s in std::mem::take(&mut run.snapshots) {
        let t0 = Instant::now();
        snaps.write(out, &run.case, &s)?;
        snap_seconds += t0.elapsed().as_secs_f64();
    }
    let stop = checkpoints::interrupt_flag();
    let every = run
        .case
        .file
        .run
        .checkpoint_every_t_bar
        .map(|t| t * run.case.t_bar_unit());
    let mut next_ckpt_t = every.map(|e| run.world.time + e);
    let mut last_ckpt_wall = Instant::now();
    loop {
        let done = match run.advance(chunk) {
            Ok(d) => d,
            Err(e) => {
                // A guard stopped the run: keep its state for inspection.
                let _ = checkpoints::save(out, &run, &case_toml, &snaps);
                return Err(anyhow::Error::new(e).context(format!(
                    "the run stopped (its state is in {})",
                    checkpoints::path(out).display()
                )));
            }
        };
        for s in std::mem::take(&mut run.snapshots) {
            let t0 = Instant::now();
            snaps.write(out, &run.case, &s)?;
            snap_seconds += t0.elapsed().as_secs_f64();
        }
        bar.set_position(run.world.step);
        bar.set_message(format!("{:.0}", run.world.time / run.case.t_bar_unit()));
        if done {
            break;
        }
        if checkpoints::interrupted(&stop) {
            checkpoints::save(out, &run, &case_toml, &snaps)?;
            bar.finish_and_clear();
            return Err(crate::Interrupted {
                message: format!(
                    "interrupted at t̄ = {:.1} (step {}); the state is in {}. Resume with the same case and options plus --resume",
                    run.world.time / run.case.t_bar_unit(),
                    run.world.step,
                    checkpoints::path(out).display()
                ),
            }
            .into());
        }
        let due = match (every, next_ckpt_t) {
            (Some(e), Some(t)) if run.world.time >= t => {
                next_ckpt_t = Some(t + e);
                true
            }
            (None, _) => {
                last_ckpt_wall.elapsed().as_secs_f64() >= checkpoints::DEFAULT_WALL_INTERVAL
            }
            _ => false,
        };
        if due {
            checkpoints::save(out, &run, &case_toml, &snaps)?;
            last_ckpt_wall = Instant::now();
        }
    }
    let _ = std::fs::remove_file(checkpoints::path(out));
    // Snapshot files are written during the run; their time is not the engine's.
    let wall = (start.elapsed().as_secs_f64() - snap_seconds).max(0.0);
    bar.finish_and_clear();
    let summary = run.summary(wall);
    let c = &run.case;
    // Foam curves beside the DEM results: the closed forms always, FE when cheap.
    let mut foam_runs = vec![];
    if opts.foam_overlay {
        let elements = Some(c.file.foam.elements.min(OVERLAY_ELEMENTS));
        match foam_model::fe_work(c, elements) {
            Ok(w) if w <= OVERLAY_MAX_WORK => {
                if let Ok(r) = foam_model::run_foam(c, ModelKind::FoamFe, elements) {
                    foam_runs.push(r);
                }
            }
            _ => println!(
                "note: the foam FE curve is left out of the figures (more than {OVERLAY_MAX_WORK:.0e} element-steps); `sandslug compare` runs it"
            ),
        }
    }
    if let Ok(r) = foam_model::run_foam(c, ModelKind::FoamAnalytic, None) {
        foam_runs.push(r);
    }
    let others: Vec<Curve> = foam_runs
        .iter()
        .map(|r| Curve {
            model: r.model,
            rows: &r.rows,
        })
        .collect();
    let requested = c.snapshot_times.len();
    if snaps.png.len() < requested {
        println!(
            "note: {} of {requested} snapshots taken: the run ended at t̄ = {:.1} (steady state)",
            snaps.png.len(),
            summary.end_t_bar
        );
    }
    write_outputs(
        out,
        c,
        &summary,
        &run.rows,
        &run.profiles,
        &others,
        Some(&snaps),
    )?;
    Ok(RunOutput {
        summary,
        rows: run.rows,
    })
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

fn fmt_opt(v: Option<f64>) -> String {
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

/// `sandslug check`.
pub fn check(path: &Path, sets: &[String]) -> Result<()> {
    let loaded = load_case(path, sets)?;
    if loaded.case.file.column.initial.is_some() {
        initial_positions(&loaded)?;
    }
    let c = &loaded.case;
    let fe = if c.model == ModelKind::FoamFe {
        Some(foam_model::fe_check(c, None).map_err(InputError::Case)?)
    } else {
        None
    };
    let pair = case::setup::pair_model(c).map_err(InputError::Case)?;
    let p = &c.file.particles;
    let tw = case::setup::wall_model(c, c.file.target.restitution, c.file.target.friction)
        .map_err(InputError::Case)?;
    let sw = case::setup::wall_model(c, c.file.side_walls.restitution, c.file.side_walls.friction)
        .map_err(InputError::Case)?;
    let dt = p_dt(c)?;
    let limit = dem::world::stability_limit(&pair);
    let d = c.diameter;
    let h = c.simulated_height();
    let n = (c.rel_density * (c.width / d) * (h / d) / std::f64::consts::FRAC_PI_4).round();
    let steps = (c.end_time / dt).round();
    println!("case {} is valid", path.display());
    println!(
        "  m_p            = {:.6e} kg   I_p = {:.6e} kg m²",
        c.disc_mass(),
        c.disc_mass() * d * d / 8.0
    );
    println!("  K_n, K_s       = {:.4e}, {:.4e} N/m", c.kn, c.ks);
    println!(
        "  γ_n disc–disc  = {:.6e} 1/s (m_eff = m_p/2, e = {})",
        pair.gamma_n, p.restitution
    );
    println!(
        "  γ_n disc–target= {:.6e} 1/s (m_eff = m_p, e = {})",
        tw.gamma_n, c.file.target.restitution
    );
    println!(
        "  γ_n disc–side  = {:.6e} 1/s (m_eff = m_p, e = {})",
        sw.gamma_n, c.file.side_walls.restitution
    );
    println!(
        "  t_c (Eq. 5)    = {:.6e} s   Δt = {:.6e} s (t_c × {}; stability limit {:.3e} s)",
        pair.collision_time(),
        dt,
        c.file.run.dt_fraction,
        limit
    );
    println!(
        "  v0 = {} m/s   v̄0 (Eq. 11) = {:.4}   ε_D (Eq. 12) = {:.4}",
        c.v0,
        c.v0 / c.file.velocity_scale(),
        c.eps_d()
    );
    println!(
        "  W = {:.1} D = {:.4e} m   sides = {:?}",
        c.width / d,
        c.width,
        c.sides
    );
    match c.height {
        Height::Finite(hh) => println!("  H = {:.1} D = {:.4e} m", hh / d, hh),
        Height::SemiInfinite => println!(
            "  H = semi-infinite: {:.1} D = {:.4e} m simulated",
            h / d,
            h
        ),
    }
    if let Some(ms) = c.areal_mass() {
        println!(
            "  M_s = {ms:.4} kg/m²   I_0 = M_s v0 = {:.4} N s/m²",
            ms * c.v0
        );
    }
    if let TargetSpec::Free { areal_mass } = c.target {
        println!(
            "  M_t = {areal_mass:.4} kg/m²   M̄ = {:.4}",
            areal_mass / c.areal_mass().unwrap_or(f64::NAN)
        );
    } else {
        println!("  target fixed");
    }
    println!(
        "  run: t̄ = {:.1} ({:.4e} s), {} steps, output every {} t̄; about {:.2e} discs × steps",
        c.end_time / c.t_bar_unit(),
        c.end_time,
        steps,
        c.file.run.output_interval_t_bar,
        n * steps
    );
    println!("  discs ≈ {n}   memory ≈ {:.0} MB", n * 400.0 / 1e6);
    println!(
        "  model: {}   foam: ρ̄_max = {}, ε_D = {:.4}, p̄_ss (Eq. 15) = {}",
        c.model.name(),
        c.file.foam.rho_max,
        c.eps_d(),
        fmt_opt(case::run::eq15_p_bar(c))
    );
    if let Some(s) = fe {
        let elements = c.file.foam.elements;
        let steps = s.steps_per_output * s.outputs;
        println!(
            "  foam FE: {elements} elements of {:.3} D over {:.1} D, E = {:.4e} Pa, c_L = {:.1} m/s, Δt = {:.4e} s, {steps} steps, {:.2e} element-steps",
            s.element_length / d,
            s.column_length / d,
            s.modulus,
            s.wave_speed,
            s.dt,
            steps as f64 * elements as f64
        );
    }
    Ok(())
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

/// `sandslug demo`.
pub fn demo(out: PathBuf, threads: Option<usize>) -> Result<()> {
    set_threads(threads)?;
    let file = demo_case();
    println!("demo: problem A (fixed target, semi-infinite column), W = 100 D, ρ̄ = 0.2, v0 = 500 m/s, frictionless side walls, to t̄ = 600");
    let case = file.validate().map_err(InputError::Case)?;
    let loaded = Loaded {
        case,
        base: PathBuf::new(),
    };
    execute(&loaded, &out)?;
    Ok(())
}
