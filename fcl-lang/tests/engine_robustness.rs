//! Documented results for NaN, infinite and out-of-range inputs, as properties.

use fcl_lang::{compile, Controller, Engine, SourceFile};
use proptest::prelude::*;

fn rules_file(name: &str) -> Controller {
    let path = format!("{}/../rules/{name}", env!("CARGO_MANIFEST_DIR"));
    let file = SourceFile::new(name, std::fs::read_to_string(path).unwrap());
    compile(&file).unwrap().remove(0)
}

/// A controller with curved inputs and outputs, a Sugeno output and every kind of antecedent.
const MIXED: &str = "controller mixed {
    input x in [-2, 2] { neg = z(-2, 0)  mid = gauss(0, 0.5)  pos = sigmoid(1, 4) }
    input y in [0, 10] { low = ramp(5, 0)  high = bell(10, 3, 2) }
    output u in [-1, 1] { defuzzify = bisector  down = gauss(-0.5, 0.3)  up = pi(0, 0.3, 0.6, 1) }
    output v in [-50, 50] { defuzzify = weighted_average  a = linear(3 * x - 2 * y + 1)  b = constant(-4) }
    and = prod  or = probsum  aggregation = sum
    rules {
        if x is neg and y is not low then u is down, v is a
        if x is very mid or y is somewhat high then u is up with 0.7
        if not (x is pos) then v is b
        if x is extremely pos then u is up, v is a with 0.4
    }
}";

fn mixed() -> Controller {
    compile(&SourceFile::new("mixed.fz", MIXED))
        .unwrap()
        .remove(0)
}

/// Any f64 a caller might pass: ordinary values, huge values, infinities and NaN.
fn any_input() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -20.0..20.0f64,
        1 => prop::num::f64::ANY,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
    ]
}

fn check_controller(c: &Controller, inputs: &[f64]) -> Result<(), TestCaseError> {
    let engine = Engine::new(c);
    let outputs = engine.eval(inputs).unwrap();
    for (o, value) in c.outputs.iter().zip(&outputs) {
        prop_assert!(
            value.is_finite(),
            "{} = {value} for {inputs:?}",
            o.variable.name
        );
        let r = o.variable.range;
        prop_assert!(
            (r.lo..=r.hi).contains(value),
            "{} = {value} outside its range",
            o.variable.name
        );
    }
    // Out-of-range (and infinite) inputs give exactly the output of the clamped input.
    let clamped: Vec<f64> = inputs
        .iter()
        .zip(&c.inputs)
        .map(|(x, v)| {
            if x.is_nan() {
                *x
            } else {
                x.clamp(v.range.lo, v.range.hi)
            }
        })
        .collect();
    let at_clamped = engine.eval(&clamped).unwrap();
    for (a, b) in outputs.iter().zip(&at_clamped) {
        prop_assert_eq!(
            a.to_bits(),
            b.to_bits(),
            "{:?} vs clamped {:?}",
            inputs,
            clamped
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn tipper_outputs_are_finite_and_clamped(service in any_input(), food in any_input()) {
        check_controller(&rules_file("tipper.fz"), &[service, food])?;
    }

    #[test]
    fn pd_outputs_are_finite_and_clamped(error in any_input(), rate in any_input()) {
        check_controller(&rules_file("pd.fz"), &[error, rate])?;
    }

    #[test]
    fn mixed_outputs_are_finite_and_clamped(x in any_input(), y in any_input()) {
        check_controller(&mixed(), &[x, y])?;
    }

    /// A NaN input has membership 0 in every term: for the tipper, a NaN food score acts as a
    /// food score of 5, where neither `rancid` nor `delicious` holds.
    #[test]
    fn nan_food_acts_as_no_membership(service in -5.0..15.0f64) {
        let tipper = rules_file("tipper.fz");
        let engine = Engine::new(&tipper);
        let nan = engine.eval(&[service, f64::NAN]).unwrap();
        let neutral = engine.eval(&[service, 5.0]).unwrap();
        prop_assert_eq!(nan[0].to_bits(), neutral[0].to_bits());
    }

    /// Every pd rule needs `error`: with a NaN error no rule fires and the output is its default.
    #[test]
    fn nan_error_gives_the_default(rate in any_input()) {
        let pd = rules_file("pd.fz");
        prop_assert_eq!(Engine::new(&pd).eval(&[f64::NAN, rate]).unwrap()[0], pd.outputs[0].default);
    }
}

#[test]
fn nan_makes_not_fully_true_and_drops_out_of_linear_terms() {
    let c = mixed();
    let engine = Engine::new(&c);
    let trace = engine.eval_traced(&[f64::NAN, 2.0]).unwrap();
    // `not (x is pos)` with no membership in `pos` is fully true.
    assert_eq!(trace.rule_strengths[2], 1.0);
    // `x is neg and ...`: 0.
    assert_eq!(trace.rule_strengths[0], 0.0);
    // v: term b fully active (rule 3), term a inactive, so v = -4.
    assert_eq!(trace.outputs[1], -4.0);
    // With y NaN too, only rule 3 fires for v, and nothing fires for u: u takes its default.
    let both = engine.eval_traced(&[f64::NAN, f64::NAN]).unwrap();
    assert_eq!(both.outputs, vec![0.0, -4.0]);
}

#[test]
fn linear_terms_skip_nan_inputs() {
    let text = "controller c {
        input x in [0, 10] { any = ramp(0, 10)  none = ramp(10, 0) }
        input y in [0, 10] { any = ramp(0, 10) }
        output v in [-100, 100] { defuzzify = weighted_average  a = linear(2 * x + 3 * y + 1) }
        rules { if x is any or x is not none then v is a }
    }";
    let c = compile(&SourceFile::new("lin.fz", text)).unwrap().remove(0);
    // y is NaN: the term is 2 * 5 + 1.
    assert_eq!(Engine::new(&c).eval(&[5.0, f64::NAN]).unwrap()[0], 11.0);
}

#[test]
fn wrong_input_count_is_an_error_not_a_panic() {
    let pd = rules_file("pd.fz");
    let err = Engine::new(&pd).eval(&[0.1]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "controller `pd` has 2 inputs, 1 values were given"
    );
    let err = Engine::new(&pd).eval_named(&[("errr", 0.1)]).unwrap_err();
    assert_eq!(err.to_string(), "controller `pd` has no input `errr`");
}
