//! Least-squares fit of Eq. 20 with an effective restitution (paper §4.2, docs/physics.md §5):
//! Ī_t^ss = M̄/(1 + M̄)·(1 + e_eff).
//!
//! With a_i = M̄_i/(1 + M̄_i) (a = 1 for M̄ = ∞, the fixed target) and y_i = Ī_t^ss of run i,
//! the model y = a(1 + e) is linear in e, so the least-squares estimate is
//! e_eff = Σ a_i (y_i − a_i) / Σ a_i², with residuals r_i = y_i − a_i(1 + e_eff),
//! residual standard deviation s = sqrt(Σ r_i²/(n − 1)) (one fitted parameter) and standard
//! error of e_eff s/sqrt(Σ a_i²).

/// A fit of Eq. 20.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EffFit {
    /// Number of runs used.
    pub n: usize,
    /// Fitted e_eff.
    pub e_eff: f64,
    /// Standard error of e_eff (NaN for a single run).
    pub std_error: f64,
    /// Root-mean-square residual sqrt(Σ r_i²/n) in units of Ī_t^ss.
    pub residual_rms: f64,
    /// Largest |r_i|.
    pub residual_max: f64,
}

/// M̄/(1 + M̄), 1 for M̄ = ∞.
pub fn share(mass_ratio: f64) -> f64 {
    if mass_ratio.is_infinite() {
        1.0
    } else {
        mass_ratio / (1.0 + mass_ratio)
    }
}

/// Fit e_eff to `(M̄, Ī_t^ss)` pairs; pairs with a non-finite Ī_t^ss or a non-positive M̄ are
/// skipped. `None` when no pair is left.
pub fn fit_e_eff(data: &[(f64, f64)]) -> Option<EffFit> {
    let pts: Vec<(f64, f64)> = data
        .iter()
        .filter(|(m, y)| y.is_finite() && *m > 0.0 && !m.is_nan())
        .map(|&(m, y)| (share(m), y))
        .collect();
    if pts.is_empty() {
        return None;
    }
    let saa: f64 = pts.iter().map(|(a, _)| a * a).sum();
    let say: f64 = pts.iter().map(|(a, y)| a * (y - a)).sum();
    let e = say / saa;
    let res: Vec<f64> = pts.iter().map(|(a, y)| y - a * (1.0 + e)).collect();
    let ss: f64 = res.iter().map(|r| r * r).sum();
    let n = pts.len();
    let std_error = if n > 1 {
        (ss / (n as f64 - 1.0) / saa).sqrt()
    } else {
        f64::NAN
    };
    Some(EffFit {
        n,
        e_eff: e,
        std_error,
        residual_rms: (ss / n as f64).sqrt(),
        residual_max: res.iter().fold(0.0, |m: f64, r| m.max(r.abs())),
    })
}
