//! The layout itself: the syntax tree printed line by line, comments placed by position.
//!
//! Comments are taken in source order. Before an element is printed, every comment that starts
//! before its end goes on lines of their own above it (comments inside a one-line element move
//! up); after it, comments on the same source line stay at the end of its line. Whatever is left
//! before a closing `}` stays inside the block, and the rest goes at the end of the file, so no
//! comment is ever dropped.

use crate::ast::*;
use crate::span::Span;

use super::pieces::{expr_text, number_literal};
use super::trivia::{Trivia, TriviaKind};

/// Spaces per nesting level.
const INDENT: usize = 4;
/// Rules longer than this (with their indent) continue on a second line from `then`.
const MAX_WIDTH: usize = 100;

pub(super) struct Printer<'t> {
    text: &'t str,
    /// Comments (not doc lines), in order.
    comments: Vec<Span>,
    /// Comments and doc lines: text skipped when looking for braces.
    trivia: Vec<Span>,
    /// The next comment to place.
    next: usize,
    out: String,
    /// The source offset just past the last thing placed.
    last_end: usize,
    /// A blank line goes before the next line (unless it opens or closes a block).
    blank_pending: bool,
    /// The last line printed opened a block.
    at_block_start: bool,
    /// The current output line is unfinished.
    line_open: bool,
    /// Where in `out` each trailing comment's line gets its comment: for aligning them.
    trailing_marks: Vec<usize>,
}

impl<'t> Printer<'t> {
    pub(super) fn new(text: &'t str, trivia: &[Trivia]) -> Self {
        Printer {
            text,
            comments: trivia
                .iter()
                .filter(|t| t.kind != TriviaKind::Doc)
                .map(|t| t.span)
                .collect(),
            trivia: trivia.iter().map(|t| t.span).collect(),
            next: 0,
            out: String::new(),
            last_end: 0,
            blank_pending: false,
            at_block_start: true,
            line_open: false,
            trailing_marks: Vec::new(),
        }
    }

    pub(super) fn file(mut self, file: &File) -> String {
        for controller in &file.controllers {
            self.blank_pending = true;
            self.controller(controller);
        }
        self.leading(usize::MAX, 0);
        self.end_line();
        align_trailing(&mut self.out, &self.trailing_marks);
        self.out
    }

    // ---- lines, blank lines and comments

    fn end_line(&mut self) {
        if self.line_open {
            while self.out.ends_with(' ') {
                self.out.pop();
            }
            self.out.push('\n');
            self.line_open = false;
        }
    }

    /// Starts a line; `gap_to` is the source offset of what it shows, to keep one blank line
    /// where the source had one or more.
    fn start_line(&mut self, gap_to: Option<usize>, indent: usize) {
        self.end_line();
        if let Some(pos) = gap_to {
            if self.last_end < pos && has_blank_line(&self.text[self.last_end..pos]) {
                self.blank_pending = true;
            }
        }
        if self.blank_pending && !self.at_block_start && !self.out.is_empty() {
            self.out.push('\n');
        }
        self.blank_pending = false;
        self.at_block_start = false;
        self.out.extend(std::iter::repeat_n(' ', indent * INDENT));
        self.line_open = true;
    }

    fn comment_text(&self, span: Span) -> &'t str {
        self.text[span.range()].trim_end()
    }

    /// Places every comment starting before `before` on lines of their own.
    fn leading(&mut self, before: usize, indent: usize) {
        while let Some(&span) = self.comments.get(self.next) {
            if span.start >= before {
                break;
            }
            self.start_line(Some(span.start), indent);
            self.out.push_str(self.comment_text(span));
            self.end_line();
            self.last_end = self.last_end.max(span.end);
            self.next += 1;
        }
    }

    /// Appends the comments that follow `end` on the same source line to the open line.
    fn trailing(&mut self, end: usize) {
        self.last_end = self.last_end.max(end);
        while let Some(&span) = self.comments.get(self.next) {
            let between = self.text.get(self.last_end..span.start).unwrap_or("x");
            if !between.chars().all(|c| c == ' ' || c == '\t') {
                break;
            }
            // Only the line's first trailing comment is aligned; the others follow it.
            let line_marked = self
                .trailing_marks
                .last()
                .is_some_and(|m| !self.out[*m..].contains('\n'));
            if !line_marked {
                self.trailing_marks.push(self.out.len());
            }
            self.out.push_str("  ");
            self.out.push_str(self.comment_text(span));
            self.last_end = span.end;
            self.next += 1;
            if self.text[span.range()].starts_with("//") {
                break;
            }
        }
    }

    /// Starts an element's first line: a blank line if the source had one, its docs, the indent.
    fn begin(&mut self, start: usize, doc: &[String], indent: usize) {
        self.start_line(Some(start), indent);
        for line in doc {
            if line.is_empty() {
                self.out.push_str("///");
            } else {
                self.out.push_str("/// ");
                self.out.push_str(line);
            }
            self.start_line(None, indent);
        }
    }

    /// A block's header line: comments before it, docs, text and `{`.
    fn open(&mut self, start: usize, brace: usize, doc: &[String], header: &str, indent: usize) {
        self.leading(brace + 1, indent);
        self.begin(start, doc, indent);
        self.out.push_str(header);
        self.out.push_str(" {");
        self.trailing(brace + 1);
        self.end_line();
        self.at_block_start = true;
    }

    /// A block's `}` at `brace`, after the comments still inside the block.
    fn close(&mut self, brace: usize, indent: usize) {
        self.leading(brace, indent + 1);
        self.blank_pending = false;
        self.start_line(None, indent);
        self.out.push('}');
        self.trailing(brace + 1);
        self.end_line();
    }

    /// One element on a line of its own: comments before and inside it, docs, text, comments
    /// after it on the same line.
    fn element(&mut self, span: Span, doc: &[String], text: &str, indent: usize) {
        self.leading(span.end, indent);
        self.begin(span.start, doc, indent);
        self.out.push_str(text);
        self.trailing(span.end);
        self.end_line();
    }

    // ---- finding punctuation the syntax tree has no span for

    fn in_trivia(&self, pos: usize) -> Option<Span> {
        let i = self.trivia.partition_point(|s| s.end <= pos);
        self.trivia.get(i).copied().filter(|s| s.start <= pos)
    }

    /// The first byte at or after `from` outside whitespace and comments.
    fn significant_after(&self, mut from: usize) -> Option<(usize, u8)> {
        let bytes = self.text.as_bytes();
        while from < bytes.len() {
            if let Some(s) = self.in_trivia(from) {
                from = s.end;
            } else if bytes[from].is_ascii_whitespace() {
                from += 1;
            } else {
                return Some((from, bytes[from]));
            }
        }
        None
    }

    /// The last byte before `before` outside whitespace and comments.
    fn significant_before(&self, mut before: usize) -> Option<(usize, u8)> {
        let bytes = self.text.as_bytes();
        while before > 0 {
            let pos = before - 1;
            if let Some(s) = self.in_trivia(pos) {
                before = s.start;
            } else if bytes[pos].is_ascii_whitespace() {
                before = pos;
            } else {
                return Some((pos, bytes[pos]));
            }
        }
        None
    }

    /// The first `wanted` byte at or after `from` outside comments.
    fn find(&self, mut from: usize, wanted: u8) -> usize {
        while let Some((pos, byte)) = self.significant_after(from) {
            if byte == wanted {
                return pos;
            }
            from = pos + 1;
        }
        self.text.len()
    }

    // ---- the items

    fn controller(&mut self, c: &Controller) {
        let brace = self.find(c.name.span.end, b'{');
        let header = format!("controller {}", c.name.text);
        self.open(c.span.start, brace, &c.doc, &header, 0);
        let mut i = 0;
        while i < c.items.len() {
            // Blocks and setting lines are set apart; consecutive variables only where the
            // source sets them apart.
            let both_variables = i > 0
                && matches!(
                    (&c.items[i - 1], &c.items[i]),
                    (Item::Variable(_), Item::Variable(_))
                );
            if i > 0 && !both_variables {
                self.blank_pending = true;
            }
            // Exhaustive on purpose: a new kind of item must get a layout, not vanish.
            match &c.items[i] {
                Item::Variable(v) => {
                    self.variable(v, 1);
                    i += 1;
                }
                Item::Setting(_) => {
                    let run: Vec<&Setting> = c.items[i..]
                        .iter()
                        .map_while(|item| match item {
                            Item::Setting(s) => Some(s),
                            _ => None,
                        })
                        .collect();
                    i += run.len();
                    self.settings_line(&run, 1);
                }
                Item::Rule(_) => {
                    let mut run: Vec<&Rule> = Vec::new();
                    for item in &c.items[i..] {
                        let Item::Rule(r) = item else { break };
                        // A `{` right before a rule opens the next `rules` block.
                        let opens_block =
                            matches!(self.significant_before(r.span.start), Some((_, b'{')));
                        if !run.is_empty() && opens_block {
                            break;
                        }
                        run.push(r);
                    }
                    i += run.len();
                    self.rule_block(&run, 1);
                }
                Item::Table(t) => {
                    self.table(t, 1);
                    i += 1;
                }
            }
        }
        self.close(c.span.end.saturating_sub(1), 0);
    }

    fn variable(&mut self, v: &Variable, indent: usize) {
        let after_range = v.unit.as_ref().map_or(v.range_span.end, |u| u.span.end);
        let brace = self.find(after_range, b'{');
        let kind = match v.kind {
            VarKind::Input => "input",
            VarKind::Output => "output",
        };
        let mut header = format!(
            "{kind} {} in [{}, {}]",
            v.name.text,
            self.number(&v.lo),
            self.number(&v.hi)
        );
        if let Some(unit) = &v.unit {
            header.push(' ');
            header.push_str(&unit.text);
        }
        self.open(v.span.start, brace, &v.doc, &header, indent);

        // Terms and settings are kept apart in the tree; their spans give the written order.
        enum Entry<'a> {
            Term(&'a Term),
            Setting(&'a Setting),
        }
        let mut entries: Vec<(usize, Entry<'_>)> = v
            .terms
            .iter()
            .map(|t| (t.name.span.start, Entry::Term(t)))
            .chain(v.settings.iter().map(|s| (s.span.start, Entry::Setting(s))))
            .collect();
        entries.sort_by_key(|(start, _)| *start);
        let width = v.terms.iter().map(|t| t.name.text.len()).max().unwrap_or(0);
        for (_, entry) in entries {
            match entry {
                Entry::Term(t) => {
                    let text = format!("{:width$} = {}", t.name.text, self.shape(t));
                    let span = Span::new(t.name.span.start, t.call_span.end);
                    self.element(span, &t.doc, &text, indent + 1);
                }
                Entry::Setting(s) => {
                    let text = self.setting(s);
                    self.element(s.span, &[], &text, indent + 1);
                }
            }
        }
        self.close(v.span.end.saturating_sub(1), indent);
    }

    /// Settings on one line, two spaces apart; a comment between two of them ends the line.
    fn settings_line(&mut self, settings: &[&Setting], indent: usize) {
        for s in settings {
            let comment_first = self
                .comments
                .get(self.next)
                .is_some_and(|c| c.start < s.span.end);
            if comment_first {
                self.end_line();
                self.leading(s.span.end, indent);
            }
            if self.line_open {
                self.out.push_str("  ");
            } else {
                self.start_line(Some(s.span.start), indent);
            }
            let text = self.setting(s);
            self.out.push_str(&text);
            let placed = self.next;
            self.trailing(s.span.end);
            if self.next != placed {
                self.end_line();
            }
        }
        self.end_line();
    }

    fn rule_block(&mut self, rules: &[&Rule], indent: usize) {
        let (Some(first), Some(last)) = (rules.first(), rules.last()) else {
            return;
        };
        let brace = match self.significant_before(first.span.start) {
            Some((pos, b'{')) => pos,
            _ => first.span.start,
        };
        self.open(brace, brace, &[], "rules", indent);
        for r in rules {
            let mut text = self.rule(r);
            // A long rule continues on a second line from `then`, indented one level more.
            // `then` is a keyword, so its first occurrence is the rule's.
            if (indent + 1) * INDENT + text.chars().count() > MAX_WIDTH {
                if let Some(at) = text.find(" then ") {
                    let continued = format!("\n{:w$}", "", w = (indent + 2) * INDENT);
                    text.replace_range(at..at + 1, &continued);
                }
            }
            self.element(r.span, &r.doc, &text, indent + 1);
        }
        let close = match self.significant_after(last.span.end) {
            Some((pos, b'}')) => pos,
            _ => last.span.end,
        };
        self.close(close, indent);
    }

    fn table(&mut self, t: &Table, indent: usize) {
        let brace = self.find(t.column_input.span.end, b'{');
        let header = format!(
            "table {}({}, {})",
            t.output.text, t.row_input.text, t.column_input.text
        );
        self.open(t.span.start, brace, &t.doc, &header, indent);

        let cell_text = |cell: &Cell| -> String {
            match cell {
                Cell::Term(name) => name.text.clone(),
                Cell::Empty(_) => "-".to_string(),
            }
        };
        let label_width = t
            .rows
            .iter()
            .map(|r| r.label.text.len() + 1)
            .max()
            .unwrap_or(0);
        let columns = t
            .rows
            .iter()
            .map(|r| r.cells.len())
            .max()
            .unwrap_or(0)
            .max(t.columns.len());
        let mut widths = vec![1; columns];
        for (j, c) in t.columns.iter().enumerate() {
            widths[j] = widths[j].max(c.text.len());
        }
        for r in &t.rows {
            for (j, cell) in r.cells.iter().enumerate() {
                widths[j] = widths[j].max(cell_text(cell).len());
            }
        }
        let line = |label: &str, cells: Vec<String>| -> String {
            let mut text = format!("{label:label_width$}   ");
            for (j, cell) in cells.iter().enumerate() {
                if j > 0 {
                    text.push_str("  ");
                }
                text.push_str(&format!("{cell:w$}", w = widths[j]));
            }
            text.trim_end().to_string()
        };
        if let (Some(first), Some(last)) = (t.columns.first(), t.columns.last()) {
            let text = line("", t.columns.iter().map(|c| c.text.clone()).collect());
            self.element(first.span.join(last.span), &[], &text, indent + 1);
        }
        for r in &t.rows {
            let label = format!("{}:", r.label.text);
            let text = line(&label, r.cells.iter().map(cell_text).collect());
            self.element(r.span, &[], &text, indent + 1);
        }
        self.close(t.span.end.saturating_sub(1), indent);
    }

    // ---- text of the pieces

    /// A number as written.
    fn number(&self, n: &Number) -> &'t str {
        &self.text[n.span.range()]
    }

    /// A shape parameter or weight as written, with its tuning bounds if it has them.
    fn param(&self, n: &Number) -> String {
        let mut text = self.text[n.span.range()].to_string();
        if let Some(b) = &n.bounds {
            text.push_str(&self.bounds(b));
        }
        text
    }

    /// ` in [lo, hi]` (and ` as NAME`), each end as written.
    fn bounds(&self, b: &Bounds) -> String {
        let named = b
            .name
            .as_ref()
            .map_or(String::new(), |n| format!(" as {}", n.text));
        format!(
            " in [{}, {}]{named}",
            &self.text[b.lo_span.range()],
            &self.text[b.hi_span.range()]
        )
    }

    fn setting(&self, s: &Setting) -> String {
        format!("{} = {}", s.key.text, self.setting_value(&s.value))
    }

    fn setting_value(&self, value: &SettingValue) -> String {
        match value {
            SettingValue::Name(n) => n.text.clone(),
            SettingValue::Number(n) => self.number(n).to_string(),
            SettingValue::Hold { initial, .. } => format!("hold({})", self.setting_value(initial)),
        }
    }

    fn shape(&self, t: &Term) -> String {
        let args: Vec<String> = t
            .args
            .iter()
            .map(|a| match a {
                Arg::Point(x, y, _) => format!("({}, {})", self.param(x), self.param(y)),
                Arg::Sum(terms, _) => self.sum(terms),
                Arg::Text(text, _) => format!("\"{text}\""),
            })
            .collect();
        format!("{}({})", t.shape.text, args.join(", "))
    }

    /// `2 * a - 0.5 * b + 1`: the first literal as written, later ones after a `+` or `-`
    /// that carries the coefficient's sign.
    fn sum(&self, terms: &[SumTerm]) -> String {
        let mut text = String::new();
        for (k, term) in terms.iter().enumerate() {
            // A tunable name is written as it is (`-k` included), a literal up to its end.
            let literal = match term.reference {
                Some(_) => &self.text[term.number_span.range()],
                None => number_literal(self.text, term.span.start),
            };
            if k == 0 {
                text.push_str(literal);
            } else if term.bounds.is_some() || term.reference.is_some() {
                // As written: the bounds are written for the literal after the operator.
                text.push_str(if term.negated { " - " } else { " + " });
                text.push_str(literal);
            } else {
                let magnitude = literal.trim_start_matches(['+', '-']);
                let op = if term.coefficient.is_sign_negative() {
                    " - "
                } else {
                    " + "
                };
                text.push_str(op);
                text.push_str(magnitude);
            }
            if let Some(b) = &term.bounds {
                text.push_str(&self.bounds(b));
            }
            if let Some(v) = &term.variable {
                text.push_str(" * ");
                text.push_str(&v.text);
            }
        }
        text
    }

    fn rule(&self, r: &Rule) -> String {
        let conclusions: Vec<String> = r
            .consequents
            .iter()
            .map(|q| {
                let hedged: String = q
                    .hedges
                    .iter()
                    .map(|(h, _)| super::pieces::hedge_word(*h) + " ")
                    .collect();
                match &q.weight {
                    Some(w) => format!(
                        "{} is {hedged}{} with {}",
                        q.variable.text,
                        q.term.text,
                        self.param(w)
                    ),
                    None => format!("{} is {hedged}{}", q.variable.text, q.term.text),
                }
            })
            .collect();
        format!(
            "if {} then {}",
            expr_text(&r.antecedent),
            conclusions.join(", ")
        )
    }
}

/// Lines in a row with the same indent that end in comments get their comments in one column,
/// two spaces past the longest line's text; `marks` are where each comment's line text ends.
fn align_trailing(out: &mut String, marks: &[usize]) {
    // (line number, line start, mark) for each mark, in order.
    let mut lines = Vec::with_capacity(marks.len());
    let (mut line, mut scanned) = (0, 0);
    for &mark in marks {
        line += out[scanned..mark].matches('\n').count();
        scanned = mark;
        let start = out[..mark].rfind('\n').map_or(0, |i| i + 1);
        lines.push((line, start, mark));
    }
    let indent = |start: usize| out[start..].len() - out[start..].trim_start_matches(' ').len();
    let width = |&(_, start, mark): &(usize, usize, usize)| out[start..mark].chars().count();
    let mut inserts = Vec::new();
    let mut group_start = 0;
    for k in 1..=lines.len() {
        let continues = k < lines.len()
            && lines[k].0 == lines[k - 1].0 + 1
            && indent(lines[k].1) == indent(lines[k - 1].1);
        if continues {
            continue;
        }
        let group = &lines[group_start..k];
        let widest = group.iter().map(width).max().unwrap_or(0);
        for l in group {
            let pad = widest - width(l);
            if pad > 0 {
                inserts.push((l.2, pad));
            }
        }
        group_start = k;
    }
    // From the end, so the offsets still to come stay valid.
    for (at, pad) in inserts.into_iter().rev() {
        out.insert_str(at, &" ".repeat(pad));
    }
}

/// Whether `gap` holds an empty line: two line breaks with only blanks between.
fn has_blank_line(gap: &str) -> bool {
    let mut breaks = 0;
    for c in gap.chars() {
        match c {
            '\n' => {
                breaks += 1;
                if breaks >= 2 {
                    return true;
                }
            }
            ' ' | '\t' | '\r' => {}
            _ => breaks = 0,
        }
    }
    false
}
