//! What the reader fuzzing shares (the property tests in `tests/fuzz_readers.rs` and the long
//! run in `examples/fuzz_readers.rs`): seed files, mutations, and the checks on one input.

#![allow(dead_code)]

use std::path::{Path, PathBuf};

use fcl_lang::formats::{fcl, fis, fll, fz};
use fcl_lang::{compile, Controller, Engine, SourceFile};

/// Which reader an input goes to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reader {
    /// `.fz`: `fcl_lang::compile`, plus lint and format.
    Fz,
    /// FCL: `formats::fcl::read`.
    Fcl,
    /// FLL: `formats::fll::read`.
    Fll,
    /// MATLAB's and Octave's `.fis`: `formats::fis::read`.
    Fis,
}

impl Reader {
    /// Every reader.
    pub const ALL: [Reader; 4] = [Reader::Fz, Reader::Fcl, Reader::Fll, Reader::Fis];

    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Reader::Fz => "fz",
            Reader::Fcl => "fcl",
            Reader::Fll => "fll",
            Reader::Fis => "fis",
        }
    }
}

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn files_in(dir: &Path, extension: &str, out: &mut Vec<String>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut paths: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    paths.sort();
    for path in paths {
        if path.extension().is_some_and(|x| x == extension) {
            if let Ok(text) = std::fs::read_to_string(&path) {
                out.push(text);
            }
        }
    }
}

/// The seed texts of a reader: the repository's real files, and for FCL, FLL and `.fis` also
/// what our own writers make of every `.fz` seed.
pub fn seeds(reader: Reader) -> Vec<String> {
    let root = manifest();
    let mut fz_seeds = Vec::new();
    files_in(&root.join("../rules"), "fz", &mut fz_seeds);
    files_in(&root.join("../tests/fz"), "fz", &mut fz_seeds);
    files_in(&root.join("src/lint/examples"), "fz", &mut fz_seeds);
    let controllers: Vec<Controller> = fz_seeds
        .iter()
        .filter_map(|t| compile(&SourceFile::new("seed.fz", t.as_str())).ok())
        .flatten()
        .collect();
    let mut out = Vec::new();
    match reader {
        Reader::Fz => out = fz_seeds,
        Reader::Fcl => {
            files_in(&root.join("tests/fcl"), "fcl", &mut out);
            for c in &controllers {
                for dialect in [
                    fcl::Dialect::Iec,
                    fcl::Dialect::JFuzzyLogic,
                    fcl::Dialect::Fuzzylite,
                ] {
                    if let Ok(text) = fcl::write_dialect(c, dialect) {
                        out.push(text);
                    }
                }
            }
        }
        Reader::Fll => {
            files_in(&root.join("tests/fll"), "fll", &mut out);
            for c in &controllers {
                let mut c = c.clone();
                for o in &mut c.outputs {
                    o.resolution.get_or_insert(200);
                }
                if let Ok(text) = fll::write(&c) {
                    out.push(text);
                }
            }
        }
        Reader::Fis => {
            files_in(&root.join("tests/fis"), "fis", &mut out);
            out.extend(controllers.iter().filter_map(|c| fis::write(c).ok()));
        }
    }
    out
}

/// Tokens worth inserting: every reader's keywords and punctuation, extreme numbers, line
/// ends, a byte-order mark, and the constructs that once crashed a reader.
pub const TOKENS: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    ";",
    ":",
    ":=",
    "..",
    "=",
    "*",
    "+",
    "-",
    " ",
    "\n",
    "\r",
    "\r\n",
    "\t",
    "\u{feff}",
    "é",
    "//",
    "/*",
    "(*",
    "*)",
    "#",
    "0",
    "1",
    "-1",
    "0.5",
    "1e308",
    "-1e308",
    "1e-308",
    "5e-324",
    "1e16",
    "-1e16",
    "nan",
    "inf",
    "-inf",
    "NaN",
    "1.7976931348623157e308",
    "99999999999999999999",
    "and",
    "or",
    "not",
    "very",
    "somewhat",
    "extremely",
    "is",
    "if",
    "then",
    "with",
    "AND",
    "OR",
    "NOT",
    "IS",
    "IF",
    "THEN",
    "WITH",
    "RULE 1 :",
    "controller",
    "input",
    "output",
    "in",
    "rules",
    "table",
    "default",
    "resolution",
    "defuzzify",
    "centroid",
    "bisector",
    "mom",
    "weighted_average",
    "aggregation",
    "max",
    "sum",
    "probsum",
    "points",
    "triangle",
    "ramp",
    "rectangle",
    "gauss",
    "linear",
    "constant",
    "singleton",
    "FUNCTION_BLOCK",
    "END_FUNCTION_BLOCK",
    "VAR_INPUT",
    "VAR_OUTPUT",
    "END_VAR",
    "FUZZIFY",
    "END_FUZZIFY",
    "DEFUZZIFY",
    "END_DEFUZZIFY",
    "RULEBLOCK",
    "END_RULEBLOCK",
    "TERM",
    "RANGE",
    "METHOD",
    "COG",
    "COGS",
    "ACCU",
    "DEFAULT",
    "TRIAN",
    "TRAPE",
    "GAUSS",
    "SIGM",
    "FUNCTION",
    "FUNCTION (x * 2) + SIN(x)",
    "COGF",
    "Engine:",
    "InputVariable:",
    "OutputVariable:",
    "RuleBlock:",
    "range:",
    "term:",
    "rule:",
    "defuzzifier:",
    "Centroid",
    "WeightedAverage",
    "default:",
    "aggregation:",
    "Maximum",
    "lock-range:",
    "true",
    "Triangle",
    "Ramp",
    "Linear",
    "Constant",
    "Discrete",
    "[System]",
    "[Input1]",
    "[Input2]",
    "[Output1]",
    "[Rules]",
    "Name=",
    "Type='mamdani'",
    "Type='sugeno'",
    "NumInputs=",
    "NumOutputs=",
    "NumRules=",
    "NumMFs=",
    "AndMethod='min'",
    "OrMethod='max'",
    "ImpMethod='prod'",
    "AggMethod='sum'",
    "DefuzzMethod='centroid'",
    "DefuzzMethod='wtaver'",
    "Range=[0 1]",
    "MF1='a':'trimf',[0 0.5 1]",
    "'gaussmf'",
    "'gbellmf'",
    "'constant'",
    "'linear'",
    "[1e308 -1e308 0]",
    "1 1, 1 (1) : 1",
    "-1 0, 2 (0.5) : 2",
    "'",
    "%",
    "=",
];

/// A small deterministic random source (xorshift64*), so that failures reproduce from a seed.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed (any value).
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// The next 64 random bits.
    pub fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A value in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    /// A float in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn boundary(text: &str, mut i: usize) -> usize {
    i = i.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// One random edit of `text`: delete, duplicate or move a slice, insert tokens (sometimes many
/// in a row, as deep nesting), replace a number with an extreme one, or change line ends.
pub fn mutate(text: &str, rng: &mut Rng) -> String {
    let len = text.len().max(1);
    let a = boundary(text, rng.below(len + 1));
    let b = boundary(text, (a + rng.below(64)).min(text.len()));
    match rng.below(8) {
        0 => format!("{}{}", &text[..a], &text[b..]),
        1 => format!("{}{}{}", &text[..b], &text[a..b], &text[b..]),
        2 | 3 => {
            let token = TOKENS[rng.below(TOKENS.len())];
            let times = if rng.below(8) == 0 {
                1 + rng.below(200)
            } else {
                1
            };
            format!("{}{}{}", &text[..a], token.repeat(times), &text[a..])
        }
        4 => {
            // Replace the number nearest `a` with an extreme one.
            let start = text[a..].find(|c: char| c.is_ascii_digit()).map(|i| a + i);
            let Some(start) = start else {
                return text.to_string();
            };
            let end = text[start..]
                .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e'))
                .map_or(text.len(), |i| start + i);
            let extreme = ["1e308", "-1e308", "1e16", "5e-324", "0", "1e300", "-1e300"];
            format!(
                "{}{}{}",
                &text[..start],
                extreme[rng.below(extreme.len())],
                &text[end..]
            )
        }
        5 => match rng.below(3) {
            0 => text.replace('\n', "\r"),
            1 => text.replace('\n', "\r\n"),
            _ => format!("\u{feff}{text}"),
        },
        6 => {
            // A line repeated many times (repeated rules, long files).
            let start = text[..a].rfind('\n').map_or(0, |i| i + 1);
            let end = text[a..].find('\n').map_or(text.len(), |i| a + i + 1);
            // Inputs stay under about 1 MB: a "line" of a CR-only file is the whole file,
            // and repeating that 500 times twice made a 1.3 GB input.
            if end - start > 512 || text.len() > 500_000 {
                return text.to_string();
            }
            let times = 1 + rng.below(500);
            format!(
                "{}{}{}",
                &text[..end],
                text[start..end].repeat(times),
                &text[end..]
            )
        }
        _ => {
            let c = char::from_u32(rng.below(0x3000) as u32).unwrap_or('?');
            format!("{}{c}{}", &text[..a], &text[a..])
        }
    }
}

/// Random text: tokens and characters in any order.
pub fn soup(rng: &mut Rng) -> String {
    let n = rng.below(120);
    let mut out = String::new();
    for _ in 0..n {
        if rng.below(4) == 0 {
            out.push(char::from_u32(rng.below(0x800) as u32).unwrap_or(' '));
        } else {
            out.push_str(TOKENS[rng.below(TOKENS.len())]);
            out.push(' ');
        }
    }
    out
}

/// What one input did.
#[derive(Debug, Default, Clone, Copy)]
pub struct Outcome {
    /// It was read into controllers.
    pub accepted: bool,
    /// Evaluations whose output was NaN or infinite.
    pub non_finite: usize,
    /// `.fz` written by `formats::fz` that does not compile again.
    pub unreadable_writes: usize,
    /// FCL, FLL or `.fis` written by our writers (which said they could) that our readers
    /// refuse.
    pub unreadable_imports: usize,
}

/// Reads `text` with `reader` and, if it reads, lints, formats, evaluates at a few random
/// points and writes it back in every format, re-reading what was written. Panics only where
/// the code under test panics.
pub fn exercise(reader: Reader, text: &str, rng: &mut Rng) -> Outcome {
    let file = SourceFile::new(format!("fuzz.{}", reader.extension()), text);
    let result = match reader {
        Reader::Fz => {
            let _ = fcl_lang::lint::check_source(&file, &fcl_lang::lint::Options::default());
            let _ = fcl_lang::format::format(&file);
            compile(&file)
        }
        Reader::Fcl => fcl::read(&file),
        Reader::Fll => fll::read(&file),
        Reader::Fis => fis::read(&file),
    };
    let mut outcome = Outcome::default();
    let controllers = match result {
        Ok(controllers) => controllers,
        Err(errors) => {
            assert!(!errors.is_empty(), "an error without a diagnostic");
            for d in errors.iter().take(3) {
                let rendered = d.render_plain(&file);
                assert!(
                    rendered.len() < 8192,
                    "a diagnostic of {} bytes: {}",
                    rendered.len(),
                    rendered.chars().take(600).collect::<String>()
                );
            }
            return outcome;
        }
    };
    outcome.accepted = true;
    for c in &controllers {
        let engine = Engine::new(c);
        for _ in 0..4 {
            let x: Vec<f64> = c
                .inputs
                .iter()
                .map(|v| match rng.below(8) {
                    0 => v.range.lo - 1.0,
                    1 => v.range.hi,
                    2 => f64::INFINITY,
                    _ => v.range.lo + rng.unit() * v.range.width(),
                })
                .collect();
            let values = engine.eval(&x).expect("one value per input");
            // Only an output whose file says so (`default = nan`, `clamp = false`) may be.
            let may_be_non_finite = |o: &fcl_lang::ir::Output| o.default.is_nan() || !o.clamp;
            outcome.non_finite += values
                .iter()
                .zip(&c.outputs)
                .filter(|(v, o)| !v.is_finite() && !may_be_non_finite(o))
                .count();
        }
        let text = fz::write(c);
        if compile(&SourceFile::new("back.fz", text)).is_err() {
            outcome.unreadable_writes += 1;
        }
        if let Ok(text) = fcl::write_dialect(c, fcl::Dialect::Fuzzylite) {
            if fcl::read(&SourceFile::new("back.fcl", text)).is_err() {
                outcome.unreadable_imports += 1;
            }
        }
        if let Ok(text) = fll::write(c) {
            if fll::read(&SourceFile::new("back.fll", text)).is_err() {
                outcome.unreadable_imports += 1;
            }
        }
        if let Ok(text) = fis::write(c) {
            if fis::read(&SourceFile::new("back.fis", text)).is_err() {
                outcome.unreadable_imports += 1;
            }
        }
    }
    outcome
}
