//! sandslug viz crate.
