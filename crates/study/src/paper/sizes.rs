//! The three scales of `sandslug paper` (docs/physics.md §8): the problem sizes and parameter lists of
//! each, and the captions that state them.

/// Problem sizes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// For tests: tiny columns, three values per axis. Verdicts are not meaningful.
    Tiny,
    /// Minutes per figure on 2 cores.
    Quick,
    /// The quick scale with the paper's side walls (μ = 0.7 instead of frictionless): the
    /// checks that rest on wall friction judged in the paper's configuration.
    QuickWalls,
    /// The paper's sizes.
    Paper,
}

impl Scale {
    /// Parse `tiny`, `quick`, `paper`.
    pub fn parse(s: &str) -> Option<Scale> {
        match s {
            "tiny" => Some(Scale::Tiny),
            "quick" => Some(Scale::Quick),
            "quick-walls" => Some(Scale::QuickWalls),
            "paper" => Some(Scale::Paper),
            _ => None,
        }
    }

    /// The name.
    pub fn name(self) -> &'static str {
        match self {
            Scale::Tiny => "tiny",
            Scale::Quick => "quick",
            Scale::QuickWalls => "quick-walls",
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
    /// Figs. 7, 8a–c (the shock width): end t̄ of their problem-A runs. The width is steady
    /// long before the pressure (the width series at W = 500 D settles by t̄ = 200), so at
    /// paper scale these runs stop at t̄ = 400 instead of the pressure runs' 4000.
    pub w_end: f64,
    /// Figs. 7, 8a–c: steady window in t̄ (the width is averaged over its profiles).
    pub w_window: [f64; 2],
    /// Figs. 7, 8a–c: output interval in t̄.
    pub w_interval: f64,
    /// Fig. 7: the three profile times shown (taken from the default profile times,
    /// docs/physics.md §5.3, which every problem-A run of `paper` records).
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
        let quick = Sizes {
            scale: Scale::Quick,
            a_width: 50.0,
            a_end: 400.0,
            a_window: [200.0, 400.0],
            a_interval: 5.0,
            w_end: 400.0,
            w_window: [200.0, 400.0],
            w_interval: 5.0,
            fig7_times: [120.0, 260.0, 400.0],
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
            b_mbar: vec![0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, f64::INFINITY],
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
        };
        match scale {
            Scale::Quick => quick,
            Scale::QuickWalls => Sizes {
                scale,
                walls_mu: 0.7,
                ..quick
            },
            // The paper's sizes, output intervals and side-wall friction; the parameter lists
            // (and the end times in t̂) are those of the quick scale.
            Scale::Paper => Sizes {
                scale,
                a_width: 500.0,
                a_end: 4000.0,
                a_window: [2000.0, 4000.0],
                a_interval: 10.0,
                a5_end: 4000.0,
                a5_window: [2000.0, 4000.0],
                a5_interval: 2.0,
                b_width: 500.0,
                b_ms: 135.0,
                b_interval: 2.0,
                c_area: 1.0e6,
                c_interval: 2.0,
                walls_mu: 0.7,
                foam_w: 10.0,
                foam_el_a: 4000,
                foam_el_b: 2500,
                ..quick
            },
            // Small columns and three values per axis; intervals, end times in t̂, side walls,
            // foam shock width and the lists not given here as at the quick scale.
            Scale::Tiny => Sizes {
                scale,
                a_width: 20.0,
                a_end: 120.0,
                a_window: [60.0, 120.0],
                w_end: 120.0,
                w_window: [60.0, 120.0],
                fig7_times: [36.0, 80.0, 120.0],
                a5_end: 120.0,
                a5_window: [60.0, 120.0],
                a_e: vec![0.5, 0.8, 0.99],
                a_rho: vec![0.1, 0.2, 0.4],
                a_v: vec![0.228, 0.304, 0.38],
                a_v_pair: [0.304, 0.38],
                a_mu: vec![0.1, 0.7],
                b_width: 20.0,
                b_ms: 4.32,
                b_mbar: vec![1.0, 4.0, f64::INFINITY],
                b_rho_fixed: vec![0.1, 0.3, 0.5],
                b_v: vec![0.228, 0.304, 0.38],
                c_area: 900.0,
                c_hw: vec![0.5, 1.0, 2.0],
                foam_el_a: 400,
                foam_el_b: 300,
                ..quick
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

    /// What a figure's checks rest on, for each row of the claims tables: the scale, the width
    /// and the side walls of problem `p` ("A", "B"; "C" has no side walls).
    pub fn basis(&self, p: &str) -> String {
        match p {
            "A" => format!(
                "{}, W = {} D, {}",
                self.scale.name(),
                self.a_width,
                self.walls()
            ),
            "B" => format!(
                "{}, W = {} D, {}",
                self.scale.name(),
                self.b_width,
                self.walls()
            ),
            _ => format!(
                "{}, unconstrained column of area {} D², no side walls",
                self.scale.name(),
                self.c_area
            ),
        }
    }

    /// The sweep of Figs. 7 and 8a–c along problem A's axis `axis` (`e`, `rho`, `v`): the
    /// pressure runs `A_<axis>` where they are also the shock runs (the same end, window and
    /// interval), else their own `A_<axis>_w`.
    pub fn shock_sweep(&self, axis: &str) -> String {
        if self.w_end == self.a_end
            && self.w_window == self.a_window
            && self.w_interval == self.a_interval
        {
            format!("A_{axis}")
        } else {
            format!("A_{axis}_w")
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
            "Aw" => format!(
                "{} scale: problem A, W = {} D, t̄ ≤ {}, {}",
                self.scale.name(),
                self.a_width,
                self.w_end,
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
}
