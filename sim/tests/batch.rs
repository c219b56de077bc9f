//! A batch of flights in SIMD lanes gives each flight bit for bit what flying it alone gives,
//! whatever the other lanes do (other plans and durations, disturbances, sensors, failures).

use nalgebra::Vector3;
use sim::control::{Controller, FuzzyCascade, PaperFuzzyCascade, PidCascade};
use sim::environment::{
    ConstantForce, ConstantWind, Dryden, NoWind, PaperForce, PaperForceProfile,
};
use sim::experiment::paper::PaperSensor;
use sim::lanes::{LaneLevel, Lanes, LANE_COUNT};
use sim::mission::{fly, fly_batch, Failure, Flight, MissionConfig};
use sim::path::StraightLine;
use sim::sensor::{MotionCapture, NoiseSigmas, PaperNoise, Perfect};
use sim::{Disturbance, Sensor, Vehicle};

fn plans() -> [StraightLine; LANE_COUNT] {
    std::array::from_fn(|i| {
        let k = i as f64;
        let start = Vector3::new(0.3 * k, -0.2 * k, 5.0 + 0.1 * k);
        // Lane 5 aims below the ground: a ground strike; lane 6 has no length at all.
        let goal = match i {
            5 => Vector3::new(1.0, 0.0, -3.0),
            6 => start,
            _ => start + Vector3::new(1.0 + 0.4 * k, 2.0 - 0.3 * k, 0.5 * (k - 3.0)),
        };
        StraightLine::minimum_jerk(start, goal, 1.5 + 0.1 * k, 2.0)
    })
}

fn disturbances() -> [Box<dyn Disturbance>; LANE_COUNT] {
    std::array::from_fn(|i| -> Box<dyn Disturbance> {
        match i {
            0 | 6 => Box::new(NoWind),
            1 => Box::new(ConstantWind {
                wind: Vector3::new(3.0, -1.0, 0.0),
            }),
            2 => Box::new(Dryden::new(Vector3::new(4.0, 0.0, 0.0), 5.0, 7).unwrap()),
            3 => Box::new(PaperForce::new(2.0, PaperForceProfile::default(), 11).unwrap()),
            // Far more force than the vehicle has: it is blown away.
            4 => Box::new(ConstantForce {
                force: Vector3::new(40.0, 0.0, -20.0),
            }),
            _ => {
                Box::new(PaperForce::new(1.0, PaperForceProfile::default(), 3 + i as u64).unwrap())
            }
        }
    })
}

fn sensors() -> [Box<dyn Sensor>; LANE_COUNT] {
    std::array::from_fn(|i| -> Box<dyn Sensor> {
        match i % 3 {
            0 => Box::new(Perfect),
            1 => Box::new(PaperNoise::new(2.0, 100 + i as u64).unwrap()),
            _ => Box::new(
                MotionCapture::new(
                    NoiseSigmas {
                        position: 0.001,
                        velocity: 0.01,
                        attitude: 0.002,
                        body_rates: 0.01,
                    },
                    200 + i as u64,
                )
                .unwrap(),
            ),
        }
    })
}

fn alone<C: Controller>(
    vehicle: &Vehicle,
    controller: &mut C,
    config: &MissionConfig,
) -> Vec<Flight> {
    let (plans, mut ds, mut ss) = (plans(), disturbances(), sensors());
    (0..LANE_COUNT)
        .map(|i| {
            fly(
                vehicle, &plans[i], controller, &mut ds[i], &mut ss[i], config,
            )
            .unwrap()
        })
        .collect()
}

fn together<C: Controller<Lanes>>(
    vehicle: &Vehicle,
    controller: &mut C,
    config: &MissionConfig,
) -> [Flight; LANE_COUNT] {
    let (plans, mut ds, mut ss) = (plans(), disturbances(), sensors());
    fly_batch(vehicle, &plans, controller, &mut ds, &mut ss, config).unwrap()
}

/// Every field of every metric, compared by bits (NaN-safe, and -0 differs from 0).
fn assert_same(single: &[Flight], batch: &[Flight]) {
    for (i, (a, b)) in single.iter().zip(batch).enumerate() {
        let bits = |f: &Flight| format!("{:?}", f).into_bytes();
        assert_eq!(a.failure, b.failure, "lane {i}: failure");
        assert_eq!(a.trajectory.len(), b.trajectory.len(), "lane {i}: samples");
        for (k, (x, y)) in a.trajectory.iter().zip(&b.trajectory).enumerate() {
            assert!(
                format!("{x:?}") == format!("{y:?}"),
                "lane {i} sample {k}:\nalone {x:?}\nbatch {y:?}"
            );
        }
        assert!(
            bits(a) == bits(b),
            "lane {i} differs:\nalone {:?}\nbatch {:?}",
            a.metrics,
            b.metrics
        );
        assert_eq!(
            a.metrics.paper_error.to_bits(),
            b.metrics.paper_error.to_bits()
        );
    }
}

#[test]
fn fuzzy_batch_equals_single_flights() {
    let vehicle = Vehicle::hummingbird();
    let config = MissionConfig {
        record_every: Some(0.05),
        ..MissionConfig::default()
    };
    let single = alone(
        &vehicle,
        &mut FuzzyCascade::fuzzy(&vehicle).unwrap(),
        &config,
    );
    let batch = together(
        &vehicle,
        &mut FuzzyCascade::<Lanes>::fuzzy(&vehicle).unwrap(),
        &config,
    );
    assert_same(&single, &batch);
    // The scenario really exercises the lanes: a ground strike, a failure-free long flight.
    assert!(matches!(
        single[5].failure,
        Some(Failure::GroundStrike { .. })
    ));
    assert!(single[0].failure.is_none() && single[0].metrics.arrival_time.is_some());
    assert!(
        single[4].metrics.final_error > 1.0,
        "lane 4 is overpowered: {:?}",
        single[4].metrics
    );
    assert_ne!(single[0].metrics.flight_time, single[7].metrics.flight_time);
}

#[test]
fn pid_batch_equals_single_flights_on_the_paper_vehicle() {
    let vehicle = Vehicle::paper();
    let config = MissionConfig::default();
    let single = alone(&vehicle, &mut PidCascade::pid(&vehicle).unwrap(), &config);
    let batch = together(
        &vehicle,
        &mut PidCascade::<Lanes>::pid(&vehicle).unwrap(),
        &config,
    );
    assert_same(&single, &batch);
}

#[test]
fn paper_fuzzy_batch_equals_single_flights() {
    // The Mamdani rule bases through eval_lanes of 1 and of 16 lanes, the line frame, the step
    // reference and the conditional integral: lanes bit-identical to single flights.
    let vehicle = Vehicle::paper();
    let config = MissionConfig {
        record_every: Some(0.05),
        ..MissionConfig::default()
    };
    let single = alone(
        &vehicle,
        &mut PaperFuzzyCascade::paper_fuzzy(&vehicle).unwrap(),
        &config,
    );
    let batch = together(
        &vehicle,
        &mut PaperFuzzyCascade::<Lanes>::paper_fuzzy(&vehicle).unwrap(),
        &config,
    );
    assert_same(&single, &batch);
    assert!(
        single[0].metrics.path_length > 1.0,
        "{:?}",
        single[0].metrics
    );
}

/// Flies the same eight flights alone and in a batch, with disturbances and sensors of one
/// kind each, so that the batch uses their lane forms; `make` builds lane `i`'s pair.
fn lane_forms_agree<D, S>(make: impl Fn(usize) -> (D, S))
where
    D: Disturbance,
    S: Sensor,
{
    let vehicle = Vehicle::paper();
    let config = MissionConfig {
        record_every: Some(0.05),
        ..MissionConfig::default()
    };
    let plans = plans();
    let single: Vec<Flight> = (0..LANE_COUNT)
        .map(|i| {
            let (mut d, mut s) = make(i);
            let mut c = FuzzyCascade::fuzzy(&vehicle).unwrap();
            fly(&vehicle, &plans[i], &mut c, &mut d, &mut s, &config).unwrap()
        })
        .collect();
    let levels = [LaneLevel::Avx512, LaneLevel::Avx2, LaneLevel::Baseline];
    for level in levels.into_iter().filter(|l| l.is_supported()) {
        LaneLevel::select(level).unwrap();
        let parts: Vec<(D, S)> = (0..LANE_COUNT).map(&make).collect();
        let (ds, ss): (Vec<D>, Vec<S>) = parts.into_iter().unzip();
        let mut ds: [D; LANE_COUNT] = ds.try_into().ok().unwrap();
        let mut ss: [S; LANE_COUNT] = ss.try_into().ok().unwrap();
        let mut c = FuzzyCascade::<Lanes>::fuzzy(&vehicle).unwrap();
        let batch = fly_batch(&vehicle, &plans, &mut c, &mut ds, &mut ss, &config).unwrap();
        assert_same(&single, &batch);
    }
    LaneLevel::select(LaneLevel::detect()).unwrap();
}

#[test]
fn paper_forces_and_noisy_sensors_in_lanes_equal_single_flights() {
    // Each lane its own force, seed and noise level (the profile's onset differs too, so the
    // lanes' ramps end at different times).
    lane_forms_agree(|i| {
        let profile = PaperForceProfile {
            onset: 0.5 + 0.1 * i as f64,
            ..PaperForceProfile::default()
        };
        (
            PaperForce::new(5.0 + 10.0 * i as f64, profile, 40 + i as u64).unwrap(),
            PaperNoise::new(0.5 * i as f64, 90 + i as u64).unwrap(),
        )
    });
    lane_forms_agree(|i| {
        (
            PaperForce::new(30.0, PaperForceProfile::steady(), i as u64).unwrap(),
            MotionCapture::lab(7 + i as u64),
        )
    });
    // The tables' own sensor type, an enum over perfect and noisy sensors, all noisy here.
    lane_forms_agree(|i| {
        (
            PaperForce::new(10.0, PaperForceProfile::default(), 60 + i as u64).unwrap(),
            PaperSensor::Noise(Box::new(
                PaperNoise::new(1.0 + i as f64, 70 + i as u64).unwrap(),
            )),
        )
    });
    // Dryden reads each lane's velocity (its airspeed through the turbulence).
    lane_forms_agree(|i| {
        let heading = 0.7 * i as f64;
        let mean = Vector3::new(heading.cos(), heading.sin(), 0.0) * (2.0 + i as f64);
        (
            Dryden::new(mean, 5.0 + i as f64, 300 + i as u64).unwrap(),
            MotionCapture::lab(400 + i as u64),
        )
    });
}

#[test]
fn a_batch_leaves_its_lane_forms_where_single_flights_leave_them() {
    // After a batch, each force and sensor continues its stream where flying alone would have
    // left it: a second flight with the same objects gives the same result both ways. (The
    // flights last equally long: a lane that ends early goes on drawing until the batch ends.)
    let vehicle = Vehicle::paper();
    let config = MissionConfig::default();
    let plans: [StraightLine; LANE_COUNT] = std::array::from_fn(|i| {
        let heading = i as f64;
        let start = Vector3::new(0.0, 0.0, 10.0);
        let goal = start + Vector3::new(3.0 * heading.cos(), 3.0 * heading.sin(), 0.0);
        StraightLine::minimum_jerk(start, goal, 1.5, 2.0)
    });
    let make = |i: usize| {
        (
            PaperForce::new(20.0, PaperForceProfile::default(), i as u64).unwrap(),
            PaperNoise::new(2.0, 50 + i as u64).unwrap(),
        )
    };
    let mut singles = Vec::new();
    for (i, plan) in plans.iter().enumerate() {
        let (mut d, mut s) = make(i);
        let mut c = FuzzyCascade::fuzzy(&vehicle).unwrap();
        fly(&vehicle, plan, &mut c, &mut d, &mut s, &config).unwrap();
        singles.push(fly(&vehicle, plan, &mut c, &mut d, &mut s, &config).unwrap());
    }
    let mut ds: [PaperForce; LANE_COUNT] = std::array::from_fn(|i| make(i).0);
    let mut ss: [PaperNoise; LANE_COUNT] = std::array::from_fn(|i| make(i).1);
    let mut c = FuzzyCascade::<Lanes>::fuzzy(&vehicle).unwrap();
    fly_batch(&vehicle, &plans, &mut c, &mut ds, &mut ss, &config).unwrap();
    let second = fly_batch(&vehicle, &plans, &mut c, &mut ds, &mut ss, &config).unwrap();
    assert_same(&singles, &second);
}

#[test]
fn the_tables_sensor_enum_measures_in_lanes_only_when_every_sensor_is_noisy() {
    let noisy = |i: usize| PaperSensor::Noise(Box::new(PaperNoise::new(2.0, i as u64).unwrap()));
    let mut all: [PaperSensor; LANE_COUNT] = std::array::from_fn(noisy);
    assert!(PaperSensor::lanes(&mut all).is_ok());
    let mut mixed: [PaperSensor; LANE_COUNT] = std::array::from_fn(|i| {
        if i == 3 {
            PaperSensor::Perfect(Perfect)
        } else {
            noisy(i)
        }
    });
    assert!(PaperSensor::lanes(&mut mixed).is_err());
    // Sensors at different points of their streams (one has measured once) cannot share lanes.
    let mut apart: [PaperSensor; LANE_COUNT] = std::array::from_fn(noisy);
    apart[2].measure(
        0.0,
        &sim::State::hover_at(&Vehicle::paper(), Vector3::zeros()),
    );
    assert!(PaperSensor::lanes(&mut apart).is_err());
    assert!(PaperForce::lanes(&mut std::array::from_fn(|i| {
        PaperForce::new(1.0, PaperForceProfile::default(), i as u64).unwrap()
    }))
    .is_ok());
}
