//! Cost of the physics: one `derivative` and one RK4 step for each vehicle preset, and one lane
//! step (eight flights) beside eight scalar steps on the same flights. Steps use a prepared
//! [`Stepper`], as the mission loop does; `rk4_step` (preparing one per call) is shown beside.
//! `cargo bench -p sim --bench physics -- --warm-up-time 1 --measurement-time 2`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::{UnitQuaternion, Vector3, Vector4};
use sim::integrate::{rk4_step_baseline, LaneLevel};
use sim::lanes::{Gather, Lanes, LANE_COUNT};
use sim::{derivative, rk4_step, Environment, RotorCommand, State, Stepper, Vehicle};

fn physics(c: &mut Criterion) {
    for vehicle in [
        Vehicle::hummingbird(),
        Vehicle::crazyflie(),
        Vehicle::paper(),
    ] {
        let hover = vehicle.hover_rotor_speed();
        // A generic moving, tilted, spinning state in a crosswind, so no term is trivially zero.
        let state = State {
            position: Vector3::new(1.0, -2.0, 3.0),
            velocity: Vector3::new(0.5, 0.3, -0.2),
            attitude: UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3),
            body_rates: Vector3::new(0.4, -0.3, 0.2),
            rotor_speeds: Vector4::new(1.01, 0.99, 1.02, 0.98) * hover,
        };
        let command = RotorCommand(Vector4::new(1.05, 0.95, 1.0, 1.0) * hover);
        let env = Environment {
            wind: Vector3::new(3.0, -1.0, 0.0),
            external_force: Vector3::new(0.1, 0.0, 0.0),
        };
        c.bench_function(&format!("derivative/{}", vehicle.name), |b| {
            b.iter(|| derivative(black_box(&vehicle), black_box(&state), &command, &env))
        });
        let stepper = Stepper::<f64>::new(&vehicle);
        c.bench_function(&format!("step/{}", vehicle.name), |b| {
            b.iter(|| black_box(&stepper).step(black_box(&state), &command, &env, 0.001))
        });
        c.bench_function(&format!("rk4_step/{}", vehicle.name), |b| {
            b.iter(|| {
                rk4_step(
                    black_box(&vehicle),
                    black_box(&state),
                    &command,
                    &env,
                    0.001,
                )
            })
        });
        // The same step without the AVX2 build, to show what the dispatch buys.
        c.bench_function(&format!("rk4_step_baseline/{}", vehicle.name), |b| {
            b.iter(|| {
                let v = black_box(&vehicle);
                rk4_step_baseline(v, black_box(&state), &command, &env, 0.001)
            })
        });
        lanes(c, &vehicle, &state, &command, &env);
    }
}

/// Eight different flights (the bench state, each lane nudged) stepped as one batch, on every
/// instruction-set level the CPU has, and the same eight stepped one by one.
fn lanes(
    c: &mut Criterion,
    vehicle: &Vehicle,
    state: &State,
    command: &RotorCommand,
    env: &Environment,
) {
    let states: [State; LANE_COUNT] = std::array::from_fn(|i| State {
        velocity: state.velocity * (1.0 + 0.01 * i as f64),
        ..*state
    });
    let commands: [RotorCommand; LANE_COUNT] =
        std::array::from_fn(|i| RotorCommand(command.0 * (1.0 - 0.005 * i as f64)));
    let envs: [Environment; LANE_COUNT] = std::array::from_fn(|i| Environment {
        wind: env.wind * (0.5 + 0.1 * i as f64),
        ..*env
    });
    let (state_lanes, command_lanes, env_lanes) = (
        State::<Lanes>::gather(&states),
        RotorCommand::gather(&commands),
        Environment::gather(&envs),
    );
    let stepper = Stepper::<Lanes>::new(vehicle);
    c.bench_function(&format!("step_lanes/{}", vehicle.name), |b| {
        b.iter(|| {
            black_box(&stepper).step(black_box(&state_lanes), &command_lanes, &env_lanes, 0.001)
        })
    });
    for level in [LaneLevel::Avx512, LaneLevel::Avx2, LaneLevel::Baseline] {
        if level.is_supported() {
            c.bench_function(&format!("step_lanes_{level:?}/{}", vehicle.name), |b| {
                b.iter(|| {
                    black_box(&stepper).step_at(
                        level,
                        black_box(&state_lanes),
                        &command_lanes,
                        &env_lanes,
                        0.001,
                    )
                })
            });
        }
    }
    let single = Stepper::<f64>::new(vehicle);
    c.bench_function(&format!("step_x8/{}", vehicle.name), |b| {
        b.iter(|| {
            let (stepper, states) = (black_box(&single), black_box(&states));
            let out: [State; LANE_COUNT] =
                std::array::from_fn(|i| stepper.step(&states[i], &commands[i], &envs[i], 0.001));
            out
        })
    });
}

criterion_group!(benches, physics);
criterion_main!(benches);
