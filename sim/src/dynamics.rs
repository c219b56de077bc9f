//! The equations of motion: a pure function from state, rotor command and environment to the
//! state's time derivative, matching rotorpy 3.0.0's `Multirotor._s_dot_fn` and
//! `compute_body_wrench` (`vehicles/multirotor.py`; see /work/notes/rotorpy-model.md).

use nalgebra::{Matrix3, Quaternion, Vector3, Vector4};

use crate::environment::Environment;
use crate::state::{State, StateDerivative};
use crate::vehicle::{DragModel, Vehicle};

/// Commanded rotor speeds, rad/s, in the vehicle's rotor order. The dynamics clamp them to
/// `[rotor_speed_min, rotor_speed_max]`; the motors then follow with a first-order lag.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorCommand<T: nalgebra::Scalar = f64>(pub Vector4<T>);

impl RotorCommand {
    /// The same speed on all four rotors.
    pub fn uniform(speed: f64) -> Self {
        RotorCommand(Vector4::repeat(speed))
    }

    /// This command clamped to the vehicle's speed limits (NaN stays NaN, so divergence shows).
    pub fn clamped(&self, vehicle: &Vehicle) -> Vector4<f64> {
        let (min, max) = (vehicle.rotor_speed_min, vehicle.rotor_speed_max);
        // Comparisons, not f64::max/min (which drop a NaN) or clamp (which panics on bad limits).
        self.0.map(|w| {
            if w < min {
                min
            } else if w > max {
                max
            } else {
                w
            }
        })
    }
}

/// Total force and moment on the body from rotors and air, both in the body frame
/// (gravity and the external force excluded), for body rates `rates`, actual rotor speeds
/// `rotors` and body-frame airspeed `airspeed` (= R^T (v - wind)).
#[inline(always)]
pub fn body_wrench(
    vehicle: &Vehicle,
    rates: &Vector3<f64>,
    rotors: &Vector4<f64>,
    airspeed: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let mut force = Vector3::zeros();
    let mut moment = Vector3::zeros();
    match vehicle.drag {
        DragModel::Rotorpy {
            parasitic,
            k_d,
            k_z,
            k_h,
            k_flap,
        } => {
            let planar = vehicle.rotor_positions.iter().all(|r| r.z == 0.0) && k_flap == 0.0;
            let coefficients = [k_d, k_z, k_h, k_flap];
            (force, moment) = if planar {
                // Every preset: hubs in the body x-y plane and no flapping moment, so a third
                // of the products are known zeros (same arithmetic otherwise).
                rotor_forces::<false>(vehicle, rates, rotors, airspeed, coefficients)
            } else {
                rotor_forces::<true>(vehicle, rates, rotors, airspeed, coefficients)
            };
            force -= airspeed.norm() * parasitic.component_mul(airspeed);
        }
        DragModel::Linear {
            translational,
            rotational,
        } => {
            thrust_only(vehicle, rotors, &mut force, &mut moment);
            force -= translational.component_mul(airspeed);
            moment -= rotational.component_mul(rates);
        }
        DragModel::None => thrust_only(vehicle, rotors, &mut force, &mut moment),
    }
    (force, moment)
}

/// rotorpy's per-rotor forces and moments (thrust with translational lift, rotor drag,
/// flapping, reaction torque), summed. With `GENERAL = false` hub heights and k_flap are
/// taken as zero, which the caller has checked.
#[inline(always)]
fn rotor_forces<const GENERAL: bool>(
    vehicle: &Vehicle,
    w: &Vector3<f64>,
    rotors: &Vector4<f64>,
    a: &Vector3<f64>,
    [k_d, k_z, k_h, k_flap]: [f64; 4],
) -> (Vector3<f64>, Vector3<f64>) {
    // Structure of arrays over the four rotors so the compiler can vectorise.
    let p = &vehicle.rotor_positions;
    let rx = [p[0].x, p[1].x, p[2].x, p[3].x];
    let ry = [p[0].y, p[1].y, p[2].y, p[3].y];
    let rz = [p[0].z, p[1].z, p[2].z, p[3].z];
    let (mut f, mut m) = ([0.0; 3], [0.0; 3]);
    for i in 0..4 {
        // Airspeed at the hub, u = v_a + omega x r, which is what the rotor sees.
        let (mut ux, mut uy) = (a.x - w.z * ry[i], a.y + w.z * rx[i]);
        let uz = a.z + (w.x * ry[i] - w.y * rx[i]);
        if GENERAL {
            ux += w.y * rz[i];
            uy -= w.x * rz[i];
        }
        let s = rotors[i];
        let thrust = vehicle.k_eta * s * s + k_h * (ux * ux + uy * uy);
        let (fx, fy, fz) = (-k_d * s * ux, -k_d * s * uy, thrust - k_z * s * uz);
        f[0] += fx;
        f[1] += fy;
        f[2] += fz;
        // r x f_hub and the reaction torque.
        m[0] += ry[i] * fz;
        m[1] -= rx[i] * fz;
        m[2] += rx[i] * fy - ry[i] * fx + vehicle.rotor_directions[i] * vehicle.k_m * s * s;
        if GENERAL {
            // The hub height's share of r x f, and the flapping moment -k_flap s (u x e_z).
            m[0] -= rz[i] * fy + k_flap * s * uy;
            m[1] += rz[i] * fx + k_flap * s * ux;
        }
    }
    (
        Vector3::new(f[0], f[1], f[2]),
        Vector3::new(m[0], m[1], m[2]),
    )
}

/// Thrust along body z and the moments of thrust and reaction torque, without air effects.
#[inline(always)]
fn thrust_only(
    vehicle: &Vehicle,
    rotors: &Vector4<f64>,
    force: &mut Vector3<f64>,
    moment: &mut Vector3<f64>,
) {
    for i in 0..4 {
        let r = &vehicle.rotor_positions[i];
        let w2 = rotors[i] * rotors[i];
        let thrust = vehicle.k_eta * w2;
        force.z += thrust;
        // r x (0, 0, T) = (r_y T, -r_x T, 0)
        moment.x += r.y * thrust;
        moment.y -= r.x * thrust;
        moment.z += vehicle.rotor_directions[i] * vehicle.k_m * w2;
    }
}

/// Rotation matrix of `q / |q|` without a square root: the homogeneous form divided by |q|^2.
/// Inside an RK4 step the quaternion drifts slightly off unit length; like scipy's
/// `Rotation.from_quat` (used by rotorpy) this always yields an orthonormal matrix.
#[inline(always)]
pub(crate) fn rotation_of(q: &Quaternion<f64>) -> Matrix3<f64> {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let s = 1.0 / (w * w + x * x + y * y + z * z);
    let (xx, yy, zz) = (x * x, y * y, z * z);
    let (ww, xy, xz, yz) = (w * w, x * y, x * z, y * z);
    let (wx, wy, wz) = (w * x, w * y, w * z);
    Matrix3::new(
        (ww + xx - yy - zz) * s,
        2.0 * (xy - wz) * s,
        2.0 * (xz + wy) * s,
        2.0 * (xy + wz) * s,
        (ww - xx + yy - zz) * s,
        2.0 * (yz - wx) * s,
        2.0 * (xz - wy) * s,
        2.0 * (yz + wx) * s,
        (ww - xx - yy + zz) * s,
    )
}

/// Reciprocals of the vehicle's constants, computed once per step so the four derivative
/// evaluations of RK4 multiply instead of divide.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Reciprocals {
    /// Inverse inertia, or NaN everywhere if singular (an unvalidated vehicle then diverges
    /// visibly instead of panicking).
    pub inverse_inertia: Matrix3<f64>,
    /// 1 / mass.
    pub inverse_mass: f64,
    /// 1 / motor time constant.
    pub inverse_time_constant: f64,
}

impl Reciprocals {
    #[inline]
    pub(crate) fn of(vehicle: &Vehicle) -> Self {
        Reciprocals {
            inverse_inertia: vehicle
                .inertia
                .try_inverse()
                .unwrap_or_else(|| Matrix3::from_element(f64::NAN)),
            inverse_mass: 1.0 / vehicle.mass,
            inverse_time_constant: 1.0 / vehicle.motor_time_constant,
        }
    }
}

/// The derivative with everything precomputed that does not change within a step: the
/// (possibly non-unit) quaternion, the reciprocals and the already clamped command.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn derivative_raw(
    vehicle: &Vehicle,
    reciprocals: &Reciprocals,
    velocity: &Vector3<f64>,
    attitude: &Quaternion<f64>,
    rates: &Vector3<f64>,
    rotors: &Vector4<f64>,
    command: &Vector4<f64>,
    env: &Environment,
) -> StateDerivative {
    let rotation = rotation_of(attitude);
    let airspeed = rotation.tr_mul(&(velocity - env.wind));
    let (force, moment) = body_wrench(vehicle, rates, rotors, &airspeed);
    let mut acceleration = (rotation * force + env.external_force) * reciprocals.inverse_mass;
    acceleration.z -= vehicle.gravity;
    let gyroscopic = rates.cross(&(vehicle.inertia * rates));
    let half_rates = Quaternion::from_imag(0.5 * rates);
    StateDerivative {
        position: *velocity,
        velocity: acceleration,
        attitude: attitude * half_rates,
        body_rates: reciprocals.inverse_inertia * (moment - gyroscopic),
        rotor_speeds: (command - rotors) * reciprocals.inverse_time_constant,
    }
}

/// Time derivative of `state` under rotor command `command` (clamped to the speed limits) in
/// environment `env`. Pure: no allocation, no hidden state.
pub fn derivative(
    vehicle: &Vehicle,
    state: &State,
    command: &RotorCommand,
    env: &Environment,
) -> StateDerivative {
    derivative_raw(
        vehicle,
        &Reciprocals::of(vehicle),
        &state.velocity,
        state.attitude.quaternion(),
        &state.body_rates,
        &state.rotor_speeds,
        &command.clamped(vehicle),
        env,
    )
}
