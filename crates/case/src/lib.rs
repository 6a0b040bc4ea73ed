//! sandslug's problems: the case file and its validation, the column generator and importers,
//! the three boundary-value problems of the paper (A: fixed target, B: free target, C:
//! unconstrained column) built on the `dem` engine, and the observables of docs/physics.md §5.

#![forbid(unsafe_code)]

pub mod checkpoint;
pub mod error;
pub mod foam_model;
pub mod initial;
pub mod packing;
pub mod profile;
pub mod run;
pub mod sandwich;
pub mod series;
pub mod setup;
pub mod shock;
pub mod spec;
mod validate;

pub use error::CaseError;
pub use initial::{
    parse_csv_xy, parse_lammps_data, validate_column, write_lammps_data, ImportedDisc,
};
pub use packing::{
    generate_column, generate_column_with_stats, Lateral, PackingSpec, PackingStats, Relaxation,
};
pub use run::{summarise, ParticleSnapshot, Run, RunInfo, SteadyDetector, Summary};
pub use spec::{Case, CaseFile};
