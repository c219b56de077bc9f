//! Fixed-step classical Runge-Kutta 4 with the quaternion renormalised after each step.

use nalgebra::{Quaternion, Scalar, Vector3, Vector4};

use crate::dynamics::{derivative_raw, with_aero, RotorCommand, StepConstants};
use crate::environment::Environment;
pub use crate::lanes::LaneLevel;
use crate::lanes::{normalized, Lanes, Real};
use crate::state::{State, StateDerivative};
use crate::vehicle::Vehicle;

/// The default physics step, s (1 kHz).
pub const DEFAULT_DT: f64 = 0.001;

/// A state whose quaternion may be off unit length: the RK4 stages.
#[derive(Clone, Copy)]
struct Stage<T: Scalar> {
    position: Vector3<T>,
    velocity: Vector3<T>,
    attitude: Quaternion<T>,
    rates: Vector3<T>,
    rotors: Vector4<T>,
}

impl<T: Real> Stage<T> {
    #[inline(always)]
    fn advanced(&self, d: &StateDerivative<T>, h: T) -> Stage<T> {
        Stage {
            position: self.position + d.position * h,
            velocity: self.velocity + d.velocity * h,
            attitude: self.attitude + d.attitude * h,
            rates: self.rates + d.body_rates * h,
            rotors: self.rotors + d.rotor_speeds * h,
        }
    }
}

/// A vehicle prepared for RK4 steps: the reciprocals, inverse inertia, rotor geometry, drag
/// coefficients and speed limits every step uses, computed once instead of once a step (for a
/// batch that was a sixth of the step's time). `T` is `f64` for one flight or [`Lanes`] for a
/// batch; [`rk4_step`] and [`rk4_step_lanes`] prepare one for a single step.
#[derive(Clone, Copy, Debug)]
pub struct Stepper<T: Scalar = f64> {
    constants: StepConstants<T>,
}

impl<T: Real> Stepper<T> {
    /// The stepper of `vehicle` (not validated: a singular inertia gives NaN derivatives, so an
    /// invalid vehicle diverges visibly instead of panicking).
    pub fn new(vehicle: &Vehicle) -> Self {
        Stepper {
            constants: StepConstants::of(vehicle),
        }
    }
}

impl Stepper {
    /// One RK4 step; see [`rk4_step`].
    #[inline]
    pub fn step(&self, state: &State, command: &RotorCommand, env: &Environment, dt: f64) -> State {
        #[cfg(target_arch = "x86_64")]
        {
            if LaneLevel::selected() != LaneLevel::Baseline {
                // SAFETY: the selected level is supported, and both wide levels include AVX2.
                return unsafe { rk4_step_avx2(&self.constants, state, command, env, dt) };
            }
        }
        rk4_step_generic(&self.constants, state, command, env, dt, Inline)
    }
}

/// One RK4 step of length `dt` (s, > 0; the mission and replay loops validate it) with the
/// command and environment held constant over the step (zero-order hold, as rotorpy's `step`).
/// The command is clamped to the speed limits once, and the quaternion is renormalised at the end.
///
/// On x86-64 CPUs with AVX2 the same code runs compiled for AVX2 (wider registers, three-operand
/// instructions; about a quarter fewer instructions). Rust never fuses or reorders floating-point
/// operations, so both builds give bit-identical results ([`rk4_step_baseline`] is the other one).
/// A loop over many steps should prepare a [`Stepper`] once instead.
pub fn rk4_step(
    vehicle: &Vehicle,
    state: &State,
    command: &RotorCommand,
    env: &Environment,
    dt: f64,
) -> State {
    Stepper::<f64>::new(vehicle).step(state, command, env, dt)
}

/// [`rk4_step`] compiled with AVX2 enabled.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn rk4_step_avx2(
    constants: &StepConstants<f64>,
    state: &State,
    command: &RotorCommand,
    env: &Environment,
    dt: f64,
) -> State {
    rk4_step_generic(constants, state, command, env, dt, Inline)
}

/// [`rk4_step`] compiled for the baseline target only (no AVX2 dispatch); bit-identical to it.
#[inline(always)]
pub fn rk4_step_baseline(
    vehicle: &Vehicle,
    state: &State,
    command: &RotorCommand,
    env: &Environment,
    dt: f64,
) -> State {
    rk4_step_generic(&StepConstants::of(vehicle), state, command, env, dt, Inline)
}

/// How the RK4 stages evaluate the derivative: inline, or (for lanes) as a call to a function
/// compiled on its own for the step's instruction set. A whole inlined lane step is one basic
/// block of thousands of scalar operations that LLVM's SLP vectoriser must pack into vectors;
/// for AVX2 (two registers a value) it packs one evaluation per function better.
trait Evaluate<T: Real>: Copy {
    fn derivative<const AERO: u8>(
        self,
        constants: &StepConstants<T>,
        stage: &Stage<T>,
        command: &Vector4<T>,
        env: &Environment<T>,
    ) -> StateDerivative<T>;

    /// The derivative at `y0 + h k` (the stage is formed where the derivative is taken).
    #[inline(always)]
    fn derivative_at<const AERO: u8>(
        self,
        constants: &StepConstants<T>,
        y0: &Stage<T>,
        k: &StateDerivative<T>,
        h: T,
        command: &Vector4<T>,
        env: &Environment<T>,
    ) -> StateDerivative<T> {
        self.derivative::<AERO>(constants, &y0.advanced(k, h), command, env)
    }
}

/// Evaluate inline (the scalar step: small enough, and a call would cost more than it saves).
#[derive(Clone, Copy)]
struct Inline;

impl<T: Real> Evaluate<T> for Inline {
    #[inline(always)]
    fn derivative<const AERO: u8>(
        self,
        constants: &StepConstants<T>,
        s: &Stage<T>,
        command: &Vector4<T>,
        env: &Environment<T>,
    ) -> StateDerivative<T> {
        derivative_raw::<T, AERO>(
            constants,
            &s.velocity,
            &s.attitude,
            &s.rates,
            &s.rotors,
            command,
            env,
        )
    }
}

/// Defines a unit type that evaluates lane derivatives in a separate function compiled with
/// `$feature`; it may only be used where the CPU is known to have the feature.
macro_rules! lane_evaluator {
    ($name:ident, $function:ident, $function_at:ident, $feature:literal) => {
        #[cfg(target_arch = "x86_64")]
        #[derive(Clone, Copy)]
        struct $name;

        #[cfg(target_arch = "x86_64")]
        impl Evaluate<Lanes> for $name {
            #[inline(always)]
            fn derivative<const AERO: u8>(
                self,
                constants: &StepConstants<Lanes>,
                stage: &Stage<Lanes>,
                command: &Vector4<Lanes>,
                env: &Environment<Lanes>,
            ) -> StateDerivative<Lanes> {
                // SAFETY: values of this type exist only inside functions compiled with (and
                // dispatched to after detecting) the same feature.
                unsafe { $function::<AERO>(constants, stage, command, env) }
            }

            #[inline(always)]
            fn derivative_at<const AERO: u8>(
                self,
                constants: &StepConstants<Lanes>,
                y0: &Stage<Lanes>,
                k: &StateDerivative<Lanes>,
                h: Lanes,
                command: &Vector4<Lanes>,
                env: &Environment<Lanes>,
            ) -> StateDerivative<Lanes> {
                // SAFETY: as above.
                unsafe { $function_at::<AERO>(constants, y0, k, h, command, env) }
            }
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $feature)]
        #[inline(never)]
        unsafe fn $function_at<const AERO: u8>(
            constants: &StepConstants<Lanes>,
            y0: &Stage<Lanes>,
            k: &StateDerivative<Lanes>,
            h: Lanes,
            command: &Vector4<Lanes>,
            env: &Environment<Lanes>,
        ) -> StateDerivative<Lanes> {
            Inline.derivative::<AERO>(constants, &y0.advanced(k, h), command, env)
        }

        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $feature)]
        #[inline(never)]
        unsafe fn $function<const AERO: u8>(
            constants: &StepConstants<Lanes>,
            stage: &Stage<Lanes>,
            command: &Vector4<Lanes>,
            env: &Environment<Lanes>,
        ) -> StateDerivative<Lanes> {
            Inline.derivative::<AERO>(constants, stage, command, env)
        }
    };
}

lane_evaluator!(Avx2Calls, derivative_avx2, derivative_at_avx2, "avx2");

/// The RK4 step for one flight (`f64`) or a batch ([`Lanes`]); step constants are computed in
/// `f64` and splatted, so every lane performs exactly the scalar step's operations.
#[inline(always)]
fn rk4_step_generic<T: Real, E: Evaluate<T>>(
    constants: &StepConstants<T>,
    state: &State<T>,
    command: &RotorCommand<T>,
    env: &Environment<T>,
    dt: f64,
    evaluate: E,
) -> State<T> {
    let command = command.clamped_to(constants.speed_min, constants.speed_max);
    with_aero!(constants.aero, K => rk4::<T, K, E>(constants, state, &command, env, dt, evaluate))
}

/// The RK4 step proper, for one drag-model kind.
#[inline(always)]
fn rk4<T: Real, const AERO: u8, E: Evaluate<T>>(
    constants: &StepConstants<T>,
    state: &State<T>,
    command: &Vector4<T>,
    env: &Environment<T>,
    dt: f64,
    evaluate: E,
) -> State<T> {
    let f = |s: &Stage<T>| evaluate.derivative::<AERO>(constants, s, command, env);
    let y0 = Stage {
        position: state.position,
        velocity: state.velocity,
        attitude: *state.attitude.quaternion(),
        rates: state.body_rates,
        rotors: state.rotor_speeds,
    };
    let k1 = f(&y0);
    let (half_dt, two) = (T::all(0.5 * dt), T::all(2.0));
    let at = |k: &StateDerivative<T>, h: T| {
        evaluate.derivative_at::<AERO>(constants, &y0, k, h, command, env)
    };
    let k2 = at(&k1, half_dt);
    let k3 = at(&k2, half_dt);
    let k4 = at(&k3, T::all(dt));
    let sixth = T::all(dt / 6.0);
    // y1 = y0 + dt/6 (k1 + 2 k2 + 2 k3 + k4), component by component.
    let attitude =
        y0.attitude + (k1.attitude + (k2.attitude + k3.attitude) * two + k4.attitude) * sixth;
    State {
        position: y0.position
            + (k1.position + (k2.position + k3.position) * two + k4.position) * sixth,
        velocity: y0.velocity
            + (k1.velocity + (k2.velocity + k3.velocity) * two + k4.velocity) * sixth,
        attitude: normalized(&attitude),
        body_rates: y0.rates
            + (k1.body_rates + (k2.body_rates + k3.body_rates) * two + k4.body_rates) * sixth,
        rotor_speeds: y0.rotors
            + (k1.rotor_speeds + (k2.rotor_speeds + k3.rotor_speeds) * two + k4.rotor_speeds)
                * sixth,
    }
}

/// Advances `state` by `steps` RK4 steps of `dt` with a constant command and environment.
pub fn rk4_steps(
    vehicle: &Vehicle,
    state: &State,
    command: &RotorCommand,
    env: &Environment,
    dt: f64,
    steps: usize,
) -> State {
    let stepper = Stepper::<f64>::new(vehicle);
    let mut s = *state;
    for _ in 0..steps {
        s = stepper.step(&s, command, env, dt);
    }
    s
}

impl Stepper<Lanes> {
    /// One RK4 step for [`crate::lanes::LANE_COUNT`] flights; see [`rk4_step_lanes`].
    #[inline]
    pub fn step(
        &self,
        state: &State<Lanes>,
        command: &RotorCommand<Lanes>,
        env: &Environment<Lanes>,
        dt: f64,
    ) -> State<Lanes> {
        // The selection is cached (an atomic load and a test), cheap beside the step.
        self.step_at(LaneLevel::selected(), state, command, env, dt)
            .expect("the selected level is supported")
    }

    /// [`Stepper::step`] on the given instruction set, or `None` when the CPU lacks it (for
    /// tests and benchmarks comparing the levels).
    #[doc(hidden)]
    #[inline]
    pub fn step_at(
        &self,
        level: LaneLevel,
        state: &State<Lanes>,
        command: &RotorCommand<Lanes>,
        env: &Environment<Lanes>,
        dt: f64,
    ) -> Option<State<Lanes>> {
        if !level.is_supported() {
            return None;
        }
        let c = &self.constants;
        Some(match level {
            // SAFETY: the CPU supports the level's features, checked just above.
            #[cfg(target_arch = "x86_64")]
            LaneLevel::Avx512 => unsafe { rk4_step_lanes_avx512(c, state, command, env, dt) },
            // SAFETY: as above.
            #[cfg(target_arch = "x86_64")]
            LaneLevel::Avx2 => unsafe { rk4_step_lanes_avx2(c, state, command, env, dt) },
            _ => rk4_step_lanes_baseline(c, state, command, env, dt),
        })
    }
}

/// One RK4 step of length `dt` for [`crate::lanes::LANE_COUNT`] flights of the same vehicle at
/// once: lane `i` of the result is bit-identical to [`rk4_step`] on lane `i`'s state, command
/// and environment. Runs on the widest instruction set the CPU has (AVX-512F, AVX2, baseline).
/// A loop over many steps should prepare a [`Stepper`] once instead.
pub fn rk4_step_lanes(
    vehicle: &Vehicle,
    state: &State<Lanes>,
    command: &RotorCommand<Lanes>,
    env: &Environment<Lanes>,
    dt: f64,
) -> State<Lanes> {
    Stepper::<Lanes>::new(vehicle).step(state, command, env, dt)
}

/// [`rk4_step_lanes`] on the given instruction set, or `None` when the CPU lacks it.
#[doc(hidden)]
pub fn rk4_step_lanes_at(
    level: LaneLevel,
    vehicle: &Vehicle,
    state: &State<Lanes>,
    command: &RotorCommand<Lanes>,
    env: &Environment<Lanes>,
    dt: f64,
) -> Option<State<Lanes>> {
    Stepper::<Lanes>::new(vehicle).step_at(level, state, command, env, dt)
}

/// The lane step compiled with AVX-512F enabled, its four derivatives inlined: with the
/// vehicle's constants read from the [`Stepper`] (LLVM cannot see their values, so it does not
/// pack them rotor by rotor) that is 3-4 % faster than calls; with AVX2's two registers per
/// value it is not, and the AVX2 step calls its derivatives.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq")]
unsafe fn rk4_step_lanes_avx512(
    constants: &StepConstants<Lanes>,
    state: &State<Lanes>,
    command: &RotorCommand<Lanes>,
    env: &Environment<Lanes>,
    dt: f64,
) -> State<Lanes> {
    rk4_step_generic(constants, state, command, env, dt, Inline)
}

/// The lane step compiled with AVX2 enabled (not FMA: Rust does not fuse anyway, and results
/// must match the other levels bit for bit).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn rk4_step_lanes_avx2(
    constants: &StepConstants<Lanes>,
    state: &State<Lanes>,
    command: &RotorCommand<Lanes>,
    env: &Environment<Lanes>,
    dt: f64,
) -> State<Lanes> {
    rk4_step_generic(constants, state, command, env, dt, Avx2Calls)
}

/// The lane step compiled for the baseline target.
#[inline(never)]
fn rk4_step_lanes_baseline(
    constants: &StepConstants<Lanes>,
    state: &State<Lanes>,
    command: &RotorCommand<Lanes>,
    env: &Environment<Lanes>,
    dt: f64,
) -> State<Lanes> {
    rk4_step_generic(constants, state, command, env, dt, Inline)
}
