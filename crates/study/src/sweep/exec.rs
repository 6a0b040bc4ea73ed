//! Running a sweep's points: resume, scheduling over jobs, atomic point folders and the
//! aggregate tables.
//!
//! * A point is **finished** when `DIR/points/<name>/summary.json` exists and the folder's
//!   `case.toml` equals the point's resolved case. Finished points are not run again.
//! * A point runs into `DIR/points/.partial-<name>` and is renamed into place only once every
//!   file is written, so `DIR/points/<name>` is always a complete run (of this case or of an
//!   earlier one). A leftover `.partial-*` from a killed sweep is removed and redone.
//! * `sweep.csv` and `timings.csv` are rewritten atomically after each point, with the rows of
//!   the finished points in point order.
//! * With `jobs` > 1, points run concurrently, each job in its own rayon pool of
//!   `threads/jobs` threads. Runs are deterministic for any thread count, so the results do
//!   not depend on `jobs`.

use super::console::Console;
use super::file::Sweep;
use super::points::Point;
use super::schedule::{Batch, Ran};
use super::table::{sweep_csv, timings_csv, Ordered, TableRow};
use crate::driver::Quiet;
use crate::execute::{execute_with, RunOptions};
use crate::interrupt::Interrupt;
use crate::output::write_atomic;
use anyhow::{Context, Result};
use case::Case;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// How to run.
#[derive(Clone, Debug)]
pub struct Options {
    /// Points run at once.
    pub jobs: usize,
    /// Threads shared out over the jobs.
    pub threads: usize,
    /// Run at most this many unfinished points, then stop (the rest stay unfinished).
    pub limit: Option<usize>,
    /// Stops the running points (after their checkpoints) and the sweep when raised.
    pub interrupt: Interrupt,
    /// The engine's passes (`--kernel`; the same results with any).
    pub kernel: dem::Kernel,
    /// Run only this shard's points, and write no tables (`--shard`; see `shard.rs`).
    pub shard: Option<super::shard::Shard>,
    /// The shard of each point when the caller dealt them (`paper`, over all its sweeps);
    /// else [`super::shard::deal`] over this sweep's points.
    pub owner: Option<std::sync::Arc<Vec<usize>>>,
}

impl Options {
    /// `jobs` and `threads` with defaults (1 job, every core), the fastest kernel.
    pub fn new(
        jobs: Option<usize>,
        threads: Option<usize>,
        limit: Option<usize>,
        interrupt: Interrupt,
    ) -> Options {
        let threads = threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
            .max(1);
        Options {
            jobs: jobs.unwrap_or(1).max(1),
            threads,
            limit,
            interrupt,
            kernel: dem::Kernel::best(),
            shard: None,
            owner: None,
        }
    }
}

/// What a sweep did.
#[derive(Debug, Default)]
pub struct Outcome {
    /// Summary of every point that is finished (by index), `None` for the others.
    pub results: Vec<Option<Ordered>>,
    /// Points run by this call.
    pub ran: usize,
    /// Points found finished and reused.
    pub reused: usize,
    /// Points that failed: index and message.
    pub failed: Vec<(usize, String)>,
    /// Points left for a later call (by `limit`).
    pub deferred: usize,
    /// Wall-clock seconds of this call.
    pub seconds: f64,
}

/// A rough cost of a case (discs × steps) for the ETA.
pub fn estimated_cost(c: &Case) -> f64 {
    let d = c.diameter;
    let n =
        c.rel_density * (c.width / d) * (c.simulated_height() / d) / std::f64::consts::FRAC_PI_4;
    let dt = case::setup::time_step(c).unwrap_or(c.end_time / 1e4);
    let steps = (c.end_time / dt).max(1.0);
    let model = toml::Table::try_from(&c.file)
        .ok()
        .and_then(|t| t.get("model")?.get("kind")?.as_str().map(str::to_string));
    match model.as_deref() {
        None | Some("dem") => n * steps,
        // The foam models are 1D: orders of magnitude cheaper.
        Some(_) => 1e-3 * n * steps,
    }
}

/// Folder of the points.
pub fn points_dir(dir: &Path) -> PathBuf {
    dir.join("points")
}

/// The summary of a finished point, `None` when it is not finished.
pub fn finished(dir: &Path, p: &Point) -> Option<Ordered> {
    let d = points_dir(dir).join(&p.dir_name);
    let summary = std::fs::read_to_string(d.join("summary.json")).ok()?;
    let case = std::fs::read_to_string(d.join("case.toml")).ok()?;
    let t: toml::Table = case.parse().ok()?;
    if t != p.resolved {
        return None;
    }
    Ordered::parse(&summary).ok()
}

/// Run one point into `DIR/points/.partial-<name>` (continuing from its checkpoint when it has
/// one) and rename it into place.
pub(super) fn run_point(
    dir: &Path,
    p: &Point,
    interrupt: &Interrupt,
    kernel: dem::Kernel,
) -> Result<Ordered> {
    let pd = points_dir(dir);
    let final_dir = pd.join(&p.dir_name);
    let partial = pd.join(format!(".partial-{}", p.dir_name));
    // An interrupted point continues from its checkpoint; anything else half-done starts afresh.
    let resume = crate::checkpoints::path(&partial).exists();
    if partial.exists() && !resume {
        std::fs::remove_dir_all(&partial)
            .with_context(|| format!("cannot remove {}", partial.display()))?;
    }
    // The foam FE overlay of a DEM run's own figures is left out: a sweep runs the foam
    // models as points of their own when it wants them.
    let opts = RunOptions {
        foam_overlay: false,
        resume,
        interrupt: interrupt.clone(),
        kernel,
    };
    if let Err(e) = execute_with(&p.loaded, &partial, &opts, &mut Quiet) {
        // A checkpoint left by a run of another case (the sweep file changed since), or a
        // damaged one, is refused as an input error: start that point afresh instead.
        if !(resume && e.downcast_ref::<crate::config::InputError>().is_some()) {
            return Err(e);
        }
        std::fs::remove_dir_all(&partial)
            .with_context(|| format!("cannot remove {}", partial.display()))?;
        let fresh = RunOptions {
            resume: false,
            ..opts
        };
        execute_with(&p.loaded, &partial, &fresh, &mut Quiet)?;
    }
    if final_dir.exists() {
        let stale = pd.join(format!(".stale-{}", p.dir_name));
        if stale.exists() {
            std::fs::remove_dir_all(&stale)
                .with_context(|| format!("cannot remove {}", stale.display()))?;
        }
        std::fs::rename(&final_dir, &stale)
            .with_context(|| format!("cannot move {} aside", final_dir.display()))?;
        std::fs::rename(&partial, &final_dir)
            .with_context(|| format!("cannot rename {} into place", partial.display()))?;
        let _ = std::fs::remove_dir_all(&stale);
    } else {
        std::fs::rename(&partial, &final_dir)
            .with_context(|| format!("cannot rename {} into place", partial.display()))?;
    }
    let text = std::fs::read_to_string(final_dir.join("summary.json"))
        .with_context(|| format!("{} has no summary.json", final_dir.display()))?;
    Ordered::parse(&text).with_context(|| format!("{}/summary.json", final_dir.display()))
}

/// Write `sweep.csv` and `timings.csv` for the finished points.
pub fn write_tables(
    dir: &Path,
    sweep: &Sweep,
    points: &[Point],
    results: &[Option<Ordered>],
    ran_now: &[bool],
) -> Result<()> {
    let rows: Vec<(TableRow, bool)> = points
        .iter()
        .zip(results)
        .zip(ran_now)
        .filter_map(|((p, r), &ran)| {
            r.as_ref().map(|s| {
                (
                    TableRow {
                        index: p.index,
                        dir: &p.dir_name,
                        values: &p.values,
                        summary: s,
                    },
                    ran,
                )
            })
        })
        .collect();
    let plain: Vec<TableRow> = rows
        .iter()
        .map(|(r, _)| TableRow {
            index: r.index,
            dir: r.dir,
            values: r.values,
            summary: r.summary,
        })
        .collect();
    write_atomic(
        &dir.join("sweep.csv"),
        sweep_csv(&sweep.axes, &plain).as_bytes(),
    )?;
    write_atomic(&dir.join("timings.csv"), timings_csv(&rows).as_bytes())?;
    Ok(())
}

/// `points.csv`: the plan (index, folder, axis values), written before anything runs.
pub fn plan_csv(sweep: &Sweep, points: &[Point]) -> String {
    use super::table::csv_cell;
    let mut s = String::from("index,point");
    for a in &sweep.axes {
        s.push(',');
        s.push_str(&csv_cell(&a.key));
    }
    s.push('\n');
    for p in points {
        s.push_str(&format!("{},{}", p.index, csv_cell(&p.dir_name)));
        for v in &p.values {
            s.push(',');
            s.push_str(&csv_cell(&super::file::value_text(v)));
        }
        s.push('\n');
    }
    s
}

/// Run the unfinished points of `sweep` into `dir` (created if needed). An interrupt that
/// leaves a point unfinished is an [`Interrupted`](crate::Interrupted) error; one that comes
/// after the last point had finished is not (nothing was left to stop).
pub fn run(
    sweep: &Sweep,
    points: &[Point],
    dir: &Path,
    opts: &Options,
    console: &dyn Console,
    name: &str,
) -> Result<Outcome> {
    let start = Instant::now();
    let pd = points_dir(dir);
    std::fs::create_dir_all(&pd)
        .with_context(|| format!("cannot create the output folder {}", pd.display()))?;
    // A shard writes its points only; the merge (a plain run) writes the plan and the tables.
    if opts.shard.is_none() {
        write_atomic(&dir.join("points.csv"), plan_csv(sweep, points).as_bytes())?;
    }
    let results: Vec<Option<Ordered>> = points.iter().map(|p| finished(dir, p)).collect();
    let owner = opts.shard.map(|s| {
        let costs: Vec<f64> = points.iter().map(|p| p.cost).collect();
        let dealt = match &opts.owner {
            Some(o) if o.len() == points.len() => o.to_vec(),
            _ => super::shard::deal(&costs, s.count),
        };
        (s.index, dealt)
    });
    let mine = |k: usize| owner.as_ref().is_none_or(|(i, o)| o[k] == *i);
    let reused = (0..points.len())
        .filter(|&k| mine(k) && results[k].is_some())
        .count();
    let mut todo: Vec<usize> = (0..points.len())
        .filter(|&k| mine(k) && results[k].is_none())
        .collect();
    let deferred = match opts.limit {
        Some(l) if l < todo.len() => {
            let d = todo.len() - l;
            todo.truncate(l);
            d
        }
        _ => 0,
    };
    console.line(&start_line(
        name,
        points.len(),
        reused,
        todo.len(),
        deferred,
        opts,
    ));
    if opts.shard.is_none() {
        write_tables(dir, sweep, points, &results, &vec![false; points.len()])?;
    }
    let batch = Batch {
        sweep,
        points,
        dir,
        opts,
        console,
        name,
        todo,
        start,
    };
    let Ran { state: st, stopped } = batch.run(results)?;
    if stopped {
        let done = st.results.iter().filter(|r| r.is_some()).count();
        return Err(crate::Interrupted {
            message: format!(
                "{name} interrupted: {done} of {} points finished, tables written; run the same command again to go on (interrupted points continue from their checkpoints)",
                points.len()
            ),
        }
        .into());
    }
    let mut failed = st.failed;
    failed.sort_by_key(|f| f.0);
    Ok(Outcome {
        results: st.results,
        ran: st.done_now - failed.len(),
        reused,
        failed,
        deferred,
        seconds: start.elapsed().as_secs_f64(),
    })
}

/// The first line of a sweep: its points, how many are finished, to run and left for later.
fn start_line(
    name: &str,
    n: usize,
    reused: usize,
    todo: usize,
    deferred: usize,
    opts: &Options,
) -> String {
    let per_job = (opts.threads / opts.jobs).max(1);
    let of = match opts.shard {
        Some(s) => format!(" (shard {}: its share)", s.label()),
        None => String::new(),
    };
    format!(
        "{name}: {n} points{of}, {reused} finished before, {todo} to run{} ({} job{}, {per_job} thread{} each)",
        if deferred > 0 {
            format!(", {deferred} left for later (--limit)")
        } else {
            String::new()
        },
        opts.jobs,
        if opts.jobs == 1 { "" } else { "s" },
        if per_job == 1 { "" } else { "s" },
    )
}
