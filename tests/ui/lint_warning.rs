// A lint warning of the rule file is a compiler warning at the invocation (here made an error
// by `deny(deprecated)`, the lint the warning travels as, so that trybuild sees it).
#![deny(deprecated)]
use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Gap = "../../../../tests/ui/lint_warning.fz");

fn main() {
    let _ = Gap::eval(&GapInput { x: 1.0 }).y;
}
