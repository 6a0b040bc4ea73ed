//! What a sweep shows while it runs: permanent lines (a point finished, failed or was
//! interrupted) and, on a terminal, one progress line (points done, running, ETA).
//!
//! Each point runs through [`crate::execute::execute_with`], which prints its summary. The
//! program that runs the sweep decides where that output and the sweep's own lines go by the
//! [`Console`] it passes: [`Plain`] writes the lines to stderr and draws no progress line; the
//! `sandslug` binary's terminal console keeps the terminal for the progress line and sends
//! everything else to `DIR/sweep.log`.

/// Where a sweep's lines go.
pub trait Console: Sync {
    /// True when a progress line is drawn (the sweep then prints no line per finished point).
    fn is_terminal(&self) -> bool;
    /// A permanent line.
    fn line(&self, text: &str);
    /// Replace the progress line (nothing without one).
    fn status(&self, text: &str);
    /// Clear the progress line.
    fn clear(&self);
}

/// Lines to stderr, no progress line.
#[derive(Clone, Copy, Debug, Default)]
pub struct Plain;

impl Console for Plain {
    fn is_terminal(&self) -> bool {
        false
    }

    fn line(&self, text: &str) {
        eprintln!("{text}");
    }

    fn status(&self, _text: &str) {}

    fn clear(&self) {}
}

/// `h:mm:ss`.
pub fn hms(secs: f64) -> String {
    if !secs.is_finite() || secs < 0.0 {
        return "?".into();
    }
    let s = secs.round() as u64;
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}
