// A rule file with a mistake: one error with file:line:col and the snippet, and no cascade
// from the uses of the type below (the macro emits a stub).
use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Heater = "../../../../tests/ui/bad.fz");

fn main() {
    let _ = Heater::eval(&HeaterInput::default());
}
