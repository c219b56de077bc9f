//! Other tools' rule-base formats, read into and written from the one IR.
//!
//! - [`fcl`]: IEC 61131-7 Fuzzy Control Language (`.fcl`) and the dialects of jFuzzyLogic and
//!   fuzzylite, read and written;
//! - [`fll`]: fuzzylite's FuzzyLite Language (`.fll`), read and written;
//! - [`fis`]: MATLAB's and Octave's fuzzy inference systems (`.fis`), read and written;
//! - [`fz`]: the IR written back as `.fz` text, so that any import can be saved in our language.

pub mod fcl;
pub mod fis;
pub mod fll;
pub mod fz;

use crate::diag::{Rendered, Severity};
use crate::ir::{Consequent, Controller, Rule, Variable};
use crate::span::Span;
use crate::{Diagnostic, SourceFile};

/// What an import gives: the controllers and what to know about their meaning.
#[derive(Debug, Clone, PartialEq)]
pub struct Import {
    /// The controllers read (FLL and `.fis` hold one per file).
    pub controllers: Vec<Controller>,
    /// Where the other tool's meaning and ours differ in a way the file touches.
    pub notes: Vec<Note>,
}

/// A difference in meaning between the imported file and its `.fz` reading.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Note {
    /// Where in the imported file.
    pub span: Span,
    /// What differs.
    pub message: String,
    /// The format the note is about, `fll`, `fcl` or `fis` (its code when rendered).
    pub format: &'static str,
}

impl Note {
    /// The note as a coded `note[fll]` (or `note[fis]`) diagnostic, for rendering like the errors.
    pub fn rendered(&self) -> Rendered<'_> {
        Rendered {
            severity: Severity::Note,
            code: self.format,
            message: &self.message,
            span: self.span,
            primary_label: match self.format {
                "fis" => "MATLAB means something else here",
                "fcl" => "renamed here",
                _ => "fuzzylite means something else here",
            },
            labels: &[],
            help: None,
            note: None,
        }
    }
}

/// A rule-file format, told by the file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Our language, `.fz`.
    Fz,
    /// IEC 61131-7 FCL, `.fcl`.
    Fcl,
    /// fuzzylite's FLL, `.fll`.
    Fll,
    /// MATLAB's and Octave's `.fis`.
    Fis,
}

impl Format {
    /// The format of a path by its extension (any case); `None` for any other extension.
    pub fn from_path(path: &str) -> Option<Format> {
        let extension = std::path::Path::new(path).extension()?.to_str()?;
        match extension.to_ascii_lowercase().as_str() {
            "fz" => Some(Format::Fz),
            "fcl" => Some(Format::Fcl),
            "fll" => Some(Format::Fll),
            "fis" => Some(Format::Fis),
            _ => None,
        }
    }

    /// The format of a file: the one it was given ([`SourceFile::with_format`]), else the one
    /// its name says, `.fz` when the extension says nothing (`<stdin>`).
    pub fn of(file: &SourceFile) -> Format {
        file.format
            .or_else(|| Format::from_path(&file.name))
            .unwrap_or(Format::Fz)
    }
}

/// A file's controllers in its format: `.fz` compiled, FCL, FLL and `.fis` imported (diagnostics point
/// into the file as written).
pub fn read(file: &SourceFile, format: Format) -> Result<Vec<Controller>, Vec<Diagnostic>> {
    match format {
        Format::Fz => crate::compile(file),
        Format::Fcl => fcl::read(file),
        Format::Fll => fll::read(file),
        Format::Fis => fis::read(file),
    }
}

/// [`read`] in the format the file's name says (`.fz` unless `.fcl`, `.fll` or `.fis`).
pub fn read_any(file: &SourceFile) -> Result<Vec<Controller>, Vec<Diagnostic>> {
    read(file, Format::of(file))
}

/// A name as `.fz` can write it: other characters become `_`, a leading digit gets a `_`
/// before it, a keyword one after it (`simple-dimmer` is `simple_dimmer`, `input` is `input_`).
/// Deterministic, so a rule's reference maps the same way as the declaration it names.
pub fn fz_name(raw: &str) -> String {
    let mut name: String = raw
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if !name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        name.insert(0, '_');
    }
    if crate::parse::KEYWORDS.contains(&name.as_str()) {
        name.push('_');
    }
    name
}

/// Renames what `.fz` cannot write in an imported controller (a keyword such as `input`, a
/// `-`) with [`fz_name`], unique among its siblings, and says so in one note per rename. Rules
/// refer to ids, so their meaning is untouched.
pub(crate) fn rename_for_fz(c: &mut Controller, format: &'static str) -> Vec<Note> {
    let mut notes = Vec::new();
    let mut rename = |name: &mut String, span: Span, taken: &[String], what: &str| {
        if fll::is_fz_name(name) {
            return;
        }
        let base = fz_name(name);
        let mut mapped = base.clone();
        let mut k = 2;
        while taken.contains(&mapped) {
            mapped = format!("{base}_{k}");
            k += 1;
        }
        notes.push(Note {
            span,
            message: format!("the {what} name `{name}` is not a .fz name: read as `{mapped}`"),
            format,
        });
        *name = mapped;
    };
    rename(&mut c.name, c.name_span, &[], "controller");
    let mut variables: Vec<&mut Variable> = c
        .inputs
        .iter_mut()
        .chain(c.outputs.iter_mut().map(|o| &mut o.variable))
        .collect();
    let mut taken: Vec<String> = variables.iter().map(|v| v.name.clone()).collect();
    for (i, v) in variables.iter_mut().enumerate() {
        rename(&mut v.name, v.name_span, &taken, "variable");
        taken[i] = v.name.clone();
        let mut terms: Vec<String> = v.terms.iter().map(|t| t.name.clone()).collect();
        for (j, t) in v.terms.iter_mut().enumerate() {
            rename(&mut t.name, t.name_span, &terms, "term");
            terms[j] = t.name.clone();
        }
    }
    notes
}

/// Errors sorted by position, with each construct refused in several places (a condition on
/// an output in every rule that has one) reported once: the first place, the others as labels.
pub(crate) fn merge_repeats(mut errors: Vec<Diagnostic>) -> Vec<Diagnostic> {
    errors.sort_by_key(|d| (d.span.start, d.code));
    let mut out: Vec<Diagnostic> = Vec::new();
    let mut counts: Vec<usize> = Vec::new();
    for d in errors {
        let same = out.iter().position(|first| {
            matches!(
                first.code,
                crate::diag::Code::ImportUnsupported | crate::diag::Code::ImportSyntax
            ) && d.code == first.code
                && d.message == first.message
        });
        match same {
            Some(i) => {
                counts[i] += 1;
                // The first few places are shown; the count says how many there are.
                if out[i].labels.len() < 4 {
                    out[i].labels.push(crate::diag::Label {
                        span: d.span,
                        message: "and here".into(),
                    });
                }
            }
            None => {
                out.push(d);
                counts.push(1);
            }
        }
    }
    for (d, n) in out.iter_mut().zip(counts) {
        if n > 1 {
            d.message = format!("{} ({n} places)", d.message);
        }
    }
    out
}

/// A rule's conclusions in groups that each conclude an output at most once, in order.
///
/// FLL and fuzzylite's FCL allow `y is a and y is b`; `.fz` and our FCL reader refuse it
/// (FZE0304). A writer puts each group in a rule of its own with the same condition, which means
/// the same: every conclusion is activated and aggregated on its own either way.
pub(crate) fn conclusion_groups(rule: &Rule) -> Vec<Vec<&Consequent>> {
    let mut groups: Vec<Vec<&Consequent>> = Vec::new();
    for q in &rule.consequents {
        let fits = |g: &Vec<&Consequent>| !g.iter().any(|p| p.output == q.output);
        match groups.iter_mut().find(|g| fits(g)) {
            Some(g) => g.push(q),
            None => groups.push(vec![q]),
        }
    }
    groups
}

/// Documentation lines as written: an imported line holding a line break (a lone `\r` read
/// from FLL) becomes one line per part, so no writer's comment ends early.
pub(crate) fn doc_lines(lines: &[String]) -> impl Iterator<Item = &str> {
    lines.iter().flat_map(|l| l.split(['\r', '\n']))
}
