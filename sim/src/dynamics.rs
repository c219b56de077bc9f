//! The equations of motion: a pure function from state, rotor command and environment to the
//! state's time derivative, matching rotorpy 3.0.0's `Multirotor._s_dot_fn` and
//! `compute_body_wrench` (`vehicles/multirotor.py`; see /work/notes/rotorpy-model.md).

use nalgebra::{Matrix3, Quaternion, Scalar, Vector3, Vector4};

use crate::environment::Environment;
use crate::lanes::{Gather, Lanes, Real, LANE_COUNT};
use crate::state::{State, StateDerivative};
use crate::vehicle::{DragModel, Vehicle};

/// Commanded rotor speeds, rad/s, in the vehicle's rotor order. The dynamics clamp them to
/// `[rotor_speed_min, rotor_speed_max]`; the motors then follow with a first-order lag.
/// `T` is `f64` for one flight or [`Lanes`] for a batch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorCommand<T: Scalar = f64>(pub Vector4<T>);

impl RotorCommand {
    /// The same speed on all four rotors.
    pub fn uniform(speed: f64) -> Self {
        RotorCommand(Vector4::repeat(speed))
    }
}

impl<T: Real> RotorCommand<T> {
    /// This command clamped to the vehicle's speed limits (NaN stays NaN, so divergence shows).
    #[inline(always)]
    pub fn clamped(&self, vehicle: &Vehicle) -> Vector4<T> {
        self.clamped_to(
            T::all(vehicle.rotor_speed_min),
            T::all(vehicle.rotor_speed_max),
        )
    }

    /// This command clamped to `[min, max]`, as [`RotorCommand::clamped`].
    #[inline(always)]
    pub(crate) fn clamped_to(&self, min: T, max: T) -> Vector4<T> {
        // Comparisons and per-lane selects, not min/max (which drop a NaN) or clamp (which
        // panics on bad limits): below min gives min, else above max gives max, else w.
        self.0
            .map(|w| min.select(w.simd_lt(min), max.select(w.simd_gt(max), w)))
    }
}

impl Gather for RotorCommand<Lanes> {
    type Single = RotorCommand;
    #[inline]
    fn gather(items: &[RotorCommand; LANE_COUNT]) -> Self {
        RotorCommand(Vector4::gather(&std::array::from_fn(|i| items[i].0)))
    }
    #[inline]
    fn lane(&self, i: usize) -> RotorCommand {
        RotorCommand(self.0.lane(i))
    }
}

/// `v` in every lane.
#[inline(always)]
fn splat3<T: Real>(v: &Vector3<f64>) -> Vector3<T> {
    Vector3::new(T::all(v.x), T::all(v.y), T::all(v.z))
}

/// Total force and moment on the body from rotors and air, both in the body frame
/// (gravity and the external force excluded), for body rates `rates`, actual rotor speeds
/// `rotors` and body-frame airspeed `airspeed` (= R^T (v - wind)).
#[inline(always)]
pub fn body_wrench<T: Real>(
    vehicle: &Vehicle,
    rates: &Vector3<T>,
    rotors: &Vector4<T>,
    airspeed: &Vector3<T>,
) -> (Vector3<T>, Vector3<T>) {
    let c = StepConstants::of(vehicle);
    match c.aero & Aero::DRAG {
        Aero::NONE => wrench::<T, { Aero::NONE }>(&c, rates, rotors, airspeed),
        Aero::LINEAR => wrench::<T, { Aero::LINEAR }>(&c, rates, rotors, airspeed),
        Aero::PLANAR => wrench::<T, { Aero::PLANAR }>(&c, rates, rotors, airspeed),
        _ => wrench::<T, { Aero::GENERAL }>(&c, rates, rotors, airspeed),
    }
}

/// Runs `$body` with the const `$k` set to the run-time kind `$kind` (one of the eight
/// [`Aero`] kinds), so the code is compiled once per kind.
macro_rules! with_aero {
    ($kind:expr, $k:ident => $body:expr) => {
        match $kind {
            0 => {
                const $k: u8 = 0;
                $body
            }
            1 => {
                const $k: u8 = 1;
                $body
            }
            2 => {
                const $k: u8 = 2;
                $body
            }
            3 => {
                const $k: u8 = 3;
                $body
            }
            4 => {
                const $k: u8 = 4;
                $body
            }
            5 => {
                const $k: u8 = 5;
                $body
            }
            6 => {
                const $k: u8 = 6;
                $body
            }
            _ => {
                const $k: u8 = 7;
                $body
            }
        }
    };
}
pub(crate) use with_aero;

/// Which body-wrench code a vehicle takes. Decided once per step and passed as a const
/// generic, so the four derivative evaluations of RK4 run without branches between them.
pub(crate) struct Aero;

impl Aero {
    /// [`DragModel::None`]: thrust and reaction torque only.
    pub(crate) const NONE: u8 = 0;
    /// [`DragModel::Linear`].
    pub(crate) const LINEAR: u8 = 1;
    /// [`DragModel::Rotorpy`] with every hub in the body x-y plane and k_flap = 0 (all
    /// presets): a third of the rotor products are known zeros (same arithmetic otherwise).
    pub(crate) const PLANAR: u8 = 2;
    /// [`DragModel::Rotorpy`], any hub heights and k_flap.
    pub(crate) const GENERAL: u8 = 3;
    /// The bits above that name the drag model.
    pub(crate) const DRAG: u8 = 3;
    /// Added to the drag kind when the inertia is diagonal (every preset): the inertia products
    /// are then three multiplications instead of a matrix product.
    pub(crate) const DIAGONAL: u8 = 4;

    fn of(vehicle: &Vehicle) -> u8 {
        let j = &vehicle.inertia;
        let diagonal = [j.m12, j.m13, j.m21, j.m23, j.m31, j.m32]
            .iter()
            .all(|x| *x == 0.0);
        Aero::drag_of(vehicle) | if diagonal { Aero::DIAGONAL } else { 0 }
    }

    fn drag_of(vehicle: &Vehicle) -> u8 {
        match vehicle.drag {
            DragModel::None => Aero::NONE,
            DragModel::Linear { .. } => Aero::LINEAR,
            DragModel::Rotorpy { k_flap, .. } => {
                if vehicle.rotor_positions.iter().all(|r| r.z == 0.0) && k_flap == 0.0 {
                    Aero::PLANAR
                } else {
                    Aero::GENERAL
                }
            }
        }
    }
}

/// Everything about the vehicle the dynamics use, computed once in `f64` (per flight, by
/// [`crate::integrate::Stepper`]) and splatted to every lane: reciprocals (so the four derivative evaluations multiply instead of divide),
/// the rotor geometry and the drag model's coefficients (zero where the model has none).
#[derive(Clone, Copy, Debug)]
pub(crate) struct StepConstants<T: Scalar> {
    /// The inertia.
    pub inertia: Matrix3<T>,
    /// Inverse inertia, or NaN everywhere if singular (an unvalidated vehicle then diverges
    /// visibly instead of panicking).
    pub inverse_inertia: Matrix3<T>,
    /// 1 / mass.
    pub inverse_mass: T,
    /// 1 / motor time constant.
    pub inverse_time_constant: T,
    /// Gravitational acceleration.
    pub gravity: T,
    /// Thrust coefficient.
    k_eta: T,
    /// Hub positions by axis.
    rotor_x: [T; 4],
    rotor_y: [T; 4],
    rotor_z: [T; 4],
    /// direction_i * k_m (one f64 product, as the scalar code always computed it).
    reaction: [T; 4],
    /// (J_z - J_y) / J_x, (J_x - J_z) / J_y, (J_y - J_x) / J_z: the gyroscopic term of a
    /// diagonal inertia, `J^-1 (w x J w)`, per product of the other two rates.
    gyroscopic: Vector3<T>,
    /// rotorpy drag: parasitic coefficients, -k_d, k_z, k_h, k_flap.
    parasitic: Vector3<T>,
    minus_k_d: T,
    k_z: T,
    k_h: T,
    k_flap: T,
    /// Linear drag: K_v and K_w.
    translational: Vector3<T>,
    rotational: Vector3<T>,
    /// Linear drag as `K_v = k_x I + (k_y - k_x) e2 e2^T + (k_z - k_x) e3 e3^T`: the extra
    /// coefficients along body y and z, and whether the one along y is zero (a vehicle
    /// symmetric about z, as every preset; then body y's direction is not needed).
    translational_extra: (T, T),
    axial: bool,
    /// The lowest rotor speed the command is clamped to.
    pub speed_min: T,
    /// The highest rotor speed the command is clamped to.
    pub speed_max: T,
    /// One of the [`Aero`] kinds.
    pub aero: u8,
}

impl<T: Real> StepConstants<T> {
    #[inline(always)]
    pub(crate) fn of(vehicle: &Vehicle) -> Self {
        let inverse_inertia = vehicle
            .inertia
            .try_inverse()
            .unwrap_or_else(|| Matrix3::from_element(f64::NAN));
        let p = &vehicle.rotor_positions;
        let (mut parasitic, mut rotorpy, mut translational, mut rotational) = (
            Vector3::zeros(),
            [0.0; 4],
            Vector3::zeros(),
            Vector3::zeros(),
        );
        match vehicle.drag {
            DragModel::Rotorpy {
                parasitic: c_d,
                k_d,
                k_z,
                k_h,
                k_flap,
            } => (parasitic, rotorpy) = (c_d, [-k_d, k_z, k_h, k_flap]),
            DragModel::Linear {
                translational: k_v,
                rotational: k_w,
            } => (translational, rotational) = (k_v, k_w),
            DragModel::None => {}
        }
        let constants = StepConstants {
            inertia: vehicle.inertia.map(T::all),
            inverse_inertia: inverse_inertia.map(T::all),
            inverse_mass: T::all(1.0 / vehicle.mass),
            inverse_time_constant: T::all(1.0 / vehicle.motor_time_constant),
            gravity: T::all(vehicle.gravity),
            k_eta: T::all(vehicle.k_eta),
            rotor_x: std::array::from_fn(|i| T::all(p[i].x)),
            rotor_y: std::array::from_fn(|i| T::all(p[i].y)),
            rotor_z: std::array::from_fn(|i| T::all(p[i].z)),
            reaction: std::array::from_fn(|i| T::all(vehicle.rotor_directions[i] * vehicle.k_m)),
            gyroscopic: {
                let j = vehicle.inertia.diagonal();
                splat3(&Vector3::new(
                    (j.z - j.y) / j.x,
                    (j.x - j.z) / j.y,
                    (j.y - j.x) / j.z,
                ))
            },
            parasitic: splat3(&parasitic),
            minus_k_d: T::all(rotorpy[0]),
            k_z: T::all(rotorpy[1]),
            k_h: T::all(rotorpy[2]),
            k_flap: T::all(rotorpy[3]),
            translational: splat3(&translational),
            rotational: splat3(&rotational),
            translational_extra: (
                T::all(translational.y - translational.x),
                T::all(translational.z - translational.x),
            ),
            axial: translational.y == translational.x,
            speed_min: T::all(vehicle.rotor_speed_min),
            speed_max: T::all(vehicle.rotor_speed_max),
            aero: Aero::of(vehicle),
        };
        if T::LANES > 1 {
            // Seeing eight copies of one scalar, LLVM's SLP vectoriser packs e.g. the four
            // rotors into a register instead of the eight lanes, and shuffles between the two
            // layouts; hidden behind a barrier the constants are plain lane vectors. For f64,
            // packing the rotors is what we want, so the values stay visible.
            std::hint::black_box(constants)
        } else {
            constants
        }
    }
}

/// [`body_wrench`] for the vehicle whose constants are `c`, of kind `AERO` (`c.aero`).
#[inline(always)]
fn wrench<T: Real, const AERO: u8>(
    c: &StepConstants<T>,
    rates: &Vector3<T>,
    rotors: &Vector4<T>,
    airspeed: &Vector3<T>,
) -> (Vector3<T>, Vector3<T>) {
    if AERO & Aero::DRAG == Aero::PLANAR || AERO & Aero::DRAG == Aero::GENERAL {
        let (mut force, moment) = if AERO & Aero::DRAG == Aero::GENERAL {
            rotor_forces::<T, true>(c, rates, rotors, airspeed)
        } else {
            rotor_forces::<T, false>(c, rates, rotors, airspeed)
        };
        force -= c.parasitic.component_mul(airspeed) * airspeed.norm();
        (force, moment)
    } else if AERO & Aero::DRAG == Aero::LINEAR {
        let (mut force, mut moment) = thrust_only(c, rotors);
        force -= c.translational.component_mul(airspeed);
        moment -= c.rotational.component_mul(rates);
        (force, moment)
    } else {
        thrust_only(c, rotors)
    }
}

/// rotorpy's per-rotor forces and moments (thrust with translational lift, rotor drag,
/// flapping, reaction torque), summed. With `GENERAL = false` hub heights and k_flap are
/// taken as zero, which the caller has checked.
#[inline(always)]
fn rotor_forces<T: Real, const GENERAL: bool>(
    c: &StepConstants<T>,
    w: &Vector3<T>,
    rotors: &Vector4<T>,
    a: &Vector3<T>,
) -> (Vector3<T>, Vector3<T>) {
    let (k_eta, minus_k_d, k_z, k_h, k_flap) = (c.k_eta, c.minus_k_d, c.k_z, c.k_h, c.k_flap);
    let zero = T::all(0.0);
    let (mut f, mut m) = ([zero; 3], [zero; 3]);
    for i in 0..4 {
        let (rx, ry, rz) = (c.rotor_x[i], c.rotor_y[i], c.rotor_z[i]);
        // Airspeed at the hub, u = v_a + omega x r, which is what the rotor sees.
        let (mut ux, mut uy) = (a.x - w.z * ry, a.y + w.z * rx);
        let uz = a.z + (w.x * ry - w.y * rx);
        if GENERAL {
            ux += w.y * rz;
            uy -= w.x * rz;
        }
        let s = rotors[i];
        let thrust = k_eta * s * s + k_h * (ux * ux + uy * uy);
        let (fx, fy, fz) = (
            minus_k_d * s * ux,
            minus_k_d * s * uy,
            thrust - k_z * s * uz,
        );
        f[0] += fx;
        f[1] += fy;
        f[2] += fz;
        // r x f_hub and the reaction torque.
        let reaction = c.reaction[i];
        m[0] += ry * fz;
        m[1] -= rx * fz;
        m[2] += rx * fy - ry * fx + reaction * s * s;
        if GENERAL {
            // The hub height's share of r x f, and the flapping moment -k_flap s (u x e_z).
            m[0] -= rz * fy + k_flap * s * uy;
            m[1] += rz * fx + k_flap * s * ux;
        }
    }
    (
        Vector3::new(f[0], f[1], f[2]),
        Vector3::new(m[0], m[1], m[2]),
    )
}

/// Thrust along body z and the moments of thrust and reaction torque, without air effects.
#[inline(always)]
fn thrust_only<T: Real>(c: &StepConstants<T>, rotors: &Vector4<T>) -> (Vector3<T>, Vector3<T>) {
    let zero = T::all(0.0);
    let (mut force, mut moment) = (Vector3::repeat(zero), Vector3::repeat(zero));
    let k_eta = c.k_eta;
    for i in 0..4 {
        let w2 = rotors[i] * rotors[i];
        let thrust = k_eta * w2;
        force.z += thrust;
        // r x (0, 0, T) = (r_y T, -r_x T, 0)
        moment.x += c.rotor_y[i] * thrust;
        moment.y -= c.rotor_x[i] * thrust;
        moment.z += c.reaction[i] * w2;
    }
    (force, moment)
}

// The small products below are written out because nalgebra's generic versions are not inlined
// into the SIMD builds of the lane step (they ran as out-of-line baseline calls). Each performs
// exactly nalgebra's operations in nalgebra's order (gemv column by column, `dot` as
// (a + b) + c, the Hamilton product term by term), so f64 results are unchanged bit for bit.

/// `m v`, as nalgebra's gemv: ((m_i0 v_0 + m_i1 v_1) + m_i2 v_2).
#[inline(always)]
fn times<T: Real>(m: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    let row = |i| m[(i, 0)] * v.x + m[(i, 1)] * v.y + m[(i, 2)] * v.z;
    Vector3::new(row(0), row(1), row(2))
}

/// `m^T v`, as nalgebra's `tr_mul`: the dot product of column i with v.
#[inline(always)]
fn transposed_times<T: Real>(m: &Matrix3<T>, v: &Vector3<T>) -> Vector3<T> {
    let column = |i| m[(0, i)] * v.x + m[(1, i)] * v.y + m[(2, i)] * v.z;
    Vector3::new(column(0), column(1), column(2))
}

/// `a . b`, as nalgebra's `dot`: (a_x b_x + a_y b_y) + a_z b_z.
#[inline(always)]
fn dot<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> T {
    a.x * b.x + a.y * b.y + a.z * b.z
}

/// `a x b`, as nalgebra's `cross`.
#[inline(always)]
fn cross<T: Real>(a: &Vector3<T>, b: &Vector3<T>) -> Vector3<T> {
    Vector3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}

/// `q (0, v)`: the Hamilton product with a pure quaternion.
#[inline(always)]
fn times_pure<T: Real>(q: &Quaternion<T>, v: &Vector3<T>) -> Quaternion<T> {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    Quaternion::new(
        -(x * v.x + y * v.y + z * v.z),
        w * v.x + y * v.z - z * v.y,
        w * v.y - x * v.z + z * v.x,
        w * v.z + x * v.y - y * v.x,
    )
}

/// Rotation matrix of `q / |q|` without a square root: the homogeneous form divided by |q|^2.
/// Inside an RK4 step the quaternion drifts slightly off unit length; like scipy's
/// `Rotation.from_quat` (used by rotorpy) this always yields an orthonormal matrix.
#[inline(always)]
pub(crate) fn rotation_of<T: Real>(q: &Quaternion<T>) -> Matrix3<T> {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let (one, two) = (T::all(1.0), T::all(2.0));
    let s = one / (w * w + x * x + y * y + z * z);
    let (xx, yy, zz) = (x * x, y * y, z * z);
    let (ww, xy, xz, yz) = (w * w, x * y, x * z, y * z);
    let (wx, wy, wz) = (w * x, w * y, w * z);
    Matrix3::new(
        (ww + xx - yy - zz) * s,
        two * (xy - wz) * s,
        two * (xz + wy) * s,
        two * (xy + wz) * s,
        (ww - xx + yy - zz) * s,
        two * (yz - wx) * s,
        two * (xz - wy) * s,
        two * (yz + wx) * s,
        (ww - xx - yy + zz) * s,
    )
}

/// Force in the world frame and moment in the body frame under the paper's linear drag,
/// without the rotation matrix: the thrust acts along body z (`b3`), and the drag
/// `-R K_v R^T u` of the airspeed `u` is `-(k_x u + (k_y - k_x)(b2 . u) b2 + (k_z - k_x)(b3 . u) b3)`
/// since `R R^T = I`. Half the operations of rotating the airspeed in and the force out; equal
/// to [`wrench`]'s result up to rounding.
#[inline(always)]
fn linear_drag_world<T: Real>(
    c: &StepConstants<T>,
    q: &Quaternion<T>,
    velocity: &Vector3<T>,
    rates: &Vector3<T>,
    rotors: &Vector4<T>,
    wind: &Vector3<T>,
) -> (Vector3<T>, Vector3<T>) {
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    // Columns of the rotation matrix of q / |q| (see `rotation_of`), in the form
    // `1 - 2 s (..)` on the diagonal.
    let two_s = T::all(2.0) / (w * w + x * x + y * y + z * z);
    let one = T::one();
    let b3 = Vector3::new(
        two_s * (x * z + w * y),
        two_s * (y * z - w * x),
        one - two_s * (x * x + y * y),
    );
    let u = velocity - wind;
    let (k_y, k_z) = c.translational_extra;
    let mut drag = u * c.translational.x + b3 * (k_z * dot(&b3, &u));
    if !c.axial {
        let b2 = Vector3::new(
            two_s * (x * y - w * z),
            one - two_s * (x * x + z * z),
            two_s * (y * z + w * x),
        );
        drag += b2 * (k_y * dot(&b2, &u));
    }
    let (thrust, mut moment) = thrust_only(c, rotors);
    moment -= c.rotational.component_mul(rates);
    (b3 * thrust.z - drag, moment)
}

/// The derivative with everything precomputed that does not change within a step: the
/// (possibly non-unit) quaternion, the reciprocals and the already clamped command.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn derivative_raw<T: Real, const AERO: u8>(
    constants: &StepConstants<T>,
    velocity: &Vector3<T>,
    attitude: &Quaternion<T>,
    rates: &Vector3<T>,
    rotors: &Vector4<T>,
    command: &Vector4<T>,
    env: &Environment<T>,
) -> StateDerivative<T> {
    let (world_force, moment) = if AERO & Aero::DRAG == Aero::LINEAR {
        linear_drag_world(constants, attitude, velocity, rates, rotors, &env.wind)
    } else {
        let rotation = rotation_of(attitude);
        let airspeed = transposed_times(&rotation, &(velocity - env.wind));
        let (force, moment) = wrench::<T, AERO>(constants, rates, rotors, &airspeed);
        (times(&rotation, &force), moment)
    };
    let mut acceleration = (world_force + env.external_force) * constants.inverse_mass;
    acceleration.z -= constants.gravity;
    let angular = if AERO & Aero::DIAGONAL != 0 {
        // J^-1 (M - w x J w), per axis: M_x / J_x - (J_z - J_y) / J_x w_y w_z, and so on.
        let (w, g) = (rates, &constants.gyroscopic);
        let inverse = &constants.inverse_inertia;
        Vector3::new(
            inverse.m11 * moment.x - g.x * (w.y * w.z),
            inverse.m22 * moment.y - g.y * (w.z * w.x),
            inverse.m33 * moment.z - g.z * (w.x * w.y),
        )
    } else {
        let gyroscopic = cross(rates, &times(&constants.inertia, rates));
        times(&constants.inverse_inertia, &(moment - gyroscopic))
    };
    StateDerivative {
        position: *velocity,
        velocity: acceleration,
        attitude: times_pure(attitude, &(rates * T::all(0.5))),
        body_rates: angular,
        rotor_speeds: (command - rotors) * constants.inverse_time_constant,
    }
}

/// Time derivative of `state` under rotor command `command` (clamped to the speed limits) in
/// environment `env`. Pure: no allocation, no hidden state. `T` is `f64` or [`Lanes`].
pub fn derivative<T: Real>(
    vehicle: &Vehicle,
    state: &State<T>,
    command: &RotorCommand<T>,
    env: &Environment<T>,
) -> StateDerivative<T> {
    let c = StepConstants::of(vehicle);
    let (v, q, w, r) = (
        &state.velocity,
        state.attitude.quaternion(),
        &state.body_rates,
        &state.rotor_speeds,
    );
    let command = command.clamped(vehicle);
    with_aero!(c.aero, K => derivative_raw::<T, K>(&c, v, q, w, r, &command, env))
}
