//! fcl-lang's integration tests, one module per file, in one test binary: one link and one
//! set of monomorphised dependencies instead of one per file (see the README's build times).
//! Run one file's tests with `cargo test -p fcl-lang --test integration MODULE::`.

mod common;
#[path = "fuzz_support/mod.rs"]
mod fuzz_support;
#[path = "fcl/support.rs"]
mod support;

mod chained;
#[cfg(feature = "cli")]
mod cli;
#[cfg(feature = "cli")]
mod cli_hardening;
#[cfg(feature = "cli")]
mod cli_tools;
mod codegen_snapshots;
#[cfg(feature = "cli")]
mod convert_cli;
mod diagnostics;
mod engine_brute_force;
mod engine_exact;
mod engine_robustness;
mod fcl_errors;
mod fcl_read;
mod fcl_roundtrip;
mod fis_fixtures;
mod fll_errors;
mod fll_roundtrip;
mod fmt;
mod formulas;
mod fuzz_readers;
mod fuzzylite_fixtures;
mod hardening;
mod hold;
mod ir_snapshots;
mod jfuzzylogic;
mod lint;
#[cfg(feature = "cli")]
mod lint_cli;
mod lint_planted;
mod parser_fuzz;
mod per_output;
mod plot;
mod tunables;
