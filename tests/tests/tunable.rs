//! `fuzzy_controller!(..., tunable)` against the engine: for random parameter vectors inside the
//! bounds (each number at its lower bound, its upper bound or uniform between, so the corners
//! where flanks turn vertical are hit too), `eval_with` must agree with `Engine` on the IR with
//! those numbers substituted (`Controller::with_values`), within 1e-12 x output range; at the
//! numbers as written it must equal `eval` bit for bit (and `eval_lanes_with` `eval_lanes`);
//! `eval_lanes_with` must agree with `eval_with` lane by lane.

// The corpus controllers have lint findings on purpose (macro warnings).
#![allow(deprecated)]

use fcl_lang::{compile, Controller, Engine, SourceFile};
use fuzzy_macros::fuzzy_controller;

const PARAMETER_SETS: usize = 300;
const INPUTS_PER_SET: usize = 200;
const TOLERANCE: f64 = 1e-12;

fn load(name: &str) -> Controller {
    let path = format!("{}/fz/tunable.fz", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let controllers = compile(&SourceFile::new("fz/tunable.fz", text)).unwrap();
    controllers.into_iter().find(|c| c.name == name).unwrap()
}

/// SplitMix64: a small, seeded generator so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A parameter vector inside the bounds: each number at a bound with probability 0.2 each.
fn parameters(c: &Controller, rng: &mut Rng) -> Vec<f64> {
    c.tunables
        .iter()
        .map(|t| match rng.next() {
            u if u < 0.2 => t.lo,
            u if u < 0.4 => t.hi,
            _ => t.lo + (t.hi - t.lo) * rng.next(),
        })
        .collect()
}

/// Inputs: random ones a quarter range beyond each end, the ends, the middle and NaN.
fn inputs(c: &Controller, rng: &mut Rng) -> Vec<Vec<f64>> {
    let mut all: Vec<Vec<f64>> = (0..INPUTS_PER_SET)
        .map(|_| {
            c.inputs
                .iter()
                .map(|v| {
                    let w = v.range.width();
                    v.range.lo - 0.25 * w + 1.5 * w * rng.next()
                })
                .collect()
        })
        .collect();
    for pick in [
        |r: fcl_lang::ir::Range| r.lo,
        |r: fcl_lang::ir::Range| r.hi,
        |r: fcl_lang::ir::Range| 0.5 * (r.lo + r.hi),
        |_: fcl_lang::ir::Range| f64::NAN,
    ] {
        all.push(c.inputs.iter().map(|v| pick(v.range)).collect());
    }
    all
}

/// The relative difference of two outputs (0 for two NaNs or the same infinity).
fn relative(got: f64, want: f64, width: f64) -> f64 {
    if got == want || (got.is_nan() && want.is_nan()) {
        0.0
    } else {
        (got - want).abs() / width
    }
}

/// `eval_with` against the engine; returns the worst relative difference.
fn against_engine(c: &Controller, eval_with: impl Fn(&[f64], &[f64]) -> Vec<f64>) -> f64 {
    let mut rng = Rng(0x7E57 ^ c.name.len() as u64);
    let mut worst = 0.0f64;
    let mut failures = Vec::new();
    for _ in 0..PARAMETER_SETS {
        let p = parameters(c, &mut rng);
        let moved = c.with_values(&p).expect("inside the bounds");
        let engine = Engine::new(&moved);
        for x in inputs(c, &mut rng) {
            let want = engine.eval(&x).unwrap();
            let got = eval_with(&p, &x);
            for ((o, g), w) in c.outputs.iter().zip(&got).zip(&want) {
                let r = relative(*g, *w, o.variable.range.width());
                if r.is_nan() || r > TOLERANCE {
                    failures.push(format!(
                        "{}.{} with {p:?} at {x:?}: generated {g}, engine {w}",
                        c.name, o.variable.name
                    ));
                }
                if r.is_finite() {
                    worst = worst.max(r);
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} disagreements, first: {}",
        failures.len(),
        failures[..failures.len().min(5)].join("\n")
    );
    worst
}

macro_rules! tunable {
    ($test:ident: $name:ident) => {
        #[test]
        fn $test() {
            fuzzy_controller!(Generated = "fz/tunable.fz" :: $name, tunable, lanes);
            let c = load(stringify!($name));
            // The struct lists the file's tunables, in order, at the numbers as written.
            let names: Vec<&str> = c.tunables.iter().map(|t| t.name.as_str()).collect();
            assert_eq!(GeneratedParams::NAMES.to_vec(), names);
            assert_eq!(GeneratedParams::NOMINAL.to_array().to_vec(), c.tunable_values());
            let lower: Vec<f64> = c.tunables.iter().map(|t| t.lo).collect();
            let upper: Vec<f64> = c.tunables.iter().map(|t| t.hi).collect();
            assert_eq!(GeneratedParams::LOWER.to_array().to_vec(), lower);
            assert_eq!(GeneratedParams::UPPER.to_array().to_vec(), upper);
            assert_eq!(GeneratedParams::default(), GeneratedParams::NOMINAL);

            let run = |p: &[f64], x: &[f64]| -> Vec<f64> {
                let params = GeneratedParams::from_array(p.try_into().unwrap());
                let input = <[f64; Generated::INPUT_COUNT]>::try_from(x).unwrap().into();
                let out: [f64; Generated::OUTPUT_COUNT] =
                    Generated::eval_with(&params, &input).into();
                out.to_vec()
            };
            let worst = against_engine(&c, run);
            println!(
                "{}: worst |eval_with - engine| / range = {worst:.2e}",
                stringify!($name)
            );

            // At the numbers as written, `eval_with` is `eval`, bit for bit.
            let mut rng = Rng(11);
            for x in inputs(&c, &mut rng) {
                let input = <[f64; Generated::INPUT_COUNT]>::try_from(x.as_slice())
                    .unwrap()
                    .into();
                let (a, sa) = Generated::eval_traced(&input);
                let (b, sb) = Generated::eval_with_traced(&GeneratedParams::NOMINAL, &input);
                let (a, b): ([f64; Generated::OUTPUT_COUNT], [f64; Generated::OUTPUT_COUNT]) =
                    (a.into(), b.into());
                for (u, v) in a.iter().chain(&sa).zip(b.iter().chain(&sb)) {
                    assert!(u.to_bits() == v.to_bits(), "{x:?}: eval {u}, eval_with {v}");
                }
            }

            // `eval_lanes_with` agrees with `eval_with` on every lane, and at the numbers as
            // written it is `eval_lanes`, bit for bit when the controller is straight-line (a
            // run-time reciprocal of `b - a` rounds as the compile-time one does); curved terms
            // divide by a parameter where `eval_lanes` multiplies by a literal's reciprocal, so
            // there within 2 epsilon x range.
            const LANES: usize = 8;
            for _ in 0..20 {
                let sets: Vec<Vec<f64>> = inputs(&c, &mut rng).into_iter().take(LANES).collect();
                let lanes: [[f64; LANES]; Generated::INPUT_COUNT] =
                    std::array::from_fn(|i| std::array::from_fn(|l| sets[l][i]));
                let a = Generated::eval_lanes(lanes);
                let b = Generated::eval_lanes_with(&GeneratedParams::NOMINAL, lanes);
                for (k, o) in c.outputs.iter().enumerate() {
                    for (u, v) in a[k].iter().zip(&b[k]) {
                        let same = u.to_bits() == v.to_bits();
                        let close = relative(*u, *v, o.variable.range.width()) <= 2.0 * f64::EPSILON;
                        assert!(
                            same || (!Generated::STRAIGHT_LINE && close),
                            "eval_lanes {u}, eval_lanes_with {v}"
                        );
                    }
                }
            }
            for _ in 0..50 {
                let p = parameters(&c, &mut rng);
                let params = GeneratedParams::from_array(p.as_slice().try_into().unwrap());
                let sets: Vec<Vec<f64>> = inputs(&c, &mut rng).into_iter().take(LANES).collect();
                let lanes: [[f64; LANES]; Generated::INPUT_COUNT] =
                    std::array::from_fn(|i| std::array::from_fn(|l| sets[l][i]));
                let out = Generated::eval_lanes_with(&params, lanes);
                for (l, x) in sets.iter().enumerate() {
                    let want = run(&p, x);
                    for (k, o) in c.outputs.iter().enumerate() {
                        let r = relative(out[k][l], want[k], o.variable.range.width());
                        assert!(
                            r <= 2.0 * f64::EPSILON,
                            "lane {l} with {p:?} at {x:?}: {} vs eval_with {}",
                            out[k][l],
                            want[k]
                        );
                    }
                }
            }
        }
    };
}

tunable!(straight: tunable_straight);
tunable!(sugeno: tunable_sugeno);
tunable!(curved: tunable_curved);
tunable!(tsukamoto: tunable_tsukamoto);
tunable!(mamdani: tunable_mamdani);
tunable!(tied: tunable_tied);

#[test]
fn clamped_moves_numbers_into_their_bounds_and_nan_to_the_number_as_written() {
    fuzzy_controller!(Straight = "fz/tunable.fz" :: tunable_straight, tunable);
    let mut p = StraightParams::UPPER.to_array();
    p[0] = 10.0;
    p[1] = f64::NAN;
    p[2] = -10.0;
    let p = StraightParams::from_array(p);
    assert!(!p.in_bounds());
    let c = p.clamped();
    assert!(c.in_bounds());
    assert_eq!(c.to_array()[0], StraightParams::UPPER.to_array()[0]);
    assert_eq!(c.to_array()[1], StraightParams::NOMINAL.to_array()[1]);
    assert_eq!(c.to_array()[2], StraightParams::LOWER.to_array()[2]);
    assert!(StraightParams::NOMINAL.in_bounds());
}

/// In f32, `eval` folds derived constants (`b - a`) in f64 before rounding them, while
/// `eval_with` subtracts the rounded numbers: the two agree within the f32 tolerance of the
/// differential tests (1e-5 x range), not bit for bit.
#[test]
fn f32_parameters_are_f32_and_nominal_is_eval_within_f32_rounding() {
    fuzzy_controller!(Straight32 = "fz/tunable.fz" :: tunable_straight, f32, tunable, lanes);
    let nominal: [f32; Straight32Params::COUNT] = Straight32Params::NOMINAL.to_array();
    let c = load("tunable_straight");
    let want: Vec<f32> = c.tunable_values().iter().map(|v| *v as f32).collect();
    assert_eq!(nominal.to_vec(), want);
    let mut rng = Rng(32);
    for x in inputs(&c, &mut rng) {
        let x: [f32; 2] = [x[0] as f32, x[1] as f32];
        let a = Straight32::eval(&x.into()).u;
        let b = Straight32::eval_with(&Straight32Params::NOMINAL, &x.into()).u;
        assert!(
            (a - b).abs() <= 1e-5 * 20.0,
            "{x:?}: eval {a}, eval_with {b}"
        );
    }
    // Moved numbers move the output: the `down` value at its lower bound.
    let mut p = Straight32Params::NOMINAL;
    p.u_down_x = -9.0;
    let x: [f32; 2] = [-1.0, -2.0];
    let moved = Straight32::eval_with(&p, &x.into()).u;
    let fixed = Straight32::eval(&x.into()).u;
    assert!(moved < fixed, "{moved} vs {fixed}");
}
