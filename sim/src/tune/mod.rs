//! Closed-loop tuning: a rule base's tunable numbers (or the PID's gains) moved by CMA-ES until
//! the training flights' cost is as low as the budget allows.
//!
//! The optimiser is the `cmaes` crate's CMA-ES (Hansen's covariance matrix adaptation evolution
//! strategy with negative weights): it is the standard method for tens of continuous parameters
//! of a non-smooth, non-convex cost, needs no gradient, adapts its own step size and the
//! correlations between parameters (a partition's knot and the output value that sets the
//! same slope move together), and it is invariant to monotone transformations of the cost, so
//! a penalty's size does not distort the search. It is seeded, samples on one thread and
//! evaluates a generation in parallel, so a run is the same bit for bit at any thread count.
//!
//! The search runs in unit coordinates ([`space`]); every candidate flies the same training
//! missions ([`objective`]); [`tune`] drives it, reports progress, and stops early, keeping
//! the best so far, when asked to.

pub mod held_out;
pub mod objective;
pub mod space;
pub mod subject;

use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::Mutex;

use cmaes::{CMAESOptions, DVector};

use crate::experiment::ExperimentError;
pub use objective::{Evaluator, Objective, Part, PartScore, Score};
pub use space::{Dimension, Scale, Space};
pub use subject::{Candidate, Subject, SurfaceId, TunedSurface};

/// Why a run could not start or did not finish.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// The subject has nothing to tune.
    #[error("nothing to tune: no number is declared tunable (`NUMBER in [lo, hi]`)")]
    NothingToTune,
    /// The budget does not cover the start and one generation.
    #[error("a budget of {budget} evaluations is too small: the start and one generation of {population} need {needed}")]
    Budget {
        /// The budget asked for.
        budget: usize,
        /// The population size.
        population: usize,
        /// The smallest budget that runs.
        needed: usize,
    },
    /// The optimiser refused its settings.
    #[error("the optimiser refused its settings: {0}")]
    Optimiser(String),
    /// A flight could not be flown.
    #[error(transparent)]
    Experiment(#[from] ExperimentError),
}

/// How a run searches.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TuneSettings {
    /// Candidate evaluations, the start's included.
    pub budget: usize,
    /// The optimiser's seed (its samples; the missions have their own).
    pub seed: u64,
    /// Candidates a generation; `None` for CMA-ES's default `4 + 3 ln n`, at least 10.
    pub population: Option<usize>,
    /// Initial step size, in unit coordinates (one unit is a bound's width).
    pub step: f64,
    /// The tuned numbers are rounded to this many significant digits (when that stays inside
    /// the bounds) and scored as rounded; `None` keeps every digit.
    pub digits: Option<u32>,
}

impl Default for TuneSettings {
    fn default() -> Self {
        TuneSettings {
            budget: 1000,
            seed: 1,
            population: None,
            step: 0.15,
            digits: Some(4),
        }
    }
}

impl TuneSettings {
    /// The population for a space of `dimensions` numbers.
    pub fn population_for(&self, dimensions: usize) -> usize {
        self.population
            .unwrap_or_else(|| (4 + (3.0 * (dimensions as f64).ln()).floor() as usize).max(10))
    }
}

/// Where a run is, for a progress display.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Candidates evaluated so far (the start's included).
    pub evaluations: usize,
    /// The budget.
    pub budget: usize,
    /// The lowest score so far.
    pub best: f64,
}

/// One point of the best score's history: after `evaluations`, the best was `best`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HistoryPoint {
    /// Candidates evaluated.
    pub evaluations: usize,
    /// The lowest score so far.
    pub best: f64,
    /// The lowest score of the generation just evaluated.
    pub generation_best: f64,
}

/// A run's result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Outcome {
    /// The tuned numbers (rounded as the settings say), in the order of the space.
    pub best: Vec<f64>,
    /// Their training score (as rounded).
    pub best_score: Score,
    /// The starting numbers' training score.
    pub start_score: Score,
    /// Candidates evaluated (the start's included).
    pub evaluations: usize,
    /// Candidates a generation.
    pub population: usize,
    /// The best score after each generation.
    pub history: Vec<HistoryPoint>,
    /// Whether the run was stopped before its budget was spent.
    pub interrupted: bool,
    /// Why the optimiser stopped (`MaxGenerations` when the budget was spent).
    pub termination: Vec<String>,
}

/// Tunes `subject` on `evaluator`'s training flights: the start is scored, then CMA-ES runs
/// generations until `settings.budget` is spent, the optimiser converges, or `stop` is set (the
/// best so far is kept). `progress` is called after every evaluation, from any thread.
pub fn tune(
    subject: &Subject,
    evaluator: &mut Evaluator,
    settings: &TuneSettings,
    stop: &AtomicBool,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Outcome, TuneError> {
    let space = subject.space();
    if space.is_empty() {
        return Err(TuneError::NothingToTune);
    }
    let population = settings.population_for(space.len());
    let generations = settings.budget.saturating_sub(1) / population;
    if generations == 0 {
        return Err(TuneError::Budget {
            budget: settings.budget,
            population,
            needed: population + 1,
        });
    }
    let start = space.start();
    let start_score = evaluator.score(&subject.candidate(&start))?;
    evaluator.scale_by(&start_score);
    let start_score = evaluator.rescaled(start_score);
    let budget = 1 + generations * population;
    let done = AtomicUsize::new(1);
    // Scores are non-negative, so their bits order as the numbers do.
    let best_bits = AtomicU64::new(start_score.total.to_bits());
    progress(Progress {
        evaluations: 1,
        budget,
        best: start_score.total,
    });
    let failure: Mutex<Option<ExperimentError>> = Mutex::new(None);
    let evaluator = &*evaluator;
    let objective = |u: &DVector<f64>| -> f64 {
        if stop.load(Ordering::Relaxed) {
            return f64::MAX;
        }
        let x = space.from_unit(u.as_slice());
        let total = match evaluator.score(&subject.candidate(&x)) {
            Ok(score) => score.total,
            Err(e) => {
                failure
                    .lock()
                    .unwrap_or_else(|p| p.into_inner())
                    .get_or_insert(e);
                f64::MAX
            }
        };
        best_bits.fetch_min(total.to_bits(), Ordering::Relaxed);
        progress(Progress {
            evaluations: done.fetch_add(1, Ordering::Relaxed) + 1,
            budget,
            best: f64::from_bits(best_bits.load(Ordering::Relaxed)),
        });
        total
    };
    let mut cmaes = CMAESOptions::new(space.to_unit(&start), settings.step)
        .population_size(population)
        .max_generations(generations)
        .seed(settings.seed)
        .build(objective)
        .map_err(|e| TuneError::Optimiser(format!("{e:?}")))?;
    let mut history = Vec::with_capacity(generations);
    let (mut best_u, mut best) = (space.to_unit(&start), start_score.total);
    let mut evaluations = 1;
    let mut interrupted = false;
    let termination = loop {
        let finished = cmaes.next_parallel();
        if stop.load(Ordering::Relaxed) {
            // The generation that saw the stop is incomplete: none of it is kept.
            interrupted = true;
            break vec!["Interrupted".to_string()];
        }
        evaluations += population;
        let generation_best = cmaes
            .current_best_individual()
            .map_or(f64::INFINITY, |i| i.value);
        if let Some(i) = cmaes.current_best_individual() {
            if i.value < best {
                best = i.value;
                best_u = i.point.as_slice().to_vec();
            }
        }
        history.push(HistoryPoint {
            evaluations,
            best,
            generation_best,
        });
        if let Some(data) = finished {
            break data.reasons.iter().map(|r| format!("{r:?}")).collect();
        }
    };
    drop(cmaes);
    if let Some(e) = failure.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e.into());
    }
    let mut best_x = space.from_unit(&best_u);
    if let Some(digits) = settings.digits {
        for (x, d) in best_x.iter_mut().zip(&space.dimensions) {
            *x = space::round_to(*x, digits, d.lo, d.hi);
        }
    }
    let best_score = evaluator.score(&subject.candidate(&best_x))?;
    Ok(Outcome {
        best: best_x,
        best_score,
        start_score,
        evaluations,
        population,
        history,
        interrupted,
        termination,
    })
}
