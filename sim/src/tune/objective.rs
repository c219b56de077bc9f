//! What a tuning run minimises: the mean cost of a fixed set of training flights.
//!
//! Every candidate flies the same missions through the same wind and noise (common random
//! numbers: the runs are drawn once, and each candidate flies clones of them), so two
//! candidates differ only by their laws. Flights go in batches of [`LANE_COUNT`] over every
//! core, and costs are summed in mission order, so a score is the same bit for bit at any
//! thread count.
//!
//! A flight's cost is its metric (the paper's error for the paper's tables, the RMS cross-track
//! deviation for the study), plus [`NOT_ARRIVED_PENALTY`] of the mission's distance and the
//! distance still to go if it never arrived; a failed flight (NaN, ground strike, flip) costs
//! [`FAILURE_COST`] distances. Neither is ever left out of the mean.

use rayon::prelude::*;

use super::subject::Candidate;
use crate::control::{Cascade, CascadeLaws, CascadeSettings};
use crate::environment::{Dryden, PaperForce};
use crate::experiment::paper::{paper_draw, paper_run_setup, PaperSensor, PaperTable};
use crate::experiment::study::{study_draw, study_run_setup, STUDY_WINDS};
use crate::experiment::{draw_run, ExperimentError, MissionDraw, RunJob, RunSetup};
use crate::lanes::{Lanes, LANE_COUNT};
use crate::mission::{fly_batch, Flight, MissionConfig, MissionError};
use crate::path::StraightLine;
use crate::sensor::MotionCapture;
use crate::{Disturbance, Sensor, Vehicle};

/// A failed flight's cost, in mission distances.
pub const FAILURE_COST: f64 = 2.0;
/// The extra cost of a flight that never arrived, in mission distances.
pub const NOT_ARRIVED_PENALTY: f64 = 0.1;
/// Training runs' table indices are the experiments' plus this, so that no training mission
/// is ever one of a `quadsim paper` or `quadsim study` table, whatever its seed.
const TRAINING_TABLE_OFFSET: u64 = 100;
/// The study's table index (as `experiment::study` numbers it).
const STUDY_TABLE: u64 = 3;

/// One part of an objective.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Part {
    /// The paper's Table 1: wind force 10-100 N, the paper's error.
    PaperWind,
    /// The paper's Table 2: sensor noise 1-10 % at 10 N, the paper's error.
    PaperNoise,
    /// The realistic study: Dryden turbulence 0-10 m/s, RMS cross-track deviation.
    Study,
}

impl Part {
    /// All parts, in the order a mix lists them.
    pub const ALL: [Part; 3] = [Part::PaperWind, Part::PaperNoise, Part::Study];

    /// Its command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Part::PaperWind => "paper-wind",
            Part::PaperNoise => "paper-noise",
            Part::Study => "study",
        }
    }

    /// The metric a flight of it is judged by.
    pub fn metric_name(self) -> &'static str {
        match self {
            Part::PaperWind | Part::PaperNoise => "paper error (m)",
            Part::Study => "RMS cross-track (m)",
        }
    }

    fn rows(self) -> usize {
        match self {
            Part::PaperWind | Part::PaperNoise => 10,
            Part::Study => STUDY_WINDS.len(),
        }
    }
}

/// A tuning objective: parts with weights. One part alone is scored in its metric's metres;
/// a mix of several sums each part's score divided by the starting laws' score on it, so 1 is
/// where the run started.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Objective {
    /// The parts and their weights (positive).
    pub parts: Vec<(Part, f64)>,
}

impl Objective {
    /// The objective called `name`: a part's name, or `mix` (every part, weight 1).
    pub fn by_name(name: &str) -> Option<Objective> {
        if name == "mix" {
            return Some(Objective {
                parts: Part::ALL.iter().map(|&p| (p, 1.0)).collect(),
            });
        }
        Part::ALL
            .into_iter()
            .find(|p| p.name() == name)
            .map(|p| Objective {
                parts: vec![(p, 1.0)],
            })
    }

    /// The names [`Objective::by_name`] knows.
    pub const NAMES: [&'static str; 4] = ["paper-wind", "paper-noise", "study", "mix"];

    /// Whether the score is a ratio to the start (a mix) rather than metres.
    pub fn is_mix(&self) -> bool {
        self.parts.len() > 1
    }
}

/// The flights of one part, drawn once.
#[derive(Debug, Clone)]
enum Runs {
    Paper(Vec<(StraightLine, RunSetup<PaperForce, PaperSensor>)>),
    Study(Vec<(StraightLine, RunSetup<Dryden, MotionCapture>)>),
}

/// One part's missions, vehicle and weight.
#[derive(Debug, Clone)]
struct PartRuns {
    part: Part,
    weight: f64,
    vehicle: Vehicle,
    distance: f64,
    runs: Runs,
    /// What the part's score is divided by (1, or the start's score in a mix).
    scale: f64,
}

/// How one part went for one candidate.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PartScore {
    /// The part.
    pub part: Part,
    /// Mean cost over its flights (metric plus penalties), m.
    pub cost: f64,
    /// Mean metric over the flights that did not fail, m.
    pub metric: f64,
    /// Flights flown.
    pub flights: usize,
    /// Flights that failed.
    pub failures: usize,
    /// Flights that did not arrive (and did not fail).
    pub not_arrived: usize,
}

/// A candidate's score: the weighted sum of its parts' (scaled) costs, and each part.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Score {
    /// What the optimiser minimises.
    pub total: f64,
    /// Each part.
    pub parts: Vec<PartScore>,
}

/// The training (or any other) flights of an objective, and how to score a candidate on them.
#[derive(Debug, Clone)]
pub struct Evaluator {
    parts: Vec<PartRuns>,
    config: MissionConfig,
    settings: CascadeSettings,
}

impl Evaluator {
    /// The training flights of `objective`: `runs` a row of every table row it holds, drawn from
    /// `seed` with table indices no experiment uses.
    pub fn training(
        objective: &Objective,
        runs: usize,
        seed: u64,
    ) -> Result<Evaluator, ExperimentError> {
        let config = MissionConfig::default();
        config.validate()?;
        let parts = objective
            .parts
            .iter()
            .map(|&(part, weight)| draw_part(part, weight, runs, seed))
            .collect::<Result<_, _>>()?;
        Ok(Evaluator {
            parts,
            config,
            settings: CascadeSettings::default(),
        })
    }

    /// Flights one score flies.
    pub fn flights(&self) -> usize {
        self.parts.iter().map(|p| p.runs.len()).sum()
    }

    /// Divides each part's cost by `start`'s from now on (a mix is scored relative to where it
    /// started); a single part keeps its metres.
    pub fn scale_by(&mut self, start: &Score) {
        if self.parts.len() < 2 {
            return;
        }
        for (p, s) in self.parts.iter_mut().zip(&start.parts) {
            p.scale = if s.cost > 0.0 { s.cost } else { 1.0 };
        }
    }

    /// `score` with its total recomputed at the current scales (after [`Evaluator::scale_by`]).
    pub fn rescaled(&self, mut score: Score) -> Score {
        score.total = self
            .parts
            .iter()
            .zip(&score.parts)
            .map(|(p, s)| p.weight * s.cost / p.scale)
            .sum();
        score
    }

    /// Flies every training flight with `candidate` and scores it.
    pub fn score(&self, candidate: &Candidate) -> Result<Score, ExperimentError> {
        let mut parts = Vec::with_capacity(self.parts.len());
        let mut total = 0.0;
        for p in &self.parts {
            let flights = match &p.runs {
                Runs::Paper(runs) => {
                    fly_all(&p.vehicle, runs, candidate, &self.config, &self.settings)?
                }
                Runs::Study(runs) => {
                    fly_all(&p.vehicle, runs, candidate, &self.config, &self.settings)?
                }
            };
            let score = part_score(p.part, p.distance, &flights);
            total += p.weight * score.cost / p.scale;
            parts.push(score);
        }
        Ok(Score { total, parts })
    }
}

impl Runs {
    fn len(&self) -> usize {
        match self {
            Runs::Paper(r) => r.len(),
            Runs::Study(r) => r.len(),
        }
    }
}

/// Draws `runs` runs of every row of `part`.
fn draw_part(part: Part, weight: f64, runs: usize, seed: u64) -> Result<PartRuns, ExperimentError> {
    let jobs = |table: u64| {
        (0..part.rows()).flat_map(move |row| {
            (0..runs).map(move |run| RunJob {
                seed,
                table: table + TRAINING_TABLE_OFFSET,
                row,
                run,
            })
        })
    };
    let (vehicle, draw, runs): (Vehicle, MissionDraw, Runs) = match part {
        Part::PaperWind | Part::PaperNoise => {
            let table = if part == Part::PaperWind {
                PaperTable::Wind
            } else {
                PaperTable::Noise
            };
            let draw = paper_draw();
            let setup = |row: usize, rng: &mut _| paper_run_setup(table, row, rng);
            let drawn = jobs(table.index())
                .map(|job| draw_run(&draw, job, &setup))
                .collect::<Result<_, _>>()?;
            (Vehicle::paper(), draw, Runs::Paper(drawn))
        }
        Part::Study => {
            let draw = study_draw();
            let setup = |row: usize, rng: &mut _| study_run_setup(STUDY_WINDS[row], &draw, rng);
            let drawn = jobs(STUDY_TABLE)
                .map(|job| draw_run(&draw, job, &setup))
                .collect::<Result<_, _>>()?;
            (Vehicle::hummingbird(), draw, Runs::Study(drawn))
        }
    };
    Ok(PartRuns {
        part,
        weight,
        vehicle,
        distance: draw.distance,
        runs,
        scale: 1.0,
    })
}

/// Flies clones of `runs` with `candidate`, in batches over every core, in order.
fn fly_all<D, S>(
    vehicle: &Vehicle,
    runs: &[(StraightLine, RunSetup<D, S>)],
    candidate: &Candidate,
    config: &MissionConfig,
    settings: &CascadeSettings,
) -> Result<Vec<Flight>, ExperimentError>
where
    D: Disturbance + Clone + Send + Sync,
    S: Sensor + Clone + Send + Sync,
{
    let batches: Vec<Vec<Flight>> = runs
        .par_chunks(LANE_COUNT)
        .map(|chunk| {
            // A short last batch is padded with copies of its last run, whose flights are dropped.
            let run = |i: usize| &chunk[i.min(chunk.len() - 1)];
            let plans: [StraightLine; LANE_COUNT] = std::array::from_fn(|i| run(i).0);
            let mut disturbances: [D; LANE_COUNT] =
                std::array::from_fn(|i| run(i).1.disturbance.clone());
            let mut sensors: [S; LANE_COUNT] = std::array::from_fn(|i| run(i).1.sensor.clone());
            let (d, s) = (&mut disturbances, &mut sensors);
            let flights = match candidate {
                Candidate::Fuzzy(laws) => {
                    fly_cascade(*laws, vehicle, settings, &plans, d, s, config)?
                }
                Candidate::Pid(laws) => {
                    fly_cascade(*laws, vehicle, settings, &plans, d, s, config)?
                }
            };
            Ok(flights.into_iter().take(chunk.len()).collect())
        })
        .collect::<Result<_, ExperimentError>>()?;
    Ok(batches.into_iter().flatten().collect())
}

/// One batch flown by the cascade with `laws`.
fn fly_cascade<L, D, S>(
    laws: L,
    vehicle: &Vehicle,
    settings: &CascadeSettings,
    plans: &[StraightLine; LANE_COUNT],
    disturbances: &mut [D; LANE_COUNT],
    sensors: &mut [S; LANE_COUNT],
    config: &MissionConfig,
) -> Result<[Flight; LANE_COUNT], ExperimentError>
where
    L: CascadeLaws<Lanes>,
    D: Disturbance,
    S: Sensor,
{
    let mut controller = Cascade::<L, Lanes>::new(vehicle, laws, *settings)
        .ok_or_else(|| MissionError::NoController(vehicle.name.clone()))?;
    Ok(fly_batch(
        vehicle,
        plans,
        &mut controller,
        disturbances,
        sensors,
        config,
    )?)
}

/// The cost of one flight of `part` over a mission of `distance` (see the module doc).
pub fn flight_cost(part: Part, distance: f64, flight: &Flight) -> f64 {
    if flight.failure.is_some() {
        return FAILURE_COST * distance;
    }
    let m = &flight.metrics;
    let metric = match part {
        Part::PaperWind | Part::PaperNoise => m.paper_error,
        Part::Study => m.rms_cross_track,
    };
    let cost = match m.arrival_time {
        Some(_) => metric,
        None => metric + NOT_ARRIVED_PENALTY * distance + m.final_error,
    };
    // A metric that is not a number is a failure the flight did not report.
    if cost.is_finite() {
        cost
    } else {
        FAILURE_COST * distance
    }
}

fn part_score(part: Part, distance: f64, flights: &[Flight]) -> PartScore {
    let n = flights.len().max(1) as f64;
    let cost = flights
        .iter()
        .map(|f| flight_cost(part, distance, f))
        .sum::<f64>()
        / n;
    let ok: Vec<&Flight> = flights.iter().filter(|f| f.failure.is_none()).collect();
    let metric = ok
        .iter()
        .map(|f| match part {
            Part::PaperWind | Part::PaperNoise => f.metrics.paper_error,
            Part::Study => f.metrics.rms_cross_track,
        })
        .sum::<f64>()
        / ok.len().max(1) as f64;
    PartScore {
        part,
        cost,
        metric,
        flights: flights.len(),
        failures: flights.len() - ok.len(),
        not_arrived: ok
            .iter()
            .filter(|f| f.metrics.arrival_time.is_none())
            .count(),
    }
}
