//! Chained rules (conditions on outputs) seen by the lints as conditions on inputs.
//!
//! A condition `y is t` on an output is the aggregate of the activations of `y is t` by the
//! rules above it. When that aggregate is itself a condition on inputs (each of those rules
//! concludes `y is t` at weight 1 without hedges, and the controller's `or` is the s-norm its
//! aggregation folds with, or only one rule concludes it), the lints analyse the controller
//! with the condition replaced by that `or` of the rules' conditions: the same firing strength
//! at every point. Otherwise [`flatten`] gives up and the lints that reason over the input
//! space skip the controller (a finding there could be false), which FZN0107 says.

use crate::ir::{Aggregation, Controller, Expr, SNorm};
use crate::span::Span;

/// Why a controller's chained rules cannot be seen as conditions on inputs, and where.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Unflattened {
    /// The condition on an output that has no equivalent on the inputs.
    pub span: Span,
    /// Why, as a clause: "a rule above concludes it with a weight or hedges".
    pub reason: &'static str,
}

/// The controller with every condition on an output replaced by the same condition on the
/// inputs, or where and why the strengths would differ.
pub(crate) fn flatten(c: &Controller) -> Result<Controller, Unflattened> {
    // Per output: whether its aggregation folds like the controller's `or`.
    let same_fold: Vec<bool> = c
        .outputs
        .iter()
        .map(|o| {
            matches!(
                (o.operators(c.operators).aggregation, c.operators.or),
                (Aggregation::Max, SNorm::Max)
                    | (Aggregation::ProbSum, SNorm::ProbSum)
                    | (Aggregation::BoundedSum, SNorm::BoundedSum)
                    | (Aggregation::DrasticSum, SNorm::DrasticSum)
                    | (Aggregation::EinsteinSum, SNorm::EinsteinSum)
                    | (Aggregation::HamacherSum, SNorm::HamacherSum)
                    | (Aggregation::NilpotentMax, SNorm::NilpotentMax)
            )
        })
        .collect();
    let mut flat = c.clone();
    // concluded[output][term]: the flattened conditions of the rules above that conclude it;
    // `None` for a weighted or hedged conclusion, which no condition on the inputs matches.
    let mut concluded: Vec<Vec<Vec<Option<Expr>>>> = c
        .outputs
        .iter()
        .map(|o| vec![Vec::new(); o.variable.terms.len()])
        .collect();
    for rule in &mut flat.rules {
        rule.antecedent = substitute(&rule.antecedent, &concluded, &same_fold)?;
        for q in &rule.consequents {
            let plain = q.weight == 1.0 && q.hedges.is_empty();
            concluded[q.output.index()][q.term.index()]
                .push(plain.then(|| rule.antecedent.clone()));
        }
    }
    Ok(flat)
}

fn substitute(
    e: &Expr,
    concluded: &[Vec<Vec<Option<Expr>>>],
    same_fold: &[bool],
) -> Result<Expr, Unflattened> {
    Ok(match e {
        Expr::Is { .. } => e.clone(),
        Expr::Concluded {
            output,
            hedges,
            term,
            span,
        } => {
            let refuse = |reason| Unflattened {
                span: *span,
                reason,
            };
            let sources: Vec<Expr> = concluded[output.index()][term.index()]
                .iter()
                .cloned()
                .collect::<Option<_>>()
                .ok_or_else(|| refuse("a rule above concludes it with a weight or hedges"))?;
            if sources.is_empty() {
                return Err(refuse("no rule above concludes it, so it reads 0"));
            }
            if !hedges.is_empty() {
                return Err(refuse("the read is hedged"));
            }
            if sources.len() == 1 {
                sources[0].clone()
            } else if same_fold[output.index()] {
                Expr::Or(sources, *span)
            } else {
                return Err(refuse(
                    "several rules above conclude it and the aggregation does not fold like `or`",
                ));
            }
        }
        Expr::And(items, span) => Expr::And(
            items
                .iter()
                .map(|i| substitute(i, concluded, same_fold))
                .collect::<Result<_, _>>()?,
            *span,
        ),
        Expr::Or(items, span) => Expr::Or(
            items
                .iter()
                .map(|i| substitute(i, concluded, same_fold))
                .collect::<Result<_, _>>()?,
            *span,
        ),
        Expr::Not(inner, span) => {
            Expr::Not(Box::new(substitute(inner, concluded, same_fold)?), *span)
        }
    })
}
