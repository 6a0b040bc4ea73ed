//! The contact law (paper Eqs. 1–5; identical to LAMMPS `gran/hooke/history` with γ_t = 0).
//!
//! A contact is a fixed sequence of small sub-models, applied in this order:
//! 1. [`normal`]: Hookean spring on the overlap (Eq. 1),
//! 2. [`damping`]: viscous dashpot on the normal approach speed, coefficient from `e` (Eqs. 2, 4),
//! 3. [`tangential`]: spring on the accumulated tangential displacement (one `f64` of history per
//!    contact), capped by Coulomb friction (Eq. 3).
//!
//! Disc–disc, disc–target and disc–side-wall contacts all go through [`ContactModel::force`], each
//! with its own validated [`ContactModel`] (its own m_eff, e and μ).

pub mod damping;
pub mod history;
pub mod normal;
pub mod tangential;

use crate::error::DemError;
use crate::math::Vec2;

/// The user-facing description of one contact type, before validation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSpec {
    /// Normal stiffness K_n [N/m].
    pub kn: f64,
    /// Tangential stiffness K_s [N/m].
    pub ks: f64,
    /// Coefficient of restitution e, in (0, 1].
    pub restitution: f64,
    /// Coulomb friction coefficient μ ≥ 0.
    pub friction: f64,
    /// Effective mass m_eff [kg]: m_p/2 disc–disc, m_p disc–wall (rigid walls).
    pub m_eff: f64,
}

/// Validated coefficients of one contact type, ready for the kernel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactModel {
    /// Normal stiffness K_n [N/m].
    pub kn: f64,
    /// Tangential stiffness K_s [N/m].
    pub ks: f64,
    /// Normal damping rate γ_n [1/s] (Eq. 4).
    pub gamma_n: f64,
    /// m_eff·γ_n [kg/s], the dashpot coefficient.
    pub damp: f64,
    /// Coulomb friction coefficient μ.
    pub mu: f64,
    /// μ/K_s [m/N]: the sliding bound on the tangential displacement per newton of normal force
    /// (+∞ for K_s = 0).
    pub slip: f64,
    /// Effective mass [kg].
    pub m_eff: f64,
    /// Coefficient of restitution the damping was derived from.
    pub restitution: f64,
}

impl ContactModel {
    /// Validate a contact type and derive γ_n from e (Eq. 4).
    pub fn new(spec: ContactSpec) -> Result<Self, DemError> {
        let bad = |name, value, allowed| {
            Err(DemError::BadParameter {
                name,
                value,
                allowed,
            })
        };
        if !(spec.kn.is_finite() && spec.kn > 0.0) {
            return bad("stiffness", spec.kn, "a positive number of N/m");
        }
        if !(spec.ks.is_finite() && spec.ks >= 0.0) {
            return bad(
                "tangential stiffness",
                spec.ks,
                "zero or a positive number of N/m",
            );
        }
        if !(spec.restitution > 0.0 && spec.restitution <= 1.0) {
            return bad("restitution", spec.restitution, "(0, 1]");
        }
        if !(spec.friction.is_finite() && spec.friction >= 0.0) {
            return bad("friction", spec.friction, "zero or positive");
        }
        if !(spec.m_eff.is_finite() && spec.m_eff > 0.0) {
            return bad("effective mass", spec.m_eff, "a positive number of kg");
        }
        let gamma_n = damping::gamma_from_restitution(spec.kn, spec.m_eff, spec.restitution);
        Ok(ContactModel {
            kn: spec.kn,
            ks: spec.ks,
            gamma_n,
            damp: spec.m_eff * gamma_n,
            mu: spec.friction,
            slip: if spec.ks > 0.0 {
                spec.friction / spec.ks
            } else {
                f64::INFINITY
            },
            m_eff: spec.m_eff,
            restitution: spec.restitution,
        })
    }

    /// Undamped angular frequency ω_0 = sqrt(K_n/m_eff) [rad/s].
    pub fn omega0(&self) -> f64 {
        (self.kn / self.m_eff).sqrt()
    }

    /// Binary collision duration t_c = π/ω_d (Eq. 5) [s]; equal to −2 ln(e)/γ_n for e < 1.
    pub fn collision_time(&self) -> f64 {
        let w0 = self.omega0();
        let wd2 = w0 * w0 - 0.25 * self.gamma_n * self.gamma_n;
        std::f64::consts::PI / wd2.sqrt()
    }

    /// Force on the particle of one contact and its torque, advancing the tangential history.
    ///
    /// - `overlap` δ > 0 [m]; call only while in contact (the caller zeroes `xi` on separation).
    /// - `n`: unit normal from the particle's centre towards the other body.
    /// - `w`: velocity of the particle's centre relative to the other body's centre (or the
    ///   wall's velocity) [m/s].
    /// - `spin`: R(ω_i + ω_j) for a pair, R ω_i for a wall [m/s].
    /// - `xi`: the contact's accumulated tangential displacement along t = n⊥ [m].
    ///
    /// Returns the force on the particle [N] and the torque on it about ẑ [N·m] divided by R,
    /// i.e. the tangential force F_t; torque = R·F_t for both discs of a pair.
    ///
    /// Swapping the two discs negates `n` and `w` and leaves `spin`, `xi` and every intermediate
    /// bit-for-bit unchanged, so the pair forces are exactly equal and opposite.
    #[inline(always)]
    pub fn force(
        &self,
        overlap: f64,
        n: Vec2,
        w: Vec2,
        spin: f64,
        dt: f64,
        xi: &mut f64,
    ) -> (Vec2, f64) {
        let vn = w.dot(n);
        let f_n = normal::hooke(self.kn, overlap) + damping::dashpot(self.damp, vn);
        let t = n.perp();
        let vt = w.dot(t) + spin;
        let f_t = tangential::spring_coulomb(self.ks, self.slip, f_n, vt * dt, xi);
        (t * f_t - n * f_n, f_t)
    }
}
