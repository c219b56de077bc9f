//! `in [lo, hi]` after a number in the text: the IR's list of tunable numbers, each named and
//! tied to the one place of the IR that holds it.

use std::collections::BTreeMap;

use super::{Lowerer, Scope, SHAPES};
use crate::ast;
use crate::diag::{Code, Diagnostic};
use crate::ir::*;
use crate::span::Span;

/// A bounded number found in the text, before it gets its name.
struct Found {
    site: Site,
    parameter: String,
    number: Span,
    bounds: ast::Bounds,
    negated: bool,
}

impl Lowerer<'_> {
    /// Every bounded number of the controller that made it into the IR, in the order written.
    pub(super) fn tunables(
        &mut self,
        scope: &Scope<'_>,
        inputs: &[Variable],
        outputs: &[Output],
        written: &[(usize, &ast::Rule, RuleId)],
    ) -> Vec<Tunable> {
        let mut found: Vec<(String, Found)> = Vec::new();
        let variables = scope
            .inputs
            .iter()
            .zip(inputs)
            .enumerate()
            .map(|(i, (syntax, lowered))| (syntax, lowered, true, i))
            .chain(
                scope
                    .outputs
                    .iter()
                    .zip(outputs)
                    .enumerate()
                    .map(|(i, (syntax, lowered))| (syntax, &lowered.variable, false, i)),
            );
        for (syntax, lowered, is_input, index) in variables {
            for t in &syntax.terms {
                // A duplicate or a term whose shape failed is not in the IR (and has its error).
                let Some(id) = lowered
                    .terms
                    .iter()
                    .position(|l| l.name_span == t.name.span)
                else {
                    continue;
                };
                let term = TermId(id as u32);
                for (slot, parameter, number, bounds, negated) in self.bounded_args(t, scope) {
                    let site = if is_input {
                        Site::Input {
                            variable: InputId(index as u32),
                            term,
                            slot,
                        }
                    } else {
                        Site::Output {
                            variable: OutputId(index as u32),
                            term,
                            slot,
                        }
                    };
                    let name = format!("{}_{}_{parameter}", lowered.name, t.name.text);
                    found.push((
                        name,
                        Found {
                            site,
                            parameter,
                            number,
                            bounds,
                            negated,
                        },
                    ));
                }
            }
        }
        for &(ordinal, rule, id) in written {
            for (k, q) in rule.consequents.iter().enumerate() {
                let Some(weight) = q.weight else { continue };
                let Some(bounds) = weight.bounds else {
                    continue;
                };
                let name = format!("rule{ordinal}_{}_weight", q.variable.text);
                found.push((
                    name,
                    Found {
                        site: Site::Weight {
                            rule: id,
                            consequent: k,
                        },
                        parameter: "weight".to_string(),
                        number: weight.span,
                        bounds,
                        negated: false,
                    },
                ));
            }
        }
        found.sort_by_key(|(_, f)| f.number.start);
        let mut seen: BTreeMap<String, Span> = BTreeMap::new();
        let mut tunables = Vec::new();
        for (name, f) in found {
            if let Some(first) = seen.get(&name) {
                self.error(
                    Diagnostic::new(
                        Code::DuplicateTunable,
                        format!("two tunable numbers would both be named `{name}`"),
                        f.bounds.span,
                    )
                    .with_primary(format!("`{}` of this term", f.parameter))
                    .with_label(*first, "the first one")
                    .with_help(
                        "tunable numbers are named variable_term_parameter: rename a variable or \
                         term so that the `_`-joined names differ",
                    ),
                );
                continue;
            }
            seen.insert(name.clone(), f.bounds.span);
            tunables.push(Tunable {
                name,
                site: f.site,
                lo: f.bounds.lo,
                hi: f.bounds.hi,
                span: f.number,
                bounds_span: f.bounds.span,
                negated: f.negated,
            });
        }
        tunables
    }

    /// The bounded arguments of a term: slot, parameter name, number, bounds, negated.
    fn bounded_args(
        &mut self,
        t: &ast::Term,
        scope: &Scope<'_>,
    ) -> Vec<(usize, String, Span, ast::Bounds, bool)> {
        let mut out = Vec::new();
        match t.shape.text.as_str() {
            "points" => {
                for (k, arg) in t.args.iter().enumerate() {
                    if let ast::Arg::Point(x, y, _) = arg {
                        for (axis, n) in [("x", x), ("y", y)] {
                            if let Some(b) = n.bounds {
                                let slot = 2 * k + usize::from(axis == "y");
                                out.push((slot, format!("{axis}{}", k + 1), n.span, b, false));
                            }
                        }
                    }
                }
            }
            "linear" => {
                let Some(ast::Arg::Sum(terms, _)) = t.args.first() else {
                    return out;
                };
                let constants = terms.iter().filter(|s| s.variable.is_none()).count();
                for s in terms {
                    let Some(b) = s.bounds else { continue };
                    let negated = s.negated;
                    match &s.variable {
                        Some(v) => {
                            if let Some((id, _)) = scope.input(&v.text) {
                                out.push((id.index(), v.text.clone(), s.number_span, b, negated));
                            }
                        }
                        None if constants == 1 => {
                            let slot = scope.inputs.len();
                            out.push((slot, "constant".to_string(), s.number_span, b, negated));
                        }
                        None => self.error(
                            Diagnostic::new(
                                Code::ShapeArgument,
                                "a tunable constant of `linear` must be its only constant",
                                b.span,
                            )
                            .with_primary("one of several constants")
                            .with_help("add the constants into one and bound that one"),
                        ),
                    }
                }
            }
            keyword => {
                let Some((_, names)) = SHAPES.iter().find(|(k, _)| *k == keyword) else {
                    return out;
                };
                let names: Vec<&str> = names.split(", ").collect();
                for (slot, arg) in t.args.iter().enumerate() {
                    if let ast::Arg::Sum(terms, _) = arg {
                        if let [s] = terms.as_slice() {
                            if let (Some(b), Some(name)) = (s.bounds, names.get(slot)) {
                                out.push((slot, name.to_string(), s.number_span, b, false));
                            }
                        }
                    }
                }
            }
        }
        out
    }
}
