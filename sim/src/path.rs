//! Path planner: a straight line from start to goal with a minimum-jerk speed profile.
//!
//! The distance along the line is `L s(t/T)` with `s(u) = 10u^3 - 15u^4 + 6u^5`: zero velocity
//! and acceleration at both ends, peak speed `1.875 L/T` at mid-way and peak acceleration
//! `5.774 L/T^2`. `T` is the shortest time that respects the given speed and acceleration limits.

use nalgebra::{Scalar, Vector3};

use crate::control::Reference;
use crate::lanes::{from_lanes, vector_from_lanes, Real};

/// Peak of `ds/du` for the minimum-jerk profile.
const PEAK_SPEED: f64 = 1.875;
/// Peak of `|d^2s/du^2|`: `10 sqrt(3) / 3`.
const PEAK_ACCEL: f64 = 5.773_502_691_896_258;

/// A planned straight-line flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StraightLine {
    /// Start position, m.
    pub start: Vector3<f64>,
    /// Goal position, m.
    pub goal: Vector3<f64>,
    /// Time to go from start to goal, s (0 for a hover at the goal).
    pub duration: f64,
}

impl StraightLine {
    /// The minimum-jerk line from `start` to `goal` whose speed stays within `max_speed` (m/s)
    /// and acceleration within `max_accel` (m/s^2); both must be positive.
    pub fn minimum_jerk(
        start: Vector3<f64>,
        goal: Vector3<f64>,
        max_speed: f64,
        max_accel: f64,
    ) -> Self {
        let length = (goal - start).norm();
        let duration =
            (PEAK_SPEED * length / max_speed).max((PEAK_ACCEL * length / max_accel).sqrt());
        StraightLine {
            start,
            goal,
            duration,
        }
    }

    /// Straight-line distance from start to goal, m.
    pub fn length(&self) -> f64 {
        (self.goal - self.start).norm()
    }

    /// Unit vector from start to goal (zero for a zero-length line).
    pub fn direction(&self) -> Vector3<f64> {
        let d = self.goal - self.start;
        let n = d.norm();
        if n > 0.0 {
            d / n
        } else {
            Vector3::zeros()
        }
    }

    /// The reference at time `t` (s): at the start before 0, at the goal after `duration`.
    pub fn reference(&self, t: f64) -> Reference {
        Lines::<f64>::of(|_| *self).reference(t)
    }

    /// Distance of `p` from the segment start-goal, m (the cross-track deviation).
    pub fn cross_track(&self, p: &Vector3<f64>) -> f64 {
        let d = self.goal - self.start;
        let len2 = d.norm_squared();
        if len2 == 0.0 {
            return (p - self.start).norm();
        }
        let s = ((p - self.start).dot(&d) / len2).clamp(0.0, 1.0);
        (p - (self.start + d * s)).norm()
    }

    /// Signed distance of `p` past the goal along the direction of travel, m.
    pub fn past_goal(&self, p: &Vector3<f64>) -> f64 {
        (p - self.goal).dot(&self.direction())
    }
}

/// One straight line per lane, set up to give every lane's reference at once (one flight's
/// [`StraightLine::reference`] is the one-lane case, so a batch gives the same bits).
#[derive(Debug, Clone, Copy)]
pub struct Lines<T: Scalar> {
    start: Vector3<T>,
    goal: Vector3<T>,
    along: Vector3<T>,
    duration: T,
    inverse_duration: T,
}

impl<T: Real> Lines<T> {
    /// Lane `i` flies `plan(i)`.
    pub fn of(plan: impl Fn(usize) -> StraightLine) -> Self {
        let duration: T = from_lanes(|i| plan(i).duration);
        Lines {
            start: vector_from_lanes(|i| plan(i).start),
            goal: vector_from_lanes(|i| plan(i).goal),
            along: vector_from_lanes(|i| plan(i).goal - plan(i).start),
            duration,
            inverse_duration: T::one() / duration,
        }
    }

    /// Every lane's reference at time `t` (s).
    #[inline(always)]
    pub fn reference(&self, t: f64) -> Reference<T> {
        let time = T::all(t);
        let at_goal = self.duration.simd_le(T::zero()) | time.simd_ge(self.duration);
        let at_start = !at_goal & time.simd_le(T::zero());
        let resting = at_goal | at_start;
        let u = time * self.inverse_duration;
        let (u2, u3) = (u * u, u * u * u);
        let s = u3 * (T::all(10.0) - T::all(15.0) * u + T::all(6.0) * u2);
        let ds = T::all(30.0) * u2 * (T::one() - T::all(2.0) * u + u2) * self.inverse_duration;
        let dds = T::all(60.0)
            * u
            * (T::one() - T::all(3.0) * u + T::all(2.0) * u2)
            * (self.inverse_duration * self.inverse_duration);
        let moving = self.start + self.along * s;
        let (v, a) = (self.along * ds, self.along * dds);
        let zero = T::zero();
        // Written out: nalgebra's `map` is not inlined into a batch loop.
        let pick =
            |goal: T, start: T, on_line: T| goal.select(at_goal, start.select(at_start, on_line));
        Reference {
            position: Vector3::new(
                pick(self.goal.x, self.start.x, moving.x),
                pick(self.goal.y, self.start.y, moving.y),
                pick(self.goal.z, self.start.z, moving.z),
            ),
            velocity: Vector3::new(
                zero.select(resting, v.x),
                zero.select(resting, v.y),
                zero.select(resting, v.z),
            ),
            acceleration: Vector3::new(
                zero.select(resting, a.x),
                zero.select(resting, a.y),
                zero.select(resting, a.z),
            ),
            yaw: zero,
            start: self.start,
            goal: self.goal,
        }
    }
}
