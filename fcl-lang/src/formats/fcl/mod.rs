//! IEC 61131-7 Fuzzy Control Language (FCL): import into the IR and export from it.
//!
//! [`read`] takes the standard's text and the two dialects users meet most: jFuzzyLogic's
//! (shape functions `TRIAN`, `TRAPE`, `GAUSS`, `GAUSS2`, `GBELL`, `SIGM`, `DSIGM`; `ACCU` in
//! `RULEBLOCK`; `RANGE` after a declaration) and fuzzylite's exporter output (`RANGE` and `ACCU`
//! in the blocks, `TERM x := Triangle a b c;`, rules in fuzzylite's words without the final
//! `;`, hedges, `ENABLED` / `LOCK : RANGE`). Keywords are read in any case; names are
//! case-sensitive (as in jFuzzyLogic and fuzzylite). Comments: `(* *)`, `/* */`, `//`, `#`.
//! The FCL text becomes a `.fz` syntax tree whose spans point into the FCL file, then goes
//! through [`crate::lower`] and [`crate::check`], so the diagnostics are the `.fz` ones.
//!
//! Meanings are mapped explicitly, never changed silently:
//!
//! | FCL | `.fz` |
//! | --- | --- |
//! | `AND` MIN, PROD, BDIF, DMIN/DPROD, NIPMIN/NMIN, HAMACHER/HPROD, EPROD | `and` min, prod, lukasiewicz, drastic, nilpotent, hamacher, einstein |
//! | `OR` MAX, ASUM/PROBOR, BSUM, DMAX/DSUM, NIPMAX/NMAX, EINSTEIN/ESUM, HSUM | `or` max, probsum, bounded_sum, drastic_sum, nilpotent_max, einstein_sum, hamacher_sum |
//! | only `AND` or only `OR` written | the other is its De Morgan partner (jFuzzyLogic's pairs; HAMACHER goes with EINSTEIN) |
//! | neither | MIN / MAX |
//! | `ACT` MIN, PROD, fuzzylite's BDIF/DPROD/EPROD/HPROD/NMIN (missing: the one another block writes, else MIN) | `implication` min, prod, lukasiewicz, drastic, einstein, hamacher, nilpotent |
//! | `ACCU` MAX, SUM, BSUM, PROBOR/ASUM, fuzzylite's DSUM/ESUM/HSUM/NMAX (missing: SUM, as jFuzzyLogic) | `aggregation` max, sum, bounded_sum, probsum, drastic_sum, einstein_sum, hamacher_sum, nilpotent_max |
//! | a COGS/COGSS output with / without `LOCK : RANGE` | `clamp = true` / `clamp = false` (fuzzylite and jFuzzyLogic leave a weighted value where the rules put it) |
//! | conclusions joined with `and`, hedged (fuzzylite) | as with `,`; hedges carried on to the later conclusions as fuzzylite applies them, with a note |
//! | a rule concluding one output twice (`THEN y IS a, y IS b`, jFuzzyLogic's tests) | one rule per conclusion group with the same condition (the same result), with a note |
//! | `TERM t := Function formula;`, `x IS any`, `SigmoidDifference`, `SigmoidProduct` (fuzzylite) | `function("formula")`; a term `any` over the range (with a note); `dsigmoid`, `psigmoid` |
//! | `TERM t := FUNCTION expr;` under COGS or COGF (jFuzzyLogic) | `function("expr")` on a weighted-average output (its `LN`, `LOG`, `%` and `a ^ b ^ c`, which differ from ours: errors) |
//! | `ACCU : NSUM` | error: IEC's global normalisation and jFuzzyLogic's pointwise BSUM differ |
//! | `METHOD` COG, COA/BIS, LM/SOM, RM/LOM, MM/MOM, COGS/COGF, COGSS (missing: COG) | `defuzzify` centroid, bisector, som, lom, mom, weighted_average, weighted_sum |
//! | `DEFAULT := v` | `default = v`; `nan` is `default = nan` (or [`ReadOptions::nan_default`]); missing: error |
//! | `DEFAULT := NC` / fuzzylite's `DEFAULT := v \| NC` or `LOCK : PREVIOUS` | `default = hold(0)` (0 clamped into the range, the `.fz` default) / `default = hold(v)` |
//! | `RANGE := (a .. b)` (missing: the terms' extent, as jFuzzyLogic estimates it) | `in [a, b]` |
//! | `(x, y) ...` / a number | `points(...)` / `singleton(x)` |
//! | `TRIAN a b c`, `TRAPE a b c d`, `GAUSS m s`, `GAUSS2 m1 s1 m2 s2` | `triangle`, `trapezoid`, `gauss`, `gauss2` |
//! | `GBELL a b mean`, `SIGM gain center` | `bell(mean, a, b)`, `sigmoid(center, gain)` |
//! | `DSIGM g1 c1 g2 c2` | `dsigmoid(c1, g1, g2, c2)` when equal gains make the difference never negative (jFuzzyLogic clips at 0, `.fz` takes the absolute value); else an error |
//! | `COSINE net_max offset` (jFuzzyLogic, upper or lower case) | `cosine(offset, 2 net_max)` |
//! | `GAUSS2` with mean1 > mean2 | error: jFuzzyLogic rejects it (fuzzylite's `GaussianProduct` takes any order) |
//! | fuzzylite's `Triangle`, ..., `PiShape`, `Cosine`, `Spike`, `Concave`, `Constant`, `Linear c1 .. cn c0` | the `.fz` shape of the same name (`Cosine` spelt exactly so; other casings of COSINE than all upper or all lower are ambiguous) |
//! | `WITH w` after the last conclusion / after one followed by `,` | every conclusion's weight times `w` / that conclusion's weight |
//! | `a AND b OR c` (no parentheses) | error by default (jFuzzyLogic reads it left to right, fuzzylite binds AND tighter); see [`MixedAndOr`] |
//! | several RULEBLOCKs | merged, if their operators agree; else an error |
//! | `ACCU` in a DEFUZZIFY | that output's own `aggregation`; a COGS output without one (and no RULEBLOCK `ACCU`) sums, as fuzzylite and jFuzzyLogic do |
//!
//! Centroids: FCL's COG is the centre of gravity, which the engine integrates exactly.
//! jFuzzyLogic samples it at 1000 points `min + i (max - min) / 1000`, `i = 0..999` (left
//! ends, not midpoints); `tests/jfuzzylogic.rs` measures the difference on its own files.
//!
//! [`write()`] writes IEC 61131-7 text; [`write_dialect`] also jFuzzyLogic's and fuzzylite's
//! names for the shapes IEC lacks. A construct the dialect cannot express is an
//! [`ExportError`] naming it and where it is. Docs are written as `///` lines and units as
//! `// unit: X` comments, which [`read`] takes back, so that `.fz -> FCL -> IR` round-trips.

mod build;
mod lexer;
mod operators;
mod parser;
mod rules;
mod shapes;
mod writer;

use crate::diag::Diagnostic;
use crate::ir::{Controller, SNorm, TNorm};
use crate::span::SourceFile;

pub use writer::as_points;

/// How to read a condition that mixes `AND` and `OR` at one level of parentheses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MixedAndOr {
    /// An error asking for parentheses (the tools disagree on its meaning).
    #[default]
    Reject,
    /// `AND` binds tighter than `OR`, as in fuzzylite and `.fz`.
    AndFirst,
    /// Left to right with equal precedence, as jFuzzyLogic reads it.
    LeftToRight,
}

/// Choices for [`read_with`] where FCL tools disagree; the defaults reject what is ambiguous.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ReadOptions {
    /// Conditions mixing `AND` and `OR` without parentheses (default: an error).
    pub mixed_and_or: MixedAndOr,
    /// A number to read fuzzylite's `DEFAULT := nan` as (default `None`: `default = nan`, NaN
    /// where no rule fires).
    pub nan_default: Option<f64>,
}

/// Reads every function block of an FCL file, with the default [`ReadOptions`].
pub fn read(file: &SourceFile) -> Result<Vec<Controller>, Vec<Diagnostic>> {
    read_with(file, &ReadOptions::default())
}

/// Reads every function block of an FCL file: its controllers, or every error found (sorted
/// by position; a syntax error stops the reading).
pub fn read_with(
    file: &SourceFile,
    options: &ReadOptions,
) -> Result<Vec<Controller>, Vec<Diagnostic>> {
    read_with_notes_and(file, options).map(|import| import.controllers)
}

/// Reads an FCL file with the notes on what was renamed (names `.fz` cannot write, such as
/// a variable called `input`).
pub fn read_with_notes(file: &SourceFile) -> Result<crate::formats::Import, Vec<Diagnostic>> {
    read_with_notes_and(file, &ReadOptions::default())
}

fn read_with_notes_and(
    file: &SourceFile,
    options: &ReadOptions,
) -> Result<crate::formats::Import, Vec<Diagnostic>> {
    let tokens = lexer::lex(&file.text).map_err(|d| vec![d])?;
    let (blocks, mut errors, parse_notes) =
        parser::parse(&tokens, options.mixed_and_or).map_err(|d| vec![d])?;
    let (syntax, build_errors, failed, build_notes) =
        build::build(&blocks, &fallback_name(&file.name), options);
    errors.extend(build_errors);
    let (controllers, lower_errors) = crate::lower::lower(&syntax);
    // A rule naming a term already reported as unreadable is not reported again.
    let text = |span: crate::Span| file.text.get(span.range()).unwrap_or("");
    errors.extend(lower_errors.into_iter().filter(|d| {
        d.code != crate::Code::UnknownTerm
            || !d.labels.iter().any(|label| {
                failed.iter().any(|(variable, term)| {
                    text(label.span) == variable && term.as_ref().is_none_or(|t| t == text(d.span))
                })
            })
    }));
    errors.extend(crate::check::check(&controllers));
    if errors.is_empty() {
        let mut controllers = controllers;
        let mut notes = parse_notes;
        notes.extend(build_notes);
        for c in &mut controllers {
            notes.extend(crate::formats::rename_for_fz(c, "fcl"));
        }
        Ok(crate::formats::Import { controllers, notes })
    } else {
        errors.dedup();
        Err(crate::formats::merge_repeats(errors))
    }
}

/// The controller name for an unnamed function block: the file's stem if it is a name.
fn fallback_name(path: &str) -> String {
    let stem = std::path::Path::new(path)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("");
    let valid = stem
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && stem.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if valid {
        stem.to_string()
    } else {
        "function_block".to_string()
    }
}

/// The FCL flavour [`write_dialect`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Dialect {
    /// IEC 61131-7: point lists and singletons (triangles, trapezoids, ramps written as their
    /// point lists where those are equal on the variable's range), `IS NOT` as the only hedge.
    Iec,
    /// jFuzzyLogic: IEC plus `TRIAN`, `TRAPE`, `GAUSS`, `GAUSS2`, `GBELL`, `SIGM`, `DSIGM`,
    /// `MM`, `ACCU : SUM | PROBOR`, more norms; `AND` and `OR` as one of its pairs.
    JFuzzyLogic,
    /// fuzzylite's exporter: every `.fz` shape under fuzzylite's name, hedges, `ACCU` in
    /// `DEFUZZIFY`, rules in lower case without the final `;`.
    Fuzzylite,
}

impl std::fmt::Display for Dialect {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Dialect::Iec => "IEC 61131-7 FCL",
            Dialect::JFuzzyLogic => "jFuzzyLogic's FCL",
            Dialect::Fuzzylite => "fuzzylite's FCL",
        })
    }
}

/// A construct of a controller that the chosen FCL dialect cannot express.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{dialect} cannot express {construct} ({location} of controller `{controller}`); {help}")]
pub struct ExportError {
    /// The dialect asked for.
    pub dialect: Dialect,
    /// The controller.
    pub controller: String,
    /// What cannot be written, such as "shape `gauss`".
    pub construct: String,
    /// Where it is, such as "term `poor` of `service`".
    pub location: String,
    /// What to do instead.
    pub help: String,
}

/// Writes a controller as IEC 61131-7 FCL.
pub fn write(controller: &Controller) -> Result<String, ExportError> {
    write_dialect(controller, Dialect::Iec)
}

/// Writes a controller as FCL in the given dialect.
pub fn write_dialect(controller: &Controller, dialect: Dialect) -> Result<String, ExportError> {
    writer::write(controller, dialect)
}

/// The OR that jFuzzyLogic sets together with an AND.
fn jfl_pair(and: TNorm) -> SNorm {
    match and {
        TNorm::Min => SNorm::Max,
        TNorm::Prod => SNorm::ProbSum,
        TNorm::Lukasiewicz => SNorm::BoundedSum,
        TNorm::Drastic => SNorm::DrasticSum,
        TNorm::Nilpotent => SNorm::NilpotentMax,
        TNorm::Hamacher | TNorm::Einstein => SNorm::EinsteinSum,
    }
}

/// Whether jFuzzyLogic's `DSIGM gain1 center1 gain2 center2` (clipped at 0) equals `.fz`'s
/// `dsigmoid` (absolute difference): the difference must never be negative.
fn build_dsigm_ok(gain1: f64, center1: f64, gain2: f64, center2: f64) -> bool {
    gain1 == gain2 && ((gain1 > 0.0 && center1 <= center2) || (gain1 < 0.0 && center1 >= center2))
}
