//! Generated inputs through every reader and every check of the simulator: nothing panics,
//! everything accepted flies (or replays) to finite numbers, and everything refused says why
//! on one line. The case counts are kept small for CI; `scripts/fuzz-quadsim` drives the
//! binary itself with many more.

use std::path::Path;

use nalgebra::Vector3;
use proptest::prelude::*;

use sim::control::ControllerKind;
use sim::environment::ConstantWind;
use sim::experiment::AnyController;
use sim::mission::{fly, MissionConfig};
use sim::path::StraightLine;
use sim::replay::{parse_command_csv, parse_state_csv, replay_in, TRAJECTORY_HEADER};
use sim::sensor::Perfect;
use sim::view::parse_track;
use sim::{limits, Environment, State, Vehicle};

/// Numbers as a user or a fuzzer writes them: ordinary, huge, tiny, signed, not finite.
fn number() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -10.0..10.0_f64,
        2 => 0.0..2000.0_f64,
        1 => any::<f64>(),
        1 => prop::sample::select(vec![
            0.0, -0.0, 1e308, -1e308, 1e-300, 5e-324, f64::NAN, f64::INFINITY,
            f64::NEG_INFINITY, f64::MAX, 1e16, 0.0011, 0.02, 3_600.0,
        ]),
    ]
}

/// A number written as text, sometimes not a number at all.
fn field() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => number().prop_map(|x| x.to_string()),
        1 => number().prop_map(|x| format!("{x:e}")),
        1 => prop::sample::select(vec!["", "x", "1e999", "nan", "-", "\"47\n0\"", " 1 ", "1,5"])
            .prop_map(str::to_string),
    ]
}

/// Mostly one of `usual`, sometimes any [`number`].
fn near(usual: Vec<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![3 => prop::sample::select(usual), 1 => number()]
}

/// Nearly always one of `usual`: for a value of which a file has many.
fn mostly(usual: Vec<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![29 => prop::sample::select(usual), 1 => number()]
}

/// Rows of command CSV: usually well formed (times rising by a fraction of a second, speeds
/// around hover, some off the 1 ms grid), sometimes any fields at all.
fn command_rows() -> impl Strategy<Value = Vec<Vec<String>>> {
    let speed = || mostly(vec![470.0, 300.0, 1e6, -5.0, 1500.0, 0.0]);
    let row = (
        mostly(vec![0.001, 0.1, 0.0004, 0.25, 0.5007]),
        [speed(), speed(), speed(), speed()],
    );
    prop_oneof![
        3 => prop::collection::vec(row, 1..8).prop_map(|rows| {
            let mut t = 0.0;
            rows.into_iter()
                .map(|(dt, w)| {
                    let line = std::iter::once(t).chain(w).map(|x| x.to_string()).collect();
                    t += dt;
                    line
                })
                .collect()
        }),
        1 => prop::collection::vec(prop::collection::vec(field(), 5), 0..5),
    ]
}

/// Rows of trajectory CSV: usually one plausible state, sometimes any fields at all.
fn state_rows() -> impl Strategy<Value = Vec<Vec<String>>> {
    let plausible = prop::collection::vec(mostly(vec![0.0, 1.0, 0.5, 470.0, -3.0]), 18)
        .prop_map(|row| vec![row.iter().map(f64::to_string).collect()]);
    prop_oneof![
        3 => plausible,
        1 => prop::collection::vec(prop::collection::vec(field(), 18), 0..4),
    ]
}

/// CSV text: a header (usually the right one), the rows, and a random edit.
fn csv_text(
    header: &'static [&'static str],
    rows: impl Strategy<Value = Vec<Vec<String>>>,
) -> impl Strategy<Value = String> {
    let edit = (
        any::<prop::sample::Index>(),
        "[\\x00-\\x7f]{0,3}",
        0..4usize,
    );
    (rows, edit, 0..6usize).prop_map(move |(rows, (at, insert, kind), header_kind)| {
        let mut text = match header_kind {
            0 => String::new(),
            1 => "t,a,b\n".to_string(),
            _ => format!("{}\n", header.join(",")),
        };
        for row in rows {
            text.push_str(&row.join(","));
            text.push('\n');
        }
        // One case in four leaves the text as generated.
        if kind > 0 && !text.is_empty() {
            let mut i = at.index(text.len());
            while !text.is_char_boundary(i) {
                i -= 1;
            }
            if kind == 1 && i < text.len() {
                text.remove(i);
            }
            text.insert_str(i.min(text.len()), &insert);
        }
        text
    })
}

const COMMAND_HEADER: &[&str] = &["t", "w1", "w2", "w3", "w4"];

fn one_line(message: &str) {
    assert!(
        !message.contains('\n'),
        "a message of several lines: {message}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn command_files_are_read_or_refused_and_what_is_read_replays_finitely(
        text in csv_text(COMMAND_HEADER, command_rows()),
        dt in prop::sample::select(vec![1e-3, 5e-4, 2e-3, 0.0011, 0.02, 1e-7]),
        every in prop::sample::select(vec![0.01, 1e-3, 0.0015, 1.0]),
    ) {
        match parse_command_csv(text.as_bytes(), Path::new("c.csv")) {
            Err(e) => one_line(&e.to_string()),
            Ok(rows) => {
                prop_assert!(rows.len() >= 2);
                prop_assert!(rows.windows(2).all(|w| w[0].0 < w[1].0));
                let span = rows[rows.len() - 1].0 - rows[0].0;
                // Replays of more than a few seconds are for the script, not for CI.
                if span <= 3.0 {
                    let v = Vehicle::hummingbird();
                    let mut s0 = State::hover_at(&v, Vector3::zeros());
                    s0.rotor_speeds = rows[0].1;
                    match replay_in(&v, &s0, &rows, &Environment::calm(), dt, every) {
                        Err(e) => one_line(&e.to_string()),
                        Ok(out) => prop_assert!(
                            out.iter().all(|(t, s)| t.is_finite() && s.is_finite()),
                            "a non-finite replay of {text:?}"
                        ),
                    }
                }
            }
        }
    }

    #[test]
    fn command_bytes_never_panic_the_reader(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        if let Err(e) = parse_command_csv(&bytes[..], Path::new("c.csv")) {
            one_line(&e.to_string());
        }
    }

    #[test]
    fn initial_states_are_read_bounded_and_normalised(
        text in csv_text(&TRAJECTORY_HEADER, state_rows()),
    ) {
        match parse_state_csv(text.as_bytes(), Path::new("s.csv")) {
            Err(e) => one_line(&e.to_string()),
            Ok((t, s)) => {
                prop_assert!(t.is_finite() && s.is_finite());
                prop_assert!((s.attitude.quaternion().norm() - 1.0).abs() < 1e-12);
                prop_assert!(s.position.iter().all(|x| x.abs() <= limits::MAX_DISTANCE));
            }
        }
    }

    #[test]
    fn flight_csvs_for_the_viewer_are_read_or_refused(
        text in csv_text(&TRAJECTORY_HEADER, state_rows()),
    ) {
        match parse_track(&text, "f.csv", "f", &Vehicle::hummingbird()) {
            Err(e) => one_line(&e.to_string()),
            Ok(track) => prop_assert!(!track.is_empty()),
        }
    }

    #[test]
    fn mission_settings_are_refused_or_fly_finitely(
        dt in near(vec![1e-3, 5e-4, 0.0011, 0.005, 0.02, 1e-300, -1e-3]),
        control_rate in near(vec![500.0, 250.0, 1000.0, 333.0, 1e-9]),
        hold in near(vec![0.0, 0.5, 2.0, 1e308]),
        from in prop::array::uniform3(near(vec![0.0, 1.0, 5.0, 1e308])),
        to in prop::array::uniform3(near(vec![0.0, 2.0, 5.0, -1e4])),
        max_speed in near(vec![2.0, 0.5, 1e-300]),
        wind in near(vec![0.0, 5.0, 1e308]),
    ) {
        let v = Vehicle::hummingbird();
        let config = MissionConfig {
            dt,
            control_rate,
            hold_time: hold,
            ..MissionConfig::default()
        };
        // The command line's order: the plan's own numbers first, then the flight's.
        let plan_ok = limits::positive("max_speed", max_speed, limits::MAX_PLAN_RATE, "m/s")
            .and(limits::position("start", from))
            .and(limits::position("goal", to))
            .and(limits::within("wind", wind, 0.0, limits::MAX_WIND_SPEED, "m/s"));
        if let Err(e) = plan_ok {
            one_line(&e.to_string());
            return Ok(());
        }
        let plan = StraightLine::minimum_jerk(from.into(), to.into(), max_speed, 2.0);
        match config.validate_flight(&v, &plan) {
            Err(e) => one_line(&e.to_string()),
            Ok(_) => {
                let steps = (plan.duration + config.hold_time) / config.dt;
                prop_assert!(steps <= limits::MAX_STEPS);
                // Long flights are accepted but not flown here: CI has a budget.
                if steps <= 20_000.0 {
                    let mut controller = AnyController::new(ControllerKind::Pid, &v).unwrap();
                    let mut air = ConstantWind { wind: Vector3::new(wind, 0.0, 0.0) };
                    let flight = fly(&v, &plan, &mut controller, &mut air, &mut Perfect, &config)
                        .unwrap();
                    let m = flight.metrics;
                    prop_assert!(m.paper_error.is_finite() && m.final_error.is_finite());
                    prop_assert!(m.rms_cross_track.is_finite() && m.flight_time.is_finite());
                }
            }
        }
    }
}

/// The generators above would prove little if every input were refused (or none were): each
/// reader accepts a good share of them and refuses a good share.
#[test]
fn the_generated_inputs_reach_both_acceptance_and_refusal() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let mut share = |accepted: &dyn Fn(&mut TestRunner) -> bool| {
        let n = 400;
        let ok = (0..n).filter(|_| accepted(&mut runner)).count();
        ok as f64 / n as f64
    };
    let commands = csv_text(COMMAND_HEADER, command_rows());
    let read_commands = share(&|r| {
        let text = commands.new_tree(r).unwrap().current();
        parse_command_csv(text.as_bytes(), Path::new("c.csv")).is_ok()
    });
    let states = csv_text(&TRAJECTORY_HEADER, state_rows());
    let read_states = share(&|r| {
        let text = states.new_tree(r).unwrap().current();
        parse_state_csv(text.as_bytes(), Path::new("s.csv")).is_ok()
    });
    let steps = near(vec![1e-3, 5e-4, 0.0011, 0.005, 0.02, 1e-300, -1e-3]);
    let valid_steps = share(&|r| {
        let dt = steps.new_tree(r).unwrap().current();
        let config = MissionConfig {
            dt,
            ..MissionConfig::default()
        };
        config.validate().is_ok()
    });
    for (what, s) in [
        ("command files", read_commands),
        ("initial states", read_states),
        ("physics steps", valid_steps),
    ] {
        assert!((0.15..0.85).contains(&s), "{what}: {s} accepted");
    }
}
