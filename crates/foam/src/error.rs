//! The crate's single error type.
//!
//! Every public entry point validates its input and returns a [`FoamError`] instead of
//! panicking. Each variant carries the offending value(s) and the message names the
//! parameter, its value and the allowed range.

use thiserror::Error;

/// Everything that can go wrong in this crate: all of it is bad user input or a run that
/// would exceed a configured work limit.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FoamError {
    /// A real-valued parameter is not finite or outside its allowed range.
    #[error("invalid {name} = {value:e}: must be {allowed}")]
    InvalidParameter {
        /// Name of the parameter, as spelled in the API (e.g. `"v0"`, `"material.kn"`).
        name: &'static str,
        /// The rejected value (SI units of that parameter).
        value: f64,
        /// Human-readable allowed range, e.g. `"finite and > 0"`.
        allowed: &'static str,
    },
    /// An integer (count) parameter is outside its allowed range.
    #[error("invalid {name} = {value}: must be {allowed}")]
    InvalidCount {
        /// Name of the parameter (e.g. `"cfg.elements"`).
        name: &'static str,
        /// The rejected value.
        value: u64,
        /// Human-readable allowed range.
        allowed: &'static str,
    },
    /// The relative density is not below the maximum (densified) relative density, so the
    /// densification strain of Eq. (12) would not be positive.
    #[error(
        "invalid material.rel_density = {rel_density}: must be < material.rho_max = {rho_max} \
         (Eq. 12 needs a positive densification strain)"
    )]
    DensityNotBelowMaximum {
        /// ρ̄ [-].
        rel_density: f64,
        /// ρ̄_max [-].
        rho_max: f64,
    },
    /// A derived quantity (from several valid inputs together) is out of range, e.g. the
    /// column so short that it holds less than one element per shock width.
    #[error("invalid {name} = {value:e} (derived from the inputs): must be {allowed}")]
    InvalidDerived {
        /// Name of the derived quantity.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Allowed range.
        allowed: &'static str,
    },
    /// The run would need more time steps × elements than the configured work limit.
    #[error(
        "run too large: {steps} steps x {elements} elements = {work:e} element-steps exceeds \
         cfg.max_work = {limit:e} (coarsen the mesh, shorten end_time or raise cfg.max_work)"
    )]
    WorkLimit {
        /// Number of time steps the run would need.
        steps: u64,
        /// Number of elements.
        elements: u64,
        /// steps × elements.
        work: f64,
        /// The configured limit.
        limit: f64,
    },
    /// A sandwich core element has collapsed to zero length: its linear densified law cannot
    /// carry the pressure (see `sandwich::Sandwich::collapsed`).
    #[error(
        "the sandwich core collapsed at t = {time:e} s (element {element}): a densified core \
         carries at most core.modulus x (1 - core.densification_strain) = {limit:e} Pa; raise \
         core.modulus or core.thickness"
    )]
    CoreCollapsed {
        /// Time of the row at which it was found \[s\].
        time: f64,
        /// The first collapsed element (0 at the front face).
        element: usize,
        /// E_c (1 − ε_D,c) \[Pa\].
        limit: f64,
    },
    /// The run would record more output rows than allowed.
    #[error(
        "too many output samples: {samples} (end_time / output_interval) exceeds the limit \
         {limit}; increase output_interval"
    )]
    OutputLimit {
        /// Number of rows the run would record.
        samples: u64,
        /// Maximum allowed.
        limit: u64,
    },
}

/// Check that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, FoamError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(FoamError::InvalidParameter {
            name,
            value,
            allowed: "finite and > 0",
        })
    }
}

/// Check that `value` is finite and ≥ 0.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, FoamError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(FoamError::InvalidParameter {
            name,
            value,
            allowed: "finite and >= 0",
        })
    }
}

/// Check that `value` lies in the open interval (lo, hi); `allowed` describes it.
pub(crate) fn open_interval(
    name: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
    allowed: &'static str,
) -> Result<f64, FoamError> {
    if value.is_finite() && value > lo && value < hi {
        Ok(value)
    } else {
        Err(FoamError::InvalidParameter {
            name,
            value,
            allowed,
        })
    }
}
