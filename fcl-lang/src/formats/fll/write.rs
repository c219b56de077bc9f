//! A controller as FLL text, or an error naming what FLL (or fuzzylite's meaning) cannot hold.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use super::terms::class_of;
use crate::formats::fz::{condition, number};
use crate::ir::*;
use crate::span::Span;

/// Why a controller cannot be written as FLL without changing its meaning.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct ExportError {
    /// What cannot be written, naming the construct.
    pub message: String,
    /// Where the construct was written, when it was.
    pub span: Option<Span>,
}

/// Choices the writer cannot make by itself.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WriteOptions {
    /// Sample outputs that are integrated exactly (no `resolution`) at this many midpoints:
    /// fuzzylite has no exact integration. `None`: such an output is an error.
    pub resolution: Option<u32>,
}

/// The FLL text of a controller; outputs without `resolution` are an error.
pub fn write(controller: &Controller) -> Result<String, ExportError> {
    write_with(controller, WriteOptions::default())
}

fn fail(message: String, span: Option<Span>) -> Result<String, ExportError> {
    Err(ExportError { message, span })
}

/// The FLL text of a controller, with the choices in `options`.
pub fn write_with(controller: &Controller, options: WriteOptions) -> Result<String, ExportError> {
    let c = controller;
    if let Some(span) = c.rules.iter().find_map(power_hedge) {
        return Err(ExportError {
            message: "fuzzylite has no power hedge (`power(p)`, the Octave toolkit's `.3`)".into(),
            span: Some(span),
        });
    }
    let mut out = String::new();
    comments(&mut out, "", &c.doc);
    let _ = writeln!(out, "Engine: {}", c.name);
    for v in &c.inputs {
        header(&mut out, "InputVariable", v, true);
        terms(&mut out, c, v, false)?;
    }
    for o in &c.outputs {
        let v = &o.variable;
        header(&mut out, "OutputVariable", v, o.clamp);
        let defuzzifier = match defuzzifier(o, options) {
            Ok(d) => d,
            Err(message) => return fail(message, o.defuzzifier_span.or(Some(v.name_span))),
        };
        if o.defuzzifier.is_weighted() {
            weighted_sums_match(c, o)?;
        }
        // fuzzylite ignores it on weighted outputs; written so that the file reads back the same.
        let aggregation = aggregation(o.operators(c.operators).aggregation);
        let _ = writeln!(out, "  aggregation: {aggregation}");
        let _ = writeln!(out, "  defuzzifier: {defuzzifier}");
        let default = match o.default.is_nan() {
            true => "nan".to_string(),
            false => number(o.default),
        };
        let _ = writeln!(out, "  default: {default}");
        let _ = writeln!(out, "  lock-previous: {}", o.hold);
        terms(&mut out, c, v, o.defuzzifier.is_weighted())?;
    }
    out.push_str("RuleBlock: rules\n  enabled: true\n");
    let _ = writeln!(out, "  conjunction: {}", tnorm(c.operators.and));
    let _ = writeln!(out, "  disjunction: {}", snorm(c.operators.or));
    // fuzzylite's weighted defuzzifiers ignore it; written so that the file reads back the same.
    let implication = tnorm(c.operators.implication.tnorm());
    let _ = writeln!(out, "  implication: {implication}");
    out.push_str("  activation: General\n");
    for (i, r) in c.rules.iter().enumerate() {
        comments(&mut out, "  ", &r.doc);
        let Ok(antecedent) = condition(c, &r.antecedent, true) else {
            let span = negated_group(&r.antecedent);
            return fail(
                format!("rule {}: `not (...)` around a group cannot be written in FLL (fuzzylite negates single propositions only)", i + 1),
                span,
            );
        };
        let weight = r.consequents[0].weight;
        if r.consequents.iter().any(|q| q.weight != weight) {
            return fail(
                format!("rule {}: conclusions with different weights cannot be written in FLL (one `with` per rule); split the rule", i + 1),
                Some(r.span),
            );
        }
        let conclusions: Vec<String> = r
            .consequents
            .iter()
            .map(|q| {
                let o = &c.outputs[q.output.index()].variable;
                let hedges: String = q
                    .hedges
                    .iter()
                    .map(|h| crate::formats::fz::hedge_word(*h) + " ")
                    .collect();
                format!("{} is {hedges}{}", o.name, o.terms[q.term.index()].name)
            })
            .collect();
        let with = if weight == 1.0 {
            String::new()
        } else {
            format!(" with {}", number(weight))
        };
        // fuzzylite hedges one activation in place, so a hedged conclusion would pass its
        // hedges on to the ones after it: then each conclusion gets a rule of its own.
        let carries = r
            .consequents
            .iter()
            .rev()
            .skip(1)
            .any(|q| !q.hedges.is_empty());
        let lines = if carries {
            conclusions
        } else {
            vec![conclusions.join(" and ")]
        };
        for line in lines {
            let _ = writeln!(out, "  rule: if {antecedent} then {line}{with}");
        }
    }
    Ok(out)
}

/// Where a rule uses `power(p)`, on a condition or a conclusion.
fn power_hedge(r: &Rule) -> Option<Span> {
    fn in_expr(e: &Expr) -> Option<Span> {
        match e {
            Expr::Is { hedges, span, .. } | Expr::Concluded { hedges, span, .. } => hedges
                .iter()
                .any(|h| matches!(h, Hedge::Power(_)))
                .then_some(*span),
            Expr::And(items, _) | Expr::Or(items, _) => items.iter().find_map(in_expr),
            Expr::Not(inner, _) => in_expr(inner),
        }
    }
    in_expr(&r.antecedent).or_else(|| {
        r.consequents
            .iter()
            .find(|q| q.hedges.iter().any(|h| matches!(h, Hedge::Power(_))))
            .map(|q| q.span)
    })
}

fn negated_group(e: &Expr) -> Option<Span> {
    match e {
        Expr::Not(inner, span) => match inner.as_ref() {
            Expr::Is { .. } | Expr::Concluded { .. } => None,
            _ => Some(*span),
        },
        Expr::And(items, _) | Expr::Or(items, _) => items.iter().find_map(negated_group),
        Expr::Is { .. } | Expr::Concluded { .. } => None,
    }
}

fn comments(out: &mut String, indent: &str, lines: &[String]) {
    for line in crate::formats::doc_lines(lines) {
        let sep = if line.is_empty() { "" } else { " " };
        let _ = writeln!(out, "{indent}#{sep}{line}");
    }
}

fn header(out: &mut String, kind: &str, v: &Variable, lock: bool) {
    comments(out, "", &v.doc);
    let _ = writeln!(out, "{kind}: {}", v.name);
    if let Some(unit) = &v.unit {
        let _ = writeln!(out, "  # unit: {unit}");
    }
    out.push_str("  enabled: true\n");
    let _ = writeln!(
        out,
        "  range: {} {}",
        number(v.range.lo),
        number(v.range.hi)
    );
    // Ours clamps inputs to their ranges, and outputs unless `clamp = false`; so does
    // fuzzylite with lock-range.
    let _ = writeln!(out, "  lock-range: {lock}");
}

fn terms(
    out: &mut String,
    c: &Controller,
    v: &Variable,
    weighted: bool,
) -> Result<(), ExportError> {
    for t in &v.terms {
        if let Shape::Function(f) = &t.shape {
            comments(out, "  ", &t.doc);
            let text = crate::formats::fz::formula_text(f, c);
            let _ = writeln!(out, "  term: {} Function {text}", t.name);
            continue;
        }
        // A weighted output's singleton is its value, which is what FLL's Constant means
        // (it reads back as `constant`, the same function).
        let as_written = match t.shape {
            Shape::Singleton { x } if weighted => Shape::Constant { value: x },
            ref other => other.clone(),
        };
        let (class, params) = class_of(&as_written).map_err(|why| ExportError {
            message: format!(
                "term `{}` of `{}`: `{}` cannot be written in FLL: {why}",
                t.name,
                v.name,
                t.shape.keyword()
            ),
            span: Some(t.shape_span),
        })?;
        comments(out, "  ", &t.doc);
        let params: Vec<String> = params.into_iter().map(number).collect();
        let _ = writeln!(out, "  term: {} {class} {}", t.name, params.join(" "));
    }
    Ok(())
}

fn defuzzifier(o: &Output, options: WriteOptions) -> Result<String, String> {
    let name = o.variable.name.as_str();
    if o.resolution.is_some() && o.grid == Grid::Endpoints && !o.defuzzifier.is_weighted() {
        return Err(format!("output `{name}` is sampled at points including both ends (`samples = N`, MATLAB's grid), which fuzzylite cannot do: it samples at cell midpoints (`resolution = N`)"));
    }
    let resolution = || {
        o.resolution.or(options.resolution).ok_or_else(|| {
            format!("output `{name}` is integrated exactly, which fuzzylite cannot do: set `resolution = N` on it (fuzzylite samples at N midpoints, as ours then does) or give the export one (`fuzzc convert --resolution N`)")
        })
    };
    Ok(match o.defuzzifier {
        Defuzzifier::Centroid => format!("Centroid {}", resolution()?),
        Defuzzifier::SmallestOfMaximum => format!("SmallestOfMaximum {}", resolution()?),
        Defuzzifier::LargestOfMaximum => format!("LargestOfMaximum {}", resolution()?),
        Defuzzifier::Bisector => {
            return Err(format!("output `{name}`: fuzzylite's Bisector is another algorithm than our `bisector` (alternate sweeps from both ends); it cannot be written without changing the output"))
        }
        // pyfuzzylite 8's MeanOfMaximum is ours sampled: the mean of every sample at the
        // height (fuzzylite 6 averages the first plateau only, which one plateau agrees with).
        Defuzzifier::MeanOfMaximum => format!("MeanOfMaximum {}", resolution()?),
        Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum => {
            let kind = if o.variable.terms.iter().all(|t| t.shape.is_monotonic()) {
                "Tsukamoto"
            } else if o.variable.terms.iter().any(|t| t.shape.is_monotonic()) {
                return Err(format!("output `{name}` mixes Tsukamoto (monotonic) and Takagi-Sugeno terms, which fuzzylite evaluates as one kind"));
            } else {
                "TakagiSugeno"
            };
            let method = if o.defuzzifier == Defuzzifier::WeightedSum {
                "WeightedSum"
            } else {
                "WeightedAverage"
            };
            format!("{method} {kind}")
        }
    })
}

/// fuzzylite adds the activations of a weighted term concluded by several rules; ours combines
/// them with the controller's aggregation. Same numbers only for `sum`, or single conclusions.
fn weighted_sums_match(c: &Controller, o: &Output) -> Result<(), ExportError> {
    // A Tsukamoto term is inverted per activation there, at its aggregate here: only single
    // conclusions agree, whatever the aggregation.
    let tsukamoto = o.variable.terms.iter().all(|t| t.shape.is_monotonic());
    let own = o.operators(c.operators).aggregation;
    if own == Aggregation::Sum && !tsukamoto {
        return Ok(());
    }
    let id = c.output(&o.variable.name);
    let mut count: BTreeMap<TermId, Vec<Span>> = BTreeMap::new();
    for r in &c.rules {
        for q in r.consequents.iter().filter(|q| Some(q.output) == id) {
            count.entry(q.term).or_default().push(q.span);
        }
    }
    match count.iter().find(|(_, spans)| spans.len() > 1) {
        Some((term, spans)) => Err(ExportError {
            message: format!(
                "weighted output `{}`: term `{}` is concluded by {} rules and combined with `aggregation = {}`; fuzzylite adds them. Use `aggregation = sum` or one rule per term",
                o.variable.name,
                o.variable.terms[term.index()].name,
                spans.len(),
                crate::formats::fz::aggregation(own)
            ),
            span: Some(spans[1]),
        }),
        None => Ok(()),
    }
}

fn tnorm(t: TNorm) -> &'static str {
    match t {
        TNorm::Min => "Minimum",
        TNorm::Prod => "AlgebraicProduct",
        TNorm::Lukasiewicz => "BoundedDifference",
        TNorm::Drastic => "DrasticProduct",
        TNorm::Einstein => "EinsteinProduct",
        TNorm::Hamacher => "HamacherProduct",
        TNorm::Nilpotent => "NilpotentMinimum",
    }
}

fn snorm(s: SNorm) -> &'static str {
    match s {
        SNorm::Max => "Maximum",
        SNorm::ProbSum => "AlgebraicSum",
        SNorm::BoundedSum => "BoundedSum",
        SNorm::DrasticSum => "DrasticSum",
        SNorm::EinsteinSum => "EinsteinSum",
        SNorm::HamacherSum => "HamacherSum",
        SNorm::NilpotentMax => "NilpotentMaximum",
    }
}

fn aggregation(a: Aggregation) -> &'static str {
    match a {
        Aggregation::Max => "Maximum",
        Aggregation::Sum => "UnboundedSum",
        Aggregation::ProbSum => "AlgebraicSum",
        Aggregation::BoundedSum => "BoundedSum",
        Aggregation::DrasticSum => "DrasticSum",
        Aggregation::EinsteinSum => "EinsteinSum",
        Aggregation::HamacherSum => "HamacherSum",
        Aggregation::NilpotentMax => "NilpotentMaximum",
    }
}
