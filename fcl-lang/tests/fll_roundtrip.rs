//! Round trips through FLL and through the `.fz` writer give back the same IR.
//!
//! "The same" is up to what the texts cannot carry and the meaning does not depend on: spans,
//! whether a setting was written or implicit (FLL and the `.fz` writer write every one), rule
//! origins (table cells come back as written rules) and `resolution` on weighted outputs (it has
//! no effect there and FLL has no place for it). Outputs that `.fz` integrates exactly are given
//! `resolution = 1000` before the FLL trip, because FLL cannot say "exact" (that case is an
//! export error, tested below).

use std::path::Path;

use fcl_lang::formats::{fll, fz};
use fcl_lang::ir::*;
use fcl_lang::{compile, Controller, SourceFile, Span};
use proptest::prelude::*;

fn strip_expr(e: &mut Expr) {
    match e {
        Expr::Is { span, .. } | Expr::Concluded { span, .. } => *span = Span::default(),
        Expr::And(items, span) | Expr::Or(items, span) => {
            *span = Span::default();
            items.iter_mut().for_each(strip_expr);
        }
        Expr::Not(inner, span) => {
            *span = Span::default();
            strip_expr(inner);
        }
    }
}

fn strip_variable(v: &mut Variable) {
    v.name_span = Span::default();
    v.range.span = Span::default();
    for t in &mut v.terms {
        t.name_span = Span::default();
        t.shape_span = Span::default();
    }
}

/// The controller without what the texts cannot carry (see the module docs).
fn normalize(c: &Controller) -> Controller {
    let mut c = c.clone();
    c.name_span = Span::default();
    c.span = Span::default();
    c.inputs.iter_mut().for_each(strip_variable);
    for o in &mut c.outputs {
        strip_variable(&mut o.variable);
        o.defuzzifier_span = None;
        o.default_span = None;
        // NaN is unequal to itself: a `default = nan` compares as a marker.
        if o.default.is_nan() {
            o.default = f64::MAX;
        }
        if o.defuzzifier.is_weighted() {
            o.resolution = None;
            // FLL writes a weighted output's singleton as the Constant it stands for.
            for t in &mut o.variable.terms {
                if let Shape::Singleton { x } = t.shape {
                    t.shape = Shape::Constant { value: x };
                }
            }
        }
    }
    for t in &mut c.tunables {
        t.span = Span::default();
        t.bounds_span = Span::default();
    }
    for r in &mut c.rules {
        r.span = Span::default();
        r.origin = RuleOrigin::Written;
        strip_expr(&mut r.antecedent);
        for q in &mut r.consequents {
            q.span = Span::default();
        }
    }
    c
}

fn fz_trip(c: &Controller) -> Controller {
    let text = fz::write(c);
    let file = SourceFile::new("trip.fz", text.clone());
    let back = compile(&file)
        .unwrap_or_else(|d| panic!("{text}\n{}", fcl_lang::diag::render_all_plain(&d, &file)));
    assert_eq!(back.len(), 1);
    back.into_iter().next().expect("one controller")
}

fn fll_trip(c: &Controller) -> Result<Controller, fll::ExportError> {
    let text = fll::write(c)?;
    let file = SourceFile::new("trip.fll", text.clone());
    let back = fll::read(&file)
        .unwrap_or_else(|d| panic!("{text}\n{}", fcl_lang::diag::render_all_plain(&d, &file)));
    Ok(back.into_iter().next().expect("one controller"))
}

fn sampled(c: &Controller) -> Controller {
    let mut c = c.clone();
    for o in &mut c.outputs {
        if !o.defuzzifier.is_weighted() && o.resolution.is_none() {
            o.resolution = Some(1000);
        }
    }
    c
}

fn shipped() -> Vec<(String, Controller)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut paths: Vec<_> = std::fs::read_dir(root.join("rules"))
        .expect("rules/")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "fz"))
        .collect();
    paths.push(root.join("tests/fz/coverage.fz"));
    paths.push(root.join("tests/fz/sampled_grids.fz"));
    // fuzzylite's term classes, pyfuzzylite 8's arcs, formulas, and held outputs.
    paths.push(root.join("tests/fz/fll_shapes.fz"));
    paths.push(root.join("tests/fz/hold.fz"));
    paths.sort();
    let mut out = Vec::new();
    for p in paths {
        let file = SourceFile::new(
            p.display().to_string(),
            std::fs::read_to_string(&p).expect("readable"),
        );
        for c in compile(&file).expect("shipped files compile") {
            out.push((format!("{}::{}", p.display(), c.name), c));
        }
    }
    out
}

#[test]
fn shipped_controllers_survive_the_fz_writer() {
    let all = shipped();
    assert!(all.len() >= 10, "only {} controllers", all.len());
    for (name, c) in &all {
        assert_eq!(normalize(&fz_trip(c)), normalize(c), "{name}");
    }
}

#[test]
fn shipped_controllers_survive_fll_or_say_why_not() {
    let mut written = 0;
    for (name, c) in shipped() {
        match fll_trip(&sampled(&c)) {
            Ok(back) => {
                // FLL has no syntax for tuning bounds: the writer writes the numbers only.
                let mut expected = sampled(&c);
                expected.tunables.clear();
                assert_eq!(normalize(&back), normalize(&expected), "{name}");
                written += 1;
            }
            // What FLL cannot hold is named: only these constructs may fail.
            Err(e) => {
                // tipper, pd and the quadrotor's controllers use nothing FLL lacks.
                assert!(!name.contains("rules/"), "{name}: {}", e.message);
                assert!(
                    [
                        "Bisector",
                        "not (...)",
                        "singleton",
                        "different weights",
                        "fuzzylite adds",
                        "MATLAB's grid",
                        "power hedge"
                    ]
                    .iter()
                    .any(|k| e.message.contains(k)),
                    "{name}: unexpected export error: {}",
                    e.message
                )
            }
        }
    }
    // tipper, pd and the quadrotor's Sugeno controllers; the coverage controllers mostly hold
    // `bisector` outputs or `not (...)` groups, which FLL cannot say.
    assert!(written >= 6, "only {written} controllers written as FLL");
}

#[test]
fn fixtures_survive_fll_and_fz() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fll");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).expect("tests/fll") {
        let p = entry.expect("entry").path();
        if p.extension().is_none_or(|e| e != "fll") {
            continue;
        }
        let file = SourceFile::new(
            p.display().to_string(),
            std::fs::read_to_string(&p).expect("readable"),
        );
        let c = fll::read(&file).expect("fixtures read").remove(0);
        let back = fll_trip(&c).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert_eq!(normalize(&back), normalize(&c), "{}", p.display());
        assert_eq!(normalize(&fz_trip(&c)), normalize(&c), "{}", p.display());
        n += 1;
    }
    assert!(n >= 7);
}

#[test]
fn exact_outputs_need_a_resolution_for_fll() {
    let file = SourceFile::new("pd.fz", include_str!("../../rules/pd.fz"));
    let pd = compile(&file).expect("pd compiles").remove(0);
    let e = fll::write(&pd).expect_err("pd integrates exactly");
    assert!(
        e.message.contains("integrated exactly") && e.message.contains("command"),
        "{}",
        e.message
    );
    let text = fll::write_with(
        &pd,
        fll::WriteOptions {
            resolution: Some(500),
        },
    )
    .expect("with a resolution");
    assert!(text.contains("defuzzifier: Centroid 500"), "{text}");
}

// Generated controllers: every shape, hedge, operator and defuzzifier both writers handle.

fn range() -> impl Strategy<Value = (f64, f64)> {
    (-10i32..=0, 1i32..=40).prop_map(|(lo, w)| (f64::from(lo), f64::from(lo) + f64::from(w) * 0.5))
}

fn shape(lo: f64, hi: f64) -> impl Strategy<Value = Shape> {
    let w = hi - lo;
    let at = move |t: f64| lo + t * w;
    prop::collection::vec(0.0..=1.0f64, 4).prop_flat_map(move |mut t| {
        t.sort_by(f64::total_cmp);
        let (a, b, c, d) = (at(t[0]), at(t[1]), at(t[2]), at(t[3]));
        let (a, d) = (a - 0.25, d + 0.25);
        prop_oneof![
            Just(Shape::Triangle { a, b, c: d }),
            Just(Shape::Trapezoid { a, b, c, d }),
            Just(Shape::Rectangle { start: a, end: d }),
            Just(Shape::Ramp { start: d, end: a }),
            Just(Shape::Points(vec![(a, 0.0), (b, 1.0), (d, 0.25)])),
            Just(Shape::Gauss {
                mean: b,
                sigma: 0.5 + w / 8.0
            }),
            Just(Shape::Gauss2 {
                mean1: b,
                sigma1: 0.5,
                mean2: c,
                sigma2: 1.5
            }),
            Just(Shape::Bell {
                center: c,
                width: 1.0,
                slope: 2.5
            }),
            Just(Shape::Sigmoid {
                inflection: b,
                slope: -3.0
            }),
            Just(Shape::DSigmoid {
                left: a,
                rising: 4.0,
                falling: 2.0,
                right: d
            }),
            Just(Shape::PSigmoid {
                left: a,
                rising: 4.0,
                falling: -2.0,
                right: d
            }),
            Just(Shape::S { start: a, end: d }),
            Just(Shape::Z { start: a, end: d }),
            Just(Shape::Concave {
                inflection: b,
                end: d
            }),
            Just(Shape::Cosine {
                center: c,
                width: d - a
            }),
            Just(Shape::Spike {
                center: b,
                width: 2.0
            }),
            Just(Shape::Pi {
                a,
                b: b + 0.01,
                c: c + 0.02,
                d: d + 0.03
            }),
        ]
    })
}

fn variable(name: String, sugeno: Option<usize>) -> impl Strategy<Value = Variable> {
    range().prop_flat_map(move |(lo, hi)| {
        let name = name.clone();
        let term = match sugeno {
            None => shape(lo, hi).boxed(),
            Some(inputs) => prop_oneof![
                (-5.0..5.0f64).prop_map(|value| Shape::Constant { value }),
                (prop::collection::vec(-2.0..2.0f64, inputs), -1.0..1.0f64).prop_map(
                    |(coefficients, constant)| Shape::Linear {
                        coefficients,
                        constant
                    }
                ),
            ]
            .boxed(),
        };
        (
            prop::collection::vec(term, 1..4),
            prop::option::of(Just("m/s".to_string())),
        )
            .prop_map(move |(shapes, unit)| Variable {
                name: name.clone(),
                name_span: Span::default(),
                doc: vec![format!("The {name}.")],
                range: Range {
                    lo,
                    hi,
                    span: Span::default(),
                },
                unit,
                terms: shapes
                    .into_iter()
                    .enumerate()
                    .map(|(i, shape)| Term {
                        name: format!("t{i}"),
                        name_span: Span::default(),
                        doc: Vec::new(),
                        shape,
                        shape_span: Span::default(),
                    })
                    .collect(),
            })
    })
}

const HEDGES: [Hedge; 4] = [Hedge::Not, Hedge::Very, Hedge::Somewhat, Hedge::Extremely];

fn condition(inputs: Vec<usize>, negations: bool) -> impl Strategy<Value = Expr> {
    let n = inputs.len();
    let leaf =
        (0..n, 0usize..4, prop::collection::vec(0usize..4, 0..3)).prop_map(move |(i, t, h)| {
            Expr::Is {
                input: InputId(i as u32),
                hedges: h.into_iter().map(|k| HEDGES[k]).collect(),
                term: TermId((t % inputs[i]) as u32),
                span: Span::default(),
            }
        });
    leaf.prop_recursive(2, 8, 3, move |inner| {
        let group = prop::collection::vec(inner.clone(), 2..4);
        let mut options = vec![
            group
                .clone()
                .prop_map(|v| Expr::And(v, Span::default()))
                .boxed(),
            group.prop_map(|v| Expr::Or(v, Span::default())).boxed(),
        ];
        if negations {
            options.push(
                inner
                    .prop_map(|e| Expr::Not(Box::new(e), Span::default()))
                    .boxed(),
            );
        }
        prop::strategy::Union::new(options)
    })
}

fn controller(negations: bool) -> impl Strategy<Value = Controller> {
    (1usize..=3, any::<bool>(), any::<bool>()).prop_flat_map(move |(n, mamdani, sugeno)| {
        let inputs: Vec<_> = (0..n).map(|i| variable(format!("in{i}"), None)).collect();
        let mut kinds = Vec::new();
        if mamdani || !sugeno {
            kinds.push(false);
        }
        if sugeno {
            kinds.push(true);
        }
        let outputs: Vec<_> = kinds
            .iter()
            .enumerate()
            .map(|(i, &weighted)| {
                (
                    variable(format!("out{i}"), weighted.then_some(n)),
                    0usize..5,
                    2u32..2000,
                    0.0..=1.0f64,
                )
                    .prop_map(move |(variable, d, resolution, t)| Output {
                        default: variable.range.lo + t * variable.range.width(),
                        defuzzifier: if weighted {
                            [Defuzzifier::WeightedAverage, Defuzzifier::WeightedSum][d % 2]
                        } else {
                            [
                                Defuzzifier::Centroid,
                                Defuzzifier::SmallestOfMaximum,
                                Defuzzifier::LargestOfMaximum,
                            ][d % 3]
                        },
                        variable,
                        defuzzifier_span: None,
                        default_span: None,
                        resolution: (!weighted).then_some(resolution),
                        grid: Default::default(),
                        clamp: true,
                        // fuzzylite's `lock-previous`, on one output in two.
                        hold: t < 0.5,
                        aggregation: None,
                    })
            })
            .collect();
        (inputs, outputs, 0usize..7, 0usize..7, 0usize..2, 0usize..4).prop_flat_map(
            move |(inputs, outputs, and, or, imp, agg)| {
                let sizes: Vec<usize> = inputs.iter().map(|v: &Variable| v.terms.len()).collect();
                let out_sizes: Vec<usize> = outputs
                    .iter()
                    .map(|o: &Output| o.variable.terms.len())
                    .collect();
                let any_weighted = outputs.iter().any(|o| o.defuzzifier.is_weighted());
                let rule = (
                    condition(sizes.clone(), negations),
                    prop::collection::vec(0usize..4, out_sizes.len()),
                    0.1..=1.0f64,
                    any::<bool>(),
                )
                    .prop_map(move |(antecedent, terms, weight, weighted)| Rule {
                        doc: Vec::new(),
                        antecedent,
                        consequents: terms
                            .iter()
                            .enumerate()
                            .map(|(o, t)| Consequent {
                                output: OutputId(o as u32),
                                hedges: Vec::new(),
                                term: TermId((t % out_sizes[o]) as u32),
                                weight: if weighted { weight } else { 1.0 },
                                span: Span::default(),
                            })
                            .collect(),
                        span: Span::default(),
                        origin: RuleOrigin::Written,
                    });
                let inputs = inputs.clone();
                let outputs = outputs.clone();
                prop::collection::vec(rule, 1..6).prop_map(move |rules| Controller {
                    name: "generated".to_string(),
                    name_span: Span::default(),
                    doc: vec![
                        "A generated controller.".to_string(),
                        String::new(),
                        "Second paragraph.".to_string(),
                    ],
                    inputs: inputs.clone(),
                    outputs: outputs.clone(),
                    operators: Operators {
                        and: TNorm::ALL[and],
                        or: SNorm::ALL[or],
                        implication: [Implication::Min, Implication::Prod][imp],
                        // fuzzylite adds a weighted term's activations: FLL holds `sum` there.
                        aggregation: if any_weighted {
                            Aggregation::Sum
                        } else {
                            [
                                Aggregation::Max,
                                Aggregation::Sum,
                                Aggregation::ProbSum,
                                Aggregation::BoundedSum,
                            ][agg]
                        },
                    },
                    rules,
                    tunables: Vec::new(),
                    span: Span::default(),
                })
            },
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn generated_controllers_survive_fll(c in controller(false)) {
        let back = fll_trip(&c).map_err(|e| TestCaseError::fail(e.message))?;
        prop_assert_eq!(normalize(&back), normalize(&c));
    }

    #[test]
    fn generated_controllers_survive_the_fz_writer(c in controller(true)) {
        prop_assert_eq!(normalize(&fz_trip(&c)), normalize(&c));
    }
}
