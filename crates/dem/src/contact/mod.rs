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
use crate::simd::Real;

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

    /// The law's coefficients, for [`law`].
    pub fn coeffs(&self) -> Coeffs<f64> {
        Coeffs {
            kn: self.kn,
            damp: self.damp,
            ks: self.ks,
            slip: self.slip,
        }
    }

    /// Force on the particle of one contact and its torque, advancing the tangential history:
    /// [`law`] on one contact (see there for the arguments).
    ///
    /// Returns the force on the particle [N] and the torque on it about ẑ [N·m] divided by R,
    /// i.e. the tangential force F_t; torque = R·F_t for both discs of a pair.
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
        let c = law(
            &self.coeffs(),
            overlap,
            (n.x, n.y),
            (w.x, w.y),
            spin,
            dt,
            xi,
        );
        (Vec2::new(c.fx, c.fy), c.ft)
    }
}

/// A contact type's coefficients as the law takes them: one value each, or one per lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coeffs<R> {
    /// Normal stiffness K_n [N/m].
    pub kn: R,
    /// m_eff·γ_n [kg/s].
    pub damp: R,
    /// Tangential stiffness K_s [N/m].
    pub ks: R,
    /// μ/K_s [m/N] (+∞ for K_s = 0).
    pub slip: R,
}

/// One contact's outcome.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact<R> {
    /// Force on the particle along x1 [N].
    pub fx: R,
    /// Force on the particle along x2 [N].
    pub fy: R,
    /// Tangential force F_t along t = n⊥ [N] (the torque on the particle over R).
    pub ft: R,
}

/// The contact law (Eqs. 1–5), the sub-models in their fixed order, written once for one
/// contact (`R = f64`, [`ContactModel::force`]) and for a vector of contacts (the vector pair
/// passes instantiate it over their lane type):
///
/// - `overlap` δ > 0 [m]; call only while in contact (the caller zeroes `xi` on separation).
/// - `n` = (n1, n2): unit normal from the particle's centre towards the other body.
/// - `w`: velocity of the particle's centre relative to the other body's centre (or the
///   wall's velocity) [m/s].
/// - `spin`: R(ω_i + ω_j) for a pair, R ω_i for a wall [m/s].
/// - `xi`: the contact's accumulated tangential displacement along t = n⊥ [m], advanced.
///
/// Swapping the two discs negates `n` and `w` and leaves `spin`, `xi` and every intermediate
/// bit-for-bit unchanged, so the pair forces are exactly equal and opposite.
#[inline(always)]
pub fn law<R: Real>(
    c: &Coeffs<R>,
    overlap: R,
    n: (R, R),
    w: (R, R),
    spin: R,
    dt: R,
    xi: &mut R,
) -> Contact<R> {
    let vn = w.0 * n.0 + w.1 * n.1;
    let f_n = normal::hooke(c.kn, overlap) + damping::dashpot(c.damp, vn);
    // t = n⊥ = (−n2, n1).
    let t = (-n.1, n.0);
    let vt = (w.0 * t.0 + w.1 * t.1) + spin;
    let f_t = tangential::spring_coulomb(c.ks, c.slip, f_n, vt * dt, xi);
    // F = t F_t − n F_n.
    Contact {
        fx: t.0 * f_t - n.0 * f_n,
        fy: t.1 * f_t - n.1 * f_n,
        ft: f_t,
    }
}
