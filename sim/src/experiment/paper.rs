//! The paper's two tables, reproduced on the `paper` vehicle.
//!
//! Protocol (the paper leaves these open; our choices):
//! - vehicle [`Vehicle::paper`] (8 kg, thrust-to-weight 3.5, the paper's linear drag);
//! - 100 runs a row; each run a random start in a 40 m x 40 m box at 12-20 m height, a goal
//!   [`PAPER_DISTANCE`] away in a direction uniform on the sphere, a minimum-jerk plan limited to
//!   2 m/s and 2 m/s^2, then 3 s of hold ([`MissionConfig::default`] for arrival and metrics);
//! - Table 1: the paper's wind force [`PaperForce`] of the row's newtons with its default
//!   profile (horizontal, random heading, 10 % gusts, 1 s onset), perfect sensors;
//! - Table 2: the same force at 10 N, and [`PaperNoise`] of the row's percentage (Gaussian,
//!   sigma = percent of 1 m, 1 m/s, 1 rad, 1 rad/s on position, velocity, attitude, body rates);
//! - the error is the paper's: path length until arrival minus the straight-line distance.

use rand::RngCore;
use rand_chacha::ChaCha8Rng;

use super::{
    fly_run, run_rows, AnyController, ExperimentError, MissionDraw, RowStats, RunJob, RunSetup,
};
use crate::environment::{PaperForce, PaperForceProfile};
use crate::lanes::LANE_COUNT;
use crate::mission::Flight;
use crate::mission::MissionConfig;
use crate::path::StraightLine;
use crate::sensor::{paper_noise_lanes, LaneSensor, PaperNoise, Perfect, Sensor};
use crate::{Measurement, SimError, State, Vehicle};

/// Start-goal distance of every run, m.
pub const PAPER_DISTANCE: f64 = 10.0;

/// Table 1 of the paper: wind force (N) and average error (m).
pub const PAPER_WIND: [(f64, f64); 10] = [
    (10.0, 0.026173),
    (20.0, 0.041306),
    (30.0, 0.055336),
    (40.0, 0.054169),
    (50.0, 0.062468),
    (60.0, 0.067190),
    (70.0, 0.082854),
    (80.0, 0.078457),
    (90.0, 0.074995),
    (100.0, 0.080620),
];

/// Table 2 of the paper: sensor noise (%) at 10 N and average error (m).
pub const PAPER_NOISE: [(f64, f64); 10] = [
    (1.0, 0.02233),
    (2.0, 0.05534),
    (3.0, 0.0834),
    (4.0, 0.09002),
    (5.0, 0.10424),
    (6.0, 0.1412),
    (7.0, 0.2344),
    (8.0, 0.4432),
    (9.0, 0.5512),
    (10.0, 0.6645),
];

/// Which of the paper's tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PaperTable {
    /// Table 1: wind force.
    Wind,
    /// Table 2: sensor noise at 10 N.
    Noise,
}

impl PaperTable {
    /// The paper's rows: (setting, average error).
    pub fn paper_rows(self) -> &'static [(f64, f64); 10] {
        match self {
            PaperTable::Wind => &PAPER_WIND,
            PaperTable::Noise => &PAPER_NOISE,
        }
    }
    /// Column heading of the setting.
    pub fn setting_name(self) -> &'static str {
        match self {
            PaperTable::Wind => "force (N)",
            PaperTable::Noise => "noise (%)",
        }
    }
    /// Short name for files.
    pub fn name(self) -> &'static str {
        match self {
            PaperTable::Wind => "wind",
            PaperTable::Noise => "noise",
        }
    }
    pub(crate) fn index(self) -> u64 {
        match self {
            PaperTable::Wind => 1,
            PaperTable::Noise => 2,
        }
    }
}

/// The mission draw of the paper protocol.
pub fn paper_draw() -> MissionDraw {
    MissionDraw {
        distance: PAPER_DISTANCE,
        half_width: 20.0,
        min_height: 12.0,
        max_height: 20.0,
        max_speed: 2.0,
        max_accel: 2.0,
    }
}

/// Perfect sensors or the paper's noise, as one type.
#[derive(Debug, Clone)]
pub enum PaperSensor {
    /// No noise.
    Perfect(Perfect),
    /// The paper's percentage noise.
    Noise(Box<PaperNoise>),
}

impl Sensor for PaperSensor {
    fn measure(&mut self, t: f64, truth: &State) -> Measurement {
        match self {
            PaperSensor::Perfect(s) => s.measure(t, truth),
            PaperSensor::Noise(s) => s.measure(t, truth),
        }
    }
    fn exact(&self) -> bool {
        matches!(self, PaperSensor::Perfect(_))
    }
    fn lanes<'a>(
        batch: &'a mut [Self; LANE_COUNT],
    ) -> Result<Box<dyn LaneSensor + 'a>, &'a mut [Self; LANE_COUNT]> {
        let position = |s: &PaperSensor| match s {
            PaperSensor::Noise(n) => Some(n.stream_position()),
            PaperSensor::Perfect(_) => None,
        };
        let first = position(&batch[0]);
        if first.is_none() || batch.iter().any(|s| position(s) != first) {
            return Err(batch);
        }
        use PaperSensor::Noise as N;
        match *batch {
            [N(ref mut a), N(ref mut b), N(ref mut c), N(ref mut d), N(ref mut e), N(ref mut f), N(ref mut g), N(ref mut h)] => {
                Ok(paper_noise_lanes(
                    [a, b, c, d, e, f, g, h].map(|n| &mut **n),
                ))
            }
            _ => Err(batch),
        }
    }
}

/// One row of a reproduced table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PaperRow {
    /// The row's setting (N or %).
    pub setting: f64,
    /// The paper's average error, m.
    pub paper: f64,
    /// The steady wind speed whose drag equals the row's force on this vehicle, m/s (Table 1).
    pub wind_speed: Option<f64>,
    /// Our results per controller, in the order of [`PaperResult::controllers`].
    pub ours: Vec<RowStats>,
    /// The same results under each controller's name.
    pub by_controller: std::collections::BTreeMap<&'static str, RowStats>,
}

/// A reproduced table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PaperResult {
    /// Which table.
    pub table: PaperTable,
    /// Vehicle name.
    pub vehicle: String,
    /// Runs per row.
    pub runs: usize,
    /// Experiment seed.
    pub seed: u64,
    /// Controller names, in column order.
    pub controllers: Vec<&'static str>,
    /// How missions were drawn.
    pub draw: MissionDraw,
    /// The rows.
    pub rows: Vec<PaperRow>,
    /// Simulated seconds flown, all runs of all controllers (each flight to its own end).
    pub simulated_seconds: f64,
}

/// The disturbance and sensor of one run of `table`'s row `row`, drawn from the run's stream.
pub fn paper_run_setup(
    table: PaperTable,
    row: usize,
    rng: &mut ChaCha8Rng,
) -> Result<RunSetup<PaperForce, PaperSensor>, SimError> {
    let (setting, _) = table.paper_rows()[row.min(9)];
    let (d_seed, s_seed) = (rng.next_u64(), rng.next_u64());
    Ok(match table {
        PaperTable::Wind => RunSetup {
            disturbance: PaperForce::new(setting, PaperForceProfile::default(), d_seed)?,
            sensor: PaperSensor::Perfect(Perfect),
        },
        PaperTable::Noise => RunSetup {
            disturbance: PaperForce::new(10.0, PaperForceProfile::default(), d_seed)?,
            sensor: PaperSensor::Noise(Box::new(PaperNoise::new(setting, s_seed)?)),
        },
    })
}

/// Flies (and records every `record_every` s) run `run` of row `row` of `table` exactly as the
/// table flies it: for plotting one flight of a table.
pub fn fly_paper_run(
    table: PaperTable,
    controller: &mut AnyController,
    row: usize,
    run: usize,
    seed: u64,
    config: &MissionConfig,
) -> Result<(StraightLine, Flight), ExperimentError> {
    let job = RunJob {
        seed,
        table: table.index(),
        row,
        run,
    };
    let setup = |row: usize, rng: &mut ChaCha8Rng| paper_run_setup(table, row, rng);
    fly_run(
        &Vehicle::paper(),
        &paper_draw(),
        config,
        controller,
        job,
        &setup,
    )
}

/// Runs one of the paper's tables with `runs` runs a row (the paper: 100) for each controller
/// (built for [`Vehicle::paper`]).
pub fn run_paper_table(
    table: PaperTable,
    controllers: &[AnyController],
    runs: usize,
    seed: u64,
    config: &MissionConfig,
) -> Result<PaperResult, ExperimentError> {
    let vehicle = Vehicle::paper();
    let draw = paper_draw();
    let settings = table.paper_rows();
    let results = run_rows(
        &vehicle,
        &draw,
        config,
        controllers,
        settings.len(),
        runs,
        seed,
        table.index(),
        |row, rng: &mut ChaCha8Rng| paper_run_setup(table, row, rng),
    )?;
    let names: Vec<&'static str> = controllers.iter().map(|c| c.kind().name()).collect();
    let simulated_seconds = results
        .iter()
        .flatten()
        .flatten()
        .map(|r| r.metrics.flight_time)
        .sum();
    let rows = settings
        .iter()
        .zip(results)
        .map(|(&(setting, paper), per_controller)| {
            let ours: Vec<RowStats> = per_controller
                .iter()
                .map(|runs| RowStats::of(runs))
                .collect();
            PaperRow {
                setting,
                paper,
                wind_speed: (table == PaperTable::Wind)
                    .then(|| vehicle.wind_speed_for_force(setting)),
                by_controller: names.iter().copied().zip(ours.iter().copied()).collect(),
                ours,
            }
        })
        .collect();
    Ok(PaperResult {
        table,
        vehicle: vehicle.name.clone(),
        runs,
        seed,
        controllers: names,
        draw,
        rows,
        simulated_seconds,
    })
}
