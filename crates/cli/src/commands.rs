//! The subcommands: each sets up the thread pool where it takes `--threads` and the interrupt
//! of its DEM runs, then calls the `study` library with the terminal's progress bar or console
//! (errors go back to `main`, which maps them to exit codes).

use crate::console;
use crate::progress::Bar;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use study::config::{load_case, InputError};
use study::execute::{add_frames, execute_with, RunOptions};
use study::interrupt::Interrupt;
use study::paper::PaperCommand;
use study::sweep::SweepCommand;

/// `--threads N`: the global rayon pool of N threads (default: all cores).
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

/// `--kernel NAME`: the engine's passes, refused (exit 2) when unknown or beyond this processor.
pub fn pick_kernel(name: &str) -> Result<study::Kernel, InputError> {
    study::Kernel::from_name(name).map_err(InputError::Kernel)
}

/// `--shard I/N|auto`, read from this process's environment for `auto`.
fn pick_shard(arg: Option<&str>) -> Result<Option<study::sweep::shard::Shard>, InputError> {
    arg.map(|a| study::sweep::shard::Shard::parse(a, &|k| std::env::var(k).ok()))
        .transpose()
}

/// `--threads` and `--kernel`.
pub type Engine<'a> = (Option<usize>, &'a str);

/// The environment variable that makes every DEM run raise its interrupt, as SIGINT does, at
/// its first chunk boundary at or after the step it gives (for tests: an interrupt at a known
/// point of a run). Not an option, so not in `--help`.
pub const INTERRUPT_AT_STEP: &str = "SANDSLUG_INTERRUPT_AT_STEP";

/// The interrupt of a command's DEM runs: SIGINT and SIGTERM, and the step of
/// [`INTERRUPT_AT_STEP`] when it is set.
fn interrupt() -> Result<Interrupt, InputError> {
    let on_signals = Interrupt::on_signals();
    let Some(value) = std::env::var_os(INTERRUPT_AT_STEP) else {
        return Ok(on_signals);
    };
    let value = value.to_string_lossy();
    match value.trim().parse::<u64>() {
        Ok(step) => Ok(on_signals.at_step(step)),
        Err(_) => Err(InputError::Set {
            arg: format!("{INTERRUPT_AT_STEP}={value}"),
            message: "expected a step number".into(),
        }),
    }
}

/// `sandslug run`.
pub fn run(
    path: &Path,
    out: Option<PathBuf>,
    sets: &[String],
    (threads, kernel): Engine,
    frames: Option<usize>,
    no_foam: bool,
    resume: bool,
) -> Result<()> {
    let kernel = pick_kernel(kernel)?;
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
        interrupt: interrupt()?,
        kernel,
    };
    execute_with(&loaded, &out, &opts, &mut Bar::default()).map(|_| ())
}

/// `sandslug compare`.
pub fn compare(
    path: &Path,
    out: Option<PathBuf>,
    sets: &[String],
    threads: Option<usize>,
) -> Result<()> {
    set_threads(threads)?;
    study::compare::compare(path, out, sets, &interrupt()?, &mut Bar::default())
}

/// `sandslug export lammps`.
pub fn export_lammps(path: &Path, dir: &Path, sets: &[String]) -> Result<()> {
    study::lammps::export(path, dir, sets)
}

/// `sandslug compare-lammps`.
pub fn compare_lammps(dir: &Path, np: usize, threads: Option<usize>) -> Result<()> {
    set_threads(threads)?;
    study::lammps::compare(dir, np, &interrupt()?, &mut Bar::default())
}

/// `sandslug check`.
pub fn check(path: &Path, sets: &[String]) -> Result<()> {
    let loaded = load_case(path, sets)?;
    print!("{}", study::check::report(path, &loaded)?);
    Ok(())
}

/// `sandslug demo`.
pub fn demo(out: &Path, threads: Option<usize>) -> Result<()> {
    set_threads(threads)?;
    study::execute::demo(out, &interrupt()?, &mut Bar::default())
}

/// `sandslug bench`.
pub fn bench(
    start: &study::bench::Start,
    (threads, kernel): Engine,
    steps: Option<u64>,
    sets: &[String],
    write_data: Option<PathBuf>,
) -> Result<()> {
    let kernel = pick_kernel(kernel)?;
    set_threads(threads)?;
    study::bench::bench(start, kernel, steps, sets, write_data)
}

/// `sandslug sweep`.
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    path: &Path,
    out: Option<PathBuf>,
    sets: &[String],
    jobs: Option<usize>,
    (threads, kernel): Engine,
    (limit, shard): (Option<usize>, Option<&str>),
    dry_run: bool,
) -> Result<()> {
    let cmd = SweepCommand {
        shard: pick_shard(shard)?,
        path,
        out,
        sets,
        jobs,
        threads,
        limit,
        dry_run,
        kernel: pick_kernel(kernel)?,
        interrupt: interrupt()?,
    };
    study::sweep::command(&cmd, &console::start)
}

/// `sandslug paper`.
pub fn paper(
    fig: &str,
    scale: &str,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    (threads, kernel): Engine,
    dry_run: bool,
    shard: Option<&str>,
) -> Result<()> {
    let cmd = PaperCommand {
        shard: pick_shard(shard)?,
        fig,
        scale,
        out,
        jobs,
        threads,
        dry_run,
        kernel: pick_kernel(kernel)?,
        interrupt: interrupt()?,
    };
    study::paper::command(&cmd, &console::start)
}
