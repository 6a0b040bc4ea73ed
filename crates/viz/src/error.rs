//! The single error type of the crate.

/// Everything that can go wrong while producing a picture, a file image or
/// parsing a dump. Every variant carries the data needed to say what was wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VizError {
    /// A requested picture size is zero or larger than the crate allows.
    #[error("invalid image size {width}×{height} px (each side must be 1..={max} px)")]
    InvalidSize {
        /// Requested width, pixels.
        width: u32,
        /// Requested height, pixels.
        height: u32,
        /// Largest allowed side, pixels.
        max: u32,
    },
    /// Parallel input slices have different lengths.
    #[error("length mismatch: `{what}` has {got} entries, expected {expected}")]
    LengthMismatch {
        /// Name of the offending input.
        what: &'static str,
        /// Length of the reference input.
        expected: usize,
        /// Length actually supplied.
        got: usize,
    },
    /// A scalar input that must be finite (or positive) is not.
    #[error("invalid value for `{what}`: {value}")]
    InvalidValue {
        /// Name of the offending input.
        what: &'static str,
        /// The value supplied.
        value: f64,
    },
    /// A textual input (flag, name) is not acceptable.
    #[error("invalid `{what}`: {value:?} ({reason})")]
    InvalidText {
        /// Name of the offending input.
        what: &'static str,
        /// The text supplied.
        value: String,
        /// Why it was rejected.
        reason: &'static str,
    },
    /// The embedded font could not be loaded or registered.
    #[error("font error: {0}")]
    Font(String),
    /// The plotting backend failed while drawing.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Encode(String),
    /// A LAMMPS text dump could not be parsed.
    #[error("dump parse error at line {line}: {message}")]
    Parse {
        /// 1-based line number in the input text.
        line: usize,
        /// What was wrong there.
        message: String,
    },
}
