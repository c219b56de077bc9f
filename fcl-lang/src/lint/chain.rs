//! Chained rules (conditions on outputs) seen by the lints as conditions on inputs.
//!
//! A condition `y is t` on an output is the aggregate of the activations of `y is t` by the
//! rules above it. When that aggregate is itself a condition on inputs (each of those rules
//! concludes `y is t` at weight 1 without hedges, and the controller's `or` is the s-norm its
//! aggregation folds with, or only one rule concludes it), the lints analyse the controller
//! with the condition replaced by that `or` of the rules' conditions: the same firing strength
//! at every point. Otherwise [`flatten`] gives up and the lints that reason over the input
//! space skip the controller: a finding there could be false.

use crate::ir::{Aggregation, Controller, Expr, SNorm};

/// The controller with every condition on an output replaced by the same condition on the
/// inputs, or `None` where the strengths would differ.
pub(crate) fn flatten(c: &Controller) -> Option<Controller> {
    let same_fold = matches!(
        (c.operators.aggregation, c.operators.or),
        (Aggregation::Max, SNorm::Max)
            | (Aggregation::ProbSum, SNorm::ProbSum)
            | (Aggregation::BoundedSum, SNorm::BoundedSum)
            | (Aggregation::DrasticSum, SNorm::DrasticSum)
            | (Aggregation::EinsteinSum, SNorm::EinsteinSum)
            | (Aggregation::HamacherSum, SNorm::HamacherSum)
            | (Aggregation::NilpotentMax, SNorm::NilpotentMax)
    );
    let mut flat = c.clone();
    // concluded[output][term]: the flattened conditions of the rules above that conclude it;
    // `None` for a weighted or hedged conclusion, which no condition on the inputs matches.
    let mut concluded: Vec<Vec<Vec<Option<Expr>>>> = c
        .outputs
        .iter()
        .map(|o| vec![Vec::new(); o.variable.terms.len()])
        .collect();
    for rule in &mut flat.rules {
        rule.antecedent = substitute(&rule.antecedent, &concluded, same_fold)?;
        for q in &rule.consequents {
            let plain = q.weight == 1.0 && q.hedges.is_empty();
            concluded[q.output.index()][q.term.index()]
                .push(plain.then(|| rule.antecedent.clone()));
        }
    }
    Some(flat)
}

fn substitute(e: &Expr, concluded: &[Vec<Vec<Option<Expr>>>], same_fold: bool) -> Option<Expr> {
    Some(match e {
        Expr::Is { .. } => e.clone(),
        Expr::Concluded {
            output,
            hedges,
            term,
            span,
        } => {
            let sources: Vec<Expr> = concluded[output.index()][term.index()]
                .iter()
                .cloned()
                .collect::<Option<_>>()?;
            if sources.is_empty() || !hedges.is_empty() {
                return None;
            }
            if sources.len() == 1 {
                sources[0].clone()
            } else if same_fold {
                Expr::Or(sources, *span)
            } else {
                return None;
            }
        }
        Expr::And(items, span) => Expr::And(
            items
                .iter()
                .map(|i| substitute(i, concluded, same_fold))
                .collect::<Option<_>>()?,
            *span,
        ),
        Expr::Or(items, span) => Expr::Or(
            items
                .iter()
                .map(|i| substitute(i, concluded, same_fold))
                .collect::<Option<_>>()?,
            *span,
        ),
        Expr::Not(inner, span) => {
            Expr::Not(Box::new(substitute(inner, concluded, same_fold)?), *span)
        }
    })
}
