//! Generated code against the reference engine on the shipped controllers.
//!
//! `cargo bench -p fuzzy-tests --bench eval`
//!
//! The `*_lanes` groups compare 64 scalar `eval`s with 8 calls of `eval_lanes::<8>`, compiled
//! for AVX-512 (or AVX2 when the CPU lacks it; the name of the benchmark says which).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use fcl_lang::{compile, Controller, Engine, SourceFile};
use fuzzy_macros::fuzzy_controller;

fuzzy_controller!(Tipper = "../rules/tipper.fz");
fuzzy_controller!(Pd = "../rules/pd.fz", lanes);
fuzzy_controller!(Pd32 = "../rules/pd.fz", f32);
fuzzy_controller!(Lateral = "../rules/quad_position.fz" :: lateral, lanes);
// Every curved input shape: its lanes compute `exp`, `powf` and `cos` in straight-line code
// (before, `eval_lanes` called `eval` once a lane, which `scalar_x64` measures).
#[allow(deprecated)]
mod curved {
    use fuzzy_macros::fuzzy_controller;
    fuzzy_controller!(pub Curved = "fz/curved_lanes.fz" :: curved_inputs, lanes);
}
use curved::{Curved, CurvedInput};

/// `eval_lanes::<8>` compiled for AVX-512 and for AVX2, and the widest one this CPU runs.
macro_rules! wide_lanes {
    ($module:ident, $ty:ident, $inputs:literal, $outputs:literal) => {
        mod $module {
            use super::$ty;
            type Lanes = [[f64; 8]; $inputs];
            type Out = [[f64; 8]; $outputs];

            #[target_feature(enable = "avx512f")]
            fn avx512(x: Lanes) -> Out {
                $ty::eval_lanes::<8>(x)
            }
            #[target_feature(enable = "avx2")]
            fn avx2(x: Lanes) -> Out {
                $ty::eval_lanes::<8>(x)
            }
            #[inline(never)]
            fn baseline(x: Lanes) -> Out {
                $ty::eval_lanes::<8>(x)
            }
            // SAFETY (both): called only once the CPU is known to have the feature.
            fn call_avx512(x: Lanes) -> Out {
                unsafe { avx512(x) }
            }
            fn call_avx2(x: Lanes) -> Out {
                unsafe { avx2(x) }
            }

            /// The widest version the CPU supports, and its name.
            pub fn widest() -> (&'static str, fn(Lanes) -> Out) {
                if std::is_x86_feature_detected!("avx512f") {
                    ("avx512", call_avx512)
                } else if std::is_x86_feature_detected!("avx2") {
                    ("avx2", call_avx2)
                } else {
                    ("sse2", baseline)
                }
            }
        }
    };
}

#[cfg(target_arch = "x86_64")]
wide_lanes!(pd_lanes, Pd, 2, 1);
#[cfg(target_arch = "x86_64")]
wide_lanes!(lateral_lanes, Lateral, 2, 1);
#[cfg(target_arch = "x86_64")]
wide_lanes!(curved_lanes, Curved, 2, 2);

/// The points in batches of eight lanes per input.
fn batches(points: &[(f64, f64)]) -> Vec<[[f64; 8]; 2]> {
    points
        .chunks_exact(8)
        .map(|c| {
            [
                std::array::from_fn(|l| c[l].0),
                std::array::from_fn(|l| c[l].1),
            ]
        })
        .collect()
}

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

    #[cfg(target_arch = "x86_64")]
    {
        let lateral_points: Vec<(f64, f64)> = points(64, -1.2, 1.2)
            .into_iter()
            .map(|(ep, ev)| (ep, 2.5 * ev))
            .collect();
        let (pd_isa, pd_wide) = pd_lanes::widest();
        let (lateral_isa, lateral_wide) = lateral_lanes::widest();
        let pd_batches = batches(&pd_points);
        let lateral_batches = batches(&lateral_points);

        let mut group = c.benchmark_group("pd_lanes");
        group.bench_function("scalar_x64", |b| {
            b.iter(|| {
                for &(error, rate) in &pd_points {
                    black_box(Pd::eval(black_box(&PdInput { error, rate })));
                }
            })
        });
        group.bench_function(format!("lanes8_{pd_isa}_x8"), |b| {
            b.iter(|| {
                for batch in &pd_batches {
                    black_box(pd_wide(black_box(*batch)));
                }
            })
        });
        group.finish();

        let mut group = c.benchmark_group("lateral_lanes");
        group.bench_function("scalar_x64", |b| {
            b.iter(|| {
                for &(ep, ev) in &lateral_points {
                    black_box(Lateral::eval(black_box(&LateralInput { ep, ev })));
                }
            })
        });
        group.bench_function(format!("lanes8_{lateral_isa}_x8"), |b| {
            b.iter(|| {
                for batch in &lateral_batches {
                    black_box(lateral_wide(black_box(*batch)));
                }
            })
        });
        group.finish();

        let curved_points: Vec<(f64, f64)> = points(64, -6.0, 6.0)
            .into_iter()
            .map(|(u, v)| (u, (v + 6.0) / 12.0))
            .collect();
        let (curved_isa, curved_wide) = curved_lanes::widest();
        let curved_batches = batches(&curved_points);
        let mut group = c.benchmark_group("curved_lanes");
        group.bench_function("scalar_x64", |b| {
            b.iter(|| {
                for &(u, v) in &curved_points {
                    black_box(Curved::eval(black_box(&CurvedInput { u, v })));
                }
            })
        });
        group.bench_function(format!("lanes8_{curved_isa}_x8"), |b| {
            b.iter(|| {
                for batch in &curved_batches {
                    black_box(curved_wide(black_box(*batch)));
                }
            })
        });
        group.finish();
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
