//! Physics checks of the dynamics and the integrator: equilibria, exact solutions, conserved
//! quantities, convergence order, motor lag, signs of the rotor moments, vehicle presets.

use nalgebra::{Matrix3, UnitQuaternion, Vector3, Vector4};
use sim::integrate::rk4_steps;
use sim::{derivative, rk4_step, DragModel, Environment, RotorCommand, State, Vehicle};

fn presets() -> [Vehicle; 3] {
    [
        Vehicle::hummingbird(),
        Vehicle::crazyflie(),
        Vehicle::paper(),
    ]
}

/// A vehicle with no air, no gravity and an asymmetric inertia, for torque-free motion.
fn free_body() -> Vehicle {
    Vehicle {
        name: "free body".into(),
        inertia: Matrix3::new(
            3.0e-3, 2.0e-4, -1.0e-4, 2.0e-4, 4.0e-3, 3.0e-4, -1.0e-4, 3.0e-4, 6.0e-3,
        ),
        drag: DragModel::None,
        gravity: 0.0,
        ..Vehicle::hummingbird()
    }
}

#[test]
fn hover_is_an_equilibrium_for_every_preset() {
    for v in presets() {
        let s = State::hover_at(&v, Vector3::new(1.0, 2.0, 3.0));
        let d = derivative(&v, &s, &RotorCommand(s.rotor_speeds), &Environment::calm());
        assert!(
            d.velocity.norm() < 1e-12,
            "{}: v_dot {:?}",
            v.name,
            d.velocity
        );
        assert!(
            d.body_rates.norm() < 1e-9,
            "{}: w_dot {:?}",
            v.name,
            d.body_rates
        );
        assert!(d.rotor_speeds.norm() < 1e-12, "{}", v.name);
        assert!(d.position.norm() == 0.0 && d.attitude.norm() == 0.0);
        let later = rk4_steps(
            &v,
            &s,
            &RotorCommand(s.rotor_speeds),
            &Environment::calm(),
            1e-3,
            2000,
        );
        assert!(
            (later.position - s.position).norm() < 1e-9,
            "{}: drifted {:?}",
            v.name,
            later.position
        );
        // 1 % more speed is not an equilibrium: the test can fail.
        let d = derivative(&v, &s, &RotorCommand(s.rotor_speeds), &Environment::calm());
        let faster = State {
            rotor_speeds: s.rotor_speeds * 1.01,
            ..s
        };
        let d2 = derivative(
            &v,
            &faster,
            &RotorCommand(faster.rotor_speeds),
            &Environment::calm(),
        );
        assert!(d2.velocity.z > 0.15 && d.velocity.z.abs() < 1e-12);
    }
}

#[test]
fn hover_speed_matches_rotorpy_numbers() {
    // /work/notes/rotorpy-model.md: 469.204 rad/s (Hummingbird), 1788.55 rad/s (Crazyflie).
    assert!((Vehicle::hummingbird().hover_rotor_speed() - 469.204).abs() < 1e-3);
    assert!((Vehicle::crazyflie().hover_rotor_speed() - 1788.55).abs() < 1e-2);
    assert!((Vehicle::hummingbird().thrust_to_weight() - 10.22).abs() < 0.01);
}

#[test]
fn free_fall_without_air_follows_g_t_squared_over_two() {
    let v = Vehicle {
        drag: DragModel::None,
        ..Vehicle::hummingbird()
    };
    let s0 = State {
        rotor_speeds: Vector4::zeros(),
        velocity: Vector3::new(0.3, -0.2, 0.0),
        ..State::hover_at(&v, Vector3::new(0.0, 0.0, 100.0))
    };
    let s = rk4_steps(
        &v,
        &s0,
        &RotorCommand::uniform(0.0),
        &Environment::calm(),
        1e-3,
        2000,
    );
    let t = 2.0;
    let expected = Vector3::new(0.3 * t, -0.2 * t, 100.0 - 0.5 * 9.81 * t * t);
    assert!(
        (s.position - expected).norm() < 1e-9,
        "{:?} vs {expected:?}",
        s.position
    );
    assert!((s.velocity.z + 9.81 * t).abs() < 1e-9);
    assert!(s.attitude.angle() < 1e-12 && s.body_rates.norm() == 0.0);

    // With rotorpy's air model, falling straight down with stopped rotors, only the quadratic
    // frame drag acts (rotor drag is proportional to rotor speed, translational lift to the
    // horizontal airspeed): z(t) = z0 - (v_t^2 / g) ln cosh(g t / v_t), v_t = sqrt(m g / c_Dz).
    let h = Vehicle::hummingbird();
    let straight_down = State {
        velocity: Vector3::zeros(),
        ..s0
    };
    let s = rk4_steps(
        &h,
        &straight_down,
        &RotorCommand::uniform(0.0),
        &Environment::calm(),
        1e-3,
        2000,
    );
    let (g, terminal) = (9.81, (0.5 * 9.81 / 0.01f64).sqrt());
    let z = 100.0 - terminal * terminal / g * (g * t / terminal).cosh().ln();
    let vz = -terminal * (g * t / terminal).tanh();
    assert!((s.position.z - z).abs() < 1e-6, "z {} vs {z}", s.position.z);
    assert!(
        (s.velocity.z - vz).abs() < 1e-6,
        "vz {} vs {vz}",
        s.velocity.z
    );
    assert!((z - 82.511).abs() < 1e-3, "{z}");
}

#[test]
fn torque_free_rotation_conserves_energy_and_angular_momentum() {
    let v = free_body();
    let mut s = State {
        rotor_speeds: Vector4::zeros(),
        body_rates: Vector3::new(3.0, -5.0, 4.0),
        attitude: UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0),
        ..State::hover_at(&v, Vector3::zeros())
    };
    let energy = |s: &State| 0.5 * s.body_rates.dot(&(v.inertia * s.body_rates));
    let momentum = |s: &State| s.attitude * (v.inertia * s.body_rates);
    let (e0, l0) = (energy(&s), momentum(&s));
    let mut max_rate_change: f64 = 0.0;
    for _ in 0..20_000 {
        s = rk4_step(
            &v,
            &s,
            &RotorCommand::uniform(0.0),
            &Environment::calm(),
            1e-3,
        );
        max_rate_change = max_rate_change.max((s.body_rates - Vector3::new(3.0, -5.0, 4.0)).norm());
    }
    // The rates really change (the body tumbles), yet energy and world-frame angular momentum
    // stay. Energy alone would survive a sign error in the gyroscopic term; the world-frame
    // momentum catches that and any body/world mix-up in the quaternion kinematics.
    assert!(max_rate_change > 1.0, "no tumbling: {max_rate_change}");
    let de = (energy(&s) - e0).abs() / e0;
    let dl = (momentum(&s) - l0).norm() / l0.norm();
    assert!(de < 1e-8, "energy drift {de:e} over 20 s");
    assert!(dl < 1e-8, "angular momentum drift {dl:e} over 20 s");
    assert!((s.attitude.quaternion().norm() - 1.0).abs() < 1e-15);
}

/// A manoeuvre exercising every term: tilted, spinning, moving, asymmetric command, crosswind.
fn manoeuvre(dt: f64) -> State {
    let v = Vehicle::hummingbird();
    let hover = v.hover_rotor_speed();
    let s0 = State {
        velocity: Vector3::new(1.0, -0.5, 0.3),
        attitude: UnitQuaternion::from_euler_angles(0.2, -0.1, 0.5),
        body_rates: Vector3::new(1.0, -2.0, 0.5),
        rotor_speeds: Vector4::new(1.1, 0.9, 1.05, 0.95) * hover,
        ..State::hover_at(&v, Vector3::zeros())
    };
    let cmd = RotorCommand(Vector4::new(1.2, 0.8, 1.0, 1.1) * hover);
    let env = Environment {
        wind: Vector3::new(4.0, 2.0, -1.0),
        external_force: Vector3::new(0.1, 0.0, 0.0),
    };
    let steps = (0.4 / dt).round() as usize;
    rk4_steps(&v, &s0, &cmd, &env, dt, steps)
}

fn distance(a: &State, b: &State) -> f64 {
    (a.position - b.position).norm()
        + (a.velocity - b.velocity).norm()
        + a.attitude.angle_to(&b.attitude)
        + (a.body_rates - b.body_rates).norm() * 1e-2
}

#[test]
fn rk4_converges_at_fourth_order() {
    let reference = manoeuvre(1.0 / 16_000.0);
    let errors: Vec<f64> = [2e-3, 1e-3, 5e-4]
        .iter()
        .map(|dt| distance(&manoeuvre(*dt), &reference))
        .collect();
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        // 2^4 = 16; a first- or second-order slip (ratio 2 or 4) or a broken stage (ratio 8)
        // would fall far outside this band.
        assert!(
            (13.0..19.5).contains(&ratio),
            "error ratio {ratio} ({errors:?})"
        );
    }
    assert!(errors[1] < 1e-6, "1 ms error {:e}", errors[1]);
}

#[test]
fn motor_lag_is_first_order_with_clamping() {
    let v = Vehicle::hummingbird();
    let tau = v.motor_time_constant;
    let s0 = State {
        rotor_speeds: Vector4::repeat(400.0),
        ..State::hover_at(&v, Vector3::new(0.0, 0.0, 10.0))
    };
    let cmd = RotorCommand(Vector4::new(600.0, 200.0, 2000.0, -50.0));
    let steps = (tau / 1e-4).round() as usize;
    let s = rk4_steps(&v, &s0, &cmd, &Environment::calm(), 1e-4, steps);
    // After one time constant: w = target + (w0 - target) e^-1, with the target clamped to
    // [0, 1500] rad/s (so 2000 -> 1500 and -50 -> 0).
    let targets = [600.0, 200.0, 1500.0, 0.0];
    for (i, target) in targets.iter().enumerate() {
        let expected = target + (400.0 - target) * (-1.0f64).exp();
        assert!(
            (s.rotor_speeds[i] - expected).abs() < 1e-6,
            "rotor {}: {} vs {expected}",
            i + 1,
            s.rotor_speeds[i]
        );
    }
}

#[test]
fn rotor_moments_have_rotorpy_signs() {
    let v = Vehicle::hummingbird();
    let hover = v.hover_rotor_speed();
    let s = State::hover_at(&v, Vector3::zeros());
    let rates_after = |speeds: [f64; 4]| {
        let s = State {
            rotor_speeds: Vector4::from(speeds) * hover,
            ..s
        };
        derivative(&v, &s, &RotorCommand(s.rotor_speeds), &Environment::calm()).body_rates
    };
    // Rotors 1 and 4 are on the +y side: more thrust there rolls positive about +x.
    assert!(rates_after([1.1, 1.0, 1.0, 1.1]).x > 1.0);
    // Rotors 1 and 2 are in front (+x): more thrust there pitches negative about +y (nose up).
    assert!(rates_after([1.1, 1.1, 1.0, 1.0]).y < -1.0);
    // Rotors 1 and 3 have direction +1: speeding them up yaws positive.
    let yaw = rates_after([1.1, 1.0, 1.1, 1.0]);
    assert!(
        yaw.z > 0.1 && yaw.x.abs() < 1e-9 && yaw.y.abs() < 1e-9,
        "{yaw:?}"
    );
}

#[test]
fn wind_acts_through_drag_and_external_force_directly() {
    let s_of = |v: &Vehicle| State::hover_at(v, Vector3::zeros());
    for v in presets() {
        let s = s_of(&v);
        let wind = Environment {
            wind: Vector3::new(5.0, 0.0, 0.0),
            external_force: Vector3::zeros(),
        };
        let d = derivative(&v, &s, &RotorCommand(s.rotor_speeds), &wind);
        assert!(
            d.velocity.x > 0.0 && d.velocity.y.abs() < 1e-12,
            "{}: {:?}",
            v.name,
            d.velocity
        );
        let push = Environment {
            wind: Vector3::zeros(),
            external_force: Vector3::new(0.0, 2.0 * v.mass, 0.0),
        };
        let d = derivative(&v, &s, &RotorCommand(s.rotor_speeds), &push);
        assert!((d.velocity - Vector3::new(0.0, 2.0, 0.0)).norm() < 1e-12);
    }
    // Without an air model wind does nothing, as rotorpy's aero=False.
    let v = Vehicle {
        drag: DragModel::None,
        ..Vehicle::hummingbird()
    };
    let s = s_of(&v);
    let env = Environment {
        wind: Vector3::new(5.0, 3.0, 1.0),
        external_force: Vector3::zeros(),
    };
    assert!(
        derivative(&v, &s, &RotorCommand(s.rotor_speeds), &env)
            .velocity
            .norm()
            < 1e-12
    );
}

#[test]
fn paper_vehicle_meets_the_honesty_constraints() {
    let v = Vehicle::paper();
    v.validate().unwrap();
    let twr = v.thrust_to_weight();
    assert!(twr <= 4.0 && twr > 3.0, "thrust-to-weight {twr}");
    let lateral = v.max_lateral_force();
    assert!(
        100.0 >= lateral / 4.0,
        "100 N is below a quarter of {lateral} N"
    );
    assert!(100.0 < lateral, "100 N cannot be met at all: {lateral} N");
    // Holding 100 N needs a real tilt (over 45 deg) but leaves authority.
    let tilt = (100.0 / v.weight()).atan().to_degrees();
    assert!(tilt > 45.0 && tilt < 60.0, "tilt {tilt}");
}

#[test]
fn wind_speed_for_force_inverts_each_drag_model() {
    let paper = Vehicle::paper();
    // Linear drag: F = K_v V exactly.
    for newtons in [10.0, 50.0, 100.0] {
        let speed = paper.wind_speed_for_force(newtons);
        assert!(
            (speed - newtons / 3.6).abs() < 1e-9,
            "{newtons} N -> {speed} m/s"
        );
    }
    // rotorpy drag: plugging the speed back in gives the force.
    let h = Vehicle::hummingbird();
    let speed = h.wind_speed_for_force(1.0);
    let s = State::hover_at(&h, Vector3::zeros());
    let env = Environment {
        wind: Vector3::new(speed, 0.0, 0.0),
        external_force: Vector3::zeros(),
    };
    let d = derivative(&h, &s, &RotorCommand(s.rotor_speeds), &env);
    assert!(
        (d.velocity.x * h.mass - 1.0).abs() < 1e-9,
        "{speed} m/s gives {} N",
        d.velocity.x * h.mass
    );
    let none = Vehicle {
        drag: DragModel::None,
        ..Vehicle::hummingbird()
    };
    assert!(none.wind_speed_for_force(1.0).is_infinite());
    assert!(paper.wind_speed_for_force(f64::NAN).is_nan());
    assert_eq!(paper.wind_speed_for_force(0.0), 0.0);
}

/// rotorpy's `compute_body_wrench` written out directly per rotor with cross products, as an
/// independent reference for the optimised code path.
fn reference_wrench(
    v: &Vehicle,
    rates: &Vector3<f64>,
    rotors: &Vector4<f64>,
    airspeed: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let DragModel::Rotorpy {
        parasitic,
        k_d,
        k_z,
        k_h,
        k_flap,
    } = v.drag
    else {
        panic!("reference covers the rotorpy model only")
    };
    let (mut force, mut moment) = (Vector3::zeros(), Vector3::zeros());
    for i in 0..4 {
        let r = v.rotor_positions[i];
        let w = rotors[i];
        let u = airspeed + rates.cross(&r);
        let thrust = Vector3::new(0.0, 0.0, v.k_eta * w * w + k_h * (u.x * u.x + u.y * u.y));
        let h = -w * Vector3::new(k_d * u.x, k_d * u.y, k_z * u.z);
        let flap = -k_flap * w * u.cross(&Vector3::z());
        let yaw = Vector3::new(0.0, 0.0, v.rotor_directions[i] * v.k_m * w * w);
        force += thrust + h;
        moment += r.cross(&(thrust + h)) + yaw + flap;
    }
    force -= airspeed.norm() * parasitic.component_mul(airspeed);
    (force, moment)
}

#[test]
fn body_wrench_matches_rotorpy_formula_on_general_and_planar_vehicles() {
    let planar = Vehicle::hummingbird();
    let mut general = Vehicle::hummingbird();
    for (i, r) in general.rotor_positions.iter_mut().enumerate() {
        r.z = 0.02 * (i as f64 - 1.5);
    }
    general.drag = DragModel::Rotorpy {
        parasitic: Vector3::new(0.01, 0.02, 0.03),
        k_d: 1.2e-4,
        k_z: 2.3e-4,
        k_h: 3.4e-3,
        k_flap: 2.0e-5,
    };
    let rates = Vector3::new(1.5, -2.0, 0.7);
    let rotors = Vector4::new(450.0, 480.0, 500.0, 430.0);
    let airspeed = Vector3::new(-3.0, 1.5, 0.8);
    for v in [&planar, &general] {
        let (f, m) = sim::body_wrench(v, &rates, &rotors, &airspeed);
        let (rf, rm) = reference_wrench(v, &rates, &rotors, &airspeed);
        assert!(
            (f - rf).norm() < 1e-12 * rf.norm(),
            "{}: {f:?} vs {rf:?}",
            v.name
        );
        assert!(
            (m - rm).norm() < 1e-12 * rm.norm(),
            "{}: {m:?} vs {rm:?}",
            v.name
        );
    }
    // The general terms matter: the two vehicles really differ.
    let (_, m_planar) = sim::body_wrench(&planar, &rates, &rotors, &airspeed);
    let (_, m_general) = sim::body_wrench(&general, &rates, &rotors, &airspeed);
    assert!((m_planar - m_general).norm() > 1e-4);
}

#[test]
fn dynamics_are_invariant_under_a_rotation_of_the_world_about_z() {
    // Gravity is along z, so turning the whole scene (state, wind, force) about world z must
    // turn the derivative the same way; a frame mix-up in airspeed or drag would break this.
    let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 1.1);
    for v in presets() {
        let hover = v.hover_rotor_speed();
        let s = State {
            position: Vector3::new(1.0, 2.0, 3.0),
            velocity: Vector3::new(2.0, -1.0, 0.5),
            attitude: UnitQuaternion::from_euler_angles(0.3, -0.2, 0.4),
            body_rates: Vector3::new(0.5, 1.0, -0.3),
            rotor_speeds: Vector4::new(1.1, 0.9, 1.0, 1.05) * hover,
        };
        let env = Environment {
            wind: Vector3::new(-3.0, 4.0, 1.0),
            external_force: Vector3::new(0.2, 0.1, -0.1),
        };
        let turned = State {
            position: turn * s.position,
            velocity: turn * s.velocity,
            attitude: turn * s.attitude,
            ..s
        };
        let turned_env = Environment {
            wind: turn * env.wind,
            external_force: turn * env.external_force,
        };
        let cmd = RotorCommand(Vector4::repeat(hover));
        let d = derivative(&v, &s, &cmd, &env);
        let dt = derivative(&v, &turned, &cmd, &turned_env);
        let scale = d.velocity.norm().max(1.0);
        assert!(
            (turn * d.velocity - dt.velocity).norm() < 1e-12 * scale,
            "{}",
            v.name
        );
        assert!((d.body_rates - dt.body_rates).norm() < 1e-9 * d.body_rates.norm().max(1.0));
        assert!(
            d.velocity.xy().norm() > 0.1,
            "{}: the test scene has no horizontal force",
            v.name
        );
    }
}

#[test]
fn a_nan_command_shows_up_as_a_non_finite_state() {
    // The mission loop reports divergence by checking State::is_finite; a NaN from a broken
    // controller must not be silently clamped into a valid speed.
    let v = Vehicle::hummingbird();
    let s = State::hover_at(&v, Vector3::new(0.0, 0.0, 1.0));
    let cmd = RotorCommand(Vector4::new(f64::NAN, 469.0, 469.0, 469.0));
    assert!(cmd.clamped(&v)[0].is_nan());
    assert!(!rk4_step(&v, &s, &cmd, &Environment::calm(), 1e-3).is_finite());
    assert!(rk4_step(
        &v,
        &s,
        &RotorCommand::uniform(469.0),
        &Environment::calm(),
        1e-3
    )
    .is_finite());
}

#[test]
fn avx2_dispatch_is_bit_identical_to_the_baseline_build() {
    for v in presets() {
        let hover = v.hover_rotor_speed();
        let mut fast = State {
            velocity: Vector3::new(1.0, -0.5, 0.3),
            attitude: UnitQuaternion::from_euler_angles(0.2, -0.1, 0.5),
            body_rates: Vector3::new(1.0, -2.0, 0.5),
            ..State::hover_at(&v, Vector3::zeros())
        };
        let mut slow = fast;
        let cmd = RotorCommand(Vector4::new(1.2, 0.8, 1.0, 1.1) * hover);
        let env = Environment {
            wind: Vector3::new(4.0, 2.0, -1.0),
            external_force: Vector3::new(0.1, 0.0, 0.0),
        };
        for _ in 0..3000 {
            fast = rk4_step(&v, &fast, &cmd, &env, 1e-3);
            slow = sim::integrate::rk4_step_baseline(&v, &slow, &cmd, &env, 1e-3);
        }
        assert_eq!(fast, slow, "{}", v.name);
    }
}

/// The linear drag is applied in the world frame without a rotation matrix (thrust along body
/// z, drag `-R K_v R^T u`); it must agree with rotating the airspeed in, applying the body-frame
/// wrench and rotating the force out, for the symmetric preset and for different K_v per axis.
#[test]
fn linear_drag_in_the_world_frame_matches_the_body_frame_wrench() {
    let asymmetric = Vehicle {
        drag: DragModel::Linear {
            translational: Vector3::new(3.6, 1.5, 7.0),
            rotational: Vector3::new(0.52, 0.4, 0.5),
        },
        ..Vehicle::paper()
    };
    for v in [Vehicle::paper(), asymmetric] {
        for k in 0..20 {
            let f = k as f64;
            let state = State {
                position: Vector3::new(1.0, 2.0, 3.0),
                velocity: Vector3::new(4.0 - 0.3 * f, -2.0 + 0.2 * f, 1.5 - 0.1 * f),
                attitude: UnitQuaternion::from_euler_angles(0.3 - 0.05 * f, -0.7 + 0.06 * f, f),
                body_rates: Vector3::new(0.4, -1.3 + 0.1 * f, 0.2),
                rotor_speeds: Vector4::new(250.0, 262.0, 240.0 + f, 255.0),
            };
            let env = Environment {
                wind: Vector3::new(3.0, -1.0 + 0.1 * f, 0.5),
                external_force: Vector3::new(10.0, -f, 2.0),
            };
            let d = derivative(&v, &state, &RotorCommand(state.rotor_speeds), &env);
            let r = state.attitude.to_rotation_matrix();
            let airspeed = r.transpose() * (state.velocity - env.wind);
            let (force, moment) =
                sim::body_wrench(&v, &state.body_rates, &state.rotor_speeds, &airspeed);
            let expected = (r * force + env.external_force) / v.mass - Vector3::z() * v.gravity;
            assert!(
                (d.velocity - expected).norm() < 1e-12 * expected.norm().max(1.0),
                "{} case {k}: {:?} against {:?}",
                v.name,
                d.velocity,
                expected
            );
            let w = state.body_rates;
            let expected_rates =
                v.inertia.try_inverse().unwrap() * (moment - w.cross(&(v.inertia * w)));
            assert!(
                (d.body_rates - expected_rates).norm() < 1e-12 * expected_rates.norm().max(1.0),
                "{} case {k}",
                v.name
            );
        }
    }
}
