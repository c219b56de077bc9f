// A lint the rule file denies is a compile error at the invocation, with the lint rendered;
// the stub keeps the fields.
use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Gap = "../../../../tests/ui/lint_denied.fz");

fn main() {
    let _ = Gap::eval(&GapInput { x: 1.0 }).y;
}
