//! Generated code against the reference engine on the shipped controllers.
//!
//! `cargo bench -p fuzzy-tests --bench eval`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use fcl_lang::{compile, Controller, Engine, SourceFile};
use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Tipper = "../rules/tipper.fz");
fuzzy_controller!(Pd = "../rules/pd.fz");
fuzzy_controller!(Pd32 = "../rules/pd.fz", f32);

fn load(name: &str) -> Controller {
    let path = format!("{}/../rules/{name}", env!("CARGO_MANIFEST_DIR"));
    compile(&SourceFile::new(
        name,
        std::fs::read_to_string(path).unwrap(),
    ))
    .unwrap()
    .remove(0)
}

/// Inputs spread over the ranges so that different rules fire from call to call.
fn points(n: usize, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let t = i as f64 / n as f64;
            (lo + (hi - lo) * t, lo + (hi - lo) * ((t * 7.3) % 1.0))
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let tipper = load("tipper.fz");
    let pd = load("pd.fz");
    let tipper_engine = Engine::new(&tipper);
    let pd_engine = Engine::new(&pd);
    let tipper_points = points(64, 0.0, 10.0);
    let pd_points = points(64, -1.0, 1.0);

    let mut group = c.benchmark_group("tipper");
    group.bench_function("generated", |b| {
        b.iter(|| {
            for &(service, food) in &tipper_points {
                black_box(Tipper::eval(black_box(&TipperInput { service, food })));
            }
        })
    });
    group.bench_function("engine", |b| {
        b.iter(|| {
            for &(s, f) in &tipper_points {
                black_box(tipper_engine.eval(black_box(&[s, f])).unwrap());
            }
        })
    });
    group.finish();

    let mut group = c.benchmark_group("pd");
    group.bench_function("generated", |b| {
        b.iter(|| {
            for &(error, rate) in &pd_points {
                black_box(Pd::eval(black_box(&PdInput { error, rate })));
            }
        })
    });
    group.bench_function("generated_f32", |b| {
        b.iter(|| {
            for &(error, rate) in &pd_points {
                black_box(Pd32::eval(black_box(&Pd32Input {
                    error: error as f32,
                    rate: rate as f32,
                })));
            }
        })
    });
    group.bench_function("engine", |b| {
        b.iter(|| {
            for &(e, r) in &pd_points {
                black_box(pd_engine.eval(black_box(&[e, r])).unwrap());
            }
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
