//! Tangential spring with Coulomb cap (Eq. 3), one scalar of history per contact.

/// Advance the tangential displacement `xi` [m] by `dxi` [m] and return the tangential force on
/// the particle along t [N]: F_t = −K_s·ξ, capped at |F_t| ≤ μ|F_n|. When the trial force
/// exceeds the cap the stored displacement is rescaled so that |K_s ξ| = μ|F_n| (sliding).
#[inline(always)]
pub fn spring_coulomb(ks: f64, mu: f64, f_n: f64, dxi: f64, xi: &mut f64) -> f64 {
    *xi += dxi;
    let trial = -ks * *xi;
    let cap = mu * f_n.abs();
    if trial.abs() > cap {
        let scale = cap / trial.abs();
        *xi *= scale;
        trial * scale
    } else {
        trial
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sticks_below_and_slides_at_the_cap() {
        let mut xi = 0.0;
        let f = spring_coulomb(10.0, 0.5, 100.0, 1.0, &mut xi);
        assert_eq!(f, -10.0);
        let f = spring_coulomb(10.0, 0.5, -2.0, 0.0, &mut xi);
        assert_eq!(f, -1.0);
        assert_eq!(xi, 0.1);
    }
}
