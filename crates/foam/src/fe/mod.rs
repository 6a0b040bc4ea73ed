//! One-dimensional Lagrangian finite-element model of the foam analogue (paper Appendix A,
//! docs/physics.md §6), for a fixed or free rigid target, and ([`sandwich`]) for a sandwich
//! structure.
//!
//! # Model
//! * **Kinematics.** A column of N two-node linear elements of equal reference length
//!   h = L/N in uniaxial strain, lumped masses ρ_m h (interior nodes) and ρ_m h/2 (ends),
//!   ρ_m = ρ̄ρ_s. The strain of an element is the nominal (engineering) compressive strain
//!   ε = 1 − ℓ/h, ℓ its current length; stresses are compressive-positive and, in uniaxial
//!   strain with ν = ν_p = 0, nominal and true stress coincide.
//! * **Constitutive law** (Deshpande–Fleck foam reduced to 1D, Eqs. A1–A6): with
//!   ν = ν_p = 0 the equivalent stress is σ̂ = |σ|. Elastic σ = E(ε − ε^p) with
//!   E = modulus_scale × 3√3 K_n/(4b) (Eq. 16); over-stress viscoplasticity
//!   |σ| = σ_c + η|ε̇^p| (Eq. A3) with σ_c = σ_pl = plateau_fraction·ρ_m v0² (Eq. A5, the
//!   paper's plateau_fraction = 1/100) and η = w ρ_m v0/ε_D from the chosen shock width w
//!   (Eq. A6; default w = 10 D). Plastic flow stops for good once the plastic strain
//!   reaches the lock-up value (Eq. A5): ε^p = ε_D in nominal strain, i.e. the logarithmic
//!   plastic strain −ln(1 − ε^p) reaches −ln(1 − ε_D); after that only elastic strain.
//!   The elastic law is linear in *nominal* strain so that the steady state obeys Eq. (14),
//!   ε_L = ε_D + p/E, exactly as assumed by Eqs. (13)–(15) and by Appendix A's Eqs.
//!   (A7)–(A13), which are written in Lagrangian (nominal) form. (A Hencky law in
//!   logarithmic elastic strain would give ε_L = 1 − (1 − ε_D)e^(−p/E) instead, a relative
//!   change of O(p/E), 20% of the elastic strain at ρ̄ = 0.5, v̄0 = 0.6.)
//! * **Bulk viscosity of locked elements.** A locked element is purely elastic, so the
//!   sudden stop of its compression at lock-up launches element-scale elastic ringing that
//!   nothing would damp. As in explicit FE codes, locked elements carry a linear bulk
//!   viscosity σ_bv = b1 ρ_m c_L h ε̇ (`bulk_viscosity` b1, default 0.06), which damps the
//!   highest mesh mode at a fraction b1 of critical and the long-wave elastic rebound of
//!   the column only by O(b1 h/L). Set b1 = 0 for the bare model of Eq. (A5).
//! * **Time integration.** Explicit central differences (leapfrog) with a constant step; the
//!   over-stress law is integrated per element by backward Euler (see
//!   `solver::ElementLaw::stress`), so it needs no time-step restriction of its own.
//! * **Stable time step.**
//!   **Δt = courant × (h/c_L) × (sqrt(1 + b1²) − b1)**, c_L = sqrt(E/ρ_m).
//!   - *Elastic limit:* h/c_L = 2/ω_max (ω_max = 2c_L/h for lumped masses), with c_L the
//!     Lagrangian elastic wave speed of the densified foam. It is the same in loose and
//!     densified foam because the modulus is the same (in the current configuration the
//!     densified foam has wave speed c_L(1 − ε) and element length h(1 − ε), so the ratio
//!     is unchanged).
//!   - *Viscous limits:* the bulk viscosity of locked elements (explicit, velocities of the
//!     previous half step) gives the classical factor sqrt(1 + ξ²) − ξ with ξ = b1 the
//!     damping ratio of the highest mode. The over-stress viscosity η would, if it were
//!     explicit, need Δt ≤ ρ_m h²/(2η); integrated by backward Euler it makes the element a
//!     Maxwell element (spring E in series with dashpot η), whose amplification factors z
//!     for a mode of frequency ω satisfy z² − (1 + r − (ωΔt)² r) z + r = 0 with
//!     r = 1/(1 + EΔt/η): stable iff (ωΔt)² ≤ 4 + 2EΔt/η, which the elastic condition
//!     ωΔt ≤ 2 already guarantees. So η imposes no limit of its own.
//!   - The contact is kinematic (no penalty stiffness) and the transmitting top boundary is
//!     integrated by backward Euler, so neither limits Δt.
//!   - The step is then shortened so that each output interval holds a whole number of
//!     steps. `courant` defaults to 0.9.
//! * **Contact.** Kinematic, compression-only (forward-increment Lagrange multiplier): after
//!   the internal-force update the gap between node 0 and the target at the next step is
//!   predicted; if it would be negative, equal and opposite impulses J ≥ 0 on node 0 and the
//!   target close it exactly (J = −g*/(Δt(1/m_0 + 1/M_t)), 1/M_t = 0 for a fixed target).
//!   Otherwise no force acts, so the foam can rebound and separate. Momentum is exchanged
//!   exactly, so foam + target momentum is conserved to round-off, and the contact has no
//!   penalty stiffness that would limit Δt.
//! * **Target.** Fixed, or free: a rigid body of areal mass M_t moving in x2 only.
//! * **Semi-infinite column** (problem A). The meshed length is the distance the compaction
//!   front can travel by the end time T through undeformed foam, v0 T/ε_D (its Lagrangian
//!   speed v0/ε_L never exceeds v0/ε_D), plus a margin max(20 w, 5%). Its top is closed by a
//!   transmitting (impedance-matched) boundary, a dashpot of impedance ρ_m c_L against the
//!   far-field velocity −v0, so that the small elastic precursor (amplitude σ_c) that runs
//!   ahead of the shock at c_L leaves the mesh instead of reflecting as a tensile wave.
//!   The impulse it feeds in is reported as `inflow_impulse`.
//!
//! # Initial state and conventions
//! All nodes move at v2 = −v0 with zero stress; node 0 touches the target (x2 = 0) at
//! t = 0. The history uses the downward-positive convention of [`crate::history`]: I_t is
//! positive when it pushes the target in −x2. Momenta and kinetic energy are taken from the
//! leapfrog half-step velocities after the last step of an interval, so that
//! `foam_momentum + target_impulse = initial_momentum + inflow_impulse` exactly (to
//! round-off) at every row.
//!
//! # Steady state
//! With [`FeConfig::stop_at_steady`] a finite-column run stops at the first output time at
//! which the target impulse has stayed within `steady_tolerance × I_0` of one value for at
//! least `steady_hold` seconds (default: the longer of four elastic transits of the column,
//! 4L/c_L, and 5% of the plastic transit time ε_D L/v0). This covers both endings: the foam
//! has separated (no contact impulse at all) or moves on with the target (plastic limit).

pub mod sandwich;
mod solver;

use crate::error::{positive, FoamError};
use crate::history::FoamHistory;
use crate::ode::MAX_ROWS;
use crate::params::{Column, FoamMaterial, Target};
use solver::{ElementLaw, Solver};

/// Largest number of elements accepted.
pub const MAX_ELEMENTS: usize = 10_000_000;

/// Numerical settings of the FE model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeConfig {
    /// Number of elements N of the column (finite: over H; semi-infinite: over the derived
    /// meshed length). At least 2.
    pub elements: usize,
    /// Shock width w \[m\] that sets the viscosity through Eq. (A6); `None`: 10 D.
    pub shock_width: Option<f64>,
    /// Factor on the modulus of Eq. (16) [-], > 0; large values approach E → ∞.
    pub modulus_scale: f64,
    /// σ_pl/(ρ̄ρ_s v0²) [-] of Eq. (A5), in [0, 1); the paper uses 0.01.
    pub plateau_fraction: f64,
    /// Safety factor on the time-step limit [-], in (0, 1].
    pub courant: f64,
    /// Linear bulk-viscosity coefficient b1 [-] of locked elements, in [0, 1) (see the
    /// module docs; 0 switches it off).
    pub bulk_viscosity: f64,
    /// Stop a finite-column run once the target impulse is steady (see module docs);
    /// ignored for a semi-infinite column, which runs to the end time.
    pub stop_at_steady: bool,
    /// Steady-state tolerance on the target impulse, relative to I_0 [-], > 0.
    pub steady_tolerance: f64,
    /// Hold time of the steady-state test \[s\]; `None`: the default of the module docs.
    pub steady_hold: Option<f64>,
    /// Largest allowed (time steps × elements) of one run, > 0.
    pub max_work: f64,
}

impl Default for FeConfig {
    fn default() -> Self {
        Self {
            elements: 1000,
            shock_width: None,
            modulus_scale: 1.0,
            plateau_fraction: 0.01,
            courant: 0.9,
            bulk_viscosity: 0.06,
            stop_at_steady: false,
            steady_tolerance: 1e-6,
            steady_hold: None,
            max_work: 5e10,
        }
    }
}

impl FeConfig {
    /// Check every field.
    pub fn validate(&self) -> Result<(), FoamError> {
        if self.elements < 2 || self.elements > MAX_ELEMENTS {
            return Err(FoamError::InvalidCount {
                name: "cfg.elements",
                value: self.elements as u64,
                allowed: "in [2, 10000000]",
            });
        }
        if let Some(w) = self.shock_width {
            positive("cfg.shock_width", w)?;
        }
        positive("cfg.modulus_scale", self.modulus_scale)?;
        if !(self.plateau_fraction.is_finite()
            && self.plateau_fraction >= 0.0
            && self.plateau_fraction < 1.0)
        {
            return Err(FoamError::InvalidParameter {
                name: "cfg.plateau_fraction",
                value: self.plateau_fraction,
                allowed: "finite and in [0, 1)",
            });
        }
        if !(self.courant.is_finite() && self.courant > 0.0 && self.courant <= 1.0) {
            return Err(FoamError::InvalidParameter {
                name: "cfg.courant",
                value: self.courant,
                allowed: "finite and in (0, 1]",
            });
        }
        if !(self.bulk_viscosity.is_finite()
            && self.bulk_viscosity >= 0.0
            && self.bulk_viscosity < 1.0)
        {
            return Err(FoamError::InvalidParameter {
                name: "cfg.bulk_viscosity",
                value: self.bulk_viscosity,
                allowed: "finite and in [0, 1)",
            });
        }
        positive("cfg.steady_tolerance", self.steady_tolerance)?;
        if let Some(hold) = self.steady_hold {
            positive("cfg.steady_hold", hold)?;
        }
        positive("cfg.max_work", self.max_work)?;
        Ok(())
    }
}

/// The derived constants of one FE run (all SI), as [`run_fe`] would use them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeSetup {
    /// Foam density ρ_m = ρ̄ρ_s [kg/m³].
    pub density: f64,
    /// Densification strain ε_D [-] (Eq. 12).
    pub eps_d: f64,
    /// Elastic modulus E \[Pa\] (Eq. 16 × modulus_scale).
    pub modulus: f64,
    /// Static strength σ_c = σ_pl \[Pa\] (Eq. A5).
    pub plateau: f64,
    /// Shock width w \[m\].
    pub shock_width: f64,
    /// Viscosity η = w ρ_m v0/ε_D [Pa·s] (Eq. A6).
    pub viscosity: f64,
    /// Lagrangian elastic wave speed c_L = sqrt(E/ρ_m) [m/s].
    pub wave_speed: f64,
    /// Meshed (undeformed) column length L \[m\].
    pub column_length: f64,
    /// Element length h = L/N \[m\].
    pub element_length: f64,
    /// Time step Δt \[s\] (≤ courant·(h/c_L)·(sqrt(1 + b1²) − b1), a whole fraction of the
    /// output interval).
    pub dt: f64,
    /// Time steps per output interval.
    pub steps_per_output: u64,
    /// Number of output intervals (rows − 1) to the end time.
    pub outputs: u64,
    /// Hold time of the steady-state test \[s\].
    pub steady_hold: f64,
}

/// Validate the inputs of [`run_fe`] and derive its constants without running it.
pub fn fe_setup(
    material: &FoamMaterial,
    v0: f64,
    column: Column,
    target: Target,
    cfg: &FeConfig,
    end_time: f64,
    output_interval: f64,
) -> Result<FeSetup, FoamError> {
    material.validate()?;
    positive("v0", v0)?;
    target.validated_mass()?;
    cfg.validate()?;
    positive("end_time", end_time)?;
    positive("output_interval", output_interval)?;
    let density = material.density();
    let eps_d = material.densification_strain()?;
    let modulus = material.modulus()? * cfg.modulus_scale;
    positive("modulus (Eq. 16 x cfg.modulus_scale)", modulus)?;
    let plateau = cfg.plateau_fraction * density * v0 * v0;
    if !plateau.is_finite() {
        return Err(FoamError::InvalidDerived {
            name: "plateau stress cfg.plateau_fraction*rho*v0^2",
            value: plateau,
            allowed: "finite",
        });
    }
    let shock_width = cfg.shock_width.unwrap_or(10.0 * material.diameter);
    let viscosity = shock_width * density * v0 / eps_d;
    positive("viscosity (Eq. A6)", viscosity)?;

    let outputs_f = (end_time / output_interval * (1.0 - 1e-12)).ceil().max(1.0);
    if outputs_f.is_nan() || outputs_f >= MAX_ROWS as f64 {
        return Err(FoamError::OutputLimit {
            samples: outputs_f.min(u64::MAX as f64) as u64,
            limit: MAX_ROWS,
        });
    }
    let outputs = outputs_f as u64;
    let t_run = outputs as f64 * output_interval;

    let column_length = match column {
        Column::Finite { height } => positive("column.height", height)?,
        Column::SemiInfinite => {
            let front = v0 * t_run / eps_d;
            front + (20.0 * shock_width).max(0.05 * front)
        }
    };
    positive("column length", column_length)?;
    let n = cfg.elements;
    let element_length = column_length / n as f64;
    let wave_speed = (modulus / density).sqrt();
    let b1 = cfg.bulk_viscosity;
    let dt_stable = cfg.courant * element_length / wave_speed * ((1.0 + b1 * b1).sqrt() - b1);
    positive("dt (courant*h/c_L)", dt_stable)?;
    let sub_f = (output_interval / dt_stable * (1.0 - 1e-12))
        .ceil()
        .max(1.0);
    let work = sub_f * outputs as f64 * n as f64;
    if work.is_nan() || work > cfg.max_work {
        let steps = (sub_f * outputs as f64).min(u64::MAX as f64) as u64;
        return Err(FoamError::WorkLimit {
            steps,
            elements: n as u64,
            work,
            limit: cfg.max_work,
        });
    }
    let steps_per_output = sub_f as u64;
    let dt = output_interval / steps_per_output as f64;
    let steady_hold = cfg.steady_hold.unwrap_or_else(|| {
        (4.0 * column_length / wave_speed).max(0.05 * eps_d * column_length / v0)
    });
    Ok(FeSetup {
        density,
        eps_d,
        modulus,
        plateau,
        shock_width,
        viscosity,
        wave_speed,
        column_length,
        element_length,
        dt,
        steps_per_output,
        outputs,
        steady_hold,
    })
}

/// Run the FE foam model: a column of `material` moving at `v0` [m/s] (in −x2) hits
/// `target` at t = 0; rows every `output_interval` \[s\] up to the first output time
/// ≥ `end_time` \[s\], or earlier at steady state if `cfg.stop_at_steady` (finite columns).
///
/// See the module docs for the model, the time step and the sign conventions.
pub fn run_fe(
    material: &FoamMaterial,
    v0: f64,
    column: Column,
    target: Target,
    cfg: &FeConfig,
    end_time: f64,
    output_interval: f64,
) -> Result<FoamHistory, FoamError> {
    let setup = fe_setup(material, v0, column, target, cfg, end_time, output_interval)?;
    let target_mass = target.validated_mass()?;
    let mut solver = new_solver(&setup, cfg, v0, column, target_mass);
    let mut hist = new_history(&setup, v0);
    let times = (column, output_interval);
    drive(&setup, cfg, times, &mut solver, &mut hist, &mut Rigid)?;
    Ok(hist)
}

/// What the time loop advances besides the foam: the target.
trait Drive {
    /// One Δt of the foam and its target.
    fn step(&mut self, solver: &mut Solver);
    /// A row was recorded at time `t` [s]; an error stops the run.
    fn row(&mut self, _solver: &Solver, _t: f64) -> Result<(), FoamError> {
        Ok(())
    }
}

/// A fixed or free rigid target: the solver's own.
struct Rigid;

impl Drive for Rigid {
    fn step(&mut self, solver: &mut Solver) {
        solver.step();
    }
}

/// The solver of a run set up by [`fe_setup`], the target of areal mass `target_mass`
/// (`None`: fixed) touching node 0.
fn new_solver(
    setup: &FeSetup,
    cfg: &FeConfig,
    v0: f64,
    column: Column,
    target_mass: Option<f64>,
) -> Solver {
    let law = ElementLaw {
        modulus: setup.modulus,
        plateau: setup.plateau,
        eps_d: setup.eps_d,
        relax: 1.0 / (1.0 + setup.modulus * setup.dt / setup.viscosity),
        inv_modulus: 1.0 / setup.modulus,
        damping_rate: cfg.bulk_viscosity * setup.density * setup.wave_speed,
    };
    let top_impedance = if matches!(column, Column::SemiInfinite) {
        setup.density * setup.wave_speed
    } else {
        0.0
    };
    Solver::new(
        cfg.elements,
        setup.element_length,
        setup.density,
        v0,
        law,
        setup.dt,
        target_mass,
        top_impedance,
    )
}

/// An empty history of a run set up by [`fe_setup`].
fn new_history(setup: &FeSetup, v0: f64) -> FoamHistory {
    let mut hist = FoamHistory::with_capacity(setup.outputs as usize + 1);
    hist.column_areal_mass = setup.density * setup.column_length;
    hist.initial_momentum = hist.column_areal_mass * v0;
    hist.column_length = setup.column_length;
    hist.impact_velocity = v0;
    hist.dt = setup.dt;
    hist
}

/// The time loop: `target` advances the solver and itself by one Δt at a time; a row is
/// recorded (and `target.row` called with its time) at t = 0 and after every output interval
/// (`times` = (column, output interval [s])), until the end or, for a finite column with
/// `cfg.stop_at_steady`, the steady state.
fn drive(
    setup: &FeSetup,
    cfg: &FeConfig,
    (column, output_interval): (Column, f64),
    solver: &mut Solver,
    hist: &mut FoamHistory,
    target: &mut impl Drive,
) -> Result<(), FoamError> {
    record(hist, solver, 0.0);
    target.row(solver, 0.0)?;
    let check_steady = cfg.stop_at_steady && !matches!(column, Column::SemiInfinite);
    let tol = cfg.steady_tolerance * hist.initial_momentum;
    let (mut anchor_value, mut anchor_time) = (0.0_f64, 0.0_f64);
    for k in 1..=setup.outputs {
        for _ in 0..setup.steps_per_output {
            target.step(solver);
        }
        let t = k as f64 * output_interval;
        record(hist, solver, t);
        target.row(solver, t)?;
        if check_steady {
            let value = solver.target_impulse.value();
            if (value - anchor_value).abs() > tol {
                anchor_value = value;
                anchor_time = t;
            } else if t - anchor_time >= setup.steady_hold {
                hist.reached_steady = true;
                break;
            }
        }
    }
    hist.steps = solver.steps;
    Ok(())
}

fn record(hist: &mut FoamHistory, solver: &Solver, t: f64) {
    let obs = solver.observables();
    hist.push(
        t,
        solver.target_impulse.value(),
        -solver.v_t,
        obs.foam_momentum,
        obs.residual_momentum,
        obs.kinetic_energy,
        solver.inflow_impulse.value(),
    );
}
