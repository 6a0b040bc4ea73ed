//! The terminal progress bar of a DEM run (drawn on stderr when it is a terminal).

use case::Run;
use indicatif::{ProgressBar, ProgressStyle};
use study::driver::Observer;

/// A progress bar over the steps of each DEM run it observes, with t̄ and the ETA.
#[derive(Default)]
pub struct Bar {
    bar: Option<ProgressBar>,
}

impl Observer for Bar {
    fn started(&mut self, run: &Run) {
        let bar = ProgressBar::new(run.total_steps());
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:40} {percent}% t̄ {msg} ETA {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        self.bar = Some(bar);
    }

    fn advanced(&mut self, run: &Run) {
        if let Some(bar) = &self.bar {
            bar.set_position(run.world.step);
            bar.set_message(format!("{:.0}", run.world.time / run.case.t_bar_unit()));
        }
    }

    fn ended(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}
