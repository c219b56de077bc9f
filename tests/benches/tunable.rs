//! `eval_with` (tunable numbers read from a parameter struct) against `eval` (every number a
//! constant), side by side in one run, on the cascade's lateral surface with its inner peaks and
//! values tunable (8 numbers) and on a Mamdani controller with an exact centroid.
//!
//! `cargo bench -p fuzzy-tests --bench tunable`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Lateral = "fz/lateral_tunable.fz", tunable, lanes);
fuzzy_controller!(Mamdani = "fz/tunable.fz" :: tunable_mamdani, tunable, lanes);

/// 64 input pairs spread over both ranges (some outside), the same for every function.
fn inputs(ranges: [(f64, f64); 2]) -> Vec<[f64; 2]> {
    (0..64)
        .map(|k| {
            let t = k as f64 / 63.0;
            let u = ((k * 37) % 64) as f64 / 63.0;
            let at = |(lo, hi): (f64, f64), s: f64| lo - 0.1 * (hi - lo) + 1.2 * (hi - lo) * s;
            [at(ranges[0], t), at(ranges[1], u)]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let lateral = inputs(Lateral::INPUT_RANGES);
    let params = black_box(LateralParams::NOMINAL);
    let mut group = c.benchmark_group("tunable/lateral");
    group.bench_function("eval", |b| {
        b.iter(|| {
            for x in &lateral {
                black_box(Lateral::eval(&black_box(*x).into()));
            }
        })
    });
    group.bench_function("eval_with", |b| {
        b.iter(|| {
            for x in &lateral {
                black_box(Lateral::eval_with(&params, &black_box(*x).into()));
            }
        })
    });
    let lanes: Vec<[[f64; 8]; 2]> = lateral
        .chunks(8)
        .map(|c| std::array::from_fn(|i| std::array::from_fn(|l| c[l][i])))
        .collect();
    group.bench_function("eval_lanes", |b| {
        b.iter(|| {
            for x in &lanes {
                black_box(Lateral::eval_lanes::<8>(black_box(*x)));
            }
        })
    });
    group.bench_function("eval_lanes_with", |b| {
        b.iter(|| {
            for x in &lanes {
                black_box(Lateral::eval_lanes_with::<8>(&params, black_box(*x)));
            }
        })
    });
    group.finish();

    let mamdani: Vec<[f64; 1]> = (0..64).map(|k| [-1.1 + 2.2 * k as f64 / 63.0]).collect();
    let params = black_box(MamdaniParams::NOMINAL);
    let mut group = c.benchmark_group("tunable/mamdani");
    group.bench_function("eval", |b| {
        b.iter(|| {
            for x in &mamdani {
                black_box(Mamdani::eval(&black_box(*x).into()));
            }
        })
    });
    group.bench_function("eval_with", |b| {
        b.iter(|| {
            for x in &mamdani {
                black_box(Mamdani::eval_with(&params, &black_box(*x).into()));
            }
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
