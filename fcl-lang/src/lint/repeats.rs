//! One finding at many places (a rule pasted 10^5 times) is reported once: the first place is
//! the lint, the others are listed in its `also` and summed up in a note, so the output stays a
//! few lines long and the work stays linear.

use std::collections::HashMap;

use super::Lint;
use crate::diag::Severity;
use crate::span::{SourceFile, Span};

/// How many further lines the note names before it skips to the last one.
const LINES_NAMED: usize = 5;

/// Merges lints with the same code, severity and finding key, keeping the order of first places.
pub(crate) fn merge(file: &SourceFile, lints: Vec<Lint>) -> Vec<Lint> {
    let mut out: Vec<Lint> = Vec::with_capacity(lints.len());
    let mut first: HashMap<(super::LintCode, Severity, Span, usize), usize> = HashMap::new();
    for mut lint in lints {
        let copies = std::mem::take(&mut lint.copies);
        let Some((span, n)) = lint.same_finding else {
            lint.also.extend(copies.iter().map(|c| c.0));
            out.push(lint);
            continue;
        };
        let at = match first.entry((lint.code, lint.severity, span, n)) {
            std::collections::hash_map::Entry::Occupied(e) => {
                out[*e.get()].also.push(lint.span);
                *e.get()
            }
            std::collections::hash_map::Entry::Vacant(e) => {
                e.insert(out.len());
                out.push(lint);
                out.len() - 1
            }
        };
        out[at].also.extend(copies.iter().map(|c| c.0));
    }
    for lint in &mut out {
        if !lint.also.is_empty() {
            // In the order of the file, as if every copy had been a lint of its own.
            lint.also.sort_by_key(|s| s.start);
            lint.note = Some(note(file, &lint.also));
        }
    }
    out
}

/// `3 more places, on lines 8, 9 and 10`; long lists name a few lines, then the last.
fn note(file: &SourceFile, also: &[Span]) -> String {
    let line = |s: &Span| file.line_col(s.start).0.to_string();
    let named = match also {
        [] => String::new(),
        [one] => format!("line {}", line(one)),
        [init @ .., last] if init.len() <= LINES_NAMED => {
            let init: Vec<String> = init.iter().map(line).collect();
            format!("lines {} and {}", init.join(", "), line(last))
        }
        [.., last] => {
            let init: Vec<String> = also[..LINES_NAMED].iter().map(line).collect();
            format!("lines {}, ... {}", init.join(", "), line(last))
        }
    };
    let places = if also.len() == 1 { "place" } else { "places" };
    format!("the same at {} more {places}, on {named}", also.len())
}
