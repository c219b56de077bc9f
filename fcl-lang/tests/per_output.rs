//! Each output with its own aggregation (`aggregation = ...` in an output block): what the
//! engine computes, and how `.fz`, FLL, FCL and `.fis` read and write it.

use fcl_lang::formats::{fis, fll, fz};
use fcl_lang::ir::Aggregation;
use fcl_lang::{compile, Controller, Engine, SourceFile};

const HYBRID_FZ: &str = "controller hybrid {
    input x in [0, 1] { lo = ramp(1, 0)  hi = ramp(0, 1) }
    output m in [0, 10] {
        a = triangle(0, 2.5, 5)
        b = triangle(5, 7.5, 10)
        aggregation = max
    }
    output w in [0, 10] {
        p = constant(2)
        q = constant(8)
        defuzzify = weighted_average
        aggregation = sum
    }
    aggregation = max
    rules {
        if x is lo then m is a, w is p
        if x is hi then m is b, w is q
        if x is lo then w is q
        if x is hi then m is a
    }
}
";

fn one(text: &str) -> Controller {
    let file = SourceFile::new("hybrid.fz", text);
    compile(&file)
        .unwrap_or_else(|e| panic!("{}", fcl_lang::diag::render_all_plain(&e, &file)))
        .remove(0)
}

#[test]
fn each_output_aggregates_its_conclusions_with_its_own_operator() {
    let c = one(HYBRID_FZ);
    // `aggregation = max` on `m` is the controller's: no override, one IR for one meaning.
    assert_eq!(c.outputs[0].aggregation, None);
    assert_eq!(c.outputs[1].aggregation, Some(Aggregation::Sum));
    let e = Engine::new(&c).eval_traced(&[0.25]).unwrap();
    // lo 0.75, hi 0.25. m: a = max(0.75, 0.25), b = 0.25. w: p = 0.75, q = 0.25 + 0.75.
    assert_eq!(e.term_activations[0], vec![0.75, 0.25]);
    assert_eq!(e.term_activations[1], vec![0.75, 1.0]);
    assert!(
        (e.outputs[1] - (0.75 * 2.0 + 8.0) / 1.75).abs() < 1e-15,
        "{:?}",
        e.outputs
    );
    // Under the controller's `max` alone, q would be 0.75 and w 5.
    let all_max = one(&HYBRID_FZ.replace("aggregation = sum", ""));
    assert!((Engine::new(&all_max).eval(&[0.25]).unwrap()[1] - 5.0).abs() < 1e-15);
}

#[test]
fn fz_writes_and_reads_an_output_aggregation() {
    let c = one(HYBRID_FZ);
    let text = fz::write(&c);
    assert!(text.contains("        aggregation = sum\n"), "{text}");
    assert_eq!(text.matches("aggregation = ").count(), 2, "{text}");
    let again = one(&text);
    assert_eq!(fz::write(&again), text);
    assert_eq!(
        Engine::new(&again).eval(&[0.6]).unwrap(),
        Engine::new(&c).eval(&[0.6]).unwrap()
    );
}

/// fuzzylite's hybrid tipper in miniature: a Mamdani output by `Maximum`, a Takagi-Sugeno
/// output concluding one term in two rules, which fuzzylite adds whatever its `aggregation`.
const HYBRID_FLL: &str = "Engine: hybrid
InputVariable: service
  range: 0 10
  term: poor Trapezoid 0 0 2.5 5
  term: excellent Trapezoid 5 7.5 10 10
InputVariable: food
  range: 0 10
  term: rancid Trapezoid 0 0 2.5 7.5
  term: delicious Trapezoid 2.5 7.5 10 10
OutputVariable: mTip
  range: 0 30
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  term: cheap Triangle 0 5 10
  term: generous Triangle 20 25 30
OutputVariable: tsTip
  range: 0 30
  aggregation: Maximum
  defuzzifier: WeightedAverage TakagiSugeno
  default: nan
  term: cheap Constant 5
  term: generous Constant 25
RuleBlock: rules
  conjunction: AlgebraicProduct
  disjunction: AlgebraicSum
  implication: Minimum
  rule: if service is poor or food is rancid then mTip is cheap and tsTip is cheap
  rule: if service is excellent or food is delicious then mTip is generous and tsTip is generous with 0.5
  rule: if service is excellent and food is delicious then tsTip is generous
";

#[test]
fn fll_outputs_keep_their_own_aggregation_and_a_weighted_output_sums() {
    let c = fll::read(&SourceFile::new("hybrid.fll", HYBRID_FLL))
        .expect("reads")
        .remove(0);
    assert_eq!(c.operators.aggregation, Aggregation::Max);
    assert_eq!(c.outputs[1].aggregation, Some(Aggregation::Sum));
    let y = Engine::new(&c).eval(&[7.5, 5.0]).unwrap();
    // cheap 0.5, generous 0.5 (with 0.5) + 0.5 (prod(1, 0.5)): (2.5 + 25) / 1.5, fuzzylite's.
    assert!((y[1] - 55.0 / 3.0).abs() < 1e-12, "{y:?}");
    // Written back, the weighted output names the sum it computes, and reads the same.
    let written = fll::write(&c).expect("writes");
    assert_eq!(
        written.matches("aggregation: Maximum").count(),
        1,
        "{written}"
    );
    assert_eq!(
        written.matches("aggregation: UnboundedSum").count(),
        1,
        "{written}"
    );
    let again = fll::read(&SourceFile::new("again.fll", written))
        .expect("reads back")
        .remove(0);
    assert_eq!(fz::write(&again), fz::write(&c));
    // Two Mamdani outputs with different aggregations: each its own.
    let mamdani = HYBRID_FLL
        .replace(
            "  aggregation: Maximum\n  defuzzifier: WeightedAverage TakagiSugeno",
            "  aggregation: AlgebraicSum\n  defuzzifier: Centroid 100",
        )
        .replace("term: cheap Constant 5", "term: cheap Triangle 0 5 10")
        .replace(
            "term: generous Constant 25",
            "term: generous Triangle 20 25 30",
        );
    let c = fll::read(&SourceFile::new("two.fll", mamdani))
        .expect("reads")
        .remove(0);
    assert_eq!(c.outputs[0].aggregation, None);
    assert_eq!(c.outputs[1].aggregation, Some(Aggregation::ProbSum));
    let e = Engine::new(&c).eval_traced(&[7.5, 5.0]).unwrap();
    // generous: max(0.5, 0.5) on mTip, probsum(0.5, 0.5) = 0.75 on the other.
    assert_eq!(e.term_activations[0][1], 0.5);
    assert_eq!(e.term_activations[1][1], 0.75);
}

#[test]
fn fis_has_one_aggregation_for_every_output() {
    let c = one(&HYBRID_FZ
        .replace(
            "defuzzify = weighted_average",
            "defuzzify = centroid\n        samples = 101",
        )
        .replace("p = constant(2)", "p = triangle(0, 2, 4)")
        .replace("q = constant(8)", "q = triangle(6, 8, 10)")
        .replace(
            "b = triangle(5, 7.5, 10)",
            "b = triangle(5, 7.5, 10)\n        samples = 101\n        default = 5",
        )
        .replace(
            "aggregation = sum",
            "aggregation = sum\n        default = 5",
        ));
    let refused = fis::write(&c).expect_err("one aggMethod");
    assert!(
        refused
            .message
            .contains("output `w` has its own aggregation"),
        "{refused:?}"
    );
}
