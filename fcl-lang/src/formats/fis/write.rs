//! The `.fis` text of a controller, or why it cannot be written without changing its meaning.

use std::fmt::Write as _;

use super::{AGGREGATIONS, DEFUZZIFIERS, IMPLICATIONS, SAMPLES, SNORMS, TNORMS};
use crate::display::number;
use crate::ir::*;
use crate::span::Span;

/// Why a controller cannot be written as `.fis` without changing its meaning.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{message}")]
pub struct ExportError {
    /// What cannot be written, naming the construct.
    pub message: String,
    /// Where the construct was written, when it was.
    pub span: Option<Span>,
}

fn fail<T>(message: String, span: Option<Span>) -> Result<T, ExportError> {
    Err(ExportError { message, span })
}

/// The first MATLAB name of a method in a table.
fn name_of<T: PartialEq>(table: &[(&'static str, T)], value: &T) -> Option<&'static str> {
    table.iter().find(|(_, v)| v == value).map(|(n, _)| *n)
}

/// The `.fis` text of a controller.
pub fn write(c: &Controller) -> Result<String, ExportError> {
    let tsukamoto = c.outputs.iter().find(|o| {
        o.defuzzifier.is_weighted() && o.variable.terms.iter().any(|t| t.shape.is_monotonic())
    });
    if let Some(o) = tsukamoto {
        return fail(
            format!("output `{}` is a Tsukamoto output (monotonic terms, weighted): .fis sugeno outputs are constant or linear", o.variable.name),
            o.defuzzifier_span,
        );
    }
    if let Some(r) = c.rules.iter().find(|r| r.antecedent.reads_outputs()) {
        return fail(
            "a condition on an output (a chained rule) .fis cannot write: its rules read inputs only".into(),
            Some(r.antecedent.span()),
        );
    }
    let sugeno = c
        .outputs
        .first()
        .is_some_and(|o| o.defuzzifier.is_weighted());
    let defuzzifier = c
        .outputs
        .first()
        .map_or(Defuzzifier::Centroid, |o| o.defuzzifier);
    for o in &c.outputs {
        let name = &o.variable.name;
        if o.defuzzifier != defuzzifier {
            return fail(
                format!("output `{name}` is defuzzified by another method than the first output: a .fis system has one `DefuzzMethod`"),
                o.defuzzifier_span,
            );
        }
        if o.hold {
            return fail(
                format!("output `{name}` holds its last value where no rule fires (`default = hold(...)`), and a .fis system has no state: write a plain `default`"),
                o.default_span,
            );
        }
        let middle = 0.5 * (o.variable.range.lo + o.variable.range.hi);
        if o.default != middle {
            return fail(
                format!("output `{name}` defaults to {}, but MATLAB answers the middle of the range ({}) where no rule fires: set `default = {}`", number(o.default), number(middle), number(middle)),
                o.default_span,
            );
        }
        if o.clamp == sugeno {
            return fail(
                format!("output `{name}` is {}clamped to its range, and MATLAB clamps mamdani outputs only: {}", if o.clamp { "" } else { "not " }, if sugeno { "set `clamp = false` on it" } else { "remove `clamp = false`" }),
                o.defuzzifier_span,
            );
        }
        if !sugeno && (o.resolution != Some(SAMPLES) || o.grid != Grid::Endpoints) {
            return fail(
                format!("output `{name}` is not sampled as MATLAB samples it: set `samples = {SAMPLES}` on it (101 points with both ends, the trapezoid rule)"),
                o.defuzzifier_span,
            );
        }
    }
    let ops = c.operators;
    if !sugeno {
        if let Some(o) = c.outputs.iter().find(|o| o.aggregation.is_some()) {
            return fail(
                format!(
                    "output `{}` has its own aggregation; a .fis system has one aggMethod for every output",
                    o.variable.name
                ),
                o.defuzzifier_span,
            );
        }
    }
    if sugeno && concludes_a_term_twice(c) {
        return fail(
            "a weighted output concludes one term in several rules under an aggregation other than `sum`; MATLAB weighs every rule on its own: set `aggregation = sum`".into(),
            None,
        );
    }
    let and = name_of(TNORMS, &ops.and);
    let or = name_of(SNORMS, &ops.or);
    let (Some(and), Some(or)) = (and, or) else {
        return fail(
            "the `and` or `or` operator has no .fis name (MATLAB and Octave's toolkit have min, prod, lukasiewicz, einstein, hamacher, drastic and their duals)".into(),
            None,
        );
    };
    let (imp, agg) = if sugeno {
        ("prod", "sum")
    } else {
        let imp = name_of(IMPLICATIONS, &ops.implication);
        let agg = name_of(AGGREGATIONS, &ops.aggregation);
        let (Some(imp), Some(agg)) = (imp, agg) else {
            return fail(
                format!(
                    "`implication = {}` with `aggregation = {}`: .fis has no name for one of them (the nilpotent norms)",
                    crate::formats::fz::implication(ops.implication),
                    crate::formats::fz::aggregation(ops.aggregation)
                ),
                None,
            );
        };
        (imp, agg)
    };
    let defuzz = name_of(DEFUZZIFIERS, &defuzzifier).unwrap_or("centroid");
    let rules = rules(c)?;
    let mut out = String::new();
    for line in crate::formats::doc_lines(&c.doc) {
        let _ = writeln!(out, "% {line}");
    }
    let _ = writeln!(out, "[System]");
    let _ = writeln!(out, "Name='{}'", c.name);
    let _ = writeln!(out, "Type='{}'", if sugeno { "sugeno" } else { "mamdani" });
    let _ = writeln!(out, "Version=2.0");
    let _ = writeln!(out, "NumInputs={}", c.inputs.len());
    let _ = writeln!(out, "NumOutputs={}", c.outputs.len());
    let _ = writeln!(out, "NumRules={}", rules.len());
    let _ = writeln!(out, "AndMethod='{and}'");
    let _ = writeln!(out, "OrMethod='{or}'");
    let _ = writeln!(out, "ImpMethod='{imp}'");
    let _ = writeln!(out, "AggMethod='{agg}'");
    let _ = writeln!(out, "DefuzzMethod='{defuzz}'");
    for (k, v) in c.inputs.iter().enumerate() {
        variable(
            &mut out,
            &format!("Input{}", k + 1),
            v,
            c.inputs.len(),
            false,
        )?;
    }
    for (k, o) in c.outputs.iter().enumerate() {
        variable(
            &mut out,
            &format!("Output{}", k + 1),
            &o.variable,
            c.inputs.len(),
            sugeno,
        )?;
    }
    let _ = writeln!(out, "\n[Rules]");
    for r in rules {
        let _ = writeln!(out, "{r}");
    }
    Ok(out)
}

/// Whether an output that does not sum its activations concludes one term in several rules.
fn concludes_a_term_twice(c: &Controller) -> bool {
    let mut seen = std::collections::BTreeSet::new();
    c.rules
        .iter()
        .flat_map(|r| &r.consequents)
        .filter(|q| {
            c.outputs[q.output.index()]
                .operators(c.operators)
                .aggregation
                != Aggregation::Sum
        })
        .any(|q| !seen.insert((q.output, q.term)))
}

fn variable(
    out: &mut String,
    header: &str,
    v: &Variable,
    inputs: usize,
    weighted: bool,
) -> Result<(), ExportError> {
    let _ = writeln!(out, "\n[{header}]");
    // Comments MATLAB skips: what `.fis` has no place for.
    for line in crate::formats::doc_lines(&v.doc) {
        let _ = writeln!(out, "% {line}");
    }
    if let Some(unit) = &v.unit {
        let _ = writeln!(out, "% unit: {unit}");
    }
    let _ = writeln!(out, "Name='{}'", v.name);
    let _ = writeln!(out, "Range=[{} {}]", number(v.range.lo), number(v.range.hi));
    let _ = writeln!(out, "NumMFs={}", v.terms.len());
    for (k, t) in v.terms.iter().enumerate() {
        let (kind, params) = mf(t, v, inputs, weighted)?;
        let params: Vec<String> = params.into_iter().map(number).collect();
        let _ = writeln!(
            out,
            "MF{}='{}':'{kind}',[{}]",
            k + 1,
            t.name,
            params.join(" ")
        );
    }
    Ok(())
}

fn mf(
    t: &Term,
    v: &Variable,
    inputs: usize,
    weighted: bool,
) -> Result<(&'static str, Vec<f64>), ExportError> {
    Ok(match t.shape.clone() {
        Shape::Triangle { a, b, c } => ("trimf", vec![a, b, c]),
        Shape::Trapezoid { a, b, c, d } => ("trapmf", vec![a, b, c, d]),
        Shape::Gauss { mean, sigma } => ("gaussmf", vec![sigma, mean]),
        Shape::Gauss2 {
            mean1,
            sigma1,
            mean2,
            sigma2,
        } => ("gauss2mf", vec![sigma1, mean1, sigma2, mean2]),
        Shape::Bell {
            center,
            width,
            slope,
        } => ("gbellmf", vec![width, slope, center]),
        Shape::Sigmoid { inflection, slope } => ("sigmf", vec![slope, inflection]),
        Shape::PSigmoid {
            left,
            rising,
            falling,
            right,
        } => ("psigmf", vec![rising, left, falling, right]),
        Shape::DSigmoid {
            left,
            rising,
            falling,
            right,
        } => {
            if super::dsigmf_goes_negative(&t.shape, v.range) {
                return fail(
                    format!("term `{}`: MATLAB's dsigmf is max(0, s1 - s2), not |s1 - s2|, and the second sigmoid is the larger somewhere in the range", t.name),
                    Some(t.shape_span),
                );
            }
            ("dsigmf", vec![rising, left, falling, right])
        }
        Shape::S { start, end } => ("smf", vec![start, end]),
        Shape::Z { start, end } => ("zmf", vec![start, end]),
        Shape::Pi { a, b, c, d } => ("pimf", vec![a, b, c, d]),
        Shape::Ramp { start, end } if start < end => ("linsmf", vec![start, end]),
        Shape::Ramp { start, end } => ("linzmf", vec![end, start]),
        // fuzzylite's names: MATLAB and the Octave toolkit have no such functions.
        Shape::Rectangle { start, end } => ("rectmf", vec![start, end]),
        Shape::Concave { inflection, end } => ("concavemf", vec![inflection, end]),
        Shape::Cosine { center, width } => ("cosinemf", vec![center, width]),
        Shape::Spike { center, width } => ("spikemf", vec![center, width]),
        Shape::Points(points) => (
            "discretemf",
            points.iter().flat_map(|(x, y)| [*x, *y]).collect(),
        ),
        Shape::Constant { value } => ("constant", vec![value]),
        // A weighted output's singleton is the value it stands for.
        Shape::Singleton { x } if weighted => ("constant", vec![x]),
        Shape::Linear {
            mut coefficients,
            constant,
        } => {
            coefficients.resize(inputs, 0.0);
            coefficients.push(constant);
            ("linear", coefficients)
        }
        other => {
            return fail(
                format!(
                    "term `{}`: `{}` has no .fis membership function",
                    t.name,
                    other.keyword()
                ),
                Some(t.shape_span),
            )
        }
    })
}

/// One `.fis` rule line per rule (or per group of conclusions of one weight).
fn rules(c: &Controller) -> Result<Vec<String>, ExportError> {
    let mut lines = Vec::new();
    for r in &c.rules {
        let (indices, connection) = condition(c, &r.antecedent).ok_or_else(|| ExportError {
            message: "a condition .fis cannot write: it is one `and` or one `or` of propositions, each input at most once, hedged only by `not`, `very`, `somewhat`".into(),
            span: Some(r.antecedent.span()),
        })?;
        let mut groups: Vec<(f64, Vec<Option<&Consequent>>)> = Vec::new();
        for q in &r.consequents {
            let slot = groups
                .iter_mut()
                .find(|(w, g)| *w == q.weight && g[q.output.index()].is_none());
            match slot {
                Some((_, g)) => g[q.output.index()] = Some(q),
                None => {
                    let mut g = vec![None; c.outputs.len()];
                    g[q.output.index()] = Some(q);
                    groups.push((q.weight, g));
                }
            }
        }
        for (weight, group) in groups {
            let mut outs: Vec<String> = Vec::new();
            for q in &group {
                outs.push(match q {
                    None => "0".to_string(),
                    Some(q) => conclusion(c, q)?,
                });
            }
            lines.push(format!(
                "{}, {} ({}) : {connection}",
                indices.join(" "),
                outs.join(" "),
                number(weight)
            ));
        }
    }
    Ok(lines)
}

/// A conclusion's term index, with the toolkit's suffix for a hedged sugeno one (its power is
/// 1 / the suffix's: `.2` is a square root, `somewhat`; `.05` a square, `very`).
fn conclusion(c: &Controller, q: &Consequent) -> Result<String, ExportError> {
    let index = q.term.index() + 1;
    let weighted = c.outputs[q.output.index()].defuzzifier.is_weighted();
    match (q.hedges.as_slice(), weighted) {
        ([], _) => Ok(index.to_string()),
        ([Hedge::Somewhat], true) => Ok(format!("{index}.2")),
        ([Hedge::Very], true) => Ok(format!("{index}.05")),
        ([Hedge::Power(q)], true) if power_suffix(1.0 / q).is_some() => {
            Ok(format!("{index}{}", power_suffix(1.0 / q).unwrap_or_default()))
        }
        _ => fail(
            "a hedged conclusion .fis cannot write: the toolkit hedges sugeno conclusions with one `very` or `somewhat`, mamdani ones not at all".into(),
            Some(q.span),
        ),
    }
}

/// The toolkit's suffix for the power `p`: `.XY` is the power `XY / 10` (`.30` cubes), so only
/// tenths from 0.1 to 9.9 have one.
fn power_suffix(p: f64) -> Option<String> {
    let tenths = (p * 10.0).round();
    ((p * 10.0 - tenths).abs() < 1e-9 && (1.0..=99.0).contains(&tenths))
        .then(|| format!(".{:02}", tenths as u32))
}

/// The input indices (with `-` and hedge suffixes) and the connection (1 and, 2 or).
fn condition(c: &Controller, e: &Expr) -> Option<(Vec<String>, u8)> {
    let (parts, connection) = match e {
        Expr::And(parts, _) => (parts.as_slice(), 1),
        Expr::Or(parts, _) => (parts.as_slice(), 2),
        Expr::Is { .. } => (std::slice::from_ref(e), 1),
        Expr::Not(..) | Expr::Concluded { .. } => return None,
    };
    let mut indices = vec!["0".to_string(); c.inputs.len()];
    for p in parts {
        let Expr::Is {
            input,
            hedges,
            term,
            ..
        } = p
        else {
            return None;
        };
        if indices[input.index()] != "0" {
            return None;
        }
        let (not, rest) = match hedges.as_slice() {
            [Hedge::Not, rest @ ..] => (true, rest),
            rest => (false, rest),
        };
        let suffix = match rest {
            [] => String::new(),
            [Hedge::Very] => ".2".to_string(),
            [Hedge::Somewhat] => ".05".to_string(),
            [Hedge::Power(p)] => power_suffix(*p)?,
            _ => return None,
        };
        indices[input.index()] =
            format!("{}{}{suffix}", if not { "-" } else { "" }, term.index() + 1);
    }
    Some((indices, connection))
}
