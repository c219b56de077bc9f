// A rule file with a mistake: one error with file:line:col and the snippet, and no cascade
// from the uses of the type below (the macro emits a stub).
use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Heater = "../../../../tests/ui/bad.fz");

fn main() {
    // The stub keeps the real fields, so these uses raise no errors of their own.
    let out = Heater::eval(&HeaterInput { temperature: 20.0 });
    let _ = out.power;
}
