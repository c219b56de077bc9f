//! Operators: FCL's AND, OR, ACT and ACCU names as `.fz` settings, one set per controller.

use std::collections::BTreeMap;

use super::build::{name, unsupported, Accu, Builder};
use super::parser::{FunctionBlock, Value};
use crate::ast::{self, Name};
use crate::diag::{Code, Diagnostic};
use crate::span::Span;

impl Builder<'_> {
    /// Operators from every rule block (which must agree) and the ACCU of every block.
    pub(super) fn operators(
        &mut self,
        fb: &FunctionBlock,
        accus: Vec<Accu>,
        items: &mut Vec<ast::Item>,
    ) {
        let mut rule_block_accus: Vec<(String, Span)> = Vec::new();
        let mut chosen: BTreeMap<&'static str, (String, Span)> = BTreeMap::new();
        for rb in &fb.rule_blocks {
            let mut and: Option<(&'static str, Span)> = None;
            let mut or: Option<(&'static str, Span)> = None;
            let mut act: Option<(&'static str, Span)> = None;
            for s in &rb.settings {
                let key = s.key.text.to_ascii_uppercase();
                let Some(Value::Word(n)) = s.values.first() else {
                    self.errors.push(unsupported(
                        format!("`{}` takes a name", s.key.text),
                        s.span,
                        "not a name",
                        "write `AND : MIN;`",
                    ));
                    continue;
                };
                let value = n.text.to_ascii_uppercase();
                if value == "NONE" {
                    continue;
                }
                match key.as_str() {
                    "AND" => and = self.lookup(n, TNORMS, "AND").map(|v| (v, n.span)),
                    "OR" => or = self.lookup(n, SNORMS, "OR").map(|v| (v, n.span)),
                    "ACT" => act = self.lookup(n, ACTS, "ACT").map(|v| (v, n.span)),
                    "ACCU" => rule_block_accus.push((value, n.span)),
                    "ENABLED" if value == "TRUE" => {}
                    _ => self.errors.push(unsupported(
                        format!("`{}` is not supported in a RULEBLOCK", s.key.text),
                        s.span,
                        "unsupported setting",
                        "a rule block takes `AND`, `OR`, `ACT`, `ACCU` and rules",
                    )),
                }
            }
            // One of AND / OR alone implies its De Morgan partner, as in IEC 61131-7 and
            // jFuzzyLogic (which pairs HAMACHER with EINSTEIN).
            let span = rb.keyword;
            let (and, or) = match (and, or) {
                (Some(a), Some(o)) => (a, o),
                (Some(a), None) => (a, (dual(a.0), a.1)),
                (None, Some(o)) => ((dual(o.0), o.1), o),
                (None, None) => (("min", span), ("max", span)),
            };
            for (key, (value, at)) in [("and", and), ("or", or)] {
                self.agree(&mut chosen, key, value, at);
            }
            // A block without ACT takes the one written elsewhere: fuzzylite's hybrid files
            // write it only in the block of their Mamdani outputs.
            if let Some((value, at)) = act {
                self.agree(&mut chosen, "implication", value, at);
            }
        }
        if let (false, Some(first)) = (chosen.contains_key("implication"), fb.rule_blocks.first()) {
            chosen.insert("implication", ("min".into(), first.keyword));
        }
        // The controller's aggregation: the rule blocks' ACCU (which must agree); else the
        // first Mamdani output's, then any output's (each output keeps its own, above); else
        // SUM, jFuzzyLogic's when no ACCU is written.
        let from_outputs = accus
            .iter()
            .find(|a| !a.weighted)
            .or(accus.first())
            .map(|a| (a.value.clone(), a.span));
        let controller_accus = if !rule_block_accus.is_empty() {
            rule_block_accus
        } else if let Some(first) = from_outputs {
            vec![first]
        } else {
            vec![(
                "SUM".into(),
                fb.rule_blocks.first().map_or(fb.keyword, |r| r.keyword),
            )]
        };
        for (value, span) in controller_accus {
            if let Some(v) = self.accu_name(&name(&value, span)) {
                self.agree(&mut chosen, "aggregation", v, span);
            }
        }
        for (key, (value, span)) in chosen {
            items.push(ast::Item::Setting(ast::Setting {
                key: name(key, span),
                value: ast::SettingValue::Name(name(&value, span)),
                span,
            }));
        }
    }

    /// The `.fz` aggregation an FCL `ACCU` names, or an error naming the ones there are.
    pub(super) fn accu_name(&mut self, n: &Name) -> Option<&'static str> {
        let accus: Vec<(&str, &'static str)> = ACCU_SUMS.iter().chain(SNORMS).copied().collect();
        self.lookup(n, &accus, "ACCU")
    }

    /// Records an operator; reports one that differs from the first choice.
    fn agree(
        &mut self,
        chosen: &mut BTreeMap<&'static str, (String, Span)>,
        key: &'static str,
        value: &str,
        span: Span,
    ) {
        match chosen.get(key) {
            Some((first, _))
                if first != value
                    && self
                        .errors
                        .iter()
                        .any(|e| e.code == Code::ImportConflict && e.span == span) => {}
            Some((first, first_span)) if first != value => self.errors.push(
                Diagnostic::new(
                    Code::ImportConflict,
                    format!("`{key}` is `{first}` in one place and `{value}` in another"),
                    span,
                )
                .with_primary(format!("`{value}` here"))
                .with_label(*first_span, format!("`{first}` here"))
                .with_help(
                    "a controller has one set of operators: make the rule blocks and outputs agree",
                ),
            ),
            Some(_) => {}
            None => {
                chosen.insert(key, (value.to_string(), span));
            }
        }
    }

    fn lookup(
        &mut self,
        n: &Name,
        table: &[(&str, &'static str)],
        what: &str,
    ) -> Option<&'static str> {
        let upper = n.text.to_ascii_uppercase();
        if let Some((_, v)) = table.iter().find(|(k, _)| *k == upper) {
            return Some(v);
        }
        let help = if upper == "NSUM" {
            "NSUM is a global normalisation in IEC 61131-7 (which no defuzzifier notices: use SUM) \
             but jFuzzyLogic computes it point by point as BSUM: write the one you mean"
                .to_string()
        } else {
            format!(
                "`{what}` takes one of {}",
                table
                    .iter()
                    .map(|(k, _)| format!("`{k}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        self.errors.push(unsupported(
            format!("`{what} : {}` is not supported", n.text),
            n.span,
            "unsupported operator",
            &help,
        ));
        None
    }
}

/// FCL t-norm names (IEC, jFuzzyLogic, fuzzylite) and the `.fz` value.
const TNORMS: &[(&str, &str)] = &[
    ("MIN", "min"),
    ("PROD", "prod"),
    ("BDIF", "lukasiewicz"),
    ("DMIN", "drastic"),
    ("DPROD", "drastic"),
    ("NIPMIN", "nilpotent"),
    ("NMIN", "nilpotent"),
    ("HAMACHER", "hamacher"),
    ("HPROD", "hamacher"),
    ("EPROD", "einstein"),
];
/// FCL s-norm names and the `.fz` value.
const SNORMS: &[(&str, &str)] = &[
    ("MAX", "max"),
    ("ASUM", "probsum"),
    ("PROBOR", "probsum"),
    ("BSUM", "bounded_sum"),
    ("DMAX", "drastic_sum"),
    ("DSUM", "drastic_sum"),
    ("NIPMAX", "nilpotent_max"),
    ("NMAX", "nilpotent_max"),
    ("EINSTEIN", "einstein_sum"),
    ("ESUM", "einstein_sum"),
    ("HSUM", "hamacher_sum"),
];
/// ACT: any t-norm (fuzzylite writes `EPROD`, `HPROD`, ... for its other implications).
const ACTS: &[(&str, &str)] = TNORMS;
/// ACCU: SUM, which is no s-norm, and every OR operator.
const ACCU_SUMS: &[(&str, &str)] = &[
    ("SUM", "sum"),
    ("UNBOUNDEDSUM", "sum"), // fuzzylite writes class names it has no FCL word for
];

/// The partner an AND or OR implies when only one is written.
fn dual(op: &'static str) -> &'static str {
    match op {
        "min" => "max",
        "max" => "min",
        "prod" => "probsum",
        "probsum" => "prod",
        "lukasiewicz" => "bounded_sum",
        "bounded_sum" => "lukasiewicz",
        "drastic" => "drastic_sum",
        "drastic_sum" => "drastic",
        "nilpotent" => "nilpotent_max",
        "nilpotent_max" => "nilpotent",
        "hamacher" => "einstein_sum",
        "einstein_sum" => "hamacher",
        "einstein" => "einstein_sum",
        _ => "hamacher",
    }
}
