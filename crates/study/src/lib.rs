//! sandslug's studies and interop, the library behind the `sandslug` binary: a case run into
//! an output folder with its files, figures and report ([`execute`]), the DEM run driver with
//! its progress observer ([`driver`]), checkpoints and resume ([`checkpoints`]) and requests to
//! stop ([`interrupt`]), parametric sweeps ([`sweep`]), the paper's figures redrawn from built-in
//! sweeps with their claims checked ([`paper`]), DEM against both foam models ([`compare`]),
//! LAMMPS export and comparison ([`lammps`]), the benchmark cases ([`bench`]) and the derived
//! values of a case ([`check`]). Case files are loaded with `--set` overrides by [`config`].
//!
//! User errors are [`config::InputError`]s; a run stopped on request after writing its
//! checkpoint is an [`Interrupted`] error.

#![forbid(unsafe_code)]

/// The engine's passes, for `--kernel`.
pub use dem::Kernel;
pub mod bench;
pub mod check;
pub mod checkpoints;
pub mod compare;
pub mod config;
pub mod driver;
pub mod execute;
pub mod figures;
pub mod interrupt;
pub mod lammps;
pub mod output;
pub mod paper;
pub mod report;
pub mod snapshots;
pub mod sweep;

/// A run stopped by its [`interrupt::Interrupt`] (SIGINT or SIGTERM) after writing its
/// checkpoint, or a sweep stopped before its last point (the binary exits with code 130).
#[derive(Debug, thiserror::Error)]
#[error("{message}")]
pub struct Interrupted {
    /// What happened and how to resume.
    pub message: String,
}
