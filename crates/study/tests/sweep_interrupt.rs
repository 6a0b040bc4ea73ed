//! How a sweep ends when its interrupt is raised: with a point left to run it stops with an
//! `Interrupted` error; with every point finished it ends normally and says so.

use std::sync::Mutex;
use study::interrupt::Interrupt;
use study::sweep::console::Console;
use study::sweep::exec::{self, Options};
use study::sweep::file::Sweep;
use study::sweep::run_sweep;

/// The lines of a sweep, kept.
#[derive(Default)]
struct Lines(Mutex<Vec<String>>);

impl Console for Lines {
    fn is_terminal(&self) -> bool {
        false
    }
    fn line(&self, text: &str) {
        self.0.lock().unwrap().push(text.to_string());
    }
    fn status(&self, _text: &str) {}
    fn clear(&self) {}
}

/// Two points of the foam closed forms (no discs, milliseconds each).
const SWEEP: &str = r#"
[case.column]
width = 20
height = 30
[case.target]
kind = "free"
[case.model]
kind = "foam-analytic"
[case.run]
end_t_hat = 2.5
[axes]
"target.mass_ratio" = [1, 4]
"#;

fn raised() -> Interrupt {
    let i = Interrupt::new();
    i.raise();
    i
}

#[test]
fn an_interrupt_stops_a_sweep_only_while_a_point_is_left() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("o");
    let sweep = || Sweep::parse(SWEEP, "t.toml", tmp.path(), &[]).unwrap();
    let points = sweep().points().unwrap();
    let lines = Lines::default();
    let run = |interrupt: Interrupt| {
        let opts = Options::new(Some(1), Some(1), None, interrupt);
        run_sweep(sweep(), &dir, &opts, &lines, "t", true).map(|d| d.outcome)
    };

    // Raised before the sweep starts: no point runs.
    let e = run(raised()).expect_err("interrupted");
    let i = e
        .downcast_ref::<study::Interrupted>()
        .expect("an Interrupted error");
    assert!(
        i.message.contains("0 of 2 points finished"),
        "{}",
        i.message
    );

    let o = run(Interrupt::new()).unwrap();
    assert_eq!((o.ran, o.reused), (2, 0));

    // Raised with every point finished: nothing was left to do, so the sweep ends normally.
    let o = run(raised()).unwrap();
    assert_eq!((o.ran, o.reused), (0, 2));
    let said = lines.0.lock().unwrap().clone();
    assert!(
        said.last().unwrap().contains("nothing was left to do"),
        "{said:?}"
    );

    // One point left: interrupted again.
    let point = exec::points_dir(&dir).join(&points[1].dir_name);
    std::fs::remove_file(point.join("summary.json")).unwrap();
    let e = run(raised()).expect_err("interrupted");
    let i = e
        .downcast_ref::<study::Interrupted>()
        .expect("an Interrupted error");
    assert!(
        i.message.contains("1 of 2 points finished"),
        "{}",
        i.message
    );
}
