//! Generated code against `fcl_lang::Engine`: 100,000 random inputs per controller, plus every
//! range end, term vertex, out-of-range value, NaN and infinity (and their combinations).
//!
//! Tolerance: |generated - engine| <= 1e-12 x output range in f64, 1e-5 x range in f32 (the
//! engine then evaluates the f32 input, widened). Sampled outputs are not compared in f32: on a
//! smooth flat top (a bell) f32 puts more samples within 4 ulps of the height than f64 does, so
//! `som`/`lom` move by a few cells.

// The corpus controllers have lint findings on purpose; the macro reports them as
// deprecation warnings, which are not what these tests are about.
#![allow(deprecated)]

use fcl_lang::{compile, Controller, Engine, SourceFile};
use fuzzy_macros::fuzzy_controller;

const RANDOM_INPUTS: usize = 100_000;

fn load(file: &str, name: &str) -> Controller {
    let path = format!("{}/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let controllers = compile(&SourceFile::new(file, text)).unwrap();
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

/// Points worth testing on each input: ends, vertices, outside, NaN, infinities.
fn special_values(c: &Controller) -> Vec<Vec<f64>> {
    c.inputs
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
        .collect()
}

fn inputs(c: &Controller, seed: u64) -> Vec<Vec<f64>> {
    let specials = special_values(c);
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
        all.truncate(20_000);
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
    all
}

/// Compares `generated` with the engine on every input; panics with the worst case if any
/// output differs by more than `tolerance` x its range.
fn compare(
    c: &Controller,
    tolerance: f64,
    widen: impl Fn(&[f64]) -> Vec<f64>,
    generated: impl Fn(&[f64]) -> Vec<f64>,
) -> f64 {
    let engine = Engine::new(c);
    let mut worst = 0.0f64;
    let mut failures = Vec::new();
    for x in inputs(c, 0x5EED ^ c.name.len() as u64) {
        let x = widen(&x);
        let want = engine.eval(&x).unwrap();
        let got = generated(&x);
        for ((o, g), w) in c.outputs.iter().zip(&got).zip(&want) {
            // Both NaN (a `default = nan` where no rule fires) or the same infinity agree.
            let same = g == w || (g.is_nan() && w.is_nan());
            let relative = if same {
                0.0
            } else {
                (g - w).abs() / o.variable.range.width()
            };
            if relative.is_nan() || relative > tolerance {
                failures.push(format!(
                    "{}.{} at {x:?}: generated {g}, engine {w}",
                    c.name, o.variable.name
                ));
            }
            if relative.is_finite() {
                worst = worst.max(relative);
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

macro_rules! differential {
    ($test:ident: $file:literal :: $name:ident) => {
        #[test]
        fn $test() {
            fuzzy_controller!(Generated = $file::$name);
            let c = load($file, stringify!($name));
            let worst = compare(
                &c,
                1e-12,
                |x| x.to_vec(),
                |x| {
                    let out: [f64; Generated::OUTPUTS.len()] = Generated::eval(
                        &<[f64; Generated::INPUTS.len()]>::try_from(x)
                            .unwrap()
                            .into(),
                    )
                    .into();
                    out.to_vec()
                },
            );
            println!(
                "{}: worst |generated - engine| / range = {worst:.2e}",
                stringify!($name)
            );
        }
    };
    ($test:ident: $file:literal :: $name:ident, f32) => {
        #[test]
        fn $test() {
            fuzzy_controller!(Generated = $file::$name, f32);
            let c = load($file, stringify!($name));
            let widen = |x: &[f64]| x.iter().map(|v| f64::from(*v as f32)).collect::<Vec<f64>>();
            let worst = compare(&c, 1e-5, widen, |x| {
                let narrow: Vec<f32> = x.iter().map(|v| *v as f32).collect();
                let out: [f32; Generated::OUTPUTS.len()] = Generated::eval(
                    &<[f32; Generated::INPUTS.len()]>::try_from(narrow.as_slice())
                        .unwrap()
                        .into(),
                )
                .into();
                out.iter().map(|v| f64::from(*v)).collect()
            });
            println!(
                "{} (f32): worst |generated - engine| / range = {worst:.2e}",
                stringify!($name)
            );
        }
    };
}

differential!(tipper: "../rules/tipper.fz" :: tipper);
differential!(pd: "../rules/pd.fz" :: pd);
differential!(tipper_f32: "../rules/tipper.fz" :: tipper, f32);
differential!(pd_f32: "../rules/pd.fz" :: pd, f32);
differential!(ops_min: "fz/coverage.fz" :: ops_min);
differential!(ops_prod: "fz/coverage.fz" :: ops_prod);
differential!(ops_lukasiewicz: "fz/coverage.fz" :: ops_lukasiewicz);
differential!(ops_drastic: "fz/coverage.fz" :: ops_drastic);
differential!(ops_einstein: "fz/coverage.fz" :: ops_einstein);
differential!(ops_hamacher: "fz/coverage.fz" :: ops_hamacher);
differential!(ops_nilpotent: "fz/coverage.fz" :: ops_nilpotent);
differential!(defuzz_min_max: "fz/coverage.fz" :: defuzz_min_max);
differential!(defuzz_min_sum: "fz/coverage.fz" :: defuzz_min_sum);
differential!(defuzz_min_bounded_sum: "fz/coverage.fz" :: defuzz_min_bounded_sum);
differential!(defuzz_prod_max: "fz/coverage.fz" :: defuzz_prod_max);
differential!(defuzz_prod_sum: "fz/coverage.fz" :: defuzz_prod_sum);
differential!(defuzz_prod_bounded_sum: "fz/coverage.fz" :: defuzz_prod_bounded_sum);
differential!(curved_sugeno: "fz/coverage.fz" :: curved_sugeno);
differential!(curved_sugeno_f32: "fz/coverage.fz" :: curved_sugeno, f32);
differential!(sampled_min_probsum: "fz/coverage.fz" :: sampled_min_probsum);
differential!(sampled_prod_max: "fz/coverage.fz" :: sampled_prod_max);
differential!(sampled_min_sum: "fz/coverage.fz" :: sampled_min_sum);
differential!(sampled_endpoints: "fz/sampled_grids.fz" :: sampled_endpoints);
differential!(unclamped_nan_default: "fz/sampled_grids.fz" :: unclamped_nan_default);
differential!(sampled_norms_einstein: "fz/sampled_grids.fz" :: sampled_norms_einstein);
differential!(sampled_norms_hamacher: "fz/sampled_grids.fz" :: sampled_norms_hamacher);
differential!(per_output_aggregation: "fz/sampled_grids.fz" :: per_output_aggregation);
differential!(per_output_aggregation_f32: "fz/sampled_grids.fz" :: per_output_aggregation, f32);
differential!(sampled_closed_min_max: "fz/coverage.fz" :: sampled_closed_min_max);
differential!(sampled_closed_prod_sum: "fz/coverage.fz" :: sampled_closed_prod_sum);
differential!(sampled_closed_min_bounded_sum: "fz/coverage.fz" :: sampled_closed_min_bounded_sum);
differential!(sampled_closed_prod_max: "fz/coverage.fz" :: sampled_closed_prod_max);
differential!(hedged_conclusions: "fz/coverage.fz" :: hedged_conclusions);
differential!(valley: "fz/coverage.fz" :: valley);
differential!(valley_f32: "fz/coverage.fz" :: valley, f32);
differential!(fll_shapes: "fz/fll_shapes.fz" :: fll_shapes);
differential!(circles: "fz/fll_shapes.fz" :: circles);
differential!(formulas: "fz/fll_shapes.fz" :: formulas);
differential!(mom_plateaus: "fz/fll_shapes.fz" :: mom_plateaus);
differential!(chained: "fz/coverage.fz" :: chained);
differential!(tsukamoto_ramps: "fz/coverage.fz" :: tsukamoto_ramps);
differential!(tsukamoto_ramps_f32: "fz/coverage.fz" :: tsukamoto_ramps, f32);
differential!(tsukamoto_curved: "fz/coverage.fz" :: tsukamoto_curved);
differential!(power_hedges: "fz/coverage.fz" :: power_hedges);
