//! `fuzzy_controller!`'s errors, as `.stderr` snapshots (trybuild).
//!
//! trybuild builds in `target/tests/trybuild/fuzzy-tests`, so the rule files are named from
//! there (`../../../../tests/ui/...`).

#[test]
fn macro_errors() {
    let cases = trybuild::TestCases::new();
    cases.compile_fail("ui/*.rs");
    cases.pass("ui/pass/*.rs");
}
