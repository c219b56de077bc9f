//! `fuzzy_controller!`'s errors, as `.stderr` snapshots (trybuild).
//!
//! Compile-fail cases only: trybuild checks them with `cargo check`, while one case that must
//! build and run made it compile every dependency in full a second time (the README's
//! five-line example is a test in `macro_vs_engine.rs` instead).
//!
//! trybuild builds in `target/tests/trybuild/fuzzy-tests`, so the rule files are named from
//! there (`../../../../tests/ui/...`).

#[test]
fn macro_errors() {
    let cases = trybuild::TestCases::new();
    cases.compile_fail("ui/*.rs");
}
