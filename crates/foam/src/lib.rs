//! # sandslug foam: the foam analogue of a sand column
//!
//! Pingle, Fleck, Wadley & Deshpande (2012) show that a constrained column of sand
//! particles hitting a rigid target behaves like a foam projectile of the same density
//! ρ_m = ρ̄ρ_s, densification strain ε_D = 1 − ρ̄/ρ̄_max (Eq. 12) and modulus
//! E = 3√3 K_n/(4b) (Eq. 16). This crate provides
//!
//! * [`closed`]: the closed forms — Eq. (11), (12), (13)–(15) (steady pressure), (16),
//!   (20), (22), (23) and the viscous transient of Appendix A (Eqs. A6, A11–A15);
//! * [`ode`]: the plastic-collision model of §4.4 (Eqs. 21a–c), integrated by RK4, with its
//!   analytic solution;
//! * [`fe`]: a 1D Lagrangian finite-element model of the foam (Appendix A) hitting a fixed
//!   or free rigid target, or a sandwich structure, through a compression-only contact;
//! * [`sandwich`]: the sandwich structure a column may strike (front face, crushable core as
//!   a 1D Lagrangian column, free or supported back face), with the closed forms of its
//!   stage-II response.
//!
//! No I/O, no clock, no environment; bad input gives a [`FoamError`], never a panic.
//!
//! ## Units and signs
//! SI throughout, per unit target area where a quantity is areal (kg/m², N·s/m², J/m²).
//! x2 points up, the foam moves in −x2 and the target is at the bottom. Histories report
//! momenta, impulses and velocities **positive in −x2** (the direction of the foam's
//! motion): the target impulse I_t is positive when it pushes the target in −x2. Stresses
//! and pressures are compressive-positive; strains are nominal compressive strains.
//!
//! ## Notes on the paper
//! * Eq. (17) as printed carries factors D/b that do not follow from Eqs. (15)–(16); the
//!   crate uses Eqs. (15)–(16) (see [`closed::normalised_steady_pressure`]). With
//!   ρ̄ = 0.2, v̄0 = 0.304 they give p̄_ss = 1.257 (p̄_ss ε_D = 0.9775).
//! * Eq. (A11) as printed, p = v0 sqrt(ηρ/(κt)), is not dimensionally consistent; the form
//!   that follows from Eqs. (A8), (A10) and leads to Eqs. (A14)–(A15) is
//!   p = v0 sqrt(ηρ/(πt)) ([`closed::ViscousTransient`]).
//!
//! ## Example
//! ```
//! use foam::{run_fe, run_ode, Column, FeConfig, FoamMaterial, Target};
//! let mat = FoamMaterial::reference(0.2);
//! let h = mat.height_for_areal_mass(135.0).unwrap(); // M_s = 135 kg/m²
//! let target = Target::Free { areal_mass: 135.0 };    // M̄ = 1
//! let ode = run_ode(&mat, 500.0, h, target, 1e-5).unwrap();
//! let cfg = FeConfig { elements: 200, stop_at_steady: true, ..FeConfig::default() };
//! let fe = run_fe(&mat, 500.0, Column::Finite { height: h }, target, &cfg, 2e-3, 1e-5).unwrap();
//! let i0 = fe.initial_momentum;
//! assert!(fe.final_target_impulse() / i0 > 0.45);
//! assert!(ode.history.final_target_impulse() / i0 > 0.49);
//! ```

#![forbid(unsafe_code)]

pub mod closed;
pub mod error;
pub mod fe;
pub mod history;
pub mod ode;
pub mod params;
pub mod sandwich;

pub use error::FoamError;
pub use fe::{fe_setup, run_fe, sandwich::run_fe_sandwich, FeConfig, FeSetup};
pub use history::FoamHistory;
pub use ode::{run_ode, OdeHistory, PlasticCollision, PlasticState};
pub use params::{Column, FoamMaterial, Target, DEFAULT_RHO_MAX};
