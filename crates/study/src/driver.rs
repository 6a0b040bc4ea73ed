//! The DEM run driver: it advances a [`Run`] in chunks of one output interval (at most 1000
//! steps), writes the particle snapshots as the run takes them, writes `DIR/checkpoint.bin`
//! when one is due (every `run.checkpoint_every_t_bar` of simulated time, or every
//! [`checkpoints::DEFAULT_WALL_INTERVAL`] of wall time when that is not set), when a guard
//! stops the run and when an [`Interrupt`] is raised, and tells an [`Observer`] (a progress
//! bar) how far the run is.

use crate::checkpoints;
use crate::config::{initial_positions, InputError, Loaded};
use crate::interrupt::Interrupt;
use crate::snapshots::SnapshotFiles;
use anyhow::{Context, Result};
use case::{ParticleSnapshot, Run};
use std::path::Path;
use std::time::Instant;

/// What a DEM run reports while it runs; every method does nothing by default.
pub trait Observer {
    /// The run is about to step, from `run.world.step` (after a resume, the checkpoint's
    /// step) to `run.total_steps()` at most.
    fn started(&mut self, _run: &Run) {}
    /// A chunk of steps was taken.
    fn advanced(&mut self, _run: &Run) {}
    /// The files of a snapshot were written.
    fn snapshot(&mut self, _snapshot: &ParticleSnapshot) {}
    /// A checkpoint was written.
    fn checkpoint(&mut self, _run: &Run) {}
    /// The run ended: finished, interrupted or stopped by a guard.
    fn ended(&mut self) {}
}

/// An observer that shows nothing (the points of a sweep).
#[derive(Clone, Copy, Debug, Default)]
pub struct Quiet;

impl Observer for Quiet {}

/// When the next checkpoint is due.
enum Schedule {
    /// Every `every` seconds of simulated time, the next at `next` [s].
    Simulated { every: f64, next: f64 },
    /// Every [`checkpoints::DEFAULT_WALL_INTERVAL`] of wall time since `last`.
    Wall { last: Instant },
}

impl Schedule {
    fn of(run: &Run) -> Schedule {
        let every = run.case.file.run.checkpoint_every_t_bar;
        match every.map(|t| t * run.case.t_bar_unit()) {
            Some(every) => Schedule::Simulated {
                every,
                next: run.world.time + every,
            },
            None => Schedule::Wall {
                last: Instant::now(),
            },
        }
    }

    /// True when a checkpoint is due at simulated time `t` (the next one is then scheduled).
    fn due(&mut self, t: f64) -> bool {
        match self {
            Schedule::Simulated { every, next } => {
                let due = t >= *next;
                if due {
                    *next += *every;
                }
                due
            }
            Schedule::Wall { last } => {
                let due = last.elapsed().as_secs_f64() >= checkpoints::DEFAULT_WALL_INTERVAL;
                if due {
                    *last = Instant::now();
                }
                due
            }
        }
    }
}

/// A finished DEM run.
pub struct Finished {
    /// The run at its end.
    pub run: Run,
    /// The snapshot files written (over every part of a resumed run).
    pub snapshots: SnapshotFiles,
    /// Wall-clock seconds of the stepping, the time spent writing snapshots left out.
    pub wall_seconds: f64,
}

/// A DEM run writing into its output folder.
pub struct Driver<'a> {
    out: &'a Path,
    run: Run,
    /// The resolved case, recorded in (and checked against) the checkpoint.
    case_toml: String,
    snapshots: SnapshotFiles,
    start: Instant,
    snapshot_seconds: f64,
}

impl<'a> Driver<'a> {
    /// Set up the run of `loaded` into `out` (created), continued from `out`'s checkpoint when
    /// `resume`, stepped by `kernel`'s passes.
    pub fn new(
        loaded: &Loaded,
        out: &'a Path,
        resume: bool,
        kernel: dem::Kernel,
    ) -> Result<Driver<'a>> {
        let positions = initial_positions(loaded)?;
        let mut pipe = dem::Pipeline::new();
        pipe.kernel = kernel;
        let run =
            Run::with_pipeline(loaded.case.clone(), &positions, pipe).map_err(InputError::Case)?;
        std::fs::create_dir_all(out)
            .with_context(|| format!("cannot create the output folder {}", out.display()))?;
        let case_toml = toml::to_string(&run.case.file)?;
        let mut driver = Driver {
            out,
            run,
            case_toml,
            snapshots: SnapshotFiles::default(),
            start: Instant::now(),
            snapshot_seconds: 0.0,
        };
        if resume {
            driver.resume()?;
        }
        Ok(driver)
    }

    /// Restore the run and the list of snapshot files from the checkpoint.
    fn resume(&mut self) -> Result<()> {
        self.snapshots = checkpoints::resume(self.out, &mut self.run, &self.case_toml)?;
        println!(
            "resuming from {} at t̄ = {:.1} (step {})",
            checkpoints::path(self.out).display(),
            self.run.world.time / self.run.case.t_bar_unit(),
            self.run.world.step
        );
        Ok(())
    }

    /// Run to the end, or until `interrupt` is raised (then the checkpoint is written and the
    /// error is [`Interrupted`](crate::Interrupted)).
    pub fn drive(mut self, interrupt: &Interrupt, observer: &mut dyn Observer) -> Result<Finished> {
        let res = self.steps(interrupt, observer);
        observer.ended();
        res?;
        let _ = std::fs::remove_file(checkpoints::path(self.out));
        // Snapshot files are written during the run; their time is not the engine's.
        let wall = (self.start.elapsed().as_secs_f64() - self.snapshot_seconds).max(0.0);
        Ok(Finished {
            run: self.run,
            snapshots: self.snapshots,
            wall_seconds: wall,
        })
    }

    /// The stepping loop of [`Driver::drive`].
    fn steps(&mut self, interrupt: &Interrupt, observer: &mut dyn Observer) -> Result<()> {
        self.write_snapshots(observer)?;
        interrupt.arm();
        let mut schedule = Schedule::of(&self.run);
        let chunk = self.run.steps_per_output().clamp(1, 1000);
        observer.started(&self.run);
        loop {
            let done = self.advance(chunk)?;
            self.write_snapshots(observer)?;
            observer.advanced(&self.run);
            if done {
                return Ok(());
            }
            if interrupt.check(self.run.world.step) {
                self.save()?;
                return Err(self.interrupted().into());
            }
            if schedule.due(self.run.world.time) {
                self.save()?;
                observer.checkpoint(&self.run);
            }
        }
    }

    /// Up to `chunk` steps; true at the end. A guard that stops the run leaves its state in
    /// the checkpoint for inspection.
    fn advance(&mut self, chunk: u64) -> Result<bool> {
        self.run.advance(chunk).map_err(|e| {
            let _ = self.save();
            anyhow::Error::new(e).context(format!(
                "the run stopped (its state is in {})",
                checkpoints::path(self.out).display()
            ))
        })
    }

    /// Write the files of the snapshots taken since the last call.
    fn write_snapshots(&mut self, observer: &mut dyn Observer) -> Result<()> {
        for s in std::mem::take(&mut self.run.snapshots) {
            let t0 = Instant::now();
            self.snapshots.write(self.out, &self.run.case, &s)?;
            self.snapshot_seconds += t0.elapsed().as_secs_f64();
            observer.snapshot(&s);
        }
        Ok(())
    }

    /// Write the checkpoint (atomically: the previous one stays valid if this fails).
    fn save(&self) -> Result<()> {
        checkpoints::save(self.out, &self.run, &self.case_toml, &self.snapshots)
    }

    /// The error of an interrupted run: where it stopped and how to resume.
    fn interrupted(&self) -> crate::Interrupted {
        crate::Interrupted {
            message: format!(
                "interrupted at t̄ = {:.1} (step {}); the state is in {}. Resume with the same case and options plus --resume",
                self.run.world.time / self.run.case.t_bar_unit(),
                self.run.world.step,
                checkpoints::path(self.out).display()
            ),
        }
    }
}
