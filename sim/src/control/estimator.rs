//! The controllers' own state estimate from noisy measurements: what a flight computer does
//! before its control laws.
//!
//! - Velocity and disturbance: per world axis an extended state observer (ESO) on
//!   `dv/dt = a_cmd + d`, `dd/dt = 0`, corrected by the measured velocity with gains
//!   `2 w_o` and `w_o^2` (both observer poles at `-w_o`). The bandwidth `w_o` adapts to the
//!   sensor: the velocity noise is estimated from second differences of successive
//!   measurements (for white noise `E[(m_k - 2 m_{k-1} + m_{k-2})^2] = 6 sigma^2`, while the
//!   true velocity's second difference over 2 ms is negligible), and
//!   `w_o = clamp(w_max (sigma_ref / sigma)^exponent, w_min, w_max)`: a fast observer on clean
//!   measurements, a smoother one on noisy ones, as a Kalman filter would choose. `a_cmd` is the acceleration the last
//!   thrust command asked for; `d` collects everything else (wind force, drag, thrust error), and
//!   the cascade cancels it: this is the feed-forward half of the disturbance rejection.
//! - Position: predicted with the estimated velocity, blended towards the measurement with time
//!   constant `position_tau`.
//! - Attitude: a complementary filter, integrating the measured body rates and blended towards
//!   the measured attitude with time constant `attitude_tau` (normalised linear interpolation).
//!
//! All blends use `1 - exp(-h / tau)` for a step `h`, so a constant `tau = 0` passes the
//! measurement straight through.

use nalgebra::{Quaternion, Scalar, UnitQuaternion, Vector3};

use crate::lanes::{normalized, quat_mul, Real};
use crate::Measurement;

/// Gains of the estimator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorSettings {
    /// Largest bandwidth of the velocity/disturbance observer, rad/s. Default 80.
    pub observer_bandwidth: f64,
    /// Smallest bandwidth of the observer, rad/s. Default 6.
    pub min_observer_bandwidth: f64,
    /// Velocity noise (standard deviation, m/s) up to which the largest bandwidth is used.
    /// Default 0.01.
    pub noise_reference: f64,
    /// How strongly the bandwidth falls with the noise: `w_max (sigma_ref / sigma)^exponent`.
    /// Default 1.
    pub noise_exponent: f64,
    /// Time constant of the noise estimate, s. Default 0.5.
    pub noise_tau: f64,
    /// Position blend time constant, s. Default 0.02.
    pub position_tau: f64,
    /// Attitude blend time constant, s. Default 0.02.
    pub attitude_tau: f64,
}

impl Default for EstimatorSettings {
    fn default() -> Self {
        EstimatorSettings {
            observer_bandwidth: 80.0,
            min_observer_bandwidth: 6.0,
            noise_reference: 0.01,
            noise_exponent: 1.0,
            noise_tau: 0.5,
            position_tau: 0.02,
            attitude_tau: 0.02,
        }
    }
}

/// The estimate the control laws use (`T` is `f64`, or `Lanes` for a batch of flights).
#[derive(Debug, Clone, Copy)]
pub struct Estimate<T: Scalar = f64> {
    /// Position, m.
    pub position: Vector3<T>,
    /// Velocity, m/s.
    pub velocity: Vector3<T>,
    /// Acceleration not explained by the thrust command and gravity, m/s^2.
    pub disturbance: Vector3<T>,
    /// Attitude, body to world.
    pub attitude: UnitQuaternion<T>,
    /// Body rates, rad/s (the measurement: gyros are the least noisy sensor).
    pub body_rates: Vector3<T>,
}

/// Blend factors for one step length, cached because the control period rarely changes.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Blends {
    h: f64,
    noise: f64,
    position: f64,
    attitude: f64,
}

impl Blends {
    fn new(h: f64, s: &EstimatorSettings) -> Self {
        Blends {
            h,
            noise: blend(h, s.noise_tau),
            position: blend(h, s.position_tau),
            attitude: blend(h, s.attitude_tau),
        }
    }
}

/// The estimator's memory between updates. All lanes of a batch start together, so "first
/// update" and "history known" are the same for every lane and stay plain branches, on a count
/// (not `Option`s: moving those through the batch loop cost shuffles).
#[derive(Debug, Clone)]
pub struct Estimator<T: Scalar = f64> {
    settings: EstimatorSettings,
    blends: Blends,
    estimate: Estimate<T>,
    /// The last two velocity measurements, newest first.
    history: [Vector3<T>; 2],
    /// Measurements folded in since the reset, counted up to 2: the estimate is valid from 1,
    /// the history from 2.
    seen: u8,
    second_difference: T,
}

/// Normalised linear interpolation from `a` to `b` by `t`, along the shorter way.
#[inline(always)]
fn nlerp<T: Real>(a: &UnitQuaternion<T>, b: &UnitQuaternion<T>, t: f64) -> UnitQuaternion<T> {
    let (qa, qb) = (a.quaternion(), b.quaternion());
    let opposite = qa.coords.dot(&qb.coords).simd_lt(T::zero());
    let (ta, tb) = (T::all(1.0 - t), T::all(t));
    let mix = |a: T, b: T| a * ta + (-b).select(opposite, b) * tb;
    normalized(&Quaternion::new(
        mix(qa.w, qb.w),
        mix(qa.i, qb.i),
        mix(qa.j, qb.j),
        mix(qa.k, qb.k),
    ))
}

/// `1 - exp(-h / tau)`, or 1 for `tau <= 0`.
fn blend(h: f64, tau: f64) -> f64 {
    if tau <= 0.0 {
        1.0
    } else {
        1.0 - (-h / tau).exp()
    }
}

impl<T: Real> Estimator<T> {
    /// An estimator that has seen nothing yet.
    pub fn new(settings: EstimatorSettings) -> Self {
        let zero = Vector3::zeros();
        Estimator {
            blends: Blends::new(0.0, &settings),
            settings,
            estimate: Estimate {
                position: zero,
                velocity: zero,
                disturbance: zero,
                attitude: UnitQuaternion::identity(),
                body_rates: zero,
            },
            history: [zero; 2],
            seen: 0,
            second_difference: T::zero(),
        }
    }

    /// Forgets everything (a new flight).
    pub fn reset(&mut self) {
        self.seen = 0;
        self.second_difference = T::zero();
    }

    /// The current estimate of the velocity measurement noise (standard deviation), m/s.
    #[inline(always)]
    pub fn velocity_noise(&self) -> T {
        (self.second_difference * T::all(1.0 / 6.0)).simd_sqrt()
    }

    #[inline(always)]
    fn track_noise(&mut self, velocity: &Vector3<T>) {
        if self.seen >= 2 {
            let [v1, v2] = self.history;
            let d2 = (velocity - v1 * T::all(2.0) + v2).norm_squared() * T::all(1.0 / 3.0);
            self.second_difference += (d2 - self.second_difference) * T::all(self.blends.noise);
        }
        self.history = [*velocity, self.history[0]];
    }

    /// Folds in the measurement `m`, taken `h` seconds after the previous one, with
    /// `commanded` the acceleration (gravity included) the last command asked for.
    #[inline(always)]
    pub fn update(&mut self, m: &Measurement<T>, commanded: &Vector3<T>, h: f64) -> Estimate<T> {
        let s = self.settings;
        if self.blends.h != h {
            self.blends = Blends::new(h, &s);
        }
        self.track_noise(&m.velocity);
        let first = self.seen == 0;
        self.seen = (self.seen + 1).min(2);
        if first {
            self.estimate = Estimate {
                position: m.position,
                velocity: m.velocity,
                disturbance: Vector3::zeros(),
                attitude: m.attitude,
                body_rates: m.body_rates,
            };
            return self.estimate;
        }
        let mut e = self.estimate;
        // Predict over the last period, then correct.
        let accel = commanded + e.disturbance;
        e.position += e.velocity * T::all(h) + accel * T::all(0.5 * h * h);
        e.velocity += accel * T::all(h);
        // First-order quaternion integration of the rates (exact to O((w h)^3) after
        // normalising; w h is below 0.02 rad at 500 Hz in any sane flight).
        let half = e.body_rates * T::all(0.5 * h);
        let turn = normalized(&Quaternion::new(T::one(), half.x, half.y, half.z));
        e.attitude = UnitQuaternion::new_unchecked(quat_mul(&e.attitude, &turn));
        let sigma = self.velocity_noise().simd_max(T::all(1e-12));
        let ratio = T::all(s.noise_reference) / sigma;
        // powf is a measurable share of a flight; the default exponent needs none.
        let scale = if s.noise_exponent == 1.0 {
            ratio
        } else {
            ratio.simd_powf(T::all(s.noise_exponent))
        };
        let w = (T::all(s.observer_bandwidth) * scale)
            .simd_max(T::all(s.min_observer_bandwidth))
            .simd_min(T::all(s.observer_bandwidth));
        let innovation = m.velocity - e.velocity;
        e.velocity += innovation * (T::all(2.0 * h) * w).simd_min(T::one());
        e.disturbance += innovation * (w * w * T::all(h));
        e.position += (m.position - e.position) * T::all(self.blends.position);
        e.attitude = nlerp(&e.attitude, &m.attitude, self.blends.attitude);
        e.body_rates = m.body_rates;
        self.estimate = e;
        e
    }
}
