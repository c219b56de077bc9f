//! Property tests: the front end never panics, and every error it reports points into the text.
//!
//! Two input sources: token soup drawn from an alphabet biased towards the language's own
//! tokens, and mutations (delete, duplicate, insert, swap) of the example rule files. For every
//! input `compile` returns either controllers or a non-empty list of diagnostics whose spans lie
//! within the text on character boundaries, and each diagnostic renders without panicking.

use fcl_lang::{compile, SourceFile, Span};
use proptest::prelude::*;
use proptest::sample::select;

/// The keywords (from the parser itself) and the other tokens.
fn tokens() -> Vec<&'static str> {
    fcl_lang::parse::KEYWORDS
        .iter()
        .chain(TOKENS)
        .copied()
        .collect()
}

const TIPPER: &str = include_str!("../../rules/tipper.fz");
const PD: &str = include_str!("../../rules/pd.fz");

/// Tokens of the language besides its keywords, near misses, blanks, comment openers and
/// non-ASCII text.
const TOKENS: &[&str] = &[
    // names: variables, terms, shapes, operator and defuzzifier names
    "x",
    "y",
    "tip",
    "service",
    "poor",
    "good",
    "nb",
    "ze",
    "_a1",
    "triangle",
    "trapezoid",
    "gauss",
    "points",
    "linear",
    "singleton",
    "constant",
    "sigmoid",
    "pi",
    "s",
    "min",
    "max",
    "prod",
    "centroid",
    "weighted_average",
    "mom",
    // numbers, good and bad
    "0",
    "1",
    "-1",
    "0.5",
    "+2",
    ".5",
    "1e3",
    "-1.5e-3",
    "1e400",
    "1e",
    "1.2.3",
    "5.",
    // punctuation
    "{",
    "}",
    "(",
    ")",
    "[",
    "]",
    ":",
    ",",
    "=",
    "-",
    "+",
    "*",
    "%",
    "/",
    // comments and documentation
    "///",
    "////",
    "//",
    "/*",
    "*/",
    "/// doc",
    // blanks
    " ",
    " ",
    " ",
    "\n",
    "\n",
    "\t",
    "\r\n",
    // non-ASCII
    "é",
    "°",
    "µ",
    "°C",
    "m/s^2",
    "température",
    "≤",
    "—",
    "🙂",
];

/// Starts that get token soup past the first few grammar rules.
const PREFIXES: &[&str] = &[
    "",
    "controller c {",
    "controller c { input x in [0, 1] {",
    "controller c { input x in [0, 1] { a = triangle(0, 0.5, 1) } output y in [0, 1] {",
    "controller c { input x in [0, 1] { a = triangle(0, 0.5, 1) } \
     output y in [0, 1] { b = triangle(0, 0.5, 1) } rules { if",
    "controller c { input x in [0, 1] { a = triangle(0, 0.5, 1) } \
     input z in [0, 1] { a = triangle(0, 0.5, 1) } \
     output y in [0, 1] { b = triangle(0, 0.5, 1) } table y(x, z) {",
];

fn token_soup() -> impl Strategy<Value = String> {
    (
        select(PREFIXES),
        prop::collection::vec((select(tokens()), any::<bool>()), 0..48),
        prop::option::of(select(&["}", "} }", "}\n}\n", ")", "*/"][..])),
    )
        .prop_map(|(prefix, tokens, suffix)| {
            let mut text = prefix.to_string();
            for (token, spaced) in tokens {
                if spaced {
                    text.push(' ');
                }
                text.push_str(token);
            }
            text.push_str(suffix.unwrap_or(""));
            text
        })
}

/// One edit of a text, on character indices (so the result stays valid UTF-8). Positions are
/// taken modulo the text's length in characters.
#[derive(Debug, Clone)]
enum Mutation {
    /// Remove `len` characters at `at`.
    Delete { at: usize, len: usize },
    /// Repeat `len` characters at `at` right after themselves.
    Duplicate { at: usize, len: usize },
    /// Insert a token at `at`.
    Insert { at: usize, token: &'static str },
    /// Swap two ranges of `len` characters at `a` and `b` (when they do not overlap).
    Swap { a: usize, b: usize, len: usize },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let len = prop_oneof![1..4usize, 1..40usize, 1..400usize];
    prop_oneof![
        (any::<usize>(), len.clone()).prop_map(|(at, len)| Mutation::Delete { at, len }),
        (any::<usize>(), len.clone()).prop_map(|(at, len)| Mutation::Duplicate { at, len }),
        (any::<usize>(), select(tokens())).prop_map(|(at, token)| Mutation::Insert { at, token }),
        (any::<usize>(), any::<usize>(), len).prop_map(|(a, b, len)| Mutation::Swap { a, b, len }),
    ]
}

fn apply(text: &str, mutation: &Mutation) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    let n = chars.len();
    match mutation.clone() {
        Mutation::Delete { at, len } if n > 0 => {
            let start = at % n;
            let end = (start + len).min(n);
            chars.drain(start..end);
        }
        Mutation::Duplicate { at, len } if n > 0 => {
            let start = at % n;
            let end = (start + len).min(n);
            let copy: Vec<char> = chars[start..end].to_vec();
            chars.splice(end..end, copy);
        }
        Mutation::Insert { at, token } => {
            let pos = at % (n + 1);
            chars.splice(pos..pos, token.chars());
        }
        Mutation::Swap { a, b, len } if n > 0 => {
            let (a, b) = (a % n, b % n);
            let (first, second) = (a.min(b), a.max(b));
            let len = len.min(second - first).min(n - second);
            if len > 0 {
                let (left, right) = chars.split_at_mut(second);
                left[first..first + len].swap_with_slice(&mut right[..len]);
            }
        }
        _ => {}
    }
    chars.into_iter().collect()
}

fn mutated_example() -> impl Strategy<Value = String> {
    (
        select(&[TIPPER, PD][..]),
        prop::collection::vec(mutation(), 1..5),
    )
        .prop_map(|(seed, mutations)| {
            mutations
                .iter()
                .fold(seed.to_string(), |text, m| apply(&text, m))
        })
}

fn assert_in_text(span: Span, text: &str, what: &str) {
    assert!(
        span.start <= span.end && span.end <= text.len(),
        "{what} {span:?} outside the text of {} bytes",
        text.len()
    );
    assert!(
        text.is_char_boundary(span.start) && text.is_char_boundary(span.end),
        "{what} {span:?} not on character boundaries"
    );
}

/// Compiles `text` and checks the result is well formed; panics (failing the case) if not.
fn compile_checked(text: &str) {
    let file = SourceFile::new("fuzz.fz", text);
    match compile(&file) {
        Ok(controllers) => {
            for c in &controllers {
                assert_in_text(c.span, text, "controller span");
                assert_in_text(c.name_span, text, "controller name span");
                for rule in &c.rules {
                    assert_in_text(rule.span, text, "rule span");
                }
            }
        }
        Err(diagnostics) => {
            assert!(!diagnostics.is_empty(), "Err with no diagnostics");
            for d in &diagnostics {
                assert_in_text(d.span, text, "primary span");
                for label in &d.labels {
                    assert_in_text(label.span, text, "label span");
                }
                let rendered = d.render_plain(&file);
                assert!(
                    rendered.contains(d.code.as_str()),
                    "rendering lost the code: {rendered}"
                );
                let _ = d.location(&file);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(5000))]

    #[test]
    fn token_soup_never_panics(text in token_soup()) {
        compile_checked(&text);
    }

    #[test]
    fn mutated_examples_never_panic(text in mutated_example()) {
        compile_checked(&text);
    }
}

#[test]
fn the_examples_compile() {
    for (name, text) in [("tipper.fz", TIPPER), ("pd.fz", PD)] {
        let file = SourceFile::new(name, text);
        assert!(compile(&file).is_ok(), "{name} does not compile");
    }
}

#[test]
fn mutations_keep_utf8_and_stay_close() {
    let text = "aé°b";
    assert_eq!(apply(text, &Mutation::Delete { at: 1, len: 2 }), "ab");
    assert_eq!(apply(text, &Mutation::Duplicate { at: 1, len: 1 }), "aéé°b");
    assert_eq!(apply(text, &Mutation::Swap { a: 0, b: 2, len: 2 }), "°baé");
}

/// A controller whose one rule nests its condition `depth` times `open ... close`.
fn nested_rule(depth: usize, open: &str, close: &str) -> String {
    format!(
        "controller c {{ input x in [0, 1] {{ a = triangle(0, 0.5, 1) }} \
         output y in [0, 1] {{ b = triangle(0, 0.5, 1) }} \
         rules {{ if {}x is a{} then y is b }} }}",
        open.repeat(depth),
        close.repeat(depth)
    )
}

/// Regression: 3000 nested `not (` groups parsed, then overflowed the stack (an abort, not a
/// panic) in the recursive syntax-tree builder.
#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    use fcl_lang::parse::MAX_NESTING;
    // Each repetition opens one group (`x is a or ... and (` alternates `or` and `and` levels).
    for (open, close) in [
        ("not (", ")"),
        ("(", ")"),
        ("x is a or x is not a and (", ")"),
    ] {
        let text = nested_rule(MAX_NESTING, open, close);
        compile_checked(&text);
        assert!(
            compile(&SourceFile::new("deep.fz", text)).is_ok(),
            "{MAX_NESTING} nested `{open}` groups should compile"
        );
        for depth in [MAX_NESTING + 1, 300, 3000, 100_000] {
            let text = nested_rule(depth, open, close);
            compile_checked(&text);
            let errors = compile(&SourceFile::new("deep.fz", text)).expect_err("too deep");
            assert_eq!(errors[0].code, fcl_lang::Code::Syntax, "depth {depth}");
        }
    }
}
