//! Input parameters shared by the closed forms, the ODE and the FE model: the foam
//! material equivalent to a sand column, the target and the column geometry.

use crate::closed;
use crate::error::{open_interval, positive, FoamError};

/// The foam that stands in for a sand column (paper §3.5): it is built from the properties
/// of the discrete aggregate and nothing else.
///
/// All fields are SI. The foam's density is ρ_m = ρ̄ρ_s, its densification strain follows
/// Eq. (12) and its modulus Eq. (16).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoamMaterial {
    /// Density of the solid particles ρ_s [kg/m³].
    pub rho_s: f64,
    /// Relative density (area fraction) of the loose aggregate ρ̄ [-], in (0, 1).
    pub rel_density: f64,
    /// Relative density of the densified aggregate ρ̄_max [-] (Eq. 12; the paper uses 0.9),
    /// in (0, 1] and above `rel_density`.
    pub rho_max: f64,
    /// Normal contact stiffness between particles K_n [N/m].
    pub kn: f64,
    /// Out-of-plane thickness of the discs b \[m\].
    pub thickness: f64,
    /// Particle diameter D \[m\] (sets the default shock width 10 D of the FE model).
    pub diameter: f64,
}

/// Default ρ̄_max of Eq. (12) [-].
pub const DEFAULT_RHO_MAX: f64 = 0.9;

impl FoamMaterial {
    /// The paper's reference particles (§2): D = 200 µm, b = 1 mm, ρ_s = 2700 kg/m³,
    /// K_n = 7.3e6 N/m, with ρ̄_max = 0.9 and the given relative density ρ̄ [-].
    ///
    /// Not validated here; every function that uses a material validates it.
    pub fn reference(rel_density: f64) -> Self {
        Self {
            rho_s: 2700.0,
            rel_density,
            rho_max: DEFAULT_RHO_MAX,
            kn: 7.3e6,
            thickness: 1.0e-3,
            diameter: 200.0e-6,
        }
    }

    /// Check every field; returns the first violation found.
    pub fn validate(&self) -> Result<(), FoamError> {
        positive("material.rho_s", self.rho_s)?;
        open_interval(
            "material.rel_density",
            self.rel_density,
            0.0,
            1.0,
            "finite and in (0, 1)",
        )?;
        if !(self.rho_max.is_finite() && self.rho_max > 0.0 && self.rho_max <= 1.0) {
            return Err(FoamError::InvalidParameter {
                name: "material.rho_max",
                value: self.rho_max,
                allowed: "finite and in (0, 1]",
            });
        }
        if self.rel_density >= self.rho_max {
            return Err(FoamError::DensityNotBelowMaximum {
                rel_density: self.rel_density,
                rho_max: self.rho_max,
            });
        }
        positive("material.kn", self.kn)?;
        positive("material.thickness", self.thickness)?;
        positive("material.diameter", self.diameter)?;
        Ok(())
    }

    /// Foam density ρ_m = ρ̄ρ_s [kg/m³] (§3.5).
    pub fn density(&self) -> f64 {
        self.rel_density * self.rho_s
    }

    /// Densification strain ε_D = 1 − ρ̄/ρ̄_max [-] (Eq. 12), a nominal compressive strain.
    pub fn densification_strain(&self) -> Result<f64, FoamError> {
        self.validate()?;
        closed::densification_strain(self.rel_density, self.rho_max)
    }

    /// Modulus of the densified foam E = 3√3 K_n/(4b) \[Pa\] (Eq. 16).
    pub fn modulus(&self) -> Result<f64, FoamError> {
        self.validate()?;
        closed::foam_modulus(self.kn, self.thickness)
    }

    /// Normalised impact velocity v̄0 = v0·sqrt(ρ_s b/K_n) [-] (Eq. 11) of `v0` [m/s].
    pub fn normalised_velocity(&self, v0: f64) -> Result<f64, FoamError> {
        self.validate()?;
        closed::normalised_velocity(v0, self.rho_s, self.thickness, self.kn)
    }

    /// Impact velocity v0 = v̄0·sqrt(K_n/(ρ_s b)) [m/s] for a normalised velocity v̄0 [-]
    /// (inverse of Eq. 11).
    pub fn velocity_from_normalised(&self, v_bar: f64) -> Result<f64, FoamError> {
        self.validate()?;
        positive("v_bar", v_bar)?;
        Ok(v_bar * (self.kn / (self.rho_s * self.thickness)).sqrt())
    }

    /// Areal mass of a column of height `height` \[m\]: M_s = ρ̄ρ_s H [kg/m²] (§4).
    pub fn areal_mass(&self, height: f64) -> Result<f64, FoamError> {
        self.validate()?;
        positive("height", height)?;
        Ok(self.density() * height)
    }

    /// Column height \[m\] that gives the areal mass `areal_mass` [kg/m²]: H = M_s/(ρ̄ρ_s).
    pub fn height_for_areal_mass(&self, areal_mass: f64) -> Result<f64, FoamError> {
        self.validate()?;
        positive("areal_mass", areal_mass)?;
        Ok(areal_mass / self.density())
    }
}

/// The rigid target at the bottom of the column (x2 = x_t, x2 pointing up).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// Fixed rigid target (problem A; the limit M̄ → ∞).
    Fixed,
    /// Free rigid target translating in x2 only, with no force other than the foam's
    /// (problem B).
    Free {
        /// Areal mass of the target M_t [kg/m²] (mass per unit target area).
        areal_mass: f64,
    },
}

impl Target {
    /// Free target with areal mass M_t = M̄·M_s [kg/m²] for a column of areal mass
    /// `column_areal_mass` M_s [kg/m²] and mass ratio `mass_ratio` M̄ [-] (Eq. 19b).
    pub fn free_with_mass_ratio(
        mass_ratio: f64,
        column_areal_mass: f64,
    ) -> Result<Self, FoamError> {
        positive("mass_ratio", mass_ratio)?;
        positive("column_areal_mass", column_areal_mass)?;
        let areal_mass = mass_ratio * column_areal_mass;
        positive("target.areal_mass", areal_mass)?;
        Ok(Target::Free { areal_mass })
    }

    /// Validate; returns `Some(M_t)` [kg/m²] for a free target, `None` for a fixed one.
    pub fn validated_mass(&self) -> Result<Option<f64>, FoamError> {
        match *self {
            Target::Fixed => Ok(None),
            Target::Free { areal_mass } => Ok(Some(positive("target.areal_mass", areal_mass)?)),
        }
    }
}

/// Extent of the foam column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Column {
    /// A column of initial (undeformed) height H \[m\] with a free top (problem B).
    Finite {
        /// Initial height H \[m\].
        height: f64,
    },
    /// A column that behaves as semi-infinite for the duration of the run (problem A):
    /// the FE model meshes a length the compaction front cannot cross before the end
    /// time and closes its top with a transmitting boundary (see [`crate::fe`]).
    SemiInfinite,
}
