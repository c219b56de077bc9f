//! Flight throughput: simulated seconds per wall second with a cascade and 1 kHz physics, one
//! core, for one flight at a time and for a batch of 8 in SIMD lanes; in still air with perfect
//! sensors, and under the tables' protocol (`-wind-table`: the paper's force; `-noise-table`:
//! its force and percentage sensor noise), where the disturbance and the sensors cost too; the
//! batches at every lane level the CPU has (`-avx2` on an AVX-512 machine).
//! `cargo bench -p sim --bench flight -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::Vector3;
use sim::control::{ControllerKind, FuzzyCascade, PaperFuzzyCascade, PidCascade};
use sim::environment::{NoWind, PaperForce, PaperForceProfile};
use sim::experiment::AnyController;
use sim::lanes::{LaneLevel, Lanes, LANE_COUNT};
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
    // One flight under the tables' own protocol: the paper's wind force (Table 1, 50 N) and,
    // for Table 2, its 10 N with 5 % sensor noise.
    let mut fuzzy_one = AnyController::new(ControllerKind::Fuzzy, &vehicle).expect("mixes");
    group.bench_function("fuzzy-wind-table", |b| {
        b.iter(|| {
            let mut force = wind_force(50.0, 0);
            fly(
                &vehicle,
                &plan,
                &mut fuzzy_one,
                &mut force,
                &mut Perfect,
                &config,
            )
            .expect("valid")
        })
    });
    group.bench_function("fuzzy-noise-table", |b| {
        b.iter(|| {
            let mut force = wind_force(10.0, 0);
            let mut noise = PaperNoise::new(5.0, 100).expect("valid noise");
            fly(
                &vehicle,
                &plan,
                &mut fuzzy_one,
                &mut force,
                &mut noise,
                &config,
            )
            .expect("valid")
        })
    });

    group.throughput(Throughput::Elements(simulated_ms * LANE_COUNT as u64));
    let plans = [plan; LANE_COUNT];
    let mut fuzzy = FuzzyCascade::<Lanes>::fuzzy(&vehicle).expect("paper vehicle mixes");
    let mut paper = PaperFuzzyCascade::<Lanes>::paper_fuzzy(&vehicle).expect("paper vehicle mixes");
    let mut pid = PidCascade::<Lanes>::pid(&vehicle).expect("paper vehicle mixes");
    let winds = |newtons: f64| -> [PaperForce; LANE_COUNT] {
        std::array::from_fn(|i| wind_force(newtons, i as u64))
    };
    let noises = || -> [PaperNoise; LANE_COUNT] {
        std::array::from_fn(|i| PaperNoise::new(5.0, 100 + i as u64).expect("valid noise"))
    };
    // Every batch entry at every lane level this CPU has, widest first; the widest keeps the
    // plain name, the others carry the level's (`-avx2`). Results are the same bits at every
    // level, only the time differs.
    let levels = [LaneLevel::Avx512, LaneLevel::Avx2, LaneLevel::Baseline];
    let widest = LaneLevel::detect();
    for level in levels.into_iter().filter(|l| l.is_supported()) {
        if level == LaneLevel::Baseline && widest != LaneLevel::Baseline {
            continue;
        }
        LaneLevel::select(level).expect("supported");
        let suffix = if level == widest {
            String::new()
        } else {
            format!("-{}", level.name())
        };
        let name = |base: &str| format!("{base}{suffix}");
        group.bench_function(name("fuzzy-batch8"), |b| {
            b.iter(|| {
                let (mut d, mut s) = ([NoWind; LANE_COUNT], [Perfect; LANE_COUNT]);
                fly_batch(&vehicle, &plans, &mut fuzzy, &mut d, &mut s, &config).expect("valid")
            })
        });
        group.bench_function(name("paper-fuzzy-batch8"), |b| {
            b.iter(|| {
                let (mut d, mut s) = ([NoWind; LANE_COUNT], [Perfect; LANE_COUNT]);
                fly_batch(&vehicle, &plans, &mut paper, &mut d, &mut s, &config).expect("valid")
            })
        });
        group.bench_function(name("pid-batch8"), |b| {
            b.iter(|| {
                let (mut d, mut s) = ([NoWind; LANE_COUNT], [Perfect; LANE_COUNT]);
                fly_batch(&vehicle, &plans, &mut pid, &mut d, &mut s, &config).expect("valid")
            })
        });
        group.bench_function(name("fuzzy-batch8-wind-table"), |b| {
            b.iter(|| {
                let (mut d, mut s) = (winds(50.0), [Perfect; LANE_COUNT]);
                fly_batch(&vehicle, &plans, &mut fuzzy, &mut d, &mut s, &config).expect("valid")
            })
        });
        group.bench_function(name("fuzzy-batch8-noise-table"), |b| {
            b.iter(|| {
                let (mut d, mut s) = (winds(10.0), noises());
                fly_batch(&vehicle, &plans, &mut fuzzy, &mut d, &mut s, &config).expect("valid")
            })
        });
        group.bench_function(name("paper-fuzzy-batch8-wind-table"), |b| {
            b.iter(|| {
                let (mut d, mut s) = (winds(50.0), [Perfect; LANE_COUNT]);
                fly_batch(&vehicle, &plans, &mut paper, &mut d, &mut s, &config).expect("valid")
            })
        });
    }
    LaneLevel::select(widest).expect("supported");
    group.finish();
}

/// The paper's time-varying force of `newtons`, seeded.
fn wind_force(newtons: f64, seed: u64) -> PaperForce {
    PaperForce::new(newtons, PaperForceProfile::default(), seed).expect("valid force")
}

criterion_group!(benches, flights);
criterion_main!(benches);
