//! Normal dashpot (Eqs. 2, 4): F = m_eff·γ_n·v_n, no clamping (the force may pull while the
//! contact opens, exactly as in Eq. 4's derivation and in LAMMPS `hooke`).

use crate::simd::Real;

/// γ_n [1/s] that gives restitution `e` for a contact of stiffness `kn` [N/m] and effective mass
/// `m_eff` [kg] (Eq. 4): γ_n = sqrt((K_n/m_eff)·4/(1 + (π/ln e)²)); 0 for e = 1.
pub fn gamma_from_restitution(kn: f64, m_eff: f64, e: f64) -> f64 {
    if e >= 1.0 {
        return 0.0;
    }
    let r = std::f64::consts::PI / e.ln();
    ((kn / m_eff) * 4.0 / (1.0 + r * r)).sqrt()
}

/// Dashpot force [N] for the coefficient `damp` = m_eff·γ_n [kg/s] and the normal approach
/// speed `vn` [m/s] (positive while closing); one value or a vector of lanes.
#[inline(always)]
pub fn dashpot<R: Real>(damp: R, vn: R) -> R {
    damp * vn
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_gammas_match_spec_table() {
        // docs/physics.md §3: m_p = 8.4823e-8 kg, K_n = 7.3e6 N/m, e = 0.8.
        let m = 2700.0 * std::f64::consts::PI * 0.25 * 2e-4 * 2e-4 * 1e-3;
        let gp = gamma_from_restitution(7.3e6, m / 2.0, 0.8);
        let gw = gamma_from_restitution(7.3e6, m, 0.8);
        assert!((gp / 1.85905e6 - 1.0).abs() < 1e-5, "{gp}");
        assert!((gw / 1.31455e6 - 1.0).abs() < 1e-5, "{gw}");
        assert!((-2.0 * 0.8f64.ln() / gp / 2.40062e-7 - 1.0).abs() < 1e-5);
    }
}
