//! The time series a run records at each output interval, and the steady-state analysis of it
//! (docs/physics.md §5).

use serde::Serialize;

/// One output row. Areal quantities are per unit target area W·b.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Row {
    /// Time since first impact t [s].
    pub t: f64,
    /// t̄ = t v0/D (Eq. 10b).
    pub t_bar: f64,
    /// t̂ = t v0/H (Eq. 19a); empty for a semi-infinite column.
    pub t_hat: Option<f64>,
    /// Target pressure averaged over the interval ending at t [Pa] (Eq. 9).
    pub p: f64,
    /// p̄ = p/(ρ̄ρ_s v0²) (Eq. 10a).
    pub p_bar: f64,
    /// Areal impulse received by the target since t = 0, along the sand's motion [N·s/m²].
    #[serde(rename = "It")]
    pub it: f64,
    /// Ī_t = I_t/I_0; empty for a semi-infinite column.
    #[serde(rename = "It_over_I0")]
    pub it_over_i0: Option<f64>,
    /// Translational kinetic energy of the sand [J] (slab of thickness b).
    pub ke: f64,
    /// Rotational kinetic energy of the sand [J].
    pub ke_rot: f64,
    /// Target velocity along the sand's motion (−x2) [m/s].
    pub target_velocity: f64,
    /// Target position x_t [m].
    pub target_position: f64,
    /// Areal momentum of the sand still moving towards the target (v2 < 0), along −x2 [N·s/m²].
    #[serde(rename = "IR")]
    pub i_r: f64,
    /// Areal x2 momentum of the sand along −x2 [N·s/m²].
    pub sand_momentum: f64,
    /// Discs touching the target.
    pub target_contacts: u32,
    /// A sandwich target's state (docs/physics.md §10); `None` for a rigid target.
    #[serde(skip)]
    pub structure: Option<StructureRow>,
}

/// A sandwich target's state at an output row, per unit area; velocities positive along the
/// sand's motion (−x2), like `target_velocity`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StructureRow {
    /// Front face velocity [m/s].
    pub front_velocity: f64,
    /// Back face velocity [m/s].
    pub back_velocity: f64,
    /// Core compression h_c − (x_front − x_back) [m].
    pub core_compression: f64,
    /// Impulse of the sand on the front face [N·s/m²] (equal to `It`).
    pub i_front: f64,
    /// Impulse that reached the back face's support (supported) or the back face's momentum
    /// (free) [N·s/m²].
    pub i_back: f64,
    /// Energy dissipated in the core [J/m²].
    pub core_energy: f64,
}

/// Mean of p̄ over the rows whose output interval lies inside the window [a, b] (in t̄).
pub fn mean_p_bar(rows: &[Row], interval_t_bar: f64, window: [f64; 2]) -> Option<f64> {
    let tol = 1e-9 * interval_t_bar;
    let sel: Vec<f64> = rows
        .iter()
        .filter(|r| r.t_bar - interval_t_bar >= window[0] - tol && r.t_bar <= window[1] + tol)
        .map(|r| r.p_bar)
        .collect();
    (!sel.is_empty()).then(|| sel.iter().sum::<f64>() / sel.len() as f64)
}

/// Steady state of a finite column's target momentum: (I_t^ss, t_ss) with I_t^ss the final
/// value and t_ss the earliest output time after which I_t stays within `tol` (1%) of it.
pub fn steady_momentum(rows: &[Row], tol: f64) -> Option<(f64, f64)> {
    let last = rows.last()?;
    let iss = last.it;
    let band = tol * iss.abs();
    let mut t_ss = last.t;
    for r in rows.iter().rev() {
        if (r.it - iss).abs() > band {
            break;
        }
        t_ss = r.t;
    }
    Some((iss, t_ss))
}
