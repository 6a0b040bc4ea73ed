//! Tangential spring with Coulomb cap (Eq. 3), one scalar of history per contact.

use crate::simd::Real;

/// Advance the tangential displacement `xi` [m] by `dxi` [m] and return the tangential force on
/// the particle along t [N]: F_t = −K_s·ξ, capped at |F_t| ≤ μ|F_n|. When the trial force
/// exceeds the cap the stored displacement is brought back to the cap, |K_s ξ| = μ|F_n|
/// (sliding): ξ is clamped to ±`slip`·|F_n|, `slip` = μ/K_s [m/N] (+∞ for K_s = 0, where the
/// force is zero and ξ only accumulates). This equals LAMMPS's rescaling of the history by
/// μ|F_n|/|K_s ξ| in exact arithmetic, without its division and without a branch: the two
/// selects compile to a min and a max, so a contact switching between sticking and sliding
/// costs no mispredicted jump. One value or a vector of lanes.
#[inline(always)]
pub fn spring_coulomb<R: Real>(ks: R, slip: R, f_n: R, dxi: R, xi: &mut R) -> R {
    let bound = slip * f_n.abs();
    // Selects, not f64::min/max (whose NaN handling costs more instructions): a NaN bound
    // (K_s = 0 with F_n = 0) leaves ξ as it is.
    let x = (*xi + dxi).cap_above(bound).cap_below(-bound);
    *xi = x;
    -ks * x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sticks_below_and_slides_at_the_cap() {
        let mut xi = 0.0;
        let f = spring_coulomb(10.0, 0.05, 100.0, 1.0, &mut xi);
        assert_eq!(f, -10.0);
        let f = spring_coulomb(10.0, 0.05, -2.0, 0.0, &mut xi);
        assert_eq!(f, -1.0);
        assert_eq!(xi, 0.1);
        let f = spring_coulomb(10.0, 0.05, 2.0, -0.5, &mut xi);
        assert_eq!((f, xi), (1.0, -0.1));
        // K_s = 0: no force, ξ accumulates (a NaN bound at F_n = 0 leaves it too).
        let mut xi = 0.0;
        assert_eq!(spring_coulomb(0.0, f64::INFINITY, 1.0, 0.5, &mut xi), 0.0);
        assert_eq!(spring_coulomb(0.0, f64::INFINITY, 0.0, 0.5, &mut xi), 0.0);
        assert_eq!(xi, 1.0);
    }
}
