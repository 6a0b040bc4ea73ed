//! `sandslug bench`: the benchmark cases of issue 8, timed stage by stage.
//!
//! - `b1`: W = 100 D, H = 1000 D, ρ̄ = 0.2, v0 = 500 m/s, fixed target, frictionless side walls,
//!   20,000 steps (mostly free flight and the shock).
//! - `dense`: as b1 with ρ̄ = 0.4 and H = 500 D, 24,000 steps (mostly the compacted zone).
//! - `paper-a`: problem A at the paper's size, W = 500 D, ρ̄ = 0.2, v̄0 = 0.304, semi-infinite
//!   column, to t̄ = 4000 with the normal observables (its wall time is the figure of interest).
//!
//! `--write-data` writes the identical initial state as a LAMMPS data file for
//! `bench/lammps.sh`, which runs LAMMPS on it and prints the ratio.

use crate::config::{initial_positions, parse_case, InputError, Loaded};
use crate::output::write_atomic;
use anyhow::{Context, Result};
use case::spec::{CaseFile, HeightFile, Sides};
use case::{Case, Run};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The benchmark cases.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BenchCase {
    /// W = 100 D, H = 1000 D, ρ̄ = 0.2, 20,000 steps.
    B1,
    /// W = 100 D, H = 500 D, ρ̄ = 0.4, 24,000 steps.
    Dense,
    /// Problem A at paper scale: W = 500 D, ρ̄ = 0.2, v̄0 = 0.304, t̄ = 4000.
    PaperA,
}

impl BenchCase {
    /// The name `--case` takes.
    pub fn name(self) -> &'static str {
        match self {
            BenchCase::B1 => "b1",
            BenchCase::Dense => "dense",
            BenchCase::PaperA => "paper-a",
        }
    }

    /// What the case is.
    pub fn describe(self) -> &'static str {
        match self {
            BenchCase::B1 => "W = 100 D, H = 1000 D, ρ̄ = 0.2, v0 = 500 m/s, seed 1, fixed target, frictionless side walls",
            BenchCase::Dense => "W = 100 D, H = 500 D, ρ̄ = 0.4, v0 = 500 m/s, seed 1, fixed target, frictionless side walls",
            BenchCase::PaperA => "problem A, W = 500 D, semi-infinite, ρ̄ = 0.2, v0 = 500 m/s (v̄0 = 0.304), seed 1, frictionless side walls, to t̄ = 4000",
        }
    }

    fn default_steps(self) -> Option<u64> {
        match self {
            BenchCase::B1 => Some(20_000),
            BenchCase::Dense => Some(24_000),
            BenchCase::PaperA => None,
        }
    }

    fn file(self) -> CaseFile {
        let mut f = CaseFile::default();
        f.column.velocity = Some(500.0);
        f.column.seed = 1;
        f.column.sides = Sides::Walls;
        f.side_walls.friction = 0.0;
        match self {
            BenchCase::B1 => {
                f.column.width = 100.0;
                f.column.height = Some(HeightFile::Diameters(1000.0));
                f.column.relative_density = 0.2;
            }
            BenchCase::Dense => {
                f.column.width = 100.0;
                f.column.height = Some(HeightFile::Diameters(500.0));
                f.column.relative_density = 0.4;
            }
            BenchCase::PaperA => {
                f.column.width = 500.0;
                f.column.height = Some(HeightFile::Word("semi-infinite".into()));
                f.column.relative_density = 0.2;
                f.run.end_t_bar = 4000.0;
                f.run.steady_window_t_bar = [2000.0, 4000.0];
            }
        }
        f
    }
}

/// The validated case of a benchmark, with `--set` overrides and the step count applied.
/// Cases with a fixed step count (b1, dense) record no observables until the end.
pub fn bench_case(which: BenchCase, steps: Option<u64>, sets: &[String]) -> Result<Case> {
    let text = toml::to_string(&which.file()).context("benchmark case to TOML")?;
    let file = parse_case(&text, &format!("bench --case {}", which.name()), sets)?;
    let mut c = file.validate().map_err(InputError::Case)?;
    let dt = case::setup::time_step(&c).map_err(InputError::Case)?;
    if let Some(n) = steps.or(which.default_steps()) {
        c.end_time = n as f64 * dt;
        if which.default_steps().is_some() {
            c.output_interval = c.end_time;
            c.profile_times.clear();
        }
    }
    Ok(c)
}

/// Where a benchmark starts.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    /// A built-in case, from its initial state.
    Case(BenchCase),
    /// A run's `checkpoint.bin`, with its case: times the stage of the run it was taken at
    /// (e.g. paper-a's compacted bed late in the run).
    Checkpoint(PathBuf),
}

/// Steps timed from a checkpoint when `--steps` is not given.
pub const CHECKPOINT_STEPS: u64 = 2000;

/// `sandslug bench`.
pub fn bench(
    start: &Start,
    kernel: dem::Kernel,
    steps: Option<u64>,
    sets: &[String],
    write_data: Option<PathBuf>,
) -> Result<()> {
    let mut pipe = dem::Pipeline::with_clock(clock);
    pipe.kernel = kernel;
    let t0 = Instant::now();
    let (mut run, title) = match start {
        Start::Case(which) => {
            let run = from_case(*which, steps, sets, write_data, pipe)?;
            let title = format!("case {}: {}", which.name(), which.describe());
            (run, title)
        }
        Start::Checkpoint(path) => {
            // The case is the one the checkpoint was taken with (the CLI refuses these too).
            if let Some(arg) = sets.first() {
                return Err(InputError::Set {
                    arg: arg.clone(),
                    message:
                        "a bench from a checkpoint runs the checkpoint's own case; leave --set out"
                            .into(),
                }
                .into());
            }
            if let Some(data) = write_data {
                return Err(InputError::Folder {
                    path: data.display().to_string(),
                    message: "--write-data writes a built-in case's initial state; leave it out with --from".into(),
                }
                .into());
            }
            from_checkpoint(path, steps.unwrap_or(CHECKPOINT_STEPS), pipe)?
        }
    };
    let t_gen = t0.elapsed().as_secs_f64();
    let dt = run.world.params().dt;
    let nb = &run.world.neighbors;
    let at = Baseline {
        step: run.world.step,
        t_bar: run.world.time / run.case.t_bar_unit(),
        builds: (nb.builds, nb.partial_builds, nb.rebuilt_rows),
    };
    if at.step > 0 {
        // The set-up's force evaluation on the generated state is no part of what is timed.
        run.reset_meters();
    }
    let t1 = Instant::now();
    let unit = run.case.diameter / run.case.v0;
    let report_every = 60.0;
    let mut next_report = report_every;
    while !run.advance(1000)? {
        // A line on stderr every minute for long cases (stdout stays the table).
        let el = t1.elapsed().as_secs_f64();
        if el >= next_report {
            eprintln!(
                "  {:.0} s: step {}, t̄ = {:.0}, {} discs not frozen, {} mobile",
                el,
                run.world.step,
                run.world.time / unit,
                run.world.len() - run.world.neighbors.frozen,
                run.world.neighbors.mobile
            );
            next_report += report_every;
        }
    }
    let which = match start {
        Start::Case(w) => Some(*w),
        Start::Checkpoint(_) => None,
    };
    report(&run, &title, which, (t_gen, t1), &at, (sets, dt))
}

/// Where the timed steps began: the step, t̄ and the world's rebuild counters (builds,
/// partial builds, rows rebuilt).
struct Baseline {
    step: u64,
    t_bar: f64,
    builds: (u64, u64, u64),
}

/// The run of a built-in case from its initial state (written as LAMMPS data too when asked).
fn from_case(
    which: BenchCase,
    steps: Option<u64>,
    sets: &[String],
    write_data: Option<PathBuf>,
    pipe: dem::Pipeline,
) -> Result<Run> {
    let c = bench_case(which, steps, sets)?;
    let pos = case::setup::generate_positions(&c).map_err(InputError::Case)?;
    let dt = case::setup::time_step(&c).map_err(InputError::Case)?;
    if let Some(path) = write_data {
        let d = c.diameter;
        let top = pos.iter().fold(0.0f64, |a, p| a.max(p[1])) + 5.0 * d;
        let text = case::write_lammps_data(&pos, d, c.density, [0.0, c.width], [-2.0 * d, top]);
        write_atomic(&path, text.as_bytes())?;
        println!(
            "wrote the initial state to {} (dt = {dt:.15e} s)",
            path.display()
        );
    }
    Ok(Run::with_pipeline(c, &pos, pipe).map_err(InputError::Case)?)
}

/// The run a checkpoint holds, set to end `steps` steps on (or at its own end, if sooner), and
/// the title of the bench.
fn from_checkpoint(path: &Path, steps: u64, pipe: dem::Pipeline) -> Result<(Run, String)> {
    let shown = path.display().to_string();
    let unusable = |message: String| InputError::Folder {
        path: shown.clone(),
        message,
    };
    let bytes = std::fs::read(path).map_err(|e| {
        unusable(format!(
            "cannot read the checkpoint ({e}); a run writes DIR/checkpoint.bin every run.checkpoint_every_t_bar"
        ))
    })?;
    let parsed = case::checkpoint::parse(&bytes).map_err(|e| unusable(e.to_string()))?;
    let file = parse_case(parsed.case_toml, &shown, &[])?;
    let c = file.validate().map_err(InputError::Case)?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let loaded = Loaded {
        case: c.clone(),
        base,
    };
    let pos = initial_positions(&loaded)?;
    let mut run = Run::with_pipeline(c, &pos, pipe).map_err(InputError::Case)?;
    run.restore(&parsed).map_err(InputError::Case)?;
    let dt = run.world.params().dt;
    let end = ((run.world.step + steps) as f64 * dt).min(run.case.end_time);
    let t_bar = run.world.time / run.case.t_bar_unit();
    run.set_end_time(end);
    let title = format!(
        "checkpoint {shown}: {} steps from t̄ = {t_bar:.1}",
        run.total_steps().saturating_sub(run.world.step)
    );
    Ok((run, title))
}

/// The bench's table: `title`, then the counters, stage timers and memory of `run`, stepped
/// from `step0` (t̄0) since `t1`.
fn report(
    run: &Run,
    title: &str,
    which: Option<BenchCase>,
    (t_gen, t1): (f64, Instant),
    at: &Baseline,
    (sets, dt): (&[String], f64),
) -> Result<()> {
    let secs = t1.elapsed().as_secs_f64();
    let n = run.world.len();
    let steps = run.world.step - at.step;
    println!("{title}");
    if !sets.is_empty() {
        println!("overrides    {}", sets.join(", "));
    }
    println!("threads      {}", rayon::current_num_threads());
    println!("discs        {n}");
    println!("steps        {steps}");
    let t_bar = run.world.step as f64 * dt * run.case.v0 / run.case.diameter;
    if at.step == 0 {
        println!("t_bar        {t_bar:.1}");
        println!("generate     {t_gen:.3} s");
    } else {
        println!("t_bar        {:.1} to {t_bar:.1}", at.t_bar);
        println!("restore      {t_gen:.3} s");
    }
    println!("seconds      {secs:.3}");
    println!("p-steps/s    {:.4e}", n as f64 * steps as f64 / secs);
    println!(
        "ns/p-step    {:.2}",
        secs * 1e9 / (n as f64 * steps as f64).max(1.0)
    );
    let nb = &run.world.neighbors;
    let (builds, partial, rows) = (
        nb.builds - at.builds.0,
        nb.partial_builds - at.builds.1,
        nb.rebuilt_rows - at.builds.2,
    );
    println!(
        "rebuilds     {builds} ({partial} partial; {:.0} discs' rows rebuilt per rebuild, mean)",
        rows as f64 / builds.max(1) as f64
    );
    let nb = &run.world.neighbors;
    println!(
        "at the end   {} frozen, {} list entries ({:.2} per listed disc), {} touching pairs",
        nb.frozen,
        nb.entries(),
        nb.entries() as f64 / (n - nb.frozen).max(1) as f64,
        run.world.out.pair_contacts
    );
    let k = run.counters();
    let causes: Vec<String> = dem::Stale::NAMES
        .iter()
        .zip(k.stale)
        .filter(|(_, c)| *c > 0)
        .map(|(name, c)| format!("{name} {c}"))
        .collect();
    println!("stale by     {}", causes.join(", "));
    let per = |x: u64| x as f64 / k.steps.max(1) as f64;
    println!(
        "per step     {:.0} discs integrated ({:.0} mobile), {:.0} list entries, {:.0} touching pairs, {:.2} colours of the pair pass (means)",
        per(k.disc_steps),
        per(k.mobile_steps),
        per(k.entry_steps),
        per(k.contact_steps),
        per(k.colour_steps)
    );
    println!("pair pass    {}", run.kernel().name());
    let t = run.timers();
    println!(
        "stages       integrate+planes {:.3} s, neighbour {:.3} s, pairs {:.3} s, guards {:.3} s, observables+rest {:.3} s",
        t.integrate,
        t.neighbor,
        t.pairs,
        t.walls,
        secs - t.integrate - t.neighbor - t.pairs - t.walls
    );
    println!(
        "state bytes  {:.0} per disc",
        run.world.heap_bytes() as f64 / n as f64
    );
    if let Some(kb) = peak_rss_kb() {
        println!(
            "peak RSS     {:.1} MB ({:.0} bytes per disc)",
            kb as f64 / 1024.0,
            kb as f64 * 1024.0 / n as f64
        );
    }
    if which == Some(BenchCase::PaperA) {
        if let Some(p) = run.summary(secs).p_bar_ss {
            println!("p_ss         {p:.4} (normalised steady pressure, this run)");
        }
    }
    Ok(())
}

/// Seconds since the first call (the stage clock lent to the engine).
fn clock() -> f64 {
    static START: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64()
}

fn peak_rss_kb() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}
