//! `.fis` text to sections of `key = value` entries and rule lines, with byte spans.

use crate::diag::{Code, Diagnostic};
use crate::span::Span;

/// A piece of the file and where it is.
#[derive(Debug, Clone, Copy)]
pub(super) struct Tok<'a> {
    pub text: &'a str,
    pub span: Span,
}

impl<'a> Tok<'a> {
    fn new(text: &'a str, start: usize) -> Self {
        Tok {
            text,
            span: Span::new(start, start + text.len()),
        }
    }

    /// The part `range` of this token (byte offsets into its text).
    pub fn slice(&self, range: std::ops::Range<usize>) -> Tok<'a> {
        Tok::new(&self.text[range.clone()], self.span.start + range.start)
    }

    /// The token without surrounding white space.
    pub fn trim(&self) -> Tok<'a> {
        let start = self.text.len() - self.text.trim_start().len();
        let end = self.text.trim_end().len().max(start);
        self.slice(start..end)
    }
}

/// One `[Name]` section: its entries, and for `[Rules]` its lines.
pub(super) struct Section<'a> {
    pub name: Tok<'a>,
    pub entries: Vec<(Tok<'a>, Tok<'a>)>,
    pub lines: Vec<Tok<'a>>,
}

/// The sections of a file and the lines that fit no section.
pub(super) fn sections(text: &str) -> (Vec<Section<'_>>, Vec<Diagnostic>) {
    let mut sections: Vec<Section<'_>> = Vec::new();
    let mut errors = Vec::new();
    let mut start = 0;
    for raw in text.split_inclusive('\n') {
        let line = Tok::new(raw.trim_end_matches(['\n', '\r']), start).trim();
        start += raw.len();
        // `%` is MATLAB's comment, `#` Octave's (the toolkit's files use both).
        if line.text.is_empty() || line.text.starts_with(['%', '#']) {
            continue;
        }
        if let Some(inner) = line.text.strip_prefix('[') {
            match inner.strip_suffix(']') {
                Some(name) => sections.push(Section {
                    name: line.slice(1..1 + name.len()).trim(),
                    entries: Vec::new(),
                    lines: Vec::new(),
                }),
                None => errors.push(
                    Diagnostic::new(
                        Code::ImportSyntax,
                        "a section header without `]`",
                        line.span,
                    )
                    .with_primary("unclosed header")
                    .with_help(
                        "sections are written `[System]`, `[Input1]`, `[Output1]`, `[Rules]`",
                    ),
                ),
            }
            continue;
        }
        let Some(section) = sections.last_mut() else {
            errors.push(
                Diagnostic::new(
                    Code::ImportSyntax,
                    "text before the first section",
                    line.span,
                )
                .with_primary("outside any section")
                .with_help("a .fis file starts with `[System]`"),
            );
            continue;
        };
        if section.name.text == "Rules" {
            section.lines.push(line);
            continue;
        }
        match line.text.find('=') {
            Some(eq) => section.entries.push((
                line.slice(0..eq).trim(),
                line.slice(eq + 1..line.text.len()).trim(),
            )),
            None => errors.push(
                Diagnostic::new(Code::ImportSyntax, "a line that is not `key = value`", line.span)
                    .with_primary("expected `=`")
                    .with_help("entries are written `Name='service'`, `Range=[0 10]`, `MF1='poor':'trimf',[0 0 5]`"),
            ),
        }
    }
    (sections, errors)
}

/// A quoted string `'...'` (MATLAB doubles a quote inside it), its content as written.
pub(super) fn string<'a>(value: Tok<'a>) -> Option<(Tok<'a>, Tok<'a>)> {
    let text = value.text;
    if !text.starts_with('\'') {
        return None;
    }
    let bytes = text.as_bytes();
    let mut i = 1;
    while i < bytes.len() {
        if bytes[i] == b'\'' {
            if bytes.get(i + 1) == Some(&b'\'') {
                i += 2;
                continue;
            }
            return Some((value.slice(1..i), value.slice(i + 1..text.len()).trim()));
        }
        i += 1;
    }
    None
}

/// A number as MATLAB writes it (`Inf`, `NaN` included).
pub(super) fn number(text: &str) -> Option<f64> {
    match text {
        "Inf" | "inf" | "+Inf" => Some(f64::INFINITY),
        "-Inf" | "-inf" => Some(f64::NEG_INFINITY),
        "NaN" | "nan" => Some(f64::NAN),
        _ if text.starts_with(|c: char| c.is_ascii_digit() || "+-.".contains(c)) => {
            text.parse().ok()
        }
        _ => None,
    }
}

/// The numbers of a vector `[a b c]` (spaces or commas between them), each with its token.
pub(super) fn vector<'a>(value: Tok<'a>) -> Option<Vec<(f64, Tok<'a>)>> {
    let inner = value.text.strip_prefix('[')?.strip_suffix(']')?;
    let inner = value.slice(1..1 + inner.len());
    numbers(inner)
}

/// Numbers separated by white space or commas.
pub(super) fn numbers(text: Tok<'_>) -> Option<Vec<(f64, Tok<'_>)>> {
    let mut out = Vec::new();
    let mut start = None;
    for (i, c) in text.text.char_indices().chain([(text.text.len(), ' ')]) {
        let separator = c.is_whitespace() || c == ',';
        match (start, separator) {
            (None, false) => start = Some(i),
            (Some(s), true) => {
                let t = text.slice(s..i);
                out.push((number(t.text)?, t));
                start = None;
            }
            _ => {}
        }
    }
    Some(out)
}
