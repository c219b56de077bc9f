//! Held-out evaluation: a tuned candidate flown beside its start on missions it never trained
//! on, by the experiments' own protocol (`quadsim paper` and `quadsim study` tables, whose run
//! seeds no training run shares).

use super::objective::{Objective, Part};
use super::subject::Candidate;
use crate::control::{CascadeSettings, ControllerKind, FuzzyCascade, PidCascade};
use crate::experiment::paper::{run_paper_table, PaperTable};
use crate::experiment::study::{run_study, STUDY_WINDS};
use crate::experiment::{AnyController, ExperimentError, RowStats};
use crate::mission::{MissionConfig, MissionError};
use crate::Vehicle;

/// One row of a held-out table: its setting and each candidate's summary.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HeldOutRow {
    /// The row's setting (N, % or m/s).
    pub setting: f64,
    /// One summary per candidate, in the order given.
    pub stats: Vec<RowStats>,
}

/// One part of the objective on held-out missions.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HeldOutPart {
    /// The part.
    pub part: Part,
    /// Runs a row.
    pub runs: usize,
    /// The experiment seed.
    pub seed: u64,
    /// The rows.
    pub rows: Vec<HeldOutRow>,
    /// Each candidate's mean metric over every row (the part's metric), m.
    pub mean: Vec<f64>,
    /// Each candidate's failed and not-arrived flights over every row.
    pub misses: Vec<usize>,
}

/// The controller that flies `candidate` on `vehicle`, with the cascade's default settings.
pub fn controller(candidate: &Candidate, vehicle: &Vehicle) -> Result<AnyController, MissionError> {
    let settings = CascadeSettings::default();
    let built = match candidate {
        Candidate::Fuzzy(laws) => FuzzyCascade::new(vehicle, *laws, settings)
            .map(|c| AnyController::Fuzzy(ControllerKind::Fuzzy, c)),
        Candidate::Pid(laws) => PidCascade::new(vehicle, *laws, settings)
            .map(|c| AnyController::Pid(ControllerKind::Pid, c)),
    };
    built.ok_or_else(|| MissionError::NoController(vehicle.name.clone()))
}

/// Flies `candidates` on every part of `objective` by the experiments' protocol with `runs` a
/// row and experiment seed `seed`.
pub fn held_out(
    objective: &Objective,
    candidates: &[Candidate],
    runs: usize,
    seed: u64,
) -> Result<Vec<HeldOutPart>, ExperimentError> {
    let config = MissionConfig::default();
    objective
        .parts
        .iter()
        .map(|&(part, _)| {
            let rows: Vec<HeldOutRow> = match part {
                Part::PaperWind | Part::PaperNoise => {
                    let table = if part == Part::PaperWind {
                        PaperTable::Wind
                    } else {
                        PaperTable::Noise
                    };
                    let vehicle = Vehicle::paper();
                    let built = candidates
                        .iter()
                        .map(|c| controller(c, &vehicle))
                        .collect::<Result<Vec<_>, _>>()?;
                    run_paper_table(table, &built, runs, seed, &config)?
                        .rows
                        .into_iter()
                        .map(|r| HeldOutRow {
                            setting: r.setting,
                            stats: r.ours,
                        })
                        .collect()
                }
                Part::Study => {
                    let vehicle = Vehicle::hummingbird();
                    let built = candidates
                        .iter()
                        .map(|c| controller(c, &vehicle))
                        .collect::<Result<Vec<_>, _>>()?;
                    run_study(&vehicle, &built, &STUDY_WINDS, runs, seed, &config)?
                        .rows
                        .into_iter()
                        .map(|r| HeldOutRow {
                            setting: r.wind,
                            stats: r.ours,
                        })
                        .collect()
                }
            };
            let metric = |s: &RowStats| match part {
                Part::PaperWind | Part::PaperNoise => s.paper_error,
                Part::Study => s.rms_cross_track,
            };
            let n = rows.len().max(1) as f64;
            let mean = (0..candidates.len())
                .map(|c| rows.iter().map(|r| metric(&r.stats[c])).sum::<f64>() / n)
                .collect();
            let misses = (0..candidates.len())
                .map(|c| {
                    rows.iter()
                        .map(|r| r.stats[c].failures + r.stats[c].not_arrived)
                        .sum()
                })
                .collect();
            Ok(HeldOutPart {
                part,
                runs,
                seed,
                rows,
                mean,
                misses,
            })
        })
        .collect()
}
