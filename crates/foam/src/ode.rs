//! The plastic-collision model of a foam column hitting a target (paper §4.4, Eqs. 21a–c),
//! the E → ∞ limit of the foam analogue.
//!
//! A shock at Lagrangian position s(t) (distance into the undeformed column, measured from
//! its bottom) separates undeformed foam moving at v0 from foam locked at ε_D that moves
//! with the target at v_t (both downward positive):
//!
//! * v̇_t = σ_D/(M_t + ρ_m s)            (Eq. 21a)
//! * ṡ = c_pl = (v0 − v_t)/ε_D           (Eq. 21b)
//! * σ_D = ρ_m c_pl (v0 − v_t)           (Eq. 21c)
//!
//! with v_t = s = 0 at t = 0, until s = H. σ_D is the stress just behind the shock; it
//! decelerates target *and* compacted foam, so the pressure on the target itself is
//! M_t v̇_t = σ_D M_t/(M_t + ρ_m s). For a fixed target v_t ≡ 0 and the target pressure is
//! σ_D.
//!
//! # Analytic solution (derived here)
//! Adding 21a–c gives d/dt[(M_t + ρ_m s) v_t] = ρ_m ṡ v0, so (M_t + ρ_m s) v_t = ρ_m s v0
//! (momentum conservation). Then ṡ(M_t + ρ_m s) = v0 M_t/ε_D integrates to
//! M_t s + ρ_m s²/2 = v0 M_t t/ε_D. With τ = ε_D M_t/(2ρ_m v0) and y = t/τ:
//!
//! * s(t) = (2 v0 t/ε_D)/(1 + √(1+y)),
//! * v_t(t) = v0 (1 − 1/√(1+y)),
//! * σ_D(t) = (ρ_m v0²/ε_D)/(1 + y),   target pressure (ρ_m v0²/ε_D)(1 + y)^(−3/2),
//! * s = H at t_ss = (ε_D H/v0)(1 + M_s/(2M_t)), i.e. t̂_ss = ε_D(1 + 1/(2M̄)) (Eq. 23),
//!   where v_t = v0/(1 + 1/M̄), i.e. Ī_t^ss = M̄/(1 + M̄) (Eq. 22).
//!
//! [`run_ode`] integrates Eqs. 21a–c numerically (classical RK4 with a step (t + τ)/1000,
//! proportional to the time scale on which the solution varies; the last step is cut by
//! bisection so that s = H to round-off) and the tests check it against the analytic
//! solution ([`PlasticCollision::state`]) to 1e-9.

use crate::error::{positive, FoamError};
use crate::history::FoamHistory;
use crate::params::{FoamMaterial, Target};

/// RK4 steps per characteristic time: the step is (t + τ)/1000 for a free target (the
/// solution varies on the time scale t + τ) and (ε_D H/v0)/1000 for a fixed one (where RK4 is
/// exact anyway), so a run takes about 1000·ln(1 + t_ss/τ) steps.
const STEPS_PER_SCALE: f64 = 1000.0;
/// Maximum number of output rows of one run.
pub const MAX_ROWS: u64 = 5_000_000;

/// State of the plastic-collision model at one time (all downward positive, SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlasticState {
    /// Lagrangian shock position s \[m\] (undeformed distance from the column's bottom).
    pub shock_position: f64,
    /// Target velocity v_t [m/s].
    pub target_velocity: f64,
    /// Stress just behind the shock σ_D \[Pa\] (Eq. 21c).
    pub shock_stress: f64,
    /// Pressure on the target \[Pa\]: M_t v̇_t (free) or σ_D (fixed).
    pub target_pressure: f64,
    /// Areal impulse received by the target I_t [N·s/m²].
    pub target_impulse: f64,
}

/// The plastic-collision problem of Eqs. (21a–c) and its analytic solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlasticCollision {
    density: f64,
    v0: f64,
    eps_d: f64,
    height: f64,
    target_mass: Option<f64>,
}

impl PlasticCollision {
    /// Column of `material` with height `height` H \[m\] moving at `v0` [m/s] onto `target`.
    pub fn new(
        material: &FoamMaterial,
        v0: f64,
        height: f64,
        target: Target,
    ) -> Result<Self, FoamError> {
        material.validate()?;
        positive("v0", v0)?;
        positive("height", height)?;
        let target_mass = target.validated_mass()?;
        Ok(Self {
            density: material.density(),
            v0,
            eps_d: material.densification_strain()?,
            height,
            target_mass,
        })
    }

    /// Areal mass of the column M_s = ρ̄ρ_s H [kg/m²].
    pub fn column_areal_mass(&self) -> f64 {
        self.density * self.height
    }

    /// Initial areal momentum I_0 = M_s v0 [N·s/m²].
    pub fn initial_momentum(&self) -> f64 {
        self.column_areal_mass() * self.v0
    }

    /// Time constant τ = ε_D M_t/(2ρ_m v0) \[s\] of the free-target solution (`None` for a
    /// fixed target, τ = ∞).
    pub fn time_constant(&self) -> Option<f64> {
        self.target_mass
            .map(|m| self.eps_d * m / (2.0 * self.density * self.v0))
    }

    /// Analytic time at which the shock reaches the top, t_ss = (ε_D H/v0)(1 + M_s/(2M_t))
    /// \[s\] (Eq. 23 in dimensional form; ε_D H/v0 for a fixed target).
    pub fn end_time(&self) -> f64 {
        let base = self.eps_d * self.height / self.v0;
        match self.target_mass {
            Some(m) => base * (1.0 + self.column_areal_mass() / (2.0 * m)),
            None => base,
        }
    }

    /// Right-hand side of Eqs. (21a–c): returns (v̇_t, ṡ, target pressure) for target
    /// velocity `v_t` [m/s] and shock position `s` \[m\].
    pub fn rates(&self, v_t: f64, s: f64) -> (f64, f64, f64) {
        let u = self.v0 - v_t;
        let c_pl = u / self.eps_d;
        let sigma = self.density * c_pl * u;
        match self.target_mass {
            Some(m) => {
                let dv = sigma / (m + self.density * s);
                (dv, c_pl, m * dv)
            }
            None => (0.0, c_pl, sigma),
        }
    }

    /// Analytic state at time `t` \[s\] (see the module docs). Times are clamped to
    /// [0, end_time]; after the end the stress and pressure are reported as 0.
    pub fn state(&self, t: f64) -> PlasticState {
        let t_end = self.end_time();
        let after = t > t_end;
        let t = t.clamp(0.0, t_end);
        let rho_v2_e = self.density * self.v0 * self.v0 / self.eps_d;
        let mut st = match self.time_constant() {
            Some(tau) => {
                let y = t / tau;
                let r = (1.0 + y).sqrt();
                let m = self.target_mass.unwrap_or(0.0);
                let v_t = self.v0 * y / ((1.0 + r) * r);
                PlasticState {
                    shock_position: 2.0 * self.v0 * t / self.eps_d / (1.0 + r),
                    target_velocity: v_t,
                    shock_stress: rho_v2_e / (1.0 + y),
                    target_pressure: rho_v2_e / ((1.0 + y) * r),
                    target_impulse: m * v_t,
                }
            }
            None => PlasticState {
                shock_position: self.v0 * t / self.eps_d,
                target_velocity: 0.0,
                shock_stress: rho_v2_e,
                target_pressure: rho_v2_e,
                target_impulse: rho_v2_e * t,
            },
        };
        if after {
            st.shock_stress = 0.0;
            st.target_pressure = 0.0;
        }
        st
    }

    /// One classical RK4 step of length `h` \[s\] of the state (v_t, s, J), J the target
    /// impulse.
    fn rk4(&self, y: [f64; 3], h: f64) -> [f64; 3] {
        let f = |y: [f64; 3]| {
            let (a, b, c) = self.rates(y[0], y[1]);
            [a, b, c]
        };
        let add =
            |y: [f64; 3], k: [f64; 3], c: f64| [y[0] + c * k[0], y[1] + c * k[1], y[2] + c * k[2]];
        let k1 = f(y);
        let k2 = f(add(y, k1, 0.5 * h));
        let k3 = f(add(y, k2, 0.5 * h));
        let k4 = f(add(y, k3, h));
        let mut out = [0.0; 3];
        for i in 0..3 {
            out[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        out
    }

    fn row(&self, hist: &mut OdeHistory, t: f64, y: [f64; 3]) {
        let [v, s, j] = y;
        let rho = self.density;
        let ahead = (self.height - s).max(0.0);
        let impulse = match self.target_mass {
            Some(m) => m * v,
            None => j,
        };
        let momentum = rho * ahead * self.v0 + rho * s * v;
        let energy = 0.5 * rho * (ahead * self.v0 * self.v0 + s * v * v);
        hist.history
            .push(t, impulse, v, momentum, momentum, energy, 0.0);
        hist.shock_position.push(s);
        hist.shock_stress
            .push(self.density * (self.v0 - v) * (self.v0 - v) / self.eps_d);
    }
}

/// Result of [`run_ode`]: the common history plus the ODE's own variables.
#[derive(Debug, Clone, PartialEq)]
pub struct OdeHistory {
    /// The common history (pressure = interval-averaged pressure on the target).
    pub history: FoamHistory,
    /// Lagrangian shock position s \[m\] at each row.
    pub shock_position: Vec<f64>,
    /// Stress just behind the shock σ_D \[Pa\] at each row (Eq. 21c; instantaneous value, at
    /// the last row the limit just before the shock reaches the top).
    pub shock_stress: Vec<f64>,
}

/// Integrate the plastic-collision model (Eqs. 21a–c) of a column of height `height` H \[m\]
/// of `material` moving at `v0` [m/s] onto `target`, from first contact until the shock
/// reaches the top (s = H), with rows every `output_interval` \[s\] plus one at the end time.
///
/// The history's `reached_steady` is true and `end_time` is the time at which s = H
/// (found by bisection on the last RK4 step to round-off).
pub fn run_ode(
    material: &FoamMaterial,
    v0: f64,
    height: f64,
    target: Target,
    output_interval: f64,
) -> Result<OdeHistory, FoamError> {
    let pc = PlasticCollision::new(material, v0, height, target)?;
    positive("output_interval", output_interval)?;
    let t_est = pc.end_time();
    let rows_f = (t_est / output_interval).ceil() + 2.0;
    if rows_f.is_nan() || rows_f > MAX_ROWS as f64 {
        return Err(FoamError::OutputLimit {
            samples: rows_f.min(u64::MAX as f64) as u64,
            limit: MAX_ROWS,
        });
    }
    let rows = rows_f as usize;
    let mut out = OdeHistory {
        history: FoamHistory::with_capacity(rows),
        shock_position: Vec::with_capacity(rows),
        shock_stress: Vec::with_capacity(rows),
    };
    out.history.initial_momentum = pc.initial_momentum();
    out.history.column_areal_mass = pc.column_areal_mass();
    out.history.column_length = height;
    out.history.impact_velocity = v0;

    let tau = pc.time_constant().unwrap_or(f64::INFINITY);
    let t_scale = pc.eps_d * height / v0;
    let h_min = if tau.is_finite() { tau } else { t_scale } / STEPS_PER_SCALE;
    if !h_min.is_normal() {
        return Err(FoamError::InvalidDerived {
            name: "initial RK4 step tau/1000 (free) or eps_d*H/v0/1000 (fixed) [s]",
            value: h_min,
            allowed: "a normal positive number (target.areal_mass or height too small)",
        });
    }
    let mut y = [0.0_f64; 3];
    let mut t = 0.0_f64;
    let mut steps: u64 = 0;
    let mut h_largest = 0.0_f64;
    pc.row(&mut out, 0.0, y);
    let mut k: u64 = 1;
    'outer: loop {
        let t_next = k as f64 * output_interval;
        while t < t_next {
            let h_max = if tau.is_finite() { t + tau } else { t_scale } / STEPS_PER_SCALE;
            let last = t + h_max >= t_next;
            let h = if last { t_next - t } else { h_max };
            let y_new = pc.rk4(y, h);
            steps += 1;
            h_largest = h_largest.max(h);
            if y_new[1] >= height {
                // The shock reaches the top inside this step: bisect for s(h*) = H.
                let (mut lo, mut hi) = (0.0_f64, h);
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
                        break;
                    }
                    if pc.rk4(y, mid)[1] >= height {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                let mut y_end = pc.rk4(y, hi);
                y_end[1] = height;
                t += hi;
                y = y_end;
                break 'outer;
            }
            y = y_new;
            t = if last { t_next } else { t + h };
        }
        pc.row(&mut out, t, y);
        k += 1;
    }
    pc.row(&mut out, t, y);
    out.history.steps = steps;
    out.history.dt = h_largest;
    out.history.reached_steady = true;
    Ok(out)
}
