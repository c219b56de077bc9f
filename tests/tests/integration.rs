//! The cross-crate tests, one module per file, in one test binary: one link instead of one per
//! file (see the README's build times). `compile_fail` stays its own binary: trybuild runs cargo.
//! Run one file's tests with `cargo test -p fuzzy-tests --test integration MODULE::`.

mod differential;
mod lanes;
mod macro_vs_engine;
mod rules;
