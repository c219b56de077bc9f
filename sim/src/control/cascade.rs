//! The cascade both shipped controllers share; only the four control surfaces differ.
//!
//! 0. [`Estimator`]: position, velocity, attitude and the unexplained acceleration `d` (wind
//!    force, drag) from the noisy measurements.
//! 1. Position: per world axis,
//!    `a = a_ref + law(p_ref - p, v_ref - v) + ki * integral(p_ref - p) - d`, plus gravity: the
//!    estimated disturbance is cancelled (feed-forward) and the clamped integral removes what
//!    the estimate misses (e.g. a thrust-coefficient error).
//! 2. The desired acceleration is limited (tilt at most `max_tilt`, thrust at most
//!    `thrust_margin` of the maximum, at least `min_vertical` upwards), then gives the collective
//!    thrust `m a . b3` and the desired attitude (body z along `a`, heading `yaw`).
//! 3. Attitude: the rotation vector of `q^-1 q_des` (body frame) and the body rates give per-axis
//!    angular accelerations, then torques `J alpha + w x J w`.
//! 4. [`Mixer`]: thrust and torques to rotor speeds.
//! 5. Motor lead: the controller models each motor's first-order lag and, when the vehicle's
//!    motors are slower than `motor_tau`, commands the speed that makes the modelled rotor reach
//!    the mixer's speed with time constant `motor_tau` instead (clamped to the limits).

use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3, Vector4};
use simba::simd::SimdBool;

use super::estimator::{Estimate, Estimator, EstimatorSettings};
use super::{Controller, Mixer, Reference};
use crate::lanes::{atan2_first_quadrant, quat_mul, rotate, Real};
use crate::{Measurement, RotorCommand, Vehicle};

/// Standard gravity used by the controllers, m/s^2 (rotorpy's value).
pub const GRAVITY: f64 = 9.81;

/// The four control surfaces of the cascade, each a function of an error and its rate, for
/// one flight (`T = f64`) or a batch in lanes (`T = Lanes`, lane by lane).
pub trait CascadeLaws<T = f64> {
    /// Feedback acceleration (m/s^2) along x or y from position (m) and velocity (m/s) errors.
    fn lateral(&self, position_error: T, velocity_error: T) -> T;
    /// Feedback acceleration (m/s^2) along z from height (m) and climb-rate (m/s) errors.
    fn vertical(&self, position_error: T, velocity_error: T) -> T;
    /// Angular acceleration (rad/s^2) about body x or y from attitude (rad) and rate errors.
    fn tilt(&self, angle_error: T, rate_error: T) -> T;
    /// Angular acceleration (rad/s^2) about body z from heading (rad) and yaw-rate errors.
    fn yaw(&self, angle_error: T, rate_error: T) -> T;

    /// The position loop's three surfaces at once: lateral on x and y, vertical on z.
    /// Override it when evaluating them together is cheaper (the fuzzy laws do).
    #[inline(always)]
    fn position_loop(&self, position_error: &Vector3<T>, velocity_error: &Vector3<T>) -> Vector3<T>
    where
        T: Real,
    {
        let (p, v) = (position_error, velocity_error);
        Vector3::new(
            self.lateral(p.x, v.x),
            self.lateral(p.y, v.y),
            self.vertical(p.z, v.z),
        )
    }

    /// The attitude loop's three surfaces at once: tilt about x and y, yaw about z, as
    /// [`CascadeLaws::position_loop`].
    #[inline(always)]
    fn attitude_loop(&self, angle_error: &Vector3<T>, rate_error: &Vector3<T>) -> Vector3<T>
    where
        T: Real,
    {
        let (a, r) = (angle_error, rate_error);
        Vector3::new(self.tilt(a.x, r.x), self.tilt(a.y, r.y), self.yaw(a.z, r.z))
    }
}

/// Tuning of the parts of the cascade outside the control surfaces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CascadeSettings {
    /// Integral gain on the position error, (m/s^2) per (m s). Default 4.
    pub integral_gain: f64,
    /// Integral gain along the line when the position loop works in the line frame (see
    /// [`CascadeSettings::line_frame`]; across it, and in world axes, `integral_gain`). Default 4.
    pub along_integral_gain: f64,
    /// Largest acceleration the integral may contribute per axis, m/s^2. Default 15.
    pub integral_limit: f64,
    /// Largest tilt of the thrust vector from vertical, rad. Default 1.25 (72 degrees).
    pub max_tilt: f64,
    /// Fraction of the vehicle's maximum thrust the position loop may ask for. Default 0.9.
    pub thrust_margin: f64,
    /// Smallest upward acceleration asked for (keeps thrust and attitude defined), m/s^2.
    /// Default 2.
    pub min_vertical: f64,
    /// Motor time constant the lead compensation aims for, s; no compensation for motors at
    /// least this fast. Default 0.01.
    pub motor_tau: f64,
    /// Whether the estimated disturbance is cancelled (feed-forward). Default true.
    pub disturbance_feedforward: bool,
    /// Whether the reference is the goal from the first instant (a step, the paper's
    /// point-to-point flight) instead of the planned minimum-jerk line. Default false.
    pub point_to_point: bool,
    /// Whether the position loop works in the mission's line frame (along the line start-goal,
    /// and two directions across it) instead of the world axes. Default false.
    pub line_frame: bool,
    /// The integral accumulates an axis's position error only while that error is within this
    /// many metres (conditional integration: nothing winds up on a long approach). Default
    /// infinity (always).
    pub integral_zone: f64,
    /// In the line frame, the same zone along the line (across it, `integral_zone`). Default
    /// infinity.
    pub along_integral_zone: f64,
    /// ... and only while the axis's velocity error is within this many m/s (no winding up
    /// while the vehicle is still on its way). Default infinity (always).
    pub integral_speed: f64,
    /// Largest change of the desired acceleration per second on each world axis, m/s^3 (a
    /// slew limit: a step reference would otherwise ask for a tilt step). Default infinity.
    pub max_jerk: f64,
    /// The state estimator's gains.
    pub estimator: EstimatorSettings,
}

impl Default for CascadeSettings {
    fn default() -> Self {
        CascadeSettings {
            integral_gain: 4.0,
            along_integral_gain: 4.0,
            integral_limit: 15.0,
            max_tilt: 1.25,
            thrust_margin: 0.9,
            min_vertical: 2.0,
            motor_tau: 0.01,
            disturbance_feedforward: true,
            point_to_point: false,
            line_frame: false,
            integral_zone: f64::INFINITY,
            along_integral_zone: f64::INFINITY,
            integral_speed: f64::INFINITY,
            max_jerk: f64::INFINITY,
            estimator: EstimatorSettings::default(),
        }
    }
}

/// A cascaded position/attitude controller built from four [`CascadeLaws`], flying one flight
/// (`T = f64`) or a batch in lanes (`T = Lanes`).
#[derive(Debug, Clone)]
pub struct Cascade<L, T: Real = f64> {
    laws: L,
    settings: CascadeSettings,
    mixer: Mixer,
    mass: f64,
    inertia: Matrix3<T>,
    max_thrust: f64,
    k_eta: f64,
    motor_time_constant: f64,
    speed_limits: (f64, f64),
    hover_speed: f64,
    estimator: Estimator<T>,
    integral: Vector3<T>,
    rotor_model: Vector4<T>,
    commanded_accel: Vector3<T>,
    /// The last desired acceleration (gravity included), for the slew limit.
    desired_accel: Vector3<T>,
    /// tan(settings.max_tilt), computed once.
    tan_max_tilt: f64,
    /// The integral's gain and the bound on its state per position-loop axis, computed once.
    integral_gains: (Vector3<f64>, Vector3<f64>),
    /// (control period, motor decay, target decay) over that period, cached.
    decays: (f64, f64, f64),
}

impl<L: CascadeLaws<T>, T: Real> Cascade<L, T> {
    /// A cascade for `vehicle`; `None` if the vehicle's rotor layout cannot be mixed.
    pub fn new(vehicle: &Vehicle, laws: L, settings: CascadeSettings) -> Option<Self> {
        Some(Cascade {
            laws,
            settings,
            mixer: Mixer::new(vehicle)?,
            mass: vehicle.mass,
            inertia: vehicle.inertia.map(T::all),
            max_thrust: vehicle.max_thrust(),
            k_eta: vehicle.k_eta,
            motor_time_constant: vehicle.motor_time_constant,
            speed_limits: (vehicle.rotor_speed_min, vehicle.rotor_speed_max),
            hover_speed: vehicle.hover_rotor_speed(),
            estimator: Estimator::new(settings.estimator),
            integral: Vector3::zeros(),
            rotor_model: Vector4::repeat(T::all(vehicle.hover_rotor_speed())),
            commanded_accel: Vector3::zeros(),
            desired_accel: Vector3::new(T::zero(), T::zero(), T::all(GRAVITY)),
            decays: (0.0, 1.0, 1.0),
            tan_max_tilt: settings.max_tilt.tan(),
            integral_gains: integral_gains(&settings),
        })
    }

    /// The settings in use.
    pub fn settings(&self) -> &CascadeSettings {
        &self.settings
    }

    /// The control surfaces.
    pub fn laws(&self) -> &L {
        &self.laws
    }

    /// The desired acceleration (gravity included) after the limits, and updates the integral.
    #[inline(always)]
    fn desired_acceleration(&mut self, m: &Estimate<T>, r: &Reference<T>, dt: f64) -> Vector3<T> {
        let ep = r.position - m.position;
        let ev = r.velocity - m.velocity;
        let s = &self.settings;
        let frame = s.line_frame.then(|| LineFrame::of(&r.start, &r.goal));
        let (ep, ev) = match &frame {
            Some(f) => (f.to_line(&ep), f.to_line(&ev)),
            None => (ep, ev),
        };
        let (gains, limits) = self.integral_gains;
        let bounded = |i: T, limit: f64| i.simd_max(T::all(-limit)).simd_min(T::all(limit));
        let along_zone = if frame.is_some() {
            s.along_integral_zone
        } else {
            s.integral_zone
        };
        let gated = s.integral_zone.is_finite() || along_zone.is_finite();
        let step = if gated || s.integral_speed.is_finite() {
            let speed = T::all(s.integral_speed);
            let inside = |e: T, v: T, zone: f64| {
                e.select(
                    e.simd_abs().simd_le(T::all(zone)) & v.simd_abs().simd_le(speed),
                    T::zero(),
                )
            };
            Vector3::new(
                inside(ep.x, ev.x, along_zone),
                inside(ep.y, ev.y, s.integral_zone),
                inside(ep.z, ev.z, s.integral_zone),
            )
        } else {
            ep
        };
        let i = self.integral + step * T::all(dt);
        self.integral = Vector3::new(
            bounded(i.x, limits.x),
            bounded(i.y, limits.y),
            bounded(i.z, limits.z),
        );
        let feedback = self.laws.position_loop(&ep, &ev);
        let integral = Vector3::new(
            self.integral.x * T::all(gains.x),
            self.integral.y * T::all(gains.y),
            self.integral.z * T::all(gains.z),
        );
        let mut a = match &frame {
            Some(f) => r.acceleration + f.to_world(&(feedback + integral)),
            None => r.acceleration + feedback + integral,
        };
        if s.disturbance_feedforward {
            a -= m.disturbance;
        }
        a.z += T::all(GRAVITY);
        let a_max = s.thrust_margin * self.max_thrust / self.mass;
        a.z = a.z.simd_max(T::all(s.min_vertical)).simd_min(T::all(a_max));
        // The horizontal part may be as long as the tilt limit and the thrust left over from
        // the vertical part allow; compared squared (a.z > 0), so one square root is enough.
        let horizontal_squared = a.x * a.x + a.y * a.y;
        let tilt_bound = a.z * T::all(self.tan_max_tilt);
        let room_squared = (T::all(a_max * a_max) - a.z * a.z).simd_max(T::zero());
        let allowed_squared = (tilt_bound * tilt_bound).simd_min(room_squared);
        // Where the limit binds, shrink the horizontal part (elsewhere the scale is 1).
        let scale = (allowed_squared / horizontal_squared)
            .simd_sqrt()
            .select(horizontal_squared.simd_gt(allowed_squared), T::one());
        a.x *= scale;
        a.y *= scale;
        if s.max_jerk.is_finite() {
            let step = T::all(s.max_jerk * dt);
            let slew = |new: T, old: T| old + (new - old).simd_max(-step).simd_min(step);
            let last = self.desired_accel;
            a = Vector3::new(slew(a.x, last.x), slew(a.y, last.y), slew(a.z, last.z));
            self.desired_accel = a;
        }
        a
    }

    /// The rotor command that makes the modelled motors follow `wanted` with the settings'
    /// time constant, and advances the motor model over the control period `h`.
    #[inline(always)]
    fn motor_lead(&mut self, wanted: Vector4<T>, h: f64) -> Vector4<T> {
        let (lo, hi) = (T::all(self.speed_limits.0), T::all(self.speed_limits.1));
        if self.decays.0 != h {
            self.decays = (
                h,
                (-h / self.motor_time_constant).exp(),
                (-h / self.settings.motor_tau).exp(),
            );
        }
        let (_, decay, target_decay) = self.decays;
        let inverse_rise = T::all(1.0 / (1.0 - decay));
        let (decay, target_decay) = (T::all(decay), T::all(target_decay));
        let command = if self.motor_time_constant > self.settings.motor_tau {
            let target = wanted + (self.rotor_model - wanted) * target_decay;
            let w = (target - self.rotor_model * decay) * inverse_rise;
            let limit = |w: T| w.simd_max(lo).simd_min(hi);
            Vector4::new(limit(w.x), limit(w.y), limit(w.z), limit(w.w))
        } else {
            wanted
        };
        self.rotor_model = command + (self.rotor_model - command) * decay;
        command
    }
}

/// The attitude with body z along `a` (upward: the cascade keeps `a.z > 0`) and heading `yaw`:
/// the yaw rotation, then the shortest tilt from vertical to `a` in the yawed frame. Returned
/// scaled by a positive factor instead of normalised: [`rotation_vector`] does not depend on
/// the scale, and skipping both normalisations takes two square roots and two divisions off
/// the controller's longest chain. Trigonometry-free when every lane's heading is zero (then
/// the heading rotation is exactly the identity, and lanes stay bit-identical to single
/// flights).
#[inline(always)]
fn attitude_from_thrust<T: Real>(a: &Vector3<T>, yaw: T) -> Quaternion<T> {
    let (s, c) = if yaw.simd_eq(T::zero()).all() {
        (T::zero(), T::one())
    } else {
        (yaw * T::all(0.5)).simd_sin_cos()
    };
    let heading = UnitQuaternion::new_unchecked(Quaternion::new(c, T::zero(), T::zero(), s));
    let local = rotate(&heading, a, true);
    // Shortest arc from z to `local`, times |a| |2 cos(half the tilt)|: axis z x local =
    // (-local.y, local.x, 0).
    let tilt = Quaternion::new(a.norm() + local.z, -local.y, local.x, T::zero());
    quat_mul(heading.quaternion(), &tilt)
}

/// Each position-loop axis's integral gain (along the line first in the line frame) and the
/// bound on its integral state that keeps its contribution within `integral_limit`.
fn integral_gains(s: &CascadeSettings) -> (Vector3<f64>, Vector3<f64>) {
    let gains = if s.line_frame {
        Vector3::new(s.along_integral_gain, s.integral_gain, s.integral_gain)
    } else {
        Vector3::repeat(s.integral_gain)
    };
    let limits = gains.map(|k| s.integral_limit / k.max(f64::MIN_POSITIVE));
    (gains, limits)
}

/// The mission's line frame: `along` from start to goal, `across` horizontal and square to it,
/// `up` completing the right-handed set. A line of zero length, or a vertical one, takes the
/// world axes (lane by lane).
struct LineFrame<T: Real> {
    along: Vector3<T>,
    across: Vector3<T>,
    up: Vector3<T>,
}

impl<T: Real> LineFrame<T> {
    #[inline(always)]
    fn of(start: &Vector3<T>, goal: &Vector3<T>) -> Self {
        let d = goal - start;
        let length = d.norm();
        let degenerate = length.simd_le(T::all(1e-9));
        let along = d / length.simd_max(T::all(1e-9));
        let along = Vector3::new(
            T::one().select(degenerate, along.x),
            T::zero().select(degenerate, along.y),
            T::zero().select(degenerate, along.z),
        );
        // z x along, horizontal; for a (nearly) vertical line, world y instead.
        let horizontal = (along.x * along.x + along.y * along.y).simd_sqrt();
        let vertical = horizontal.simd_le(T::all(1e-9));
        let inverse = T::one() / horizontal.simd_max(T::all(1e-9));
        let across = Vector3::new(
            T::zero().select(vertical, -along.y * inverse),
            T::one().select(vertical, along.x * inverse),
            T::zero(),
        );
        let up = along.cross(&across);
        LineFrame { along, across, up }
    }

    /// World components to (along, across, up).
    #[inline(always)]
    fn to_line(&self, v: &Vector3<T>) -> Vector3<T> {
        Vector3::new(self.along.dot(v), self.across.dot(v), self.up.dot(v))
    }

    /// (along, across, up) components to world.
    #[inline(always)]
    fn to_world(&self, v: &Vector3<T>) -> Vector3<T> {
        self.along * v.x + self.across * v.y + self.up * v.z
    }
}

/// `m v`, written out: nalgebra's general product is not inlined into the batch loop, and
/// would then miss its vector instructions.
#[inline(always)]
fn times<T: Real>(m: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    let row = |r: usize| m[(r, 0)] * v.x + m[(r, 1)] * v.y + m[(r, 2)] * v.z;
    Vector3::new(row(0), row(1), row(2))
}

/// The rotation vector (axis times angle, rad) of `q` scaled by any positive factor, taking
/// the shorter way round.
#[inline(always)]
fn rotation_vector<T: Real>(q: &Quaternion<T>) -> Vector3<T> {
    let flip = q.w.simd_lt(T::zero());
    let sign = (-T::one()).select(flip, T::one());
    let v = q.imag() * sign;
    let w = q.w * sign;
    let n = v.norm();
    // angle / sin(angle / 2); at n = 0 the vector part is zero and so is the result (the
    // floor on n only avoids 0 / 0).
    let scale = T::all(2.0) * atan2_first_quadrant(n, w) / n.simd_max(T::all(f64::MIN_POSITIVE));
    v * scale
}

impl<L: CascadeLaws<T>, T: Real> Controller<T> for Cascade<L, T> {
    fn reset(&mut self) {
        self.integral = Vector3::zeros();
        self.estimator.reset();
        self.rotor_model = Vector4::repeat(T::all(self.hover_speed));
        self.commanded_accel = Vector3::zeros();
        self.desired_accel = Vector3::new(T::zero(), T::zero(), T::all(GRAVITY));
    }

    #[inline(always)]
    fn command(
        &mut self,
        measurement: &Measurement<T>,
        r: &Reference<T>,
        dt: f64,
    ) -> RotorCommand<T> {
        T::out_of_line(
            #[inline(always)]
            || self.update(measurement, r, dt),
        )
    }
}

impl<L: CascadeLaws<T>, T: Real> Cascade<L, T> {
    /// [`Controller::command`], inlined into whatever compiles it.
    #[inline(always)]
    fn update(
        &mut self,
        measurement: &Measurement<T>,
        r: &Reference<T>,
        dt: f64,
    ) -> RotorCommand<T> {
        let m = self
            .estimator
            .update(measurement, &self.commanded_accel, dt);
        let m = &m;
        let goal_step;
        let r = if self.settings.point_to_point {
            goal_step = r.goal_step();
            &goal_step
        } else {
            r
        };
        let a = self.desired_acceleration(m, r, dt);
        let b3 = rotate(&m.attitude, &Vector3::z(), false);
        let thrust = (T::all(self.mass) * a.dot(&b3))
            .simd_max(T::zero())
            .simd_min(T::all(self.max_thrust));
        let desired = attitude_from_thrust(&a, r.yaw);
        let error = rotation_vector(&quat_mul(m.attitude.conjugate().quaternion(), &desired));
        let rate_error = -m.body_rates;
        let alpha = self.laws.attitude_loop(&error, &rate_error);
        let w = m.body_rates;
        let torque = times(&self.inertia, &alpha) + w.cross(&times(&self.inertia, &w));
        let wanted = self.mixer.mix(thrust, &torque).0;
        let command = self.motor_lead(wanted, dt);
        let modelled_thrust = T::all(self.k_eta) * self.rotor_model.norm_squared();
        self.commanded_accel =
            b3 * (modelled_thrust * T::all(1.0 / self.mass)) - Vector3::z() * T::all(GRAVITY);
        RotorCommand(command)
    }
}
