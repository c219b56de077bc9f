//! Disturbances and sensors: statistics of Dryden turbulence and sensor noise checked against
//! their specifications (seeded, so these tests are deterministic), the paper force's profile,
//! and reproducibility from a seed.

use nalgebra::{UnitQuaternion, Vector3};
use sim::environment::{ConstantWind, Dryden, DrydenScales, NoWind, PaperForce, PaperForceProfile};
use sim::sensor::{MotionCapture, PaperNoise, Perfect};
use sim::{Disturbance, Sensor, State, Vehicle};

fn hover() -> State {
    State::hover_at(&Vehicle::hummingbird(), Vector3::new(0.0, 0.0, 5.0))
}

/// Sample standard deviation and the lag at which the autocorrelation falls to 1/e.
fn sigma_and_correlation_time(x: &[f64], dt: f64) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
    let autocorrelation = |lag: usize| {
        let m = x.len() - lag;
        (0..m)
            .map(|i| (x[i] - mean) * (x[i + lag] - mean))
            .sum::<f64>()
            / m as f64
            / var
    };
    let mut lag = 1;
    while autocorrelation(lag) > (-1.0f64).exp() {
        lag += 1;
    }
    // Interpolate between lag - 1 and lag for a sub-step estimate.
    let (r0, r1) = (autocorrelation(lag - 1), autocorrelation(lag));
    let crossing = (lag - 1) as f64 + (r0 - (-1.0f64).exp()) / (r0 - r1);
    (var.sqrt(), crossing * dt)
}

#[test]
fn dryden_scales_follow_mil_f_8785c() {
    // h = 100 ft: base = 0.177 + 0.0823 = 0.2593.
    let s = DrydenScales::low_altitude(100.0 * 0.3048, 10.0);
    let base: f64 = 0.2593;
    assert!((s.sigma.z - 1.0).abs() < 1e-12);
    assert!((s.sigma.x - 1.0 / base.powf(0.4)).abs() < 1e-12);
    assert!((s.length.z - 30.48).abs() < 1e-9);
    assert!((s.length.x - 100.0 / base.powf(1.2) * 0.3048).abs() < 1e-9);
    // Below 10 ft the 10 ft values are used.
    assert_eq!(
        DrydenScales::low_altitude(0.5, 10.0),
        DrydenScales::low_altitude(3.048, 10.0)
    );
}

#[test]
fn dryden_sigma_and_correlation_time_match_statistically() {
    // Mean wind 8 m/s along +y at 15 m; the vehicle hovers, so V = 8 m/s.
    let mean = Vector3::new(0.0, 8.0, 0.0);
    let mut d = Dryden::new(mean, 15.0, 7).unwrap();
    let scales = d.scales();
    let tau = scales.correlation_times(8.0);
    // The update is exact for any step, so a coarse one covers more air: 80,000 s.
    let dt = 0.2;
    let n = 400_000;
    let state = State {
        velocity: Vector3::zeros(),
        ..hover()
    };
    let mut series = [
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    ];
    for k in 0..n {
        let wind = d.environment(k as f64 * dt, &state).wind - mean;
        // u is along the mean wind (+y), v across it (-x, from z x u), w vertical.
        series[0].push(wind.y);
        series[1].push(-wind.x);
        series[2].push(wind.z);
    }
    for axis in 0..3 {
        let (sigma, t_corr) = sigma_and_correlation_time(&series[axis], dt);
        // Independent samples ~ T / (2 tau) >= 80,000 / 23 for the slowest axes (L_u / V =
        // 11.7 s), so sigma's relative standard error is <= 1/sqrt(2 * 3400) = 1.2 % and the
        // 1/e lag's about 2.5 %; 8 % and 12 % leave room for several of them.
        let rel_sigma = (sigma / scales.sigma[axis] - 1.0).abs();
        let rel_tau = (t_corr / tau[axis] - 1.0).abs();
        assert!(
            rel_sigma < 0.08,
            "axis {axis}: sigma {sigma} vs {}",
            scales.sigma[axis]
        );
        assert!(
            rel_tau < 0.12,
            "axis {axis}: correlation time {t_corr} vs {}",
            tau[axis]
        );
    }
}

#[test]
fn dryden_correlation_time_follows_the_airspeed_through_the_gusts() {
    // Flying at 6 m/s into a 6 m/s mean wind doubles V to 12 m/s and halves L / V.
    let mean = Vector3::new(6.0, 0.0, 0.0);
    let mut d = Dryden::new(mean, 5.0, 9).unwrap();
    let into_wind = State {
        velocity: Vector3::new(-6.0, 0.0, 0.0),
        ..hover()
    };
    let dt = 0.02;
    let u: Vec<f64> = (0..200_000)
        .map(|k| d.environment(k as f64 * dt, &into_wind).wind.x - mean.x)
        .collect();
    let (_, t_corr) = sigma_and_correlation_time(&u, dt);
    let expected = d.scales().correlation_times(12.0).x;
    // L_u = 36.5 m at 5 m, so L / V = 3.0 s; 4000 s over 2 x 3.0 s gives ~650 independent
    // samples, about 5 % standard error on the 1/e lag.
    assert!(
        (t_corr / expected - 1.0).abs() < 0.15,
        "{t_corr} vs {expected}"
    );
    assert!(
        (t_corr / (2.0 * expected) - 1.0).abs() > 0.3,
        "V was not doubled"
    );
}

#[test]
fn dryden_is_reproducible_from_its_seed() {
    let run = |seed| {
        let mut d = Dryden::new(Vector3::new(5.0, 0.0, 0.0), 10.0, seed).unwrap();
        (0..1000)
            .map(|k| d.environment(k as f64 * 1e-3, &hover()).wind)
            .collect::<Vec<_>>()
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3), run(4));
    assert!(Dryden::new(Vector3::zeros(), f64::NAN, 1).is_err());
}

#[test]
fn constant_and_no_wind_are_constant() {
    let mut calm = NoWind;
    let mut steady = ConstantWind {
        wind: Vector3::new(1.0, 2.0, 0.0),
    };
    for k in 0..10 {
        let t = k as f64;
        assert_eq!(calm.environment(t, &hover()).wind, Vector3::zeros());
        assert_eq!(
            steady.environment(t, &hover()).wind,
            Vector3::new(1.0, 2.0, 0.0)
        );
    }
}

#[test]
fn paper_force_has_the_tables_magnitude_horizontal_and_smooth_onset() {
    let mut f = PaperForce::new(50.0, PaperForceProfile::default(), 11).unwrap();
    let dt = 1e-3;
    let mut magnitudes = Vec::new();
    let mut headings = Vec::new();
    for k in 0..600_000 {
        let t = k as f64 * dt;
        let force = f.environment(t, &hover()).external_force;
        assert_eq!(force.z, 0.0);
        if k == 0 {
            assert_eq!(force.norm(), 0.0, "onset must start from zero");
        }
        if k == 500 {
            // Half-way through the 1 s raised-cosine onset: half the (gusty) magnitude.
            assert!((force.norm() / 25.0 - 1.0).abs() < 0.5, "{}", force.norm());
        }
        if t >= 1.0 {
            magnitudes.push(force.norm());
            headings.push(force.y.atan2(force.x));
        }
    }
    let n = magnitudes.len() as f64;
    let mean = magnitudes.iter().sum::<f64>() / n;
    let sd = (magnitudes.iter().map(|m| (m - mean).powi(2)).sum::<f64>() / n).sqrt();
    // 600 s / (2 x 2 s) = 150 independent gusts: the mean's standard error is 0.1 x 50 /
    // sqrt(150) = 0.4 N; 1.5 N is almost four of them. The gust RMS is 10 % = 5 N.
    assert!((mean - 50.0).abs() < 1.5, "mean magnitude {mean}");
    assert!((sd / 5.0 - 1.0).abs() < 0.25, "gust RMS {sd}");
    let base = f.base_heading();
    let wander = headings
        .iter()
        .map(|h| {
            (h - base + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI
        })
        .fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(
        wander > 5f64.to_radians() && wander < 60f64.to_radians(),
        "heading wander {wander}"
    );
}

#[test]
fn paper_force_gusts_have_their_rms_and_correlation_time() {
    // 10,000 s in 50 ms steps (the update is exact for any step): 2,500 independent gusts of
    // tau = 2 s, so the RMS's standard error is 1.4 % and the 1/e lag's about 3 %. The heading
    // wander (10 deg, 5 s) is read off the force's direction.
    let mut f = PaperForce::new(40.0, PaperForceProfile::default(), 21).unwrap();
    let dt = 0.05;
    let (mut gust, mut wander) = (Vec::new(), Vec::new());
    for k in 0..200_000 {
        let t = k as f64 * dt;
        let force = f.environment(t, &hover()).external_force;
        if t >= 1.0 {
            gust.push(force.norm() / 40.0 - 1.0);
            wander.push(f.heading() - f.base_heading());
        }
    }
    let (sigma, tau) = sigma_and_correlation_time(&gust, dt);
    assert!((sigma / 0.1 - 1.0).abs() < 0.06, "gust RMS {sigma}");
    assert!(
        (tau / 2.0 - 1.0).abs() < 0.12,
        "gust correlation time {tau}"
    );
    let (sigma, tau) = sigma_and_correlation_time(&wander, dt);
    assert!(
        (sigma / 10f64.to_radians() - 1.0).abs() < 0.1,
        "heading RMS {sigma}"
    );
    assert!(
        (tau / 5.0 - 1.0).abs() < 0.15,
        "heading correlation time {tau}"
    );
}

#[test]
fn the_turned_force_direction_stays_on_the_heading() {
    // The direction is turned step by step, not recomputed: over 600 s of 1 ms steps it must
    // still point along psi0 + wander and keep the force's magnitude.
    let mut worst = 0.0f64;
    let mut magnitude = 0.0f64;
    for seed in 1..=4 {
        // No gusts and no onset, so that the magnitude must stay 30 N.
        let profile = PaperForceProfile {
            gust_fraction: 0.0,
            onset: 0.0,
            ..PaperForceProfile::default()
        };
        let mut f = PaperForce::new(30.0, profile, seed).unwrap();
        for k in 0..600_000 {
            let force = f.environment(k as f64 * 1e-3, &hover()).external_force;
            if k % 1000 == 999 {
                let (sin, cos) = f.heading().sin_cos();
                let along = force.x * cos + force.y * sin;
                let across = force.y * cos - force.x * sin;
                worst = worst.max((across / along).abs());
                magnitude = magnitude.max((force.norm() / 30.0 - 1.0).abs());
            }
        }
    }
    // Measured: 1.4e-12 rad and 2.2e-16 at worst over these four seeds (a rounding of each
    // rotated component per step, 600,000 steps).
    assert!(worst < 3e-12, "the direction drifted by {worst} rad");
    assert!(magnitude < 1e-14, "the magnitude drifted by {magnitude}");
}

#[test]
fn steady_paper_force_is_constant_and_seeds_pick_directions() {
    let heading = |seed| {
        PaperForce::new(10.0, PaperForceProfile::steady(), seed)
            .unwrap()
            .base_heading()
    };
    let mut f = PaperForce::new(10.0, PaperForceProfile::steady(), 1).unwrap();
    let a = f.environment(0.0, &hover()).external_force;
    let b = f.environment(5.0, &hover()).external_force;
    assert!((a.norm() - 10.0).abs() < 1e-12 && a == b);
    assert_ne!(heading(1), heading(2));
    assert!(PaperForce::new(-1.0, PaperForceProfile::default(), 1).is_err());
}

#[test]
fn paper_noise_sigma_is_the_percentage_of_full_scale() {
    let truth = State {
        attitude: UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
        ..hover()
    };
    let mut sensor = PaperNoise::new(5.0, 42).unwrap();
    let n = 20_000;
    let (mut p2, mut v2, mut a2) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let m = sensor.measure(k as f64, &truth);
        p2 += (m.position - truth.position).norm_squared();
        v2 += (m.velocity - truth.velocity).norm_squared();
        a2 += (truth.attitude.inverse() * m.attitude)
            .scaled_axis()
            .norm_squared();
    }
    // Per-axis RMS (3 axes): expect 5 % of 1 m, 1 m/s, 1 rad; 60,000 samples give 0.3 % error.
    for (sum, what) in [(p2, "position"), (v2, "velocity"), (a2, "attitude")] {
        let rms = (sum / (3.0 * n as f64)).sqrt();
        assert!((rms / 0.05 - 1.0).abs() < 0.02, "{what} RMS {rms}");
    }
    assert!(PaperNoise::new(-1.0, 1).is_err());
    assert!(PaperNoise::new(f64::NAN, 1).is_err());
}

#[test]
fn motion_capture_noise_has_its_stated_sigmas() {
    let truth = hover();
    let mut sensor = MotionCapture::lab(8);
    let sigmas = MotionCapture::LAB;
    let n = 20_000;
    let (mut p2, mut v2, mut a2, mut w2) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..n {
        let m = sensor.measure(k as f64 * 1e-3, &truth);
        p2 += (m.position - truth.position).norm_squared();
        v2 += (m.velocity - truth.velocity).norm_squared();
        a2 += m.attitude.angle_to(&truth.attitude).powi(2);
        w2 += (m.body_rates - truth.body_rates).norm_squared();
    }
    let rms = |sum: f64| (sum / (3.0 * n as f64)).sqrt();
    // 60,000 samples per channel: the RMS is known to 0.3 %; 2 % leaves room.
    for (got, want, what) in [
        (rms(p2), sigmas.position, "position"),
        (rms(v2), sigmas.velocity, "velocity"),
        (rms(a2), sigmas.attitude, "attitude"),
        (rms(w2), sigmas.body_rates, "body rates"),
    ] {
        assert!((got / want - 1.0).abs() < 0.02, "{what}: {got} vs {want}");
    }
}

#[test]
fn sensors_are_seeded_and_perfect_is_exact() {
    let truth = hover();
    assert_eq!(Perfect.measure(1.0, &truth).position, truth.position);
    let take = |seed| {
        let mut s = MotionCapture::lab(seed);
        (0..100)
            .map(|k| s.measure(k as f64, &truth).position)
            .collect::<Vec<_>>()
    };
    assert_eq!(take(5), take(5));
    assert_ne!(take(5), take(6));
    let error = (take(5)[0] - truth.position).norm();
    assert!(
        error > 0.0 && error < 0.01,
        "mocap position error {error} m"
    );
}
