//! Motor mixer: collective thrust and body torques to rotor speeds.

use nalgebra::{Matrix4, Vector3, Vector4};
use simba::simd::SimdBool;

use crate::lanes::Real;
use crate::{RotorCommand, Vehicle};

/// Inverts the rotor allocation `[T, tau_x, tau_y, tau_z] = A f` (rotor thrusts `f = k_eta w^2`)
/// of a vehicle, as rotorpy does: a rotor at `r` pushing along body z gives the torque
/// `r x (0, 0, f)` = `(r_y f, -r_x f, 0)`, and its drag torque about z is `direction k_m/k_eta f`.
#[derive(Debug, Clone)]
pub struct Mixer {
    /// The inverse allocation divided by `k_eta`: thrust and torques to squared rotor speeds.
    to_squares: Matrix4<f64>,
    speed_min_sq: f64,
    speed_max_sq: f64,
}

impl Mixer {
    /// The mixer of `vehicle`; `None` if its rotor layout cannot produce every thrust/torque
    /// combination (a singular allocation matrix).
    pub fn new(vehicle: &Vehicle) -> Option<Self> {
        let ratio = vehicle.k_m / vehicle.k_eta;
        let mut allocation = Matrix4::zeros();
        for (i, (r, dir)) in vehicle
            .rotor_positions
            .iter()
            .zip(vehicle.rotor_directions.iter())
            .enumerate()
        {
            allocation[(0, i)] = 1.0;
            allocation[(1, i)] = r.y;
            allocation[(2, i)] = -r.x;
            allocation[(3, i)] = dir * ratio;
        }
        let inverse = allocation.try_inverse()?;
        Some(Mixer {
            to_squares: inverse / vehicle.k_eta,
            speed_min_sq: vehicle.rotor_speed_min.powi(2),
            speed_max_sq: vehicle.rotor_speed_max.powi(2),
        })
    }

    /// Column `j` of the allocation inverse times `x`, added to `sum` (rows = rotors).
    #[inline(always)]
    fn add_column<T: Real>(&self, sum: Vector4<T>, j: usize, x: T) -> Vector4<T> {
        let row = |i: usize| sum[i] + T::all(self.to_squares[(i, j)]) * x;
        Vector4::new(row(0), row(1), row(2), row(3))
    }

    /// Rotor speeds (rad/s) for a collective thrust (N) and body torques (N m). When a rotor
    /// would leave its speed range, authority is given up in order of importance: first the
    /// yaw torque, then the roll/pitch torque is scaled down (same direction) until every rotor
    /// fits, and only then are rotors clamped (which gives up thrust). A quadrotor's yaw
    /// authority is small, and keeping the torque's direction keeps it upright. For a batch,
    /// each lane takes its own way through these steps.
    #[inline(always)]
    pub fn mix<T: Real>(&self, thrust: T, torque: &Vector3<T>) -> RotorCommand<T> {
        let (lo, hi) = (T::all(self.speed_min_sq), T::all(self.speed_max_sq));
        // squared speeds = base + tilt + yaw, column by column of the inverse allocation.
        let base = self.add_column(Vector4::zeros(), 0, thrust);
        let tilt = self.add_column(self.add_column(Vector4::zeros(), 1, torque.x), 2, torque.y);
        let wanted = self.add_column(base + tilt, 3, torque.z);
        let in_range = |i: usize| wanted[i].simd_ge(lo) & wanted[i].simd_le(hi);
        let fits = in_range(0) & in_range(1) & in_range(2) & in_range(3);
        let squares = if fits.all() {
            wanted
        } else {
            // squares(k) = base + k * tilt for the roll/pitch scale k in [0, 1].
            let mut k = T::one();
            for (b, d) in base.iter().zip(tilt.iter()) {
                let up = k.simd_min((hi - *b) / *d);
                let down = k.simd_min((lo - *b) / *d);
                k = up.select(d.simd_gt(T::zero()), down.select(d.simd_lt(T::zero()), k));
            }
            let scaled = base + tilt * k.simd_max(T::zero()).simd_min(T::one());
            let pick = |i: usize| wanted[i].select(fits, scaled[i]);
            Vector4::new(pick(0), pick(1), pick(2), pick(3))
        };
        let speed = |i: usize| squares[i].simd_max(lo).simd_min(hi).simd_sqrt();
        RotorCommand(Vector4::new(speed(0), speed(1), speed(2), speed(3)))
    }
}
