//! Helpers shared by the FE integration tests.
#![allow(dead_code)]

use foam::FoamHistory;

/// Earliest row time after which the target impulse stays within `frac` of its final value
/// (the definition of docs/physics.md §5 of t_ss with frac = 1%).
pub fn settle_time(h: &FoamHistory, frac: f64) -> f64 {
    let fin = h.final_target_impulse();
    for k in (0..h.len()).rev() {
        if (h.target_impulse[k] - fin).abs() > frac * fin.abs() {
            return h.time[(k + 1).min(h.len() - 1)];
        }
    }
    0.0
}

/// Max over rows of |foam momentum + target impulse − I_0 − inflow| / I_0.
pub fn momentum_error(h: &FoamHistory) -> f64 {
    (0..h.len())
        .map(|k| {
            (h.foam_momentum[k] + h.target_impulse[k] - h.initial_momentum - h.inflow_impulse[k])
                .abs()
                / h.initial_momentum
        })
        .fold(0.0, f64::max)
}
