//! Long rule blocks parsed in pieces, on every core.
//!
//! pest builds the whole token queue of a file before the syntax tree is read from it: for a
//! block of 10^5 rules that is hundreds of megabytes, written once and read once. Here a
//! lexical scan finds where rules start (a line that begins with `if`, or the `///` lines
//! before it, outside comments), each long run of rules is cut out of the file into pieces
//! parsed on their own (`rule_run`), and the rest of the file, with each run replaced by a line
//! break, is parsed as before (a block comment of the run's length kept the offsets, but pest
//! reads a comment a character at a time: 25 ns a byte). Every offset of the rest's tree is
//! moved back past the cuts ([`Relocate`]), and the trees join by position. The split is only
//! ever between two rules of one block, where the whole-file parse is between tokens too; any
//! piece or rest that does not parse sends the caller back to the whole-file parse, whose
//! errors are the ones to report.

use pest::Parser as _;

use super::relocate::Relocate;
use super::{check_nesting, file_from, rule, FzParser, Rule};
use crate::ast::{self, File, Item};

/// Files shorter than this are parsed whole: the scan and the threads would cost more.
pub(super) const MIN_FILE_BYTES: usize = 256 * 1024;

/// About how many bytes of rules one piece holds.
pub(super) const PIECE_BYTES: usize = 32 * 1024;

/// The file parsed in pieces of about `piece_bytes` of rules, or `None` where the whole-file
/// parse must decide.
pub(super) fn parse(text: &str, piece_bytes: usize) -> Option<File> {
    let pieces = cut(&rule_starts(text), piece_bytes);
    if pieces.is_empty() {
        return None;
    }
    // The rest of the file: each run of pieces replaced by a line break, and for each such
    // break, where it is in the rest and how many bytes were cut up to it.
    let mut rest = String::with_capacity(text.len());
    let mut cuts: Vec<(usize, usize)> = Vec::new();
    let (mut copied, mut removed) = (0, 0);
    for (start, end) in runs(&pieces) {
        rest.push_str(&text[copied..start]);
        removed += end - start - 1;
        cuts.push((rest.len(), removed));
        rest.push('\n');
        copied = end;
    }
    rest.push_str(&text[copied..]);
    let (skeleton, rules) = std::thread::scope(|scope| {
        let workers = split_among(&pieces, threads())
            .into_iter()
            .map(|share| scope.spawn(move || parse_pieces(text, share)))
            .collect::<Vec<_>>();
        let skeleton = parse_rest(&rest);
        let rules = workers
            .into_iter()
            .map(|w| w.join().ok().flatten())
            .collect::<Option<Vec<_>>>();
        (skeleton, rules)
    });
    let mut file = skeleton?;
    file.relocate(&|p| {
        // Past a cut's line break, an offset moves by all the bytes cut up to there.
        let after = cuts.partition_point(|&(at, _)| at < p);
        p + after.checked_sub(1).map_or(0, |k| cuts[k].1)
    });
    let mut rules = rules?.into_iter().flatten().peekable();
    for controller in &mut file.controllers {
        merge(controller, &mut rules);
    }
    // A piece outside every controller cannot be: the rest would not have parsed.
    rules.next().is_none().then_some(file)
}

/// The file with its pieces cut out, parsed as a whole file.
fn parse_rest(rest: &str) -> Option<File> {
    let root = FzParser::parse(Rule::file, rest).ok()?.next()?;
    check_nesting(rest, &root).ok()?;
    file_from(rest, root).ok()
}

/// The rules of each piece, in order, with spans into the whole file.
fn parse_pieces(text: &str, pieces: &[(usize, usize)]) -> Option<Vec<ast::Rule>> {
    let mut rules = Vec::new();
    for &(start, end) in pieces {
        let piece = &text[start..end];
        let root = FzParser::parse(Rule::rule_run, piece).ok()?.next()?;
        check_nesting(piece, &root).ok()?;
        for pair in root.into_inner().filter(|p| p.as_rule() == Rule::if_rule) {
            let mut parsed = rule(pair);
            parsed.relocate(&|p| p + start);
            rules.push(parsed);
        }
    }
    Some(rules)
}

/// The pieces that follow one another without a gap, each as one range.
fn runs(pieces: &[(usize, usize)]) -> Vec<(usize, usize)> {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for &(start, end) in pieces {
        match runs.last_mut() {
            Some(run) if run.1 == start => run.1 = end,
            _ => runs.push((start, end)),
        }
    }
    runs
}

/// Threads to parse on: the cores there are, at most 8.
fn threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get().min(8))
}

/// `pieces` in at most `n` consecutive shares of about equal bytes.
fn split_among(pieces: &[(usize, usize)], n: usize) -> Vec<&[(usize, usize)]> {
    let total: usize = pieces.iter().map(|(s, e)| e - s).sum();
    let per_share = total.div_ceil(n.max(1)).max(1);
    let mut shares = Vec::new();
    let mut first = 0;
    let mut bytes = 0;
    for (i, (s, e)) in pieces.iter().enumerate() {
        bytes += e - s;
        if bytes >= per_share {
            shares.push(&pieces[first..=i]);
            first = i + 1;
            bytes = 0;
        }
    }
    if first < pieces.len() {
        shares.push(&pieces[first..]);
    }
    shares
}

/// Inserts the parsed rules that lie inside the controller among its items, by position.
fn merge(
    controller: &mut ast::Controller,
    rules: &mut std::iter::Peekable<impl Iterator<Item = ast::Rule>>,
) {
    let end = controller.span.end;
    let mut inside = Vec::new();
    while let Some(parsed) = rules.next_if(|r| r.span.start < end) {
        inside.push(parsed);
    }
    if inside.is_empty() {
        return;
    }
    let items = std::mem::take(&mut controller.items);
    let mut merged = Vec::with_capacity(items.len() + inside.len());
    let mut inside = inside.into_iter().peekable();
    for item in items {
        let at = item_start(&item);
        while let Some(parsed) = inside.next_if(|r| r.span.start < at) {
            merged.push(Item::Rule(parsed));
        }
        merged.push(item);
    }
    merged.extend(inside.map(Item::Rule));
    controller.items = merged;
}

/// Where an item starts in the file.
fn item_start(item: &Item) -> usize {
    match item {
        Item::Variable(v) => v.span.start,
        Item::Setting(s) => s.span.start,
        Item::Rule(r) => r.span.start,
        Item::Table(t) => t.span.start,
    }
}

/// Where each rule of the file starts (its `///` lines included), and a count of the braces
/// before it: two starts with the same count are in one `rules` block, with only rules
/// between them. A start is a line that begins with `if`; the scan knows comments and quoted
/// formulas as the grammar does, and keeps `///` lines with the rule after them (comments may
/// come between, and a cut there would give the docs to the rule after the piece).
fn rule_starts(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut starts = Vec::new();
    let mut braces = 0usize;
    let mut doc_start: Option<usize> = None;
    let mut at_line_start = true;
    let mut i = 0;
    while i < b.len() {
        if at_line_start {
            at_line_start = false;
            let line = i;
            while i < b.len() && matches!(b[i], b' ' | b'\t') {
                i += 1;
            }
            let rest = &b[i..];
            if rest.starts_with(b"if") && !rest.get(2).is_some_and(|&c| ident_byte(c)) {
                starts.push((doc_start.take().unwrap_or(line), braces));
            }
            continue;
        }
        match b[i] {
            b'\n' | b'\r' => {
                at_line_start = true;
                i += 1;
            }
            b' ' | b'\t' => i += 1,
            b'/' if b.get(i + 1) == Some(&b'/') => {
                if b.get(i + 2) == Some(&b'/') && b.get(i + 3) != Some(&b'/') {
                    doc_start.get_or_insert(i);
                }
                while i < b.len() && !matches!(b[i], b'\n' | b'\r') {
                    i += 1;
                }
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                // A block comment: nothing inside it starts a rule, and it does not nest.
                i = text[i + 2..]
                    .find("*/")
                    .map_or(b.len(), |end| i + 2 + end + 2);
            }
            other => {
                // A token: docs before it are its own, not the next rule's.
                doc_start = None;
                i += 1;
                if other == b'"' {
                    // A formula ends at its quote or, unclosed, at the line's end.
                    while i < b.len() && !matches!(b[i], b'"' | b'\n' | b'\r') {
                        i += 1;
                    }
                    i += usize::from(b.get(i) == Some(&b'"'));
                } else if matches!(other, b'{' | b'}') {
                    braces += 1;
                }
            }
        }
    }
    starts
}

/// Whether the byte may continue a name.
fn ident_byte(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// Pieces of about `piece_bytes` each, cut at rule starts: in every run of starts in one
/// block, from the first start to the last (the last rule stays with the rest of the file,
/// which needs one to close its block as written).
fn cut(starts: &[(usize, usize)], piece_bytes: usize) -> Vec<(usize, usize)> {
    let mut pieces = Vec::new();
    for run in starts.chunk_by(|a, b| a.1 == b.1) {
        let Some(&(last, _)) = run.last() else {
            continue;
        };
        let mut from = run[0].0;
        for &(at, _) in &run[1..] {
            if at - from >= piece_bytes || at == last {
                pieces.push((from, at));
                from = at;
            }
        }
    }
    pieces
}

#[cfg(test)]
mod tests;
