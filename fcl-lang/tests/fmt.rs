//! `fcl_lang::format`: idempotent, keeps the syntax tree, the IR and every comment; over the
//! shipped rules and test fixtures (as they are and with comments sprinkled between tokens) and
//! generated files with comments between every token.

use std::path::{Path, PathBuf};

use fcl_lang::format::{format, trivia};
use fcl_lang::{compile, parse, SourceFile};
use proptest::prelude::*;

/// `Debug` text with every span blanked out, so trees from different layouts compare equal.
fn without_spans(debug: String) -> String {
    let mut out = String::with_capacity(debug.len());
    let mut rest = debug.as_str();
    while let Some(at) = rest.find("Span { start: ") {
        out.push_str(&rest[..at]);
        let after = &rest[at..];
        let end = after.find('}').expect("a span closes") + 1;
        out.push_str("Span");
        rest = &after[end..];
    }
    out.push_str(rest);
    out
}

/// The comment texts of a source, in order (doc lines are kept by the tree instead).
fn comments(text: &str) -> Vec<String> {
    let tree = parse::parse(&SourceFile::new("x.fz", text)).expect("parses");
    let units: Vec<fcl_lang::Span> = tree
        .controllers
        .iter()
        .flat_map(|c| &c.items)
        .filter_map(|i| match i {
            fcl_lang::ast::Item::Variable(v) => v.unit.as_ref().map(|u| u.span),
            _ => None,
        })
        .collect();
    trivia::scan(text, &units)
        .into_iter()
        .filter(|t| t.kind != trivia::TriviaKind::Doc)
        .map(|t| text[t.span.range()].trim_end().to_string())
        .collect()
}

/// Every property of one formatting, or a message saying which failed.
fn check_formatting(name: &str, text: &str) -> Result<String, String> {
    let source = SourceFile::new(name, text);
    let tree = parse::parse(&source).map_err(|d| format!("{name}: input does not parse: {d:?}"))?;
    let once = format(&source).map_err(|d| format!("{name}: {d:?}"))?;
    let formatted = SourceFile::new(name, once.as_str());
    let again = parse::parse(&formatted)
        .map_err(|d| format!("{name}: the formatted text does not parse: {d:?}\n{once}"))?;
    if without_spans(format!("{tree:?}")) != without_spans(format!("{again:?}")) {
        return Err(format!("{name}: the syntax tree changed\n{once}"));
    }
    let twice = format(&formatted).map_err(|d| format!("{name}: {d:?}"))?;
    if twice != once {
        return Err(format!(
            "{name}: formatting twice differs from once\n--- once\n{once}\n--- twice\n{twice}"
        ));
    }
    let mut before = comments(text);
    let mut after = comments(&once);
    before.sort();
    after.sort();
    if before != after {
        return Err(format!(
            "{name}: comments changed\nbefore {before:?}\nafter  {after:?}\n{once}"
        ));
    }
    if let Ok(ir) = compile(&source) {
        let ir_after =
            compile(&formatted).map_err(|_| format!("{name}: formatted fails to compile"))?;
        if without_spans(format!("{ir:?}")) != without_spans(format!("{ir_after:?}")) {
            return Err(format!("{name}: the IR changed\n{once}"));
        }
    }
    Ok(once)
}

fn fz_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "fz"))
        .collect();
    files.sort();
    files
}

#[test]
fn shipped_and_fixture_files_keep_their_meaning_and_comments() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut checked = 0;
    for dir in ["../rules", "../tests/fz", "tests/fmt", "tests/bad"] {
        for path in fz_files(&root.join(dir)) {
            let text = std::fs::read_to_string(&path).unwrap();
            let name = path.display().to_string();
            // Files with syntax errors have nothing to format.
            if parse::parse(&SourceFile::new(name.as_str(), text.as_str())).is_err() {
                continue;
            }
            check_formatting(&name, &text).unwrap_or_else(|e| panic!("{e}"));
            checked += 1;
        }
    }
    assert!(checked >= 20, "only {checked} files checked");
}

/// Codes and severities of every lint of a file, sorted.
fn lint_codes(name: &str, text: &str) -> Vec<String> {
    let report = fcl_lang::lint::check_source(
        &SourceFile::new(name, text),
        &fcl_lang::lint::Options::default(),
    );
    let mut codes: Vec<String> = report
        .lints
        .iter()
        .map(|l| format!("{:?} {:?}", l.code, l.severity))
        .collect();
    codes.sort();
    codes
}

#[test]
fn formatting_keeps_the_lints_and_their_allow_comments() {
    // `// fuzzc: allow(...)` lines apply to the item after them: they must stay before it.
    for (name, text) in corpus() {
        let formatted = format(&SourceFile::new(name.as_str(), text.as_str())).unwrap();
        assert_eq!(
            lint_codes(name, text),
            lint_codes(name, &formatted),
            "{name}\n{formatted}"
        );
    }
}

#[test]
fn shipped_rules_are_formatted() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../rules");
    for path in fz_files(&root) {
        let text = std::fs::read_to_string(&path).unwrap();
        let formatted = format(&SourceFile::new("r.fz", text.as_str())).unwrap();
        assert_eq!(formatted, text, "{} is not formatted", path.display());
    }
}

#[test]
fn messy_file_snapshot() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fmt/messy.fz");
    let text = std::fs::read_to_string(path).unwrap();
    let formatted = check_formatting("messy.fz", &text).unwrap_or_else(|e| panic!("{e}"));
    insta::assert_snapshot!(formatted);
}

#[test]
fn syntax_errors_are_reported_not_formatted() {
    let err = format(&SourceFile::new(
        "x.fz",
        "controller c { input x in [0, 1] {",
    ))
    .unwrap_err();
    assert_eq!(err.code, fcl_lang::Code::Syntax);
}

#[test]
fn nested_groups_keep_their_parentheses() {
    let text = "controller c { input a in [0, 1] { t = ramp(0, 1) } output y in [0, 1] { o = ramp(0, 1) }
        rules { if a is t and (a is t and a is t) or (a is t or a is t) or not ((a is t)) then y is o } }";
    let out = check_formatting("nest.fz", text).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        out.contains(
            "if a is t and (a is t and a is t) or (a is t or a is t) or not (a is t) then y is o"
        ),
        "{out}"
    );
}

// ---- generated files: a random controller, every token separated by random blanks and comments

/// Reads choices from proptest's bytes (0 once they run out), like a fuzzer's input.
struct Choices<'b> {
    bytes: &'b [u8],
    at: usize,
    comments: usize,
}

impl Choices<'_> {
    fn below(&mut self, n: usize) -> usize {
        let b = self.bytes.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b as usize % n.max(1)
    }

    fn chance(&mut self, percent: usize) -> bool {
        self.below(100) < percent
    }

    /// What goes between two tokens: blanks, line breaks or comments.
    fn separator(&mut self) -> String {
        self.comments += 1;
        let k = self.comments;
        match self.below(15) {
            0..=4 => " ".into(),
            5 => "\n".into(),
            6 => "\n\n\t".into(),
            7 => format!(" // c{k}\n"),
            8 => format!(" /* b{k} */ "),
            9 => format!("\n/* m{k}\n     more */\n"),
            10 => format!("\n//// q{k}\n"),
            11 => format!(" // caf\u{e9} \u{b0} {k}\r\n"),
            12 => format!("\r\n/* r{k}\r\n */\r\n\r\n"),
            13 => format!("/*{k}*/"),
            _ => "   ".into(),
        }
    }

    /// A number as one of several spellings of the same value.
    fn number(&mut self, v: f64) -> String {
        match self.below(4) {
            1 if v.fract() == 0.0 => format!("{v}.0"),
            2 if v.is_sign_positive() => format!("+{v}"),
            3 => format!("{v}e0"),
            _ => format!("{v}"),
        }
    }
}

/// The tokens of a random controller (mostly valid, sometimes not: the tree must survive either way).
fn controller_tokens(ch: &mut Choices<'_>) -> Vec<String> {
    let mut t: Vec<String> = Vec::new();
    let push = |t: &mut Vec<String>, words: &[&str]| t.extend(words.iter().map(|w| w.to_string()));
    let doc = |ch: &mut Choices<'_>, t: &mut Vec<String>, what: &str| {
        if ch.chance(30) {
            t.push(format!("/// {what} doc\n"));
        }
    };
    doc(ch, &mut t, "controller");
    push(&mut t, &["controller", "gen", "{"]);
    let inputs = 1 + ch.below(3);
    let outputs = 1 + ch.below(2);
    let mut terms: Vec<(String, Vec<String>)> = Vec::new();
    for v in 0..inputs + outputs {
        let is_input = v < inputs;
        let name = if is_input {
            format!("in{v}")
        } else {
            format!("out{v}")
        };
        let lo = -(ch.below(10) as f64) + 0.0;
        let hi = lo + 1.0 + ch.below(20) as f64;
        doc(ch, &mut t, "variable");
        t.push(if is_input { "input" } else { "output" }.into());
        t.push(name.clone());
        push(&mut t, &["in", "["]);
        t.push(ch.number(lo));
        t.push(",".into());
        t.push(ch.number(hi));
        t.push("]".into());
        let units = ["", "m", "m/s", "N", "%", "m/s^2"];
        let unit = units[ch.below(units.len())];
        if !unit.is_empty() {
            t.push(unit.into());
        }
        t.push("{".into());
        let n = 2 + ch.below(3);
        let mut names = Vec::new();
        for k in 0..n {
            let term = format!("t{k}");
            doc(ch, &mut t, "term");
            t.push(term.clone());
            t.push("=".into());
            let step = (hi - lo) / n as f64;
            let a = lo + step * k as f64;
            let (b, c) = (a + step, a + 2.0 * step);
            match ch.below(5) {
                0 => {
                    push(&mut t, &["triangle", "("]);
                    for (i, x) in [a, b, c].into_iter().enumerate() {
                        if i > 0 {
                            t.push(",".into());
                        }
                        t.push(ch.number(x));
                    }
                    t.push(")".into());
                }
                1 => {
                    push(&mut t, &["ramp", "("]);
                    t.push(ch.number(a));
                    t.push(",".into());
                    t.push(ch.number(b));
                    t.push(")".into());
                }
                2 => {
                    push(&mut t, &["gauss", "("]);
                    t.push(ch.number(b));
                    t.push(",".into());
                    t.push(ch.number(1.0));
                    t.push(")".into());
                }
                3 => {
                    push(&mut t, &["points", "(", "("]);
                    t.push(ch.number(a));
                    t.push(",".into());
                    t.push("0".into());
                    push(&mut t, &[")", ",", "("]);
                    t.push(ch.number(b));
                    t.push(",".into());
                    t.push("1".into());
                    push(&mut t, &[")", ")"]);
                }
                _ => {
                    push(&mut t, &["trapezoid", "("]);
                    for (i, x) in [a, a + step / 2.0, b, c].into_iter().enumerate() {
                        if i > 0 {
                            t.push(",".into());
                        }
                        t.push(ch.number(x));
                    }
                    t.push(")".into());
                }
            }
            names.push(term);
        }
        if !is_input && ch.chance(50) {
            push(&mut t, &["default", "="]);
            t.push(ch.number(lo));
        }
        if !is_input && ch.chance(30) {
            push(
                &mut t,
                &[
                    "defuzzify",
                    "=",
                    ["centroid", "bisector", "mom"][ch.below(3)],
                ],
            );
        }
        t.push("}".into());
        terms.push((name, names));
    }
    for (key, values) in [
        ("and", ["min", "prod", "lukasiewicz"]),
        ("or", ["max", "probsum", "bounded_sum"]),
        ("implication", ["min", "prod", "min"]),
    ] {
        if ch.chance(40) {
            push(&mut t, &[key, "=", values[ch.below(3)]]);
        }
    }
    let rules = 1 + ch.below(4);
    push(&mut t, &["rules", "{"]);
    for _ in 0..rules {
        doc(ch, &mut t, "rule");
        t.push("if".into());
        condition(ch, &mut t, &terms[..inputs], 0);
        t.push("then".into());
        let (out, out_terms) = &terms[inputs + ch.below(outputs)];
        t.push(out.clone());
        t.push("is".into());
        t.push(out_terms[ch.below(out_terms.len())].clone());
        if ch.chance(30) {
            t.push("with".into());
            t.push(ch.number(0.5));
        }
        if ch.chance(20) {
            // A second rules block.
            push(&mut t, &["}", "rules", "{"]);
        }
    }
    t.push("}".into());
    if inputs >= 2 && ch.chance(60) {
        let (rows, row_terms) = &terms[0];
        let (cols, col_terms) = &terms[1];
        let (out, out_terms) = &terms[inputs];
        doc(ch, &mut t, "table");
        push(&mut t, &["table", out, "(", rows, ",", cols, ")", "{"]);
        t.extend(col_terms.iter().cloned());
        for r in row_terms {
            t.push(r.clone());
            t.push(":".into());
            for _ in col_terms {
                t.push(if ch.chance(20) {
                    "-".into()
                } else {
                    out_terms[ch.below(out_terms.len())].clone()
                });
            }
        }
        t.push("}".into());
    }
    t.push("}".into());
    t
}

/// A random condition over the inputs: propositions with hedges, `and`, `or`, groups, `not (...)`.
fn condition(
    ch: &mut Choices<'_>,
    t: &mut Vec<String>,
    inputs: &[(String, Vec<String>)],
    depth: usize,
) {
    let shape = if depth >= 3 { 0 } else { ch.below(5) };
    match shape {
        0 | 1 => {
            let (input, terms) = &inputs[ch.below(inputs.len())];
            t.push(input.clone());
            t.push("is".into());
            for _ in 0..ch.below(3) {
                t.push(["not", "very", "somewhat", "extremely"][ch.below(4)].into());
            }
            t.push(terms[ch.below(terms.len())].clone());
        }
        2 => {
            t.push("not".into());
            t.push("(".into());
            condition(ch, t, inputs, depth + 1);
            t.push(")".into());
        }
        _ => {
            let op = if shape == 3 { "and" } else { "or" };
            for k in 0..2 + ch.below(2) {
                if k > 0 {
                    t.push(op.into());
                }
                let group = ch.chance(40);
                if group {
                    t.push("(".into());
                }
                condition(ch, t, inputs, depth + 1);
                if group {
                    t.push(")".into());
                }
            }
        }
    }
}

fn generated_file(bytes: &[u8]) -> String {
    let mut ch = Choices {
        bytes,
        at: 0,
        comments: 0,
    };
    let tokens = controller_tokens(&mut ch);
    let mut text = ch.separator();
    for token in tokens {
        text.push_str(&token);
        text.push_str(&ch.separator());
    }
    text
}

/// The shipped and fixture files that compile, read once.
fn corpus() -> &'static [(String, String)] {
    static CORPUS: std::sync::OnceLock<Vec<(String, String)>> = std::sync::OnceLock::new();
    CORPUS.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        ["../rules", "../tests/fz", "tests/fmt"]
            .iter()
            .flat_map(|dir| fz_files(&root.join(dir)))
            .map(|p| {
                (
                    p.display().to_string(),
                    std::fs::read_to_string(&p).unwrap(),
                )
            })
            .filter(|(name, text)| compile(&SourceFile::new(name.as_str(), text.as_str())).is_ok())
            .collect()
    })
}

/// `text` with a blank or comment put into some of the gaps between its tokens: a whitespace
/// byte outside comments, doc lines and quoted formulas is always between two tokens.
fn sprinkle(text: &str, inserts: &[(usize, u8)]) -> String {
    let tree = parse::parse(&SourceFile::new("x.fz", text)).expect("parses");
    let units: Vec<fcl_lang::Span> = tree
        .controllers
        .iter()
        .flat_map(|c| &c.items)
        .filter_map(|i| match i {
            fcl_lang::ast::Item::Variable(v) => v.unit.as_ref().map(|u| u.span),
            _ => None,
        })
        .collect();
    // A quoted formula's blanks are its own, not gaps between tokens.
    let quoted: Vec<fcl_lang::Span> = tree
        .controllers
        .iter()
        .flat_map(|c| &c.items)
        .filter_map(|i| match i {
            fcl_lang::ast::Item::Variable(v) => Some(v),
            _ => None,
        })
        .flat_map(|v| &v.terms)
        .flat_map(|t| &t.args)
        .filter_map(|a| match a {
            fcl_lang::ast::Arg::Text(_, span) => Some(*span),
            _ => None,
        })
        .collect();
    let trivia = trivia::scan(text, &units);
    // The line break that ends a `//` or `///` line belongs to it: text put there would join it.
    let inside = |i: usize| {
        trivia.iter().any(|t| {
            let end = t.span.end + usize::from(t.kind != trivia::TriviaKind::Block);
            t.span.start <= i && i < end
        })
    };
    let gaps: Vec<usize> = text
        .char_indices()
        .filter(|(i, c)| {
            c.is_ascii_whitespace()
                && !inside(*i)
                && !quoted.iter().any(|q| q.start <= *i && *i < q.end)
        })
        .map(|(i, _)| i)
        .collect();
    if gaps.is_empty() {
        return text.to_string();
    }
    let mut at: Vec<(usize, u8, usize)> = inserts
        .iter()
        .enumerate()
        .map(|(k, (g, kind))| (gaps[g % gaps.len()], *kind, k))
        .collect();
    at.sort();
    let mut out = String::new();
    let mut from = 0;
    for (pos, kind, k) in at {
        out.push_str(&text[from..pos]);
        out.push_str(&match kind % 6 {
            0 => format!(" // s{k}\n"),
            1 => format!(" /* s{k} */ "),
            2 => format!("\n/* s{k}\n   two lines */\n"),
            3 => "\n\n".to_string(),
            4 => format!("\n//// s{k}\n"),
            _ => "\t".to_string(),
        });
        from = pos;
    }
    out.push_str(&text[from..]);
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn shipped_files_with_comments_sprinkled(
        file in any::<prop::sample::Index>(),
        inserts in prop::collection::vec((any::<usize>(), any::<u8>()), 0..40),
    ) {
        let (name, text) = &corpus()[file.index(corpus().len())];
        let text = sprinkle(text, &inserts);
        if let Err(e) = check_formatting(name, &text) {
            prop_assert!(false, "{}\n--- input\n{}", e, text);
        }
    }

    #[test]
    fn generated_files_with_comments_everywhere(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        let text = generated_file(&bytes);
        if let Err(e) = check_formatting("gen.fz", &text) {
            prop_assert!(false, "{}\n--- input\n{}", e, text);
        }
    }
}

#[test]
fn generated_files_mostly_compile() {
    // The IR comparison above only runs on files that compile; make sure most do.
    let mut compiled = 0;
    for seed in 0..200u32 {
        let bytes: Vec<u8> = (0..600u32)
            .map(|i| {
                (i.wrapping_mul(2_654_435_761)
                    .wrapping_add(seed.wrapping_mul(40_503))
                    >> 13) as u8
            })
            .collect();
        let text = generated_file(&bytes);
        if compile(&SourceFile::new("gen.fz", text.as_str())).is_ok() {
            compiled += 1;
        }
    }
    assert!(
        compiled >= 100,
        "only {compiled} of 200 generated files compile"
    );
}

#[test]
fn sprinkling_reaches_the_shipped_rules() {
    let names: Vec<&str> = corpus().iter().map(|(n, _)| n.as_str()).collect();
    assert!(
        names.iter().any(|n| n.ends_with("rules/pd.fz")),
        "{names:?}"
    );
    assert!(
        names.iter().any(|n| n.ends_with("rules/tipper.fz")),
        "{names:?}"
    );
    assert!(names.len() >= 4, "{names:?}");
    let (_, pd) = &corpus()[names.iter().position(|n| n.ends_with("pd.fz")).unwrap()];
    let inserts: Vec<(usize, u8)> = (0..30).map(|k| (k * 7919, k as u8)).collect();
    let sprinkled = sprinkle(pd, &inserts);
    assert_eq!(
        comments(&sprinkled).len(),
        comments(pd).len() + 20,
        "10 of 30 are blanks"
    );
}

/// What the `.fz` writer writes (`fuzzc convert --to fz`, a tuner's output) is already in the
/// formatter's layout: for every shipped and fixture controller, and every imported FLL and
/// FCL fixture.
#[test]
fn written_fz_is_in_fmt_layout() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut controllers: Vec<fcl_lang::Controller> = corpus()
        .iter()
        .flat_map(|(name, text)| compile(&SourceFile::new(name.as_str(), text.as_str())).unwrap())
        .collect();
    for (dir, ext) in [("tests/fll", "fll"), ("tests/fcl", "fcl")] {
        for entry in std::fs::read_dir(root.join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == ext) {
                let file = SourceFile::new(
                    path.display().to_string(),
                    std::fs::read_to_string(&path).unwrap(),
                );
                let read = match ext {
                    "fll" => fcl_lang::formats::fll::read(&file),
                    _ => fcl_lang::formats::fcl::read(&file),
                };
                controllers.extend(read.unwrap_or_default());
            }
        }
    }
    assert!(
        controllers.len() >= 40,
        "only {} controllers",
        controllers.len()
    );
    for c in &controllers {
        let written = fcl_lang::formats::fz::write(c);
        let again = fcl_lang::format::format(&SourceFile::new("w.fz", written.as_str()))
            .unwrap_or_else(|d| panic!("{}: {d:?}\n{written}", c.name));
        assert_eq!(again, written, "{} is not in fmt layout", c.name);
    }
}
