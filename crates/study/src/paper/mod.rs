//! `sandslug paper FIG`: the paper's figures as built-in sweeps, redrawn from runs, with the
//! claims of docs/physics.md §7 they bear on checked against the measured values.
//!
//! Every figure's runs are sweeps ([`crate::sweep`]) in `DIR/runs/<sweep>/`, shared between
//! the figures that use the same runs (Figs. 13, 14a, 15 and 16 share `B_M`) and resumed like
//! any sweep; the figure itself goes to `DIR/<fig>/` (PNG files and `claims.md`). The scales
//! are in [`sizes`], the built-in sweeps in [`sweeps`], the figures in [`figs`] and the claims
//! and their checks in [`claims`].
//!
//! Scales (docs/physics.md §8): `paper` has the paper's sizes (W = 500 D, t̄ ≤ 4000, M_s = 135 kg/m²,
//! problem C with W, H ≥ 500 D) and the paper's side-wall friction μ = 0.7; `quick` has
//! W = 50 D, t̄ ≤ 400 (600 for Fig. 5b), M_s = 10.8 kg/m² (H = 20 D/ρ̄), problem C with
//! W·H = 7200 D², and frictionless side walls (narrow columns would otherwise lose much of
//! their momentum to the walls); `tiny` is for tests only (W = 20 D, three values per axis).

pub mod claims;
pub mod data;
pub mod figs;
pub mod sizes;
pub mod sweeps;

use crate::interrupt::Interrupt;
use crate::sweep::console::{hms, Console};
use crate::sweep::exec::Options;
use crate::sweep::{run_sweep, Done, StartConsole};
use anyhow::{bail, Result};
use claims::Claim;
pub use sizes::{Scale, Sizes};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::time::Instant;

/// The figures, in order.
pub const FIGURES: [&str; 16] = [
    "5b", "7", "8a", "8b", "8c", "9a", "9b", "13", "14a", "14b", "15", "16", "17a", "17b", "19a",
    "19b",
];

/// What a figure produced.
pub struct FigOut {
    /// Title.
    pub title: String,
    /// Caption (sizes).
    pub caption: String,
    /// Files written under DIR/<fig>.
    pub files: Vec<String>,
    /// The checks.
    pub claims: Vec<Claim>,
    /// Sweeps used (filled in from [`figs::sweeps_of`], which is checked against the sweeps
    /// the figure asked for).
    pub runs: Vec<String>,
}

impl FigOut {
    /// A figure's output; `runs` is filled in by the caller.
    pub fn new(
        title: impl Into<String>,
        caption: String,
        files: Vec<String>,
        claims: Vec<Claim>,
    ) -> FigOut {
        FigOut {
            title: title.into(),
            caption,
            files,
            claims,
            runs: vec![],
        }
    }
}

/// The state shared by the figures of one invocation.
pub struct Ctx<'a> {
    /// Sizes.
    pub z: Sizes,
    /// Output folder.
    pub out: PathBuf,
    opts: Options,
    console: &'a dyn Console,
    cache: HashMap<String, Rc<Done>>,
    asked: Vec<String>,
}

impl Ctx<'_> {
    /// The finished built-in sweep `name` (run now, resumed, or from this invocation's cache).
    pub fn runs(&mut self, name: &str) -> Result<Rc<Done>> {
        if !self.asked.iter().any(|a| a == name) {
            self.asked.push(name.to_string());
        }
        if let Some(d) = self.cache.get(name) {
            return Ok(d.clone());
        }
        let Some(sweep) = self.z.sweep(name) else {
            bail!("internal: no built-in sweep {name}");
        };
        let dir = self.out.join("runs").join(name);
        let done = run_sweep(sweep, &dir, &self.opts, self.console, name, false)?;
        if !done.outcome.failed.is_empty() {
            let list: Vec<String> = done
                .outcome
                .failed
                .iter()
                .map(|(i, m)| format!("point {i}: {m}"))
                .collect();
            self.console.line(&format!(
                "{name}: {} points failed; the figures use the others:\n{}",
                list.len(),
                list.join("\n")
            ));
        }
        let d = Rc::new(done);
        self.cache.insert(name.to_string(), d.clone());
        Ok(d)
    }

    /// Folder of a figure (created).
    pub fn fig_dir(&self, fig: &str) -> Result<PathBuf> {
        let d = self.out.join(fig);
        std::fs::create_dir_all(&d)
            .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", d.display()))?;
        Ok(d)
    }

    /// Render and write a figure's PNG; returns its file name.
    pub fn png(&self, fig: &str, name: &str, figure: &viz::Figure) -> Result<String> {
        let png = viz::line_figure(figure).map_err(|e| anyhow::anyhow!("figure {name}: {e}"))?;
        crate::output::write_atomic(&self.fig_dir(fig)?.join(name), &png)?;
        Ok(name.to_string())
    }
}

/// A figure's result with its wall time.
pub struct Report {
    /// Figure id.
    pub fig: String,
    /// Output, or the error that stopped it.
    pub out: Result<FigOut>,
    /// Wall seconds.
    pub seconds: f64,
    /// Engine seconds of all the runs the figure uses.
    pub run_seconds: f64,
}

/// Σ `wall_seconds` of a sweep's `timings.csv`.
fn sweep_seconds(dir: &std::path::Path) -> f64 {
    let Ok(text) = std::fs::read_to_string(dir.join("timings.csv")) else {
        return 0.0;
    };
    let csv = crate::sweep::table::Csv::parse(&text);
    csv.numbers("wall_seconds")
        .map_or(0.0, |v| v.iter().filter(|x| x.is_finite()).sum())
}

fn run_figure(ctx: &mut Ctx, fig: &str) -> Report {
    let t0 = Instant::now();
    ctx.asked.clear();
    let out = figs::figure(ctx, fig).and_then(|mut o| {
        let mut listed = figs::sweeps_of(fig, &ctx.z);
        let mut asked = ctx.asked.clone();
        listed.sort();
        asked.sort();
        if listed != asked {
            bail!("internal: Fig. {fig} used the sweeps {asked:?}, not {listed:?}");
        }
        o.runs = figs::sweeps_of(fig, &ctx.z);
        let basis = ctx.z.basis(figs::problem_of(fig));
        for c in &mut o.claims {
            c.figure = fig.to_string();
            c.basis = basis.clone();
        }
        let md = claims::claims_md(
            fig,
            &o.title,
            ctx.z.scale.name(),
            &o.caption,
            &o.runs
                .iter()
                .map(|r| format!("runs/{r}/sweep.csv"))
                .collect::<Vec<_>>(),
            &o.files,
            &o.claims,
        );
        crate::output::write_atomic(&ctx.fig_dir(fig)?.join("claims.md"), md.as_bytes())?;
        Ok(o)
    });
    let run_seconds = match &out {
        Ok(o) => o
            .runs
            .iter()
            .map(|r| sweep_seconds(&ctx.out.join("runs").join(r)))
            .sum(),
        Err(_) => 0.0,
    };
    Report {
        fig: fig.to_string(),
        out,
        seconds: t0.elapsed().as_secs_f64(),
        run_seconds,
    }
}

/// The table `paper all` prints and writes to `DIR/claims.md`.
pub fn summary_md(reports: &[Report], scale: Scale) -> String {
    let mut s = format!("# Claims P1–P13 at {} scale\n\n", scale.name());
    let mut all = vec![];
    for r in reports {
        if let Ok(o) = &r.out {
            all.extend(o.claims.iter().cloned());
        }
    }
    all.sort_by_key(|c| c.id.trim_start_matches('P').parse::<u32>().unwrap_or(99));
    s.push_str(&claims::table_md(&all, true));
    s.push_str("\nWall time: of this invocation, including the runs a figure was the first to need (runs shared with an earlier figure are reused). Run seconds: engine seconds of every run the figure uses (`timings.csv`), i.e. its cost on its own.\n\n| figure | wall time | run seconds | checks | hold | result |\n| --- | --- | --- | --- | --- | --- |\n");
    for r in reports {
        let (n, h, res) = match &r.out {
            Ok(o) => (
                o.claims.len(),
                o.claims.iter().filter(|c| c.holds == Some(true)).count(),
                format!("{}/claims.md", r.fig),
            ),
            Err(e) => (0, 0, format!("error: {e:#}")),
        };
        s.push_str(&format!(
            "| {} | {} | {:.0} | {n} | {h} | {res} |\n",
            r.fig,
            hms(r.seconds),
            r.run_seconds
        ));
    }
    s
}

/// `paper --shard I/N`: this shard's points of every sweep the figures use, in the figures'
/// order; the figures and claims are left to the merge (the same command without `--shard`).
fn run_shard(ctx: &mut Ctx, figs: &[&str], s: crate::sweep::shard::Shard) -> Result<()> {
    let mut names: Vec<String> = vec![];
    for f in figs {
        for n in figs::sweeps_of(f, &ctx.z) {
            if !names.contains(&n) {
                names.push(n);
            }
        }
    }
    let (mut ran, mut failed) = (0, 0);
    let mut load = vec![0.0; s.count];
    for n in &names {
        let Some(sweep) = ctx.z.sweep(n) else {
            bail!("internal: no built-in sweep {n}");
        };
        let costs: Vec<f64> = sweep.points()?.iter().map(|p| p.cost).collect();
        ctx.opts.owner = Some(std::sync::Arc::new(crate::sweep::shard::deal_onto(
            &costs, &mut load,
        )));
        let done = ctx.runs(n)?;
        ran += done.outcome.ran;
        failed += done.outcome.failed.len();
    }
    println!(
        "shard {} done: {} sweeps, ran {ran} points, {failed} failed; once every shard has finished, merge with the same command without --shard: it runs nothing and draws the figures and claims",
        s.label(),
        names.len()
    );
    if failed > 0 {
        bail!("{failed} points failed (rerun the shard to retry them)");
    }
    Ok(())
}

/// `paper --dry-run`: validate every run of the figures and print their number and cost.
/// The dry run: per figure, the runs it needs that are not finished in `out` (and not needed by
/// an earlier figure of the list) and their cost; with a shard, how all the runs, finished or
/// not, are dealt.
fn plan(
    figs: &[&str],
    scale: Scale,
    out: &Path,
    shard: Option<crate::sweep::shard::Shard>,
) -> Result<()> {
    let z = Sizes::of(scale);
    let (mut all_costs, mut all_owners) = (vec![], vec![]);
    let mut load = vec![0.0; shard.map_or(1, |s| s.count)];
    let mut seen: Vec<String> = vec![];
    let (mut total_pts, mut total_cost) = (0, 0.0);
    let mut done = 0;
    println!(
        "{} scale, runs not finished in {}",
        scale.name(),
        out.display()
    );
    println!("| figure | new runs | DEM discs × steps | sweeps |\n| --- | --- | --- | --- |");
    for f in figs {
        let (mut n, mut cost) = (0, 0.0);
        let names = figs::sweeps_of(f, &z);
        for name in &names {
            if seen.contains(name) {
                continue;
            }
            seen.push(name.clone());
            let Some(sw) = z.sweep(name) else {
                bail!("internal: no built-in sweep {name}");
            };
            // Shards deal every point of a sweep, finished or not (as `run_shard` does), so
            // that concurrent shards agree; the counts are of the unfinished ones.
            let all_pts = sw.points()?;
            let costs: Vec<f64> = all_pts.iter().map(|p| p.cost).collect();
            all_owners.extend(crate::sweep::shard::deal_onto(&costs, &mut load));
            all_costs.extend(costs);
            let dir = out.join("runs").join(name);
            let (pts, finished): (Vec<_>, Vec<_>) = all_pts
                .into_iter()
                .partition(|p| crate::sweep::exec::finished(&dir, p).is_none());
            done += finished.len();
            n += pts.len();
            cost += pts.iter().map(|p| p.cost).sum::<f64>();
        }
        println!("| {f} | {n} | {cost:.2e} | {} |", names.join(", "));
        total_pts += n;
        total_cost += cost;
    }
    println!(
        "in all: {total_pts} runs, {total_cost:.2e} discs × steps ({done} finished runs reused)"
    );
    if let Some(s) = shard {
        print!(
            "{}",
            crate::sweep::shard::plan_md(&all_costs, &all_owners, s.count)
        );
    }
    Ok(())
}

/// `sandslug paper`: what the command line gives it.
pub struct PaperCommand<'a> {
    /// A figure id of [`FIGURES`] or `all`.
    pub fig: &'a str,
    /// `quick`, `paper` or `tiny`.
    pub scale: &'a str,
    /// Output folder (default: out/paper-<scale>).
    pub out: Option<PathBuf>,
    /// Points run at once (default: one per thread).
    pub jobs: Option<usize>,
    /// Worker threads in all (default: all cores).
    pub threads: Option<usize>,
    /// Validate every run of the figures and print their number and cost; run nothing.
    pub dry_run: bool,
    /// The engine's passes (`--kernel`; the same results with any).
    pub kernel: dem::Kernel,
    /// Run only this shard's points of the figures' sweeps, and draw and judge nothing.
    pub shard: Option<crate::sweep::shard::Shard>,
    /// Stops the runs when raised.
    pub interrupt: Interrupt,
}

/// The figures of `paper FIG`: `all`, one figure, or several separated by commas (in the
/// paper's order, each once).
fn parse_figures(fig: &str) -> Result<Vec<&'static str>> {
    if fig == "all" {
        return Ok(FIGURES.to_vec());
    }
    let mut want = vec![];
    for name in fig.split(',').map(str::trim) {
        let Some(f) = FIGURES.iter().find(|f| **f == name) else {
            return Err(crate::config::InputError::Set {
                arg: format!("paper {fig}"),
                message: format!(
                    "no such figure {name:?}; allowed: {}, all, or several separated by commas",
                    FIGURES.join(", ")
                ),
            }
            .into());
        };
        want.push(*f);
    }
    Ok(FIGURES
        .iter()
        .copied()
        .filter(|f| want.contains(f))
        .collect())
}

/// `sandslug paper`: redraw the figure(s), running or resuming their sweeps with the console
/// `start_console` makes.
pub fn command(cmd: &PaperCommand, start_console: StartConsole) -> Result<()> {
    let PaperCommand {
        fig,
        scale,
        jobs,
        threads,
        dry_run,
        ..
    } = *cmd;
    let Some(scale) = Scale::parse(scale) else {
        return Err(crate::config::InputError::Set {
            arg: format!("--scale {scale}"),
            message: "allowed: quick, quick-walls, paper, tiny".into(),
        }
        .into());
    };
    let figs = parse_figures(fig)?;
    if jobs == Some(0) || threads == Some(0) {
        return Err(crate::config::InputError::Set {
            arg: "--jobs/--threads 0".into(),
            message: "give at least 1".into(),
        }
        .into());
    }
    let out = cmd
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("out/paper-{}", scale.name())));
    if dry_run {
        return plan(&figs, scale, &out, cmd.shard);
    }
    // Many small runs: by default one point per core.
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = threads.unwrap_or(cores);
    let mut opts = Options::new(
        Some(jobs.unwrap_or(threads)),
        Some(threads),
        None,
        cmd.interrupt.clone(),
    );
    opts.kernel = cmd.kernel;
    opts.shard = cmd.shard;
    std::fs::create_dir_all(&out)
        .map_err(|e| anyhow::anyhow!("cannot create the output folder {}: {e}", out.display()))?;
    let console = start_console(&out.join(crate::sweep::log_name("paper", cmd.shard)));
    let mut ctx = Ctx {
        z: Sizes::of(scale),
        out: out.clone(),
        opts,
        console: console.as_ref(),
        cache: HashMap::new(),
        asked: vec![],
    };
    if let Some(s) = cmd.shard {
        return run_shard(&mut ctx, &figs, s);
    }
    let mut stopped = false;
    let mut reports = vec![];
    for f in &figs {
        let r = run_figure(&mut ctx, f);
        let line = match &r.out {
            Ok(o) => {
                let h = o.claims.iter().filter(|c| c.holds == Some(true)).count();
                format!(
                    "Fig. {f}: {h}/{} checks hold ({}), wrote {}/{f}/claims.md",
                    o.claims.len(),
                    hms(r.seconds),
                    out.display()
                )
            }
            Err(e) => format!("Fig. {f}: error: {e:#}"),
        };
        console.line(&line);
        let interrupted =
            matches!(&r.out, Err(e) if e.downcast_ref::<crate::Interrupted>().is_some());
        reports.push(r);
        if interrupted {
            stopped = true;
            break;
        }
    }
    drop(ctx);
    drop(console);
    let md = summary_md(&reports, scale);
    if figs.len() > 1 {
        crate::output::write_atomic(&out.join("claims.md"), md.as_bytes())?;
    }
    println!("{md}");
    if stopped {
        return Err(crate::Interrupted {
            message: format!(
                "paper interrupted after {} of {} figures; run the same command again to go on (finished runs are reused, interrupted ones continue from their checkpoints)",
                reports.len(),
                figs.len()
            ),
        }
        .into());
    }
    if let Some(r) = reports.iter().find(|r| r.out.is_err()) {
        if let Err(e) = &r.out {
            bail!("Fig. {}: {e:#}", r.fig);
        }
    }
    // A check without its inputs is no verdict: the command fails, naming each one.
    let missing: Vec<String> = reports
        .iter()
        .filter_map(|r| r.out.as_ref().ok())
        .flat_map(|o| &o.claims)
        .filter(|c| c.holds.is_none())
        .map(|c| format!("{} (Fig. {}): {}", c.id, c.figure, c.check))
        .collect();
    if !missing.is_empty() {
        bail!(
            "{} checks could not be evaluated (a run is missing or gave no finite value):\n  {}",
            missing.len(),
            missing.join("\n  ")
        );
    }
    Ok(())
}
