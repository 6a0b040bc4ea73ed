//! The case file: every key of the public interface with the paper's reference value as default
//! (docs/physics.md §3 table and §4), and its validation into [`Case`].
//!
//! The CLI parses TOML text into [`CaseFile`] (unknown keys are hard errors through
//! `deny_unknown_fields`), applies `--set` overrides, then calls [`CaseFile::validate`]. The
//! resolved file (every default filled in) is what `case.toml` records. The checks, one per
//! section, are in `validate.rs`.

use serde::{Deserialize, Serialize};

/// `[particles]`: the discs and their contact law.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ParticlesFile {
    /// Diameter D [m].
    pub diameter: f64,
    /// Out-of-plane thickness b [m].
    pub thickness: f64,
    /// Solid density ρ_s [kg/m³].
    pub density: f64,
    /// Normal contact stiffness K_n [N/m].
    pub stiffness: f64,
    /// K_s/K_n.
    pub stiffness_ratio: f64,
    /// Disc–disc coefficient of restitution e.
    pub restitution: f64,
    /// Disc–disc friction coefficient μ.
    pub friction: f64,
}

impl Default for ParticlesFile {
    fn default() -> Self {
        ParticlesFile {
            diameter: 200e-6,
            thickness: 1e-3,
            density: 2700.0,
            stiffness: 7.3e6,
            stiffness_ratio: 2.0 / 7.0,
            restitution: 0.8,
            friction: 0.7,
        }
    }
}

/// Column height: a number of diameters or `"semi-infinite"`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum HeightFile {
    /// H/D.
    Diameters(f64),
    /// `"semi-infinite"`.
    Word(String),
}

/// Lateral boundary of the column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sides {
    /// Rigid side walls at x1 = 0, W.
    Walls,
    /// Periodic in x1 with period W.
    Periodic,
    /// No lateral constraint (problem C).
    Open,
}

/// `[column]`: the sand column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ColumnFile {
    /// Relative density ρ̄ (area fraction of discs).
    pub relative_density: f64,
    /// Impact velocity v0 [m/s]; give this or `normalised_velocity`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity: Option<f64>,
    /// v̄0 = v0/sqrt(K_n/(ρ_s b)) (Eq. 11).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub normalised_velocity: Option<f64>,
    /// W/D.
    pub width: f64,
    /// H/D or "semi-infinite"; give this or `areal_mass`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub height: Option<HeightFile>,
    /// M_s = ρ̄ρ_sH [kg/m²], instead of `height`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub areal_mass: Option<f64>,
    /// Seed of the packing generator.
    pub seed: u64,
    /// Initial positions from a file (LAMMPS data `.data`/`.lmp` or CSV `x,y`), relative to the
    /// case file's folder.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial: Option<String>,
    /// "walls", "periodic" or "open".
    pub sides: Sides,
}

impl Default for ColumnFile {
    fn default() -> Self {
        ColumnFile {
            relative_density: 0.2,
            velocity: None,
            normalised_velocity: None,
            width: 500.0,
            height: None,
            areal_mass: None,
            seed: 1,
            initial: None,
            sides: Sides::Walls,
        }
    }
}

/// `[side_walls]` and the surface part of `[target]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WallFile {
    /// Disc–wall coefficient of restitution.
    pub restitution: f64,
    /// Disc–wall friction coefficient.
    pub friction: f64,
}

impl Default for WallFile {
    fn default() -> Self {
        WallFile {
            restitution: 0.8,
            friction: 0.7,
        }
    }
}

/// Target kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TargetKindFile {
    /// Fixed rigid target (problems A and C).
    Fixed,
    /// Free rigid target of areal mass M_t (problem B).
    Free,
    /// A sandwich structure: front face, crushable core (`[core]`), back face free or
    /// supported (docs/physics.md §10).
    Sandwich,
}

/// What holds a sandwich's back face.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BackFile {
    /// Nothing.
    Free,
    /// A rigid support behind the back face.
    Supported,
}

/// `[core]`: a sandwich target's crushable core (docs/physics.md §10).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CoreFile {
    /// h_c [m].
    pub thickness: f64,
    /// ρ_c [kg/m³].
    pub density: f64,
    /// σ_c [Pa].
    pub crush_stress: f64,
    /// ε_D,c.
    pub densification_strain: f64,
    /// E_c [Pa].
    pub modulus: f64,
    /// 1D elements of the core.
    pub elements: usize,
}

impl Default for CoreFile {
    fn default() -> Self {
        CoreFile {
            thickness: 0.01,
            density: 100.0,
            crush_stress: 2.0e6,
            densification_strain: 0.8,
            modulus: 1.0e9,
            elements: 200,
        }
    }
}

/// `[target]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TargetFile {
    /// "fixed" or "free".
    pub kind: TargetKindFile,
    /// Disc–target restitution.
    pub restitution: f64,
    /// Disc–target friction.
    pub friction: f64,
    /// M̄ = M_t/M_s (Eq. 19b), free targets.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mass_ratio: Option<f64>,
    /// M_t [kg/m²], free targets.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub areal_mass: Option<f64>,
    /// m_f [kg/m²], sandwich targets.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub front_areal_mass: Option<f64>,
    /// m_b [kg/m²], sandwich targets.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub back_areal_mass: Option<f64>,
    /// "free" or "supported", sandwich targets.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub back: Option<BackFile>,
}

impl Default for TargetFile {
    fn default() -> Self {
        TargetFile {
            kind: TargetKindFile::Fixed,
            restitution: 0.8,
            friction: 0.7,
            mass_ratio: None,
            areal_mass: None,
            front_areal_mass: None,
            back_areal_mass: None,
            back: None,
        }
    }
}

/// How a run ends.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EndFile {
    /// At `end_t_bar` (or `end_t_hat`).
    Time,
    /// At steady state (see [`crate::run`]), at the latest at the end time.
    Steady,
}

/// `[run]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RunFile {
    /// End time t̄ = t v0/D (Eq. 10b).
    pub end_t_bar: f64,
    /// End time t̂ = t v0/H (Eq. 19a), instead of `end_t_bar` (finite columns).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub end_t_hat: Option<f64>,
    /// "time" or "steady".
    pub end: EndFile,
    /// Δt/t_c (disc–disc collision time, Eq. 5).
    pub dt_fraction: f64,
    /// Output interval in t̄.
    pub output_interval_t_bar: f64,
    /// Window [a, b] of t̄ over which p̄_ss is averaged.
    pub steady_window_t_bar: [f64; 2],
    /// Times t̄ of the strip velocity profiles (empty: every few t̄ across the steady window and
    /// four before it, see [`default_profile_times`]).
    pub profile_times_t_bar: Vec<f64>,
    /// Neighbour skin in D (pairs of quiet discs: the compacted sand).
    pub skin: f64,
    /// Neighbour skin in D of pairs with a mobile disc (the free stream and the shock), from
    /// `skin` to 1 + 2·`skin`; equal to `skin`: one skin for every pair.
    pub skin_mobile: f64,
    /// A disc is mobile at a rebuild when its speed relative to the mean velocity of the
    /// disturbed sand exceeds this fraction of the free stream's relative speed (tuning only: any
    /// value gives the same contacts).
    pub mobile_speed: f64,
    /// Every disc within this depth in D below the top of the disturbed sand near it (within
    /// this distance across) is mobile (the agitated sand behind the shock front; tuning only,
    /// like `mobile_speed`).
    pub mobile_depth: f64,
    /// Write `checkpoint.bin` every this much t̄ (default: every 5 minutes of wall time).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub checkpoint_every_t_bar: Option<f64>,
    /// Times t̄ of particle snapshots (PNG, `.vtu`, LAMMPS dump); empty: none.
    pub snapshot_times_t_bar: Vec<f64>,
}

impl Default for RunFile {
    fn default() -> Self {
        RunFile {
            end_t_bar: 4000.0,
            end_t_hat: None,
            end: EndFile::Time,
            dt_fraction: 0.1,
            output_interval_t_bar: 10.0,
            steady_window_t_bar: [2000.0, 4000.0],
            profile_times_t_bar: vec![],
            skin: 0.5,
            skin_mobile: 1.5,
            mobile_speed: dem::neighbor::MOBILE_SPEED,
            mobile_depth: dem::neighbor::MOBILE_DEPTH,
            checkpoint_every_t_bar: None,
            snapshot_times_t_bar: vec![],
        }
    }
}

/// Which model a case runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ModelKind {
    /// The discrete element model (the `dem` engine).
    #[default]
    #[serde(rename = "dem")]
    Dem,
    /// The 1D finite element foam model of Appendix A.
    #[serde(rename = "foam-fe")]
    FoamFe,
    /// The foam closed forms: Eq. (15) for a fixed target, the plastic-collision ODE
    /// (Eqs. 21a–c) for a free one.
    #[serde(rename = "foam-analytic")]
    FoamAnalytic,
}

impl ModelKind {
    /// The name used in case files and `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Dem => "dem",
            ModelKind::FoamFe => "foam-fe",
            ModelKind::FoamAnalytic => "foam-analytic",
        }
    }

    /// Every model, in the order `sandslug compare` runs them.
    pub const ALL: [ModelKind; 3] = [ModelKind::Dem, ModelKind::FoamFe, ModelKind::FoamAnalytic];
}

/// `[model]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ModelFile {
    /// "dem", "foam-fe" or "foam-analytic".
    pub kind: ModelKind,
}

/// `[foam]`: the foam analogue (paper §3.5, Appendix A); used by the foam models and by the
/// foam curves drawn beside DEM results.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FoamFile {
    /// ρ̄_max of Eq. (12): ε_D = 1 − ρ̄/ρ̄_max.
    pub rho_max: f64,
    /// Shock width w/D that sets the FE viscosity (Eq. A6).
    #[serde(rename = "shock_width_D")]
    pub shock_width_d: f64,
    /// Number of finite elements of the foam column.
    pub elements: usize,
    /// Factor on the modulus E of Eq. (16) (large values approach a rigid-locking foam).
    pub modulus_scale: f64,
}

impl Default for FoamFile {
    fn default() -> Self {
        FoamFile {
            rho_max: 0.9,
            shock_width_d: 10.0,
            elements: 2000,
            modulus_scale: 1.0,
        }
    }
}

/// The whole case file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CaseFile {
    /// `[particles]`.
    pub particles: ParticlesFile,
    /// `[column]`.
    pub column: ColumnFile,
    /// `[side_walls]`.
    pub side_walls: WallFile,
    /// `[target]`.
    pub target: TargetFile,
    /// `[run]`.
    pub run: RunFile,
    /// `[model]`.
    pub model: ModelFile,
    /// `[foam]`.
    pub foam: FoamFile,
    /// `[core]`, with `target.kind = "sandwich"` only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub core: Option<CoreFile>,
}

/// Height of a validated column.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Height {
    /// H [m].
    Finite(f64),
    /// Long enough that the compaction front never reaches the top before the end.
    SemiInfinite,
}

/// Target of a validated case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TargetSpec {
    /// Fixed.
    Fixed,
    /// Free, areal mass M_t [kg/m²].
    Free {
        /// M_t [kg/m²].
        areal_mass: f64,
    },
    /// A sandwich structure (docs/physics.md §10).
    Sandwich(foam::sandwich::SandwichSpec),
}

/// A validated case: SI units, every derived value resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// The resolved file (every default filled in).
    pub file: CaseFile,
    /// D [m].
    pub diameter: f64,
    /// b [m].
    pub thickness: f64,
    /// ρ_s [kg/m³].
    pub density: f64,
    /// K_n [N/m].
    pub kn: f64,
    /// K_s [N/m].
    pub ks: f64,
    /// ρ̄.
    pub rel_density: f64,
    /// v0 [m/s].
    pub v0: f64,
    /// W [m].
    pub width: f64,
    /// Column height.
    pub height: Height,
    /// Lateral boundary.
    pub sides: Sides,
    /// Target.
    pub target: TargetSpec,
    /// End time [s].
    pub end_time: f64,
    /// Stop at steady state.
    pub end_steady: bool,
    /// Output interval [s].
    pub output_interval: f64,
    /// Profile times [s].
    pub profile_times: Vec<f64>,
    /// Snapshot times [s], ascending.
    pub snapshot_times: Vec<f64>,
    /// The model to run.
    pub model: ModelKind,
}

/// Profiles in the steady window by default: at most this many intervals across it…
pub const WINDOW_PROFILE_INTERVALS: usize = 60;
/// …and no closer than this in t̄: in 5 t̄ the incoming sand moves 5 D relative to the target
/// and the front a further ~1.5 D, so the discs of a shock a few D wide are renewed between
/// profiles and their widths are close to independent (docs/physics.md §5.3).
pub const MIN_PROFILE_SPACING_T_BAR: f64 = 5.0;
/// Profiles before the steady window by default (for the figure of the shock's development).
pub const PRE_WINDOW_PROFILES: usize = 4;

/// The profile times t̄ when `run.profile_times_t_bar` is empty, for a run ending at
/// `end_t_bar` with steady window `window` = [a, b]: [`PRE_WINDOW_PROFILES`] times k·a/5
/// before the window (k = 1…4), then a + j·(b' − a)/m, j = 0…m, across the window cut at the
/// end (b' = min(b, end)), with m = [`WINDOW_PROFILE_INTERVALS`] or fewer so that the
/// spacing is at least [`MIN_PROFILE_SPACING_T_BAR`] (m ≥ 1). A run that ends before its
/// window starts takes 10 evenly spaced times, k/10 of the end. Times are rounded to ten
/// significant digits, except the window's end and the run's end, which are kept exactly.
pub fn default_profile_times(end_t_bar: f64, window: [f64; 2]) -> Vec<f64> {
    let round = |t: f64| format!("{t:.9e}").parse::<f64>().unwrap_or(t);
    let (a, b) = (window[0], window[1].min(end_t_bar));
    if a.is_nan() || b.is_nan() || a >= b {
        // k/10 of the end (the last one exactly the end).
        return (1..=10)
            .map(|k| {
                if k == 10 {
                    end_t_bar
                } else {
                    round(end_t_bar * k as f64 / 10.0)
                }
            })
            .collect();
    }
    let pre = (1..=PRE_WINDOW_PROFILES)
        .map(|k| round(a * k as f64 / (PRE_WINDOW_PROFILES + 1) as f64))
        .filter(|&t| t > 0.0);
    let m =
        (((b - a) / MIN_PROFILE_SPACING_T_BAR).floor() as usize).clamp(1, WINDOW_PROFILE_INTERVALS);
    let inside = (0..=m).map(|j| {
        if j == m {
            b
        } else {
            round(a + (b - a) * j as f64 / m as f64)
        }
    });
    pre.chain(inside).collect()
}

impl CaseFile {
    /// v̄0 normalisation sqrt(K_n/(ρ_s b)) [m/s] (Eq. 11).
    pub fn velocity_scale(&self) -> f64 {
        let p = &self.particles;
        (p.stiffness / (p.density * p.thickness)).sqrt()
    }
}

impl Case {
    /// Densification strain ε_D = 1 − ρ̄/ρ̄_max (Eq. 12), ρ̄_max = `foam.rho_max` (0.9).
    pub fn eps_d(&self) -> f64 {
        1.0 - self.rel_density / self.file.foam.rho_max
    }

    /// Height of the column that is simulated [m]: H, or for a semi-infinite column the length
    /// the compaction front (moving at v0/ε_D through undeformed sand) cannot cross before the
    /// end, with a 25% margin for a less dense compacted zone and 20 D more.
    pub fn simulated_height(&self) -> f64 {
        match self.height {
            Height::Finite(h) => h,
            // ε_D with the paper's ρ̄_max = 0.9: the discrete column's front speed does not
            // depend on the foam setting.
            Height::SemiInfinite => {
                1.25 * self.v0 * self.end_time / (1.0 - self.rel_density / 0.9)
                    + 20.0 * self.diameter
            }
        }
    }

    /// Disc mass m_p [kg].
    pub fn disc_mass(&self) -> f64 {
        self.density * std::f64::consts::FRAC_PI_4 * self.diameter * self.diameter * self.thickness
    }

    /// Nominal areal mass of the column ρ̄ρ_sH [kg/m²] (None for a semi-infinite column).
    pub fn areal_mass(&self) -> Option<f64> {
        match self.height {
            Height::Finite(h) => Some(self.rel_density * self.density * h),
            Height::SemiInfinite => None,
        }
    }

    /// The time unit D/v0 of t̄ [s].
    pub fn t_bar_unit(&self) -> f64 {
        self.diameter / self.v0
    }
}
