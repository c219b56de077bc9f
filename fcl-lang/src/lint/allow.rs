//! `// fuzzc: allow(CODE, ...) reason` and `// fuzzc: deny(CODE, ...)` comments.
//!
//! A directive is a whole-line `//` comment. It applies to the item that starts on the next
//! line that is not blank and not a comment (`///` docs in between are skipped): a controller,
//! a variable, a term, a setting, a rule, a table or a table row (before a `rules {` line: every
//! rule of the block), and to every lint whose primary span lies inside that item. Comments need no grammar, so formatters and converters keep them as they
//! keep any comment. An allow needs a reason after the closing parenthesis (FZW0901 otherwise);
//! a directive that is malformed or names an unknown code is FZW0902; an allow that suppresses
//! nothing, or that is attached to no item, is FZW0903. A directive in the file beats the
//! command line: `allow` suppresses even under `--deny`, `deny` makes an error even under
//! `--allow`.

use super::{Lint, LintCode, Options};
use crate::ast;
use crate::diag::Severity;
use crate::span::{SourceFile, Span};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Allow,
    Deny,
}

#[derive(Debug)]
struct Directive {
    kind: Kind,
    codes: Vec<LintCode>,
    used: Vec<bool>,
    span: Span,
    scope: Option<Span>,
}

/// Applies the file's directives and the command line to the lints found, adds the lints about
/// the directives themselves, and sorts by position.
pub(crate) fn apply(
    file: &SourceFile,
    syntax: &ast::File,
    found: Vec<Lint>,
    options: &Options,
) -> Vec<Lint> {
    let mut own = Vec::new();
    let mut directives = parse(file, syntax, &mut own);
    let mut out = Vec::with_capacity(found.len());
    for mut lint in found {
        let main = outcome(&mut directives, lint.code, lint.span, options);
        // Folded copies of the finding stay folded where their verdict is the first place's;
        // the others become lints of their own, one per severity, with their copies.
        let copies = std::mem::take(&mut lint.copies);
        let mut apart: Vec<Lint> = Vec::new();
        for copy in copies {
            let Some(severity) = outcome(&mut directives, lint.code, copy.0, options) else {
                continue;
            };
            if main == Some(severity) {
                lint.copies.push(copy);
            } else if let Some(other) = apart.iter_mut().find(|l| l.severity == severity) {
                other.copies.push(copy);
            } else {
                let mut other = lint.copy_at(copy);
                other.severity = severity;
                apart.push(other);
            }
        }
        if let Some(severity) = main {
            lint.severity = severity;
            out.push(lint);
        }
        out.extend(apart);
    }
    for d in &directives {
        if d.kind != Kind::Allow {
            continue;
        }
        let unused: Vec<&str> = d
            .codes
            .iter()
            .zip(&d.used)
            .filter(|(_, used)| !**used)
            .map(|(c, _)| c.as_str())
            .collect();
        if d.scope.is_none() {
            own.push(
                Lint::new(
                    LintCode::UnusedAllow,
                    "this `fuzzc: allow` is not attached to anything",
                    d.span,
                )
                .with_primary("no item starts on the next line")
                .with_help(
                    "put the comment on the line right before the controller, variable, term, \
                     rule or table it is about",
                ),
            );
        } else if !unused.is_empty() {
            own.push(
                Lint::new(
                    LintCode::UnusedAllow,
                    format!("`fuzzc: allow({})` allows nothing here", unused.join(", ")),
                    d.span,
                )
                .with_primary("no such lint in the item below")
                .with_help("delete the code (the lint it allowed is gone)"),
            );
        }
    }
    for mut lint in own {
        if let Some(level) = options.level(lint.code) {
            lint.severity = level;
            out.push(lint);
        }
    }
    out.sort_by_key(|l| (l.span.start, l.code));
    out
}

/// The severity a finding of `code` at `span` is reported at, or `None` where it is allowed.
fn outcome(
    directives: &mut [Directive],
    code: LintCode,
    span: Span,
    options: &Options,
) -> Option<Severity> {
    match verdict(directives, code, span) {
        Some(Kind::Allow) => None,
        Some(Kind::Deny) => Some(Severity::Error),
        None => options.level(code),
    }
}

fn verdict(directives: &mut [Directive], code: LintCode, span: Span) -> Option<Kind> {
    // The innermost directive wins: scopes are nested items, so the latest start is innermost.
    let mut best: Option<(usize, usize)> = None;
    for (i, d) in directives.iter().enumerate() {
        let Some(scope) = d.scope else { continue };
        if !(scope.start <= span.start && span.end <= scope.end) {
            continue;
        }
        if let Some(k) = d.codes.iter().position(|c| *c == code) {
            if best.is_none_or(|(b, _)| directives[b].scope.is_some_and(|s| s.start <= scope.start))
            {
                best = Some((i, k));
            }
        }
    }
    let (i, k) = best?;
    directives[i].used[k] = true;
    Some(directives[i].kind)
}

/// Every directive of the file; lints about malformed ones go to `own`.
fn parse(file: &SourceFile, syntax: &ast::File, own: &mut Vec<Lint>) -> Vec<Directive> {
    let items = item_spans(syntax);
    let blocks = rule_runs(syntax);
    let lines: Vec<(usize, &str)> = line_offsets(&file.text);
    let mut out = Vec::new();
    for (n, &(start, line)) in lines.iter().enumerate() {
        let trimmed = line.trim_start();
        let Some(body) = trimmed.strip_prefix("//") else {
            continue;
        };
        if body.starts_with('/') {
            continue;
        }
        let Some(rest) = body.trim_start().strip_prefix("fuzzc:") else {
            continue;
        };
        let indent = line.len() - trimmed.len();
        let span = Span::new(start + indent, start + line.trim_end().len());
        let rest = rest.trim();
        let parsed = rest
            .strip_prefix("allow(")
            .map(|r| (Kind::Allow, r))
            .or_else(|| rest.strip_prefix("deny(").map(|r| (Kind::Deny, r)));
        let Some((kind, r)) = parsed else {
            own.push(bad(span, format!("unknown directive `fuzzc: {rest}`")));
            continue;
        };
        let Some((inside, reason)) = r.split_once(')') else {
            own.push(bad(
                span,
                "a `fuzzc:` directive needs a closing `)`".to_string(),
            ));
            continue;
        };
        let mut codes = Vec::new();
        for word in inside.split(',').map(str::trim).filter(|w| !w.is_empty()) {
            match LintCode::parse(word) {
                Some(code) => codes.push(code),
                None => own.push(bad(span, format!("`{word}` is not a lint code or name"))),
            }
        }
        if codes.is_empty() {
            own.push(bad(span, "the directive names no lint code".to_string()));
            continue;
        }
        if kind == Kind::Allow && reason.trim().is_empty() {
            own.push(
                Lint::new(
                    LintCode::AllowWithoutReason,
                    "`fuzzc: allow(...)` without a reason",
                    span,
                )
                .with_primary("say why after the `)`")
                .with_help("e.g. `// fuzzc: allow(FZW0101) the default 0 is the safe value there`"),
            );
        }
        let scope = target(&lines, n, &items, &blocks);
        out.push(Directive {
            kind,
            used: vec![false; codes.len()],
            codes,
            span,
            scope,
        });
    }
    out
}

fn bad(span: Span, message: String) -> Lint {
    Lint::new(LintCode::BadDirective, message, span)
        .with_primary("not understood")
        .with_help("write `// fuzzc: allow(FZW0101, FZW0301) reason` or `// fuzzc: deny(FZW0101)`")
}

/// `(offset, line)` for every line, without the line break.
fn line_offsets(text: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        out.push((offset, line.trim_end_matches(['\n', '\r'])));
        offset += line.len();
    }
    out
}

/// The outermost item starting between the directive and the end of the next code line; for a
/// `rules {` line, every rule of the block.
fn target(
    lines: &[(usize, &str)],
    directive: usize,
    items: &[Span],
    blocks: &[Span],
) -> Option<Span> {
    let from = lines[directive].0 + lines[directive].1.len();
    let (start, line) = lines[directive + 1..].iter().find(|(_, l)| {
        let t = l.trim_start();
        !t.is_empty() && !t.starts_with("//")
    })?;
    let opens_block = line
        .trim_start()
        .strip_prefix("rules")
        .is_some_and(|rest| rest.trim_start().starts_with('{'));
    if opens_block {
        return blocks
            .iter()
            .filter(|b| b.start >= *start)
            .min_by_key(|b| b.start)
            .copied();
    }
    let to = start + line.len();
    items
        .iter()
        .filter(|s| s.start >= from && s.start <= to)
        .max_by_key(|s| (s.end - s.start, usize::MAX - s.start))
        .copied()
}

fn item_spans(syntax: &ast::File) -> Vec<Span> {
    let mut out = Vec::new();
    for c in &syntax.controllers {
        out.push(c.span);
        for item in &c.items {
            match item {
                ast::Item::Variable(v) => {
                    out.push(v.span);
                    out.extend(v.terms.iter().map(|t| t.name.span.join(t.call_span)));
                    out.extend(v.settings.iter().map(|s| s.span));
                }
                ast::Item::Setting(s) => out.push(s.span),
                ast::Item::Rule(r) => out.push(r.span),
                ast::Item::Table(t) => {
                    out.push(t.span);
                    out.extend(t.rows.iter().map(|r| r.span));
                }
            }
        }
    }
    out
}

/// The spans of consecutive rules (a `rules { ... }` block; two adjacent blocks join).
fn rule_runs(syntax: &ast::File) -> Vec<Span> {
    let mut out = Vec::new();
    for c in &syntax.controllers {
        let mut run: Option<Span> = None;
        for item in &c.items {
            match (item, run) {
                (ast::Item::Rule(r), Some(s)) => run = Some(s.join(r.span)),
                (ast::Item::Rule(r), None) => run = Some(r.span),
                (_, Some(s)) => {
                    out.push(s);
                    run = None;
                }
                _ => {}
            }
        }
        out.extend(run);
    }
    out
}
