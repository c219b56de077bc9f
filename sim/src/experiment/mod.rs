//! Experiments: many seeded flights in parallel, summarised per row.
//!
//! Every run draws its own random numbers from a ChaCha8 stream seeded by
//! [`run_seed`]`(seed, table, row, run)`, and rows are collected in order, so a table is the
//! same bit for bit at any thread count. The fuzzy and PID columns fly the same missions
//! through the same disturbance and noise realisations (a paired comparison).

pub mod paper;
pub mod report;
pub mod study;
pub mod surfaces;

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::control::paper::paper_settings;
use crate::control::{
    CascadeLaws, CascadeSettings, Controller, ControllerKind, FuzzyCascade, FuzzyLaws,
    PaperFuzzyCascade, PaperLaws, PidCascade, PidLaws, Reference,
};
use crate::lanes::{Lanes, Real, LANE_COUNT};
use crate::mission::{fly, fly_batch, Failure, Flight, Metrics, MissionConfig, MissionError};
use crate::path::StraightLine;
use crate::{Disturbance, Measurement, RotorCommand, Sensor, SimError, Vehicle};

/// Why an experiment could not run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// The flight settings are invalid.
    #[error(transparent)]
    Mission(#[from] MissionError),
    /// A disturbance or sensor setting is invalid.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The thread pool could not be built.
    #[error("cannot start the thread pool: {0}")]
    Threads(String),
}

/// SplitMix64's finaliser: a bijective mix of 64 bits.
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The seed of one run, from the experiment seed, the table, the row and the run index.
pub fn run_seed(seed: u64, table: u64, row: u64, run: u64) -> u64 {
    // Each stage folds one coordinate into an already mixed state (not symmetric in the
    // coordinates, so (seed 2, table 0) and (seed 0, table 2) differ).
    let mut h = mix64(seed);
    for part in [table, row, run] {
        h = mix64(h ^ part.wrapping_mul(0x9e37_79b9_7f4a_7c15));
    }
    h
}

/// A unit vector uniformly distributed on the sphere.
fn random_direction(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    let z: f64 = rng.random_range(-1.0..=1.0);
    let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
    let r = (1.0 - z * z).sqrt();
    Vector3::new(r * phi.cos(), r * phi.sin(), z)
}

/// How missions are drawn: a start uniform in a box, a direction uniform on the sphere, a goal
/// at a fixed distance, and the speed limits of the minimum-jerk plan.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MissionDraw {
    /// Start-goal distance, m.
    pub distance: f64,
    /// Half-width of the start box in x and y, m.
    pub half_width: f64,
    /// Lowest start height, m; at least `distance` plus a margin so the goal is in the air.
    pub min_height: f64,
    /// Highest start height, m.
    pub max_height: f64,
    /// Speed limit of the plan, m/s.
    pub max_speed: f64,
    /// Acceleration limit of the plan, m/s^2.
    pub max_accel: f64,
}

impl MissionDraw {
    /// Draws one mission.
    pub fn draw(&self, rng: &mut ChaCha8Rng) -> StraightLine {
        let start = Vector3::new(
            rng.random_range(-self.half_width..=self.half_width),
            rng.random_range(-self.half_width..=self.half_width),
            rng.random_range(self.min_height..=self.max_height),
        );
        let goal = start + random_direction(rng) * self.distance;
        StraightLine::minimum_jerk(start, goal, self.max_speed, self.max_accel)
    }
}

/// One of the shipped controllers, chosen at run time; `T = Lanes` flies a batch.
#[derive(Debug, Clone)]
pub enum AnyController<T: Real = f64> {
    /// The paper-faithful fuzzy controller, or one of its ablation steps (which one is in
    /// the kind).
    PaperFuzzy(ControllerKind, PaperFuzzyCascade<T>),
    /// The fuzzy cascade, hand-written or tuned (which one is in the kind).
    Fuzzy(ControllerKind, FuzzyCascade<T>),
    /// The PID cascade, default or tuned gains (which one is in the kind).
    Pid(ControllerKind, PidCascade<T>),
}

impl<T: Real> AnyController<T>
where
    FuzzyLaws: CascadeLaws<T>,
    PaperLaws: CascadeLaws<T>,
{
    /// Which kind it is.
    pub fn kind(&self) -> ControllerKind {
        match self {
            AnyController::PaperFuzzy(kind, _) => *kind,
            AnyController::Fuzzy(kind, _) | AnyController::Pid(kind, _) => *kind,
        }
    }

    /// Each of `kinds` for `vehicle`, with default settings.
    pub fn build_all(
        kinds: &[ControllerKind],
        vehicle: &Vehicle,
    ) -> Result<Vec<Self>, MissionError> {
        kinds
            .iter()
            .map(|k| AnyController::new(*k, vehicle))
            .collect()
    }

    /// The controller `kind` for `vehicle`, with default settings.
    pub fn new(kind: ControllerKind, vehicle: &Vehicle) -> Result<Self, MissionError> {
        let paper = |settings: CascadeSettings| {
            PaperFuzzyCascade::new(vehicle, PaperLaws, settings)
                .map(|c| AnyController::PaperFuzzy(kind, c))
        };
        let built = match kind {
            ControllerKind::PaperFuzzy => paper(paper_settings()),
            ControllerKind::PaperFuzzyObserver => paper(CascadeSettings {
                disturbance_feedforward: true,
                ..paper_settings()
            }),
            ControllerKind::PaperFuzzyPlanned => paper(CascadeSettings {
                disturbance_feedforward: true,
                point_to_point: false,
                ..paper_settings()
            }),
            ControllerKind::Fuzzy => {
                FuzzyCascade::fuzzy(vehicle).map(|c| AnyController::Fuzzy(kind, c))
            }
            ControllerKind::FuzzyTuned => {
                FuzzyCascade::new(vehicle, FuzzyLaws::tuned(), CascadeSettings::default())
                    .map(|c| AnyController::Fuzzy(kind, c))
            }
            ControllerKind::Pid => PidCascade::pid(vehicle).map(|c| AnyController::Pid(kind, c)),
            ControllerKind::PidTuned => {
                PidCascade::new(vehicle, PidLaws::tuned(), CascadeSettings::default())
                    .map(|c| AnyController::Pid(kind, c))
            }
        };
        built.ok_or_else(|| MissionError::NoController(vehicle.name.clone()))
    }

    /// The same controller (laws and settings) for a batch of flights in lanes.
    pub fn for_lanes(&self, vehicle: &Vehicle) -> Result<AnyController<Lanes>, MissionError> {
        let built = match self {
            AnyController::PaperFuzzy(kind, c) => {
                PaperFuzzyCascade::<Lanes>::new(vehicle, *c.laws(), *c.settings())
                    .map(|c| AnyController::PaperFuzzy(*kind, c))
            }
            AnyController::Fuzzy(kind, c) => {
                FuzzyCascade::<Lanes>::new(vehicle, *c.laws(), *c.settings())
                    .map(|c| AnyController::Fuzzy(*kind, c))
            }
            AnyController::Pid(kind, c) => {
                PidCascade::<Lanes>::new(vehicle, *c.laws(), *c.settings())
                    .map(|c| AnyController::Pid(*kind, c))
            }
        };
        built.ok_or_else(|| MissionError::NoController(vehicle.name.clone()))
    }
}

impl<T: Real> Controller<T> for AnyController<T>
where
    FuzzyLaws: CascadeLaws<T>,
    PaperLaws: CascadeLaws<T>,
{
    fn reset(&mut self) {
        match self {
            AnyController::PaperFuzzy(_, c) => c.reset(),
            AnyController::Fuzzy(_, c) => c.reset(),
            AnyController::Pid(_, c) => c.reset(),
        }
    }
    #[inline(always)]
    fn command(&mut self, m: &Measurement<T>, r: &Reference<T>, dt: f64) -> RotorCommand<T> {
        match self {
            AnyController::PaperFuzzy(_, c) => c.command(m, r, dt),
            AnyController::Fuzzy(_, c) => c.command(m, r, dt),
            AnyController::Pid(_, c) => c.command(m, r, dt),
        }
    }
}

/// The outcome of one run, as kept in tables.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RunResult {
    /// The run's metrics.
    pub metrics: Metrics,
    /// Its failure, if any.
    pub failure: Option<Failure>,
}

impl From<&Flight> for RunResult {
    fn from(f: &Flight) -> Self {
        RunResult {
            metrics: f.metrics,
            failure: f.failure,
        }
    }
}

/// The summary of one row (one setting, one controller, many runs).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RowStats {
    /// Number of runs.
    pub runs: usize,
    /// Mean of the paper's error over the runs that did not fail, m.
    pub paper_error: f64,
    /// Standard deviation of the paper's error, m.
    pub paper_error_std: f64,
    /// Mean final position error, m.
    pub final_error: f64,
    /// Mean of each run's maximum cross-track deviation, m.
    pub max_cross_track: f64,
    /// Largest cross-track deviation of any run, m.
    pub worst_cross_track: f64,
    /// Mean of each run's RMS cross-track deviation, m.
    pub rms_cross_track: f64,
    /// Mean overshoot, m.
    pub overshoot: f64,
    /// Mean settling time of the runs that settled, s (NaN if none did).
    pub settling_time: f64,
    /// Runs that settled.
    pub settled: usize,
    /// Runs that did not arrive (but did not fail).
    pub not_arrived: usize,
    /// Runs that failed (NaN, ground strike, flip).
    pub failures: usize,
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 {
        f64::NAN
    } else {
        sum / n as f64
    }
}

impl RowStats {
    /// Summarises runs.
    pub fn of(runs: &[RunResult]) -> Self {
        let ok: Vec<&Metrics> = runs
            .iter()
            .filter(|r| r.failure.is_none())
            .map(|r| &r.metrics)
            .collect();
        let paper_error = mean(ok.iter().map(|m| m.paper_error));
        let var = mean(ok.iter().map(|m| (m.paper_error - paper_error).powi(2)));
        RowStats {
            runs: runs.len(),
            paper_error,
            paper_error_std: var.sqrt(),
            final_error: mean(ok.iter().map(|m| m.final_error)),
            max_cross_track: mean(ok.iter().map(|m| m.max_cross_track)),
            worst_cross_track: ok.iter().map(|m| m.max_cross_track).fold(0.0, f64::max),
            rms_cross_track: mean(ok.iter().map(|m| m.rms_cross_track)),
            overshoot: mean(ok.iter().map(|m| m.overshoot)),
            settling_time: mean(ok.iter().filter_map(|m| m.settling_time)),
            settled: ok.iter().filter(|m| m.settling_time.is_some()).count(),
            not_arrived: ok.iter().filter(|m| m.arrival_time.is_none()).count(),
            failures: runs.len() - ok.len(),
        }
    }
}

/// What one run of a row flies in: its disturbance and sensor, built from the run's seeds.
#[derive(Debug, Clone)]
pub struct RunSetup<D, S> {
    /// The disturbance.
    pub disturbance: D,
    /// The sensor.
    pub sensor: S,
}

/// The coordinates of one run in an experiment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunJob {
    /// Experiment seed.
    pub seed: u64,
    /// Table index.
    pub table: u64,
    /// Row index.
    pub row: usize,
    /// Run index within the row.
    pub run: usize,
}

/// Flies one run exactly as [`run_rows`] does (same mission, disturbance and noise), e.g. to
/// record and plot it. Returns the plan and the flight.
pub fn fly_run<D, S, F>(
    vehicle: &Vehicle,
    draw: &MissionDraw,
    config: &MissionConfig,
    controller: &mut AnyController,
    job: RunJob,
    setup: &F,
) -> Result<(StraightLine, Flight), ExperimentError>
where
    D: Disturbance,
    S: Sensor,
    F: Fn(usize, &mut ChaCha8Rng) -> Result<RunSetup<D, S>, SimError>,
{
    let (plan, mut parts) = draw_run(draw, job, setup)?;
    let flight = fly(
        vehicle,
        &plan,
        controller,
        &mut parts.disturbance,
        &mut parts.sensor,
        config,
    )?;
    Ok((plan, flight))
}

/// Flies `runs` runs of each row for each controller, in parallel, and returns the results as
/// `[row][controller][run]`. `setup(row, rng)` builds a run's disturbance and sensor from the
/// run's random stream (after the mission is drawn from it); missions come from `draw`.
#[allow(clippy::too_many_arguments)]
pub fn run_rows<D, S, F>(
    vehicle: &Vehicle,
    draw: &MissionDraw,
    config: &MissionConfig,
    controllers: &[AnyController],
    rows: usize,
    runs: usize,
    seed: u64,
    table: u64,
    setup: F,
) -> Result<Vec<Vec<Vec<RunResult>>>, ExperimentError>
where
    D: Disturbance,
    S: Sensor,
    F: Fn(usize, &mut ChaCha8Rng) -> Result<RunSetup<D, S>, SimError> + Sync,
{
    config.validate()?;
    let batch_controllers = controllers
        .iter()
        .map(|c| c.for_lanes(vehicle))
        .collect::<Result<Vec<_>, _>>()?;
    // Batches of LANE_COUNT runs of one controller (rows may share a batch); the last batch of
    // a controller is padded with copies of its last run, whose results are dropped.
    let batches: Vec<(usize, Vec<(usize, usize)>)> = (0..controllers.len())
        .flat_map(|c| {
            let runs: Vec<(usize, usize)> = (0..rows)
                .flat_map(|row| (0..runs).map(move |run| (row, run)))
                .collect();
            runs.chunks(LANE_COUNT)
                .map(|chunk| (c, chunk.to_vec()))
                .collect::<Vec<_>>()
        })
        .collect();
    let flown: Vec<Vec<RunResult>> = batches
        .par_iter()
        .map(|(c, chunk)| {
            let job = |i: usize| {
                let (row, run) = chunk[i.min(chunk.len() - 1)];
                RunJob {
                    seed,
                    table,
                    row,
                    run,
                }
            };
            let mut plans = Vec::with_capacity(LANE_COUNT);
            let (mut disturbances, mut sensors) = (Vec::new(), Vec::new());
            for i in 0..LANE_COUNT {
                let (plan, parts) = draw_run(draw, job(i), &setup)?;
                plans.push(plan);
                disturbances.push(parts.disturbance);
                sensors.push(parts.sensor);
            }
            let plans: [StraightLine; LANE_COUNT] = std::array::from_fn(|i| plans[i]);
            let (disturbances, sensors) = (as_lanes(&mut disturbances), as_lanes(&mut sensors));
            let mut controller = batch_controllers[*c].clone();
            let flights = fly_batch(
                vehicle,
                &plans,
                &mut controller,
                disturbances,
                sensors,
                config,
            )?;
            Ok(flights[..chunk.len()].iter().map(RunResult::from).collect())
        })
        .collect::<Result<_, ExperimentError>>()?;
    // `flown` is in (controller, row, run) order; the tables want [row][controller][run].
    let mut per_controller: Vec<std::vec::IntoIter<RunResult>> = Vec::new();
    let mut it = flown.into_iter().flatten();
    for _ in 0..controllers.len() {
        let all: Vec<RunResult> = it.by_ref().take(rows * runs).collect();
        per_controller.push(all.into_iter());
    }
    Ok((0..rows)
        .map(|_| {
            per_controller
                .iter_mut()
                .map(|c| c.by_ref().take(runs).collect())
                .collect()
        })
        .collect())
}

/// A batch's per-lane parts as the array `fly_batch` takes.
fn as_lanes<X>(parts: &mut [X]) -> &mut [X; LANE_COUNT] {
    parts.try_into().expect("one part a lane")
}

/// The plan and setup of one run, drawn from the run's random stream as [`fly_run`] does.
pub(crate) fn draw_run<D, S, F>(
    draw: &MissionDraw,
    job: RunJob,
    setup: &F,
) -> Result<(StraightLine, RunSetup<D, S>), ExperimentError>
where
    F: Fn(usize, &mut ChaCha8Rng) -> Result<RunSetup<D, S>, SimError>,
{
    let mut rng = ChaCha8Rng::seed_from_u64(run_seed(
        job.seed,
        job.table,
        job.row as u64,
        job.run as u64,
    ));
    let plan = draw.draw(&mut rng);
    let parts = setup(job.row, &mut rng)?;
    Ok((plan, parts))
}
