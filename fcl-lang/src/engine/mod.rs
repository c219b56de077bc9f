//! The reference engine: evaluates any controller of the IR in f64, exactly where it can be.
//!
//! Semantics (also in the README):
//! - an input is clamped to its range before its terms are evaluated; a NaN input gives
//!   membership 0 to every one of its terms (so `x is not t` is fully true for a NaN `x`) and
//!   contributes 0 to `linear` terms;
//! - a rule's activation for one conclusion is its firing strength times the conclusion's weight;
//! - Mamdani outputs aggregate each conclusion's implied set over the output range and defuzzify
//!   it: at N midpoints when the output states `resolution = N` (see [`sampled`]), else exactly
//!   (closed form) when every term of the output is piecewise linear, by adaptive Gauss-Kronrod
//!   quadrature otherwise (see [`numeric`]);
//! - Sugeno outputs use each term's activation (its conclusions' activations combined with the
//!   controller's aggregation) as the weight of the term's value; the result is clamped to the
//!   output range;
//! - when no rule fires for an output (every activation is 0, or the aggregated set has no area),
//!   the output takes its default. No input, finite or not, makes an output NaN or infinite,
//!   unless the file says so: a `default = nan` is NaN where no rule fires, and a weighted output
//!   with `clamp = false` is left where the rules put it;
//! - an output with `default = hold(v)` has state: where no rule fires, [`Engine::step`] gives
//!   its last value that was not NaN ([`Memory`]), `v` before it has one. The stateless calls
//!   ([`Engine::eval`]) answer as the first step of a sequence.

pub mod exact;
pub mod numeric;
pub mod sampled;

use crate::ir::*;

/// Why an evaluation could not start.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EngineError {
    /// The input slice does not have one value per input variable.
    #[error("controller `{controller}` has {expected} inputs, {found} values were given")]
    InputCount {
        /// The controller.
        controller: String,
        /// Its number of inputs.
        expected: usize,
        /// The number of values given.
        found: usize,
    },
    /// A named input that the controller does not have.
    #[error("controller `{controller}` has no input `{name}`")]
    UnknownInput {
        /// The controller.
        controller: String,
        /// The name given.
        name: String,
    },
}

/// Outputs of one evaluation, with what led to them.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// One value per output, indexed by [`OutputId`].
    pub outputs: Vec<f64>,
    /// Each rule's firing strength (its antecedent's degree), indexed by [`RuleId`].
    pub rule_strengths: Vec<f64>,
    /// Per output, per term: the activations of the conclusions naming that term, aggregated.
    pub term_activations: Vec<Vec<f64>>,
}

/// What a sequence of evaluations remembers: each output's last value that is not NaN (NaN
/// before it has one), which an output with `default = hold(v)` takes where no rule reaches it.
#[derive(Debug, Clone, PartialEq)]
pub struct Memory {
    last: Vec<f64>,
}

impl Memory {
    /// A memory with no value yet, as at the start of a sequence.
    pub fn new(controller: &Controller) -> Self {
        Memory {
            last: vec![f64::NAN; controller.outputs.len()],
        }
    }

    /// Forgets every value, as fuzzylite's `Engine::restart`.
    pub fn reset(&mut self) {
        self.last.fill(f64::NAN);
    }

    /// Each output's last value that is not NaN (NaN before it has one).
    pub fn last(&self) -> &[f64] {
        &self.last
    }
}

/// Evaluates one controller.
#[derive(Debug, Clone)]
pub struct Engine<'c> {
    controller: &'c Controller,
    /// Per output with `resolution = N`: each term's membership at the N sample points,
    /// computed at the first evaluation that needs it (a curved term's `exp`/`powf` once per
    /// sample, not once per sample per evaluation). Empty where it would be too large.
    sample_tables: Vec<std::sync::OnceLock<Vec<sampled::Tabulated>>>,
}

/// The most values an engine tabulates for one sampled output (8 MB).
const MAX_TABULATED: usize = 1_000_000;

/// One conclusion's contribution: the term it names and its activation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Activation<'c> {
    /// The output term's shape.
    pub shape: &'c Shape,
    /// The activation degree.
    pub degree: f64,
}

impl<'c> Engine<'c> {
    /// An engine for this controller.
    pub fn new(controller: &'c Controller) -> Self {
        Engine {
            controller,
            sample_tables: controller
                .outputs
                .iter()
                .map(|_| std::sync::OnceLock::new())
                .collect(),
        }
    }

    /// The controller it evaluates.
    pub fn controller(&self) -> &'c Controller {
        self.controller
    }

    /// The outputs for one value per input (in declaration order).
    pub fn eval(&self, inputs: &[f64]) -> Result<Vec<f64>, EngineError> {
        Ok(self.eval_traced(inputs)?.outputs)
    }

    /// The outputs for named inputs; inputs not named are NaN (no membership).
    pub fn eval_named(&self, inputs: &[(&str, f64)]) -> Result<Vec<f64>, EngineError> {
        let mut values = vec![f64::NAN; self.controller.inputs.len()];
        for (name, value) in inputs {
            let id = self
                .controller
                .input(name)
                .ok_or_else(|| EngineError::UnknownInput {
                    controller: self.controller.name.clone(),
                    name: name.to_string(),
                })?;
            values[id.index()] = *value;
        }
        self.eval(&values)
    }

    /// The outputs with each rule's firing strength and each output term's activation.
    ///
    /// An output with `default = hold(v)` takes `v` where no rule fires, as at the first step of
    /// a sequence: [`Engine::step`] keeps its last value.
    pub fn eval_traced(&self, inputs: &[f64]) -> Result<Evaluation, EngineError> {
        self.traced(inputs, None)
    }

    /// One step of a sequence: the outputs for these inputs, where an output with
    /// `default = hold(v)` that no rule reaches takes its last value in `memory` (`v` before it
    /// has one); `memory` then keeps each output's value unless it is NaN.
    pub fn step(&self, memory: &mut Memory, inputs: &[f64]) -> Result<Vec<f64>, EngineError> {
        Ok(self.step_traced(memory, inputs)?.outputs)
    }

    /// [`Engine::step`] with each rule's firing strength and each output term's activation.
    pub fn step_traced(
        &self,
        memory: &mut Memory,
        inputs: &[f64],
    ) -> Result<Evaluation, EngineError> {
        if memory.last.len() != self.controller.outputs.len() {
            *memory = Memory::new(self.controller);
        }
        let evaluation = self.traced(inputs, Some(&memory.last))?;
        for (last, value) in memory.last.iter_mut().zip(&evaluation.outputs) {
            if !value.is_nan() {
                *last = *value;
            }
        }
        Ok(evaluation)
    }

    fn traced(&self, inputs: &[f64], held: Option<&[f64]>) -> Result<Evaluation, EngineError> {
        let c = self.controller;
        if inputs.len() != c.inputs.len() {
            return Err(EngineError::InputCount {
                controller: c.name.clone(),
                expected: c.inputs.len(),
                found: inputs.len(),
            });
        }
        let clamped: Vec<f64> = inputs
            .iter()
            .zip(&c.inputs)
            .map(|(x, v)| v.range.clamp(*x))
            .collect();
        let memberships: Vec<Vec<f64>> = clamped
            .iter()
            .zip(&c.inputs)
            .map(|(x, v)| {
                v.terms
                    .iter()
                    .map(|t| {
                        if x.is_nan() {
                            0.0
                        } else {
                            t.shape.membership(*x)
                        }
                    })
                    .collect()
            })
            .collect();
        let aggregations: Vec<Aggregation> = c
            .outputs
            .iter()
            .map(|o| o.operators(c.operators).aggregation)
            .collect();
        let mut activations: Vec<Vec<Activation<'c>>> = vec![Vec::new(); c.outputs.len()];
        let mut term_activations: Vec<Vec<f64>> = c
            .outputs
            .iter()
            .map(|o| vec![0.0; o.variable.terms.len()])
            .collect();
        // Rule by rule in file order: a condition on an output reads what the rules above have
        // concluded so far (`term_activations`), as fuzzylite's rule blocks do.
        let mut rule_strengths = Vec::with_capacity(c.rules.len());
        for rule in &c.rules {
            let strength = degree(c, &rule.antecedent, &memberships, &term_activations);
            rule_strengths.push(strength);
            for q in &rule.consequents {
                // Hedges on a conclusion act on its activation, innermost (last written) first.
                let degree = q
                    .hedges
                    .iter()
                    .rev()
                    .fold(strength * q.weight, |m, h| h.apply(m));
                let output = &c.outputs[q.output.index()];
                let aggregation = aggregations[q.output.index()];
                let slot = &mut term_activations[q.output.index()][q.term.index()];
                *slot = aggregation.apply(*slot, degree);
                if degree > 0.0 && aggregation != Aggregation::Max {
                    activations[q.output.index()].push(Activation {
                        shape: &output.variable.terms[q.term.index()].shape,
                        degree,
                    });
                }
            }
        }
        // Under `max`, a term's implied sets are all below the one of its largest activation
        // (both implications grow with the degree): one set per term gives the same
        // aggregate, and a rule repeated 10^5 times costs no more than one.
        for (((o, acts), terms), aggregation) in c
            .outputs
            .iter()
            .zip(&mut activations)
            .zip(&term_activations)
            .zip(&aggregations)
        {
            if *aggregation == Aggregation::Max {
                for (t, degree) in o.variable.terms.iter().zip(terms) {
                    if *degree > 0.0 {
                        acts.push(Activation {
                            shape: &t.shape,
                            degree: *degree,
                        });
                    }
                }
            }
        }
        // In order: a formula term reads the outputs computed before its own.
        let mut outputs = Vec::with_capacity(c.outputs.len());
        for (((k, o), acts), terms) in c
            .outputs
            .iter()
            .enumerate()
            .zip(&activations)
            .zip(&term_activations)
        {
            // Where no rule reaches it: the last value it had when it holds one.
            let fallback = match held.map(|h| h[k]) {
                Some(last) if o.hold && !last.is_nan() => last,
                _ => o.default,
            };
            let value = self.output(k, o, acts, terms, &clamped, &outputs);
            outputs.push(value.unwrap_or(fallback));
        }
        Ok(Evaluation {
            outputs,
            rule_strengths,
            term_activations,
        })
    }

    fn output(
        &self,
        index: usize,
        o: &Output,
        activations: &[Activation<'_>],
        term_weights: &[f64],
        inputs: &[f64],
        outputs: &[f64],
    ) -> Option<f64> {
        if activations.is_empty() {
            return None;
        }
        let range = o.variable.range;
        let value = if o.defuzzifier.is_weighted() {
            weighted(o, term_weights, inputs, outputs)
        } else {
            let ops = o.operators(self.controller.operators);
            let piecewise_linear = o
                .variable
                .terms
                .iter()
                .all(|t| t.shape.is_piecewise_linear());
            if let Some(n) = o.resolution {
                let terms = &o.variable.terms;
                let tables = self.sample_tables[index].get_or_init(|| {
                    if terms.len() * n as usize > MAX_TABULATED {
                        return Vec::new();
                    }
                    let table =
                        |t: &crate::ir::Term| sampled::Tabulated::new(range, &t.shape, n, o.grid);
                    terms.iter().map(table).collect()
                });
                // Each activation's term, found by its shape's address in the output.
                let tabulated: Option<Vec<(f64, &sampled::Tabulated)>> = activations
                    .iter()
                    .map(|a| {
                        let t = terms.iter().position(|t| std::ptr::eq(&t.shape, a.shape))?;
                        Some((a.degree, tables.get(t)?))
                    })
                    .collect();
                match tabulated {
                    Some(degrees) => sampled::defuzzify_tabulated(
                        range,
                        &degrees,
                        ops.implication,
                        ops.aggregation,
                        o.defuzzifier,
                        n,
                        o.grid,
                    ),
                    None => sampled::defuzzify(
                        range,
                        activations,
                        ops.implication,
                        ops.aggregation,
                        o.defuzzifier,
                        n,
                        o.grid,
                    ),
                }
            } else if piecewise_linear
                && ops.implication.is_closed_form()
                && ops.aggregation.is_closed_form()
            {
                exact::defuzzify(
                    range,
                    activations,
                    ops.implication,
                    ops.aggregation,
                    o.defuzzifier,
                )
            } else {
                numeric::defuzzify(
                    range,
                    activations,
                    ops.implication,
                    ops.aggregation,
                    o.defuzzifier,
                )
            }
        };
        match value {
            Some(v) if !o.clamp && !v.is_nan() => Some(v),
            Some(v) if v.is_finite() => Some(range.clamp(v)),
            // An infinite Takagi-Sugeno conclusion lies out of range like any large one, on a
            // known side: clamped. NaN has no side and stays the default.
            Some(v) if v.is_infinite() && o.defuzzifier.is_weighted() => Some(range.clamp(v)),
            _ => None,
        }
    }
}

/// The range's ends and every active term's breakpoints inside it, sorted and distinct: the
/// cuts that both the exact and the numerical defuzzifiers start from.
fn cuts(range: Range, activations: &[Activation<'_>]) -> Vec<f64> {
    let mut cuts = vec![range.lo, range.hi];
    for act in activations {
        let inside = act
            .shape
            .breakpoints()
            .into_iter()
            .filter(|x| *x > range.lo && *x < range.hi);
        cuts.extend(inside);
    }
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    cuts
}

/// The value of a Sugeno term for the given (clamped) inputs and the outputs computed so far;
/// NaN inputs contribute 0 to a `linear` term (a formula reads them as NaN).
pub fn sugeno_value(shape: &Shape, inputs: &[f64], outputs: &[f64]) -> f64 {
    match shape {
        Shape::Constant { value } => *value,
        Shape::Singleton { x } => *x,
        Shape::Linear {
            coefficients,
            constant,
        } => coefficients
            .iter()
            .zip(inputs)
            .filter(|(_, x)| !x.is_nan())
            .fold(*constant, |acc, (c, x)| c * x + acc),
        Shape::Function(f) => f.eval(f64::NAN, inputs, outputs),
        _ => 0.0,
    }
}

fn weighted(o: &Output, term_weights: &[f64], inputs: &[f64], outputs: &[f64]) -> Option<f64> {
    let mut weight_sum = 0.0;
    let mut weighted_sum = 0.0;
    for (term, &w) in o.variable.terms.iter().zip(term_weights) {
        // Tsukamoto: a monotonic term's value is where its membership equals its weight (at
        // most 1, which an aggregation by sum may exceed); one that did not fire has none.
        let value = match term.shape.tsukamoto(w.min(1.0)) {
            Some(_) if w <= 0.0 => continue,
            Some(z) => z,
            // A formula's value may be NaN or infinite: a term that did not fire adds nothing,
            // as in fuzzylite (whose output holds only the terms that fired).
            None if w <= 0.0 && matches!(term.shape, Shape::Function(_)) => continue,
            None => sugeno_value(&term.shape, inputs, outputs),
        };
        weight_sum += w;
        weighted_sum += w * value;
    }
    if weight_sum <= 0.0 {
        return None;
    }
    Some(match o.defuzzifier {
        Defuzzifier::WeightedSum => weighted_sum,
        _ => weighted_sum / weight_sum,
    })
}

/// A condition's degree from every input term's membership (`memberships[input][term]`) and
/// every output term's activation so far (`concluded[output][term]`): hedges, then the
/// controller's `and`, `or` and `not`.
pub(crate) fn degree(
    controller: &Controller,
    e: &Expr,
    memberships: &[Vec<f64>],
    concluded: &[Vec<f64>],
) -> f64 {
    let ops = controller.operators;
    match e {
        Expr::Is {
            input,
            hedges,
            term,
            ..
        } => hedges
            .iter()
            .rev()
            .fold(memberships[input.index()][term.index()], |m, h| h.apply(m)),
        Expr::Concluded {
            output,
            hedges,
            term,
            ..
        } => hedges
            .iter()
            .rev()
            .fold(concluded[output.index()][term.index()], |m, h| h.apply(m)),
        Expr::And(items, _) => items
            .iter()
            .map(|i| degree(controller, i, memberships, concluded))
            .reduce(|a, b| ops.and.apply(a, b))
            .unwrap_or(0.0),
        Expr::Or(items, _) => items
            .iter()
            .map(|i| degree(controller, i, memberships, concluded))
            .reduce(|a, b| ops.or.apply(a, b))
            .unwrap_or(0.0),
        Expr::Not(inner, _) => 1.0 - degree(controller, inner, memberships, concluded),
    }
}
