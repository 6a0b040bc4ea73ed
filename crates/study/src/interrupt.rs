//! Requests to stop a run or a sweep: a DEM run checks its [`Interrupt`] after each chunk of
//! steps and, when it is raised, writes its checkpoint and stops with an
//! [`Interrupted`](crate::Interrupted) error; a sweep starts no new point once it is raised.
//!
//! An interrupt is raised by [`Interrupt::raise`], by SIGINT or SIGTERM (made with
//! [`Interrupt::on_signals`]), or when a run reaches a given step ([`Interrupt::at_step`], which
//! gives tests an interrupt at a known point of a run).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

/// A request to stop, shared by every run of a command.
#[derive(Clone, Debug, Default)]
pub struct Interrupt {
    flag: Arc<AtomicBool>,
    /// SIGINT and SIGTERM raise `flag` once [`Interrupt::arm`] has run.
    signals: bool,
    /// Raise at the first check at or after this step of a run.
    at_step: Option<u64>,
}

/// The flag SIGINT and SIGTERM raise, registered with the signals on first use.
fn signal_flag() -> &'static Arc<AtomicBool> {
    static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    FLAG.get_or_init(|| Arc::new(AtomicBool::new(false)))
}

fn register_signals() {
    static REGISTERED: OnceLock<()> = OnceLock::new();
    REGISTERED.get_or_init(|| {
        for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
            let _ = signal_hook::flag::register(sig, Arc::clone(signal_flag()));
        }
    });
}

impl Interrupt {
    /// An interrupt raised only by [`Interrupt::raise`] (and [`Interrupt::at_step`]).
    pub fn new() -> Interrupt {
        Interrupt::default()
    }

    /// An interrupt that SIGINT and SIGTERM raise too, from the first [`Interrupt::arm`] on
    /// (until then the signals keep their default action: a foam run or a `check` ends at
    /// once on Ctrl-C).
    pub fn on_signals() -> Interrupt {
        Interrupt {
            flag: Arc::clone(signal_flag()),
            signals: true,
            at_step: None,
        }
    }

    /// Also raise it when a run is checked at or after `step` (each run of a sweep counts its
    /// own steps from 0; a run checks after each chunk of steps, so it stops at the first chunk
    /// boundary at or after `step`).
    pub fn at_step(mut self, step: u64) -> Interrupt {
        self.at_step = Some(step);
        self
    }

    /// Let the signals raise it (done when a DEM run or a sweep starts).
    pub fn arm(&self) {
        if self.signals {
            register_signals();
        }
    }

    /// Raise it.
    pub fn raise(&self) {
        self.flag.store(true, Ordering::SeqCst);
    }

    /// True once it was raised.
    pub fn raised(&self) -> bool {
        self.flag.load(Ordering::SeqCst)
    }

    /// The check a run makes at `step` after a chunk of steps: raises the interrupt at the
    /// step of [`Interrupt::at_step`]; true when it is raised.
    pub fn check(&self, step: u64) -> bool {
        if self.at_step.is_some_and(|n| step >= n) {
            self.raise();
        }
        self.raised()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_raises_the_shared_flag() {
        let a = Interrupt::new().at_step(100);
        let b = a.clone();
        assert!(!a.check(99));
        assert!(!b.raised());
        assert!(a.check(100));
        assert!(b.raised());
        assert!(!Interrupt::new().check(u64::MAX));
    }
}
