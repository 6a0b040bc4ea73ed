//! Closed-form results of the foam analogue (paper §3.5, §4.2, §4.4 and Appendix A).
//!
//! All functions take SI values, validate them and return [`FoamError`] on bad input.
//! Strains are nominal (engineering) compressive strains, stresses and pressures are
//! compressive-positive, and densities are those of the loose foam ρ_m = ρ̄ρ_s.

use crate::error::{non_negative, open_interval, positive, FoamError};

/// Densification strain ε_D = 1 − ρ̄/ρ̄_max [-] (Eq. 12).
///
/// `rel_density` ρ̄ in (0, 1), `rho_max` ρ̄_max in (ρ̄, 1].
pub fn densification_strain(rel_density: f64, rho_max: f64) -> Result<f64, FoamError> {
    open_interval("rel_density", rel_density, 0.0, 1.0, "finite and in (0, 1)")?;
    if !(rho_max.is_finite() && rho_max > 0.0 && rho_max <= 1.0) {
        return Err(FoamError::InvalidParameter {
            name: "rho_max",
            value: rho_max,
            allowed: "finite and in (0, 1]",
        });
    }
    if rel_density >= rho_max {
        return Err(FoamError::DensityNotBelowMaximum {
            rel_density,
            rho_max,
        });
    }
    Ok(1.0 - rel_density / rho_max)
}

/// Uniaxial-strain modulus of the densified aggregate E = 3√3 K_n/(4b) \[Pa\] (Eq. 16),
/// from the contact stiffness `kn` K_n [N/m] and the disc thickness `thickness` b \[m\].
pub fn foam_modulus(kn: f64, thickness: f64) -> Result<f64, FoamError> {
    positive("kn", kn)?;
    positive("thickness", thickness)?;
    Ok(3.0 * 3.0_f64.sqrt() * kn / (4.0 * thickness))
}

/// Normalised impact velocity v̄0 = v0·sqrt(ρ_s b/K_n) [-] (Eq. 11), for `v0` [m/s],
/// `rho_s` [kg/m³], `thickness` b \[m\] and `kn` [N/m].
pub fn normalised_velocity(v0: f64, rho_s: f64, thickness: f64, kn: f64) -> Result<f64, FoamError> {
    positive("v0", v0)?;
    positive("rho_s", rho_s)?;
    positive("thickness", thickness)?;
    positive("kn", kn)?;
    Ok(v0 * (rho_s * thickness / kn).sqrt())
}

/// Steady pressure of a foam on a fixed rigid target p_ss \[Pa\] (Eqs. 13–15): the
/// positive root of p(ε_D + p/E) = ρ_m v0², i.e.
/// p ε_D/(ρ_m v0²) = (Eε_D²/(2ρ_m v0²))·(sqrt(1 + 4ρ_m v0²/(Eε_D²)) − 1).
///
/// `density` ρ_m [kg/m³], `v0` [m/s], `modulus` E \[Pa\] (may be +∞ for a rigid-locking
/// foam, giving ρ_m v0²/ε_D), `eps_d` ε_D in (0, 1).
///
/// Evaluated in the cancellation-free form p ε_D/(ρ_m v0²) = 2/(1 + sqrt(1 + 4x)),
/// x = ρ_m v0²/(Eε_D²). (Eq. 17 as printed is not used: see the crate docs.)
pub fn steady_pressure(density: f64, v0: f64, modulus: f64, eps_d: f64) -> Result<f64, FoamError> {
    positive("density", density)?;
    positive("v0", v0)?;
    if modulus.is_nan() || modulus <= 0.0 {
        return Err(FoamError::InvalidParameter {
            name: "modulus",
            value: modulus,
            allowed: "> 0 (+inf allowed)",
        });
    }
    open_interval("eps_d", eps_d, 0.0, 1.0, "finite and in (0, 1)")?;
    let rho_v2 = density * v0 * v0;
    let x = rho_v2 / (modulus * eps_d * eps_d);
    Ok(rho_v2 / eps_d * 2.0 / (1.0 + (1.0 + 4.0 * x).sqrt()))
}

/// Normalised steady pressure p̄_ss = p_ss/(ρ̄ρ_s v0²) [-] from Eqs. (15)–(16) written in
/// the discrete model's groups: ρ_m v0²/E = 4ρ̄v̄0²/(3√3), ε_D from Eq. (12).
///
/// `rel_density` ρ̄, `v_bar` v̄0 (Eq. 11), `rho_max` ρ̄_max.
pub fn normalised_steady_pressure(
    rel_density: f64,
    v_bar: f64,
    rho_max: f64,
) -> Result<f64, FoamError> {
    let eps_d = densification_strain(rel_density, rho_max)?;
    positive("v_bar", v_bar)?;
    let x = 4.0 * rel_density * v_bar * v_bar / (3.0 * 3.0_f64.sqrt()) / (eps_d * eps_d);
    Ok(2.0 / (1.0 + (1.0 + 4.0 * x).sqrt()) / eps_d)
}

/// Lock-up strain ε_L = ε_D + p/E [-] behind the shock (Eq. 14) at pressure `pressure`
/// \[Pa\], modulus `modulus` \[Pa\] and densification strain `eps_d` [-].
pub fn lockup_strain(pressure: f64, modulus: f64, eps_d: f64) -> Result<f64, FoamError> {
    non_negative("pressure", pressure)?;
    positive("modulus", modulus)?;
    open_interval("eps_d", eps_d, 0.0, 1.0, "finite and in (0, 1)")?;
    Ok(eps_d + pressure / modulus)
}

/// Lagrangian plastic shock speed c_pl = v0/ε_L [m/s] (Eq. 13a) for a jump in velocity
/// `velocity_jump` [m/s] and lock-up strain `lockup_strain` [-].
pub fn shock_speed(velocity_jump: f64, lockup_strain: f64) -> Result<f64, FoamError> {
    positive("velocity_jump", velocity_jump)?;
    positive("lockup_strain", lockup_strain)?;
    Ok(velocity_jump / lockup_strain)
}

/// Steady pressure on a fixed target predicted by the jump conditions **of the FE foam
/// model of this crate** \[Pa\], which differs from Eq. (15) by its small static strength
/// σ_c (Eq. A5). Not a paper equation; derived here so that FE results can be checked
/// more tightly than against Eq. (15):
///
/// * an elastic precursor of amplitude σ_c runs ahead at c_L = sqrt(E/ρ_m) and
///   decelerates the incoming foam to v_a = v0 − σ_c/(ρ_m c_L);
/// * behind the plastic shock the plastic strain is locked at ε_D and the elastic strain is
///   p/E, while ahead of it the strain is σ_c/E;
/// * mass and momentum jumps then give (p − σ_c)(ε_D + (p − σ_c)/E) = ρ_m v_a², i.e.
///   p = σ_c + [Eq. (15) evaluated with v_a].
///
/// `plateau` σ_c \[Pa\] ≥ 0 must be small enough that v_a > 0.
pub fn steady_pressure_with_plateau(
    density: f64,
    v0: f64,
    modulus: f64,
    eps_d: f64,
    plateau: f64,
) -> Result<f64, FoamError> {
    positive("density", density)?;
    positive("v0", v0)?;
    positive("modulus", modulus)?;
    non_negative("plateau", plateau)?;
    let c_l = (modulus / density).sqrt();
    let v_a = v0 - plateau / (density * c_l);
    if v_a.is_nan() || v_a <= 0.0 {
        return Err(FoamError::InvalidDerived {
            name: "v0 - plateau/(density*c_L)",
            value: v_a,
            allowed: "> 0 (plateau stress too large for this impact)",
        });
    }
    Ok(plateau + steady_pressure(density, v_a, modulus, eps_d)?)
}

/// Plastic-collision momentum transfer Ī_t^ss = I_t^ss/I_0 = M̄/(1 + M̄) [-] (Eq. 22) for
/// the mass ratio `mass_ratio` M̄ = M_t/M_s (Eq. 19b).
pub fn plastic_collision_impulse_ratio(mass_ratio: f64) -> Result<f64, FoamError> {
    positive("mass_ratio", mass_ratio)?;
    Ok(mass_ratio / (1.0 + mass_ratio))
}

/// Plastic-collision steady-state time t̂_ss = t_ss v0/H = ε_D(1 + 1/(2M̄)) [-] (Eq. 23).
pub fn plastic_collision_time(eps_d: f64, mass_ratio: f64) -> Result<f64, FoamError> {
    open_interval("eps_d", eps_d, 0.0, 1.0, "finite and in (0, 1)")?;
    positive("mass_ratio", mass_ratio)?;
    Ok(eps_d * (1.0 + 0.5 / mass_ratio))
}

/// Momentum transfer of a single particle with restitution `restitution` e ∈ [0, 1]:
/// Ī_t^ss = M̄/(1 + M̄)·(1 + e) [-] (Eq. 20).
pub fn single_particle_impulse_ratio(mass_ratio: f64, restitution: f64) -> Result<f64, FoamError> {
    positive("mass_ratio", mass_ratio)?;
    if !(restitution.is_finite() && (0.0..=1.0).contains(&restitution)) {
        return Err(FoamError::InvalidParameter {
            name: "restitution",
            value: restitution,
            allowed: "finite and in [0, 1]",
        });
    }
    Ok(mass_ratio / (1.0 + mass_ratio) * (1.0 + restitution))
}

/// Viscosity η [Pa·s] that gives the shock width `shock_width` w \[m\] (Eq. A6 inverted:
/// η = w ρ_m v0/ε_D).
pub fn viscosity_for_shock_width(
    shock_width: f64,
    eps_d: f64,
    density: f64,
    v0: f64,
) -> Result<f64, FoamError> {
    positive("shock_width", shock_width)?;
    open_interval("eps_d", eps_d, 0.0, 1.0, "finite and in (0, 1)")?;
    positive("density", density)?;
    positive("v0", v0)?;
    Ok(shock_width * density * v0 / eps_d)
}

/// Shock width w = η ε_D/(ρ_m v0) \[m\] of a foam of viscosity `viscosity` η [Pa·s] (Eq. A6).
pub fn shock_width(viscosity: f64, eps_d: f64, density: f64, v0: f64) -> Result<f64, FoamError> {
    positive("viscosity", viscosity)?;
    open_interval("eps_d", eps_d, 0.0, 1.0, "finite and in (0, 1)")?;
    positive("density", density)?;
    positive("v0", v0)?;
    Ok(viscosity * eps_d / (density * v0))
}

/// The initial viscous transient of a rigid (E → ∞), strengthless (σ_pl = 0) viscous foam
/// hitting a fixed wall (Appendix A, Eqs. A7–A15): v = v0 erf(x/(2√(κt))), κ = η/ρ_m.
///
/// Eq. (A11) is printed as p = v0 sqrt(ηρ/(κt)), which is not dimensionally consistent;
/// differentiating Eq. (A10) gives p = η ∂v/∂x|₀ = v0 sqrt(ηρ/(πt)), which is also the form
/// that Eqs. (A14) and (A15) follow from. That form is used here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViscousTransient {
    density: f64,
    v0: f64,
    viscosity: f64,
    eps_d: f64,
}

impl ViscousTransient {
    /// `density` ρ_m [kg/m³], `v0` [m/s], `viscosity` η [Pa·s], `eps_d` ε_D [-].
    pub fn new(density: f64, v0: f64, viscosity: f64, eps_d: f64) -> Result<Self, FoamError> {
        positive("density", density)?;
        positive("v0", v0)?;
        positive("viscosity", viscosity)?;
        open_interval("eps_d", eps_d, 0.0, 1.0, "finite and in (0, 1)")?;
        Ok(Self {
            density,
            v0,
            viscosity,
            eps_d,
        })
    }

    /// Diffusivity κ = η/ρ_m [m²/s] (Eq. A9).
    pub fn diffusivity(&self) -> f64 {
        self.viscosity / self.density
    }

    /// Wall pressure p(t) = v0 sqrt(ηρ_m/(πt)) \[Pa\] at time `t` \[s\] > 0 (Eq. A11, see the
    /// type docs); valid for t ≤ t_c of [`Self::end_time`].
    pub fn pressure(&self, t: f64) -> f64 {
        self.v0 * (self.viscosity * self.density / (std::f64::consts::PI * t)).sqrt()
    }

    /// Impulse delivered to the wall by time `t` \[s\]: ∫₀ᵗ p dt = 2 v0 sqrt(ηρ_m t/π)
    /// [N·s/m²] (integral of Eq. A11).
    pub fn impulse(&self, t: f64) -> f64 {
        2.0 * self.v0 * (self.viscosity * self.density * t / std::f64::consts::PI).sqrt()
    }

    /// Strain rate at the wall ε̇(0, t) = v0/sqrt(πκt) [1/s] (Eq. A12).
    pub fn strain_rate(&self, t: f64) -> f64 {
        self.v0 / (std::f64::consts::PI * self.diffusivity() * t).sqrt()
    }

    /// Strain at the wall ε(0, t) = 2 v0 sqrt(t/(πκ)) [-] (Eq. A13).
    pub fn strain(&self, t: f64) -> f64 {
        2.0 * self.v0 * (t / (std::f64::consts::PI * self.diffusivity())).sqrt()
    }

    /// Time at which the wall strain reaches ε_D: t_c = ε_D² η π/(4 v0² ρ_m) \[s\] (Eq. A14).
    pub fn end_time(&self) -> f64 {
        self.eps_d * self.eps_d * self.viscosity * std::f64::consts::PI
            / (4.0 * self.v0 * self.v0 * self.density)
    }

    /// Wall pressure at t_c: p = 2ρ_m v0²/(π ε_D) \[Pa\] (Eq. A15).
    pub fn end_pressure(&self) -> f64 {
        2.0 * self.density * self.v0 * self.v0 / (std::f64::consts::PI * self.eps_d)
    }

    /// The pressure the transient rises to afterwards, ρ_m v0²/ε_D \[Pa\] (Eq. 15 with E → ∞).
    pub fn final_pressure(&self) -> f64 {
        self.density * self.v0 * self.v0 / self.eps_d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq15_stable_form_matches_printed_form() {
        let (rho, v0, e, ed) = (540.0, 500.0, 9.48e9, 0.7);
        let p = steady_pressure(rho, v0, e, ed).unwrap();
        let printed = {
            let a = e * ed * ed / (2.0 * rho * v0 * v0);
            a * ((1.0 + 4.0 * rho * v0 * v0 / (e * ed * ed)).sqrt() - 1.0) * rho * v0 * v0 / ed
        };
        assert!((p - printed).abs() < 1e-10 * p);
        // The root satisfies Eqs. 13–14: p (ε_D + p/E) = ρ v0².
        assert!((p * (ed + p / e) - rho * v0 * v0).abs() < 1e-10 * rho * v0 * v0);
    }

    #[test]
    fn transient_eqs_a11_a15_are_consistent() {
        let tr = ViscousTransient::new(540.0, 500.0, 700.0, 0.7).unwrap();
        let tc = tr.end_time();
        assert!((tr.strain(tc) - 0.7).abs() < 1e-12);
        assert!((tr.pressure(tc) - tr.end_pressure()).abs() < 1e-9 * tr.end_pressure());
        // p = η ε̇ at the wall (Eq. A8 with A12).
        assert!((tr.pressure(tc) - 700.0 * tr.strain_rate(tc)).abs() < 1e-9 * tr.pressure(tc));
    }
}
