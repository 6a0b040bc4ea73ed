//! Time histories produced by the ODE ([`crate::run_ode`]) and the FE model
//! ([`crate::run_fe`]).
//!
//! # Sign convention
//! The paper's axes are used for geometry: x2 points up, the foam moves in −x2 at t = 0 and
//! the target is at the bottom. **Every momentum, impulse and velocity in a history is
//! reported positive in −x2**, the direction of the foam's initial motion ("downward
//! positive"):
//! * `target_impulse` I_t > 0 when the foam has pushed the target in −x2;
//! * `target_velocity` > 0 when the target moves in −x2;
//! * `foam_momentum` = −Σ m_i v2_i per unit area, so the incoming column has +I_0;
//! * `pressure` is the compressive contact pressure, ≥ 0.
//!
//! With these signs `foam_momentum + target_impulse = initial_momentum + inflow_impulse`
//! holds to round-off for the FE model (momentum conservation).

/// Parallel time series of one run, all per unit target area.
///
/// Row 0 is the initial state at t = 0 (its `pressure` is 0 because no interval precedes
/// it). Row k ≥ 1 describes the output interval (`t[k−1]`, `t[k]`]: `pressure[k]` is the
/// interval average `(target_impulse[k] − target_impulse[k−1])/(t[k] − t[k−1])`, so the
/// pressure record integrates exactly to the impulse record; all other columns are the
/// state at `t[k]`. Rows are spaced by the requested output interval except possibly the
/// last one, which is at the end time.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FoamHistory {
    /// Time since first contact t \[s\].
    pub time: Vec<f64>,
    /// Interval-averaged contact pressure on the target p \[Pa\] (compressive > 0).
    pub pressure: Vec<f64>,
    /// Areal impulse received by the target I_t [N·s/m²] (downward positive); for a free
    /// target it equals M_t·v_t.
    pub target_impulse: Vec<f64>,
    /// Target velocity v_t [m/s] (downward positive; 0 for a fixed target).
    pub target_velocity: Vec<f64>,
    /// Areal momentum of the whole foam column [N·s/m²] (downward positive).
    pub foam_momentum: Vec<f64>,
    /// Areal momentum of the foam still moving towards the target, i.e. in −x2 in the lab
    /// frame (the I_R analogue, docs/physics.md §5) [N·s/m²]: Σ m_i·max(−v2_i, 0) per unit area.
    pub residual_momentum: Vec<f64>,
    /// Areal kinetic energy of the foam Σ ½ m_i v_i² per unit area [J/m²].
    pub kinetic_energy: Vec<f64>,
    /// Areal impulse fed in through the transmitting top boundary of a semi-infinite FE
    /// column [N·s/m²] (downward positive; always 0 for finite columns and for the ODE).
    pub inflow_impulse: Vec<f64>,
    /// Initial areal momentum of the modelled column I_0 = M_s v0 [N·s/m²]. For a
    /// semi-infinite FE column this is the momentum of the meshed length only.
    pub initial_momentum: f64,
    /// Areal mass of the modelled column M_s [kg/m²] (meshed length for a semi-infinite
    /// column).
    pub column_areal_mass: f64,
    /// Initial (undeformed) length of the modelled column \[m\].
    pub column_length: f64,
    /// Impact velocity v0 [m/s].
    pub impact_velocity: f64,
    /// Time of the last row \[s\].
    pub end_time: f64,
    /// Number of integration steps taken.
    pub steps: u64,
    /// Time step \[s\] (FE: the constant step; ODE: the largest step taken).
    pub dt: f64,
    /// Whether the run stopped because it reached its end condition (ODE: the shock
    /// reached the top, s = H; FE: the steady-state criterion of
    /// [`crate::fe::FeConfig::stop_at_steady`]) rather than at `end_time`.
    pub reached_steady: bool,
}

impl FoamHistory {
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether the history has no rows.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Target impulse of the last row I_t(t_end) [N·s/m²].
    pub fn final_target_impulse(&self) -> f64 {
        self.target_impulse.last().copied().unwrap_or(0.0)
    }

    /// Mean pressure over [t_a, t_b] \[Pa\] computed from the impulse record, using the
    /// nearest output rows at or inside the window; `None` if the window holds fewer than
    /// two rows.
    pub fn mean_pressure(&self, t_a: f64, t_b: f64) -> Option<f64> {
        let i = self.time.iter().position(|&t| t >= t_a)?;
        let j = self.time.iter().rposition(|&t| t <= t_b)?;
        if j <= i {
            return None;
        }
        Some((self.target_impulse[j] - self.target_impulse[i]) / (self.time[j] - self.time[i]))
    }

    pub(crate) fn with_capacity(rows: usize) -> Self {
        Self {
            time: Vec::with_capacity(rows),
            pressure: Vec::with_capacity(rows),
            target_impulse: Vec::with_capacity(rows),
            target_velocity: Vec::with_capacity(rows),
            foam_momentum: Vec::with_capacity(rows),
            residual_momentum: Vec::with_capacity(rows),
            kinetic_energy: Vec::with_capacity(rows),
            inflow_impulse: Vec::with_capacity(rows),
            ..Self::default()
        }
    }

    /// Append a row; the pressure is derived from the impulse record.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn push(
        &mut self,
        t: f64,
        target_impulse: f64,
        target_velocity: f64,
        foam_momentum: f64,
        residual_momentum: f64,
        kinetic_energy: f64,
        inflow_impulse: f64,
    ) {
        let pressure = match (self.time.last(), self.target_impulse.last()) {
            (Some(&t0), Some(&i0)) if t > t0 => (target_impulse - i0) / (t - t0),
            _ => 0.0,
        };
        self.time.push(t);
        self.pressure.push(pressure);
        self.target_impulse.push(target_impulse);
        self.target_velocity.push(target_velocity);
        self.foam_momentum.push(foam_momentum);
        self.residual_momentum.push(residual_momentum);
        self.kinetic_energy.push(kinetic_energy);
        self.inflow_impulse.push(inflow_impulse);
        self.end_time = t;
    }
}
