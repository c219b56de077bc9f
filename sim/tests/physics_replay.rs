//! Open-loop replay and its CSV formats: zero-order hold, sampling, and line-numbered errors.

use std::path::Path;

use nalgebra::{Vector3, Vector4};
use sim::integrate::rk4_steps;
use sim::replay::{parse_command_csv, replay_in, write_trajectory};
use sim::{replay, Environment, RotorCommand, SimError, State, Vehicle};

fn parse(text: &str) -> Result<Vec<(f64, Vector4<f64>)>, SimError> {
    parse_command_csv(text.as_bytes(), Path::new("cmds.csv"))
}

fn error_of(text: &str) -> String {
    parse(text).expect_err("should be rejected").to_string()
}

#[test]
fn good_command_csv_parses() {
    let rows = parse("t,w1,w2,w3,w4\n0, 400, 401, 402, 403\n# a comment\n0.5,1,2,3,4\n").unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0], (0.0, Vector4::new(400.0, 401.0, 402.0, 403.0)));
    assert_eq!(rows[1], (0.5, Vector4::new(1.0, 2.0, 3.0, 4.0)));
}

#[test]
fn malformed_command_csv_names_the_line() {
    assert_eq!(
        error_of("t,w1,w2,w3,w4\n0,1,2,3,4\n0.1,1,2,x,4\n"),
        "cmds.csv:3: column `w3` is `x`, not a number"
    );
    assert_eq!(
        error_of("t,w1,w2,w3,w4\n0,1,2,3,4\n0.1,1,2,3\n"),
        "cmds.csv:3: expected 5 columns (t,w1,w2,w3,w4), found 4"
    );
    assert_eq!(
        error_of("time,a,b,c,d\n0,1,2,3,4\n"),
        "cmds.csv:1: the header must be `t,w1,w2,w3,w4`, found `time,a,b,c,d`"
    );
    assert_eq!(
        error_of("t,w1,w2,w3,w4\n0,1,2,3,4\n1,1,2,3,4\n1,1,2,3,4\n"),
        "cmds.csv:4: time 1 s is not after the previous row's 1 s (times must increase)"
    );
    assert!(error_of("t,w1,w2,w3,w4\n0,1,2,3,4\n0.2,inf,2,3,4\n")
        .starts_with("cmds.csv:3: column `w1`"));
    assert!(error_of("").starts_with("cmds.csv:1: the file is empty"));
    assert!(error_of("t,w1,w2,w3,w4\n0,1,2,3,4\n").contains("at least two are needed"));
}

#[test]
fn missing_file_is_an_io_error_naming_it() {
    let err = sim::read_command_csv(Path::new("/nonexistent/cmds.csv")).unwrap_err();
    assert!(
        err.to_string().starts_with("/nonexistent/cmds.csv: "),
        "{err}"
    );
}

#[test]
fn replay_holds_each_command_until_the_next() {
    let v = Vehicle::hummingbird();
    let s0 = State::hover_at(&v, Vector3::new(0.0, 0.0, 1.0));
    let a = Vector4::new(480.0, 470.0, 480.0, 470.0);
    let b = Vector4::new(460.0, 465.0, 470.0, 475.0);
    let commands = [(0.0, a), (0.3, b), (0.5, b)];
    let out = replay(&v, &s0, &commands, 1e-3, 0.1).unwrap();
    let times: Vec<f64> = out.iter().map(|(t, _)| *t).collect();
    let expected_times = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5];
    assert_eq!(times.len(), expected_times.len());
    for (t, e) in times.iter().zip(expected_times) {
        assert!((t - e).abs() < 1e-12, "{times:?}");
    }
    // The same flight by hand: 300 steps of a, then 200 of b.
    let calm = Environment::calm();
    let mid = rk4_steps(&v, &s0, &RotorCommand(a), &calm, 1e-3, 300);
    let end = rk4_steps(&v, &mid, &RotorCommand(b), &calm, 1e-3, 200);
    assert_eq!(out[3].1, mid);
    assert_eq!(out[5].1, end);
    assert!(
        (end.position - s0.position).norm() > 1e-3,
        "the commands did nothing"
    );
}

#[test]
fn a_switch_between_grid_points_happens_at_its_own_time() {
    let v = Vehicle::hummingbird();
    let s0 = State::hover_at(&v, Vector3::new(0.0, 0.0, 1.0));
    let a = Vector4::new(480.0, 470.0, 480.0, 470.0);
    let b = Vector4::new(460.0, 465.0, 470.0, 475.0);
    // 0.3004 s and 0.5007 s are off the 1 ms grid; on a 0.1 ms grid they are on it.
    let commands = [(0.0, a), (0.3004, b), (0.5007, b)];
    let coarse = replay(&v, &s0, &commands, 1e-3, 0.1).unwrap();
    let fine = replay(&v, &s0, &commands, 1e-4, 0.1).unwrap();
    let (end, last) = *coarse.last().unwrap();
    assert_eq!(end, 0.5007, "the flight ends at the last row's time");
    let truth = fine.last().unwrap().1;
    let error = (last.position - truth.position).norm();
    // The switch moved to the next grid point (0.301 s), as the replay once did.
    let moved = [(0.0, a), (0.301, b), (0.5007, b)];
    let late = replay(&v, &s0, &moved, 1e-4, 0.1)
        .unwrap()
        .last()
        .unwrap()
        .1;
    let shift = (late.position - truth.position).norm();
    assert!(error < 1e-9, "split steps are off by {error} m");
    assert!(shift > 1e3 * error, "moving the switch costs {shift} m");
}

#[test]
fn initial_rotor_speeds_are_clipped_to_the_motors_range() {
    let v = Vehicle::hummingbird();
    let mut s0 = State::hover_at(&v, Vector3::zeros());
    s0.rotor_speeds = Vector4::new(1e6, 470.0, 470.0, -5.0);
    let c = [(0.0, Vector4::repeat(469.0)), (0.1, Vector4::repeat(469.0))];
    let out = replay(&v, &s0, &c, 1e-3, 0.01).unwrap();
    assert_eq!(
        out[0].1.rotor_speeds,
        Vector4::new(v.rotor_speed_max, 470.0, 470.0, v.rotor_speed_min)
    );
    assert!(out.iter().all(|(t, s)| t.is_finite() && s.is_finite()));
}

#[test]
fn a_trajectory_that_is_not_finite_is_never_written() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("nan-trajectory");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("t.csv");
    let _ = std::fs::remove_file(&path);
    let v = Vehicle::hummingbird();
    let mut bad = State::hover_at(&v, Vector3::zeros());
    bad.velocity.x = f64::NAN;
    let good = State::hover_at(&v, Vector3::zeros());
    let err = sim::write_trajectory_csv(&path, &[(0.0, good), (0.5, bad)])
        .unwrap_err()
        .to_string();
    assert!(err.contains("not finite at t = 0.5 s"), "{err}");
    assert!(!path.exists());
}

#[test]
fn replay_rejects_bad_settings() {
    let v = Vehicle::hummingbird();
    let s0 = State::hover_at(&v, Vector3::zeros());
    let c = [(0.0, Vector4::repeat(469.0)), (1.0, Vector4::repeat(469.0))];
    let e = |dt: f64, every: f64| replay(&v, &s0, &c, dt, every).unwrap_err().to_string();
    assert!(e(0.0, 0.01).starts_with("invalid time step dt: 0 s"));
    assert!(e(-1e-3, 0.01).starts_with("invalid time step dt"));
    assert!(e(1e-3, 0.0025).contains("not a whole multiple"));
    assert!(replay(&v, &s0, &c[..1], 1e-3, 0.01)
        .unwrap_err()
        .to_string()
        .contains("at least two"));
    let forever = [(0.0, Vector4::repeat(469.0)), (1e9, Vector4::repeat(469.0))];
    let err = replay(&v, &s0, &forever, 1e-3, 1.0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("between 0 s and 3600 s"), "{err}");
    let long = [(0.0, Vector4::repeat(469.0)), (2e3, Vector4::repeat(469.0))];
    let err = replay(&v, &s0, &long, 1e-3, 1e-3).unwrap_err().to_string();
    assert!(err.contains("at most 1000000 samples"), "{err}");
    let err = replay(&v, &s0, &c, 0.02, 0.02).unwrap_err().to_string();
    assert!(err.contains("motor time constant"), "{err}");
    let gale = Environment {
        wind: Vector3::new(1e308, 0.0, 0.0),
        external_force: Vector3::zeros(),
    };
    let err = replay_in(&v, &s0, &c, &gale, 1e-3, 0.01)
        .unwrap_err()
        .to_string();
    assert!(err.contains("at most 100 m/s"), "{err}");
    let bad = Vehicle {
        mass: 0.0,
        ..Vehicle::hummingbird()
    };
    assert!(replay(&bad, &s0, &c, 1e-3, 0.01)
        .unwrap_err()
        .to_string()
        .contains("mass"));
    let env = Environment {
        wind: Vector3::new(2.0, 0.0, 0.0),
        external_force: Vector3::zeros(),
    };
    let windy = replay_in(&v, &s0, &c, &env, 1e-3, 0.5).unwrap();
    assert!(
        windy.last().unwrap().1.position.x > 0.01,
        "wind had no effect"
    );
}

#[test]
fn trajectory_csv_round_trips_exactly() {
    let v = Vehicle::hummingbird();
    let s0 = State::hover_at(&v, Vector3::new(0.1, 0.2, 0.3));
    let c = [
        (0.0, Vector4::new(480.0, 470.0, 475.0, 460.0)),
        (0.05, Vector4::repeat(469.0)),
    ];
    let out = replay(&v, &s0, &c, 1e-3, 0.01).unwrap();
    let mut text = Vec::new();
    write_trajectory(&mut text, &out).unwrap();
    let text = String::from_utf8(text).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,x,y,z,vx,vy,vz,qx,qy,qz,qw,wx,wy,wz,w1,w2,w3,w4"
    );
    let last: Vec<f64> = lines
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    let (t, s) = out.last().unwrap();
    let q = s.attitude.quaternion();
    assert_eq!(last[0], *t);
    assert_eq!(&last[1..4], s.position.as_slice());
    assert_eq!(&last[7..11], &[q.i, q.j, q.k, q.w]);
    assert_eq!(&last[14..18], s.rotor_speeds.as_slice());
    assert_eq!(text.lines().count(), 1 + out.len());
}
