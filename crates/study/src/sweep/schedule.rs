//! The points of one sweep invocation run over `jobs` worker threads, each with its own rayon
//! pool: workers take the next point to run until none is left or the interrupt is raised;
//! after each point the tables are rewritten; on a terminal a status thread redraws the
//! progress line twice a second.

use super::console::{hms, Console};
use super::exec::{run_point, write_tables, Options};
use super::file::Sweep;
use super::points::{point_label, Point};
use super::table::Ordered;
use anyhow::{anyhow, Context, Result};
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// What the workers share about the points.
pub struct State {
    /// Summary of every finished point (by index).
    pub results: Vec<Option<Ordered>>,
    /// Points run by this invocation.
    pub ran_now: Vec<bool>,
    /// Points that failed: index and message.
    pub failed: Vec<(usize, String)>,
    running: usize,
    /// Points this invocation ran to an end (finished or failed).
    pub done_now: usize,
    done_cost: f64,
}

/// The points to run and everything their workers share.
pub struct Batch<'a> {
    /// The sweep.
    pub sweep: &'a Sweep,
    /// Every point of it.
    pub points: &'a [Point],
    /// The output folder.
    pub dir: &'a Path,
    /// How to run.
    pub opts: &'a Options,
    /// Where the lines go.
    pub console: &'a dyn Console,
    /// The sweep's name in the lines.
    pub name: &'a str,
    /// Indices of the points to run, in order.
    pub todo: Vec<usize>,
    /// When the invocation started.
    pub start: Instant,
}

/// What [`Batch::run`] leaves.
pub struct Ran {
    /// The points' state at the end.
    pub state: State,
    /// True when a point was left unfinished by the interrupt (interrupted or not started).
    pub stopped: bool,
}

impl Batch<'_> {
    /// Run the points of `todo`; `results` holds the points finished before.
    pub fn run(&self, results: Vec<Option<Ordered>>) -> Result<Ran> {
        let state = Mutex::new(State {
            ran_now: vec![false; results.len()],
            results,
            failed: vec![],
            running: 0,
            done_now: 0,
            done_cost: 0.0,
        });
        let shared = Shared {
            state,
            next: AtomicUsize::new(0),
            stopped: AtomicBool::new(false),
            table_err: Mutex::new(None),
        };
        self.opts.interrupt.arm();
        let finished = AtomicBool::new(false);
        std::thread::scope(|s| {
            if self.console.is_terminal() && !self.todo.is_empty() {
                s.spawn(|| self.show_status(&shared, &finished));
            }
            let jobs = self.opts.jobs.min(self.todo.len()).max(1);
            let handles: Vec<_> = (0..jobs)
                .map(|_| s.spawn(|| self.worker(&shared)))
                .collect();
            let mut first_err = None;
            for h in handles {
                let res = h
                    .join()
                    .unwrap_or_else(|_| Err(anyhow!("a sweep worker panicked")));
                if let Err(e) = res {
                    first_err.get_or_insert(e);
                }
            }
            finished.store(true, Ordering::Relaxed);
            if let Some(e) = first_err {
                shared.keep_error(e);
            }
        });
        self.console.clear();
        if let Some(e) = shared.table_err.into_inner().ok().flatten() {
            return Err(e);
        }
        Ok(Ran {
            state: shared.state.into_inner().unwrap_or_else(|e| e.into_inner()),
            stopped: shared.stopped.load(Ordering::SeqCst),
        })
    }

    /// Redraw the progress line until `finished`.
    fn show_status(&self, shared: &Shared, finished: &AtomicBool) {
        let total_cost: f64 = self.todo.iter().map(|&k| self.points[k].cost).sum();
        while !finished.load(Ordering::Relaxed) {
            if let Ok(st) = shared.state.lock() {
                let el = self.start.elapsed().as_secs_f64();
                let eta = if st.done_cost > 0.0 {
                    hms(el * (total_cost - st.done_cost).max(0.0) / st.done_cost)
                } else {
                    "?".into()
                };
                let done_all = st.results.iter().filter(|r| r.is_some()).count();
                self.console.status(&format!(
                    "{}: {done_all}/{} points done, {} running, {} failed | elapsed {} | ETA {eta}",
                    self.name,
                    self.points.len(),
                    st.running,
                    st.failed.len(),
                    hms(el)
                ));
            }
            std::thread::sleep(Duration::from_millis(500));
        }
    }

    /// One worker: the next point to run, until none is left or the interrupt is raised.
    fn worker(&self, shared: &Shared) -> Result<()> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads((self.opts.threads / self.opts.jobs).max(1))
            .build()
            .context("cannot set up a thread pool")?;
        loop {
            let k = shared.next.fetch_add(1, Ordering::SeqCst);
            if k >= self.todo.len() {
                return Ok(());
            }
            if shared.stopped.load(Ordering::SeqCst) || self.opts.interrupt.raised() {
                shared.stopped.store(true, Ordering::SeqCst);
                return Ok(());
            }
            let idx = self.todo[k];
            shared.lock().running += 1;
            let t0 = Instant::now();
            let res = pool.install(|| {
                run_point(
                    self.dir,
                    &self.points[idx],
                    &self.opts.interrupt,
                    self.opts.kernel,
                )
            });
            self.record(shared, idx, res, t0.elapsed().as_secs_f64());
        }
    }

    /// Record how point `idx` ended and rewrite the tables.
    fn record(&self, shared: &Shared, idx: usize, res: Result<Ordered>, secs: f64) {
        let p = &self.points[idx];
        let mut st = shared.lock();
        st.running -= 1;
        st.done_now += 1;
        st.done_cost += p.cost;
        let label = point_label(&self.sweep.axes, &p.values);
        let name = self.name;
        match res {
            Ok(sum) => {
                st.results[idx] = Some(sum);
                st.ran_now[idx] = true;
                if !self.console.is_terminal() {
                    self.console.line(&format!(
                        "{name}: [{}/{}] point {} ({label}) done in {secs:.1} s",
                        st.done_now,
                        self.todo.len(),
                        p.dir_name
                    ));
                }
            }
            Err(e) if e.downcast_ref::<crate::Interrupted>().is_some() => {
                shared.stopped.store(true, Ordering::SeqCst);
                self.console.line(&format!(
                    "{name}: point {} ({label}) interrupted; its checkpoint is kept",
                    p.dir_name
                ));
            }
            Err(e) => {
                let msg = format!("{e:#}");
                self.console.line(&format!(
                    "{name}: point {} ({label}) failed: {msg}",
                    p.dir_name
                ));
                st.failed.push((idx, msg));
            }
        }
        // A shard leaves the tables to the merge.
        if self.opts.shard.is_some() {
            return;
        }
        if let Err(e) = write_tables(self.dir, self.sweep, self.points, &st.results, &st.ran_now) {
            shared.keep_error(e);
        }
    }
}

/// The workers' shared state.
struct Shared {
    state: Mutex<State>,
    /// Position in `todo` of the next point to take.
    next: AtomicUsize,
    /// Set when a point was left unfinished by the interrupt.
    stopped: AtomicBool,
    /// The first error that is not a point's own (writing the tables, a worker).
    table_err: Mutex<Option<anyhow::Error>>,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn keep_error(&self, e: anyhow::Error) {
        if let Ok(mut te) = self.table_err.lock() {
            te.get_or_insert(e);
        }
    }
}
