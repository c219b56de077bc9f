//! What a diagnostic shows of its file: only the lines its labels touch, each cut to a window
//! around the labels, so that a diagnostic is a few short lines whatever the input (a line of
//! megabytes, a file whose lines end in a lone `\r`).
//!
//! The excerpt is what codespan-reporting renders; line numbers and columns are the file's own.

use std::collections::BTreeMap;
use std::ops::Range;

use codespan_reporting::files::{Error, Files};

use crate::span::{floor_char_boundary, line_end, SourceFile, Span};

/// Bytes of context kept on each side of the labels on a long line.
const CONTEXT: usize = 40;
/// The longest line shown whole, in bytes; longer ones are cut to a window of this size.
const MAX_LINE: usize = 160;
/// Marks where a line was cut.
const ELLIPSIS: &str = "…";

/// One line of the file as the excerpt holds it.
#[derive(Debug)]
struct Line {
    /// 0-based line index in the file.
    index: usize,
    /// Where the line starts in the file.
    line_start: usize,
    /// The window of the line kept, as byte offsets in the file.
    window: Range<usize>,
    /// Where the line starts in the excerpt, and how many bytes of ellipsis precede the window.
    start: usize,
    prefix: usize,
}

/// The lines of a file that some spans touch, cut to windows around them.
#[derive(Debug)]
pub(crate) struct Excerpt<'a> {
    name: &'a str,
    file: &'a str,
    text: String,
    lines: Vec<Line>,
    starts: std::borrow::Cow<'a, [usize]>,
}

impl<'a> Excerpt<'a> {
    /// The excerpt of `file` that shows every span in `spans`.
    pub(crate) fn new(file: &'a SourceFile, spans: &[Span]) -> Self {
        let text = file.text.as_str();
        let starts = file.line_starts();
        let line_of = |offset: usize| starts.partition_point(|s| *s <= offset) - 1;
        // For each line to show: the least and greatest label offset on it, if any.
        let mut touched: BTreeMap<usize, Option<(usize, usize)>> = BTreeMap::new();
        let mut mark = |line: usize, offset: Option<usize>| {
            let entry = touched.entry(line).or_insert(None);
            if let Some(o) = offset {
                *entry = Some(entry.map_or((o, o), |(lo, hi)| (lo.min(o), hi.max(o))));
            }
        };
        for span in spans {
            let start = floor_char_boundary(text, span.start.min(text.len()));
            let end = floor_char_boundary(text, span.end.clamp(start, text.len()));
            let (first, last) = (line_of(start), line_of(end));
            mark(first, Some(start));
            mark(last, Some(end));
            // The lines codespan-reporting shows inside a multi-line label (its default
            // context: three after the start, one before the end).
            for line in (first + 1..=last.min(first + 3)).chain(last.checked_sub(1)) {
                if line > first && line < last {
                    mark(line, None);
                }
            }
        }
        // codespan-reporting shows a single line between two shown ones instead of a gap mark.
        let keys: Vec<usize> = touched.keys().copied().collect();
        for pair in keys.windows(2) {
            if pair[1] == pair[0] + 2 {
                touched.entry(pair[0] + 1).or_insert(None);
            }
        }
        let mut excerpt = Excerpt {
            name: &file.name,
            file: text,
            text: String::new(),
            lines: Vec::new(),
            starts: std::borrow::Cow::Borrowed(&[]),
        };
        for (index, offsets) in touched {
            let line_start = starts[index];
            let end = line_end(text, line_start);
            let window = if end - line_start <= MAX_LINE {
                line_start..end
            } else {
                let (lo, hi) = offsets.unwrap_or((line_start, line_start));
                let from = lo.saturating_sub(CONTEXT).max(line_start);
                let to = (hi + CONTEXT).min(end).min(from + MAX_LINE);
                floor_char_boundary(text, from)..floor_char_boundary(text, to)
            };
            let start = excerpt.text.len();
            let prefix = if window.start > line_start {
                excerpt.text.push_str(ELLIPSIS);
                ELLIPSIS.len()
            } else {
                0
            };
            excerpt.text.push_str(&text[window.clone()]);
            if window.end < end {
                excerpt.text.push_str(ELLIPSIS);
            }
            excerpt.text.push('\n');
            excerpt.lines.push(Line {
                index,
                line_start,
                window,
                start,
                prefix,
            });
        }
        excerpt.starts = starts;
        excerpt
    }

    /// A span of the file as a byte range of the excerpt (clamped to the window kept).
    pub(crate) fn map(&self, span: Span) -> Range<usize> {
        let start = self.offset(span.start);
        start..self.offset(span.end).max(start)
    }

    fn offset(&self, offset: usize) -> usize {
        let offset = floor_char_boundary(self.file, offset.min(self.file.len()));
        let index = self.starts.partition_point(|s| *s <= offset) - 1;
        match self.lines.binary_search_by_key(&index, |l| l.index) {
            Ok(i) => {
                let l = &self.lines[i];
                let inside = offset.clamp(l.window.start, l.window.end);
                l.start + l.prefix + (inside - l.window.start)
            }
            Err(_) => 0,
        }
    }

    fn line(&self, line_index: usize) -> Option<&Line> {
        self.lines
            .binary_search_by_key(&line_index, |l| l.index)
            .ok()
            .map(|i| &self.lines[i])
    }
}

impl<'a> Files<'a> for Excerpt<'a> {
    type FileId = ();
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, (): ()) -> Result<&'a str, Error> {
        Ok(self.name)
    }

    fn source(&'a self, (): ()) -> Result<&'a str, Error> {
        Ok(&self.text)
    }

    fn line_index(&'a self, (): (), byte_index: usize) -> Result<usize, Error> {
        let i = self.lines.partition_point(|l| l.start <= byte_index);
        Ok(self.lines[i.saturating_sub(1).min(self.lines.len().saturating_sub(1))].index)
    }

    fn line_range(&'a self, (): (), line_index: usize) -> Result<Range<usize>, Error> {
        match self.lines.binary_search_by_key(&line_index, |l| l.index) {
            Ok(i) => {
                let end = self.lines.get(i + 1).map_or(self.text.len(), |l| l.start);
                Ok(self.lines[i].start..end)
            }
            // A line inside a multi-line label that is not shown: empty.
            Err(_) => Ok(self.text.len()..self.text.len()),
        }
    }

    fn column_number(
        &'a self,
        (): (),
        line_index: usize,
        byte_index: usize,
    ) -> Result<usize, Error> {
        let Some(l) = self.line(line_index) else {
            return Ok(1);
        };
        let inside = byte_index.saturating_sub(l.start + l.prefix);
        let offset = (l.window.start + inside).min(l.window.end);
        let offset = floor_char_boundary(self.file, offset);
        Ok(self.file[l.line_start..offset].chars().count() + 1)
    }
}
