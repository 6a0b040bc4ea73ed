//! `sandslug paper FIG`: the paper's figures as built-in sweeps, redrawn from runs, with the
//! claims of spec §7 they bear on checked against the measured values.
//!
//! Every figure's runs are sweeps ([`crate::sweep`]) in `DIR/runs/<sweep>/`, shared between
//! the figures that use the same runs (Figs. 13–16 share `B_M`) and resumed like any sweep;
//! the figure itself goes to `DIR/<fig>/` (PNG files and `claims.md`).
//!
//! Scales (spec §8): `paper` has the paper's sizes (W = 500 D, t̄ ≤ 4000, M_s = 135 kg/m²,
//! problem C with W, H ≥ 500 D) and the paper's side-wall friction μ = 0.7; `quick` has
//! W = 50 D, t̄ ≤ 400 (600 for Fig. 5b), M_s = 10.8 kg/m² (H = 20 D/ρ̄), problem C with
//! W·H = 7200 D², and frictionless side walls (narrow columns would otherwise lose much of
//! their momentum to the walls); `tiny` is for tests only (W = 20 D, three values per axis).

pub mod claims;
pub mod data;
pub mod figs;

use crate::sweep::console::{hms, Console};
use crate::sweep::exec::Options;
use crate::sweep::file::{Mode, Sweep};
use crate::sweep::{run_sweep, Done};
use anyhow::{bail, Result};
use claims::Claim;
use data::{f, fs, s, ss, table};
use std::collections::HashMap;
use std::path::PathBuf;
use std::rc::Rc;
use std::time::Instant;

/// The figures, in order.
pub const FIGURES: [&str; 16] = [
    "5b", "7", "8a", "8b", "8c", "9a", "9b", "13", "14a", "14b", "15", "16", "17a", "17b", "19a",
    "19b",
];

/// Problem sizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// For tests: tiny columns, three values per axis. Verdicts are not meaningful.
    Tiny,
    /// Minutes per figure on 2 cores.
    Quick,
    /// The paper's sizes.
    Paper,
}

impl Scale {
    /// Parse `tiny`, `quick`, `paper`.
    pub fn parse(s: &str) -> Option<Scale> {
        match s {
            "tiny" => Some(Scale::Tiny),
            "quick" => Some(Scale::Quick),
            "paper" => Some(Scale::Paper),
            _ => None,
        }
    }

    /// The name.
    pub fn name(self) -> &'static str {
        match self {
            Scale::Tiny => "tiny",
            Scale::Quick => "quick",
            Scale::Paper => "paper",
        }
    }
}

/// Sizes and parameter lists of one scale.
#[derive(Clone, Debug)]
pub struct Sizes {
    /// The scale.
    pub scale: Scale,
    /// Problem A: W/D.
    pub a_width: f64,
    /// Problem A: end t̄.
    pub a_end: f64,
    /// Problem A: steady window in t̄.
    pub a_window: [f64; 2],
    /// Problem A: output interval in t̄.
    pub a_interval: f64,
    /// Problem A: profile times t̄.
    pub a_profiles: Vec<f64>,
    /// Fig. 7: the three profile times shown.
    pub fig7_times: [f64; 3],
    /// Fig. 5b: end t̄, window, interval.
    pub a5_end: f64,
    /// Fig. 5b steady window.
    pub a5_window: [f64; 2],
    /// Fig. 5b output interval.
    pub a5_interval: f64,
    /// Figs. 7, 8a, 9b: restitutions.
    pub a_e: Vec<f64>,
    /// Figs. 8b, 9a: relative densities.
    pub a_rho: Vec<f64>,
    /// Fig. 8c: v̄0.
    pub a_v: Vec<f64>,
    /// Figs. 9a, 9b: the two v̄0.
    pub a_v_pair: [f64; 2],
    /// Fig. 9b (P3): friction coefficients.
    pub a_mu: Vec<f64>,
    /// Problem B: W/D.
    pub b_width: f64,
    /// Problem B: M_s [kg/m²].
    pub b_ms: f64,
    /// Problem B: latest end t̂ (runs stop at steady state).
    pub b_end_t_hat: f64,
    /// Problem B: output interval t̄.
    pub b_interval: f64,
    /// Figs. 13–16: densities.
    pub b_rho: Vec<f64>,
    /// Figs. 13–16: mass ratios (inf = fixed).
    pub b_mbar: Vec<f64>,
    /// Fig. 14b: densities.
    pub b_rho_fixed: Vec<f64>,
    /// Fig. 17: v̄0.
    pub b_v: Vec<f64>,
    /// Fig. 17: mass ratios.
    pub b_v_mbar: Vec<f64>,
    /// Problem C: W·H in D².
    pub c_area: f64,
    /// Problem C: aspect ratios H/W.
    pub c_hw: Vec<f64>,
    /// Problem C: the two friction coefficients.
    pub c_mu: [f64; 2],
    /// Problem C: end t̂.
    pub c_end_t_hat: f64,
    /// Problem C: output interval t̄.
    pub c_interval: f64,
    /// Side-wall friction.
    pub walls_mu: f64,
    /// Foam FE shock width w/D.
    pub foam_w: f64,
    /// Foam FE elements, semi-infinite columns.
    pub foam_el_a: i64,
    /// Foam FE elements, finite columns.
    pub foam_el_b: i64,
}

impl Sizes {
    /// The sizes of a scale.
    pub fn of(scale: Scale) -> Sizes {
        let mbar_full = vec![0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, f64::INFINITY];
        match scale {
            Scale::Quick => Sizes {
                scale,
                a_width: 50.0,
                a_end: 400.0,
                a_window: [200.0, 400.0],
                a_interval: 5.0,
                a_profiles: vec![100.0, 200.0, 250.0, 300.0, 350.0, 400.0],
                fig7_times: [100.0, 250.0, 400.0],
                a5_end: 600.0,
                a5_window: [300.0, 600.0],
                a5_interval: 0.5,
                a_e: vec![0.3, 0.5, 0.7, 0.8, 0.9, 0.99],
                a_rho: vec![0.1, 0.2, 0.3, 0.4, 0.5],
                a_v: vec![0.152, 0.228, 0.304, 0.38, 0.456],
                a_v_pair: [0.304, 0.456],
                a_mu: vec![0.1, 0.4, 0.7],
                b_width: 50.0,
                b_ms: 10.8,
                b_end_t_hat: 4.0,
                b_interval: 1.0,
                b_rho: vec![0.1, 0.2, 0.4],
                b_mbar: mbar_full,
                b_rho_fixed: vec![0.1, 0.2, 0.3, 0.4, 0.5],
                b_v: vec![0.152, 0.228, 0.304, 0.38, 0.456],
                b_v_mbar: vec![1.0, 8.0, f64::INFINITY],
                c_area: 7200.0,
                c_hw: vec![0.25, 0.5, 1.0, 2.0, 4.0],
                c_mu: [0.7, 0.1],
                c_end_t_hat: 3.0,
                c_interval: 1.0,
                walls_mu: 0.0,
                foam_w: 2.0,
                foam_el_a: 2000,
                foam_el_b: 1000,
            },
            Scale::Paper => Sizes {
                scale,
                a_width: 500.0,
                a_end: 4000.0,
                a_window: [2000.0, 4000.0],
                a_interval: 10.0,
                a_profiles: vec![1000.0, 2000.0, 2500.0, 3000.0, 3500.0, 4000.0],
                fig7_times: [1000.0, 2000.0, 3000.0],
                a5_end: 4000.0,
                a5_window: [2000.0, 4000.0],
                a5_interval: 2.0,
                a_e: vec![0.3, 0.5, 0.7, 0.8, 0.9, 0.99],
                a_rho: vec![0.1, 0.2, 0.3, 0.4, 0.5],
                a_v: vec![0.152, 0.228, 0.304, 0.38, 0.456],
                a_v_pair: [0.304, 0.456],
                a_mu: vec![0.1, 0.4, 0.7],
                b_width: 500.0,
                b_ms: 135.0,
                b_end_t_hat: 4.0,
                b_interval: 2.0,
                b_rho: vec![0.1, 0.2, 0.4],
                b_mbar: mbar_full,
                b_rho_fixed: vec![0.1, 0.2, 0.3, 0.4, 0.5],
                b_v: vec![0.152, 0.228, 0.304, 0.38, 0.456],
                b_v_mbar: vec![1.0, 8.0, f64::INFINITY],
                c_area: 1.0e6,
                c_hw: vec![0.25, 0.5, 1.0, 2.0, 4.0],
                c_mu: [0.7, 0.1],
                c_end_t_hat: 3.0,
                c_interval: 2.0,
                walls_mu: 0.7,
                foam_w: 10.0,
                foam_el_a: 4000,
                foam_el_b: 2500,
            },
            Scale::Tiny => Sizes {
                scale,
                a_width: 20.0,
                a_end: 120.0,
                a_window: [60.0, 120.0],
                a_interval: 5.0,
                a_profiles: vec![40.0, 60.0, 80.0, 100.0, 120.0],
                fig7_times: [40.0, 80.0, 120.0],
                a5_end: 120.0,
                a5_window: [60.0, 120.0],
                a5_interval: 0.5,
                a_e: vec![0.5, 0.8, 0.99],
                a_rho: vec![0.1, 0.2, 0.4],
                a_v: vec![0.228, 0.304, 0.38],
                a_v_pair: [0.304, 0.38],
                a_mu: vec![0.1, 0.7],
                b_width: 20.0,
                b_ms: 4.32,
                b_end_t_hat: 4.0,
                b_interval: 1.0,
                b_rho: vec![0.1, 0.2, 0.4],
                b_mbar: vec![1.0, 4.0, f64::INFINITY],
                b_rho_fixed: vec![0.1, 0.3, 0.5],
                b_v: vec![0.228, 0.304, 0.38],
                b_v_mbar: vec![1.0, 8.0, f64::INFINITY],
                c_area: 900.0,
                c_hw: vec![0.5, 1.0, 2.0],
                c_mu: [0.7, 0.1],
                c_end_t_hat: 3.0,
                c_interval: 1.0,
                walls_mu: 0.0,
                foam_w: 2.0,
                foam_el_a: 400,
                foam_el_b: 300,
            },
        }
    }

    /// H/D of a problem-B column of density ρ̄.
    pub fn b_height(&self, rho: f64) -> f64 {
        self.b_ms / (rho * 2700.0 * 200e-6)
    }

    /// (W/D, H/D) of a problem-C column of aspect ratio H/W.
    pub fn c_dims(&self, hw: f64) -> (f64, f64) {
        let w = (self.c_area / hw).sqrt();
        ((w * 10.0).round() / 10.0, (w * hw * 10.0).round() / 10.0)
    }

    fn walls(&self) -> String {
        if self.walls_mu == 0.0 {
            "frictionless side walls".into()
        } else {
            format!("side walls with μ = {}", self.walls_mu)
        }
    }

    /// One-line caption of a PNG for problem `p` ("A", "B", "C").
    pub fn short(&self, p: &str) -> String {
        match p {
            "A" => format!(
                "{} scale: problem A, W = {} D, t̄ ≤ {}, {}",
                self.scale.name(),
                self.a_width,
                self.a_end,
                self.walls()
            ),
            "A5" => format!(
                "{} scale: problem A, W = {} D, t̄ ≤ {}, {}",
                self.scale.name(),
                self.a_width,
                self.a5_end,
                self.walls()
            ),
            "B" => format!(
                "{} scale: problem B, W = {} D, M_s = {} kg/m² (H = {:.0} D at ρ̄ = 0.2), {}",
                self.scale.name(),
                self.b_width,
                self.b_ms,
                self.b_height(0.2),
                self.walls()
            ),
            _ => format!(
                "{} scale: problem C, ρ̄ = 0.4, W·H = {} D²",
                self.scale.name(),
                self.c_area
            ),
        }
    }

    /// Caption text of problem A runs ending at `end`.
    pub fn a_caption(&self, end: f64, window: [f64; 2]) -> String {
        format!(
            "{} scale: problem A, W = {} D, semi-infinite column, t̄ ≤ {end}, p̄_ss over {} ≤ t̄ ≤ {}, {}, seed 1; foam FE {} elements, w = {} D",
            self.scale.name(),
            self.a_width,
            window[0],
            window[1],
            self.walls(),
            self.foam_el_a,
            self.foam_w
        )
    }

    /// Caption text of problem B runs.
    pub fn b_caption(&self) -> String {
        format!(
            "{} scale: problem B, W = {} D, M_s = {} kg/m² (H = {:.0} D at ρ̄ = 0.2), to steady state (t̂ ≤ {}), {}, seed 1; foam FE {} elements, w = {} D",
            self.scale.name(),
            self.b_width,
            self.b_ms,
            self.b_height(0.2),
            self.b_end_t_hat,
            self.walls(),
            self.foam_el_b,
            self.foam_w
        )
    }

    /// Caption text of problem C runs.
    pub fn c_caption(&self) -> String {
        let (w4, h4) = self.c_dims(*self.c_hw.last().unwrap_or(&1.0));
        format!(
            "{} scale: problem C, ρ̄ = 0.4, W·H = {} D² (H/W = {}: W = {w4} D, H = {h4} D), t̂ ≤ {}, seed 1; constrained limit with {}",
            self.scale.name(),
            self.c_area,
            self.c_hw.last().unwrap_or(&1.0),
            self.c_end_t_hat,
            self.walls()
        )
    }

    fn foam(&self, elements: i64) -> Vec<(&'static str, toml::Value)> {
        vec![
            ("foam.elements", toml::Value::Integer(elements)),
            ("foam.shock_width_D", f(self.foam_w)),
        ]
    }

    /// Base case of problem A.
    pub fn a_base(&self, end: f64, window: [f64; 2], interval: f64) -> toml::Table {
        let mut pairs = vec![
            ("column.relative_density", f(0.2)),
            ("column.normalised_velocity", f(0.304)),
            ("column.width", f(self.a_width)),
            ("column.height", s("semi-infinite")),
            ("side_walls.friction", f(self.walls_mu)),
            ("run.end_t_bar", f(end)),
            ("run.steady_window_t_bar", toml::Value::Array(fs(&window))),
            ("run.output_interval_t_bar", f(interval)),
            (
                "run.profile_times_t_bar",
                toml::Value::Array(fs(&self
                    .a_profiles
                    .iter()
                    .copied()
                    .filter(|&t| t <= end)
                    .collect::<Vec<_>>())),
            ),
        ];
        pairs.extend(self.foam(self.foam_el_a));
        table(&pairs)
    }

    /// Base case of problem B (free target set by the mass-ratio axis).
    pub fn b_base(&self) -> toml::Table {
        let mut pairs = vec![
            ("column.relative_density", f(0.2)),
            ("column.normalised_velocity", f(0.304)),
            ("column.width", f(self.b_width)),
            ("column.areal_mass", f(self.b_ms)),
            ("side_walls.friction", f(self.walls_mu)),
            ("run.end", s("steady")),
            ("run.end_t_hat", f(self.b_end_t_hat)),
            ("run.output_interval_t_bar", f(self.b_interval)),
        ];
        pairs.extend(self.foam(self.foam_el_b));
        table(&pairs)
    }

    /// Base case of problem C with friction μ.
    pub fn c_base(&self, sides: &str) -> toml::Table {
        table(&[
            ("column.relative_density", f(0.4)),
            ("column.normalised_velocity", f(0.304)),
            ("column.sides", s(sides)),
            ("side_walls.friction", f(self.walls_mu)),
            ("run.end_t_hat", f(self.c_end_t_hat)),
            ("run.output_interval_t_bar", f(self.c_interval)),
        ])
    }

    /// A built-in sweep by name.
    pub fn sweep(&self, name: &str) -> Option<Sweep> {
        let models3 = ss(&["dem", "foam-fe", "foam-analytic"]);
        let models2 = ss(&["dem", "foam-fe"]);
        let sw = match name {
            "A_5b" => data::sweep(
                name,
                self.a_base(self.a5_end, self.a5_window, self.a5_interval),
                Mode::Grid,
                vec![("model.kind", models3)],
            ),
            "A_e" => data::sweep(
                name,
                self.a_base(self.a_end, self.a_window, self.a_interval),
                Mode::Grid,
                vec![
                    ("column.normalised_velocity", fs(&self.a_v_pair)),
                    ("particles.restitution", fs(&self.a_e)),
                ],
            ),
            "A_mu" => data::sweep(
                name,
                self.a_base(self.a_end, self.a_window, self.a_interval),
                Mode::Grid,
                vec![("particles.friction", fs(&self.a_mu))],
            ),
            "A_rho" => data::sweep(
                name,
                self.a_base(self.a_end, self.a_window, self.a_interval),
                Mode::Grid,
                vec![
                    ("column.normalised_velocity", fs(&self.a_v_pair)),
                    ("column.relative_density", fs(&self.a_rho)),
                    ("model.kind", models3),
                ],
            ),
            "A_v" => data::sweep(
                name,
                self.a_base(self.a_end, self.a_window, self.a_interval),
                Mode::Grid,
                vec![("column.normalised_velocity", fs(&self.a_v))],
            ),
            "B_M" => data::sweep(
                name,
                self.b_base(),
                Mode::Grid,
                vec![
                    ("column.relative_density", fs(&self.b_rho)),
                    ("target.mass_ratio", fs(&self.b_mbar)),
                    ("model.kind", models2.clone()),
                ],
            ),
            "B_fixed" => data::sweep(
                name,
                self.b_base(),
                Mode::Grid,
                vec![
                    ("column.relative_density", fs(&self.b_rho_fixed)),
                    ("target.mass_ratio", fs(&[f64::INFINITY])),
                    ("model.kind", models2),
                ],
            ),
            "B_v" => data::sweep(
                name,
                self.b_base(),
                Mode::Grid,
                vec![
                    ("column.relative_density", fs(&[0.1, 0.4])),
                    ("target.mass_ratio", fs(&self.b_v_mbar)),
                    ("column.normalised_velocity", fs(&self.b_v)),
                    ("model.kind", models2),
                ],
            ),
            "B_props" => {
                let mut b = self.b_base();
                crate::sweep::file::apply_axis_value(&mut b, "target.mass_ratio", &f(4.0)).ok()?;
                data::sweep(
                    name,
                    b,
                    Mode::Zip,
                    vec![
                        ("column.seed", ints(&[1, 2, 3, 1, 1, 1, 1, 1])),
                        (
                            "particles.restitution",
                            fs(&[0.8, 0.8, 0.8, 0.5, 0.99, 0.8, 0.8, 0.8]),
                        ),
                        (
                            "particles.friction",
                            fs(&[0.7, 0.7, 0.7, 0.7, 0.7, 0.1, 0.7, 0.7]),
                        ),
                        (
                            "particles.thickness",
                            fs(&[1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 0.5e-3, 2e-3]),
                        ),
                    ],
                )
            }
            "C_walls" => {
                let (w, h) = self.c_dims(1.0);
                let mut b = self.c_base("walls");
                crate::sweep::file::apply_axis_value(&mut b, "column.width", &f(w)).ok()?;
                crate::sweep::file::apply_axis_value(&mut b, "column.height", &f(h)).ok()?;
                data::sweep(
                    name,
                    b,
                    Mode::Grid,
                    vec![("particles.friction", fs(&self.c_mu))],
                )
            }
            _ => {
                let mu: f64 = name.strip_prefix("C_open_mu")?.parse().ok()?;
                let dims: Vec<(f64, f64)> = self.c_hw.iter().map(|&r| self.c_dims(r)).collect();
                let mut b = self.c_base("open");
                crate::sweep::file::apply_axis_value(&mut b, "particles.friction", &f(mu)).ok()?;
                data::sweep(
                    name,
                    b,
                    Mode::Zip,
                    vec![
                        (
                            "column.width",
                            fs(&dims.iter().map(|d| d.0).collect::<Vec<_>>()),
                        ),
                        (
                            "column.height",
                            fs(&dims.iter().map(|d| d.1).collect::<Vec<_>>()),
                        ),
                    ],
                )
            }
        };
        Some(sw)
    }
}

fn ints(xs: &[i64]) -> Vec<toml::Value> {
    xs.iter().map(|&x| toml::Value::Integer(x)).collect()
}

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
    /// Sweeps used.
    pub runs: Vec<String>,
}

/// The state shared by the figures of one invocation.
pub struct Ctx<'a> {
    /// Sizes.
    pub z: Sizes,
    /// Output folder.
    pub out: PathBuf,
    opts: Options,
    console: &'a Console,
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
        for c in &mut o.claims {
            c.figure = fig.to_string();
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

/// `paper --dry-run`: validate every run of the figures and print their number and cost.
fn plan(figs: &[&str], scale: Scale) -> Result<()> {
    let z = Sizes::of(scale);
    let mut seen: Vec<String> = vec![];
    let (mut total_pts, mut total_cost) = (0, 0.0);
    println!("{} scale", scale.name());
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
            let pts = sw.points()?;
            n += pts.len();
            cost += pts.iter().map(|p| p.cost).sum::<f64>();
        }
        println!("| {f} | {n} | {cost:.2e} | {} |", names.join(", "));
        total_pts += n;
        total_cost += cost;
    }
    println!("in all: {total_pts} runs, {total_cost:.2e} discs × steps");
    Ok(())
}

/// `sandslug paper`.
pub fn command(
    fig: &str,
    scale: &str,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    threads: Option<usize>,
    dry_run: bool,
) -> Result<()> {
    let Some(scale) = Scale::parse(scale) else {
        return Err(crate::config::InputError::Set {
            arg: format!("--scale {scale}"),
            message: "allowed: quick, paper, tiny".into(),
        }
        .into());
    };
    let figs: Vec<&str> = if fig == "all" {
        FIGURES.to_vec()
    } else if let Some(f) = FIGURES.iter().find(|f| **f == fig) {
        vec![*f]
    } else {
        return Err(crate::config::InputError::Set {
            arg: format!("paper {fig}"),
            message: format!("no such figure; allowed: {}, all", FIGURES.join(", ")),
        }
        .into());
    };
    if jobs == Some(0) || threads == Some(0) {
        return Err(crate::config::InputError::Set {
            arg: "--jobs/--threads 0".into(),
            message: "give at least 1".into(),
        }
        .into());
    }
    if dry_run {
        return plan(&figs, scale);
    }
    let out = out.unwrap_or_else(|| PathBuf::from(format!("out/paper-{}", scale.name())));
    // Many small runs: by default one point per core.
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = threads.unwrap_or(cores);
    let opts = Options::new(Some(jobs.unwrap_or(threads)), Some(threads), None);
    std::fs::create_dir_all(&out)
        .map_err(|e| anyhow::anyhow!("cannot create the output folder {}: {e}", out.display()))?;
    let console = Console::start(&out.join("paper.log"));
    let mut ctx = Ctx {
        z: Sizes::of(scale),
        out: out.clone(),
        opts,
        console: &console,
        cache: HashMap::new(),
        asked: vec![],
    };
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
    Ok(())
}
