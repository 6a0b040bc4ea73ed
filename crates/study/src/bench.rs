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

use crate::config::{parse_case, InputError};
use crate::output::write_atomic;
use anyhow::{Context, Result};
use case::spec::{CaseFile, HeightFile, Sides};
use case::{Case, Run};
use std::path::PathBuf;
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

/// `sandslug bench`.
pub fn bench(
    which: BenchCase,
    kernel: dem::Kernel,
    steps: Option<u64>,
    sets: &[String],
    write_data: Option<PathBuf>,
) -> Result<()> {
    let c = bench_case(which, steps, sets)?;
    let t0 = Instant::now();
    let pos = case::setup::generate_positions(&c).map_err(InputError::Case)?;
    let t_gen = t0.elapsed().as_secs_f64();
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
    let mut pipe = dem::Pipeline::with_clock(clock);
    pipe.kernel = kernel;
    let mut run = Run::with_pipeline(c, &pos, pipe).map_err(InputError::Case)?;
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
    let secs = t1.elapsed().as_secs_f64();
    let n = run.world.len();
    let steps = run.world.step;
    println!("case {}: {}", which.name(), which.describe());
    if !sets.is_empty() {
        println!("overrides    {}", sets.join(", "));
    }
    println!("threads      {}", rayon::current_num_threads());
    println!("discs        {n}");
    println!("steps        {steps}");
    println!(
        "t_bar        {:.1}",
        steps as f64 * dt * run.case.v0 / run.case.diameter
    );
    println!("generate     {t_gen:.3} s");
    println!("seconds      {secs:.3}");
    println!("p-steps/s    {:.4e}", n as f64 * steps as f64 / secs);
    println!(
        "ns/p-step    {:.2}",
        secs * 1e9 / (n as f64 * steps as f64).max(1.0)
    );
    let nb = &run.world.neighbors;
    println!(
        "rebuilds     {} ({} partial; {:.0} discs' rows rebuilt per rebuild, mean)",
        nb.builds,
        nb.partial_builds,
        nb.rebuilt_rows as f64 / nb.builds.max(1) as f64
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
    if which == BenchCase::PaperA {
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
