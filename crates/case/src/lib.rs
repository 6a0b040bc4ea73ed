//! sandslug case crate.
