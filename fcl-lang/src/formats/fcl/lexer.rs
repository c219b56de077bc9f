//! FCL text to tokens: names, numbers and punctuation with spans; comments and `///` docs.
//!
//! Comments: `(* ... *)` (IEC), `/* ... */`, `//` and `#` to the end of the line. A `///` line
//! is a documentation comment and is attached to the next token, so that docs written by
//! [`super::write`] come back into the IR. A `// unit: X` comment on the same line as the
//! token before it records the unit of the variable declared there.

use crate::diag::{Code, Diagnostic};
use crate::span::Span;

/// What a token is.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Kind {
    /// A name or keyword (keywords are recognised by the parser, case-insensitively).
    Word(String),
    /// An unsigned number literal.
    Number(f64),
    /// `:=`, `:`, `;`, `,`, `(`, `)`, `..`, `|`, `-`, `+`, `*`.
    Punct(&'static str),
    /// The formula of fuzzylite's `TERM name := Function formula;`, as written up to the `;`.
    Formula(String),
    /// End of the text.
    End,
}

/// One token.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Token {
    pub kind: Kind,
    pub span: Span,
    /// `///` lines right before it.
    pub doc: Vec<String>,
    /// The text of a `// unit: X` comment following it on the same line.
    pub unit: Option<String>,
}

impl Token {
    /// Whether this is the word `keyword`, in any case.
    pub fn is_word(&self, keyword: &str) -> bool {
        matches!(&self.kind, Kind::Word(w) if w.eq_ignore_ascii_case(keyword))
    }

    /// Whether this is the punctuation `p`.
    pub fn is_punct(&self, p: &str) -> bool {
        matches!(&self.kind, Kind::Punct(q) if *q == p)
    }

    /// How the token reads in a message.
    pub fn describe(&self) -> String {
        match &self.kind {
            Kind::Word(w) => format!("`{w}`"),
            Kind::Number(_) => "a number".to_string(),
            Kind::Punct(p) => format!("`{p}`"),
            Kind::Formula(_) => "a formula".to_string(),
            Kind::End => "the end of the file".to_string(),
        }
    }
}

const PUNCTS: [&str; 11] = [":=", "..", ":", ";", ",", "(", ")", "|", "-", "+", "*"];

/// Splits the text into tokens; the last one is [`Kind::End`].
pub(crate) fn lex(text: &str) -> Result<Vec<Token>, Diagnostic> {
    let bytes = text.as_bytes();
    let mut tokens: Vec<Token> = Vec::new();
    let mut doc: Vec<String> = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let rest = &text[i..];
        if rest.starts_with("///") && !rest.starts_with("////") {
            // A lone `\r` ends a line too, as everywhere line ends are counted.
            let end = rest.find(['\n', '\r']).map_or(text.len(), |n| i + n);
            let line = &text[i + 3..end];
            doc.push(line.strip_prefix(' ').unwrap_or(line).to_string());
            i = end;
            continue;
        }
        if rest.starts_with("//") || c == b'#' {
            let end = rest.find(['\n', '\r']).map_or(text.len(), |n| i + n);
            let body = text[i..end].trim_start_matches(['/', '#']).trim();
            if let (Some(unit), Some(last)) = (body.strip_prefix("unit:"), tokens.last_mut()) {
                // Only a unit `.fz` can write back is kept; any other comment is a comment.
                let unit = unit.trim();
                if !text[last.span.end..i].contains(['\n', '\r'])
                    && crate::formats::fll::read::valid_unit(unit)
                {
                    last.unit = Some(unit.to_string());
                }
            }
            i = end;
            continue;
        }
        if let Some(close) = [("(*", "*)"), ("/*", "*/")]
            .iter()
            .find(|(open, _)| rest.starts_with(open))
            .map(|(_, close)| *close)
        {
            match rest[2..].find(close) {
                Some(n) => i += 2 + n + 2,
                None => {
                    return Err(Diagnostic::new(
                        Code::ImportSyntax,
                        "comment is never closed",
                        Span::new(i, i + 2),
                    )
                    .with_primary("comment opened here")
                    .with_help(format!("close it with `{close}`")))
                }
            }
            continue;
        }
        let start = i;
        let kind = if c.is_ascii_alphabetic() || c == b'_' {
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            Kind::Word(text[start..i].to_string())
        } else if c.is_ascii_digit()
            || (c == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            i = number_end(bytes, i);
            match text[start..i].parse::<f64>() {
                Ok(v) => Kind::Number(v),
                Err(_) => {
                    return Err(Diagnostic::new(
                        Code::ImportSyntax,
                        format!("`{}` is not a number", &text[start..i]),
                        Span::new(start, i),
                    )
                    .with_primary("malformed number")
                    .with_help("write numbers like `1`, `-0.5`, `2.5e-3`"))
                }
            }
        } else if let Some(p) = PUNCTS.iter().find(|p| rest.starts_with(**p)) {
            i += p.len();
            Kind::Punct(p)
        } else {
            let ch = rest.chars().next().unwrap_or(' ');
            return Err(Diagnostic::new(
                Code::ImportSyntax,
                format!("unexpected character `{ch}`"),
                Span::new(start, start + ch.len_utf8()),
            )
            .with_primary("not part of FCL")
            .with_help("FCL has names, numbers, `:=`, `:`, `;`, `,`, `(`, `)` and `..`"));
        };
        // fuzzylite's `TERM name := Function sin(x) / x;` and jFuzzyLogic's `TERM name :=
        // FUNCTION (x * 0.5) + 1;`: the formula has characters of its own (`/`, `^`), so it is
        // one token, the text up to the `;` (or the line's end).
        let formula = matches!(&kind, Kind::Word(w) if w.eq_ignore_ascii_case("Function"))
            && tokens.last().is_some_and(|t| t.is_punct(":="));
        let jfuzzylogic = matches!(&kind, Kind::Word(w) if w != "Function");
        tokens.push(Token {
            kind,
            span: Span::new(start, i),
            doc: std::mem::take(&mut doc),
            unit: None,
        });
        if formula {
            let rest = &text[i..];
            let end = i + rest.find([';', '\n', '\r']).unwrap_or(rest.len());
            let body = &text[i..end];
            let from = i + (body.len() - body.trim_start().len());
            let to = i + body.trim_end().len();
            if from < to {
                let formula = if jfuzzylogic {
                    jfuzzylogic_formula(&text[from..to], from)?
                } else {
                    text[from..to].to_string()
                };
                tokens.push(Token {
                    kind: Kind::Formula(formula),
                    span: Span::new(from, to),
                    doc: Vec::new(),
                    unit: None,
                });
            }
            i = end;
        }
    }
    tokens.push(Token {
        kind: Kind::End,
        span: Span::new(text.len(), text.len()),
        doc,
        unit: None,
    });
    Ok(tokens)
}

/// The end of a number literal starting at `i`: digits, one `.` not followed by another `.`
/// (so `0..30` is `0`, `..`, `30`), an exponent.
fn number_end(bytes: &[u8], mut i: usize) -> usize {
    while i < bytes.len() && bytes[i].is_ascii_digit() {
        i += 1;
    }
    if i < bytes.len() && bytes[i] == b'.' && bytes.get(i + 1) != Some(&b'.') {
        i += 1;
        while i < bytes.len() && bytes[i].is_ascii_digit() {
            i += 1;
        }
    }
    if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
        let mut j = i + 1;
        if j < bytes.len() && (bytes[j] == b'+' || bytes[j] == b'-') {
            j += 1;
        }
        if j < bytes.len() && bytes[j].is_ascii_digit() {
            i = j;
            while i < bytes.len() && bytes[i].is_ascii_digit() {
                i += 1;
            }
        }
    }
    i
}

/// jFuzzyLogic's `FUNCTION` expression as a formula of ours, offset for offset (so that the
/// formula's diagnostics point into the file): its functions `EXP`, `SIN`, `COS`, `TAN` and
/// `ABS` in lower case, the rest as written, which means the same where jFuzzyLogic's grammar
/// (`fcl/Fcl.g`: `+ -` below `* /` below `^ %`, each from the left) and ours agree. Where they
/// do not, an error: `LN` and `LOG` (log10; ours are `log` and `log10`), `%` (jFuzzyLogic's
/// binds tighter than `*` and keeps the dividend's sign) and `a ^ b ^ c` (grouped from the
/// left there, from the right here).
fn jfuzzylogic_formula(text: &str, at: usize) -> Result<String, Diagnostic> {
    let refuse = |offset: usize, len: usize, what: &str, help: &str| {
        Diagnostic::new(
            Code::ImportUnsupported,
            format!("jFuzzyLogic's {what} in a FUNCTION"),
            Span::new(at + offset, at + offset + len),
        )
        .with_primary("not read")
        .with_help(help.to_string())
    };
    let mut out = String::with_capacity(text.len());
    let mut powers_in_a_row = 0;
    let mut depth_of_power: Option<usize> = None;
    let mut depth = 0usize;
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_alphabetic() {
            let end = text[i..]
                .find(|ch: char| !(ch.is_ascii_alphanumeric() || ch == '_'))
                .map_or(text.len(), |n| i + n);
            let word = &text[i..end];
            let call = text[end..].trim_start().starts_with('(');
            match word.to_ascii_uppercase().as_str() {
                "EXP" | "SIN" | "COS" | "TAN" | "ABS" if call => {
                    out.push_str(&word.to_ascii_lowercase());
                }
                "LN" | "LOG" if call => {
                    return Err(refuse(
                        i,
                        word.len(),
                        &format!("`{word}`"),
                        "write it as `log(...)` (natural) or `log10(...)` in the .fz file; \
                         jFuzzyLogic's LOG is log10, ours is the natural one",
                    ));
                }
                _ => out.push_str(word),
            }
            i = end;
            continue;
        }
        match c {
            b'%' => {
                return Err(refuse(
                    i,
                    1,
                    "`%`",
                    "jFuzzyLogic's `%` binds tighter than `*` and keeps the dividend's sign: \
                         write `fmod(a, b)` in the .fz file",
                ))
            }
            b'(' => depth += 1,
            b')' => {
                depth = depth.saturating_sub(1);
                if depth_of_power.is_some_and(|d| d > depth) {
                    depth_of_power = None;
                    powers_in_a_row = 0;
                }
            }
            b'^' => {
                if depth_of_power == Some(depth) {
                    powers_in_a_row += 1;
                } else {
                    depth_of_power = Some(depth);
                    powers_in_a_row = 1;
                }
                if powers_in_a_row > 1 {
                    return Err(refuse(
                        i,
                        1,
                        "`a ^ b ^ c`",
                        "jFuzzyLogic groups it from the left, ours from the right: write \
                         `(a ^ b) ^ c`",
                    ));
                }
            }
            b'+' | b'-' | b'*' | b'/' if depth_of_power == Some(depth) => {
                depth_of_power = None;
                powers_in_a_row = 0;
            }
            _ => {}
        }
        // Any other character as it is, whole (a multi-byte one is not a byte of ours).
        let ch = text[i..].chars().next().unwrap_or(' ');
        out.push(ch);
        i += ch.len_utf8();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<Kind> {
        lex(text).unwrap().into_iter().map(|t| t.kind).collect()
    }

    #[test]
    fn ranges_comments_and_docs() {
        assert_eq!(
            kinds("RANGE := (0 .. 30); (* iec *) /* c */ // line\n# hash\n1.5e-3"),
            [
                Kind::Word("RANGE".into()),
                Kind::Punct(":="),
                Kind::Punct("("),
                Kind::Number(0.0),
                Kind::Punct(".."),
                Kind::Number(30.0),
                Kind::Punct(")"),
                Kind::Punct(";"),
                Kind::Number(1.5e-3),
                Kind::End
            ]
        );
        assert_eq!(
            kinds("(0..30)")[1..4],
            [Kind::Number(0.0), Kind::Punct(".."), Kind::Number(30.0)]
        );
        let t = lex("/// the tip\ntip : REAL; // unit: %\n").unwrap();
        assert_eq!(t[0].doc, ["the tip"]);
        assert_eq!(t[3].unit.as_deref(), Some("%"));
    }

    #[test]
    fn unclosed_comment_is_an_error() {
        let e = lex("FUNCTION_BLOCK (* oops").unwrap_err();
        assert_eq!(e.span, Span::new(15, 17));
    }
}
