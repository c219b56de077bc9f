//! Sampled outputs with curved terms (`resolution = 500`, Gaussians, bells, sigmoids): the
//! generated `eval` and the engine on the same 64 points; and the engine on the tipper at
//! fuzzylite's resolution 1000 (three straight terms, each 0 on two thirds of the range).
//!
//! `cargo bench -p fuzzy-tests --bench sampled`

// The corpus controller has lint findings on purpose (macro warnings).
#![allow(deprecated)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use fcl_lang::{compile, Controller, Engine, SourceFile};
use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(SampledCurved = "fz/coverage.fz" :: sampled_min_probsum);

fn load(file: &str, name: &str) -> Controller {
    let path = format!("{}/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap();
    let controllers = compile(&SourceFile::new(file, text)).unwrap();
    controllers.into_iter().find(|c| c.name == name).unwrap()
}

fn bench(c: &mut Criterion) {
    let controller = load("fz/coverage.fz", "sampled_min_probsum");
    let engine = Engine::new(&controller);
    let points: Vec<(f64, f64)> = (0..64)
        .map(|i| {
            let t = f64::from(i) / 64.0;
            (t, -5.0 + 10.0 * ((t * 7.3) % 1.0))
        })
        .collect();
    let mut group = c.benchmark_group("sampled_curved_x64");
    group.bench_function("generated", |b| {
        b.iter(|| {
            for &(x, z) in &points {
                black_box(SampledCurved::eval(black_box(&SampledCurvedInput { x, z })));
            }
        })
    });
    group.bench_function("engine", |b| {
        b.iter(|| {
            for &(x, z) in &points {
                black_box(engine.eval(black_box(&[x, z])).unwrap());
            }
        })
    });
    group.finish();

    let text =
        std::fs::read_to_string(format!("{}/../rules/tipper.fz", env!("CARGO_MANIFEST_DIR")))
            .unwrap()
            .replace("default = 15", "default = 15\n        resolution = 1000");
    let tipper = compile(&SourceFile::new("tipper.fz", text))
        .unwrap()
        .remove(0);
    assert_eq!(tipper.outputs[0].resolution, Some(1000));
    let engine = Engine::new(&tipper);
    let mut group = c.benchmark_group("sampled_tipper_x64");
    group.bench_function("engine", |b| {
        b.iter(|| {
            for &(t, z) in &points {
                black_box(engine.eval(black_box(&[10.0 * t, z + 5.0])).unwrap());
            }
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
