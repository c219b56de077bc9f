//! Piecewise-linear controllers compiled with `fuzzy_controller!` in a `#![no_std]` crate.
//!
//! This crate only has to build: a generated item that named anything outside `core` (an
//! allocation, `f64::exp`, `f64::sqrt`) would fail to compile here. `somewhat` and `bisector`
//! use the generator's own square root for that reason.
#![no_std]
// The corpus controllers of tests/fz/coverage.fz have lint findings on purpose; the macro
// reports them as deprecation warnings.
#![allow(deprecated)]

use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(pub Pd = "../../rules/pd.fz", lanes);
fuzzy_controller!(pub Pd32 = "../../rules/pd.fz", f32, lanes);
fuzzy_controller!(pub Hedged = "../fz/coverage.fz" :: ops_min, lanes);
fuzzy_controller!(pub Defuzzifiers = "../fz/coverage.fz" :: defuzz_min_max, f32);
// Every defuzzifier in lanes too, on the controller whose exact code is smallest: min/max's
// lanes form alone is 700 kB of source, minutes of this crate's build for nothing more.
fuzzy_controller!(pub DefuzzifiersLanes = "../fz/coverage.fz" :: defuzz_prod_sum, f32, lanes);
// State (`default = hold(v)`): the controller value and the lanes' array hold it, no allocation.
fuzzy_controller!(pub Held = "../fz/hold.fz" :: hold_exact, lanes);

/// One evaluation of each controller, so that every generated function is type-checked in use.
pub fn evaluate_all(x: f32) -> f32 {
    let pd = Pd::eval(&PdInput {
        error: f64::from(x),
        rate: 0.0,
    })
    .command as f32;
    let pd32 = Pd32::eval(&Pd32Input { error: x, rate: -x }).command;
    let hedged = Hedged::eval(&HedgedInput {
        a: f64::from(x),
        b: 5.0,
    })
    .y as f32;
    let d = Defuzzifiers::eval(&DefuzzifiersInput { x, z: 0.0 });
    let mut held = Held::new();
    held.eval(&HeldInput {
        x: f64::from(x),
        z: 0.0,
    });
    let h = held.eval(&HeldInput { x: 3.0, z: 0.0 }).centroid as f32;
    pd + pd32 + hedged + d.centroid + d.bisector + d.mom + h + evaluate_lanes(x)
}

/// `eval_lanes` of each controller on four lanes, summed.
pub fn evaluate_lanes(x: f32) -> f32 {
    let x64 = f64::from(x);
    let [pd] = Pd::eval_lanes([[x64, -x64, 0.0, 1.0], [0.0; 4]]);
    let [pd32] = Pd32::eval_lanes([[x, -x, 0.0, 1.0], [x; 4]]);
    let [hedged] = Hedged::eval_lanes([[x64; 4], [5.0; 4]]);
    let d = DefuzzifiersLanes::eval_lanes([[x, 0.5, -x, 2.0], [0.0; 4]]);
    let mut last = Held::lanes_start::<4>();
    let [held, ..] = Held::eval_lanes(&mut last, [[x64, 1.0, 3.0, 6.0], [0.0; 4]]);
    (pd.iter().sum::<f64>() + hedged.iter().sum::<f64>() + held.iter().sum::<f64>()) as f32
        + pd32.iter().sum::<f32>()
        + d.iter().flatten().sum::<f32>()
}
