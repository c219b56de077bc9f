//! The vehicle's state and its time derivative.

use nalgebra::{Quaternion, Scalar, UnitQuaternion, Vector3, Vector4};

use crate::lanes::{Gather, Lanes, LANE_COUNT};
use crate::vehicle::Vehicle;

/// The full state of a multirotor, in rotorpy's conventions (world z up, quaternion body -> world,
/// body rates in the body frame). `T` is `f64` for one flight or [`crate::lanes::Lanes`] for a
/// batch.
#[derive(Clone, Copy, Debug)]
pub struct State<T: Scalar = f64> {
    /// Position of the centre of mass in the world frame, m.
    pub position: Vector3<T>,
    /// Velocity of the centre of mass in the world frame, m/s.
    pub velocity: Vector3<T>,
    /// Attitude: rotation taking body-frame vectors to world-frame vectors.
    pub attitude: UnitQuaternion<T>,
    /// Angular velocity in the body frame (p, q, r), rad/s.
    pub body_rates: Vector3<T>,
    /// Actual (not commanded) rotor speeds, rad/s, in the vehicle's rotor order.
    pub rotor_speeds: Vector4<T>,
}

impl PartialEq for State {
    fn eq(&self, other: &State) -> bool {
        self.position == other.position
            && self.velocity == other.velocity
            && self.attitude == other.attitude
            && self.body_rates == other.body_rates
            && self.rotor_speeds == other.rotor_speeds
    }
}

impl Gather for State<Lanes> {
    type Single = State;
    #[inline]
    fn gather(items: &[State; LANE_COUNT]) -> Self {
        State {
            position: Vector3::gather(&std::array::from_fn(|i| items[i].position)),
            velocity: Vector3::gather(&std::array::from_fn(|i| items[i].velocity)),
            attitude: UnitQuaternion::gather(&std::array::from_fn(|i| items[i].attitude)),
            body_rates: Vector3::gather(&std::array::from_fn(|i| items[i].body_rates)),
            rotor_speeds: Vector4::gather(&std::array::from_fn(|i| items[i].rotor_speeds)),
        }
    }
    #[inline]
    fn lane(&self, i: usize) -> State {
        State {
            position: self.position.lane(i),
            velocity: self.velocity.lane(i),
            attitude: self.attitude.lane(i),
            body_rates: self.body_rates.lane(i),
            rotor_speeds: self.rotor_speeds.lane(i),
        }
    }
}

impl State {
    /// At rest, level, at `position`, with every rotor at the vehicle's hover speed.
    pub fn hover_at(vehicle: &Vehicle, position: Vector3<f64>) -> State {
        State {
            position,
            velocity: Vector3::zeros(),
            attitude: UnitQuaternion::identity(),
            body_rates: Vector3::zeros(),
            rotor_speeds: Vector4::repeat(vehicle.hover_rotor_speed()),
        }
    }

    /// True when every component is finite (a diverged flight has NaN or infinite entries).
    pub fn is_finite(&self) -> bool {
        self.position.iter().all(|x| x.is_finite())
            && self.velocity.iter().all(|x| x.is_finite())
            && self.attitude.coords.iter().all(|x| x.is_finite())
            && self.body_rates.iter().all(|x| x.is_finite())
            && self.rotor_speeds.iter().all(|x| x.is_finite())
    }

    /// Tilt of the body z axis from world z, rad (0 = level, pi/2 = on its side).
    pub fn tilt(&self) -> f64 {
        let body_z = self.attitude * Vector3::z();
        body_z.z.clamp(-1.0, 1.0).acos()
    }
}

/// Time derivative of a [`State`], as returned by [`crate::derivative`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateDerivative<T: Scalar = f64> {
    /// d(position)/dt = velocity, m/s.
    pub position: Vector3<T>,
    /// d(velocity)/dt, world frame, m/s^2.
    pub velocity: Vector3<T>,
    /// d(attitude)/dt as a (non-unit) quaternion, 1/s: q_dot = q (0, omega) / 2.
    pub attitude: Quaternion<T>,
    /// d(body rates)/dt, body frame, rad/s^2.
    pub body_rates: Vector3<T>,
    /// d(rotor speeds)/dt, rad/s^2.
    pub rotor_speeds: Vector4<T>,
}
