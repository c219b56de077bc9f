//! The one error type of the language: a coded diagnostic with spans, rendered by codespan-reporting.

use codespan_reporting::diagnostic::{Diagnostic as CsDiagnostic, Label as CsLabel};
use codespan_reporting::term::{self, termcolor, Config};

use crate::excerpt::Excerpt;
use crate::span::{SourceFile, Span};

/// Stable codes for every error the front end reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Code {
    /// FZE0001: the text does not follow the grammar.
    Syntax,
    /// FZE0101: two controllers in one file share a name.
    DuplicateController,
    /// FZE0102: two variables of a controller share a name.
    DuplicateVariable,
    /// FZE0103: two terms of a variable share a name.
    DuplicateTerm,
    /// FZE0104: a name that is not a variable of the controller.
    UnknownVariable,
    /// FZE0105: a name that is not a term of the variable.
    UnknownTerm,
    /// FZE0106: an input concluded, or an output where only inputs go (a table, `linear`).
    WrongRole,
    /// FZE0107: a shape name the language does not know.
    UnknownShape,
    /// FZE0108: a shape called with the wrong number of arguments.
    ShapeArity,
    /// FZE0109: a shape argument of the wrong kind (a point where a number belongs, ...).
    ShapeArgument,
    /// FZE0110: a setting whose value is not one of its allowed names.
    UnknownSettingValue,
    /// FZE0111: a setting written where it does not apply, or written twice.
    MisplacedSetting,
    /// FZE0112: a controller without inputs or without outputs.
    MissingVariables,
    /// FZE0113: two tunable numbers with the same name (declared or generated).
    DuplicateTunable,
    /// FZE0114: a name where a number goes that no `... as NAME` declares.
    UnknownTunable,
    /// FZE0201: an empty, inverted or non-finite range.
    BadRange,
    /// FZE0202: shape parameters out of order.
    ShapeOrder,
    /// FZE0203: a degenerate shape (zero width, sigma <= 0, slope 0, ...).
    DegenerateShape,
    /// FZE0204: a membership degree outside [0, 1] in `points`.
    MembershipOutOfRange,
    /// FZE0205: a rule weight outside [0, 1].
    WeightOutOfRange,
    /// FZE0206: a Sugeno term (constant, linear) in an output defuzzified by area or maximum.
    SugenoWithIntegralDefuzzifier,
    /// FZE0207: a Mamdani term in an output defuzzified by weighted average or sum.
    MamdaniWithWeightedDefuzzifier,
    /// FZE0208: a singleton output term with an area or maximum defuzzifier.
    SingletonWithIntegralDefuzzifier,
    /// FZE0209: an output default outside the output's range.
    DefaultOutOfRange,
    /// FZE0210: a Sugeno term (constant, linear) on an input.
    SugenoTermOnInput,
    /// FZE0211: a non-finite number.
    NonFinite,
    /// FZE0212: a `resolution` that is not a whole number from 2 to 100000.
    BadResolution,
    /// FZE0213: tuning bounds that are empty, inverted, not finite or without their number.
    BadBounds,
    /// FZE0301: a table row whose cell count differs from the header's.
    TableShape,
    /// FZE0302: a table naming the same row or column term twice.
    TableDuplicate,
    /// FZE0303: a table whose row and column inputs are the same variable.
    TableSameInput,
    /// FZE0304: a rule concluding the same output twice.
    DuplicateConsequent,
    /// FZE0401: a line or token of an imported file (FLL, FCL) that its format does not allow.
    ImportSyntax,
    /// FZE0402: a construct of an imported format that the `.fz` IR cannot express.
    ImportUnsupported,
    /// FZE0403: an imported condition mixing AND and OR without parentheses (tools disagree).
    AmbiguousCondition,
    /// FZE0404: an item an imported file must have (a DEFAULT, a FUZZIFY block, a RANGE).
    ImportMissing,
    /// FZE0405: two places of an imported file that give one setting different values.
    ImportConflict,
}

impl Code {
    /// Every code, in order.
    pub const ALL: [Code; 37] = [
        Code::Syntax,
        Code::DuplicateController,
        Code::DuplicateVariable,
        Code::DuplicateTerm,
        Code::UnknownVariable,
        Code::UnknownTerm,
        Code::WrongRole,
        Code::UnknownShape,
        Code::ShapeArity,
        Code::ShapeArgument,
        Code::UnknownSettingValue,
        Code::MisplacedSetting,
        Code::MissingVariables,
        Code::DuplicateTunable,
        Code::UnknownTunable,
        Code::BadRange,
        Code::ShapeOrder,
        Code::DegenerateShape,
        Code::MembershipOutOfRange,
        Code::WeightOutOfRange,
        Code::SugenoWithIntegralDefuzzifier,
        Code::MamdaniWithWeightedDefuzzifier,
        Code::SingletonWithIntegralDefuzzifier,
        Code::DefaultOutOfRange,
        Code::SugenoTermOnInput,
        Code::NonFinite,
        Code::BadResolution,
        Code::BadBounds,
        Code::TableShape,
        Code::TableDuplicate,
        Code::TableSameInput,
        Code::DuplicateConsequent,
        Code::ImportSyntax,
        Code::ImportUnsupported,
        Code::AmbiguousCondition,
        Code::ImportMissing,
        Code::ImportConflict,
    ];

    /// The stable code string, such as `FZE0105`.
    pub fn as_str(self) -> &'static str {
        match self {
            Code::Syntax => "FZE0001",
            Code::DuplicateController => "FZE0101",
            Code::DuplicateVariable => "FZE0102",
            Code::DuplicateTerm => "FZE0103",
            Code::UnknownVariable => "FZE0104",
            Code::UnknownTerm => "FZE0105",
            Code::WrongRole => "FZE0106",
            Code::UnknownShape => "FZE0107",
            Code::ShapeArity => "FZE0108",
            Code::ShapeArgument => "FZE0109",
            Code::UnknownSettingValue => "FZE0110",
            Code::MisplacedSetting => "FZE0111",
            Code::MissingVariables => "FZE0112",
            Code::DuplicateTunable => "FZE0113",
            Code::UnknownTunable => "FZE0114",
            Code::BadRange => "FZE0201",
            Code::ShapeOrder => "FZE0202",
            Code::DegenerateShape => "FZE0203",
            Code::MembershipOutOfRange => "FZE0204",
            Code::WeightOutOfRange => "FZE0205",
            Code::SugenoWithIntegralDefuzzifier => "FZE0206",
            Code::MamdaniWithWeightedDefuzzifier => "FZE0207",
            Code::SingletonWithIntegralDefuzzifier => "FZE0208",
            Code::DefaultOutOfRange => "FZE0209",
            Code::SugenoTermOnInput => "FZE0210",
            Code::NonFinite => "FZE0211",
            Code::BadResolution => "FZE0212",
            Code::BadBounds => "FZE0213",
            Code::TableShape => "FZE0301",
            Code::TableDuplicate => "FZE0302",
            Code::TableSameInput => "FZE0303",
            Code::DuplicateConsequent => "FZE0304",
            Code::ImportSyntax => "FZE0401",
            Code::ImportUnsupported => "FZE0402",
            Code::AmbiguousCondition => "FZE0403",
            Code::ImportMissing => "FZE0404",
            Code::ImportConflict => "FZE0405",
        }
    }
}

impl std::fmt::Display for Code {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A secondary span with a message, such as "first defined here".
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Label {
    /// Where.
    pub span: Span,
    /// What to say there.
    pub message: String,
}

/// One error in a source file.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{code}: {message}")]
pub struct Diagnostic {
    /// The stable code.
    pub code: Code,
    /// One line saying what is wrong.
    pub message: String,
    /// The offending text.
    pub span: Span,
    /// What to say under the offending text.
    pub primary_label: String,
    /// Other places worth showing.
    pub labels: Vec<Label>,
    /// How to fix it.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic with a code, a message and a primary span.
    pub fn new(code: Code, message: impl Into<String>, span: Span) -> Self {
        Diagnostic {
            code,
            message: message.into(),
            span,
            primary_label: String::new(),
            labels: Vec::new(),
            help: None,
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

    /// Sets the help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    fn rendered(&self) -> Rendered<'_> {
        Rendered {
            severity: Severity::Error,
            code: self.code.as_str(),
            message: &self.message,
            span: self.span,
            primary_label: &self.primary_label,
            labels: &self.labels,
            help: self.help.as_deref(),
            note: None,
        }
    }

    /// Renders as plain text (no colour): header, `--> file:line:col`, snippet, help.
    pub fn render_plain(&self, file: &SourceFile) -> String {
        self.rendered()
            .render_plain(file)
            .unwrap_or_else(|| self.render_fallback(file))
    }

    /// Renders to a colour-capable stream (colour as the stream allows).
    pub fn emit(
        &self,
        file: &SourceFile,
        stream: &mut dyn termcolor::WriteColor,
    ) -> std::io::Result<()> {
        self.rendered().emit(file, stream)
    }

    /// `file:line:col` of the primary span.
    pub fn location(&self, file: &SourceFile) -> String {
        let (line, col) = file.line_col(self.span.start);
        format!("{}:{line}:{col}", file.name)
    }

    // Only reached if a span lies outside the text, which the front end never produces.
    fn render_fallback(&self, file: &SourceFile) -> String {
        format!(
            "error[{}]: {}\n  --> {}\n",
            self.code,
            self.message,
            self.location(file)
        )
    }
}

/// How serious a diagnostic is: language errors are errors; lints are warnings or notes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    /// Advice; never fails a check unless denied.
    Note,
    /// A likely mistake; fails `fuzzc check --deny warnings`.
    Warning,
    /// The file is wrong (or a lint was denied).
    Error,
}

impl Severity {
    /// `error`, `warning` or `note`.
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Note => "note",
            Severity::Warning => "warning",
            Severity::Error => "error",
        }
    }
}

/// Borrowed parts of any coded diagnostic (language error or lint), rendered by codespan-reporting.
#[derive(Debug, Clone, Copy)]
pub struct Rendered<'a> {
    /// How serious it is.
    pub severity: Severity,
    /// Its stable code, such as `FZE0105` or `FZW0101`.
    pub code: &'a str,
    /// The one-line message.
    pub message: &'a str,
    /// The primary span.
    pub span: Span,
    /// The text under the primary span.
    pub primary_label: &'a str,
    /// Secondary labels.
    pub labels: &'a [Label],
    /// The help line.
    pub help: Option<&'a str>,
    /// A note shown after the help line.
    pub note: Option<&'a str>,
}

impl Rendered<'_> {
    fn to_codespan(self, excerpt: &Excerpt<'_>) -> CsDiagnostic<()> {
        let mut labels = vec![CsLabel::primary((), excerpt.map(self.span))
            .with_message(one_line(self.primary_label, MAX_MESSAGE))];
        labels.extend(self.labels.iter().map(|label| {
            CsLabel::secondary((), excerpt.map(label.span))
                .with_message(one_line(&label.message, MAX_MESSAGE))
        }));
        let notes: Vec<String> = self
            .help
            .iter()
            .map(|h| format!("help: {}", one_line(h, 2 * MAX_MESSAGE)))
            .chain(
                self.note
                    .iter()
                    .map(|n| format!("note: {}", one_line(n, 2 * MAX_MESSAGE))),
            )
            .collect();
        let diagnostic = match self.severity {
            Severity::Error => CsDiagnostic::error(),
            Severity::Warning => CsDiagnostic::warning(),
            Severity::Note => CsDiagnostic::note(),
        };
        diagnostic
            .with_code(self.code)
            .with_message(one_line(self.message, MAX_MESSAGE))
            .with_labels(labels)
            .with_notes(notes)
    }

    /// Only the lines the labels touch, cut around them: a few lines whatever the file.
    fn excerpt(self, file: &SourceFile) -> Excerpt<'_> {
        let spans: Vec<Span> = std::iter::once(self.span)
            .chain(self.labels.iter().map(|l| l.span))
            .collect();
        Excerpt::new(file, &spans)
    }

    /// Plain text (no colour); `None` only if codespan-reporting cannot render it.
    pub fn render_plain(self, file: &SourceFile) -> Option<String> {
        let excerpt = self.excerpt(file);
        term::emit_into_string(&Config::default(), &excerpt, &self.to_codespan(&excerpt)).ok()
    }

    /// Renders to a colour-capable stream (colour as the stream allows).
    pub fn emit(
        self,
        file: &SourceFile,
        stream: &mut dyn termcolor::WriteColor,
    ) -> std::io::Result<()> {
        let excerpt = self.excerpt(file);
        term::emit_to_write_style(
            stream,
            &Config::default(),
            &excerpt,
            &self.to_codespan(&excerpt),
        )
        .map_err(std::io::Error::other)
    }
}

/// The longest message or label shown, in characters (a help line may be twice as long).
const MAX_MESSAGE: usize = 300;

/// A message as one bounded line: control characters escaped (a name read up to a lone `\r`
/// holds the rest of the file), and text past `max` characters cut with an ellipsis.
fn one_line(text: &str, max: usize) -> String {
    let mut out = String::new();
    for (i, c) in text.chars().enumerate() {
        if i == max {
            out.push('…');
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// Renders many diagnostics as plain text, separated as a terminal would show them.
pub fn render_all_plain(diagnostics: &[Diagnostic], file: &SourceFile) -> String {
    diagnostics.iter().map(|d| d.render_plain(file)).collect()
}

/// The closest candidate to `name` by edit distance, if close enough to be a likely typo.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (edit_distance(name, c), c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// Edit distance counting insertions, deletions, substitutions and swaps of neighbours
/// (optimal string alignment), so `mni` is one edit from `min`.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = best;
        }
    }
    d[a.len()][b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_stable() {
        let mut seen: Vec<&str> = Code::ALL.iter().map(|c| c.as_str()).collect();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), Code::ALL.len());
    }

    #[test]
    fn suggestions_catch_typos_only() {
        assert_eq!(
            did_you_mean("triangel", ["triangle", "trapezoid"]),
            Some("triangle")
        );
        assert_eq!(did_you_mean("xyz", ["triangle", "trapezoid"]), None);
        assert_eq!(did_you_mean("mni", ["min", "max"]), Some("min"));
        assert_eq!(did_you_mean("hihg", ["low", "high"]), Some("high"));
    }
}
