//! Batched physics: lane `i` of `rk4_step_lanes` is bit-identical to `rk4_step` on lane `i`'s
//! flight, for every vehicle, drag model and rotor layout, and every instruction-set level the
//! CPU supports gives the baseline's bits.

use nalgebra::{UnitQuaternion, Vector3, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sim::integrate::{rk4_step_lanes_at, LaneLevel};
use sim::lanes::{Gather, Lanes, LANE_COUNT};
use sim::{rk4_step, rk4_step_lanes, DragModel, Environment, RotorCommand, State, Vehicle};

/// Chained steps per vehicle.
const STEPS: usize = 200;

/// The presets plus the branches no preset takes: no drag, linear drag on a rotorpy vehicle,
/// and hubs off the rotor plane with a flapping moment and off-diagonal inertia.
fn vehicles() -> Vec<Vehicle> {
    let mut all: Vec<Vehicle> = ["hummingbird", "crazyflie", "paper"]
        .iter()
        .map(|name| Vehicle::by_name(name).expect("preset"))
        .collect();
    let mut no_drag = Vehicle::hummingbird();
    no_drag.drag = DragModel::None;
    all.push(no_drag);
    let mut linear = Vehicle::crazyflie();
    linear.drag = DragModel::Linear {
        translational: Vector3::new(0.01, 0.02, 0.03),
        rotational: Vector3::new(1e-4, 2e-4, 3e-4),
    };
    all.push(linear);
    let mut general = Vehicle::hummingbird();
    general.rotor_positions[1].z = 0.03;
    general.rotor_positions[3].z = -0.02;
    if let DragModel::Rotorpy { k_flap, .. } = &mut general.drag {
        *k_flap = 2e-5;
    }
    general.inertia[(0, 1)] = 1e-4;
    general.inertia[(1, 0)] = 1e-4;
    all.push(general);
    all
}

/// A random moving, tilted, spinning flight near hover.
fn random_state(rng: &mut ChaCha8Rng, hover: f64) -> State {
    let mut r = |s: f64| rng.random_range(-s..s);
    State {
        position: Vector3::new(r(5.0), r(5.0), r(5.0)),
        velocity: Vector3::new(r(3.0), r(3.0), r(3.0)),
        attitude: UnitQuaternion::from_euler_angles(r(0.8), r(0.8), r(3.0)),
        body_rates: Vector3::new(r(2.0), r(2.0), r(2.0)),
        rotor_speeds: Vector4::new(1.0 + r(0.2), 1.0 + r(0.2), 1.0 + r(0.2), 1.0 + r(0.2)) * hover,
    }
}

/// Per-lane commands: lane 0 beyond both speed limits, lane 1 NaN on one rotor, lane 2 exact
/// hover, the rest random near hover.
fn commands(rng: &mut ChaCha8Rng, vehicle: &Vehicle) -> [RotorCommand; LANE_COUNT] {
    let hover = vehicle.hover_rotor_speed();
    std::array::from_fn(|lane| {
        let mut c = Vector4::from_fn(|_, _| hover * (1.0 + rng.random_range(-0.1..0.1)));
        match lane {
            0 => {
                c[0] = vehicle.rotor_speed_max * 1.5;
                c[1] = vehicle.rotor_speed_min - 100.0;
            }
            1 => c[2] = f64::NAN,
            2 => c = Vector4::repeat(hover),
            _ => {}
        }
        RotorCommand(c)
    })
}

/// Random wind and external force per lane (lane 2 calm).
fn environments(rng: &mut ChaCha8Rng) -> [Environment; LANE_COUNT] {
    std::array::from_fn(|lane| {
        let mut r = |s: f64| rng.random_range(-s..s);
        if lane == 2 {
            return Environment::default();
        }
        Environment {
            wind: Vector3::new(r(8.0), r(8.0), r(2.0)),
            external_force: Vector3::new(r(2.0), r(2.0), r(0.5)),
        }
    })
}

/// Every number of a state, in a fixed order.
fn numbers(s: &State) -> Vec<f64> {
    let parts = [
        s.position.as_slice(),
        s.velocity.as_slice(),
        s.attitude.coords.as_slice(),
        s.body_rates.as_slice(),
        s.rotor_speeds.as_slice(),
    ];
    parts.concat()
}

/// Equal bit for bit, except that any NaN matches any NaN (payloads may differ).
fn assert_same_bits(actual: &State, expected: &State, context: &str) {
    for (k, (a, e)) in numbers(actual).iter().zip(numbers(expected)).enumerate() {
        let same = if e.is_nan() {
            a.is_nan()
        } else {
            a.to_bits() == e.to_bits()
        };
        assert!(same, "{context}, component {k}: lanes {a:e}, scalar {e:e}");
    }
}

/// Lane `i` of `lanes` against `singles[i]`, all lanes.
fn assert_lanes_match(lanes: &State<Lanes>, singles: &[State; LANE_COUNT], context: &str) {
    for (i, single) in singles.iter().enumerate() {
        assert_same_bits(&lanes.lane(i), single, &format!("{context}, lane {i}"));
    }
}

#[test]
fn each_lane_equals_the_scalar_step() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let dt = 0.001;
    for vehicle in vehicles() {
        let hover = vehicle.hover_rotor_speed();
        let mut singles: [State; LANE_COUNT] =
            std::array::from_fn(|_| random_state(&mut rng, hover));
        singles[2] = State::hover_at(&vehicle, Vector3::zeros());
        let mut lanes = State::<Lanes>::gather(&singles);
        // New commands and environments every 50 steps, as a controller and gusts would.
        for _block in 0..STEPS / 50 {
            let cmds = commands(&mut rng, &vehicle);
            let envs = environments(&mut rng);
            let (cmd_lanes, env_lanes) = (RotorCommand::gather(&cmds), Environment::gather(&envs));
            for _ in 0..50 {
                lanes = rk4_step_lanes(&vehicle, &lanes, &cmd_lanes, &env_lanes, dt);
                for i in 0..LANE_COUNT {
                    singles[i] = rk4_step(&vehicle, &singles[i], &cmds[i], &envs[i], dt);
                }
                assert_lanes_match(&lanes, &singles, &vehicle.name);
            }
        }
        // The NaN lane diverged and the others did not, so the test sees both kinds.
        assert!(
            !singles[1].is_finite(),
            "{}: NaN command lane",
            vehicle.name
        );
        assert!(
            singles[0].is_finite() && singles[3].is_finite(),
            "{}",
            vehicle.name
        );
    }
}

#[test]
fn every_supported_level_equals_the_baseline() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let levels = [LaneLevel::Avx512, LaneLevel::Avx2, LaneLevel::Baseline];
    let supported: Vec<LaneLevel> = levels.into_iter().filter(|l| l.is_supported()).collect();
    eprintln!("levels on this CPU: {supported:?}");
    assert_eq!(LaneLevel::detect(), supported[0], "detect picks the widest");
    for vehicle in vehicles() {
        let hover = vehicle.hover_rotor_speed();
        let starts: [State; LANE_COUNT] = std::array::from_fn(|_| random_state(&mut rng, hover));
        let cmd = RotorCommand::gather(&commands(&mut rng, &vehicle));
        let env = Environment::gather(&environments(&mut rng));
        let mut states = vec![State::<Lanes>::gather(&starts); supported.len()];
        for _ in 0..50 {
            for (state, level) in states.iter_mut().zip(&supported) {
                *state = rk4_step_lanes_at(*level, &vehicle, state, &cmd, &env, 0.001)
                    .expect("supported level");
            }
            let baseline = states.last().expect("baseline is always supported");
            let baseline: [State; LANE_COUNT] = std::array::from_fn(|i| baseline.lane(i));
            for (state, level) in states.iter().zip(&supported) {
                assert_lanes_match(state, &baseline, &format!("{} {level:?}", vehicle.name));
            }
        }
    }
}
