//! The parse in pieces against the parse in one: the same tree or a fallback, never another.

use super::*;
use crate::span::SourceFile;

/// Every `.fz` file of the repository: the examples, test controllers, bad files and corpora.
fn repository_files() -> Vec<(String, String)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut dirs = vec![
        root.join("../rules"),
        root.join("../tests/fz"),
        root.join("tests"),
    ];
    let mut files = Vec::new();
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).expect("a test directory").flatten() {
            let path = entry.path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "fz") {
                let text = std::fs::read_to_string(&path).unwrap_or_default();
                files.push((path.display().to_string(), text));
            }
        }
    }
    files.sort();
    files
}

/// Parses `text` both ways; returns whether the pieces path gave a tree (always the same one).
fn agree(label: &str, text: &str, piece_bytes: usize) -> bool {
    let whole = super::super::parse_whole(&SourceFile::new("t.fz", text.to_string()));
    match parse(text, piece_bytes) {
        Some(pieces) => {
            let whole = whole.unwrap_or_else(|e| {
                panic!(
                    "{label}: pieces parsed what the whole parse rejects: {}",
                    e.message
                )
            });
            // Compared as text: tunable names stand for NaN, which equals nothing.
            let (pieces, whole) = (format!("{pieces:?}"), format!("{whole:?}"));
            if pieces != whole {
                let at = pieces
                    .bytes()
                    .zip(whole.bytes())
                    .take_while(|(a, b)| a == b)
                    .count();
                let context =
                    |t: &str| t[at.saturating_sub(150)..(at + 150).min(t.len())].to_string();
                panic!(
                    "{label}: the trees differ:\n{}\n{}",
                    context(&pieces),
                    context(&whole)
                );
            }
            true
        }
        None => false,
    }
}

#[test]
fn every_repository_file_parses_the_same_in_pieces() {
    let files = repository_files();
    assert!(files.len() > 100, "found only {} files", files.len());
    let mut in_pieces = 0;
    for (path, text) in &files {
        for piece_bytes in [1, 100] {
            in_pieces += usize::from(agree(path, text, piece_bytes));
        }
    }
    // Not vacuous: most files have a block of two rules or more.
    assert!(
        in_pieces > 60,
        "only {in_pieces} parses went through pieces"
    );
}

#[test]
fn edits_near_rules_never_make_the_two_parses_differ() {
    // Each edit at each place of a file with docs, comments and formulas among its rules:
    // a cut in the wrong place would show as a different tree or an accepted bad file.
    let mut compared = 0;
    let text = "controller c {\n  input x in [0, 1] { a = triangle(0, 0.5, 1) b = function(\"x /* 2\") }\n  output y in [0, 1] { p = triangle(0, 0.5, 1) }\n  rules {\n    /// first\n    if x is a then y is p\n    // if x is b } then\n    if x is b\n      then y is p with 0.5\n    /* if x is a\nif x is b then y is p */\n\tif x is not a then y is p\r    if (x is a or x is b) and not (x is a) then y is p\r\n    /// doc\n    /// more\n    if x is very a then y is p\n    if x is a then y is p\n  }\n}\n";
    let two = "/// one\ncontroller a { input x in [0, 1] { a = ramp(0, 1) }\n output y in [0, 1] { p = ramp(0, 1) }\n rules {\nif x is a then y is p\nif x is a then y is p\n }\n and = prod\n rules {\n  if x is a then y is p\n  if x is a then y is p\n  if x is a then y is p\n }\n table y(x, x) { a\n a: p }\n}\ncontroller b { input x in [0, 1] { a = ramp(0, 1) } output y in [0, 1] { p = ramp(0, 1) }\n rules {\n if x is a then y is p /// d\n if x is a then y is p\n if x is a then y is p }\n}\n";
    for base in [text, two] {
        assert!(agree("base", base, 1), "the base file parses in pieces");
        compared += edit_everywhere(base);
    }
    assert!(compared > 9000, "{compared}");
}

/// Compares the two parses after each of a set of edits at each place; returns how many.
fn edit_everywhere(text: &str) -> usize {
    let edits = [
        "", "}", "{", "/*", "*/", "\"", "///", "if ", "\n", "\r", "//", " ", "then",
    ];
    let mut compared = 0;
    for at in (0..text.len()).filter(|&i| text.is_char_boundary(i)) {
        for edit in edits {
            // Delete the next character and insert the edit in its place.
            let next = text[at..].chars().next().map_or(0, char::len_utf8);
            let edited = format!("{}{edit}{}", &text[..at], &text[at + next..]);
            agree(&format!("{edit:?} at {at}"), &edited, 1);
            compared += 1;
        }
    }
    compared
}

#[test]
fn a_long_file_is_parsed_in_pieces_and_the_same() {
    let mut text = String::from(
        "controller c {\n  input e in [-1, 1] { s = triangle(-1, 0, 1) l = triangle(0, 1, 2) }\n  output u in [0, 1] { h = triangle(0, 1, 1) }\n  rules {\n",
    );
    while text.len() < MIN_FILE_BYTES + PIECE_BYTES * 3 {
        text.push_str("    /// a rule\n    if e is s and e is l then u is h\n    if e is l or e is s then u is h with 0.5\n");
    }
    text.push_str("  }\n  and = prod\n  rules { if e is s then u is h }\n}\n");
    let starts = rule_starts(&text);
    let pieces = cut(&starts, PIECE_BYTES);
    assert!(pieces.len() >= 4, "{} pieces", pieces.len());
    assert!(agree("long", &text, PIECE_BYTES));
    let file = SourceFile::new("long.fz", text.clone());
    let (in_pieces, whole) = (super::super::parse(&file), super::super::parse_whole(&file));
    assert_eq!(format!("{in_pieces:?}"), format!("{whole:?}"));
    // An error deep in a piece is the whole parse's error, at its place.
    let bad = text.replacen("then u is h with 0.5", "then u is with 0.5", 2000);
    let bad = SourceFile::new("bad.fz", bad);
    let (in_pieces, whole) = (super::super::parse(&bad), super::super::parse_whole(&bad));
    let (in_pieces, whole) = (in_pieces.unwrap_err(), whole.unwrap_err());
    assert_eq!(in_pieces.message, whole.message);
    assert_eq!(in_pieces.span, whole.span);
}
