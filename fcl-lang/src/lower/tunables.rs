//! `in [lo, hi]` after a number in the text: the IR's list of tunable numbers, each named and
//! tied to the places of the IR that hold it. `... as NAME` names one, and `NAME` or `-NAME`
//! where a number goes refers to it: [`Lowerer::resolve_references`] gives those places their
//! values before the shapes are built, [`Lowerer::tunables`] collects the places after.

use std::borrow::Cow;
use std::collections::BTreeMap;

use super::{Lowerer, Scope, SHAPES};
use crate::ast;
use crate::diag::{did_you_mean, Code, Diagnostic};
use crate::ir::*;
use crate::span::Span;

/// A declared name: the number as written and where the name is.
#[derive(Debug, Clone, Copy)]
struct Declared {
    value: f64,
    name_span: Span,
}

/// A tunable number's place found in the text.
enum Found {
    /// `NUMBER in [lo, hi]` (`as NAME`).
    Declaration {
        parameter: String,
        number: Span,
        bounds: ast::Bounds,
    },
    /// `NAME` or `-NAME`.
    Reference { name: ast::Name },
}

/// Every number of a controller that may be tunable or refer to one, with whether a `-`
/// operator stands before it (sum terms after ` - `), in the order written.
fn numbers_mut(
    c: &mut ast::Controller,
) -> Vec<(
    &mut f64,
    Option<&ast::Bounds>,
    Option<&ast::Reference>,
    bool,
)> {
    let mut out = Vec::new();
    for item in &mut c.items {
        match item {
            ast::Item::Variable(v) => {
                for t in &mut v.terms {
                    for arg in &mut t.args {
                        match arg {
                            ast::Arg::Point(x, y, _) => {
                                for n in [x, y] {
                                    out.push((
                                        &mut n.value,
                                        n.bounds.as_deref(),
                                        n.reference.as_deref(),
                                        false,
                                    ));
                                }
                            }
                            ast::Arg::Sum(terms, _) => {
                                for s in terms {
                                    out.push((
                                        &mut s.coefficient,
                                        s.bounds.as_deref(),
                                        s.reference.as_deref(),
                                        s.negated,
                                    ));
                                }
                            }
                            // A formula's numbers are not tunable.
                            ast::Arg::Text(..) => {}
                        }
                    }
                }
            }
            ast::Item::Rule(r) => {
                for q in &mut r.consequents {
                    if let Some(w) = &mut q.weight {
                        out.push((
                            &mut w.value,
                            w.bounds.as_deref(),
                            w.reference.as_deref(),
                            false,
                        ));
                    }
                }
            }
            ast::Item::Setting(_) | ast::Item::Table(_) => {}
        }
    }
    out
}

/// Whether any number is declared with a name (`as NAME`) or is a name (`NAME`, `-NAME`): only
/// then has [`Lowerer::resolve_references`] anything to do.
fn names_a_number(c: &ast::Controller) -> bool {
    let named = |bounds: &Option<Box<ast::Bounds>>, reference: &Option<Box<ast::Reference>>| {
        reference.is_some() || bounds.as_ref().is_some_and(|b| b.name.is_some())
    };
    c.items.iter().any(|item| match item {
        ast::Item::Variable(v) => v.terms.iter().flat_map(|t| &t.args).any(|arg| match arg {
            ast::Arg::Point(x, y, _) => [x, y].iter().any(|n| named(&n.bounds, &n.reference)),
            ast::Arg::Sum(terms, _) => terms.iter().any(|s| named(&s.bounds, &s.reference)),
            ast::Arg::Text(..) => false,
        }),
        ast::Item::Rule(r) => r
            .consequents
            .iter()
            .filter_map(|q| q.weight.as_ref())
            .any(|w| named(&w.bounds, &w.reference)),
        ast::Item::Setting(_) | ast::Item::Table(_) => false,
    })
}

impl Lowerer<'_> {
    /// The controller with every reference to a named tunable number (`NAME`, `-NAME`) given
    /// the number's value; unknown names and names declared twice are errors.
    /// A controller that names no number is returned as it is, without a copy.
    pub(super) fn resolve_references<'c>(
        &mut self,
        c: &'c ast::Controller,
    ) -> Cow<'c, ast::Controller> {
        if !names_a_number(c) {
            return Cow::Borrowed(c);
        }
        let mut resolved = c.clone();
        let mut declared: BTreeMap<String, Declared> = BTreeMap::new();
        let inputs: Vec<String> = c
            .items
            .iter()
            .filter_map(|i| match i {
                ast::Item::Variable(v) if v.kind == ast::VarKind::Input => {
                    Some(v.name.text.clone())
                }
                _ => None,
            })
            .collect();
        let mut errors = Vec::new();
        for (value, bounds, _, negated) in numbers_mut(&mut resolved) {
            let Some(name) = bounds.and_then(|b| b.name.as_ref()) else {
                continue;
            };
            // The name stands for the number as written, not for a `-` operator before it.
            let written = if negated { -*value } else { *value };
            match declared.get(&name.text) {
                Some(first) => errors.push(
                    Diagnostic::new(
                        Code::DuplicateTunable,
                        format!("tunable number `{}` is declared twice", name.text),
                        name.span,
                    )
                    .with_primary("second declaration")
                    .with_label(first.name_span, "first declared here")
                    .with_help("declare a name once (`NUMBER in [lo, hi] as NAME`) and write `NAME` or `-NAME` elsewhere"),
                ),
                None => {
                    declared.insert(
                        name.text.clone(),
                        Declared {
                            value: written,
                            name_span: name.span,
                        },
                    );
                }
            }
        }
        for (value, _, reference, negated) in numbers_mut(&mut resolved) {
            let Some(r) = reference else { continue };
            match declared.get(&r.name.text) {
                Some(d) => {
                    let sign = if r.negated != negated { -1.0 } else { 1.0 };
                    *value = sign * d.value;
                }
                None => {
                    let mut d = Diagnostic::new(
                        Code::UnknownTunable,
                        format!("`{}` is not a declared tunable number", r.name.text),
                        r.name.span,
                    )
                    .with_primary("not declared with `as`");
                    d = if inputs.contains(&r.name.text) {
                        d.with_help(format!(
                            "to use the input `{0}` in a sum, give it a coefficient: `1 * {0}`",
                            r.name.text
                        ))
                    } else {
                        match did_you_mean(&r.name.text, declared.keys().map(String::as_str)) {
                            Some(close) => d.with_help(format!("did you mean `{close}`?")),
                            None => d.with_help(
                                "name a tunable number where it is written, `0.5 in [0.2, 0.8] as NAME`, and write `NAME` or `-NAME` elsewhere",
                            ),
                        }
                    };
                    errors.push(d);
                }
            }
        }
        for d in errors {
            self.error(d);
        }
        Cow::Owned(resolved)
    }

    /// Every tunable number of the controller that made it into the IR, in the order written,
    /// with the places that refer to it.
    pub(super) fn tunables(
        &mut self,
        scope: &Scope<'_>,
        inputs: &[Variable],
        outputs: &[Output],
        written: &[(usize, &ast::Rule, RuleId)],
    ) -> Vec<Tunable> {
        // (place, what is there, automatic name, whether a `-` operator stands before it)
        let mut found: Vec<(Site, Found, String, bool)> = Vec::new();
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
                for (slot, parameter, what, negated) in self.tunable_args(t, scope) {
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
                    let automatic = format!("{}_{}_{parameter}", lowered.name, t.name.text);
                    found.push((site, what, automatic, negated));
                }
            }
        }
        for &(ordinal, rule, id) in written {
            for (k, q) in rule.consequents.iter().enumerate() {
                let Some(weight) = &q.weight else { continue };
                let site = Site::Weight {
                    rule: id,
                    consequent: k,
                };
                let what = match (&weight.bounds, &weight.reference) {
                    (Some(b), _) => Found::Declaration {
                        parameter: "weight".to_string(),
                        number: weight.span,
                        bounds: (**b).clone(),
                    },
                    (None, Some(r)) => Found::Reference {
                        name: r.name.clone(),
                    },
                    (None, None) => continue,
                };
                let automatic = format!("rule{ordinal}_{}_weight", q.variable.text);
                // A `-NAME` weight refers to the negation.
                let negated = weight.reference.as_ref().is_some_and(|r| r.negated);
                found.push((site, what, automatic, negated));
            }
        }
        found.sort_by_key(|(_, what, ..)| match what {
            Found::Declaration { number, .. } => number.start,
            Found::Reference { name } => name.span.start,
        });

        let mut seen: BTreeMap<String, Span> = BTreeMap::new();
        let mut tunables: Vec<Tunable> = Vec::new();
        let mut references = Vec::new();
        for (site, what, automatic, negated) in found {
            match what {
                Found::Declaration {
                    parameter,
                    number,
                    bounds,
                } => {
                    let name = bounds.name.as_ref().map_or(automatic, |n| n.text.clone());
                    if let Some(first) = seen.get(&name) {
                        // A name declared twice was reported when references were resolved.
                        if bounds.name.is_none() {
                            self.error(
                                Diagnostic::new(
                                    Code::DuplicateTunable,
                                    format!("two tunable numbers would both be named `{name}`"),
                                    bounds.span,
                                )
                                .with_primary(format!("`{parameter}` of this term"))
                                .with_label(*first, "the first one")
                                .with_help(
                                    "tunable numbers are named variable_term_parameter: rename a \
                                     variable or term so that the `_`-joined names differ, or name \
                                     the number with `as NAME`",
                                ),
                            );
                        }
                        continue;
                    }
                    seen.insert(name.clone(), bounds.span);
                    tunables.push(Tunable {
                        name,
                        named: bounds.name.is_some(),
                        sites: vec![Placement { site, negated }],
                        lo: bounds.lo,
                        hi: bounds.hi,
                        span: number,
                        bounds_span: bounds.span,
                    });
                }
                Found::Reference { name } => references.push((name, site, negated)),
            }
        }
        // Unknown names were reported when references were resolved.
        for (name, site, negated) in references {
            if let Some(t) = tunables.iter_mut().find(|t| t.named && t.name == name.text) {
                t.sites.push(Placement { site, negated });
            }
        }
        tunables
    }

    /// The tunable arguments of a term (declared or referring): slot, parameter name, what is
    /// there, and whether it holds the negation of the tunable number.
    fn tunable_args(
        &mut self,
        t: &ast::Term,
        scope: &Scope<'_>,
    ) -> Vec<(usize, String, Found, bool)> {
        let mut out = Vec::new();
        let what = |n: &ast::Number| -> Option<(Found, bool)> {
            match (&n.bounds, &n.reference) {
                (Some(b), _) => Some((
                    Found::Declaration {
                        parameter: String::new(),
                        number: n.span,
                        bounds: (**b).clone(),
                    },
                    false,
                )),
                (None, Some(r)) => Some((
                    Found::Reference {
                        name: r.name.clone(),
                    },
                    r.negated,
                )),
                (None, None) => None,
            }
        };
        let of_sum = |s: &ast::SumTerm| -> Option<(Found, bool)> {
            match (&s.bounds, &s.reference) {
                (Some(b), _) => Some((
                    Found::Declaration {
                        parameter: String::new(),
                        number: s.number_span,
                        bounds: (**b).clone(),
                    },
                    s.negated,
                )),
                (None, Some(r)) => Some((
                    Found::Reference {
                        name: r.name.clone(),
                    },
                    s.negated != r.negated,
                )),
                (None, None) => None,
            }
        };
        let named = |found: Found, parameter: String| match found {
            Found::Declaration { number, bounds, .. } => Found::Declaration {
                parameter,
                number,
                bounds,
            },
            reference => reference,
        };
        match t.shape.text.as_str() {
            "points" => {
                for (k, arg) in t.args.iter().enumerate() {
                    if let ast::Arg::Point(x, y, _) = arg {
                        for (axis, n) in [("x", x), ("y", y)] {
                            if let Some((found, negated)) = what(n) {
                                let slot = 2 * k + usize::from(axis == "y");
                                let parameter = format!("{axis}{}", k + 1);
                                out.push((
                                    slot,
                                    parameter.clone(),
                                    named(found, parameter),
                                    negated,
                                ));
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
                    let Some((found, negated)) = of_sum(s) else {
                        continue;
                    };
                    match &s.variable {
                        Some(v) => {
                            if let Some((id, _)) = scope.input(&v.text) {
                                let parameter = v.text.clone();
                                out.push((
                                    id.index(),
                                    parameter.clone(),
                                    named(found, parameter),
                                    negated,
                                ));
                            }
                        }
                        None if constants == 1 => {
                            let parameter = "constant".to_string();
                            out.push((
                                scope.inputs.len(),
                                parameter.clone(),
                                named(found, parameter),
                                negated,
                            ));
                        }
                        None => self.error(
                            Diagnostic::new(
                                Code::ShapeArgument,
                                "a tunable constant of `linear` must be its only constant",
                                match &found {
                                    Found::Declaration { bounds, .. } => bounds.span,
                                    Found::Reference { name } => name.span,
                                },
                            )
                            .with_primary("one of several constants")
                            .with_help("add the constants into one and make that one tunable"),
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
                        if let ([s], Some(parameter)) = (terms.as_slice(), names.get(slot)) {
                            if let Some((found, negated)) = of_sum(s) {
                                let parameter = parameter.to_string();
                                out.push((
                                    slot,
                                    parameter.clone(),
                                    named(found, parameter),
                                    negated,
                                ));
                            }
                        }
                    }
                }
            }
        }
        out
    }
}
