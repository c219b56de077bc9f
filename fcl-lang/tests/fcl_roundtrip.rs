//! `.fz -> FCL -> IR` gives the original IR (modulo spans), for `rules/*.fz` and for generated
//! controllers, in every dialect that can express the controller: exactly for fuzzylite's
//! dialect; for IEC and jFuzzyLogic after their documented rewrites (piecewise-linear shapes
//! they have no name for as point lists, `constant(v)` as `v`). Also writer snapshots for
//! tipper and pd in every dialect.

use crate::support;

use fcl_lang::formats::fcl::{self, as_points, Dialect};
use fcl_lang::ir::*;
use fcl_lang::{compile, Engine, SourceFile, Span};
use proptest::prelude::*;
use support::strip;

const DIALECTS: [Dialect; 3] = [Dialect::Iec, Dialect::JFuzzyLogic, Dialect::Fuzzylite];

/// What the IEC or jFuzzyLogic writer turns the controller into (its output reads back as
/// this): constants become singletons, piecewise-linear shapes the dialect has no name for
/// become point lists.
fn dialect_form(c: &Controller, dialect: Dialect) -> Controller {
    let mut c = c.clone();
    let rewrite = |v: &mut Variable| {
        for t in &mut v.terms {
            let named = dialect == Dialect::JFuzzyLogic
                && matches!(t.shape, Shape::Triangle { .. } | Shape::Trapezoid { .. });
            if let Shape::Constant { value } = t.shape {
                t.shape = Shape::Singleton { x: value };
            } else if let Some(p) = as_points(&t.shape, v.range).filter(|_| !named) {
                t.shape = Shape::Points(p);
            }
        }
    };
    c.inputs.iter_mut().for_each(rewrite);
    c.outputs.iter_mut().for_each(|o| rewrite(&mut o.variable));
    c
}

/// Writes, reads back and compares; returns whether the dialect could write it.
fn round_trip(c: &Controller, dialect: Dialect) -> bool {
    let Ok(text) = fcl::write_dialect(c, dialect) else {
        return false;
    };
    let file = SourceFile::new("roundtrip.fcl", text);
    let back = match fcl::read(&file) {
        Ok(mut back) => back.remove(0),
        Err(e) => panic!(
            "{dialect} output does not read back:\n{}\n{}",
            file.text,
            fcl_lang::diag::render_all_plain(&e, &file)
        ),
    };
    let mut expected = if dialect == Dialect::Fuzzylite {
        c.clone()
    } else {
        dialect_form(c, dialect)
    };
    // FCL has no syntax for tuning bounds: the writer writes the numbers and drops them.
    expected.tunables.clear();
    assert_eq!(strip(&back), strip(&expected), "{dialect}:\n{}", file.text);
    true
}

fn shipped() -> Vec<Controller> {
    let dir = format!("{}/../rules", env!("CARGO_MANIFEST_DIR"));
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "fz"))
        .collect();
    paths.sort();
    paths
        .iter()
        .flat_map(|p| {
            let file =
                SourceFile::new(p.display().to_string(), std::fs::read_to_string(p).unwrap());
            compile(&file).unwrap()
        })
        .collect()
}

#[test]
fn shipped_rule_files_round_trip() {
    for c in shipped() {
        let written: Vec<Dialect> = DIALECTS
            .into_iter()
            .filter(|d| round_trip(&c, *d))
            .collect();
        let sampled = c.outputs.iter().any(|o| o.resolution.is_some());
        if sampled {
            // FCL has no resolution setting: every dialect refuses, naming it.
            let e = fcl::write_dialect(&c, Dialect::Fuzzylite).unwrap_err();
            assert!(e.construct.contains("resolution"), "{e}");
        } else {
            assert!(
                written.contains(&Dialect::Fuzzylite),
                "{}: fuzzylite's dialect writes every .fz construct",
                c.name
            );
        }
        if c.name == "pd" {
            assert_eq!(
                written, DIALECTS,
                "pd is piecewise linear: every dialect writes it"
            );
        }
    }
}

/// IEC's point lists are the same functions: the pd controller gives the same outputs.
#[test]
fn iec_points_evaluate_like_the_original() {
    let pd = shipped().into_iter().find(|c| c.name == "pd").unwrap();
    let text = fcl::write(&pd).unwrap();
    let back = fcl::read(&SourceFile::new("pd.fcl", text))
        .unwrap()
        .remove(0);
    let (a, b) = (Engine::new(&pd), Engine::new(&back));
    for i in 0..=40 {
        for j in 0..=40 {
            let x = [-1.0 + i as f64 / 20.0, -1.0 + j as f64 / 20.0];
            let (p, q) = (a.eval(&x).unwrap()[0], b.eval(&x).unwrap()[0]);
            assert!((p - q).abs() <= 1e-13, "{x:?}: {p} vs {q}");
        }
    }
}

#[test]
fn writer_snapshots() {
    // The two classic examples; other rule files come and go (their round trip is tested).
    for c in shipped()
        .into_iter()
        .filter(|c| c.name == "tipper" || c.name == "pd")
    {
        for d in DIALECTS {
            let text = match fcl::write_dialect(&c, d) {
                Ok(text) => text,
                Err(e) => format!("ExportError: {e}\n"),
            };
            let name = format!("{}_{}", c.name, format!("{d:?}").to_lowercase());
            insta::assert_snapshot!(name, text);
        }
    }
}

// ---- generated controllers ----

fn name(prefix: &str, i: usize) -> String {
    format!("{prefix}{i}")
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

/// A membership shape on `[lo, hi]` (parameters drawn inside and a little beyond).
fn shape(lo: f64, hi: f64) -> impl Strategy<Value = Shape> {
    let w = hi - lo;
    let x = move || lo - 0.2 * w..hi + 0.2 * w;
    let s = move || 0.05 * w..0.5 * w;
    prop_oneof![
        prop::collection::vec(x(), 3).prop_map(|v| {
            let v = sorted(v);
            Shape::Triangle {
                a: v[0],
                b: v[1],
                c: v[2] + 1e-3,
            }
        }),
        prop::collection::vec(x(), 4).prop_map(|v| {
            let v = sorted(v);
            Shape::Trapezoid {
                a: v[0],
                b: v[1],
                c: v[2],
                d: v[3] + 1e-3,
            }
        }),
        (x(), s(), any::<bool>()).prop_map(|(a, d, up)| if up {
            Shape::Ramp {
                start: a,
                end: a + d,
            }
        } else {
            Shape::Ramp {
                start: a + d,
                end: a,
            }
        }),
        (x(), s()).prop_map(|(a, d)| Shape::Rectangle {
            start: a,
            end: a + d
        }),
        prop::collection::vec((x(), 0.0..=1.0f64), 2..5).prop_map(|mut p| {
            p.sort_by(|a, b| a.0.total_cmp(&b.0));
            p.dedup_by(|b, a| a.0 == b.0);
            if p.len() < 2 {
                p.push((p[0].0 + 1.0, 0.5));
            }
            Shape::Points(p)
        }),
        (x(), s()).prop_map(|(mean, sigma)| Shape::Gauss { mean, sigma }),
        (x(), s(), s(), s()).prop_map(|(m, s1, d, s2)| Shape::Gauss2 {
            mean1: m,
            sigma1: s1,
            mean2: m + d,
            sigma2: s2
        }),
        (x(), s(), 0.5..4.0f64).prop_map(|(center, width, slope)| Shape::Bell {
            center,
            width,
            slope
        }),
        (x(), prop_oneof![0.5..8.0f64, -8.0..-0.5f64])
            .prop_map(|(inflection, slope)| Shape::Sigmoid { inflection, slope }),
        (x(), s(), 0.5..8.0f64).prop_map(|(l, d, g)| Shape::DSigmoid {
            left: l,
            rising: g,
            falling: g,
            right: l + d
        }),
        (x(), s()).prop_map(|(a, d)| Shape::S {
            start: a,
            end: a + d
        }),
        (x(), s()).prop_map(|(center, width)| Shape::Cosine { center, width }),
        (x(), s()).prop_map(|(center, width)| Shape::Spike { center, width }),
        (x(), s(), any::<bool>()).prop_map(|(i, d, up)| Shape::Concave {
            inflection: i,
            end: if up { i + d } else { i - d },
        }),
        prop::collection::vec(x(), 4).prop_map(|v| {
            let v = sorted(v);
            Shape::Pi {
                a: v[0],
                b: v[1],
                c: v[2],
                d: v[3] + 1e-3,
            }
        }),
    ]
}

fn variable(prefix: &'static str, index: usize) -> impl Strategy<Value = Variable> {
    (-50.0..50.0f64, 0.5..100.0f64).prop_flat_map(move |(lo, w)| {
        prop::collection::vec(shape(lo, lo + w), 1..4).prop_map(move |shapes| Variable {
            name: name(prefix, index),
            name_span: Span::default(),
            doc: Vec::new(),
            range: Range {
                lo,
                hi: lo + w,
                span: Span::default(),
            },
            unit: None,
            terms: shapes
                .into_iter()
                .enumerate()
                .map(|(i, shape)| Term {
                    name: name("t", i),
                    name_span: Span::default(),
                    doc: Vec::new(),
                    shape,
                    shape_span: Span::default(),
                })
                .collect(),
        })
    })
}

fn expr(inputs: Vec<usize>) -> impl Strategy<Value = Expr> {
    let leaf = (
        0..inputs.len(),
        0..3usize,
        prop::collection::vec(0..4usize, 0..2),
    )
        .prop_map(move |(i, t, hedges)| Expr::Is {
            input: InputId(i as u32),
            hedges: hedges
                .into_iter()
                .map(|h| [Hedge::Not, Hedge::Very, Hedge::Somewhat, Hedge::Extremely][h])
                .collect(),
            term: TermId((t % inputs[i]) as u32),
            span: Span::default(),
        });
    leaf.prop_recursive(2, 8, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 2..4).prop_map(|v| Expr::And(v, Span::default())),
            prop::collection::vec(inner.clone(), 2..4).prop_map(|v| Expr::Or(v, Span::default())),
            inner.prop_map(|e| Expr::Not(Box::new(e), Span::default())),
        ]
    })
}

fn controller() -> impl Strategy<Value = Controller> {
    (
        prop::collection::vec(0..1usize, 1..3).prop_flat_map(|n| {
            let vars: Vec<_> = (0..n.len()).map(|i| variable("in", i)).collect();
            vars
        }),
        variable("out", 0),
        (0..7usize, 0..7usize, 0..2usize, 0..4usize, 0..5usize),
        0.0..1.0f64,
        // Some: a Sugeno output of singletons, constants and linear terms instead.
        prop::option::of(prop::collection::vec(
            (
                0..3usize,
                0.0..1.0f64,
                prop::collection::vec(-5.0..5.0f64, 2),
            ),
            1..4,
        )),
    )
        .prop_flat_map(|(inputs, mut output, mut ops, default, sugeno)| {
            let mut weighted = None;
            if let Some(terms) = sugeno {
                let (lo, w) = (output.range.lo, output.range.width());
                // Every term of the output is a Sugeno one (the list repeats as needed).
                let terms: Vec<_> = terms.iter().cycle().take(output.terms.len()).collect();
                for (t, (kind, at, coefficients)) in output.terms.iter_mut().zip(terms) {
                    t.shape = match *kind {
                        0 => Shape::Singleton { x: lo + at * w },
                        1 => Shape::Constant { value: lo + at * w },
                        _ => Shape::Linear {
                            coefficients: coefficients[..inputs.len()].to_vec(),
                            constant: lo + at * w,
                        },
                    };
                }
                weighted =
                    Some([Defuzzifier::WeightedAverage, Defuzzifier::WeightedSum][ops.4 % 2]);
                ops.4 = 0;
            }
            let sizes: Vec<usize> = inputs.iter().map(|v| v.terms.len()).collect();
            let n_out = output.terms.len();
            let rule = (expr(sizes), 0..n_out, prop_oneof![Just(1.0), 0.0..=1.0f64]);
            prop::collection::vec(rule, 1..5).prop_map(move |rules| {
                let tnorms = TNorm::ALL;
                let snorms = SNorm::ALL;
                let aggs = [
                    Aggregation::Max,
                    Aggregation::Sum,
                    Aggregation::ProbSum,
                    Aggregation::BoundedSum,
                ];
                let defs = [
                    Defuzzifier::Centroid,
                    Defuzzifier::Bisector,
                    Defuzzifier::MeanOfMaximum,
                    Defuzzifier::SmallestOfMaximum,
                    Defuzzifier::LargestOfMaximum,
                ];
                let range = output.range;
                Controller {
                    name: "generated".into(),
                    name_span: Span::default(),
                    doc: vec!["Generated.".into()],
                    inputs: inputs.clone(),
                    outputs: vec![Output {
                        variable: output.clone(),
                        defuzzifier: weighted.unwrap_or(defs[ops.4]),
                        default: range.lo + default * range.width(),
                        defuzzifier_span: None,
                        default_span: None,
                        resolution: None,
                        grid: Default::default(),
                        clamp: true,
                        hold: false,
                        aggregation: None,
                    }],
                    operators: Operators {
                        and: tnorms[ops.0],
                        or: snorms[ops.1],
                        implication: [Implication::Min, Implication::Prod][ops.2],
                        aggregation: aggs[ops.3],
                    },
                    rules: rules
                        .into_iter()
                        .map(|(antecedent, term, weight)| Rule {
                            doc: Vec::new(),
                            antecedent,
                            consequents: vec![Consequent {
                                output: OutputId(0),
                                hedges: Vec::new(),
                                term: TermId(term as u32),
                                weight,
                                span: Span::default(),
                            }],
                            span: Span::default(),
                            origin: RuleOrigin::Written,
                        })
                        .collect(),
                    tunables: Vec::new(),
                    span: Span::default(),
                }
            })
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn generated_controllers_round_trip(c in controller()) {
        prop_assume!(fcl_lang::check::check(std::slice::from_ref(&c)).is_empty());
        prop_assert!(round_trip(&c, Dialect::Fuzzylite), "fuzzylite's dialect writes every generated controller");
        round_trip(&c, Dialect::JFuzzyLogic);
        round_trip(&c, Dialect::Iec);
    }
}
