//! Lints: legal rule bases that are probably wrong (gaps, contradictions, unused terms, ...).
//!
//! [`check_source`] compiles a file and, when it has no language errors, runs every lint over
//! its controllers, applies the `// fuzzc: allow(...)` comments of the file and the
//! command-line [`Options`], and returns a [`FileReport`]. Each lint has a stable
//! [`LintCode`]; `fuzzc explain CODE` prints its long description ([`explain::explain`]).
//!
//! ```
//! use fcl_lang::lint::{check_source, LintCode, Options};
//! use fcl_lang::SourceFile;
//! let text = "controller c {
//!     input x in [0, 10] { low = triangle(0, 0, 4)  high = triangle(6, 10, 10) }
//!     output y in [0, 1] { a = triangle(0, 0, 1)  b = triangle(0, 1, 1) }
//!     rules { if x is low then y is a  if x is high then y is b }
//! }";
//! let report = check_source(&SourceFile::new("c.fz", text), &Options::default());
//! assert!(report.lints.iter().any(|l| l.code == LintCode::CoverageGap));
//! ```

mod allow;
mod cells;
mod chain;
pub mod codes;
mod coverage;
pub mod explain;
pub mod json;
mod normal;
mod operators;
mod partition;
mod repeats;
mod rules;
mod tables;
mod terms;
pub mod weak;

use codespan_reporting::term::termcolor::WriteColor;

pub use codes::{LintCode, MAX_RULES};

use crate::ast;
use crate::diag::{Diagnostic, Label, Rendered, Severity};
use crate::ir::Controller;
use crate::span::{SourceFile, Span};

/// One finding of a lint.
#[derive(Debug, Clone, PartialEq)]
pub struct Lint {
    /// The stable code.
    pub code: LintCode,
    /// Its severity after allow/deny (a denied lint is an error).
    pub severity: Severity,
    /// One line saying what is wrong.
    pub message: String,
    /// The offending text.
    pub span: Span,
    /// What to say under the offending text.
    pub primary_label: String,
    /// Other places worth showing.
    pub labels: Vec<Label>,
    /// How to fix it (or why it may be fine).
    pub help: Option<String>,
    /// The controller it is about, if any.
    pub controller: Option<String>,
    /// The same finding at further places (copies of one rule), reported once with this one.
    pub also: Vec<Span>,
    /// What is said under the help line: where the further places are.
    pub note: Option<String>,
    /// Input values where the finding shows, in input order: a point to run `fuzzc eval` at.
    pub witness: Vec<(String, f64)>,
    /// The region of the input space the finding covers (inputs left out may be anything).
    pub region: Vec<RegionPart>,
    /// Lints with equal keys are one finding at several places, merged into `also`.
    pub(crate) same_finding: Option<(Span, usize)>,
    /// Further places of exactly this finding, folded in where it was found (a rule pasted
    /// 10^5 times makes one lint, not 10^5): each place's span and the rule its message names
    /// (messages of folded lints start `rule N `). [`Lint::copy_at`] makes one its own lint.
    pub(crate) copies: Vec<(Span, usize)>,
}

impl Lint {
    /// A finding at its code's default severity.
    pub fn new(code: LintCode, message: impl Into<String>, span: Span) -> Self {
        Lint {
            code,
            severity: code.default_severity(),
            message: message.into(),
            span,
            primary_label: String::new(),
            labels: Vec::new(),
            help: None,
            controller: None,
            also: Vec::new(),
            note: None,
            witness: Vec::new(),
            region: Vec::new(),
            same_finding: None,
            copies: Vec::new(),
        }
    }

    /// The lint of one of [`Lint::copies`]: this one at `span`, its message naming `rule`.
    pub(crate) fn copy_at(&self, (span, rule): (Span, usize)) -> Lint {
        // Field by field (no `..`), so that a new field is not forgotten, and without the copies.
        let Lint {
            code,
            severity,
            message,
            span: _,
            primary_label,
            labels,
            help,
            controller,
            also,
            note,
            witness,
            region,
            same_finding,
            copies: _,
        } = self;
        let tail = message
            .split_once(' ')
            .and_then(|(_, rest)| rest.split_once(' '))
            .map_or("", |(_, tail)| tail);
        Lint {
            code: *code,
            severity: *severity,
            message: format!("rule {} {tail}", rule + 1),
            span,
            primary_label: primary_label.clone(),
            labels: labels.clone(),
            help: help.clone(),
            controller: controller.clone(),
            also: also.clone(),
            note: note.clone(),
            witness: witness.clone(),
            region: region.clone(),
            same_finding: *same_finding,
            copies: Vec::new(),
        }
    }

    /// Sets the text under the primary span.
    pub fn with_primary(mut self, text: impl Into<String>) -> Self {
        self.primary_label = text.into();
        self
    }

    /// Adds a secondary label.
    pub fn with_label(mut self, span: Span, message: impl Into<String>) -> Self {
        self.labels.push(Label {
            span,
            message: message.into(),
        });
        self
    }

    /// Marks the lint as one place of a finding that may recur: lints with the same code and
    /// key are reported once, the others listed in [`Lint::also`].
    pub(crate) fn same_finding_as(mut self, key: (Span, usize)) -> Self {
        self.same_finding = Some(key);
        self
    }

    /// Sets the witness: input values where the finding shows.
    pub fn with_witness(mut self, witness: Vec<(String, f64)>) -> Self {
        self.witness = witness;
        self
    }

    /// Sets the region the finding covers.
    pub fn with_region(mut self, region: Vec<RegionPart>) -> Self {
        self.region = region;
        self
    }

    /// Sets the help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    fn rendered(&self) -> Rendered<'_> {
        Rendered {
            severity: self.severity,
            code: self.code.as_str(),
            message: &self.message,
            span: self.span,
            primary_label: &self.primary_label,
            labels: &self.labels,
            help: self.help.as_deref(),
            note: self.note.as_deref(),
        }
    }

    /// Renders as plain text, like a language diagnostic.
    pub fn render_plain(&self, file: &SourceFile) -> String {
        self.rendered().render_plain(file).unwrap_or_else(|| {
            format!(
                "{}[{}]: {}\n",
                self.severity.as_str(),
                self.code,
                self.message
            )
        })
    }

    /// Renders to a colour-capable stream.
    pub fn emit(&self, file: &SourceFile, stream: &mut dyn WriteColor) -> std::io::Result<()> {
        self.rendered().emit(file, stream)
    }
}

/// An interval of one input, `[lo, hi)`-style, or the single point `lo == hi`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Interval {
    /// Left end.
    pub lo: f64,
    /// Right end.
    pub hi: f64,
    /// Whether `lo` belongs to it.
    pub closed_lo: bool,
    /// Whether `hi` belongs to it.
    pub closed_hi: bool,
}

impl Interval {
    /// `name in [a, b)`-style text, a single point as `name = a`; the bounds are printed short
    /// unless that would make two different bounds look the same.
    pub fn text(&self, name: &str) -> String {
        if self.lo == self.hi {
            return format!("{name} = {}", exact(self.lo));
        }
        let (mut lo, mut hi) = (num(self.lo), num(self.hi));
        if lo == hi
            || lo.parse::<f64>().is_ok_and(|l| l >= self.hi)
            || hi.parse::<f64>().is_ok_and(|h| h <= self.lo)
        {
            (lo, hi) = (exact(self.lo), exact(self.hi));
        }
        format!(
            "{name} in {}{lo}, {hi}{}",
            if self.closed_lo { "[" } else { "(" },
            if self.closed_hi { "]" } else { ")" }
        )
    }

    /// A point inside, with as few decimals as possible.
    pub fn witness(&self) -> f64 {
        cells::short_inside(self.lo, self.hi)
    }
}

/// The intervals one input takes in the region of a finding.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RegionPart {
    /// The input's name.
    pub input: String,
    /// Its intervals, in increasing order.
    pub intervals: Vec<Interval>,
}

/// What the command line says about codes: `--allow`, `--deny`, `--deny warnings`, and the
/// threshold of FZW0105.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Options {
    /// FZW0105's threshold (`--weak-below`); `None` is [`weak::DEFAULT_THRESHOLD`], 0 turns it off.
    pub weak_below: Option<f64>,
    /// Codes never reported.
    pub allow: Vec<LintCode>,
    /// Codes reported as errors.
    pub deny: Vec<LintCode>,
    /// Opt-in codes reported at their default severity (`--warn`).
    pub warn: Vec<LintCode>,
    /// Every warning is an error.
    pub deny_warnings: bool,
    /// Every note is an error.
    pub deny_notes: bool,
    /// No note is reported.
    pub allow_notes: bool,
    /// No warning is reported.
    pub allow_warnings: bool,
}

impl Options {
    /// Adds `--allow WHAT` (a code, a name, `warnings` or `notes`); `Err` names what is unknown.
    pub fn allow(&mut self, what: &str) -> Result<(), String> {
        match what {
            "warnings" => self.allow_warnings = true,
            "notes" => self.allow_notes = true,
            _ => self.allow.push(parse_selector(what)?),
        }
        Ok(())
    }

    /// Adds `--warn CODE`: turns on an opt-in lint (or undoes `--allow` of one).
    pub fn warn(&mut self, what: &str) -> Result<(), String> {
        self.warn.push(parse_selector(what)?);
        Ok(())
    }

    /// Adds `--deny WHAT` (a code, a name, `warnings` or `notes`); `Err` names what is unknown.
    pub fn deny(&mut self, what: &str) -> Result<(), String> {
        match what {
            "warnings" => self.deny_warnings = true,
            "notes" => self.deny_notes = true,
            _ => self.deny.push(parse_selector(what)?),
        }
        Ok(())
    }

    /// The severity of a finding, or `None` when allowed. A code named on its own beats a group
    /// (`--allow FZW0101 --deny warnings` allows FZW0101); `--deny X` beats `--allow X`.
    fn level(&self, code: LintCode) -> Option<Severity> {
        if self.deny.contains(&code) {
            return Some(Severity::Error);
        }
        // `--warn X` turns on an opt-in lint and beats `--allow X`; groups still apply.
        let warned = self.warn.contains(&code);
        if !warned && (self.allow.contains(&code) || code.opt_in()) {
            return None;
        }
        match code.default_severity() {
            Severity::Warning if self.deny_warnings => Some(Severity::Error),
            Severity::Warning if self.allow_warnings => None,
            Severity::Note if self.deny_notes => Some(Severity::Error),
            Severity::Note if self.allow_notes => None,
            other => Some(other),
        }
    }
}

fn parse_selector(what: &str) -> Result<LintCode, String> {
    LintCode::parse(what).ok_or_else(|| {
        if crate::diag::Code::ALL
            .iter()
            .any(|c| codes::same_code(c.as_str(), what))
        {
            format!("`{what}` is a language error; errors cannot be allowed or denied")
        } else {
            format!(
                "`{what}` is not a lint code or name (see `fuzzc explain`), `warnings` or `notes`"
            )
        }
    })
}

/// Everything `fuzzc check` found in one file.
#[derive(Debug, Clone, PartialEq)]
pub struct FileReport {
    /// The file.
    pub file: SourceFile,
    /// Its language errors; when there are any, no lint runs.
    pub errors: Vec<Diagnostic>,
    /// Its lints after allow/deny, sorted by position.
    pub lints: Vec<Lint>,
}

impl FileReport {
    /// Number of findings at a severity (language errors count as errors).
    pub fn count(&self, severity: Severity) -> usize {
        let lints = self.lints.iter().filter(|l| l.severity == severity).count();
        if severity == Severity::Error {
            lints + self.errors.len()
        } else {
            lints
        }
    }

    /// Everything as plain text, errors first, then lints in file order.
    pub fn render_plain(&self) -> String {
        let mut out = crate::diag::render_all_plain(&self.errors, &self.file);
        for lint in &self.lints {
            out.push_str(&lint.render_plain(&self.file));
        }
        out
    }

    /// Renders everything to a colour-capable stream.
    pub fn emit(&self, stream: &mut dyn WriteColor) -> std::io::Result<()> {
        for d in &self.errors {
            d.emit(&self.file, stream)?;
        }
        for lint in &self.lints {
            lint.emit(&self.file, stream)?;
        }
        stream.flush()
    }

    /// `name: 1 error, 2 warnings, 1 note` (or `name: ok`).
    pub fn summary_line(&self) -> String {
        let parts: Vec<String> = [Severity::Error, Severity::Warning, Severity::Note]
            .into_iter()
            .filter_map(|s| {
                let n = self.count(s);
                (n > 0).then(|| format!("{n} {}{}", s.as_str(), if n == 1 { "" } else { "s" }))
            })
            .collect();
        if parts.is_empty() {
            format!("{}: ok", self.file.name)
        } else {
            format!("{}: {}", self.file.name, parts.join(", "))
        }
    }
}

/// Compiles a file and lints it: language errors, or the lints left after allow/deny. FCL and
/// FLL files (by extension) are imported and linted the same way, without `// fuzzc:` comments.
pub fn check_source(file: &SourceFile, options: &Options) -> FileReport {
    if crate::formats::Format::of(file) != crate::formats::Format::Fz {
        return match crate::formats::read_any(file) {
            Ok(controllers) => {
                let found = controllers
                    .iter()
                    .flat_map(|c| lint_imported(c, options))
                    .collect();
                let mut lints = repeats::merge(file, found);
                lints.sort_by_key(|l| (l.span.start, l.code));
                report(file, Vec::new(), lints)
            }
            Err(mut errors) => {
                errors.sort_by_key(|d| (d.span.start, d.code));
                report(file, errors, Vec::new())
            }
        };
    }
    let syntax = match crate::parse::parse(file) {
        Ok(syntax) => syntax,
        Err(d) => return report(file, vec![d], Vec::new()),
    };
    let (controllers, mut errors) = crate::lower::lower(&syntax);
    errors.extend(crate::check::check(&controllers));
    if !errors.is_empty() {
        errors.sort_by_key(|d| (d.span.start, d.code));
        return report(file, errors, Vec::new());
    }
    let mut found = Vec::new();
    for (controller, ast) in controllers.iter().zip(&syntax.controllers) {
        found.extend(lint_folded(controller, ast, options));
    }
    let lints = repeats::merge(file, allow::apply(file, &syntax, found, options));
    report(file, Vec::new(), lints)
}

/// The lints of one controller of a file that compiles, after the file's allow/deny comments
/// and `options`: what `fuzzy_controller!` reports for the controller it expands. Lints about
/// the comments themselves (W09xx) are left to `fuzzc check`, which sees every controller.
/// `None` when the file does not compile or has no such controller.
pub fn check_controller(file: &SourceFile, name: &str, options: &Options) -> Option<Vec<Lint>> {
    if crate::formats::Format::of(file) != crate::formats::Format::Fz {
        let controllers = crate::formats::read_any(file).ok()?;
        let controller = controllers.iter().find(|c| c.name == name)?;
        return Some(repeats::merge(file, lint_imported(controller, options)));
    }
    let syntax = crate::parse::parse(file).ok()?;
    let (controllers, errors) = crate::lower::lower(&syntax);
    if !errors.is_empty() || !crate::check::check(&controllers).is_empty() {
        return None;
    }
    let (controller, ast) = controllers
        .iter()
        .zip(&syntax.controllers)
        .find(|(c, _)| c.name == name)?;
    let found = lint_folded(controller, ast, options);
    let lints = repeats::merge(file, allow::apply(file, &syntax, found, options));
    Some(
        lints
            .into_iter()
            .filter(|l| l.controller.as_deref() == Some(name))
            .collect(),
    )
}

/// The lints of a controller imported from FCL or FLL: no `.fz` syntax (so no table or
/// setting lints, which need it), the command line's levels only.
fn lint_imported(controller: &Controller, options: &Options) -> Vec<Lint> {
    let syntax = ast::Controller {
        doc: Vec::new(),
        name: ast::Name {
            text: controller.name.clone(),
            span: controller.name_span,
        },
        items: Vec::new(),
        span: controller.name_span,
    };
    lint_folded(controller, &syntax, options)
        .into_iter()
        .filter_map(|mut lint| {
            lint.severity = options.level(lint.code)?;
            Some(lint)
        })
        .collect()
}

fn report(file: &SourceFile, errors: Vec<Diagnostic>, lints: Vec<Lint>) -> FileReport {
    FileReport {
        file: file.clone(),
        errors,
        lints,
    }
}

/// Every lint over one controller (before allow/deny), with the controller's name attached.
pub fn lint_controller(controller: &Controller, syntax: &ast::Controller) -> Vec<Lint> {
    lint_controller_with(controller, syntax, &Options::default())
}

/// [`lint_controller`] with the thresholds of `options`.
pub fn lint_controller_with(
    controller: &Controller,
    syntax: &ast::Controller,
    options: &Options,
) -> Vec<Lint> {
    let mut out = Vec::new();
    for mut lint in lint_folded(controller, syntax, options) {
        let copies = std::mem::take(&mut lint.copies);
        let unfolded: Vec<Lint> = copies.into_iter().map(|c| lint.copy_at(c)).collect();
        out.push(lint);
        out.extend(unfolded);
    }
    out
}

/// [`lint_controller_with`] with copies of one finding folded into its first lint.
fn lint_folded(controller: &Controller, syntax: &ast::Controller, options: &Options) -> Vec<Lint> {
    let mut found = Vec::new();
    // Chained rules: the input-space lints see them flattened, or not at all (`chain`).
    let flat = controller
        .reads_outputs()
        .then(|| chain::flatten(controller));
    let analysed = match &flat {
        None => Some(controller),
        Some(Ok(flat)) => Some(flat),
        Some(Err(why)) => {
            found.push(
                Lint::new(
                    LintCode::ChainNotAnalysed,
                    format!(
                        "`{}` is not analysed over its inputs: a condition on an output has no equivalent on them",
                        controller.name
                    ),
                    why.span,
                )
                .with_primary(format!("here {}", why.reason))
                .with_help(
                    "coverage gaps, weak decisions, partitions and rule relations are not checked in this controller; \
                     a read of an output that rules above conclude at weight 1 without hedges (one rule, or \
                     several folded by an `or` that matches the aggregation) is analysed",
                ),
            );
            None
        }
    };
    if let Some(analysed) = analysed {
        let analysis = cells::Analysis::new(analysed);
        let (coverage_lints, coverage) = coverage::lint(analysed, &analysis);
        found.extend(coverage_lints);
        found.extend(weak::lint(
            analysed,
            &coverage,
            options.weak_below.unwrap_or(weak::DEFAULT_THRESHOLD),
        ));
        found.extend(partition::lint(analysed, &analysis));
    }
    found.extend(terms::lint(controller));
    if let Some(analysed) = analysed {
        found.extend(rules::lint(analysed));
    }
    found.extend(tables::lint(controller, syntax));
    found.extend(operators::lint(controller, syntax));
    for lint in &mut found {
        lint.controller = Some(controller.name.clone());
    }
    found
}

/// Formats a number for messages: short, and without `-0`.
pub(crate) fn num(x: f64) -> String {
    let x = if x == 0.0 { 0.0 } else { x };
    if x.abs() >= 1e16 || !x.is_finite() {
        return crate::display::number(x);
    }
    if x != 0.0 && x.abs() < 1e-3 {
        return format!("{x:.2e}");
    }
    let rounded = (x * 1e4).round() / 1e4;
    if (rounded - x).abs() <= 1e-12 * x.abs().max(1.0) {
        format!("{rounded}")
    } else {
        format!("{x:.4}")
    }
}

/// Formats a number so that it reads back as exactly the same `f64` (short when it can be).
pub(crate) fn exact(x: f64) -> String {
    let short = num(x);
    if short.parse::<f64>() == Ok(x) {
        short
    } else {
        crate::display::number(x)
    }
}

/// `name` joined with `, ` and ` and `.
pub(crate) fn list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selectors() {
        let mut o = Options::default();
        assert!(o.allow("FZW0101").is_ok());
        assert!(o.deny("warnings").is_ok());
        assert!(o.deny("FZE0105").unwrap_err().contains("language error"));
        assert!(o.allow("W9999").is_err());
        assert_eq!(o.level(LintCode::CoverageGap), None);
        assert_eq!(o.level(LintCode::UnusedTerm), Some(Severity::Error));
        assert_eq!(o.level(LintCode::PartitionSum), Some(Severity::Note));
        assert!(o.deny("coverage-gap").is_ok());
        assert_eq!(o.level(LintCode::CoverageGap), Some(Severity::Error));
        // An opt-in lint is off, even under --deny warnings, until named.
        assert_eq!(o.level(LintCode::TableNotMonotone), None);
        assert!(o.warn("table-not-monotone").is_ok());
        assert_eq!(o.level(LintCode::TableNotMonotone), Some(Severity::Error));
        let mut plain = Options::default();
        plain.warn("W0503").expect("an old-style code");
        assert_eq!(
            plain.level(LintCode::TableNotMonotone),
            Some(Severity::Warning)
        );
    }

    #[test]
    fn numbers_print_short() {
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(2.5), "2.5");
        assert_eq!(num(1.0 / 3.0), "0.3333");
        assert_eq!(num(3.7e-6), "3.70e-6");
        assert_eq!(exact(1.0 / 3.0).parse::<f64>(), Ok(1.0 / 3.0));
        assert_eq!(exact(0.25), "0.25");
        assert_eq!(num(1e308), "1e308");
        assert_eq!(exact(-1.5e300), "-1.5e300");
    }

    #[test]
    fn witnesses_are_short_and_inside() {
        assert_eq!(cells::short_inside(4.0, 6.0), 5.0);
        assert_eq!(cells::short_inside(0.0, 1.0 / 3.0), 0.2);
        let x = cells::short_inside(1.0, 1.0 + 1e-9);
        assert!(x > 1.0 && x < 1.0 + 1e-9);
        assert_eq!(cells::short_inside(2.0, 2.0), 2.0);
    }
}
