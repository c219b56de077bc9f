//! Other tools' rule-base formats, read into and written from the one IR.
//!
//! - [`fcl`]: IEC 61131-7 Fuzzy Control Language (`.fcl`) and the dialects of jFuzzyLogic and
//!   fuzzylite, read and written;
//! - [`fll`]: fuzzylite's FuzzyLite Language (`.fll`), read and written;
//! - [`fz`]: the IR written back as `.fz` text, so that any import can be saved in our language.

pub mod fcl;
pub mod fll;
pub mod fz;

use crate::ir::{Consequent, Controller, Rule};
use crate::{Diagnostic, SourceFile};

/// A rule-file format, told by the file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Our language, `.fz`.
    Fz,
    /// IEC 61131-7 FCL, `.fcl`.
    Fcl,
    /// fuzzylite's FLL, `.fll`.
    Fll,
}

impl Format {
    /// The format of a path by its extension (any case); `None` for any other extension.
    pub fn from_path(path: &str) -> Option<Format> {
        let extension = std::path::Path::new(path).extension()?.to_str()?;
        match extension.to_ascii_lowercase().as_str() {
            "fz" => Some(Format::Fz),
            "fcl" => Some(Format::Fcl),
            "fll" => Some(Format::Fll),
            _ => None,
        }
    }

    /// The format of a file by its name, `.fz` when the extension says nothing (`<stdin>`).
    pub fn of(file: &SourceFile) -> Format {
        Format::from_path(&file.name).unwrap_or(Format::Fz)
    }
}

/// A file's controllers in its format: `.fz` compiled, FCL and FLL imported (diagnostics point
/// into the file as written).
pub fn read(file: &SourceFile, format: Format) -> Result<Vec<Controller>, Vec<Diagnostic>> {
    match format {
        Format::Fz => crate::compile(file),
        Format::Fcl => fcl::read(file),
        Format::Fll => fll::read(file),
    }
}

/// [`read`] in the format the file's name says (`.fz` unless `.fcl` or `.fll`).
pub fn read_any(file: &SourceFile) -> Result<Vec<Controller>, Vec<Diagnostic>> {
    read(file, Format::of(file))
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
