//! Byte ranges into a source text, and the source files they point into.

/// A half-open byte range `start..end` into one source text.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    /// The range `start..end`.
    pub fn new(start: usize, end: usize) -> Self {
        Span { start, end }
    }

    /// The smallest span covering both.
    pub fn join(self, other: Span) -> Span {
        Span::new(self.start.min(other.start), self.end.max(other.end))
    }

    /// The byte range, for slicing.
    pub fn range(self) -> std::ops::Range<usize> {
        self.start..self.end
    }
}

impl From<pest::Span<'_>> for Span {
    fn from(span: pest::Span<'_>) -> Self {
        Span::new(span.start(), span.end())
    }
}

/// A named source text: what diagnostics point into.
#[derive(Debug, Clone)]
pub struct SourceFile {
    /// The name shown in diagnostics, usually the path.
    pub name: String,
    /// The whole text.
    pub text: String,
    /// Where each line starts, computed once for the text of that length: every diagnostic
    /// needs it, and 10^5 diagnostics each scanning a 6 MB file would take minutes.
    line_starts: std::sync::OnceLock<(usize, Vec<usize>)>,
    /// The format the text is in, when the name does not say (`--from`, standard input).
    pub format: Option<crate::formats::Format>,
}

impl PartialEq for SourceFile {
    fn eq(&self, other: &Self) -> bool {
        self.name == other.name && self.text == other.text
    }
}

impl Eq for SourceFile {}

impl SourceFile {
    /// A source file from its name and text; a leading UTF-8 byte-order mark is dropped.
    ///
    /// Every reader (`.fz`, FCL, FLL) starts from here, so none of them sees the invisible
    /// mark, and spans and columns count from the first visible character.
    pub fn new(name: impl Into<String>, text: impl Into<String>) -> Self {
        let mut text = text.into();
        if text.starts_with('\u{feff}') {
            text.drain(..'\u{feff}'.len_utf8());
        }
        SourceFile {
            name: name.into(),
            text,
            line_starts: std::sync::OnceLock::new(),
            format: None,
        }
    }

    /// The same file, read as `format` whatever its name says.
    pub fn with_format(mut self, format: crate::formats::Format) -> Self {
        self.format = Some(format);
        self
    }

    /// Where each line starts (see [`line_starts`]), cached; recomputed if `text` changed length.
    pub fn line_starts(&self) -> std::borrow::Cow<'_, [usize]> {
        let (len, starts) = self
            .line_starts
            .get_or_init(|| (self.text.len(), line_starts(&self.text)));
        if *len == self.text.len() {
            std::borrow::Cow::Borrowed(starts)
        } else {
            std::borrow::Cow::Owned(line_starts(&self.text))
        }
    }

    /// The 1-based line and column (in characters) of a byte offset.
    ///
    /// Lines end at `\n`, `\r\n` or a lone `\r`, as editors count them.
    pub fn line_col(&self, offset: usize) -> (usize, usize) {
        let offset = floor_char_boundary(&self.text, offset.min(self.text.len()));
        let starts = self.line_starts();
        let line = starts.partition_point(|s| *s <= offset);
        let line_start = starts[line - 1];
        let col = self.text[line_start..offset].chars().count() + 1;
        (line, col)
    }
}

/// The byte offset where each line starts (the first is 0); `\n`, `\r\n` and `\r` end lines.
pub fn line_starts(text: &str) -> Vec<usize> {
    let bytes = text.as_bytes();
    let mut starts = vec![0];
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'\n' => starts.push(i + 1),
            b'\r' if bytes.get(i + 1) == Some(&b'\n') => {
                starts.push(i + 2);
                i += 1;
            }
            b'\r' => starts.push(i + 1),
            _ => {}
        }
        i += 1;
    }
    starts
}

/// The end of the line starting at `start`, before its line break.
pub fn line_end(text: &str, start: usize) -> usize {
    text[start..]
        .find(['\n', '\r'])
        .map_or(text.len(), |i| start + i)
}

/// The largest char boundary at or before `offset` (which must be at most `text.len()`).
pub fn floor_char_boundary(text: &str, mut offset: usize) -> usize {
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}
