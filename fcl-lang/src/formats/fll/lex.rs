//! FLL text to `key: value` lines with byte spans, as fuzzylite's `FllImporter` reads it.
//!
//! fuzzylite cuts each line at its first `#`, trims it, skips it when empty or when it starts
//! with `%` or `//`, and splits it at its first `:`. We do the same, and keep the text of
//! whole-line `#` comments so that they can become the documentation of the item they precede.
//! A line may hold several statements separated by `;`, as fuzzylite reads one-line FLL when
//! its importer's separator is set to `;` (the part after a `#` is a comment first).

use crate::diag::{Code, Diagnostic};
use crate::span::Span;

/// A piece of the source text and where it is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Tok<'a> {
    /// The text.
    pub text: &'a str,
    /// Where it is.
    pub span: Span,
}

impl<'a> Tok<'a> {
    /// The whitespace-separated words of the token, each with its own span.
    pub fn words(self) -> Vec<Tok<'a>> {
        let mut out = Vec::new();
        let mut start = None;
        for (i, ch) in self.text.char_indices() {
            match (ch.is_whitespace(), start) {
                (true, Some(s)) => {
                    out.push(self.sub(s, i));
                    start = None;
                }
                (false, None) => start = Some(i),
                _ => {}
            }
        }
        if let Some(s) = start {
            out.push(self.sub(s, self.text.len()));
        }
        out
    }

    /// The part `from..to` (byte offsets into this token's text).
    pub fn sub(self, from: usize, to: usize) -> Tok<'a> {
        Tok {
            text: &self.text[from..to],
            span: Span::new(self.span.start + from, self.span.start + to),
        }
    }

    /// The token without surrounding whitespace.
    pub fn trim(self) -> Tok<'a> {
        let start = self.text.len() - self.text.trim_start().len();
        let end = self.text.trim_end().len();
        if start >= end {
            return self.sub(start.min(end), start.min(end));
        }
        self.sub(start, end)
    }
}

/// One line of the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum Line<'a> {
    /// `key: value` (the value may be empty).
    Entry {
        /// The text before the first colon, trimmed.
        key: Tok<'a>,
        /// The text after it, trimmed.
        value: Tok<'a>,
        /// The whole line without its comment.
        span: Span,
    },
    /// A line holding only a `#` comment: its text after the `#`, trimmed.
    Comment(Tok<'a>),
}

/// The lines of an FLL text, or an error for each line that is not `key: value`.
pub(super) fn lines(text: &str) -> (Vec<Line<'_>>, Vec<Diagnostic>) {
    let mut out = Vec::new();
    let mut errors = Vec::new();
    let mut offset = 0;
    for raw in text.split_inclusive('\n') {
        let line = Tok {
            text: raw.trim_end_matches(['\n', '\r']),
            span: Span::new(offset, offset + raw.trim_end_matches(['\n', '\r']).len()),
        };
        offset += raw.len();
        let (content, comment) = match line.text.find('#') {
            Some(i) => (
                line.sub(0, i).trim(),
                Some(line.sub(i + 1, line.text.len()).trim()),
            ),
            None => (line.trim(), None),
        };
        if content.text.is_empty() {
            if let Some(comment) = comment {
                out.push(Line::Comment(comment));
            }
            continue;
        }
        if content.text.starts_with('%') || content.text.starts_with("//") {
            continue;
        }
        // Statements may also be separated by `;` (fuzzylite's exporter writes one-line FLL
        // with `FllExporter(indent, "; ")`); `;` appears nowhere else in the language.
        let mut from = 0;
        for piece in content.text.split(';') {
            let statement = content.sub(from, from + piece.len()).trim();
            from += piece.len() + 1;
            if statement.text.is_empty() {
                continue;
            }
            let Some(colon) = statement.text.find(':') else {
                errors.push(
                    Diagnostic::new(
                        Code::ImportSyntax,
                        "expected `key: value`",
                        statement.span,
                    )
                    .with_primary("no `:` here")
                    .with_help(
                        "every FLL line (or `;`-separated statement) is `key: value`, such as `range: 0 10` or `term: low Ramp 5 0`",
                    ),
                );
                continue;
            };
            out.push(Line::Entry {
                key: statement.sub(0, colon).trim(),
                value: statement.sub(colon + 1, statement.text.len()).trim(),
                span: statement.span,
            });
        }
    }
    (out, errors)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_keep_spans_and_comments() {
        let text = "# doc\nEngine: e  # trailing\n  range: 0 1\n% skipped\nbroken\n";
        let (lines, errors) = lines(text);
        assert_eq!(errors.len(), 1);
        assert_eq!(&text[errors[0].span.range()], "broken");
        assert_eq!(lines.len(), 3);
        let Line::Comment(doc) = &lines[0] else {
            panic!("a comment")
        };
        assert_eq!(doc.text, "doc");
        let Line::Entry { key, value, .. } = &lines[2] else {
            panic!("an entry")
        };
        assert_eq!(key.text, "range");
        let words = value.words();
        assert_eq!(words.len(), 2);
        assert_eq!(&text[words[1].span.range()], "1");
    }
}
