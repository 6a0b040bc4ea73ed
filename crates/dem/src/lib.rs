//! sandslug dem crate.
