//! IR to FCL text in one of three dialects; what a dialect cannot say is an [`ExportError`].

use std::fmt::Write as _;

use super::{Dialect, ExportError};
use crate::formats::fz;
use crate::ir::*;

/// Writes one controller as a function block.
pub(crate) fn write(c: &Controller, dialect: Dialect) -> Result<String, ExportError> {
    let w = Writer { c, dialect };
    w.controller()
}

struct Writer<'c> {
    c: &'c Controller,
    dialect: Dialect,
}

/// Shortest text that reads back as the same f64.
fn num(v: f64) -> String {
    if v == 0.0 {
        "0".to_string() // also for -0.0, which FCL readers may not take
    } else {
        crate::display::number(v)
    }
}

fn doc(out: &mut String, indent: &str, lines: &[String]) {
    for line in crate::formats::doc_lines(lines) {
        if line.is_empty() {
            let _ = writeln!(out, "{indent}///");
        } else {
            let _ = writeln!(out, "{indent}/// {line}");
        }
    }
}

/// Words an FCL reader takes as keywords where a name may stand.
const RESERVED: &[&str] = &[
    "IF",
    "IS",
    "AND",
    "OR",
    "NOT",
    "THEN",
    "WITH",
    "TERM",
    "RULE",
    "RANGE",
    "METHOD",
    "DEFAULT",
    "ACCU",
    "ACT",
    "END_VAR",
    "END_FUZZIFY",
    "END_DEFUZZIFY",
    "END_RULEBLOCK",
    "END_FUNCTION_BLOCK",
    "VAR_INPUT",
    "VAR_OUTPUT",
    "FUZZIFY",
    "DEFUZZIFY",
    "RULEBLOCK",
    "FUNCTION_BLOCK",
    "REAL",
    "NC",
    "VERY",
    "SOMEWHAT",
    "EXTREMELY",
    "SELDOM",
    "ANY",
    "NAN",
    "INF",
    "ENABLED",
    "LOCK",
    "OPTION",
];

impl Writer<'_> {
    fn err(
        &self,
        construct: impl Into<String>,
        location: impl Into<String>,
        help: &str,
    ) -> ExportError {
        ExportError {
            dialect: self.dialect,
            controller: self.c.name.clone(),
            construct: construct.into(),
            location: location.into(),
            help: help.to_string(),
        }
    }

    fn name<'n>(&self, n: &'n str, what: &str) -> Result<&'n str, ExportError> {
        let identifier = n
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && n.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if !identifier {
            return Err(self.err(
                format!("the name `{n}`, not an FCL identifier"),
                what,
                "FCL names are letters, digits and `_`, not starting with a digit",
            ));
        }
        if RESERVED.iter().any(|k| k.eq_ignore_ascii_case(n)) {
            return Err(self.err(
                format!("the name `{n}`, an FCL keyword"),
                what,
                "rename it in the `.fz` file",
            ));
        }
        Ok(n)
    }

    fn controller(&self) -> Result<String, ExportError> {
        let c = self.c;
        let mut out = String::new();
        doc(&mut out, "", &c.doc);
        let _ = writeln!(
            out,
            "FUNCTION_BLOCK {}\n",
            self.name(&c.name, "the controller")?
        );
        let jfl_or_iec = self.dialect != Dialect::Fuzzylite;
        out.push_str("VAR_INPUT\n");
        for v in &c.inputs {
            self.declaration(&mut out, v, jfl_or_iec)?;
        }
        out.push_str("END_VAR\n\nVAR_OUTPUT\n");
        for o in &c.outputs {
            self.declaration(&mut out, &o.variable, false)?;
        }
        out.push_str("END_VAR\n\n");
        for v in &c.inputs {
            let _ = writeln!(out, "FUZZIFY {}", v.name);
            if !jfl_or_iec {
                let _ = writeln!(
                    out,
                    "    RANGE := ({} .. {});",
                    num(v.range.lo),
                    num(v.range.hi)
                );
            }
            self.terms(&mut out, v)?;
            out.push_str("END_FUZZIFY\n\n");
        }
        for o in &c.outputs {
            self.output(&mut out, o)?;
        }
        self.rule_block(&mut out)?;
        out.push_str("END_FUNCTION_BLOCK\n");
        Ok(out)
    }

    fn declaration(&self, out: &mut String, v: &Variable, range: bool) -> Result<(), ExportError> {
        doc(out, "    ", &v.doc);
        let _ = write!(out, "    {} : REAL;", self.name(&v.name, "a variable")?);
        if let Some(unit) = &v.unit {
            let _ = write!(out, " // unit: {unit}");
        }
        out.push('\n');
        if range {
            let _ = writeln!(
                out,
                "    RANGE := ({} .. {});",
                num(v.range.lo),
                num(v.range.hi)
            );
        }
        Ok(())
    }

    fn terms(&self, out: &mut String, v: &Variable) -> Result<(), ExportError> {
        for t in &v.terms {
            // fuzzylite's `x IS any` is what the reader made this term of: the rules say it.
            let any = Shape::Rectangle {
                start: v.range.lo,
                end: v.range.hi,
            };
            if self.dialect == Dialect::Fuzzylite && t.name == "any" && t.shape == any {
                continue;
            }
            doc(out, "    ", &t.doc);
            let shape = self.shape(&t.shape, v, t)?;
            let _ = writeln!(
                out,
                "    TERM {} := {shape};",
                self.name(&t.name, &format!("a term of `{}`", v.name))?
            );
        }
        Ok(())
    }

    fn output(&self, out: &mut String, o: &Output) -> Result<(), ExportError> {
        let v = &o.variable;
        if o.resolution.is_some() {
            return Err(self.err(
                "`resolution` (sampled defuzzification)",
                format!("output `{}`", v.name),
                "FCL has no resolution setting; remove it to export the exact defuzzifier",
            ));
        }
        if o.defuzzifier.is_weighted() && v.terms.iter().any(|t| t.shape.is_monotonic()) {
            return Err(self.err(
                "Tsukamoto terms (monotonic terms of a weighted output)".to_string(),
                format!("output `{}`", v.name),
                "FCL's COGS reads its terms as singletons; FLL (`--to fll`) writes Tsukamoto outputs",
            ));
        }
        let _ = writeln!(out, "DEFUZZIFY {}", self.name(&v.name, "an output")?);
        let _ = writeln!(
            out,
            "    RANGE := ({} .. {});",
            num(v.range.lo),
            num(v.range.hi)
        );
        self.terms(out, v)?;
        let method = match (o.defuzzifier, self.dialect) {
            (Defuzzifier::Centroid, _) => "COG",
            (Defuzzifier::Bisector, _) => "COA",
            (Defuzzifier::SmallestOfMaximum, _) => "LM",
            (Defuzzifier::LargestOfMaximum, _) => "RM",
            (Defuzzifier::MeanOfMaximum, Dialect::JFuzzyLogic | Dialect::Fuzzylite) => "MM",
            (Defuzzifier::WeightedAverage, _) => "COGS",
            (Defuzzifier::WeightedSum, Dialect::Fuzzylite) => "COGSS",
            (d, _) => {
                return Err(self.err(
                    format!("defuzzifier `{}`", fz::defuzzifier(d)),
                    format!("output `{}`", v.name),
                    "IEC 61131-7 has COG, COGS, COA, LM and RM; jFuzzyLogic adds MM, fuzzylite MM and COGSS",
                ))
            }
        };
        let _ = writeln!(out, "    METHOD : {method};");
        // A weighted output without `LOCK : RANGE` is read unclamped (fuzzylite, jFuzzyLogic).
        if o.defuzzifier.is_weighted() && o.clamp {
            if self.dialect != Dialect::Fuzzylite {
                return Err(self.err(
                    "a weighted output clamped to its range".to_string(),
                    format!("output `{}`", v.name),
                    "IEC 61131-7 and jFuzzyLogic leave a COGS value where the rules put it: set `clamp = false` on the output, or write fuzzylite's FCL (`--dialect fuzzylite`: `LOCK : RANGE`)",
                ));
            }
            out.push_str("    LOCK : RANGE;\n");
        }
        let aggregation = o.operators(self.c.operators).aggregation;
        if self.dialect == Dialect::Fuzzylite {
            let _ = writeln!(out, "    ACCU : {};", self.accu(aggregation)?);
        } else if o.aggregation.is_some() {
            // IEC 61131-7 and jFuzzyLogic accumulate in the rule block, once for every output.
            return Err(self.err(
                format!("`aggregation = {}` of one output", fz::aggregation(aggregation)),
                format!("output `{}`", v.name),
                "IEC 61131-7 and jFuzzyLogic have one ACCU for the rule block; fuzzylite's FCL (`--dialect fuzzylite`) has one per DEFUZZIFY block",
            ));
        }
        let implicit = 0.0_f64.max(v.range.lo).min(v.range.hi);
        match (o.hold, self.dialect) {
            (false, _) => {
                let _ = writeln!(out, "    DEFAULT := {};", num(o.default));
            }
            (true, Dialect::Fuzzylite) => {
                let _ = writeln!(out, "    DEFAULT := {} | NC;", num(o.default));
            }
            // IEC's NC has no value before the first; the reader starts it where `.fz` does.
            (true, _) if o.default == implicit => {
                out.push_str("    DEFAULT := NC;\n");
            }
            (true, _) => {
                return Err(self.err(
                    format!("`default = hold({})`", num(o.default)),
                    format!("output `{}`", v.name),
                    "IEC 61131-7's `DEFAULT := NC` starts from no value, read as 0 (or the range's end nearest it); fuzzylite's FCL (`--dialect fuzzylite`) writes `DEFAULT := v | NC`",
                ))
            }
        }
        out.push_str("END_DEFUZZIFY\n\n");
        Ok(())
    }

    fn accu(&self, aggregation: Aggregation) -> Result<&'static str, ExportError> {
        Ok(match (aggregation, self.dialect) {
            (Aggregation::Max, _) => "MAX",
            (Aggregation::BoundedSum, _) => "BSUM",
            (Aggregation::Sum, Dialect::JFuzzyLogic) => "SUM",
            (Aggregation::ProbSum, Dialect::JFuzzyLogic) => "PROBOR",
            (Aggregation::ProbSum, Dialect::Fuzzylite) => "ASUM",
            (Aggregation::Sum, Dialect::Fuzzylite) => "UnboundedSum",
            (Aggregation::DrasticSum, Dialect::Fuzzylite) => "DSUM",
            (Aggregation::EinsteinSum, Dialect::Fuzzylite) => "ESUM",
            (Aggregation::HamacherSum, Dialect::Fuzzylite) => "HSUM",
            (Aggregation::NilpotentMax, Dialect::Fuzzylite) => "NMAX",
            (a, _) => {
                return Err(self.err(
                    format!("aggregation `{}`", fz::aggregation(a)),
                    "the rule block",
                    "IEC 61131-7 accumulates with MAX, BSUM or NSUM; jFuzzyLogic adds SUM and PROBOR; fuzzylite has no plain SUM in FCL",
                ))
            }
        })
    }

    fn rule_block(&self, out: &mut String) -> Result<(), ExportError> {
        let ops = self.c.operators;
        out.push_str("RULEBLOCK rules\n");
        let and = tnorm(ops.and, self.dialect).ok_or_else(|| {
            self.err(
                format!("`and = {}`", fz::tnorm(ops.and)),
                "the rule block",
                "IEC 61131-7 has AND MIN, PROD, BDIF; jFuzzyLogic adds DMIN, NIPMIN, HAMACHER",
            )
        })?;
        let or = snorm(ops.or, self.dialect).ok_or_else(|| {
            self.err(
                format!("`or = {}`", fz::snorm(ops.or)),
                "the rule block",
                "IEC 61131-7 has OR MAX, ASUM, BSUM; jFuzzyLogic adds DMAX, NIPMAX, EINSTEIN",
            )
        })?;
        let _ = writeln!(out, "    AND : {and};");
        if self.dialect == Dialect::JFuzzyLogic {
            // jFuzzyLogic sets AND and OR as a pair, the last one written winning both.
            if super::jfl_pair(ops.and) != ops.or {
                return Err(self.err(
                    format!("`and = {}` with `or = {}`", fz::tnorm(ops.and), fz::snorm(ops.or)),
                    "the rule block",
                    "jFuzzyLogic pairs each AND with one OR (MIN/MAX, PROD/ASUM, BDIF/BSUM, DMIN/DMAX, NIPMIN/NIPMAX, HAMACHER/EINSTEIN)",
                ));
            }
        } else {
            let _ = writeln!(out, "    OR : {or};");
        }
        let act = match (ops.implication, self.dialect) {
            (Implication::Min, _) => "MIN",
            (Implication::Prod, _) => "PROD",
            // fuzzylite's FCL names its other implications as its AND operators.
            (Implication::Lukasiewicz, Dialect::Fuzzylite) => "BDIF",
            (Implication::Drastic, Dialect::Fuzzylite) => "DPROD",
            (Implication::Einstein, Dialect::Fuzzylite) => "EPROD",
            (Implication::Hamacher, Dialect::Fuzzylite) => "HPROD",
            (Implication::Nilpotent, Dialect::Fuzzylite) => "NMIN",
            (other, _) => {
                return Err(self.err(
                    format!("`implication = {}`", fz::implication(other)),
                    "the rule block",
                    "IEC 61131-7 and jFuzzyLogic activate with MIN or PROD only; fuzzylite's FCL (`--dialect fuzzylite`) has every t-norm",
                ))
            }
        };
        let _ = writeln!(out, "    ACT : {act};");
        if self.dialect != Dialect::Fuzzylite {
            let _ = writeln!(
                out,
                "    ACCU : {};",
                self.accu(self.c.operators.aggregation)?
            );
        }
        out.push('\n');
        // A rule concluding an output twice is written as one rule per conclusion group.
        let mut number = 0;
        for r in &self.c.rules {
            doc(out, "    ", &r.doc);
            for group in crate::formats::conclusion_groups(r) {
                // fuzzylite hedges one activation in place: a hedged conclusion before another
                // would pass its hedges on, so then each conclusion gets a rule of its own.
                let carries = group.iter().rev().skip(1).any(|q| !q.hedges.is_empty());
                let parts: Vec<Vec<&Consequent>> = match carries {
                    true => group.iter().map(|q| vec![*q]).collect(),
                    false => vec![group],
                };
                for part in parts {
                    number += 1;
                    let _ = writeln!(out, "    RULE {number} : {}", self.rule(r, &part, number)?);
                }
            }
        }
        out.push_str("END_RULEBLOCK\n\n");
        Ok(())
    }

    fn kw(&self, upper: &'static str) -> String {
        if self.dialect == Dialect::Fuzzylite {
            upper.to_ascii_lowercase()
        } else {
            upper.to_string()
        }
    }

    fn rule(
        &self,
        r: &Rule,
        conclusions: &[&Consequent],
        number: usize,
    ) -> Result<String, ExportError> {
        let mut s = format!(
            "{} {} {} ",
            self.kw("IF"),
            self.expr(&r.antecedent, number)?,
            self.kw("THEN")
        );
        let weights: Vec<f64> = conclusions.iter().map(|q| q.weight).collect();
        if weights.is_empty() {
            return Err(self.err(
                "a rule without conclusions",
                format!("rule {number}"),
                "give the rule a conclusion",
            ));
        }
        if self.dialect != Dialect::Fuzzylite && conclusions.iter().any(|q| !q.hedges.is_empty()) {
            return Err(self.err(
                "a hedged conclusion",
                format!("rule {number}"),
                "IEC 61131-7 and jFuzzyLogic conclusions take no hedges; fuzzylite's FCL (`--dialect fuzzylite`), FLL and .fis (sugeno) can say it",
            ));
        }
        let shared = weights.iter().all(|w| *w == weights[0]);
        let last = weights.len() - 1;
        if !shared && weights[last] != 1.0 {
            return Err(self.err(
                "conclusions with different weights, the last not 1",
                format!("rule {number}"),
                "in FCL a WITH after the last conclusion weighs the whole rule; reorder the conclusions so that the one without weight comes last, or split the rule",
            ));
        }
        for (i, q) in conclusions.iter().enumerate() {
            let o = &self.c.outputs[q.output.index()].variable;
            let mut hedges = String::new();
            for h in &q.hedges {
                let word = match h {
                    Hedge::Very => "very",
                    Hedge::Somewhat => "somewhat",
                    Hedge::Extremely => "extremely",
                    Hedge::Seldom => "seldom",
                    Hedge::Not | Hedge::Power(_) => {
                        return Err(self.err(
                            format!("the hedge `{}` on a conclusion", fz::hedge_word(*h)),
                            format!("rule {number}"),
                            "fuzzylite's FCL conclusions take `very`, `somewhat`, `extremely` and `seldom`",
                        ))
                    }
                };
                hedges.push_str(word);
                hedges.push(' ');
            }
            let _ = write!(
                s,
                "{} {} {hedges}{}",
                o.name,
                self.kw("IS"),
                o.terms[q.term.index()].name
            );
            if !shared && q.weight != 1.0 {
                let _ = write!(s, " {} {}", self.kw("WITH"), num(q.weight));
            }
            if i < last {
                s.push_str(", ");
            }
        }
        if shared && weights[0] != 1.0 {
            let _ = write!(s, " {} {}", self.kw("WITH"), num(weights[0]));
        }
        if self.dialect != Dialect::Fuzzylite {
            s.push(';');
        }
        Ok(s)
    }

    fn expr(&self, e: &Expr, number: usize) -> Result<String, ExportError> {
        Ok(match e {
            Expr::Is {
                input,
                hedges,
                term,
                ..
            } => {
                let v = &self.c.inputs[input.index()];
                let mut words = Vec::new();
                for h in hedges {
                    let word = match h {
                        Hedge::Not => "NOT",
                        Hedge::Very => "VERY",
                        Hedge::Somewhat => "SOMEWHAT",
                        Hedge::Extremely => "EXTREMELY",
                        Hedge::Seldom => "SELDOM",
                        Hedge::Power(_) => {
                            return Err(self.err(
                                "hedge `power(p)`".to_string(),
                                format!("rule {number}"),
                                "FCL has no power hedge; `.fis` writes the Octave toolkit's",
                            ))
                        }
                    };
                    if self.dialect != Dialect::Fuzzylite && (*h != Hedge::Not || hedges.len() > 1)
                    {
                        return Err(self.err(
                            format!("hedge `{}`", word.to_ascii_lowercase()),
                            format!("rule {number}"),
                            "IEC 61131-7 and jFuzzyLogic have `IS NOT` only; the fuzzylite dialect writes hedges",
                        ));
                    }
                    words.push(self.kw(word));
                }
                let hedges: String = words.iter().map(|w| format!("{w} ")).collect();
                format!(
                    "{} {} {hedges}{}",
                    v.name,
                    self.kw("IS"),
                    v.terms[term.index()].name
                )
            }
            Expr::Concluded { output, .. } => {
                return Err(self.err(
                    format!(
                        "a condition on output `{}`",
                        self.c.outputs[output.index()].variable.name
                    ),
                    format!("rule {number}"),
                    "FCL conditions read inputs; FLL (`--to fll`) writes chained rules",
                ))
            }
            Expr::And(items, _) | Expr::Or(items, _) => {
                let op = if matches!(e, Expr::And(..)) {
                    self.kw("AND")
                } else {
                    self.kw("OR")
                };
                let parts: Result<Vec<String>, ExportError> = items
                    .iter()
                    .map(|i| {
                        let s = self.expr(i, number)?;
                        Ok(if matches!(i, Expr::And(..) | Expr::Or(..)) {
                            format!("({s})")
                        } else {
                            s
                        })
                    })
                    .collect();
                parts?.join(&format!(" {op} "))
            }
            Expr::Not(inner, _) => format!("{} ({})", self.kw("NOT"), self.expr(inner, number)?),
        })
    }

    fn shape(&self, s: &Shape, v: &Variable, t: &Term) -> Result<String, ExportError> {
        let where_ = || format!("term `{}` of `{}`", t.name, v.name);
        let points = |p: &[(f64, f64)]| {
            p.iter()
                .map(|(x, y)| format!("({}, {})", num(*x), num(*y)))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let nums = |name: &str, xs: &[f64]| {
            let mut s = name.to_string();
            for x in xs {
                let _ = write!(s, " {}", num(*x));
            }
            s
        };
        let jfl = self.dialect == Dialect::JFuzzyLogic;
        let fl = self.dialect == Dialect::Fuzzylite;
        Ok(match *s {
            Shape::Points(ref p) => points(p),
            Shape::Singleton { x } => num(x),
            Shape::Constant { value } if !fl => num(value),
            Shape::Triangle { a, b, c } if jfl => nums("TRIAN", &[a, b, c]),
            Shape::Trapezoid { a, b, c, d } if jfl => nums("TRAPE", &[a, b, c, d]),
            Shape::Gauss { mean, sigma } if jfl => nums("GAUSS", &[mean, sigma]),
            Shape::Gauss2 { mean1, sigma1, mean2, sigma2 } if jfl && mean1 <= mean2 => nums("GAUSS2", &[mean1, sigma1, mean2, sigma2]),
            Shape::Cosine { center, width } if jfl => nums("COSINE", &[0.5 * width, center]),
            Shape::Bell { center, width, slope } if jfl => nums("GBELL", &[width, slope, center]),
            Shape::Sigmoid { inflection, slope } if jfl => nums("SIGM", &[slope, inflection]),
            Shape::DSigmoid { left, rising, falling, right }
                if jfl && super::build_dsigm_ok(rising, left, falling, right) =>
            {
                nums("DSIGM", &[rising, left, falling, right])
            }
            Shape::Triangle { a, b, c } if fl => nums("Triangle", &[a, b, c]),
            Shape::Trapezoid { a, b, c, d } if fl => nums("Trapezoid", &[a, b, c, d]),
            Shape::Rectangle { start, end } if fl => nums("Rectangle", &[start, end]),
            Shape::Ramp { start, end } if fl => nums("Ramp", &[start, end]),
            Shape::Gauss { mean, sigma } if fl => nums("Gaussian", &[mean, sigma]),
            Shape::Gauss2 { mean1, sigma1, mean2, sigma2 } if fl => nums("GaussianProduct", &[mean1, sigma1, mean2, sigma2]),
            Shape::Bell { center, width, slope } if fl => nums("Bell", &[center, width, slope]),
            Shape::Sigmoid { inflection, slope } if fl => nums("Sigmoid", &[inflection, slope]),
            Shape::DSigmoid { left, rising, falling, right } if fl => nums("SigmoidDifference", &[left, rising, falling, right]),
            Shape::PSigmoid { left, rising, falling, right } if fl => nums("SigmoidProduct", &[left, rising, falling, right]),
            Shape::S { start, end } if fl => nums("SShape", &[start, end]),
            Shape::Z { start, end } if fl => nums("ZShape", &[start, end]),
            Shape::Pi { a, b, c, d } if fl => nums("PiShape", &[a, b, c, d]),
            Shape::Cosine { center, width } if fl => nums("Cosine", &[center, width]),
            Shape::Spike { center, width } if fl => nums("Spike", &[center, width]),
            Shape::Function(ref f) if fl => format!("Function {}", fz::formula_text(f, self.c)),
            Shape::Concave { inflection, end } if fl => nums("Concave", &[inflection, end]),
            Shape::Constant { value } => nums("Constant", &[value]),
            Shape::Linear { ref coefficients, constant } if fl => {
                let mut all = coefficients.clone();
                all.push(constant);
                nums("Linear", &all)
            }
            ref other => match as_points(other, v.range) {
                Some(p) => points(&p),
                None => {
                    return Err(self.err(
                        format!("shape `{}`", other.keyword()),
                        where_(),
                        match self.dialect {
                            Dialect::Iec => "IEC 61131-7 terms are point lists and singletons; the jFuzzyLogic and fuzzylite dialects have more shapes",
                            Dialect::JFuzzyLogic => "jFuzzyLogic has TRIAN, TRAPE, GAUSS, GAUSS2, GBELL, SIGM, DSIGM (clipped at 0), COSINE, point lists and singletons; the fuzzylite dialect has every shape",
                            Dialect::Fuzzylite => "fuzzylite's FCL has no such term",
                        },
                    ))
                }
            },
        })
    }
}

/// The point list equal to a piecewise-linear shape on `range`, if there is one (a vertical
/// edge inside the range has none: points need increasing x).
pub fn as_points(s: &Shape, range: Range) -> Option<Vec<(f64, f64)>> {
    let (lo, hi) = (range.lo, range.hi);
    // Rising edge from (a, 0) to (b, 1): a vertical one is fine only left of the range.
    let rise = |a: f64, b: f64| -> Option<Vec<(f64, f64)>> {
        if a < b {
            Some(vec![(a, 0.0), (b, 1.0)])
        } else if a <= lo {
            Some(vec![(b, 1.0)])
        } else {
            None
        }
    };
    let fall = |c: f64, d: f64| -> Option<Vec<(f64, f64)>> {
        if c < d {
            Some(vec![(c, 1.0), (d, 0.0)])
        } else if d >= hi {
            Some(vec![(c, 1.0)])
        } else {
            None
        }
    };
    let mut p = match *s {
        Shape::Triangle { a, b, c } => [rise(a, b)?, fall(b, c)?].concat(),
        Shape::Trapezoid { a, b, c, d } => [rise(a, b)?, fall(c, d)?].concat(),
        Shape::Ramp { start, end } if start < end => vec![(start, 0.0), (end, 1.0)],
        Shape::Ramp { start, end } => vec![(end, 1.0), (start, 0.0)],
        Shape::Rectangle { start, end } if start <= lo && end >= hi => vec![(lo, 1.0), (hi, 1.0)],
        Shape::Points(ref p) => p.clone(),
        _ => return None,
    };
    p.dedup_by(|b, a| a.0 == b.0 && a.1 == b.1);
    if p.len() == 1 {
        p.push((p[0].0.max(hi), p[0].1));
        if p[0].0 == p[1].0 {
            p[1].0 = p[0].0 + 1.0;
        }
    }
    Some(p)
}

fn tnorm(t: TNorm, d: Dialect) -> Option<&'static str> {
    let jfl = d == Dialect::JFuzzyLogic;
    let fl = d == Dialect::Fuzzylite;
    Some(match t {
        TNorm::Min => "MIN",
        TNorm::Prod => "PROD",
        TNorm::Lukasiewicz => "BDIF",
        TNorm::Drastic if jfl => "DMIN",
        TNorm::Drastic if fl => "DPROD",
        TNorm::Nilpotent if jfl => "NIPMIN",
        TNorm::Nilpotent if fl => "NMIN",
        TNorm::Hamacher if jfl => "HAMACHER",
        TNorm::Hamacher if fl => "HPROD",
        TNorm::Einstein if fl => "EPROD",
        _ => return None,
    })
}

fn snorm(s: SNorm, d: Dialect) -> Option<&'static str> {
    let jfl = d == Dialect::JFuzzyLogic;
    let fl = d == Dialect::Fuzzylite;
    Some(match s {
        SNorm::Max => "MAX",
        SNorm::ProbSum => "ASUM",
        SNorm::BoundedSum => "BSUM",
        SNorm::DrasticSum if jfl => "DMAX",
        SNorm::DrasticSum if fl => "DSUM",
        SNorm::NilpotentMax if jfl => "NIPMAX",
        SNorm::NilpotentMax if fl => "NMAX",
        SNorm::EinsteinSum if jfl => "EINSTEIN",
        SNorm::EinsteinSum if fl => "ESUM",
        SNorm::HamacherSum if fl => "HSUM",
        _ => return None,
    })
}
