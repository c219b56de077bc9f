//! The engine's defuzzification against independent brute-force integration.
//!
//! For every output shape x implication x aggregation x defuzzifier, the aggregated set is
//! sampled at 10^6 midpoints (computed here from the shapes' textbook formulas, not the engine's)
//! and defuzzified by summation. Agreement: 1e-6 x range for centroid and bisector; for the
//! maximum defuzzifiers one sample spacing (1e-6 x range), the resolution of the reference itself.

use crate::common;

use common::{Reference, Sampled};
use fcl_lang::{compile, Engine, SourceFile};

const LO: f64 = 0.0;
const HI: f64 = 10.0;
const SAMPLES: usize = 1_000_000;

/// Output terms per shape: three sets spread over [0, 10], some reaching past its ends.
const SHAPES: &[(&str, [&str; 3])] = &[
    (
        "triangle",
        [
            "triangle(0, 2, 5)",
            "triangle(3, 5, 7)",
            "triangle(5, 8, 11)",
        ],
    ),
    (
        "trapezoid",
        [
            "trapezoid(-1, 1, 2, 4)",
            "trapezoid(3, 4, 6, 7)",
            "trapezoid(6, 8, 9, 12)",
        ],
    ),
    (
        "rectangle",
        ["rectangle(1, 3)", "rectangle(4, 6)", "rectangle(6.5, 9)"],
    ),
    ("ramp", ["ramp(4, 0)", "ramp(2, 8)", "ramp(6, 10)"]),
    (
        "points",
        [
            "points((0, 0), (2, 1), (3, 0.4), (5, 0))",
            "points((3, 0), (5, 1), (7, 0))",
            "points((5, 0), (7, 0.5), (9, 1), (10, 1))",
        ],
    ),
    ("gauss", ["gauss(2, 1)", "gauss(5, 1.5)", "gauss(8, 0.8)"]),
    (
        "gauss2",
        [
            "gauss2(1, 0.5, 2, 1)",
            "gauss2(4, 1, 6, 0.5)",
            "gauss2(8, 1, 9, 0.5)",
        ],
    ),
    (
        "bell",
        ["bell(2, 1, 2)", "bell(5, 1.5, 3)", "bell(8, 1, 1.5)"],
    ),
    (
        "sigmoid",
        ["sigmoid(3, -2)", "sigmoid(5, 4)", "sigmoid(7, 3)"],
    ),
    (
        "dsigmoid",
        [
            "dsigmoid(1, 3, 3, 4)",
            "dsigmoid(4, 4, 4, 6)",
            "dsigmoid(6, 2, 2, 9)",
        ],
    ),
    (
        "psigmoid",
        [
            "psigmoid(1, 3, -3, 4)",
            "psigmoid(4, 4, -4, 6)",
            "psigmoid(6, 2, -2, 9)",
        ],
    ),
    ("s", ["s(1, 4)", "s(3, 7)", "s(6, 9)"]),
    ("z", ["z(1, 4)", "z(3, 7)", "z(6, 9)"]),
    (
        "pi",
        ["pi(0, 1, 2, 4)", "pi(3, 4, 5, 7)", "pi(6, 8, 9, 10)"],
    ),
];
const IMPLICATIONS: [&str; 2] = ["min", "prod"];
const AGGREGATIONS: [&str; 4] = ["max", "sum", "probsum", "bounded_sum"];
const DEFUZZIFIERS: [&str; 5] = ["centroid", "bisector", "mom", "som", "lom"];
/// Input points: each gives the three rules different activations.
const POINTS: [f64; 3] = [0.3, 0.55, 0.8];

fn source(terms: &[&str; 3], implication: &str, aggregation: &str) -> String {
    let defuzzifiers: String = DEFUZZIFIERS
        .iter()
        .map(|d| {
            format!(
                "output y_{d} in [{LO}, {HI}] {{ defuzzify = {d}  o1 = {}  o2 = {}  o3 = {} }}\n",
                terms[0], terms[1], terms[2]
            )
        })
        .collect();
    let rules: String = DEFUZZIFIERS
        .iter()
        .map(|d| {
            format!(
                "if x is t1 then y_{d} is o1\n if x is t2 then y_{d} is o2\n if x is t3 then y_{d} is o3\n if x is t3 then y_{d} is o1 with 0.5\n"
            )
        })
        .collect();
    format!(
        "controller c {{
            input x in [0, 1] {{ t1 = ramp(1, 0)  t2 = triangle(0, 0.5, 1)  t3 = ramp(0, 1) }}
            {defuzzifiers}
            implication = {implication}  aggregation = {aggregation}
            rules {{ {rules} }}
        }}"
    )
}

fn run_shape(shape: &str, terms: &[&str; 3]) -> Vec<String> {
    let mut failures = Vec::new();
    for implication in IMPLICATIONS {
        for aggregation in AGGREGATIONS {
            let file = SourceFile::new(
                format!("{shape}.fz"),
                source(terms, implication, aggregation),
            );
            let controllers =
                compile(&file).unwrap_or_else(|e| panic!("{}", e[0].render_plain(&file)));
            let engine = Engine::new(&controllers[0]);
            for x in POINTS {
                let got = engine.eval(&[x]).unwrap();
                let degrees = [1.0 - x, 1.0 - (2.0 * x - 1.0).abs(), x];
                let references: Vec<Reference> =
                    terms.iter().map(|t| Reference::parse(t)).collect();
                let sampled = Sampled::new(LO, HI, SAMPLES, |y| {
                    let implied = |d: f64, term: &Reference| {
                        let m = term.membership(y);
                        if implication == "min" {
                            d.min(m)
                        } else {
                            d * m
                        }
                    };
                    let parts = [
                        implied(degrees[0], &references[0]),
                        implied(degrees[1], &references[1]),
                        implied(degrees[2], &references[2]),
                        implied(0.5 * degrees[2], &references[0]),
                    ];
                    parts.iter().fold(0.0, |a, b| match aggregation {
                        "max" => f64::max(a, *b),
                        "sum" => a + b,
                        "probsum" => a + b - a * b,
                        _ => (a + b).min(1.0),
                    })
                });
                let (som, lom) = sampled.maxima();
                let expected = [
                    sampled.centroid(),
                    sampled.bisector(),
                    0.5 * (som + lom),
                    som,
                    lom,
                ];
                for ((d, got), want) in DEFUZZIFIERS.iter().zip(&got).zip(expected) {
                    let tolerance = if matches!(*d, "centroid" | "bisector") {
                        1e-6 * (HI - LO)
                    } else {
                        sampled.h + 1e-9 * (HI - LO)
                    };
                    if (got - want).abs() > tolerance {
                        failures.push(format!(
                            "{shape} implication={implication} aggregation={aggregation} {d} at x={x}: engine {got}, brute force {want}, diff {:.3e}",
                            (got - want).abs()
                        ));
                    }
                }
            }
        }
    }
    failures
}

macro_rules! shape_tests {
    ($($name:ident => $index:expr),* $(,)?) => {$(
        #[test]
        fn $name() {
            let (shape, terms) = SHAPES[$index];
            let failures = run_shape(shape, &terms);
            assert!(failures.is_empty(), "{} disagreements:\n{}", failures.len(), failures.join("\n"));
        }
    )*};
}

shape_tests! {
    shape_triangle => 0, shape_trapezoid => 1, shape_rectangle => 2, shape_ramp => 3,
    shape_points => 4, shape_gauss => 5, shape_gauss2 => 6, shape_bell => 7, shape_sigmoid => 8,
    shape_dsigmoid => 9, shape_psigmoid => 10, shape_s => 11, shape_z => 12, shape_pi => 13,
}
