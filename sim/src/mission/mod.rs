//! One flight: physics at a fixed step, the controller at its own rate with zero-order hold,
//! sensors between the two, and metrics on the true state.
//!
//! A flight lasts the planned duration plus [`MissionConfig::hold_time`]. Its metrics:
//! - **paper error** (the study's metric): the length of the path flown by the centre of mass
//!   from the start until *arrival*, plus the straight distance still to go at that instant
//!   (at most the arrival radius), minus the straight-line distance start-goal; by the triangle
//!   inequality it is never negative. Arrival is the first instant the vehicle is within
//!   [`MissionConfig::arrival_radius`] of the goal and slower than
//!   [`MissionConfig::arrival_speed`]; a flight that never arrives is reported as not arrived,
//!   and its paper error is over the whole flight (to its end point, plus the distance left);
//! - final position error (at the end of the hold), maximum and RMS (over time, whole flight)
//!   distance from the segment start-goal, overshoot (largest distance past the goal along the
//!   direction of travel), settling time (the last time the vehicle was farther than
//!   [`MissionConfig::settle_band`] from the goal);
//! - failures end the flight early: a non-finite state, the centre of mass below the ground
//!   (z < 0), or body z pointing below the horizon (tilt beyond 90 degrees).

mod run;

use nalgebra::Vector4;

use crate::control::{Controller, Reference};
use crate::lanes::{LaneLevel, Lanes, LANE_COUNT};
use crate::limits::{self, OutOfRange};
use crate::path::StraightLine;
use crate::{Disturbance, Environment, Sensor, State, Vehicle};

/// Timing and arrival settings of a flight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MissionConfig {
    /// Physics step, s. Default 0.001 (1 kHz).
    pub dt: f64,
    /// Controller rate, Hz; the command is held between updates. Must divide the physics rate.
    /// Default 500.
    pub control_rate: f64,
    /// Time flown after the planned duration, s. Default 3.
    pub hold_time: f64,
    /// Arrival radius around the goal, m. Default 0.05.
    pub arrival_radius: f64,
    /// Arrival speed limit, m/s. Default 0.2.
    pub arrival_speed: f64,
    /// Settling band around the goal, m. Default 0.05.
    pub settle_band: f64,
    /// Record a trajectory sample every this many seconds (rounded to whole physics steps);
    /// `None` records nothing. Default `None`.
    pub record_every: Option<f64>,
}

impl Default for MissionConfig {
    fn default() -> Self {
        MissionConfig {
            dt: 0.001,
            control_rate: 500.0,
            hold_time: 3.0,
            arrival_radius: 0.05,
            arrival_speed: 0.2,
            settle_band: 0.05,
            record_every: None,
        }
    }
}

/// A configuration that cannot be flown.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MissionError {
    /// A setting is outside its range (see [`crate::limits`]): names it, the value and the limit.
    #[error("{0}")]
    Setting(#[from] OutOfRange),
    /// The controller could not be built for the vehicle.
    #[error("the controller cannot be built for vehicle `{0}` (singular rotor allocation)")]
    NoController(String),
}

/// Why a flight ended early.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Failure {
    /// The state became NaN or infinite.
    NonFinite {
        /// Time, s.
        t: f64,
    },
    /// The centre of mass went below z = 0.
    GroundStrike {
        /// Time, s.
        t: f64,
    },
    /// Body z pointed below the horizon.
    Flipped {
        /// Time, s.
        t: f64,
    },
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::NonFinite { t } => write!(f, "non-finite state at t = {t:.3} s"),
            Failure::GroundStrike { t } => write!(f, "ground strike at t = {t:.3} s"),
            Failure::Flipped { t } => write!(f, "tilt beyond 90 degrees at t = {t:.3} s"),
        }
    }
}

/// The metrics of one flight (true state).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// Path length flown until arrival (or the end), plus the distance still to go then, m.
    pub path_length: f64,
    /// Straight-line distance start-goal, m.
    pub distance: f64,
    /// The paper's error: `path_length - distance`, m.
    pub paper_error: f64,
    /// Arrival time, s, if the vehicle arrived.
    pub arrival_time: Option<f64>,
    /// Distance from the goal at the end of the flight, m.
    pub final_error: f64,
    /// Largest distance from the segment start-goal, m.
    pub max_cross_track: f64,
    /// RMS distance from the segment over the flight, m.
    pub rms_cross_track: f64,
    /// Largest distance past the goal along the direction of travel, m (0 if never past).
    pub overshoot: f64,
    /// Last time farther than the settling band from the goal, s; `None` if outside at the end.
    pub settling_time: Option<f64>,
    /// Time flown, s.
    pub flight_time: f64,
}

/// One recorded instant of a flight.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// True state.
    pub state: State,
    /// Reference position at that time, m.
    pub reference: Reference,
    /// Rotor command being held, rad/s.
    pub command: Vector4<f64>,
    /// Wind and external force acting over the step from `t` (for the last sample, over the
    /// step that ended at `t`).
    pub environment: Environment,
}

/// The result of a flight.
#[derive(Debug, Clone, PartialEq)]
pub struct Flight {
    /// Metrics on the true state (up to the failure, if any).
    pub metrics: Metrics,
    /// Why the flight ended early, if it did.
    pub failure: Option<Failure>,
    /// Recorded samples (empty unless [`MissionConfig::record_every`] is set).
    pub trajectory: Vec<Sample>,
}

impl MissionConfig {
    /// Checks the settings; returns the number of physics steps per control update.
    pub fn validate(&self) -> Result<usize, MissionError> {
        limits::within("dt", self.dt, limits::MIN_STEP, f64::MAX, "s")?;
        let per_control = limits::steps_per_control(self.control_rate, self.dt)?;
        limits::within(
            "hold_time",
            self.hold_time,
            0.0,
            limits::MAX_FLIGHT_TIME,
            "s",
        )?;
        for (name, value, unit) in [
            ("arrival_radius", self.arrival_radius, "m"),
            ("arrival_speed", self.arrival_speed, "m/s"),
            ("settle_band", self.settle_band, "m"),
        ] {
            limits::within(name, value, 0.0, f64::MAX, unit)?;
        }
        if let Some(every) = self.record_every {
            limits::within("record_every", every, 0.0, limits::MAX_FLIGHT_TIME, "s")?;
        }
        Ok(per_control)
    }

    /// [`validate`](Self::validate), and checks the step against the vehicle's fastest
    /// dynamics, the plan's ends against [`limits::MAX_DISTANCE`] and the flight's work
    /// (plan plus hold) against [`limits::MAX_FLIGHT_TIME`], steps and samples.
    pub fn validate_flight(
        &self,
        vehicle: &Vehicle,
        plan: &StraightLine,
    ) -> Result<usize, MissionError> {
        let per_control = self.validate()?;
        limits::step_for(self.dt, vehicle.motor_time_constant, &vehicle.name)?;
        limits::position("start", plan.start.into())?;
        limits::position("goal", plan.goal.into())?;
        let duration = plan.duration + self.hold_time;
        limits::work(
            "flight_time",
            duration,
            self.dt,
            ("record_every", self.record_every),
        )?;
        Ok(per_control)
    }
}

/// Flies `plan` from a hover at its start.
#[allow(clippy::too_many_arguments)]
pub fn fly<C, D, S>(
    vehicle: &Vehicle,
    plan: &StraightLine,
    controller: &mut C,
    disturbance: &mut D,
    sensor: &mut S,
    config: &MissionConfig,
) -> Result<Flight, MissionError>
where
    C: Controller + ?Sized,
    D: Disturbance + ?Sized,
    S: Sensor + ?Sized,
{
    let mut fleet = run::Single {
        plan,
        disturbance,
        sensor,
    };
    let [flight] = run::fly_lanes::<f64, _, _, 1>(vehicle, &mut fleet, controller, config)?;
    Ok(flight)
}

/// Flies [`LANE_COUNT`] missions at once, flight `i` with `plans[i]`, `disturbances[i]` and
/// `sensors[i]`, stepped together in SIMD lanes by a batch controller (for example
/// `FuzzyCascade::<Lanes>::fuzzy`). Each flight's result is bit-identical to flying it alone
/// with [`fly`]; a flight that fails or ends early waits, frozen, for the others (its
/// disturbance and sensor are still asked, so they end where the longest flight ends).
///
/// The loop runs compiled for AVX-512 or AVX2 when the CPU has them ([`LaneLevel::selected`]) (the lanes then fill one
/// or two vector registers); Rust neither fuses nor reorders floating-point operations, so the
/// results are the same bits on every path.
pub fn fly_batch<C, D, S>(
    vehicle: &Vehicle,
    plans: &[StraightLine; LANE_COUNT],
    controller: &mut C,
    disturbances: &mut [D; LANE_COUNT],
    sensors: &mut [S; LANE_COUNT],
    config: &MissionConfig,
) -> Result<[Flight; LANE_COUNT], MissionError>
where
    C: Controller<Lanes> + ?Sized,
    D: Disturbance,
    S: Sensor,
{
    let mut fleet = run::Batch::new(plans, disturbances, sensors);
    match LaneLevel::selected() {
        // SAFETY: `selected` only returns levels the CPU supports.
        #[cfg(target_arch = "x86_64")]
        LaneLevel::Avx512 => unsafe { fly_batch_avx512(vehicle, &mut fleet, controller, config) },
        // SAFETY: as above.
        #[cfg(target_arch = "x86_64")]
        LaneLevel::Avx2 => unsafe { fly_batch_avx2(vehicle, &mut fleet, controller, config) },
        _ => run::fly_lanes(vehicle, &mut fleet, controller, config),
    }
}

/// Defines the batch loop compiled for one instruction set. Not `lanes::on_widest`: through a
/// closure the loop reached its fleet and controller by one more indirection and ran 3-5 %
/// slower (`flight/fuzzy-batch8`).
macro_rules! batch_loop_for {
    ($name:ident, $feature:literal) => {
        #[doc = concat!("The batch loop compiled for ", $feature, ".")]
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $feature)]
        unsafe fn $name<C, D, S>(
            vehicle: &Vehicle,
            fleet: &mut run::Batch<'_, D, S>,
            controller: &mut C,
            config: &MissionConfig,
        ) -> Result<[Flight; LANE_COUNT], MissionError>
        where
            C: Controller<Lanes> + ?Sized,
            D: Disturbance,
            S: Sensor,
        {
            run::fly_lanes(vehicle, fleet, controller, config)
        }
    };
}

batch_loop_for!(fly_batch_avx512, "avx512f,avx512dq");
batch_loop_for!(fly_batch_avx2, "avx2");
