//! Flight throughput: simulated seconds per wall second with a cascade and 1 kHz physics, one
//! core, for one flight at a time and for a batch of 8 in SIMD lanes; in still air with perfect
//! sensors, and under the tables' protocol (`-wind-table`: the paper's force; `-noise-table`:
//! its force and percentage sensor noise), where the disturbance and the sensors cost too.
//! `cargo bench -p sim --bench flight -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::Vector3;
use sim::control::{ControllerKind, FuzzyCascade, PaperFuzzyCascade, PidCascade};
use sim::environment::{NoWind, PaperForce, PaperForceProfile};
use sim::experiment::AnyController;
use sim::lanes::{Lanes, LANE_COUNT};
use sim::mission::{fly, fly_batch, MissionConfig};
use sim::path::StraightLine;
use sim::sensor::{PaperNoise, Perfect};
use sim::Vehicle;

fn plan() -> StraightLine {
    StraightLine::minimum_jerk(
        Vector3::new(0.0, 0.0, 10.0),
        Vector3::new(6.0, -6.0, 13.0),
        2.0,
        2.0,
    )
}

fn flights(c: &mut Criterion) {
    let vehicle = Vehicle::paper();
    let plan = plan();
    let config = MissionConfig::default();
    let simulated_ms = ((plan.duration + config.hold_time) * 1000.0).round() as u64;
    let mut group = c.benchmark_group("flight");
    // One element = one simulated millisecond of one flight, so criterion's rate reads as kHz
    // of simulated time: 20 Melem/s is 20,000x real time.
    group.throughput(Throughput::Elements(simulated_ms));
    for kind in [
        ControllerKind::PaperFuzzy,
        ControllerKind::Fuzzy,
        ControllerKind::Pid,
    ] {
        let mut controller = AnyController::new(kind, &vehicle).expect("paper vehicle mixes");
        group.bench_function(kind.name(), |b| {
            b.iter(|| {
                fly(
                    &vehicle,
                    &plan,
                    &mut controller,
                    &mut NoWind,
                    &mut Perfect,
                    &config,
                )
                .expect("valid config")
            })
        });
    }
    group.throughput(Throughput::Elements(simulated_ms * LANE_COUNT as u64));
    let plans = [plan; LANE_COUNT];
    let mut fuzzy = FuzzyCascade::<Lanes>::fuzzy(&vehicle).expect("paper vehicle mixes");
    group.bench_function("fuzzy-batch8", |b| {
        b.iter(|| {
            fly_batch(
                &vehicle,
                &plans,
                &mut fuzzy,
                &mut [NoWind; LANE_COUNT],
                &mut [Perfect; LANE_COUNT],
                &config,
            )
            .expect("valid config")
        })
    });
    let mut paper = PaperFuzzyCascade::<Lanes>::paper_fuzzy(&vehicle).expect("paper vehicle mixes");
    group.bench_function("paper-fuzzy-batch8", |b| {
        b.iter(|| {
            fly_batch(
                &vehicle,
                &plans,
                &mut paper,
                &mut [NoWind; LANE_COUNT],
                &mut [Perfect; LANE_COUNT],
                &config,
            )
            .expect("valid config")
        })
    });
    let mut pid = PidCascade::<Lanes>::pid(&vehicle).expect("paper vehicle mixes");
    group.bench_function("pid-batch8", |b| {
        b.iter(|| {
            fly_batch(
                &vehicle,
                &plans,
                &mut pid,
                &mut [NoWind; LANE_COUNT],
                &mut [Perfect; LANE_COUNT],
                &config,
            )
            .expect("valid config")
        })
    });
    // The tables' own protocol: the paper's wind force (Table 1, 50 N) and, for Table 2, its
    // 10 N with 5 % sensor noise; every flight with its own seeded streams.
    let winds = || std::array::from_fn(|i| wind_force(50.0, i as u64));
    group.bench_function("fuzzy-batch8-wind-table", |b| {
        b.iter(|| {
            fly_batch(
                &vehicle,
                &plans,
                &mut fuzzy,
                &mut winds(),
                &mut [Perfect; LANE_COUNT],
                &config,
            )
            .expect("valid config")
        })
    });
    group.bench_function("fuzzy-batch8-noise-table", |b| {
        b.iter(|| {
            fly_batch(
                &vehicle,
                &plans,
                &mut fuzzy,
                &mut std::array::from_fn(|i| wind_force(10.0, i as u64)),
                &mut std::array::from_fn(|i| {
                    PaperNoise::new(5.0, 100 + i as u64).expect("valid noise")
                }),
                &config,
            )
            .expect("valid config")
        })
    });
    group.bench_function("paper-fuzzy-batch8-wind-table", |b| {
        b.iter(|| {
            fly_batch(
                &vehicle,
                &plans,
                &mut paper,
                &mut winds(),
                &mut [Perfect; LANE_COUNT],
                &config,
            )
            .expect("valid config")
        })
    });
    group.finish();
}

/// The paper's time-varying force of `newtons`, seeded.
fn wind_force(newtons: f64, seed: u64) -> PaperForce {
    PaperForce::new(newtons, PaperForceProfile::default(), seed).expect("valid force")
}

criterion_group!(benches, flights);
criterion_main!(benches);
