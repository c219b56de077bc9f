//! Formula terms (`function("...")`, fuzzylite's `Function`) and the other fuzzylite and
//! pyfuzzylite 8 constructs the FLL reader maps: `x is any`, `Binary`, an empty range on an
//! unclamped weighted output.

use fcl_lang::formats::{fll, fz};
use fcl_lang::ir::Shape;
use fcl_lang::{compile, Controller, Engine, SourceFile};

fn one(text: &str) -> Controller {
    let file = SourceFile::new("f.fz", text);
    compile(&file)
        .unwrap_or_else(|e| panic!("{}", fcl_lang::diag::render_all_plain(&e, &file)))
        .remove(0)
}

fn errors(text: &str) -> String {
    let file = SourceFile::new("f.fz", text);
    let e = compile(&file).expect_err("must not compile");
    fcl_lang::diag::render_all_plain(&e, &file)
}

const APPROXIMATION: &str = "controller approximation {
    input u in [0, 10] {
        near = triangle(0, 2, 4)
        far  = function(\"min(1, max(0, (x - 3) / 4))\")
    }
    output estimate in [-1, 1] {
        lo = constant(-0.5)
        hi = constant(0.75)
        defuzzify = weighted_average
    }
    output exact in [-1, 1] {
        f = function(\"sin(u) / u\")
        defuzzify = weighted_average
        clamp = false
    }
    output error in [0, 2] {
        d = function(\"fabs(estimate - exact)\")
        defuzzify = weighted_average
    }
    aggregation = sum

    rules {
        if u is near then estimate is lo, exact is f, error is d
        if u is far then estimate is hi, exact is f, error is d
    }
}
";

#[test]
fn formulas_compute_memberships_and_values_from_inputs_and_earlier_outputs() {
    let c = one(APPROXIMATION);
    let engine = Engine::new(&c);
    for u in [1.0_f64, 2.5, 3.5, 6.0, 9.0] {
        let y = engine.eval(&[u]).unwrap();
        let near = (1.0 - (u - 2.0).abs() / 2.0).max(0.0);
        let far = ((u - 3.0) / 4.0).clamp(0.0, 1.0);
        let estimate = (-0.5 * near + 0.75 * far) / (near + far);
        assert!((y[0] - estimate).abs() < 1e-15, "{u}: {y:?}");
        assert!((y[1] - u.sin() / u).abs() < 1e-15, "{u}: {y:?}");
        assert!(
            (y[2] - (estimate - u.sin() / u).abs()).abs() < 1e-15,
            "{u}: {y:?}"
        );
    }
    // At 0, sin(0) / 0 is NaN: the output takes its default, as where no rule fires.
    let y = engine.eval(&[0.0]).unwrap();
    assert_eq!(y[1], c.outputs[1].default, "{y:?}");
}

#[test]
fn formulas_write_and_read_back_in_fz_and_fll() {
    let c = one(APPROXIMATION);
    let text = fz::write(&c);
    // Blanks aside: the writer aligns a block's `=` (the formatter's layout).
    let flat = text.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(flat.contains(r#"f = function("sin(u) / u")"#), "{text}");
    assert!(
        flat.contains(r#"far = function("min(1, max(0, (x - 3) / 4))")"#),
        "{text}"
    );
    assert_eq!(fz::write(&one(&text)), text);
    let written = fll::write(&c).expect("writes");
    assert!(
        written.contains("  term: d Function fabs(estimate - exact)\n"),
        "{written}"
    );
    let again = fll::read(&SourceFile::new("a.fll", written)).expect("reads");
    assert_eq!(fz::write(&again[0]), text);
}

#[test]
fn a_formula_reads_only_what_it_may() {
    // A membership function is a function of `x` alone.
    let text = errors(&APPROXIMATION.replace("(x - 3) / 4", "(u - 3) / 4"));
    assert!(
        text.contains("error[FZE0106]: the membership function `far` reads `u`"),
        "{text}"
    );
    // A weighted output's value reads inputs, not `x`.
    let text = errors(&APPROXIMATION.replace("sin(u) / u", "sin(x) / x"));
    assert!(
        text.contains("the value `f` of `exact` reads `x`"),
        "{text}"
    );
    // An output reads the outputs computed before it, not itself or later ones.
    let text = errors(&APPROXIMATION.replace("sin(u) / u", "error + 1"));
    assert!(
        text.contains("the value `f` of `exact` reads `error`"),
        "{text}"
    );
    assert!(
        text.contains("read outputs declared before `exact`"),
        "{text}"
    );
    // Unknown names and syntax errors point into the formula.
    let text = errors(&APPROXIMATION.replace("sin(u) / u", "sin(uu) / u"));
    assert!(
        text.contains("error[FZE0104]: `uu` is not `x` or a variable"),
        "{text}"
    );
    assert!(text.contains("did you mean `u`?"), "{text}");
    let text = errors(&APPROXIMATION.replace("sin(u) / u", "sin(u / u"));
    assert!(
        text.contains("error[FZE0109]: bad formula: expected `,` or `)`"),
        "{text}"
    );
    assert!(text.contains("f.fz:12:32"), "{text}");
    let text = errors(&APPROXIMATION.replace("function(\"sin(u) / u\")", "function(1)"));
    assert!(
        text.contains("`function` takes one quoted formula"),
        "{text}"
    );
    let text = errors(&APPROXIMATION.replace("triangle(0, 2, 4)", "triangle(\"0\", 2, 4)"));
    assert!(
        text.contains("`triangle` takes numbers, not a formula"),
        "{text}"
    );
}

const FUZZYLITE: &str = "Engine: approximation
InputVariable: inputX
  enabled: true
  range: 0.000 10.000
  lock-range: true
  term: NEAR_1 Triangle 0.000 1.000 2.000
  term: NEAR_2 Triangle 1.000 2.000 3.000
  term: beyond Binary 5 inf
OutputVariable: outputFx
  enabled: true
  range: -1.000 1.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: true
  term: f1 Constant 0.840
  term: f2 Constant 0.450
OutputVariable: trueFx
  enabled: true
  range: -1.000 1.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage Automatic
  default: nan
  lock-previous: true
  term: fx Function sin(inputX)/inputX
OutputVariable: theta
  enabled: true
  range: 0.000 0.000
  lock-range: false
  aggregation: none
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  lock-previous: false
  term: t Function fabs(outputFx-trueFx)
RuleBlock:
  enabled: true
  conjunction: none
  disjunction: none
  implication: none
  activation: General
  rule: if inputX is NEAR_1 then outputFx is f1
  rule: if inputX is NEAR_2 then outputFx is f2
  rule: if inputX is any  then trueFx is fx and theta is t
";

#[test]
fn fuzzylites_function_any_and_an_empty_unclamped_range_read() {
    let import = fll::read_with_notes(&SourceFile::new("a.fll", FUZZYLITE))
        .unwrap_or_else(|e| panic!("{e:?}"));
    let c = &import.controllers[0];
    // `x is any` names a term over the whole range, with a note on the one difference.
    let any = c.inputs[0]
        .terms
        .iter()
        .find(|t| t.name == "any")
        .expect("any");
    assert_eq!(
        any.shape,
        Shape::Rectangle {
            start: 0.0,
            end: 10.0
        }
    );
    let messages: Vec<&str> = import.notes.iter().map(|n| n.message.as_str()).collect();
    assert!(
        messages
            .iter()
            .any(|m| m.contains("`inputX is any`") && m.contains("NaN")),
        "{messages:?}"
    );
    // `range: 0 0` of an unclamped weighted output is widened, with a note.
    assert_eq!(
        (
            c.outputs[2].variable.range.lo,
            c.outputs[2].variable.range.hi
        ),
        (-1.0, 1.0)
    );
    assert!(
        messages.iter().any(|m| m.contains("range [0, 0] is empty")),
        "{messages:?}"
    );
    // `Binary 5 inf` is 1 from 5 to the range's end.
    assert_eq!(
        c.inputs[0].terms[2].shape,
        Shape::Rectangle {
            start: 5.0,
            end: 10.0
        }
    );
    let engine = Engine::new(c);
    let y = engine.eval(&[1.5]).unwrap();
    let want = (0.5 * 0.84 + 0.5 * 0.45) / 1.0;
    assert!((y[0] - want).abs() < 1e-15, "{y:?}");
    assert!((y[1] - 1.5f64.sin() / 1.5).abs() < 1e-15, "{y:?}");
    assert!(
        (y[2] - (want - 1.5f64.sin() / 1.5).abs()).abs() < 1e-15,
        "{y:?}"
    );
}

#[test]
fn a_bad_fuzzylite_formula_is_one_error_at_its_place() {
    let bad = FUZZYLITE.replace("sin(inputX)/inputX", "sin(inputX)/inputY");
    let file = SourceFile::new("a.fll", bad);
    let e = fll::read(&file).unwrap_err();
    let text = fcl_lang::diag::render_all_plain(&e, &file);
    assert!(
        text.contains("`inputY` is not `x` or a variable of the engine"),
        "{text}"
    );
    assert!(text.contains("a.fll:27:33"), "{text}");
    // The rule naming the term that could not be read has no error of its own.
    assert_eq!(e.len(), 1, "{text}");
}

/// A sigmoid reaches 1 only at infinity: a Tsukamoto sigmoid at full weight is infinite, as in
/// pyfuzzylite 8, and a clamped output takes its range's end, as fuzzylite 6 gives outright.
#[test]
fn a_tsukamoto_sigmoid_at_full_weight_is_infinite_unless_clamped() {
    let text = "controller t {
    input x in [0, 1] { lo = ramp(1, 0)  hi = ramp(0, 1) }
    output y in [0, 10] {
        up = sigmoid(5, 2)
        down = sigmoid(5, -2)
        defuzzify = weighted_average
        clamp = false
    }
    rules {
        if x is hi then y is up
        if x is lo then y is down
    }
}
";
    let unclamped = one(text);
    let clamped = one(&text.replace("        clamp = false\n", ""));
    let (free, kept) = (Engine::new(&unclamped), Engine::new(&clamped));
    assert_eq!(free.eval(&[1.0]).unwrap()[0], f64::INFINITY);
    assert_eq!(free.eval(&[0.0]).unwrap()[0], f64::NEG_INFINITY);
    assert_eq!(kept.eval(&[1.0]).unwrap()[0], 10.0);
    assert_eq!(kept.eval(&[0.0]).unwrap()[0], 0.0);
    // Between, the inverse: where each sigmoid's membership equals its weight.
    let y = free.eval(&[0.75]).unwrap()[0];
    let up = 5.0 - (1.0_f64 / 0.75 - 1.0).ln() / 2.0;
    let down = 5.0 - (1.0_f64 / 0.25 - 1.0).ln() / -2.0;
    assert!((y - (0.75 * up + 0.25 * down)).abs() < 1e-12, "{y}");
}

/// What fuzzylite's FCL exporter writes: conclusions joined with `and` (hedged, which fuzzylite
/// carries on), `ACT : EPROD` and `ACCU : ESUM`, its class names (`SigmoidDifference`,
/// `Function`), `x is any`, `ACT` in one rule block only, and `LOCK : RANGE` on a COGS output.
#[test]
fn fuzzylites_fcl_exports_read() {
    let text = "FUNCTION_BLOCK exported
VAR_INPUT
  u: REAL;
END_VAR
VAR_OUTPUT
  m: REAL;
  s: REAL;
  t: REAL;
END_VAR
FUZZIFY u
  RANGE := (0.000 .. 10.000);
  TERM low := SigmoidDifference 1.000 2.000 2.000 5.000;
  TERM high := Ramp 4.000 9.000;
END_FUZZIFY
DEFUZZIFY m
  RANGE := (0.000 .. 1.000);
  TERM a := Triangle 0.000 0.250 0.500;
  TERM b := Triangle 0.500 0.750 1.000;
  METHOD : COG;
  ACCU : ESUM;
  DEFAULT := nan;
END_DEFUZZIFY
DEFUZZIFY s
  RANGE := (-1.000 .. 1.000);
  TERM f := Function sin(u)/u;
  METHOD : COGS;
  DEFAULT := 0.000;
END_DEFUZZIFY
DEFUZZIFY t
  RANGE := (0.000 .. 1.000);
  TERM lo := 0.200;
  TERM hi := 2.000;
  METHOD : COGS;
  LOCK : RANGE;
  DEFAULT := 0.000;
END_DEFUZZIFY
RULEBLOCK mamdani
  ACT : EPROD;
  RULE 1 : if u is low then m is very a and t is lo
  RULE 2 : if u is high then m is b and t is hi
END_RULEBLOCK
RULEBLOCK sugeno
  RULE 1 : if u is any then s is f
END_RULEBLOCK
END_FUNCTION_BLOCK
";
    let file = SourceFile::new("exported.fcl", text);
    let import = fcl_lang::formats::fcl::read_with_notes(&file)
        .unwrap_or_else(|e| panic!("{}", fcl_lang::diag::render_all_plain(&e, &file)));
    let c = &import.controllers[0];
    use fcl_lang::ir::{Aggregation, Hedge, Implication};
    assert_eq!(c.operators.implication, Implication::Einstein);
    assert_eq!(c.operators.aggregation, Aggregation::EinsteinSum);
    assert!(matches!(c.inputs[0].terms[0].shape, Shape::DSigmoid { .. }));
    assert!(c.inputs[0].terms.iter().any(|t| t.name == "any"));
    // `very a and t is lo`: fuzzylite hedges the activation in place, so `t` is `very` too.
    assert_eq!(c.rules[0].consequents[0].hedges, vec![Hedge::Very]);
    assert_eq!(c.rules[0].consequents[1].hedges, vec![Hedge::Very]);
    let messages: Vec<&str> = import.notes.iter().map(|n| n.message.as_str()).collect();
    assert!(
        messages
            .iter()
            .any(|m| m.contains("hedges a rule's activation in place")),
        "{messages:?}"
    );
    // COGS: unclamped unless `LOCK : RANGE`, as fuzzylite reads it.
    assert!(!c.outputs[1].clamp && c.outputs[2].clamp);
    let y = Engine::new(c).eval(&[9.0]).unwrap();
    assert!((y[1] - 9f64.sin() / 9.0).abs() < 1e-15, "{y:?}");
    assert_eq!(y[2], 1.0, "`hi` at 2 is clamped to the range: {y:?}");
    // Written back in fuzzylite's dialect, it computes the same.
    let written =
        fcl_lang::formats::fcl::write_dialect(c, fcl_lang::formats::fcl::Dialect::Fuzzylite)
            .expect("writes");
    assert!(written.contains("Function sin(u) / u;"), "{written}");
    assert!(written.contains("LOCK : RANGE;"), "{written}");
    let again =
        fcl_lang::formats::fcl::read(&SourceFile::new("again.fcl", written)).expect("reads");
    // The hedged rule comes back as one rule per conclusion (fuzzylite would carry the hedge
    // on otherwise): the same function.
    assert_eq!(again[0].rules.len(), c.rules.len() + 1);
    let (first, back) = (Engine::new(c), Engine::new(&again[0]));
    for k in 0..=40 {
        let u = k as f64 / 4.0;
        let (a, b) = (first.eval(&[u]).unwrap(), back.eval(&[u]).unwrap());
        for (x, y) in a.iter().zip(&b) {
            assert!(
                x == y || (x.is_nan() && y.is_nan()),
                "at {u}: {a:?} against {b:?}"
            );
        }
    }
}
