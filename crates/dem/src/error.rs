//! The engine's error type.

use thiserror::Error;

/// Everything that can go wrong inside the engine. Variants carry the data a user needs to act.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DemError {
    /// A model coefficient is outside its allowed range.
    #[error("{name} = {value} is out of range: {allowed}")]
    BadParameter {
        /// Parameter name as the user knows it.
        name: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// The time step exceeds the stability limit of the contact spring.
    #[error(
        "time step {dt:.6e} s exceeds the stability limit {limit:.6e} s (1/ω_0 of the disc–disc \
         spring, about t_c/π); lower run.dt_fraction"
    )]
    UnstableTimeStep {
        /// Requested time step [s].
        dt: f64,
        /// Largest admissible time step [s].
        limit: f64,
    },
    /// A non-finite position, velocity or force appeared.
    #[error(
        "step {step}: disc {id} has a non-finite state (x = {x}, y = {y}); the run went unstable — \
         lower run.dt_fraction (Δt = t_c × dt_fraction)"
    )]
    NonFinite {
        /// Step number.
        step: u64,
        /// Stable disc id.
        id: u32,
        /// x1 position [m].
        x: f64,
        /// x2 position [m].
        y: f64,
    },
    /// Two discs (or a disc and a wall) overlap by more than the allowed fraction of D.
    #[error(
        "step {step}: disc {id} overlaps {other} by {overlap_over_d:.3} D (limit {limit:.2} D); \
         the contacts are too soft for this impact or the time step too large — lower \
         run.dt_fraction or raise particles.stiffness"
    )]
    Overlap {
        /// Step number.
        step: u64,
        /// Stable disc id.
        id: u32,
        /// What it overlaps ("disc 17", "the target", "a side wall").
        other: String,
        /// Overlap over D.
        overlap_over_d: f64,
        /// Allowed overlap over D.
        limit: f64,
    },
    /// A disc left the domain (through the target or a side wall).
    #[error(
        "step {step}: disc {id} escaped the domain at (x = {x:.6e} m, y = {y:.6e} m) through {through}; \
         lower run.dt_fraction"
    )]
    Escaped {
        /// Step number.
        step: u64,
        /// Stable disc id.
        id: u32,
        /// x1 position [m].
        x: f64,
        /// x2 position [m].
        y: f64,
        /// Which boundary.
        through: &'static str,
    },
    /// The set-up is inconsistent (sizes, counts).
    #[error("invalid set-up: {0}")]
    Setup(String),
    /// A checkpoint could not be decoded.
    #[error("{0}")]
    Checkpoint(String),
}
