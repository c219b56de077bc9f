//! The mission loop, written once for one flight (`f64`) and for a batch in lanes ([`Lanes`]).
//!
//! Each lane runs exactly the scalar loop: where a single flight would stop (a failure, or the
//! end of its own plan) the lane is masked off and its state frozen, so every metric of lane `i`
//! is bit-identical to flying flight `i` alone.

use nalgebra::Vector3;
use simba::simd::SimdBool;

use super::{Failure, Flight, Metrics, MissionConfig, MissionError, Sample};
use crate::control::{Controller, Reference};
use crate::environment::LaneDisturbance;
use crate::integrate::Stepper;
use crate::lanes::{from_lanes, state_lane, vector_from_lanes, Gather, Lanes, Real, LANE_COUNT};
use crate::path::{Lines, StraightLine};
use crate::sensor::LaneSensor;
use crate::{Disturbance, Environment, Measurement, RotorCommand, Sensor, State, Vehicle};

/// The per-flight parts of a mission: plans, disturbances and sensors, one per lane.
pub(super) trait Fleet<T: Real> {
    /// The plan flown in lane `i`.
    fn plan(&self, i: usize) -> &StraightLine;
    /// Every lane's reference at `t`.
    fn reference(&self, t: f64) -> Reference<T>;
    /// Every lane's environment for the step starting at `t`.
    fn environment(&mut self, t: f64, state: &State<T>) -> Environment<T>;
    /// Every lane's measurement at `t`.
    fn measure(&mut self, t: f64, state: &State<T>) -> Measurement<T>;
}

/// One flight.
pub(super) struct Single<'a, D: ?Sized, S: ?Sized> {
    pub plan: &'a StraightLine,
    pub disturbance: &'a mut D,
    pub sensor: &'a mut S,
}

impl<D: Disturbance + ?Sized, S: Sensor + ?Sized> Fleet<f64> for Single<'_, D, S> {
    fn plan(&self, _: usize) -> &StraightLine {
        self.plan
    }
    fn reference(&self, t: f64) -> Reference {
        self.plan.reference(t)
    }
    fn environment(&mut self, t: f64, state: &State) -> Environment {
        self.disturbance.environment(t, state)
    }
    fn measure(&mut self, t: f64, state: &State) -> Measurement {
        self.sensor.measure(t, state)
    }
}

/// [`LANE_COUNT`] flights, flight `i` in lane `i`.
pub(super) struct Batch<'a, D, S> {
    pub plans: &'a [StraightLine; LANE_COUNT],
    pub lines: Lines<Lanes>,
    disturbances: Disturbances<'a, D>,
    sensors: Sensors<'a, S>,
}

/// Where a batch's environment comes from, cheapest first. (One per batch: the steady variant's
/// size costs nothing, and boxing it would cost a load a step.)
#[allow(clippy::large_enum_variant)]
enum Disturbances<'a, D> {
    /// Every lane's environment, gathered once: every disturbance is steady.
    Steady(Environment<Lanes>),
    /// The disturbances' own lane form ([`Disturbance::lanes`]).
    Lanes(Box<dyn LaneDisturbance + 'a>),
    /// Each flight's disturbance asked in turn.
    Each(&'a mut [D; LANE_COUNT]),
}

/// Where a batch's measurements come from, cheapest first.
enum Sensors<'a, S> {
    /// Every sensor is exact: the measurement is the state.
    Exact,
    /// The sensors' own lane form ([`Sensor::lanes`]).
    Lanes(Box<dyn LaneSensor + 'a>),
    /// Each flight's sensor asked in turn.
    Each(&'a mut [S; LANE_COUNT]),
}

impl<'a, D: Disturbance, S: Sensor> Batch<'a, D, S> {
    /// The batch flying `plans` with its disturbances and sensors.
    pub fn new(
        plans: &'a [StraightLine; LANE_COUNT],
        disturbances: &'a mut [D; LANE_COUNT],
        sensors: &'a mut [S; LANE_COUNT],
    ) -> Self {
        let steady: Option<Vec<Environment>> = disturbances.iter().map(|d| d.steady()).collect();
        let disturbances = match steady {
            Some(e) => Disturbances::Steady(Environment::gather(&std::array::from_fn(|i| e[i]))),
            None => match D::lanes(disturbances) {
                Ok(lanes) => Disturbances::Lanes(lanes),
                Err(each) => Disturbances::Each(each),
            },
        };
        let sensors = if sensors.iter().all(|s| s.exact()) {
            Sensors::Exact
        } else {
            match S::lanes(sensors) {
                Ok(lanes) => Sensors::Lanes(lanes),
                Err(each) => Sensors::Each(each),
            }
        };
        Batch {
            plans,
            lines: Lines::of(|i| plans[i]),
            disturbances,
            sensors,
        }
    }
}

impl<D: Disturbance, S: Sensor> Fleet<Lanes> for Batch<'_, D, S> {
    fn plan(&self, i: usize) -> &StraightLine {
        &self.plans[i]
    }
    #[inline(always)]
    fn reference(&self, t: f64) -> Reference<Lanes> {
        self.lines.reference(t)
    }
    #[inline(always)]
    fn environment(&mut self, t: f64, state: &State<Lanes>) -> Environment<Lanes> {
        match &mut self.disturbances {
            Disturbances::Steady(steady) => *steady,
            Disturbances::Lanes(lanes) => lanes.environment(t, state),
            Disturbances::Each(each) => Environment::gather(&std::array::from_fn(|i| {
                each[i].environment_lazy(t, &|| state.lane(i))
            })),
        }
    }
    #[inline(always)]
    fn measure(&mut self, t: f64, state: &State<Lanes>) -> Measurement<Lanes> {
        match &mut self.sensors {
            Sensors::Exact => Measurement {
                t,
                position: state.position,
                velocity: state.velocity,
                attitude: state.attitude,
                body_rates: state.body_rates,
            },
            Sensors::Lanes(lanes) => lanes.measure(t, state),
            Sensors::Each(each) => {
                Measurement::gather(&std::array::from_fn(|i| each[i].measure(t, &state.lane(i))))
            }
        }
    }
}

/// One physics step, for one flight or for lanes.
pub(super) trait Step: Real {
    /// [`Stepper::step`] on every lane.
    fn step(
        stepper: &Stepper<Self>,
        state: &State<Self>,
        command: &RotorCommand<Self>,
        env: &Environment<Self>,
        dt: f64,
    ) -> State<Self>;
}

impl Step for f64 {
    #[inline]
    fn step(stepper: &Stepper, s: &State, c: &RotorCommand, e: &Environment, dt: f64) -> State {
        stepper.step(s, c, e, dt)
    }
}

impl Step for Lanes {
    #[inline]
    fn step(
        stepper: &Stepper<Lanes>,
        s: &State<Lanes>,
        c: &RotorCommand<Lanes>,
        e: &Environment<Lanes>,
        dt: f64,
    ) -> State<Lanes> {
        stepper.step(s, c, e, dt)
    }
}

/// Where each lane's line runs, for the cross-track and overshoot metrics.
struct Segment<T: Real> {
    start: Vector3<T>,
    along: Vector3<T>,
    inverse_length_squared: T,
    degenerate: T::SimdBool,
    goal: Vector3<T>,
    direction: Vector3<T>,
}

impl<T: Real> Segment<T> {
    fn of(plan: impl Fn(usize) -> StraightLine) -> Self {
        let along: Vector3<T> = vector_from_lanes(|i| plan(i).goal - plan(i).start);
        let length_squared = along.norm_squared();
        Segment {
            start: vector_from_lanes(|i| plan(i).start),
            along,
            inverse_length_squared: T::one() / length_squared,
            degenerate: length_squared.simd_eq(T::zero()),
            goal: vector_from_lanes(|i| plan(i).goal),
            direction: vector_from_lanes(|i| plan(i).direction()),
        }
    }

    /// Squared distance of `p` from the segment (the loop takes square roots only where it
    /// needs a distance, not a comparison).
    #[inline(always)]
    fn cross_track_squared(&self, p: &Vector3<T>) -> T {
        let s = ((p - self.start).dot(&self.along) * self.inverse_length_squared)
            .simd_max(T::zero())
            .simd_min(T::one());
        let s = T::zero().select(self.degenerate, s);
        (p - (self.start + self.along * s)).norm_squared()
    }
}

/// Lane by lane `if mask { a } else { b }` on whole states.
#[inline(always)]
fn select_state<T: Real>(mask: T::SimdBool, a: &State<T>, b: &State<T>) -> State<T> {
    let pick = |x: T, y: T| x.select(mask, y);
    State {
        position: a.position.zip_map(&b.position, pick),
        velocity: a.velocity.zip_map(&b.velocity, pick),
        attitude: nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::from(
            a.attitude.coords.zip_map(&b.attitude.coords, pick),
        )),
        body_rates: a.body_rates.zip_map(&b.body_rates, pick),
        rotor_speeds: a.rotor_speeds.zip_map(&b.rotor_speeds, pick),
    }
}

/// Lanes whose state is finite in every component; a state
/// so large that its sum overflows (components beyond about 1e307) counts as diverged too.
#[inline(always)]
fn finite<T: Real>(s: &State<T>) -> T::SimdBool {
    // `x * 0` is 0 for finite `x` and NaN for NaN or infinity.
    let ok = |x: T| (x * T::zero()).simd_eq(T::zero());
    let (p, v, q, w, r) = (
        &s.position,
        &s.velocity,
        &s.attitude.coords,
        &s.body_rates,
        &s.rotor_speeds,
    );
    // One test on the sum instead of one per component: NaN and infinity propagate. Summed
    // as a tree, so the additions do not wait on each other.
    let (a, b) = ((p.x + p.y) + (p.z + v.x), (v.y + v.z) + (q.x + q.y));
    let (c, d) = ((q.z + q.w) + (w.x + w.y), (w.z + r.x) + (r.y + r.z));
    ok(((a + b) + (c + d)) + r.w)
}

/// Lanes set in `mask` (of the first `lanes`), as indices, visiting only the set bits: the
/// loop asks four times a step, and the mask is almost always empty.
#[inline(always)]
fn lanes_of(mask: u64, lanes: usize) -> impl Iterator<Item = usize> {
    let mut rest = if lanes >= 64 {
        mask
    } else {
        mask & ((1 << lanes) - 1)
    };
    std::iter::from_fn(move || {
        if rest == 0 {
            return None;
        }
        let i = rest.trailing_zeros() as usize;
        rest &= rest - 1;
        Some(i)
    })
}

/// Flies every lane of `fleet` from a hover at its plan's start. Always inlined, so that it is
/// compiled for the target features of its caller.
#[inline(always)]
pub(super) fn fly_lanes<T, C, F, const N: usize>(
    vehicle: &Vehicle,
    fleet: &mut F,
    controller: &mut C,
    config: &MissionConfig,
) -> Result<[Flight; N], MissionError>
where
    T: Step,
    C: Controller<T> + ?Sized,
    F: Fleet<T>,
{
    debug_assert_eq!(N, T::LANES);
    let plans: [StraightLine; N] = std::array::from_fn(|i| *fleet.plan(i));
    let mut per_control = config.validate()?;
    for plan in &plans {
        per_control = config.validate_flight(vehicle, plan)?;
    }
    let dt = config.dt;
    let control_dt = per_control as f64 * dt;
    let steps: [usize; N] =
        std::array::from_fn(|i| ((plans[i].duration + config.hold_time) / dt).round() as usize);
    let last_step: T = from_lanes(|i| steps[i] as f64);
    let longest = steps.iter().copied().max().unwrap_or(0);
    let record_every = config
        .record_every
        .map(|r| ((r / dt).round() as usize).max(1));
    let segment = Segment::<T>::of(|i| plans[i]);
    let stepper = Stepper::<T>::new(vehicle);

    controller.reset();
    let start: [State; N] = std::array::from_fn(|i| State::hover_at(vehicle, plans[i].start));
    let mut state = State {
        position: vector_from_lanes(|i| start[i].position),
        velocity: Vector3::zeros(),
        attitude: nalgebra::UnitQuaternion::identity(),
        body_rates: Vector3::zeros(),
        rotor_speeds: nalgebra::Vector4::repeat(T::all(vehicle.hover_rotor_speed())),
    };
    let mut command = RotorCommand(state.rotor_speeds);
    let mut trajectories: [Vec<Sample>; N] = std::array::from_fn(|_| Vec::new());
    let all = T::zero().simd_eq(T::zero());
    let mut active = all;
    let mut arrived = !all;
    let (mut path_length, mut max_cross_squared, mut sum_sq_cross) =
        (T::zero(), T::zero(), T::zero());
    let (mut overshoot, mut last_outside) = (T::zero(), T::zero());
    let (mut arrival_time, mut left_at_arrival) = (T::zero(), T::zero());
    let mut failures: [Option<Failure>; N] = [None; N];
    let mut ended_at = steps;
    let mut t = 0.0;
    let mut step = 0;

    while step < longest {
        if step % per_control == 0 {
            let measurement = fleet.measure(t, &state);
            command = controller.command(&measurement, &fleet.reference(t), control_dt);
        }
        let env = fleet.environment(t, &state);
        if let Some(every) = record_every {
            if step % every == 0 {
                for i in lanes_of(active.bitmask(), N) {
                    trajectories[i].push(sample(&state, &command, &env, &plans[i], t, i));
                }
            }
        }
        let next = T::step(&stepper, &state, &command, &env, dt);
        step += 1;
        t = step as f64 * dt;
        let was_active = active.bitmask();
        let ok = finite(&next);
        for i in lanes_of(was_active & !ok.bitmask(), N) {
            failures[i] = Some(Failure::NonFinite { t });
        }
        active = active & ok;
        let moved = (next.position - state.position).norm();
        path_length += moved.select(active & !arrived, T::zero());
        state = select_state(active, &next, &state);
        let p = state.position;
        let cross_squared = segment.cross_track_squared(&p);
        max_cross_squared = max_cross_squared
            .simd_max(cross_squared)
            .select(active, max_cross_squared);
        sum_sq_cross += cross_squared.select(active, T::zero());
        let past = (p - segment.goal).dot(&segment.direction);
        overshoot = overshoot.simd_max(past).select(active, overshoot);
        let to_goal_squared = (p - segment.goal).norm_squared();
        last_outside = T::all(t).select(
            active & to_goal_squared.simd_gt(T::all(config.settle_band.powi(2))),
            last_outside,
        );
        let arriving = active
            & !arrived
            & to_goal_squared.simd_le(T::all(config.arrival_radius.powi(2)))
            & state
                .velocity
                .norm_squared()
                .simd_le(T::all(config.arrival_speed.powi(2)));
        if arriving.any() {
            arrival_time = T::all(t).select(arriving, arrival_time);
            left_at_arrival = to_goal_squared
                .simd_sqrt()
                .select(arriving, left_at_arrival);
        }
        arrived = arrived | arriving;
        let grounded = active & p.z.simd_lt(T::zero());
        for i in lanes_of(grounded.bitmask(), N) {
            failures[i] = Some(Failure::GroundStrike { t });
        }
        active = active & !grounded;
        let q = state.attitude.coords;
        let flipped =
            active & (T::one() - T::all(2.0) * (q.x * q.x + q.y * q.y)).simd_lt(T::zero());
        for i in lanes_of(flipped.bitmask(), N) {
            failures[i] = Some(Failure::Flipped { t });
        }
        active = active & !flipped & T::all(step as f64).simd_lt(last_step);
        for i in lanes_of(was_active & !active.bitmask(), N) {
            ended_at[i] = step;
            if record_every.is_some() {
                // The environment of the step just flown: the next one is never asked for.
                trajectories[i].push(sample(&state, &command, &env, &plans[i], t, i));
            }
        }
        if active.none() {
            break;
        }
    }

    if record_every.is_some() {
        // Lanes that never left the loop (a plan of zero steps) end where they started.
        if active.any() {
            let env = fleet.environment(t, &state);
            for i in lanes_of(active.bitmask(), N) {
                trajectories[i].push(sample(&state, &command, &env, &plans[i], t, i));
            }
        }
    }
    let flights = std::array::from_fn(|i| {
        let plan = &plans[i];
        let end = state_lane(&state, i);
        let t = ended_at[i] as f64 * dt;
        let failure = failures[i];
        let trajectory = std::mem::take(&mut trajectories[i]);
        let final_error = (end.position - plan.goal).norm();
        let settling_time = if final_error > config.settle_band || failure.is_some() {
            None
        } else {
            Some(last_outside.extract(i))
        };
        let arrived = arrived.bitmask() >> i & 1 == 1;
        let distance = plan.length();
        let left = if arrived {
            left_at_arrival.extract(i)
        } else {
            final_error
        };
        let path_length = path_length.extract(i) + left;
        Flight {
            metrics: Metrics {
                path_length,
                distance,
                paper_error: path_length - distance,
                arrival_time: arrived.then(|| arrival_time.extract(i)),
                final_error,
                max_cross_track: max_cross_squared.extract(i).sqrt(),
                rms_cross_track: (sum_sq_cross.extract(i) / ended_at[i].max(1) as f64).sqrt(),
                overshoot: overshoot.extract(i),
                settling_time,
                flight_time: t,
            },
            failure,
            trajectory,
        }
    });
    Ok(flights)
}

/// Lane `i` of the flight at `t`, as a recorded sample.
fn sample<T: Real>(
    state: &State<T>,
    command: &RotorCommand<T>,
    env: &Environment<T>,
    plan: &StraightLine,
    t: f64,
    i: usize,
) -> Sample {
    Sample {
        t,
        state: state_lane(state, i),
        reference: plan.reference(t),
        command: command.0.map(|x| x.extract(i)),
        environment: Environment {
            wind: env.wind.map(|x| x.extract(i)),
            external_force: env.external_force.map(|x| x.extract(i)),
        },
    }
}
