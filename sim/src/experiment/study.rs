//! The realistic study: the Hummingbird under Dryden turbulence with motion-capture noise,
//! fuzzy against PID, at mean wind speeds 0-10 m/s.
//!
//! Each run: a random start in a 10 m x 10 m box at 3-6 m height, a goal [`STUDY_DISTANCE`]
//! away in a direction uniform on the sphere, a minimum-jerk plan limited to 2 m/s and 3 m/s^2,
//! then 3 s of hold; mean wind horizontal with a heading uniform per run, Dryden turbulence
//! (MIL-F-8785C low-altitude scales at the start height) on top; [`MotionCapture::LAB`] noise.
//! The comparison metric is the RMS cross-track deviation.

use nalgebra::Vector3;
use rand::{Rng, RngCore};
use rand_chacha::ChaCha8Rng;

use super::{
    fly_run, run_rows, AnyController, ExperimentError, MissionDraw, RowStats, RunJob, RunSetup,
};
use crate::environment::Dryden;
use crate::mission::{Flight, MissionConfig};
use crate::path::StraightLine;
use crate::sensor::MotionCapture;
use crate::{SimError, Vehicle};

/// The study's table index in the run seeds (the paper's tables are 1 and 2).
const STUDY_TABLE: u64 = 3;

/// Start-goal distance, m.
pub const STUDY_DISTANCE: f64 = 5.0;

/// Mean wind speeds of the study, m/s.
pub const STUDY_WINDS: [f64; 6] = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0];

/// The mission draw of the study.
pub fn study_draw() -> MissionDraw {
    MissionDraw {
        distance: STUDY_DISTANCE,
        half_width: 5.0,
        min_height: STUDY_DISTANCE + 3.0,
        max_height: STUDY_DISTANCE + 6.0,
        max_speed: 2.0,
        max_accel: 3.0,
    }
}

/// One wind speed of the study.
#[derive(Debug, Clone, serde::Serialize)]
pub struct StudyRow {
    /// Mean wind speed, m/s.
    pub wind: f64,
    /// Results per controller, in the order of [`StudyResult::controllers`].
    pub ours: Vec<RowStats>,
}

/// The study's results.
#[derive(Debug, Clone, serde::Serialize)]
pub struct StudyResult {
    /// Vehicle name.
    pub vehicle: String,
    /// Runs per wind speed.
    pub runs: usize,
    /// Experiment seed.
    pub seed: u64,
    /// Controller names, in column order.
    pub controllers: Vec<&'static str>,
    /// How missions were drawn.
    pub draw: MissionDraw,
    /// The rows.
    pub rows: Vec<StudyRow>,
}

/// A run's disturbance and sensor at mean wind `wind` (m/s), from the run's random stream.
pub(crate) fn study_run_setup(
    wind: f64,
    draw: &MissionDraw,
    rng: &mut ChaCha8Rng,
) -> Result<RunSetup<Dryden, MotionCapture>, SimError> {
    let heading: f64 = rng.random_range(0.0..std::f64::consts::TAU);
    let mean = Vector3::new(heading.cos(), heading.sin(), 0.0) * wind;
    let (d_seed, s_seed) = (rng.next_u64(), rng.next_u64());
    let altitude = 0.5 * (draw.min_height + draw.max_height);
    Ok(RunSetup {
        disturbance: Dryden::new(mean, altitude, d_seed)?,
        sensor: MotionCapture::lab(s_seed),
    })
}

/// Flies (and records every `record_every` s, as `config` says) run `run` at wind index `row`
/// of `winds` exactly as [`run_study`] flies it: for looking at one flight of the study.
#[allow(clippy::too_many_arguments)]
pub fn fly_study_run(
    vehicle: &Vehicle,
    controller: &mut AnyController,
    winds: &[f64],
    row: usize,
    run: usize,
    seed: u64,
    config: &MissionConfig,
) -> Result<(StraightLine, Flight), ExperimentError> {
    let draw = study_draw();
    let job = RunJob {
        seed,
        table: STUDY_TABLE,
        row,
        run,
    };
    let setup = |row: usize, rng: &mut ChaCha8Rng| study_run_setup(winds[row], &draw, rng);
    fly_run(vehicle, &draw, config, controller, job, &setup)
}

/// Runs the study with `runs` runs per wind speed for each controller on `vehicle`.
pub fn run_study(
    vehicle: &Vehicle,
    controllers: &[AnyController],
    winds: &[f64],
    runs: usize,
    seed: u64,
    config: &MissionConfig,
) -> Result<StudyResult, ExperimentError> {
    vehicle.validate()?;
    let draw = study_draw();
    let results = run_rows(
        vehicle,
        &draw,
        config,
        controllers,
        winds.len(),
        runs,
        seed,
        STUDY_TABLE,
        |row, rng: &mut ChaCha8Rng| study_run_setup(winds[row], &draw, rng),
    )?;
    Ok(StudyResult {
        vehicle: vehicle.name.clone(),
        runs,
        seed,
        controllers: controllers.iter().map(|c| c.kind().name()).collect(),
        draw,
        rows: winds
            .iter()
            .zip(results)
            .map(|(&wind, per)| StudyRow {
                wind,
                ours: per.iter().map(|r| RowStats::of(r)).collect(),
            })
            .collect(),
    })
}
