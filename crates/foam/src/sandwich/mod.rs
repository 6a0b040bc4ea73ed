//! The sandwich structure a sand column may strike (docs/physics.md §10): a front face of
//! areal mass m_f, a crushable core of thickness h_c, and a back face of areal mass m_b that is
//! free or held by a rigid support. Per unit area, in uniaxial strain, one-dimensional.
//!
//! # Model
//! * **Core.** N two-node Lagrangian elements of reference length h = h_c/N, lumped masses
//!   ρ_c h (interior nodes), ρ_c h/2 at the ends. Nominal compressive strain ε = 1 − ℓ/h.
//!   Elastic–ideally plastic–locking: σ = E_c(ε − ε^p) while |σ| ≤ σ_c (elastic loading and
//!   unloading); plastic flow at |σ| = σ_c (in compression and tension alike); once ε^p
//!   reaches the densification strain ε_D,c the element is locked and purely elastic from then
//!   on (σ = E_c(ε − ε_D,c)): a core that fully densifies goes on elastically and is
//!   reported ([`Sandwich::densified`]).
//! * **Faces.** Node 0 is the front face (its mass m_f + ρ_c h/2), node N the back face
//!   (m_b + ρ_c h/2). The sand's pressure p (compressive, ≥ 0) acts on node 0 along −x2.
//! * **Support.** With [`Back::Supported`] a rigid plane holds the back face from below:
//!   a compression-only kinematic contact (the impulse that stops node N at the plane, never a
//!   pull), whose impulse is recorded: the momentum that reached the support. The contact is
//!   plastic: it can only take energy.
//! * **Energy.** [`Sandwich::dissipated`] is the plastic work σ_c Δε^p plus, when an element
//!   locks within a step, the ½(σ − σ_c)Δε^p by which that step's stress jump (from σ_c to
//!   σ = E_c(ε − ε_D,c)) makes the nodes lose more than the plastic work and the stored
//!   energy; [`Sandwich::kinetic_energy`] takes the form ½m v₋v₊ that central differences
//!   conserve. With these, the pressure's work ([`Sandwich::work_in`]) equals dissipated +
//!   kinetic + elastic + [`Sandwich::support_loss`] up to O(Δt²) terms.
//! * **Time integration.** Central differences (leapfrog) with a step of at most
//!   0.9·h/c (c = √(E_c/ρ_c), the element's elastic wave speed; the face masses only lower the
//!   highest frequency); [`Sandwich::advance`] takes as many equal substeps as that needs.
//!
//! # Conventions
//! x2 up; the sand moves in −x2. The front face starts at x2 = 0, the back face at −h_c.
//! Velocities and momenta are x2 components (negative along the sand's motion); impulses
//! taken along −x2 are reported positive, as the rest of the crate does.

mod core;

use crate::error::{open_interval, positive, FoamError};
pub use core::Sandwich;

/// What holds the back face.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Back {
    /// Nothing: the back face is free.
    Free,
    /// A rigid support just behind the back face (compression only).
    Supported,
}

/// The crushable core.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoreSpec {
    /// Thickness h_c \[m\], > 0.
    pub thickness: f64,
    /// Density ρ_c [kg/m³], > 0.
    pub density: f64,
    /// Crush (plateau) stress σ_c \[Pa\], > 0.
    pub crush_stress: f64,
    /// Densification strain ε_D,c, in (0, 1).
    pub densification_strain: f64,
    /// Elastic modulus E_c \[Pa\], > 0 (loading and unloading).
    pub modulus: f64,
    /// Elements N, at least 1.
    pub elements: usize,
}

/// A sandwich: faces, core and what holds the back face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SandwichSpec {
    /// Front face areal mass m_f [kg/m²], > 0.
    pub front_areal_mass: f64,
    /// Back face areal mass m_b [kg/m²], > 0.
    pub back_areal_mass: f64,
    /// Free or supported back face.
    pub back: Back,
    /// The core.
    pub core: CoreSpec,
}

/// Largest number of core elements accepted.
pub const MAX_CORE_ELEMENTS: usize = 1_000_000;

impl SandwichSpec {
    /// Check every value; the error names the case-file key.
    pub fn validate(&self) -> Result<(), FoamError> {
        positive("target.front_areal_mass", self.front_areal_mass)?;
        positive("target.back_areal_mass", self.back_areal_mass)?;
        let c = &self.core;
        positive("core.thickness", c.thickness)?;
        positive("core.density", c.density)?;
        positive("core.crush_stress", c.crush_stress)?;
        open_interval(
            "core.densification_strain",
            c.densification_strain,
            0.0,
            1.0,
            "finite and in (0, 1)",
        )?;
        positive("core.modulus", c.modulus)?;
        if c.elements == 0 || c.elements > MAX_CORE_ELEMENTS {
            return Err(FoamError::InvalidCount {
                name: "core.elements",
                value: c.elements as u64,
                allowed: "at least 1 and at most 1,000,000",
            });
        }
        Ok(())
    }

    /// Total areal mass m_f + m_b + ρ_c h_c [kg/m²].
    pub fn areal_mass(&self) -> f64 {
        self.front_areal_mass + self.back_areal_mass + self.core.density * self.core.thickness
    }
}

/// The classic stage-II analysis of a sandwich whose front face has been given the velocity
/// v_f0 [m/s] (magnitude, towards the back face) over a back face at rest, with a
/// rigid–ideally-plastic, massless core of crush stress σ_c and a free back face: the front
/// face decelerates at σ_c/m_f and the back face accelerates at σ_c/m_b until they share the
/// common velocity m_f v_f0/(m_f + m_b), after T = m_f m_b v_f0/(σ_c (m_f + m_b)), having
/// crushed the core by m_f m_b v_f0²/(2σ_c (m_f + m_b)) and dissipated
/// m_f m_b v_f0²/(2(m_f + m_b)) per unit area (while the crush stays below ε_D,c h_c).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StageTwo {
    /// Common velocity [m/s].
    pub common_velocity: f64,
    /// Duration \[s\].
    pub time: f64,
    /// Core compression \[m\].
    pub crush: f64,
    /// Energy dissipated in the core [J/m²].
    pub dissipated: f64,
}

impl StageTwo {
    /// The closed forms above for face masses `m_f`, `m_b` [kg/m²], `v_f0` [m/s] and `σ_c`
    /// \[Pa\].
    pub fn new(m_f: f64, m_b: f64, v_f0: f64, sigma_c: f64) -> StageTwo {
        let m = m_f * m_b / (m_f + m_b);
        StageTwo {
            common_velocity: m_f * v_f0 / (m_f + m_b),
            time: m * v_f0 / sigma_c,
            crush: m * v_f0 * v_f0 / (2.0 * sigma_c),
            dissipated: 0.5 * m * v_f0 * v_f0,
        }
    }
}
