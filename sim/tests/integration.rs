//! The simulator's integration tests, one module per file, in one test binary: one link and
//! one set of monomorphised dependencies instead of one per file (see the README's build times).
//! Run one file's tests with `cargo test -p sim --test integration MODULE::`.

mod batch;
mod cli;
mod control;
mod environment;
mod experiment;
mod fuzz;
mod lanes_physics;
mod mission;
mod physics;
mod physics_replay;
mod physics_validation;
mod rotorpy;
mod tune;
