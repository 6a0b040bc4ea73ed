//! sandslug foam crate.
