//! `sandslug`: sand columns striking rigid targets.

mod commands;
mod console;
mod progress;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Sand columns (aggregates of discs) striking rigid fixed and free targets, and their foam
/// analogue (Pingle, Fleck, Wadley & Deshpande 2012).
#[derive(Parser)]
#[command(name = "sandslug", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum ExportWhat {
    /// Write DIR/column.data (the initial state), DIR/in.sandslug (a LAMMPS deck with the same
    /// physics) and DIR/case.toml (the case reading column.data).
    Lammps {
        /// The case file (TOML).
        case: PathBuf,
        /// Output folder.
        dir: PathBuf,
        /// Override a key (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
}

#[derive(Subcommand)]
enum Command {
    /// Run a case file and write summary.json, timeseries.csv, profiles.csv, case.toml,
    /// figures/, snapshots and report.html.
    Run {
        /// The case file (TOML).
        case: PathBuf,
        /// Output folder (default: out/<case name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a key, e.g. --set column.relative_density=0.3 (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Worker threads (default: all cores). Results are identical for any count.
        #[arg(long)]
        threads: Option<usize>,
        /// The engine's passes: auto (the fastest this processor runs), scalar, avx2, avx512
        /// or neon. Results are identical with any.
        #[arg(long, default_value = "auto")]
        kernel: String,
        /// Also take N particle snapshots evenly spaced from t = 0 to the end.
        #[arg(long, value_name = "N")]
        frames: Option<usize>,
        /// Leave the foam FE curve out of a DEM run's figures.
        #[arg(long)]
        no_foam: bool,
        /// Continue from DIR/checkpoint.bin (same case and --set values) to the same results.
        #[arg(long)]
        resume: bool,
    },
    /// Run DEM and both foam models on one case and compare them (compare.csv, compare.png).
    Compare {
        /// The case file (TOML).
        case: PathBuf,
        /// Output folder (default: out/<case name>-compare).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a key (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Worker threads.
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Export a case for another program.
    Export {
        #[command(subcommand)]
        what: ExportWhat,
    },
    /// Run LAMMPS (`lmp`) and sandslug on a folder written by `sandslug export lammps` and
    /// compare the momentum transferred by the sand over time.
    CompareLammps {
        /// The folder written by `sandslug export lammps`.
        dir: PathBuf,
        /// MPI ranks for LAMMPS (1: plain `lmp`; more: `mpirun -np N lmp`).
        #[arg(long, default_value_t = 1)]
        np: usize,
        /// Worker threads for sandslug.
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Validate a case file and print its derived values.
    Check {
        /// The case file (TOML).
        case: PathBuf,
        /// Override a key (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
    },
    /// Run the built-in demonstration case (problem A, W = 100 D, ρ̄ = 0.2, v0 = 500 m/s).
    Demo {
        /// Output folder.
        #[arg(long, default_value = "out/demo")]
        out: PathBuf,
        /// Worker threads.
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Time a benchmark case stage by stage (b1: W = 100 D, H = 1000 D, ρ̄ = 0.2, 20,000 steps;
    /// dense: ρ̄ = 0.4, H = 500 D, 24,000 steps; paper-a: problem A at paper scale to t̄ = 4000).
    Bench {
        /// Which case.
        #[arg(long, value_enum, default_value = "b1")]
        case: BenchCase,
        /// Worker threads.
        #[arg(long)]
        threads: Option<usize>,
        /// The engine's passes: auto (the fastest this processor runs), scalar, avx2, avx512
        /// or neon. Results are identical with any.
        #[arg(long, default_value = "auto")]
        kernel: String,
        /// Steps (default: 20,000 for b1, 24,000 for dense, to t̄ = 4000 for paper-a, 2,000
        /// from a checkpoint).
        #[arg(long)]
        steps: Option<u64>,
        /// Time the steps that follow a run's checkpoint (DIR/checkpoint.bin of `run`, with
        /// its own case) instead of a built-in case: e.g. the late, compacted stage of a run.
        #[arg(long, value_name = "CHECKPOINT", conflicts_with_all = ["case", "sets", "write_data"])]
        from: Option<PathBuf>,
        /// Override a key of the case (repeatable), e.g. run.skin=0.8.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Also write the initial state as a LAMMPS data file here (for bench/lammps.sh).
        #[arg(long)]
        write_data: Option<PathBuf>,
    },
    /// Run a parametric sweep (grid or zip over case keys); resumable. See README.
    Sweep {
        /// The sweep file (TOML: base case, [axes], [[figure]]).
        sweep: PathBuf,
        /// Output folder (default: out/<sweep name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override a key of the base case (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        sets: Vec<String>,
        /// Points run at once (the threads are shared out between them).
        #[arg(long)]
        jobs: Option<usize>,
        /// Worker threads in all (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// The engine's passes: auto (the fastest this processor runs), scalar, avx2, avx512
        /// or neon. Results are identical with any.
        #[arg(long, default_value = "auto")]
        kernel: String,
        /// Run at most N unfinished points, then stop (rerun to go on).
        #[arg(long, value_name = "N")]
        limit: Option<usize>,
        /// Run only shard I of N of the points (I/N, or auto from Slurm, Open MPI or PMI) and
        /// write no tables; rerun without it to merge. See docs/cluster.md.
        #[arg(long, value_name = "I/N|auto")]
        shard: Option<String>,
        /// Validate every point and list them; run nothing.
        #[arg(long)]
        dry_run: bool,
    },
    /// Redraw a figure of the paper from built-in sweeps and check the claims it bears on.
    Paper {
        /// 5b, 7, 8a, 8b, 8c, 9a, 9b, 13, 14a, 14b, 15, 16, 17a, 17b, 19a, 19b, all, or several
        /// separated by commas (e.g. 7,8a,8b,8c).
        fig: String,
        /// quick (minutes per figure on 2 cores), quick-walls (quick with the paper's side-wall
        /// friction μ = 0.7), paper (the paper's sizes) or tiny (tests).
        #[arg(long, default_value = "quick")]
        scale: String,
        /// Output folder (default: out/paper-<scale>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Points run at once (default: one per thread).
        #[arg(long)]
        jobs: Option<usize>,
        /// Worker threads in all (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// The engine's passes: auto (the fastest this processor runs), scalar, avx2, avx512
        /// or neon. Results are identical with any.
        #[arg(long, default_value = "auto")]
        kernel: String,
        /// Validate every run of the figure(s) and print their number and cost; run nothing.
        #[arg(long)]
        dry_run: bool,
        /// Run only shard I of N of the figures' runs (I/N, or auto from Slurm, Open MPI or
        /// PMI) and draw nothing; rerun without it to merge. See docs/cluster.md.
        #[arg(long, value_name = "I/N|auto")]
        shard: Option<String>,
    },
}

/// The benchmark cases.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum BenchCase {
    /// W = 100 D, H = 1000 D, ρ̄ = 0.2, 20,000 steps.
    B1,
    /// W = 100 D, H = 500 D, ρ̄ = 0.4, 24,000 steps.
    Dense,
    /// Problem A at paper scale: W = 500 D, ρ̄ = 0.2, v̄0 = 0.304, t̄ = 4000.
    PaperA,
}

impl From<BenchCase> for study::bench::BenchCase {
    fn from(b: BenchCase) -> Self {
        match b {
            BenchCase::B1 => study::bench::BenchCase::B1,
            BenchCase::Dense => study::bench::BenchCase::Dense,
            BenchCase::PaperA => study::bench::BenchCase::PaperA,
        }
    }
}

/// A closed standard output (`sandslug sweep S --dry-run | head -2`) ends the program quietly
/// with the shell's status for SIGPIPE (128 + 13) instead of a panic message: Rust ignores
/// SIGPIPE, so `println!` panics on the EPIPE write error.
fn quiet_broken_pipe() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let p = info.payload();
        let msg = p
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| p.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if msg.starts_with("failed printing to stdout") && msg.contains("Broken pipe") {
            std::process::exit(141);
        }
        default(info)
    }));
}

fn main() -> ExitCode {
    quiet_broken_pipe();
    let cli = Cli::parse();
    let res = match cli.command {
        Command::Run {
            case,
            out,
            sets,
            threads,
            kernel,
            frames,
            no_foam,
            resume,
        } => commands::run(
            &case,
            out,
            &sets,
            (threads, &kernel),
            frames,
            no_foam,
            resume,
        ),
        Command::Compare {
            case,
            out,
            sets,
            threads,
        } => commands::compare(&case, out, &sets, threads),
        Command::Export {
            what: ExportWhat::Lammps { case, dir, sets },
        } => commands::export_lammps(&case, &dir, &sets),
        Command::CompareLammps { dir, np, threads } => commands::compare_lammps(&dir, np, threads),
        Command::Check { case, sets } => commands::check(&case, &sets),
        Command::Demo { out, threads } => commands::demo(&out, threads),
        Command::Bench {
            case,
            threads,
            kernel,
            steps,
            sets,
            write_data,
            from,
        } => {
            let start = match from {
                Some(path) => study::bench::Start::Checkpoint(path),
                None => study::bench::Start::Case(case.into()),
            };
            commands::bench(&start, (threads, &kernel), steps, &sets, write_data)
        }
        Command::Sweep {
            sweep,
            out,
            sets,
            jobs,
            threads,
            kernel,
            limit,
            dry_run,
            shard,
        } => commands::sweep(
            &sweep,
            out,
            &sets,
            jobs,
            (threads, &kernel),
            (limit, shard.as_deref()),
            dry_run,
        ),
        Command::Paper {
            fig,
            scale,
            out,
            jobs,
            threads,
            kernel,
            dry_run,
            shard,
        } => commands::paper(
            &fig,
            &scale,
            out,
            jobs,
            (threads, &kernel),
            dry_run,
            shard.as_deref(),
        ),
    };
    match res {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(ie) = e.downcast_ref::<study::config::InputError>() {
                eprintln!("error: {ie}");
                return ExitCode::from(2);
            }
            if let Some(i) = e.downcast_ref::<study::Interrupted>() {
                eprintln!("{i}");
                return ExitCode::from(130);
            }
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}
