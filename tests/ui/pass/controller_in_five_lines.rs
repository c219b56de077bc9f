// The README's five lines: a controller in a user crate.
use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(pub Pd = "../../../../rules/pd.fz");

fn main() {
    let command = Pd::eval(&PdInput { error: 0.3, rate: -0.1 }).command;
    assert!(command > 0.0 && command < 1.0, "{command}");
    let (_, strengths) = Pd::eval_traced(&PdInput { error: 0.3, rate: -0.1 });
    assert_eq!(strengths.len(), Pd::RULE_COUNT);
}
