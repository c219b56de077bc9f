//! Controllers with state (`default = hold(v)`, tests/fz/hold.fz): the generated `eval`,
//! `eval_with` and `eval_lanes` against the engine's `step` on the same sequences.
//!
//! Each sequence runs through the inputs' gaps (where no rule fires and the outputs hold), their
//! terms, NaN and out-of-range values. Tolerance: 1e-12 x output range in f64 (the
//! differential test's), 1e-5 x range in f32; lanes agree with `eval` on their own sequence to
//! the lane test's 8 ulps x range. Every test also checks that the sequence made its holding
//! outputs hold (a value kept from an earlier step that is not the default) at least
//! `MIN_HELD` times, so that it cannot pass without testing the state.

// The corpus controllers have lint findings on purpose (gaps where no rule fires).
#![allow(deprecated)]

use fcl_lang::engine::Memory;
use fcl_lang::{compile, Controller, Engine, SourceFile};
use fuzzy_macros::fuzzy_controller;

const STEPS: usize = 20_000;
const MIN_HELD: usize = 500;
const TOLERANCE: f64 = 1e-12;
const LANES: usize = 8;

fn load(name: &str) -> Controller {
    let path = format!("{}/fz/hold.fz", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let controllers = compile(&SourceFile::new("fz/hold.fz", text)).unwrap();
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

/// A sequence of inputs: mostly random over 1.2 times each range, one step in 50 NaN or
/// infinite, and with `vertices` one in 10 at a term vertex.
fn sequence(c: &Controller, seed: u64, steps: usize, vertices: bool) -> Vec<Vec<f64>> {
    let mut rng = Rng(seed);
    (0..steps)
        .map(|_| {
            c.inputs
                .iter()
                .map(|v| {
                    let r = v.range;
                    let pick = rng.next();
                    let at: Vec<f64> = match vertices {
                        true => v.terms.iter().flat_map(|t| t.shape.breakpoints()).collect(),
                        false => Vec::new(),
                    };
                    if pick < 0.01 {
                        f64::NAN
                    } else if pick < 0.02 {
                        f64::INFINITY
                    } else if pick < 0.12 && !at.is_empty() {
                        at[(rng.next() * at.len() as f64) as usize % at.len()]
                    } else {
                        r.lo - 0.1 * r.width() + 1.2 * r.width() * rng.next()
                    }
                })
                .collect()
        })
        .collect()
}

fn relative(got: f64, want: f64, width: f64) -> f64 {
    if got == want || (got.is_nan() && want.is_nan()) {
        0.0
    } else {
        (got - want).abs() / width
    }
}

/// Runs `generated` (one step of the generated controller) and the engine on the same sequence;
/// panics on a disagreement beyond `tolerance` x range or if the outputs held too rarely.
fn against_engine(
    c: &Controller,
    tolerance: f64,
    vertices: bool,
    widen: impl Fn(&[f64]) -> Vec<f64>,
    mut generated: impl FnMut(&[f64]) -> Vec<f64>,
) {
    let engine = Engine::new(c);
    let mut memory = Memory::new(c);
    let mut failures = Vec::new();
    let mut held = 0;
    for (step, x) in sequence(c, 0x401D ^ c.name.len() as u64, STEPS, vertices)
        .iter()
        .enumerate()
    {
        let x = widen(x);
        let before = memory.last().to_vec();
        let trace = engine.step_traced(&mut memory, &x).unwrap();
        let got = generated(&x);
        for (k, o) in c.outputs.iter().enumerate() {
            let (g, w) = (got[k], trace.outputs[k]);
            let r = relative(g, w, o.variable.range.width());
            if r.is_nan() || r > tolerance {
                failures.push(format!(
                    "{}.{} at step {step} {x:?}: generated {g}, engine {w}",
                    c.name, o.variable.name
                ));
            }
            let nothing_fired = trace.term_activations[k].iter().all(|a| *a == 0.0);
            if o.hold && nothing_fired && !before[k].is_nan() && before[k] != o.default {
                assert_eq!(w.to_bits(), before[k].to_bits(), "the engine holds");
                held += 1;
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} disagreements, first: {}",
        failures.len(),
        failures[..failures.len().min(5)].join("\n")
    );
    println!("{}: outputs held {held} times in {STEPS} steps", c.name);
    assert!(
        held >= MIN_HELD,
        "{}: outputs held only {held} times",
        c.name
    );
}

/// `eval_lanes` on `LANES` sequences at once against one scalar controller per lane.
fn lanes_against_scalar<const OUT: usize>(
    c: &Controller,
    mut lanes: impl FnMut(&[Vec<f64>]) -> [[f64; LANES]; OUT],
    mut scalar: impl FnMut(usize, &[f64]) -> [f64; OUT],
) {
    let sequences: Vec<Vec<Vec<f64>>> = (0..LANES)
        .map(|l| sequence(c, 0x1A9E ^ l as u64, STEPS / LANES, true))
        .collect();
    for step in 0..STEPS / LANES {
        let inputs: Vec<Vec<f64>> = (0..c.inputs.len())
            .map(|i| (0..LANES).map(|l| sequences[l][step][i]).collect())
            .collect();
        let got = lanes(&inputs);
        for (l, lane) in sequences.iter().enumerate() {
            let want = scalar(l, &lane[step]);
            for (k, o) in c.outputs.iter().enumerate() {
                let r = relative(got[k][l], want[k], o.variable.range.width());
                assert!(
                    r <= 8.0 * f64::EPSILON,
                    "{}.{} lane {l} step {step}: lanes {}, eval {}",
                    c.name,
                    o.variable.name,
                    got[k][l],
                    want[k]
                );
            }
        }
    }
}

macro_rules! hold_test {
    ($test:ident: $name:ident) => {
        #[test]
        fn $test() {
            fuzzy_controller!(Generated = "fz/hold.fz" :: $name, lanes);
            const { assert!(Generated::HOLDS) };
            let c = load(stringify!($name));
            let mut generated = Generated::new();
            against_engine(&c, TOLERANCE, true, |x| x.to_vec(), |x| {
                let input = <[f64; Generated::INPUT_COUNT]>::try_from(x).unwrap().into();
                let out: [f64; Generated::OUTPUT_COUNT] = generated.eval(&input).into();
                out.to_vec()
            });
            // `last` is the state the engine keeps.
            let mut engine_memory = Memory::new(&c);
            let mut fresh = Generated::new();
            for x in sequence(&c, 7, 200, true) {
                Engine::new(&c).step(&mut engine_memory, &x).unwrap();
                fresh.eval(&<[f64; Generated::INPUT_COUNT]>::try_from(x.as_slice()).unwrap().into());
            }
            for ((g, w), o) in fresh.last().iter().zip(engine_memory.last()).zip(&c.outputs) {
                let r = relative(*g, *w, o.variable.range.width());
                assert!(r <= TOLERANCE, "last {g} against {w}");
            }
            fresh.reset();
            assert!(fresh.last().iter().all(|v| v.is_nan()));

            let mut last = Generated::lanes_start::<LANES>();
            let mut per_lane = [Generated::new(); LANES];
            lanes_against_scalar(
                &c,
                |inputs| {
                    let inputs: [[f64; LANES]; Generated::INPUT_COUNT] =
                        ::core::array::from_fn(|i| inputs[i].clone().try_into().unwrap());
                    Generated::eval_lanes(&mut last, inputs)
                },
                |l, x| {
                    let input = <[f64; Generated::INPUT_COUNT]>::try_from(x).unwrap().into();
                    per_lane[l].eval(&input).into()
                },
            );
        }
    };
}

hold_test!(hold_exact: hold_exact);
hold_test!(hold_sampled: hold_sampled);
hold_test!(hold_curved: hold_curved);

#[test]
fn hold_exact_f32() {
    fuzzy_controller!(Generated = "fz/hold.fz" :: hold_exact, f32);
    let c = load("hold_exact");
    let mut generated = Generated::new();
    let widen = |x: &[f64]| x.iter().map(|v| f64::from(*v as f32)).collect::<Vec<f64>>();
    // No vertices: at one, an activation of 1e-9 in f64 is 0 in f32, and the output holds in
    // one and not in the other.
    against_engine(&c, 1e-5, false, widen, |x| {
        let narrow: Vec<f32> = x.iter().map(|v| *v as f32).collect();
        let input = <[f32; Generated::INPUT_COUNT]>::try_from(narrow.as_slice())
            .unwrap()
            .into();
        let out: [f32; Generated::OUTPUT_COUNT] = generated.eval(&input).into();
        out.iter().map(|v| f64::from(*v)).collect()
    });
}

/// `eval_with` keeps the state as `eval` does, at moved parameters; `eval_lanes_with` too.
#[test]
fn hold_tunable() {
    fuzzy_controller!(Generated = "fz/hold.fz" :: hold_tunable, tunable, lanes);
    let c = load("hold_tunable");
    let mut p = GeneratedParams::NOMINAL.to_array();
    for (v, (lo, hi)) in p.iter_mut().zip(
        GeneratedParams::LOWER
            .to_array()
            .into_iter()
            .zip(GeneratedParams::UPPER.to_array()),
    ) {
        *v = lo + 0.3 * (hi - lo);
    }
    let params = GeneratedParams::from_array(p);
    let moved = c.with_values(&p).expect("inside the bounds");
    let mut generated = Generated::new();
    against_engine(
        &moved,
        TOLERANCE,
        true,
        |x| x.to_vec(),
        |x| {
            let input = <[f64; Generated::INPUT_COUNT]>::try_from(x).unwrap().into();
            let out: [f64; Generated::OUTPUT_COUNT] = generated.eval_with(&params, &input).into();
            out.to_vec()
        },
    );
    let mut last = Generated::lanes_start::<LANES>();
    let mut per_lane = [Generated::new(); LANES];
    lanes_against_scalar(
        &moved,
        |inputs| {
            let inputs: [[f64; LANES]; Generated::INPUT_COUNT] =
                ::core::array::from_fn(|i| inputs[i].clone().try_into().unwrap());
            Generated::eval_lanes_with(&params, &mut last, inputs)
        },
        |l, x| {
            let input = <[f64; Generated::INPUT_COUNT]>::try_from(x).unwrap().into();
            per_lane[l].eval_with(&params, &input).into()
        },
    );
}
