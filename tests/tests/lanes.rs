//! `eval_lanes::<N>` against `eval` and the reference engine, for the controllers of rules/*.fz
//! (f64 and f32), tests/fz/fll_shapes.fz, tests/fz/curved_lanes.fz and tests/fz/coverage.fz except the five largest
//! `defuzz_*` ones (1,200 to 3,500 statements each: their lane code takes minutes to build;
//! `defuzz_prod_sum` covers every defuzzifier).
//!
//! The inputs: every range end, term vertex, out-of-range value, NaN and infinity (and their
//! combinations, truncated), then random values over 1.5 times each range, shuffled so that
//! each batch of lanes mixes special and ordinary values.
//!
//! Tolerances, as multiples of the float's epsilon times the output range:
//! - lanes against `eval`: `LANES_ULPS` (eval_lanes multiplies by rounded reciprocals where
//!   eval divides by constants, and computes `exp`, `powf`, `cos` and `ln` in straight-line
//!   arithmetic where eval calls libm); controllers whose lanes are not vector code must agree
//!   exactly (they call eval per lane);
//! - lanes against the engine: the differential test's tolerance (1e-12 x range in f64, 1e-5 x
//!   range in f32);
//! - `eval_lanes::<1>` and `::<3>` give bit for bit what `::<8>` gives.

// The corpus controllers have lint findings on purpose; the macro reports them as
// deprecation warnings, which are not what these tests are about.
#![allow(deprecated)]

use fcl_lang::{compile, Controller, Engine, SourceFile};
use fuzzy_macros::fuzzy_controller;

/// |eval_lanes - eval| <= LANES_ULPS x epsilon x output range.
const LANES_ULPS: f64 = 8.0;
const RANDOM_INPUTS: usize = 2_000;
const SPECIAL_INPUTS: usize = 2_000;

fn load(file: &str, name: &str) -> Controller {
    let path = format!("{}/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let controllers = compile(&SourceFile::new(file, text)).unwrap();
    controllers.into_iter().find(|c| c.name == name).unwrap()
}

/// SplitMix64: a small, seeded generator so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn next(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn inputs(c: &Controller, seed: u64) -> Vec<Vec<f64>> {
    let specials: Vec<Vec<f64>> = c
        .inputs
        .iter()
        .map(|v| {
            let r = v.range;
            let mut s = vec![
                r.lo,
                r.hi,
                0.5 * (r.lo + r.hi),
                r.lo - 1.0,
                r.hi + 1.0,
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ];
            for t in &v.terms {
                s.extend(t.shape.breakpoints());
            }
            s
        })
        .collect();
    let mut all: Vec<Vec<f64>> = vec![Vec::new()];
    for values in &specials {
        all = all
            .iter()
            .flat_map(|prefix| {
                values
                    .iter()
                    .map(move |v| [prefix.clone(), vec![*v]].concat())
            })
            .collect();
        all.truncate(SPECIAL_INPUTS);
    }
    let mut rng = Rng(seed);
    for _ in 0..RANDOM_INPUTS {
        all.push(
            c.inputs
                .iter()
                .map(|v| {
                    let w = v.range.width();
                    v.range.lo - 0.25 * w + 1.5 * w * rng.next()
                })
                .collect(),
        );
    }
    // Fisher-Yates, so that one batch of lanes holds NaNs beside numbers.
    for i in (1..all.len()).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        all.swap(i, j);
    }
    all
}

/// eval_lanes::<N> on up to N inputs, one output vector per input.
type LanesFn = dyn Fn(&[Vec<f64>]) -> Vec<Vec<f64>>;

/// What one controller, compiled in one float type, offers the check.
struct Compiled<'a> {
    epsilon: f64,
    /// The engine's tolerance, times the output range.
    engine_tolerance: f64,
    vectorised: bool,
    /// The input as the float type would hold it, widened back.
    narrow: &'a dyn Fn(f64) -> f64,
    eval: &'a dyn Fn(&[f64]) -> Vec<f64>,
    /// eval_lanes::<8> on up to 8 inputs (missing lanes padded).
    lanes8: &'a LanesFn,
    /// eval_lanes::<N> for other N, checked against `lanes8`.
    narrower: &'a [(usize, &'a LanesFn)],
}

/// Checks every input; returns the worst |lanes - eval| in epsilons x output range.
fn check(c: &Controller, k: &Compiled<'_>) -> f64 {
    let engine = Engine::new(c);
    let xs: Vec<Vec<f64>> = inputs(c, 0x1A7E5 ^ c.name.len() as u64)
        .into_iter()
        .map(|x| x.into_iter().map(k.narrow).collect())
        .collect();
    let mut worst = 0.0f64;
    let mut failures = Vec::new();
    let all: Vec<(usize, &LanesFn)> = [(8, k.lanes8)]
        .into_iter()
        .chain(k.narrower.iter().copied())
        .collect();
    for (width, lanes) in all {
        for batch in xs.chunks(width) {
            let got = lanes(batch);
            assert_eq!(got.len(), batch.len());
            if width != 8 {
                // The same values as the eight-lane version, bit for bit.
                let wide = (k.lanes8)(batch);
                for (a, b) in got.iter().flatten().zip(wide.iter().flatten()) {
                    assert_eq!(
                        a.to_bits(),
                        b.to_bits(),
                        "{} N={width} at {batch:?}",
                        c.name
                    );
                }
                continue;
            }
            for (x, lane) in batch.iter().zip(&got) {
                let scalar = (k.eval)(x);
                let reference = engine.eval(x).unwrap();
                for (o, ((g, s), r)) in c
                    .outputs
                    .iter()
                    .zip(lane.iter().zip(&scalar).zip(&reference))
                {
                    let range = o.variable.range.width();
                    // Both NaN (a `default = nan` where no rule fires) agree.
                    let both_nan = |a: &f64, b: &f64| a.is_nan() && b.is_nan();
                    let ulps = if both_nan(g, s) {
                        0.0
                    } else {
                        (g - s).abs() / (range * k.epsilon)
                    };
                    let exact_required =
                        !k.vectorised && g.to_bits() != s.to_bits() && !both_nan(g, s);
                    if ulps.is_nan() || ulps > LANES_ULPS || exact_required {
                        failures.push(format!(
                            "{}.{} at {x:?}: lanes {g}, eval {s}",
                            c.name, o.variable.name
                        ));
                    }
                    if ulps.is_finite() {
                        worst = worst.max(ulps);
                    }
                    // Sampled outputs in f32 move by whole cells (see differential.rs): eval's
                    // own agreement with the engine is that test's business.
                    let sampled = o.resolution.is_some() && !o.defuzzifier.is_weighted();
                    let off = (g - r).abs() / range;
                    let within = off <= k.engine_tolerance || both_nan(g, r);
                    if !(within || (sampled && k.epsilon > 1e-10)) {
                        failures.push(format!(
                            "{}.{} at {x:?}: lanes {g}, engine {r}",
                            c.name, o.variable.name
                        ));
                    }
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

macro_rules! lanes {
    ($test:ident: $file:literal :: $name:ident, $float:ident, $engine_tolerance:expr, [$($n:literal),*]) => {
        #[test]
        fn $test() {
            fuzzy_controller!(G = $file::$name, $float, lanes);
            const IN: usize = G::INPUT_COUNT;
            const OUT: usize = G::OUTPUT_COUNT;
            fn run<const N: usize>(batch: &[Vec<f64>]) -> Vec<Vec<f64>> {
                // Unused lanes hold the first input: they must not disturb the others.
                let inputs: [[$float; N]; IN] = core::array::from_fn(|i| {
                    core::array::from_fn(|l| batch.get(l).unwrap_or(&batch[0])[i] as $float)
                });
                let out = G::eval_lanes::<N>(inputs);
                (0..batch.len())
                    .map(|l| out.iter().map(|o| f64::from(o[l])).collect())
                    .collect()
            }
            let eval = |x: &[f64]| -> Vec<f64> {
                let x: [$float; IN] = core::array::from_fn(|i| x[i] as $float);
                let out: [$float; OUT] = G::eval(&x.into()).into();
                out.iter().map(|v| f64::from(*v)).collect()
            };
            let c = load($file, stringify!($name));
            let worst = check(
                &c,
                &Compiled {
                    epsilon: f64::from($float::EPSILON),
                    engine_tolerance: $engine_tolerance,
                    vectorised: G::LANES_VECTORISED,
                    narrow: &|v| f64::from(v as $float),
                    eval: &eval,
                    lanes8: &run::<8>,
                    narrower: &[$(($n, &run::<$n>)),*],
                },
            );
            println!(
                "{} ({}): worst |eval_lanes - eval| = {worst:.1} eps x range (vector code: {})",
                stringify!($name),
                stringify!($float),
                G::LANES_VECTORISED
            );
        }
    };
    ($test:ident: $file:literal :: $name:ident) => {
        lanes!($test: $file :: $name, f64, 1e-12, [3, 1]);
    };
    ($test:ident: $file:literal :: $name:ident, f32) => {
        lanes!($test: $file :: $name, f32, 1e-5, [3, 1]);
    };
    // Eight lanes only, to keep the build time down.
    ($test:ident: $file:literal :: $name:ident, wide only) => {
        lanes!($test: $file :: $name, f64, 1e-12, []);
    };
    ($test:ident: $file:literal :: $name:ident, f32, wide only) => {
        lanes!($test: $file :: $name, f32, 1e-5, []);
    };
}

lanes!(tipper: "../rules/tipper.fz" :: tipper);
lanes!(pd: "../rules/pd.fz" :: pd);
lanes!(lateral: "../rules/quad_position.fz" :: lateral);
lanes!(vertical: "../rules/quad_position.fz" :: vertical, wide only);
lanes!(tilt: "../rules/quad_attitude.fz" :: tilt, wide only);
lanes!(yaw: "../rules/quad_attitude.fz" :: yaw, wide only);
lanes!(tipper_f32: "../rules/tipper.fz" :: tipper, f32, wide only);
lanes!(pd_f32: "../rules/pd.fz" :: pd, f32);
lanes!(lateral_f32: "../rules/quad_position.fz" :: lateral, f32);
lanes!(vertical_f32: "../rules/quad_position.fz" :: vertical, f32, wide only);
lanes!(tilt_f32: "../rules/quad_attitude.fz" :: tilt, f32, wide only);
lanes!(yaw_f32: "../rules/quad_attitude.fz" :: yaw, f32, wide only);
lanes!(ops_min: "fz/coverage.fz" :: ops_min);
lanes!(ops_prod: "fz/coverage.fz" :: ops_prod, wide only);
lanes!(ops_lukasiewicz: "fz/coverage.fz" :: ops_lukasiewicz, wide only);
lanes!(ops_drastic: "fz/coverage.fz" :: ops_drastic, wide only);
lanes!(ops_einstein: "fz/coverage.fz" :: ops_einstein, wide only);
lanes!(ops_hamacher: "fz/coverage.fz" :: ops_hamacher, wide only);
lanes!(ops_nilpotent: "fz/coverage.fz" :: ops_nilpotent, wide only);
lanes!(defuzz_prod_sum: "fz/coverage.fz" :: defuzz_prod_sum, wide only);
lanes!(curved_sugeno: "fz/coverage.fz" :: curved_sugeno, wide only);
lanes!(sampled_min_probsum: "fz/coverage.fz" :: sampled_min_probsum, wide only);
lanes!(sampled_prod_max: "fz/coverage.fz" :: sampled_prod_max, wide only);
lanes!(sampled_min_sum: "fz/coverage.fz" :: sampled_min_sum, wide only);
lanes!(valley: "fz/coverage.fz" :: valley, wide only);
lanes!(valley_f32: "fz/coverage.fz" :: valley, f32, wide only);
lanes!(fll_shapes: "fz/fll_shapes.fz" :: fll_shapes, wide only);
lanes!(circles: "fz/fll_shapes.fz" :: circles, wide only);
lanes!(formulas: "fz/fll_shapes.fz" :: formulas, wide only);
lanes!(chained: "fz/coverage.fz" :: chained, wide only);
lanes!(tsukamoto_ramps: "fz/coverage.fz" :: tsukamoto_ramps, wide only);
lanes!(tsukamoto_curved: "fz/coverage.fz" :: tsukamoto_curved, wide only);
lanes!(sampled_closed_prod_sum: "fz/coverage.fz" :: sampled_closed_prod_sum, wide only);
lanes!(sampled_closed_prod_max: "fz/coverage.fz" :: sampled_closed_prod_max, wide only);
lanes!(curved_inputs: "fz/curved_lanes.fz" :: curved_inputs);
lanes!(curved_inputs_f32: "fz/curved_lanes.fz" :: curved_inputs, f32, wide only);
lanes!(power_hedges: "fz/coverage.fz" :: power_hedges, wide only);
lanes!(membership_probes: "fz/curved_lanes.fz" :: membership_probes);
lanes!(membership_probes_f32: "fz/curved_lanes.fz" :: membership_probes, f32, wide only);
