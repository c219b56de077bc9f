//! Controllers: the mixer's conventions, the planner, the fuzzy surfaces, hover, reaching the
//! goal, and rejecting a steady force.

use nalgebra::{UnitQuaternion, Vector3, Vector4};
use sim::control::fuzzy::{Lateral, LateralInput, Tilt, TiltInput, Vertical, Yaw};
use sim::control::paper::paper_settings;
use sim::control::{
    Cascade, CascadeLaws, CascadeSettings, Controller, FuzzyCascade, FuzzyLaws, Mixer, PaperLaws,
    PidCascade, Reference,
};
use sim::environment::{ConstantForce, ConstantWind, NoWind, PaperForce, PaperForceProfile};
use sim::mission::{fly, Flight, MissionConfig};
use sim::path::StraightLine;
use sim::sensor::PaperNoise;
use sim::sensor::Perfect;
use sim::{derivative, Disturbance, Environment, Measurement, State, Vehicle};

fn hover_plan(at: Vector3<f64>) -> StraightLine {
    StraightLine {
        start: at,
        goal: at,
        duration: 0.0,
    }
}

fn fly_with<C: Controller, D: Disturbance>(
    vehicle: &Vehicle,
    plan: &StraightLine,
    controller: &mut C,
    disturbance: &mut D,
    hold: f64,
) -> Flight {
    let config = MissionConfig {
        hold_time: hold,
        ..MissionConfig::default()
    };
    fly(
        vehicle,
        plan,
        controller,
        disturbance,
        &mut Perfect,
        &config,
    )
    .unwrap()
}

#[test]
fn mixer_produces_the_asked_thrust_and_torques_with_the_dynamics_signs() {
    let vehicle = Vehicle::hummingbird();
    let mixer = Mixer::new(&vehicle).unwrap();
    let thrust = vehicle.weight() * 1.2;
    let torque = Vector3::new(0.02, -0.03, 0.004);
    let w = mixer.mix(thrust, &torque).0;
    let f = w.map(|w| vehicle.k_eta * w * w);
    assert!((f.sum() - thrust).abs() < 1e-9 * thrust);
    // Torques as the dynamics see them: the angular acceleration from the mixed command at
    // rest, in still air with the drag model off, must point along the asked torque.
    let mut still = vehicle.clone();
    still.drag = sim::DragModel::None;
    let mut state = State::hover_at(&still, Vector3::new(0.0, 0.0, 5.0));
    state.rotor_speeds = w;
    let d = derivative(&still, &state, &sim::RotorCommand(w), &Environment::calm());
    let alpha = still.inertia.try_inverse().unwrap() * torque;
    for k in 0..3 {
        assert!(
            (d.body_rates[k] - alpha[k]).abs() < 1e-6 * alpha.norm(),
            "axis {k}: dynamics {:?} vs asked {:?}",
            d.body_rates,
            alpha
        );
    }
}

#[test]
fn mixer_scales_an_impossible_torque_down_keeping_thrust_and_direction() {
    let vehicle = Vehicle::paper();
    let mixer = Mixer::new(&vehicle).unwrap();
    let thrust = 1.3 * vehicle.weight();
    let torque = Vector3::new(300.0, -150.0, 20.0);
    let w = mixer.mix(thrust, &torque).0;
    let f = w.map(|w| vehicle.k_eta * w * w);
    assert!((f.sum() - thrust).abs() < 1e-9 * thrust, "thrust kept");
    // The roll/pitch torque produced, from the rotor layout.
    let (mut tx, mut ty) = (0.0, 0.0);
    for (r, f) in vehicle.rotor_positions.iter().zip(f.iter()) {
        tx += r.y * f;
        ty -= r.x * f;
    }
    assert!(
        (ty / tx - torque.y / torque.x).abs() < 1e-9,
        "direction kept"
    );
    assert!(tx > 0.0 && tx < torque.x);
    // At least one rotor is at a limit: the scale is the largest that fits.
    assert!(w.iter().any(|w| (w - vehicle.rotor_speed_max).abs() < 1e-6
        || (w - vehicle.rotor_speed_min).abs() < 1e-6));
}

#[test]
fn mixer_clamps_to_the_speed_limits() {
    let vehicle = Vehicle::paper();
    let mixer = Mixer::new(&vehicle).unwrap();
    let w = mixer
        .mix(10.0 * vehicle.max_thrust(), &Vector3::new(500.0, 0.0, 50.0))
        .0;
    assert!(w
        .iter()
        .all(|w| (vehicle.rotor_speed_min..=vehicle.rotor_speed_max).contains(w)));
    let idle = mixer.mix(-5.0, &Vector3::zeros()).0;
    assert_eq!(idle, Vector4::repeat(vehicle.rotor_speed_min));
}

#[test]
fn minimum_jerk_plan_starts_and_ends_at_rest_within_limits() {
    let start = Vector3::new(1.0, 2.0, 3.0);
    let goal = Vector3::new(-4.0, 6.0, 5.0);
    let plan = StraightLine::minimum_jerk(start, goal, 1.5, 1.0);
    assert_eq!(plan.reference(-1.0).position, start);
    assert_eq!(plan.reference(plan.duration + 1.0).position, goal);
    let end = plan.reference(plan.duration * (1.0 - 1e-9));
    assert!((end.position - goal).norm() < 1e-6 && end.velocity.norm() < 1e-6);
    let (mut top_speed, mut top_accel) = (0.0_f64, 0.0_f64);
    let n = 2000;
    let dt = plan.duration / n as f64;
    for i in 0..=n {
        let r = plan.reference(i as f64 * dt);
        top_speed = top_speed.max(r.velocity.norm());
        top_accel = top_accel.max(r.acceleration.norm());
        assert!(plan.cross_track(&r.position) < 1e-12);
        if i > 0 {
            // Velocity is the derivative of position (central difference).
            let a = plan.reference((i as f64 - 0.5) * dt);
            let b = plan.reference((i as f64 - 1.0) * dt);
            let numeric = (r.position - b.position) / dt;
            assert!(
                (numeric - a.velocity).norm() < 1e-4,
                "t = {}",
                i as f64 * dt
            );
        }
    }
    assert!(top_speed <= 1.5 + 1e-9 && top_speed > 1.4, "{top_speed}");
    assert!(top_accel <= 1.0 + 1e-9, "{top_accel}");
}

#[test]
fn fuzzy_surfaces_are_the_rule_tables() {
    // Term peaks: the table's cell values exactly.
    let at = |ep, ev| Lateral::eval(&LateralInput { ep, ev }).accel;
    assert_eq!(at(0.0, 0.0), 0.0);
    assert!((at(0.25, 0.0) - 4.5).abs() < 1e-12);
    assert!((at(0.25, 0.75) - 9.0).abs() < 1e-12);
    assert!((at(-1.2, -3.0) + 14.0).abs() < 1e-12);
    // Out of range inputs are clamped: saturation.
    assert_eq!(at(50.0, 0.0), at(1.2, 0.0));
    // Odd symmetry and monotonicity along the error.
    let mut last = f64::NEG_INFINITY;
    for i in -60..=60 {
        let e = i as f64 * 0.02;
        let u = at(e, 0.3);
        assert!((u + at(-e, -0.3)).abs() < 1e-12);
        assert!(u >= last - 1e-12);
        last = u;
    }
    let tilt = Tilt::eval(&TiltInput {
        angle: 0.2,
        rate: 0.0,
    });
    assert!((tilt.alpha - 130.0).abs() < 1e-12);
}

#[test]
fn both_controllers_hold_hover() {
    for vehicle in [Vehicle::hummingbird(), Vehicle::paper()] {
        let at = Vector3::new(1.0, -2.0, 4.0);
        let plan = hover_plan(at);
        let mut fuzzy = FuzzyCascade::fuzzy(&vehicle).unwrap();
        let mut pid = PidCascade::pid(&vehicle).unwrap();
        for flight in [
            fly_with(&vehicle, &plan, &mut fuzzy, &mut NoWind, 3.0),
            fly_with(&vehicle, &plan, &mut pid, &mut NoWind, 3.0),
        ] {
            assert!(flight.failure.is_none());
            assert!(
                flight.metrics.max_cross_track < 1e-3,
                "{}: drifted {}",
                vehicle.name,
                flight.metrics.max_cross_track
            );
        }
    }
}

#[test]
fn both_controllers_reach_the_goal_without_wind() {
    for vehicle in [Vehicle::hummingbird(), Vehicle::paper()] {
        let plan = StraightLine::minimum_jerk(
            Vector3::new(0.0, 0.0, 8.0),
            Vector3::new(4.0, -3.0, 10.0),
            2.0,
            2.0,
        );
        let mut fuzzy = FuzzyCascade::fuzzy(&vehicle).unwrap();
        let mut pid = PidCascade::pid(&vehicle).unwrap();
        for flight in [
            fly_with(&vehicle, &plan, &mut fuzzy, &mut NoWind, 2.0),
            fly_with(&vehicle, &plan, &mut pid, &mut NoWind, 2.0),
        ] {
            let m = flight.metrics;
            assert!(flight.failure.is_none(), "{:?}", flight.failure);
            assert!(m.arrival_time.is_some(), "{}: never arrived", vehicle.name);
            assert!(
                m.final_error < 0.01,
                "{}: final error {}",
                vehicle.name,
                m.final_error
            );
            assert!(
                m.max_cross_track < 0.05,
                "{}: {}",
                vehicle.name,
                m.max_cross_track
            );
            assert!(
                m.paper_error >= 0.0 && m.paper_error < 0.02,
                "{}",
                m.paper_error
            );
        }
    }
}

/// Steady-state hover error under a constant 50 N push on the paper vehicle.
fn hover_error_under_force(settings: CascadeSettings) -> f64 {
    let vehicle = Vehicle::paper();
    let at = Vector3::new(0.0, 0.0, 10.0);
    let mut controller = Cascade::new(&vehicle, FuzzyLaws::default(), settings).unwrap();
    let mut push = ConstantForce {
        force: Vector3::new(30.0, -40.0, 0.0),
    };
    let flight = fly_with(&vehicle, &hover_plan(at), &mut controller, &mut push, 30.0);
    assert!(
        flight.failure.is_none(),
        "{settings:?}: {:?}",
        flight.failure
    );
    flight.metrics.final_error
}

#[test]
fn integral_action_and_disturbance_observer_reject_a_steady_force() {
    let default = CascadeSettings::default();
    let mut no_observer = default;
    no_observer.disturbance_feedforward = false;
    let mut neither = no_observer;
    neither.integral_gain = 0.0;
    let full = hover_error_under_force(default);
    let integral_only = hover_error_under_force(no_observer);
    let proportional = hover_error_under_force(neither);
    // Without either, a PD surface leaves an offset of about F / (m k_p) = 50 / (8 * 18) m.
    assert!(proportional > 0.2, "{proportional}");
    assert!(integral_only < 0.01, "integral alone: {integral_only}");
    assert!(full < 0.002, "observer and integral: {full}");
}

#[test]
fn fuzzy_cascade_flies_through_a_steady_wind() {
    let vehicle = Vehicle::hummingbird();
    let plan = StraightLine::minimum_jerk(
        Vector3::new(0.0, 0.0, 5.0),
        Vector3::new(5.0, 0.0, 5.0),
        2.0,
        2.0,
    );
    let mut fuzzy = FuzzyCascade::fuzzy(&vehicle).unwrap();
    let mut wind = ConstantWind {
        wind: Vector3::new(0.0, 8.0, 0.0),
    };
    let flight = fly_with(&vehicle, &plan, &mut fuzzy, &mut wind, 2.0);
    assert!(flight.failure.is_none());
    assert!(
        flight.metrics.final_error < 0.01,
        "{}",
        flight.metrics.final_error
    );
    assert!(
        flight.metrics.max_cross_track < 0.1,
        "{}",
        flight.metrics.max_cross_track
    );
}

#[test]
fn reset_forgets_the_integral() {
    let vehicle = Vehicle::paper();
    let mut c = FuzzyCascade::fuzzy(&vehicle).unwrap();
    let truth = State::hover_at(&vehicle, Vector3::new(0.0, 0.0, 10.0));
    let m = Measurement::exact(0.0, &truth);
    let far = Reference::hover(Vector3::new(1.0, 0.0, 10.0));
    let here = Reference::hover(truth.position);
    let fresh = c.command(&m, &here, 0.002);
    for _ in 0..200 {
        c.command(&m, &far, 0.002);
    }
    c.reset();
    assert_eq!(c.command(&m, &here, 0.002), fresh);
    let _ = UnitQuaternion::<f64>::identity();
}

/// Every call of the paper-faithful laws in a flight, with the surface's index in
/// `rules/paper.fz` (0 approach, 1 cross, 2 attitude, 3 heading), its inputs and its output.
#[derive(Debug, Clone, Default)]
struct Recording(std::rc::Rc<std::cell::RefCell<Vec<Call>>>);

/// One surface evaluation: (surface, first input, second input, output).
type Call = (usize, f64, f64, f64);

impl Recording {
    fn keep(&self, surface: usize, a: f64, b: f64, out: f64) -> f64 {
        self.0.borrow_mut().push((surface, a, b, out));
        out
    }
}

impl CascadeLaws<f64> for Recording {
    fn lateral(&self, e: f64, r: f64) -> f64 {
        self.keep(1, e, r, PaperLaws.lateral(e, r))
    }
    fn vertical(&self, e: f64, r: f64) -> f64 {
        self.keep(1, e, r, PaperLaws.vertical(e, r))
    }
    fn tilt(&self, e: f64, r: f64) -> f64 {
        self.keep(2, e, r, PaperLaws.tilt(e, r))
    }
    fn yaw(&self, e: f64, r: f64) -> f64 {
        self.keep(3, e, r, PaperLaws.yaw(e, r))
    }
    fn position_loop(&self, p: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        let out = PaperLaws.position_loop(p, v);
        self.keep(0, p.x, v.x, out.x);
        self.keep(1, p.y, v.y, out.y);
        self.keep(1, p.z, v.z, out.z);
        out
    }
    fn attitude_loop(&self, a: &Vector3<f64>, r: &Vector3<f64>) -> Vector3<f64> {
        let out = PaperLaws.attitude_loop(a, r);
        self.keep(2, a.x, r.x, out.x);
        self.keep(2, a.y, r.y, out.y);
        self.keep(3, a.z, r.z, out.z);
        out
    }
}

#[test]
fn paper_fuzzy_in_flight_is_the_reference_engine() {
    // One gusty, noisy mission of the paper protocol flown with the generated Mamdani code;
    // every surface output of every control step against the engine on the same file.
    let text = include_str!("../../rules/paper.fz");
    let ir = fcl_lang::compile(&fcl_lang::SourceFile::new("rules/paper.fz", text))
        .expect("rules/paper.fz compiles");
    let names: Vec<&str> = ir.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["approach", "cross", "attitude", "heading"]);
    let vehicle = Vehicle::paper();
    let recording = Recording::default();
    let mut controller =
        Cascade::new(&vehicle, recording.clone(), paper_settings()).expect("paper mixes");
    let plan = StraightLine::minimum_jerk(
        Vector3::new(0.0, 0.0, 15.0),
        Vector3::new(6.0, -7.0, 18.0),
        2.0,
        2.0,
    );
    let mut wind = PaperForce::new(40.0, PaperForceProfile::default(), 7).unwrap();
    let mut noise = PaperNoise::new(3.0, 8).unwrap();
    let flight = fly(
        &vehicle,
        &plan,
        &mut controller,
        &mut wind,
        &mut noise,
        &MissionConfig::default(),
    )
    .unwrap();
    assert!(flight.failure.is_none(), "{:?}", flight.failure);
    let calls = recording.0.borrow();
    let steps = ((plan.duration + 3.0) * 500.0) as usize;
    assert!(calls.len() >= 6 * steps, "{} calls", calls.len());
    let mut worst = [0.0f64; 4];
    let mut saturated = [0usize; 4];
    for &(k, a, b, out) in calls.iter() {
        let engine = fcl_lang::Engine::new(&ir[k]).eval(&[a, b]).unwrap()[0];
        let range = &ir[k].outputs[0].variable.range;
        let width = range.hi - range.lo;
        worst[k] = worst[k].max((out - engine).abs() / width);
        let first = &ir[k].inputs[0].range;
        saturated[k] += usize::from(a.abs() >= first.hi);
    }
    for (k, w) in worst.iter().enumerate() {
        assert!(*w <= 1e-12, "{}: {w:e} x range", names[k]);
    }
    // The flight reaches the far sets: along the line it starts 10 m out.
    assert!(
        saturated[0] > 100,
        "approach far sets used {} times",
        saturated[0]
    );
}

/// The cascade's surfaces through the constant-folded `eval_lanes`, as they flew before the
/// files declared tunable numbers.
struct ConstantFolded;

impl CascadeLaws for ConstantFolded {
    fn lateral(&self, e: f64, rate: f64) -> f64 {
        Lateral::eval_lanes::<1>([[e], [rate]])[0][0]
    }
    fn vertical(&self, e: f64, rate: f64) -> f64 {
        Vertical::eval_lanes::<1>([[e], [rate]])[0][0]
    }
    fn tilt(&self, e: f64, rate: f64) -> f64 {
        Tilt::eval_lanes::<1>([[e], [rate]])[0][0]
    }
    fn yaw(&self, e: f64, rate: f64) -> f64 {
        Yaw::eval_lanes::<1>([[e], [rate]])[0][0]
    }
}

#[test]
fn surfaces_at_the_files_numbers_are_the_constant_folded_ones_bit_for_bit() {
    let laws = FuzzyLaws::default();
    let ranges = [
        Lateral::INPUT_RANGES,
        Vertical::INPUT_RANGES,
        Tilt::INPUT_RANGES,
        Yaw::INPUT_RANGES,
    ];
    for (s, ranges) in ranges.iter().enumerate() {
        // A grid over 1.5 times each range (outside it, the inputs are clamped), and NaN.
        let at = |k: usize, i: usize| {
            let (lo, hi) = ranges[k];
            lo * 1.5 + (hi - lo) * 1.5 * (i as f64) / 39.0
        };
        for i in 0..40 {
            for j in 0..41 {
                let (a, b) = (at(0, i), if j == 40 { f64::NAN } else { at(1, j) });
                let (folded, with) = match s {
                    0 => (ConstantFolded.lateral(a, b), laws.lateral(a, b)),
                    1 => (ConstantFolded.vertical(a, b), laws.vertical(a, b)),
                    2 => (ConstantFolded.tilt(a, b), laws.tilt(a, b)),
                    _ => (ConstantFolded.yaw(a, b), laws.yaw(a, b)),
                };
                assert_eq!(
                    folded.to_bits(),
                    with.to_bits(),
                    "surface {s} at ({a}, {b})"
                );
            }
        }
    }
}

#[test]
fn a_noisy_flight_at_the_files_numbers_is_the_constant_folded_one() {
    let vehicle = Vehicle::paper();
    let plan = StraightLine::minimum_jerk(
        Vector3::new(0.0, 0.0, 15.0),
        Vector3::new(6.0, -8.0, 12.0),
        2.0,
        2.0,
    );
    let flights = [true, false].map(|folded| {
        let mut wind = PaperForce::new(40.0, PaperForceProfile::default(), 7).unwrap();
        let mut noise = PaperNoise::new(5.0, 11).unwrap();
        let config = MissionConfig::default();
        if folded {
            let mut c = Cascade::new(&vehicle, ConstantFolded, CascadeSettings::default()).unwrap();
            fly(&vehicle, &plan, &mut c, &mut wind, &mut noise, &config).unwrap()
        } else {
            let mut c = FuzzyCascade::fuzzy(&vehicle).unwrap();
            fly(&vehicle, &plan, &mut c, &mut wind, &mut noise, &config).unwrap()
        }
    });
    assert!(flights[0].failure.is_none());
    assert_eq!(flights[0].metrics, flights[1].metrics);
    assert_eq!(
        flights[0].metrics.paper_error.to_bits(),
        flights[1].metrics.paper_error.to_bits()
    );
}

#[test]
fn the_tuned_files_fly_as_their_own_compiled_surfaces() {
    use sim::control::fuzzy::{tuned, LateralParams, TiltParams, VerticalParams, YawParams};
    use sim::control::fuzzy::{TiltInput as TI, VerticalInput, YawInput};
    let laws = FuzzyLaws::tuned();
    assert_ne!(
        laws,
        FuzzyLaws::default(),
        "the tuned files hold the hand-written numbers"
    );
    assert_eq!(tuned::LateralParams::NAMES, LateralParams::NAMES);
    assert_eq!(tuned::VerticalParams::NAMES, VerticalParams::NAMES);
    assert_eq!(tuned::TiltParams::NAMES, TiltParams::NAMES);
    assert_eq!(tuned::YawParams::NAMES, YawParams::NAMES);
    for i in 0..41 {
        for j in 0..41 {
            let (u, w) = (i as f64 / 20.0 - 1.0, j as f64 / 20.0 - 1.0);
            let pairs = [
                (
                    tuned::Lateral::eval(&tuned::LateralInput {
                        ep: 1.3 * u,
                        ev: 3.2 * w,
                    })
                    .accel,
                    Lateral::eval_with(
                        &laws.lateral,
                        &LateralInput {
                            ep: 1.3 * u,
                            ev: 3.2 * w,
                        },
                    )
                    .accel,
                ),
                (
                    tuned::Vertical::eval(&tuned::VerticalInput { ep: u, ev: 3.0 * w }).accel,
                    Vertical::eval_with(&laws.vertical, &VerticalInput { ep: u, ev: 3.0 * w })
                        .accel,
                ),
                (
                    tuned::Tilt::eval(&tuned::TiltInput {
                        angle: 0.4 * u,
                        rate: 12.0 * w,
                    })
                    .alpha,
                    Tilt::eval_with(
                        &laws.tilt,
                        &TI {
                            angle: 0.4 * u,
                            rate: 12.0 * w,
                        },
                    )
                    .alpha,
                ),
                (
                    tuned::Yaw::eval(&tuned::YawInput {
                        angle: u,
                        rate: 4.0 * w,
                    })
                    .alpha,
                    Yaw::eval_with(
                        &laws.yaw,
                        &YawInput {
                            angle: u,
                            rate: 4.0 * w,
                        },
                    )
                    .alpha,
                ),
            ];
            for (k, (file, with)) in pairs.iter().enumerate() {
                assert_eq!(file.to_bits(), with.to_bits(), "surface {k} at ({u}, {w})");
            }
        }
    }
}

#[test]
fn the_tuned_pid_gains_parse_and_record_their_tuning() {
    let file: sim::control::pid::TunedGains =
        serde_json::from_str(sim::control::pid::TUNED_GAINS).unwrap();
    assert_eq!(file.gains, sim::control::PidLaws::tuned());
    assert_ne!(file.gains, sim::control::PidLaws::default());
    assert!(
        file.tuning[0].contains("Tuned by `quadsim tune`"),
        "{:?}",
        file.tuning
    );
}
