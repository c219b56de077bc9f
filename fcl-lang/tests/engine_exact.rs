//! The engine against hand-derived values and a 10^7-sample reference for piecewise-linear sets.

use crate::common;

use common::{Reference, Sampled};
use fcl_lang::{compile, Controller, Engine, SourceFile};

fn controllers(name: &str, text: &str) -> Vec<Controller> {
    let file = SourceFile::new(name, text);
    compile(&file)
        .unwrap_or_else(|errors| panic!("{}", fcl_lang::diag::render_all_plain(&errors, &file)))
}

fn rules_file(name: &str) -> Vec<Controller> {
    let path = format!("{}/../rules/{name}", env!("CARGO_MANIFEST_DIR"));
    controllers(name, &std::fs::read_to_string(path).unwrap())
}

/// Vertices of a polygon, in order.
type Polygon = &'static [(f64, f64)];

/// An operator's name in `.fz` and its textbook formula.
type NamedNorm = (&'static str, fn(f64, f64) -> f64);

/// Centroid of a polygon whose vertices run along the set's upper edge and back along y = 0.
fn polygon_centroid(vertices: &[(f64, f64)]) -> f64 {
    let mut area = 0.0;
    let mut moment = 0.0;
    for i in 0..vertices.len() {
        let (x0, y0) = vertices[i];
        let (x1, y1) = vertices[(i + 1) % vertices.len()];
        let cross = x0 * y1 - x1 * y0;
        area += cross;
        moment += (x0 + x1) * cross;
    }
    moment / (3.0 * area)
}

#[test]
fn tipper_matches_the_hand_formula() {
    let tipper = &rules_file("tipper.fz")[0];
    let engine = Engine::new(tipper);
    let gauss = |x: f64, m: f64| (-(x - m) * (x - m) / (2.0 * 1.5 * 1.5)).exp();
    let rancid = |f: f64| ((3.0 - f) / 2.0).clamp(0.0, 1.0);
    let delicious = |f: f64| ((f - 7.0) / 2.0).clamp(0.0, 1.0);
    // The three tip triangles have disjoint supports and are symmetric, so a clip at height h
    // is a trapezoid of area 5h(2 - h) centred on the triangle's peak.
    let hand = |service: f64, food: f64| {
        let heights = [
            gauss(service, 0.0).max(rancid(food)),
            gauss(service, 5.0),
            gauss(service, 10.0).max(delicious(food)),
        ];
        let areas = heights.map(|h| 5.0 * h * (2.0 - h));
        (areas[0] * 5.0 + areas[1] * 15.0 + areas[2] * 25.0) / (areas[0] + areas[1] + areas[2])
    };
    let points = [
        (0.0, 0.0),
        (0.0, 10.0),
        (10.0, 0.0),
        (10.0, 10.0),
        (5.0, 5.0),
        (3.0, 8.0),
        (6.5, 9.8),
        (2.0, 2.0),
        (7.5, 1.5),
        (1.0, 9.0),
        (8.0, 4.0),
        (4.2, 7.7),
    ];
    for (service, food) in points {
        let got = engine.eval(&[service, food]).unwrap()[0];
        let want = hand(service, food);
        assert!(
            (got - want).abs() <= 1e-12 * 30.0,
            "tipper({service}, {food}) = {got}, hand {want}"
        );
    }
}

#[test]
fn pd_matches_hand_drawn_polygons() {
    let pd = &rules_file("pd.fz")[0];
    let engine = Engine::new(pd);
    // (error, rate, upper edge of the aggregated set, drawn by hand from the Macvicar-Whelan table)
    let cases: [(f64, f64, Polygon); 12] = [
        (0.0, 0.0, &[(-0.5, 0.0), (0.0, 1.0), (0.5, 0.0)]),
        (0.5, 0.0, &[(0.0, 0.0), (0.5, 1.0), (1.0, 0.0)]),
        (-0.5, 0.0, &[(-1.0, 0.0), (-0.5, 1.0), (0.0, 0.0)]),
        (1.0, 1.0, &[(0.5, 0.0), (1.0, 1.0), (1.0, 0.0)]),
        (-1.0, -1.0, &[(-1.0, 0.0), (-1.0, 1.0), (-0.5, 0.0)]),
        (0.5, 0.5, &[(0.5, 0.0), (1.0, 1.0), (1.0, 0.0)]),
        (
            0.25,
            0.0,
            &[(-0.5, 0.0), (-0.25, 0.5), (0.75, 0.5), (1.0, 0.0)],
        ),
        (
            0.25,
            0.25,
            &[(-0.5, 0.0), (-0.25, 0.5), (1.0, 0.5), (1.0, 0.0)],
        ),
        (
            0.1,
            0.0,
            &[
                (-0.5, 0.0),
                (-0.1, 0.8),
                (0.1, 0.8),
                (0.4, 0.2),
                (0.9, 0.2),
                (1.0, 0.0),
            ],
        ),
        (
            -0.1,
            0.0,
            &[
                (-1.0, 0.0),
                (-0.9, 0.2),
                (-0.4, 0.2),
                (-0.1, 0.8),
                (0.1, 0.8),
                (0.5, 0.0),
            ],
        ),
        (
            0.75,
            0.75,
            &[(0.5, 0.0), (0.75, 0.5), (1.0, 0.5), (1.0, 0.0)],
        ),
        (
            0.2,
            0.1,
            &[
                (-0.5, 0.0),
                (-0.2, 0.6),
                (0.2, 0.6),
                (0.3, 0.4),
                (0.8, 0.4),
                (0.9, 0.2),
                (1.0, 0.2),
                (1.0, 0.0),
            ],
        ),
    ];
    for (error, rate, edge) in cases {
        let got = engine.eval(&[error, rate]).unwrap()[0];
        let want = polygon_centroid(edge);
        assert!(
            (got - want).abs() <= 1e-12 * 2.0,
            "pd({error}, {rate}) = {got}, hand {want}"
        );
    }
    // (0.3, -0.3) fires ns and ps equally around a taller ze: the centroid is 0 by symmetry.
    assert!(engine.eval(&[0.3, -0.3]).unwrap()[0].abs() < 1e-15);
}

/// Piecewise-linear outputs: exact centroid and bisector against 10^7 midpoint samples.
#[test]
fn piecewise_linear_defuzzification_matches_ten_million_samples() {
    let sets: [(&str, [&str; 3]); 4] = [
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
        ("ramp", ["ramp(4, 0)", "ramp(2, 8)", "ramp(6, 10)"]),
        (
            "points",
            [
                "points((0, 0), (2, 1), (3, 0.4), (5, 0))",
                "points((3, 0), (5, 1), (7, 0))",
                "points((5, 0), (7, 0.5), (9, 1), (10, 1))",
            ],
        ),
    ];
    let degrees = [0.7, 0.45, 0.9];
    let mut worst: f64 = 0.0;
    for (shape, terms) in sets {
        for (implication, aggregation) in [
            ("min", "max"),
            ("min", "sum"),
            ("prod", "probsum"),
            ("min", "bounded_sum"),
        ] {
            let text = format!(
                "controller c {{
                    input a in [0, 1] {{ t = ramp(0, 1) }}
                    input b in [0, 1] {{ t = ramp(0, 1) }}
                    input c in [0, 1] {{ t = ramp(0, 1) }}
                    output centroid in [0, 10] {{ o1 = {0}  o2 = {1}  o3 = {2} }}
                    output bisector in [0, 10] {{ defuzzify = bisector  o1 = {0}  o2 = {1}  o3 = {2} }}
                    implication = {implication}  aggregation = {aggregation}
                    rules {{
                        if a is t then centroid is o1, bisector is o1
                        if b is t then centroid is o2, bisector is o2
                        if c is t then centroid is o3, bisector is o3
                    }}
                }}",
                terms[0], terms[1], terms[2]
            );
            let c = &controllers("pl.fz", &text)[0];
            let got = Engine::new(c).eval(&degrees).unwrap();
            let references: Vec<Reference> = terms.iter().map(|t| Reference::parse(t)).collect();
            let sampled = Sampled::new(0.0, 10.0, 10_000_000, |y| {
                let implied: Vec<f64> = references
                    .iter()
                    .zip(degrees)
                    .map(|(r, d)| {
                        if implication == "min" {
                            d.min(r.membership(y))
                        } else {
                            d * r.membership(y)
                        }
                    })
                    .collect();
                implied.iter().fold(0.0, |a, b| match aggregation {
                    "max" => f64::max(a, *b),
                    "sum" => a + b,
                    "probsum" => a + b - a * b,
                    _ => (a + b).min(1.0),
                })
            });
            for (what, got, want) in [
                ("centroid", got[0], sampled.centroid()),
                ("bisector", got[1], sampled.bisector()),
            ] {
                let diff = (got - want).abs();
                worst = worst.max(diff / 10.0);
                assert!(
                    diff <= 1e-9 * 10.0,
                    "{shape} {implication}/{aggregation} {what}: engine {got}, 10^7 samples {want}, diff {diff:.3e}"
                );
            }
        }
    }
    println!("worst |engine - 10^7 samples| / range = {worst:.3e}");
}

#[test]
fn rectangles_have_the_closed_form_centroid() {
    // Rectangles [1, 3] at 0.5 and [4, 6] at 1 (sum aggregation, no overlap): moments by hand.
    let text = "controller c {
        input a in [0, 1] { t = ramp(0, 1) }
        output y in [0, 10] { r1 = rectangle(1, 3)  r2 = rectangle(4, 6) }
        output z in [0, 10] { defuzzify = bisector  r1 = rectangle(1, 3)  r2 = rectangle(4, 6) }
        aggregation = sum
        rules { if a is t then y is r1 with 0.5, z is r1 with 0.5  if a is t then y is r2, z is r2 }
    }";
    let c = &controllers("rect.fz", text)[0];
    let got = Engine::new(c).eval(&[1.0]).unwrap();
    let want = (0.5 * 2.0 * 2.0 + 1.0 * 2.0 * 5.0) / (0.5 * 2.0 + 2.0);
    assert!(
        (got[0] - want).abs() < 1e-14,
        "centroid {} vs {want}",
        got[0]
    );
    // Total area 3, half 1.5: 1 from the first rectangle, then 0.5 into the second.
    assert!((got[1] - 4.5).abs() < 1e-14, "bisector {}", got[1]);
}

#[test]
fn bisector_of_a_gap_is_its_middle() {
    // Two equal rectangles with a gap: every point of [3, 4] halves the area.
    let text = "controller c {
        input a in [0, 1] { t = ramp(0, 1) }
        output y in [0, 10] { defuzzify = bisector  r1 = rectangle(1, 3)  r2 = rectangle(4, 6) }
        rules { if a is t then y is r1  if a is t then y is r2 }
    }";
    let c = &controllers("gap.fz", text)[0];
    assert_eq!(Engine::new(c).eval(&[1.0]).unwrap()[0], 3.5);
}

#[test]
fn maximum_defuzzifiers_by_hand() {
    // Clipped triangles: cheap at 0.3 (plateau [1.5, 8.5]) and generous at 0.8 ([24, 26]).
    let text = "controller c {
        input a in [0, 1] { t = ramp(0, 1) }
        input b in [0, 1] { t = ramp(0, 1) }
        output som in [0, 30] { defuzzify = som  lo = triangle(0, 5, 10)  hi = triangle(20, 25, 30) }
        output lom in [0, 30] { defuzzify = lom  lo = triangle(0, 5, 10)  hi = triangle(20, 25, 30) }
        output mom in [0, 30] { defuzzify = mom  lo = triangle(0, 5, 10)  hi = triangle(20, 25, 30) }
        rules {
            if a is t then som is lo, lom is lo, mom is lo
            if b is t then som is hi, lom is hi, mom is hi
        }
    }";
    let c = &controllers("max.fz", text)[0];
    let engine = Engine::new(c);
    let got = engine.eval(&[0.3, 0.8]).unwrap();
    assert_eq!(got, vec![24.0, 26.0, 25.0]);
    // Equal heights: the maximum set is both plateaus.
    let got = engine.eval(&[0.5, 0.5]).unwrap();
    assert_eq!(got, vec![2.5, 27.5, 15.0]);
}

#[test]
fn sugeno_outputs_by_hand() {
    let text = "controller c {
        input x in [0, 10] { low = ramp(10, 0)  high = ramp(0, 10) }
        output avg in [-100, 100] { defuzzify = weighted_average  a = constant(5)  b = linear(2 * x + 1)  s = singleton(-3) }
        output sum in [-100, 100] { defuzzify = weighted_sum  a = constant(5)  b = linear(2 * x + 1)  s = singleton(-3) }
        rules {
            if x is low then avg is a, sum is a
            if x is high then avg is b with 0.5, sum is b with 0.5
            if x is very high then avg is s, sum is s
        }
    }";
    let c = &controllers("sugeno.fz", text)[0];
    let engine = Engine::new(c);
    let x: f64 = 3.0;
    let (low, high) = (0.7, 0.3);
    let weights = [low, 0.5 * high, high * high];
    let values = [5.0, 2.0 * x + 1.0, -3.0];
    let weighted: f64 = weights.iter().zip(values).map(|(w, v)| w * v).sum();
    let total: f64 = weights.iter().sum();
    let got = engine.eval(&[x]).unwrap();
    assert!(
        (got[0] - weighted / total).abs() < 1e-14,
        "{} vs {}",
        got[0],
        weighted / total
    );
    assert!(
        (got[1] - weighted).abs() < 1e-14,
        "{} vs {weighted}",
        got[1]
    );
}

#[test]
fn sugeno_results_are_clamped_to_the_range() {
    let text = "controller c {
        input x in [0, 10] { any = ramp(0, 10) }
        output y in [-1, 1] { defuzzify = weighted_average  big = linear(3 * x) }
        rules { if x is any then y is big }
    }";
    let c = &controllers("clamp.fz", text)[0];
    assert_eq!(Engine::new(c).eval(&[5.0]).unwrap()[0], 1.0);
}

#[test]
fn operators_and_hedges_give_textbook_strengths() {
    let tnorms: [NamedNorm; 7] = [
        ("min", |a, b| a.min(b)),
        ("prod", |a, b| a * b),
        ("lukasiewicz", |a, b| (a + b - 1.0).max(0.0)),
        ("drastic", |a, b| {
            if a == 1.0 {
                b
            } else if b == 1.0 {
                a
            } else {
                0.0
            }
        }),
        ("einstein", |a, b| a * b / (2.0 - (a + b - a * b))),
        ("hamacher", |a, b| {
            if a + b == 0.0 {
                0.0
            } else {
                a * b / (a + b - a * b)
            }
        }),
        ("nilpotent", |a, b| if a + b > 1.0 { a.min(b) } else { 0.0 }),
    ];
    let snorms: [NamedNorm; 7] = [
        ("max", |a, b| a.max(b)),
        ("probsum", |a, b| a + b - a * b),
        ("bounded_sum", |a, b| (a + b).min(1.0)),
        ("drastic_sum", |a, b| {
            if a == 0.0 {
                b
            } else if b == 0.0 {
                a
            } else {
                1.0
            }
        }),
        ("einstein_sum", |a, b| (a + b) / (1.0 + a * b)),
        ("hamacher_sum", |a, b| {
            if a * b == 1.0 {
                1.0
            } else {
                (a + b - 2.0 * a * b) / (1.0 - a * b)
            }
        }),
        (
            "nilpotent_max",
            |a, b| if a + b < 1.0 { a.max(b) } else { 1.0 },
        ),
    ];
    let extremely = |m: f64| {
        if m <= 0.5 {
            2.0 * m * m
        } else {
            1.0 - 2.0 * (1.0 - m) * (1.0 - m)
        }
    };
    let inputs = [(0.3, 0.6), (0.8, 0.9), (1.0, 0.4), (0.0, 0.7), (0.5, 0.5)];
    for ((and_name, and), (or_name, or)) in tnorms.iter().zip(&snorms) {
        let text = format!(
            "controller c {{
                input a in [0, 1] {{ t = ramp(0, 1) }}
                input b in [0, 1] {{ t = ramp(0, 1) }}
                output y in [0, 1] {{ o = triangle(0, 0.5, 1) }}
                and = {and_name}  or = {or_name}
                rules {{
                    if a is t and b is t then y is o
                    if a is t or b is t then y is o
                    if not (a is t and b is t) then y is o
                    if a is not very t then y is o
                    if a is somewhat t or b is extremely t then y is o
                    if (a is t or b is not t) and b is t then y is o
                }}
            }}"
        );
        let c = &controllers("ops.fz", &text)[0];
        let engine = Engine::new(c);
        for (a, b) in inputs {
            let trace = engine.eval_traced(&[a, b]).unwrap();
            let want = [
                and(a, b),
                or(a, b),
                1.0 - and(a, b),
                1.0 - a * a,
                or(a.sqrt(), extremely(b)),
                and(or(a, 1.0 - b), b),
            ];
            for (i, (got, want)) in trace.rule_strengths.iter().zip(want).enumerate() {
                assert!(
                    (got - want).abs() < 1e-15,
                    "and={and_name} or={or_name} rule {} at ({a}, {b}): {got} vs {want}",
                    i + 1
                );
            }
        }
    }
}

#[test]
fn resolution_samples_at_cell_midpoints() {
    let exact_text =
        std::fs::read_to_string(format!("{}/../rules/tipper.fz", env!("CARGO_MANIFEST_DIR")))
            .unwrap();
    let sampled_text =
        exact_text.replace("default = 15", "default = 15\n        resolution = 1000");
    assert_ne!(exact_text, sampled_text);
    let exact = &controllers("tipper.fz", &exact_text)[0];
    let sampled = &controllers("tipper.fz", &sampled_text)[0];
    assert_eq!(sampled.outputs[0].resolution, Some(1000));
    for (s, f) in [(3.0, 8.0), (1.0, 1.0), (7.0, 5.0)] {
        let e = Engine::new(exact).eval(&[s, f]).unwrap()[0];
        let m = Engine::new(sampled).eval(&[s, f]).unwrap()[0];
        // The midpoint rule at h = 0.03 is close to, but not the same as, the exact centroid.
        assert!(
            e != m && (e - m).abs() < 1e-3 * 30.0,
            "exact {e}, sampled {m}"
        );
        // And it is exactly the midpoint sum, computed here independently.
        let h = 30.0 / 1000.0;
        let reference = Reference::parse;
        let terms = [
            reference("triangle(0, 5, 10)"),
            reference("triangle(10, 15, 20)"),
            reference("triangle(20, 25, 30)"),
        ];
        let trace = Engine::new(sampled).eval_traced(&[s, f]).unwrap();
        let d = &trace.term_activations[0];
        let (mut area, mut moment) = (0.0, 0.0);
        for i in 0..1000 {
            let x = (i as f64 + 0.5) * h;
            let mu = terms
                .iter()
                .zip(d)
                .map(|(t, d)| d.min(t.membership(x)))
                .fold(0.0, f64::max);
            area += mu;
            moment += x * mu;
        }
        assert!(
            (m - moment / area).abs() < 1e-12 * 30.0,
            "sampled {m}, midpoint sum {}",
            moment / area
        );
    }
}

/// The t-norms other than `min`/`prod` as implication and the s-norms as aggregation (what
/// fuzzylite and Octave's toolkit allow) leave closed form: the engine integrates them by
/// adaptive quadrature, checked here against 10^6 midpoint samples of the textbook formulas.
#[test]
fn every_norm_as_implication_and_aggregation_matches_samples() {
    let tnorms: [NamedNorm; 5] = [
        ("lukasiewicz", |a, b| (a + b - 1.0).max(0.0)),
        ("einstein", |a, b| a * b / (2.0 - (a + b - a * b))),
        ("hamacher", |a, b| {
            if a + b - a * b == 0.0 {
                0.0
            } else {
                a * b / (a + b - a * b)
            }
        }),
        ("drastic", |a, b| {
            if b == 1.0 {
                a
            } else if a == 1.0 {
                b
            } else {
                0.0
            }
        }),
        ("nilpotent", |a, b| if a + b > 1.0 { a.min(b) } else { 0.0 }),
    ];
    let snorms: [NamedNorm; 4] = [
        ("einstein_sum", |a, b| (a + b) / (1.0 + a * b)),
        ("hamacher_sum", |a, b| {
            if a * b == 1.0 {
                1.0
            } else {
                (a + b - 2.0 * a * b) / (1.0 - a * b)
            }
        }),
        ("drastic_sum", |a, b| {
            if b == 0.0 {
                a
            } else if a == 0.0 {
                b
            } else {
                1.0
            }
        }),
        (
            "nilpotent_max",
            |a, b| if a + b < 1.0 { a.max(b) } else { 1.0 },
        ),
    ];
    let terms = [
        "trapezoid(0, 1, 3, 5)",
        "triangle(3, 5, 7)",
        "trapezoid(5, 8, 9, 10)",
    ];
    let degrees = [0.7, 0.45, 0.9];
    let references: Vec<Reference> = terms.iter().map(|t| Reference::parse(t)).collect();
    for (implication, t) in tnorms {
        for (aggregation, s) in snorms {
            let text = format!(
                "controller c {{
                    input a in [0, 1] {{ t = ramp(0, 1) }}
                    input b in [0, 1] {{ t = ramp(0, 1) }}
                    input c in [0, 1] {{ t = ramp(0, 1) }}
                    output y in [0, 10] {{ o1 = {0}  o2 = {1}  o3 = {2} }}
                    implication = {implication}  aggregation = {aggregation}
                    rules {{
                        if a is t then y is o1
                        if b is t then y is o2
                        if c is t then y is o3
                    }}
                }}",
                terms[0], terms[1], terms[2]
            );
            let c = &controllers("norms.fz", &text)[0];
            let got = Engine::new(c).eval(&degrees).unwrap()[0];
            let sampled = Sampled::new(0.0, 10.0, 1_000_000, |y| {
                references
                    .iter()
                    .zip(degrees)
                    .map(|(r, d)| t(d, r.membership(y)))
                    .fold(0.0, s)
            });
            let want = sampled.centroid();
            assert!(
                (got - want).abs() <= 1e-5 * 10.0,
                "{implication}/{aggregation}: engine {got}, 10^6 samples {want}"
            );
        }
    }
}

/// Two plateaus of maxima: `mom` is the mean of the set at the height, each plateau weighted by
/// its width (what dense sampling gives), in the engine exactly and sampled.
#[test]
fn mean_of_maximum_weighs_each_plateau_by_its_width() {
    let text = "controller two {
    input x in [0, 1] { a = ramp(1, 0)  b = ramp(0, 1) }
    output y in [0, 10] {
        narrow = trapezoid(0, 1, 2, 3)
        wide = trapezoid(4, 5, 9, 10)
        defuzzify = mom
    }
    rules {
        if x is a then y is narrow
        if x is b then y is wide
    }
}
";
    let c = &controllers("two.fz", text)[0];
    // At 0.5 both fire at 0.5: the plateaus are [0.5, 2.5] (width 2) and [4.5, 9.5] (width 5).
    let y = Engine::new(c).eval(&[0.5]).unwrap()[0];
    let want = (2.0 * 1.5 + 5.0 * 7.0) / 7.0;
    assert!((y - want).abs() < 1e-12, "exact: {y} against {want}");
    let sampled = controllers(
        "two.fz",
        &text.replace("defuzzify = mom", "defuzzify = mom  resolution = 10000"),
    );
    let y = Engine::new(&sampled[0]).eval(&[0.5]).unwrap()[0];
    assert!((y - want).abs() < 1e-3, "sampled: {y} against {want}");
}
