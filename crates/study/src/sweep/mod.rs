//! `sandslug sweep`: parametric sweeps over any case keys.
//!
//! A sweep file ([`file`]) holds a base case and axes; every point ([`points`]) is a normal run
//! folder `DIR/points/<index>-<slug>/` made by [`crate::execute::execute_with`], and `DIR/sweep.csv` has one
//! row per finished point ([`table`]). Sweeps resume ([`exec`]): a rerun skips finished points.
//! With a `target.mass_ratio` axis, `DIR/fits.csv` holds the fit of Eq. 20 ([`fit`]) per group
//! of the other axes; `DIR/figures/*.png` are the sweep's figures ([`figure`]).

pub mod console;
pub mod exec;
pub mod figure;
pub mod file;
pub mod fit;
pub mod points;
mod schedule;
pub mod shard;
pub mod table;

use crate::config::InputError;
use crate::interrupt::Interrupt;
use anyhow::Result;
use console::Console;
use exec::{Options, Outcome};
use file::{value_number, value_text, Sweep};
use points::Point;
use std::path::{Path, PathBuf};
use table::{csv_cell, Ordered};

/// One row of `fits.csv`.
#[derive(Clone, Debug)]
pub struct FitRow {
    /// Values of the other axes (same order as the sweep's axes, mass ratio left out).
    pub group: Vec<(String, toml::Value)>,
    /// The mass ratios used.
    pub mass_ratios: Vec<f64>,
    /// The fit.
    pub fit: fit::EffFit,
}

/// Fits of Eq. 20 per group of the axes other than `target.mass_ratio` (and `target.kind`).
pub fn fits(sweep: &Sweep, points: &[Point], results: &[Option<Ordered>]) -> Vec<FitRow> {
    let Some(mi) = sweep.axis_index("target.mass_ratio") else {
        return vec![];
    };
    let others: Vec<usize> = (0..sweep.axes.len())
        .filter(|&i| i != mi && sweep.axes[i].key != "target.kind")
        .collect();
    // (values of the other axes, [(M̄, Ī_t^ss)]).
    type Group = (Vec<toml::Value>, Vec<(f64, f64)>);
    let mut groups: Vec<Group> = vec![];
    for (p, r) in points.iter().zip(results) {
        let Some(r) = r else { continue };
        let Some(m) = value_number(&p.values[mi]) else {
            continue;
        };
        let Some(y) = r.number("It_ss_over_I0") else {
            continue;
        };
        let key: Vec<toml::Value> = others.iter().map(|&i| p.values[i].clone()).collect();
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push((m, y)),
            None => groups.push((key, vec![(m, y)])),
        }
    }
    groups
        .into_iter()
        .filter_map(|(key, data)| {
            let f = fit::fit_e_eff(&data)?;
            Some(FitRow {
                group: others
                    .iter()
                    .zip(key)
                    .map(|(&i, v)| (sweep.axes[i].key.clone(), v))
                    .collect(),
                mass_ratios: data.iter().map(|d| d.0).collect(),
                fit: f,
            })
        })
        .collect()
}

fn num(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else if x.is_infinite() {
        if x > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        }
    } else {
        serde_json::Number::from_f64(x).map_or_else(|| format!("{x}"), |n| n.to_string())
    }
}

/// `fits.csv` text.
pub fn fits_csv(rows: &[FitRow]) -> String {
    let mut s = String::new();
    if let Some(first) = rows.first() {
        for (k, _) in &first.group {
            s.push_str(&csv_cell(k));
            s.push(',');
        }
    }
    s.push_str("n,mass_ratios,e_eff,std_error,residual_rms,residual_max\n");
    for r in rows {
        for (_, v) in &r.group {
            s.push_str(&csv_cell(&value_text(v)));
            s.push(',');
        }
        let ms: Vec<String> = r.mass_ratios.iter().map(|&m| num(m)).collect();
        s.push_str(&format!(
            "{},{},{},{},{},{}\n",
            r.fit.n,
            ms.join(" "),
            num(r.fit.e_eff),
            num(r.fit.std_error),
            num(r.fit.residual_rms),
            num(r.fit.residual_max)
        ));
    }
    s
}

/// Everything a finished `run_sweep` leaves in memory.
pub struct Done {
    /// The sweep.
    pub sweep: Sweep,
    /// Its points.
    pub points: Vec<Point>,
    /// What ran.
    pub outcome: Outcome,
    /// The output folder.
    pub dir: PathBuf,
}

impl Done {
    /// (point, summary) of every finished point.
    pub fn finished(&self) -> impl Iterator<Item = (&Point, &Ordered)> {
        self.points
            .iter()
            .zip(&self.outcome.results)
            .filter_map(|(p, r)| r.as_ref().map(|r| (p, r)))
    }

    /// Folder of a point.
    pub fn point_dir(&self, p: &Point) -> PathBuf {
        exec::points_dir(&self.dir).join(&p.dir_name)
    }
}

/// Validate every point, run the unfinished ones, write the tables, the fits and (when
/// `figures`) the sweep's figures. An interrupt raised after the last point had finished
/// leaves all of it done and is said on the console.
pub fn run_sweep(
    sweep: Sweep,
    dir: &Path,
    opts: &Options,
    console: &dyn Console,
    name: &str,
    figures: bool,
) -> Result<Done> {
    let points = sweep.points()?;
    let outcome = exec::run(&sweep, &points, dir, opts, console, name)?;
    if opts.shard.is_some() {
        // The tables, fits and figures are the merge's (a plain run on the folder).
        return Ok(Done {
            sweep,
            points,
            outcome,
            dir: dir.to_path_buf(),
        });
    }
    let f = fits(&sweep, &points, &outcome.results);
    if sweep.axis_index("target.mass_ratio").is_some() {
        crate::output::write_atomic(&dir.join("fits.csv"), fits_csv(&f).as_bytes())?;
    }
    if figures {
        figure::write_figures(&sweep, &points, &outcome.results, dir)?;
    }
    if opts.interrupt.raised() {
        console.line(&format!(
            "{name}: interrupted after the last point had finished: nothing was left to do"
        ));
    }
    Ok(Done {
        sweep,
        points,
        outcome,
        dir: dir.to_path_buf(),
    })
}

/// Makes the [`Console`] of a sweep or a paper figure run, given the log file its output may
/// go to (`DIR/sweep.log`, `DIR/paper.log`).
pub type StartConsole<'a> = &'a dyn Fn(&Path) -> Box<dyn Console>;

/// `sandslug sweep`: what the command line gives a sweep.
pub struct SweepCommand<'a> {
    /// The sweep file.
    pub path: &'a Path,
    /// Output folder (default: out/<sweep name>).
    pub out: Option<PathBuf>,
    /// `--set` overrides of the base case.
    pub sets: &'a [String],
    /// Points run at once.
    pub jobs: Option<usize>,
    /// Worker threads in all.
    pub threads: Option<usize>,
    /// Run at most this many unfinished points.
    pub limit: Option<usize>,
    /// Validate and list the points; run nothing.
    pub dry_run: bool,
    /// The engine's passes (`--kernel`; the same results with any).
    pub kernel: dem::Kernel,
    /// Run only this shard's points (`--shard`).
    pub shard: Option<shard::Shard>,
    /// Stops the sweep when raised.
    pub interrupt: Interrupt,
}

/// `sandslug sweep`: validate the sweep, then list its points (dry run) or run them into the
/// output folder with the console `start_console` makes.
pub fn command(cmd: &SweepCommand, start_console: StartConsole) -> Result<()> {
    let SweepCommand {
        path,
        sets,
        jobs,
        threads,
        limit,
        dry_run,
        ..
    } = *cmd;
    if jobs == Some(0) || threads == Some(0) {
        return Err(InputError::Set {
            arg: if jobs == Some(0) {
                "--jobs 0"
            } else {
                "--threads 0"
            }
            .into(),
            message: "give at least 1".into(),
        }
        .into());
    }
    let sweep = Sweep::load(path, sets)?;
    let points = sweep.points()?;
    if dry_run {
        println!(
            "sweep {} is valid: {} points ({} mode)",
            path.display(),
            points.len(),
            match sweep.mode {
                file::Mode::Grid => "grid",
                file::Mode::Zip => "zip",
            }
        );
        print!("{}", exec::plan_csv(&sweep, &points));
        let cost: f64 = points.iter().map(|p| p.cost).sum();
        println!("about {cost:.2e} discs × steps in all");
        if let Some(s) = cmd.shard {
            let costs: Vec<f64> = points.iter().map(|p| p.cost).collect();
            print!(
                "{}",
                shard::plan_md(&costs, &shard::deal(&costs, s.count), s.count)
            );
        }
        return Ok(());
    }
    drop(points);
    let dir = cmd.out.clone().unwrap_or_else(|| {
        PathBuf::from("out").join(
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or("sweep".into()),
        )
    });
    let mut opts = Options::new(jobs, threads, limit, cmd.interrupt.clone());
    opts.kernel = cmd.kernel;
    opts.shard = cmd.shard;
    std::fs::create_dir_all(&dir)
        .map_err(|e| anyhow::anyhow!("cannot create the output folder {}: {e}", dir.display()))?;
    let console = start_console(&dir.join(log_name("sweep", cmd.shard)));
    let name = sweep.title.clone().unwrap_or_else(|| "sweep".into());
    let done = run_sweep(sweep, &dir, &opts, console.as_ref(), &name, true)?;
    drop(console);
    let o = &done.outcome;
    if let Some(s) = cmd.shard {
        println!(
            "shard {} done: ran {} points, reused {}, failed {} ({:.1} s); once every shard has finished, merge with the same command without --shard: it runs nothing and writes sweep.csv{}",
            s.label(),
            o.ran,
            o.reused,
            o.failed.len(),
            o.seconds,
            if done.sweep.axis_index("target.mass_ratio").is_some() { ", fits.csv" } else { "" }
        );
        return failures(&done);
    }
    println!(
        "sweep done: ran {} points, reused {}, failed {}, left {} ({:.1} s)",
        o.ran,
        o.reused,
        o.failed.len(),
        o.deferred,
        o.seconds
    );
    println!("wrote {}/sweep.csv", dir.display());
    failures(&done)
}

/// The log of a sweep or paper run (`sweep.log`), one per shard on a shared folder.
pub fn log_name(stem: &str, shard: Option<shard::Shard>) -> String {
    match shard {
        Some(s) => format!("{stem}.shard-{}-of-{}.log", s.index, s.count),
        None => format!("{stem}.log"),
    }
}

/// An error listing the failed points, if any.
fn failures(done: &Done) -> Result<()> {
    let o = &done.outcome;
    if !o.failed.is_empty() {
        let list: Vec<String> = o
            .failed
            .iter()
            .map(|(i, m)| format!("point {i}: {m}"))
            .collect();
        anyhow::bail!(
            "{} of {} points failed (rerun to retry them):\n{}",
            o.failed.len(),
            done.points.len(),
            list.join("\n")
        );
    }
    Ok(())
}
