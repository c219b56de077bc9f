//! The flight loop: failures are reported (never a panic), zero-order hold at the controller
//! rate, recording, configuration errors, metric definitions.

use nalgebra::{Vector3, Vector4};
use sim::control::{Controller, FuzzyCascade, Reference};
use sim::environment::NoWind;
use sim::mission::{fly, Failure, MissionConfig, MissionError};
use sim::path::StraightLine;
use sim::sensor::Perfect;
use sim::{Disturbance, Environment, Measurement, RotorCommand, State, Vehicle};

/// Always the same rotor speeds; counts its calls.
struct Fixed {
    speeds: Vector4<f64>,
    calls: usize,
}

impl Controller for Fixed {
    fn reset(&mut self) {
        self.calls = 0;
    }
    fn command(&mut self, _: &Measurement, _: &Reference, _: f64) -> RotorCommand {
        self.calls += 1;
        RotorCommand(self.speeds)
    }
}

/// An environment that turns into NaN at t = 0.5 s.
struct Poison;

impl Disturbance for Poison {
    fn environment(&mut self, t: f64, _: &State) -> Environment {
        let f = if t >= 0.5 { f64::NAN } else { 0.0 };
        Environment {
            wind: Vector3::zeros(),
            external_force: Vector3::new(f, 0.0, 0.0),
        }
    }
}

fn plan() -> StraightLine {
    StraightLine::minimum_jerk(
        Vector3::new(0.0, 0.0, 2.0),
        Vector3::new(3.0, 0.0, 2.0),
        2.0,
        2.0,
    )
}

#[test]
fn motors_off_is_a_ground_strike() {
    let v = Vehicle::hummingbird();
    let mut c = Fixed {
        speeds: Vector4::zeros(),
        calls: 0,
    };
    let f = fly(
        &v,
        &plan(),
        &mut c,
        &mut NoWind,
        &mut Perfect,
        &MissionConfig::default(),
    )
    .unwrap();
    match f.failure {
        // Free fall from 2 m: sqrt(2 * 2 / 9.81) = 0.64 s (plus the spin-down of the motors).
        Some(Failure::GroundStrike { t }) => assert!((0.6..1.0).contains(&t), "{t}"),
        other => panic!("expected a ground strike, got {other:?}"),
    }
    assert!(f.metrics.flight_time < 1.0);
}

#[test]
fn one_sided_thrust_is_a_flip() {
    let v = Vehicle::hummingbird();
    let w = v.rotor_speed_max;
    let mut c = Fixed {
        speeds: Vector4::new(w, w, 0.0, 0.0),
        calls: 0,
    };
    let mut high = plan();
    high.start.z = 50.0;
    high.goal.z = 50.0;
    let f = fly(
        &v,
        &high,
        &mut c,
        &mut NoWind,
        &mut Perfect,
        &MissionConfig::default(),
    )
    .unwrap();
    assert!(
        matches!(f.failure, Some(Failure::Flipped { .. })),
        "{:?}",
        f.failure
    );
}

#[test]
fn a_non_finite_state_is_reported() {
    let v = Vehicle::hummingbird();
    let mut c = FuzzyCascade::fuzzy(&v).unwrap();
    let f = fly(
        &v,
        &plan(),
        &mut c,
        &mut Poison,
        &mut Perfect,
        &MissionConfig::default(),
    )
    .unwrap();
    match f.failure {
        Some(Failure::NonFinite { t }) => assert!((t - 0.501).abs() < 1e-9, "{t}"),
        other => panic!("expected a non-finite state, got {other:?}"),
    }
    assert!(f.metrics.path_length.is_finite());
}

#[test]
fn controller_runs_at_its_rate_with_zero_order_hold() {
    let v = Vehicle::hummingbird();
    let hover = v.hover_rotor_speed();
    let line = StraightLine {
        start: Vector3::new(0.0, 0.0, 5.0),
        goal: Vector3::new(0.0, 0.0, 5.0),
        duration: 0.0,
    };
    let config = MissionConfig {
        control_rate: 100.0,
        hold_time: 1.0,
        record_every: Some(0.001),
        ..MissionConfig::default()
    };
    let mut c = Fixed {
        speeds: Vector4::repeat(hover),
        calls: 0,
    };
    let f = fly(&v, &line, &mut c, &mut NoWind, &mut Perfect, &config).unwrap();
    assert_eq!(c.calls, 100);
    assert_eq!(f.trajectory.len(), 1001);
    assert!(f
        .trajectory
        .iter()
        .all(|s| s.command == Vector4::repeat(hover)));
    // Hovering on the exact hover speed in still air stays put.
    assert!(f.metrics.max_cross_track < 1e-9);
    assert_eq!(f.metrics.arrival_time, Some(0.001));
}

#[test]
fn bad_configurations_are_errors() {
    let v = Vehicle::hummingbird();
    let mut c = FuzzyCascade::fuzzy(&v).unwrap();
    let mut run =
        |config: MissionConfig| fly(&v, &plan(), &mut c, &mut NoWind, &mut Perfect, &config);
    for dt in [0.0, -1e-3, f64::NAN] {
        let e = run(MissionConfig {
            dt,
            ..MissionConfig::default()
        })
        .unwrap_err();
        assert!(matches!(e, MissionError::Setting(_)));
        assert!(e.to_string().contains("dt"));
    }
    let e = run(MissionConfig {
        control_rate: 5000.0,
        ..MissionConfig::default()
    })
    .unwrap_err();
    assert!(matches!(e, MissionError::Setting(_)), "{e}");
    assert!(e.to_string().contains("control_rate"), "{e}");
    let e = run(MissionConfig {
        hold_time: -1.0,
        ..MissionConfig::default()
    })
    .unwrap_err();
    assert!(e.to_string().contains("hold_time"), "{e}");
}

#[test]
fn metrics_follow_their_definitions() {
    let v = Vehicle::paper();
    let p = StraightLine::minimum_jerk(
        Vector3::new(0.0, 0.0, 10.0),
        Vector3::new(0.0, 6.0, 10.0),
        2.0,
        2.0,
    );
    let mut c = FuzzyCascade::fuzzy(&v).unwrap();
    let config = MissionConfig {
        record_every: Some(0.001),
        ..MissionConfig::default()
    };
    let f = fly(&v, &p, &mut c, &mut NoWind, &mut Perfect, &config).unwrap();
    let m = f.metrics;
    let tr = &f.trajectory;
    assert!(f.failure.is_none());
    assert!((m.paper_error - (m.path_length - 6.0)).abs() < 1e-12);
    assert!(m.paper_error >= 0.0);
    assert!((m.flight_time - (p.duration + config.hold_time)).abs() < 1e-9);
    let max_cross = tr
        .iter()
        .map(|s| p.cross_track(&s.state.position))
        .fold(0.0, f64::max);
    assert!((max_cross - m.max_cross_track).abs() < 1e-12);
    assert!(m.rms_cross_track <= m.max_cross_track);
    let over = tr
        .iter()
        .map(|s| p.past_goal(&s.state.position))
        .fold(0.0, f64::max);
    assert!((over - m.overshoot).abs() < 1e-12);
    let t_arrive = m.arrival_time.expect("arrives");
    let at = tr.iter().find(|s| (s.t - t_arrive).abs() < 1e-9).unwrap();
    assert!((at.state.position - p.goal).norm() <= config.arrival_radius);
    let settle = m.settling_time.expect("settles");
    assert!(tr
        .iter()
        .filter(|s| s.t > settle + 1e-9)
        .all(|s| (s.state.position - p.goal).norm() <= config.settle_band));
}
