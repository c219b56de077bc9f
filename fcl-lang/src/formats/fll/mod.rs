//! fuzzylite's FuzzyLite Language (FLL): read into the IR and written from it.
//!
//! [`read`] takes one `Engine:` with its `InputVariable:`, `OutputVariable:` and `RuleBlock:`
//! sections (fuzzylite 6, and fuzzylite 5's `activation:`/`accumulation:` names) and gives one
//! controller; [`write()`] gives the FLL text of a controller. Whatever one side cannot say is an
//! error naming the construct, never a silent change; where the two engines mean slightly
//! different things by the same words, [`read_with_notes`] returns a [`Note`] for each.
//!
//! # How fuzzylite's meaning maps to ours
//!
//! | fuzzylite 6 | `.fz` | agreement |
//! | --- | --- | --- |
//! | `Centroid N` (N defaults to 1000, pyfuzzylite 8's default; fuzzylite 6 takes 100 but always writes N) | `centroid`, `resolution = N` | fuzzylite samples at the same midpoints `lo + (i + 1/2)(hi - lo)/N` (its `Centroid::defuzzify`); measured agreement 1e-15 x range |
//! | `SmallestOfMaximum N`, `LargestOfMaximum N` | `som`/`lom`, `resolution = N` | the same midpoints; ties within fuzzylite's `macheps` (1e-6) may pick another cell |
//! | `Bisector N` | `bisector`, `resolution = N` | read with a [`Note`]: fuzzylite's bisector sweeps from both ends by turns; writing it is an [`ExportError`] |
//! | `MeanOfMaximum N` | `mom`, `resolution = N` | pyfuzzylite 8's: the mean of every sample at the height; fuzzylite 6 averages the first plateau only (a [`Note`]); written back as `MeanOfMaximum N` |
//! | `WeightedAverage`/`WeightedSum` `TakagiSugeno` or `Automatic` | `weighted_average`/`weighted_sum` | fuzzylite adds every conclusion's activation whatever the output's aggregation: an output concluding a term twice gets its own `aggregation = sum` (with single conclusions every aggregation gives the same numbers) |
//! | `Tsukamoto` (or `Automatic` on monotonic terms: `Ramp`, `Sigmoid`, `SShape`, `ZShape`, `Concave`) | a weighted output with those terms: each term's value is where its membership equals its weight | pyfuzzylite 8's inverses, to 2.2e-16 on fuzzylite's own `tsukamoto.fll`; fuzzylite 6 agrees on `Ramp` and `Sigmoid` but its `SShape`, `ZShape` and `Concave` inverses are not inverses (6 adds where 7 and 8 subtract); at weight 1 a sigmoid is infinite, as in pyfuzzylite 8 (a clamped output then gives its range's end, fuzzylite 6's answer on any output). A Tsukamoto term concluded by several rules is an error: fuzzylite inverts each activation, we the aggregate |
//! | a condition on an output (`if Power is LOW then ...`) | the same (chained rules) | the same: what the rules above have concluded so far, fuzzylite's rule order |
//! | `default: nan` (or no `default:`) | `default = nan` | the same: NaN where no rule fires |
//! | `lock-range: false` on an input | inputs are always clamped, with a [`Note`] | the same inside the range |
//! | `lock-range: true` on an output | outputs are clamped (the default) | the same |
//! | `lock-range: false` on an output | `clamp = false` | the same: a weighted output's value is left outside the range |
//! | `lock-previous: true` | `default = hold(v)` | the same: where no rule fires, the last value that was not NaN (`v` before there is one) |
//! | `enabled: false` | - | error |
//! | rule `with W` | every conclusion of the rule `with W` | the same product `W x strength` |
//! | hedges `not very somewhat extremely seldom` | the same hedges | the same functions; `not` on a conclusion is an error |
//! | `x is any` | a term `any = rectangle(lo, hi)` added to `x` | the same for every number; 0 for a NaN input where fuzzylite gives 1 (a [`Note`]) |
//! | `Function formula` | `function("formula")` | the same formula (pyfuzzylite 8's `%` and `round`); written back in fuzzylite's syntax |
//! | `Binary start direction`, `Arc`, `SemiEllipse` (pyfuzzylite 8) | `rectangle` to the range's end, `arc`, `semiellipse` | the same on the range |
//! | `range: 0 0` on a weighted output with `lock-range: false` | the range widened by 1 each way, with a [`Note`] | the same: such an output never reads its range |
//! | statements separated by `;` | lines | the same (fuzzylite reads them when its importer's separator is `;`) |
//! | `then y is very a and z is b` | `y is very a, z is very b` | fuzzylite hedges the rule's activation in place, so later conclusions carry earlier hedges: read so, with a [`Note`] |
//! | a NaN input | membership 0 in every term | fuzzylite propagates NaN; not compared |
//! | `fuzzylite::macheps` (1e-6) | exact comparisons | fuzzylite skips rules firing at or below 1e-6 and rounds to vertices within 1e-6; set it to 0 in the peer for bit-close comparison (see `scripts/conformance`) |
//!
//! Term classes map one to one (`Triangle` to `triangle`, `Gaussian` to `gauss`,
//! `GaussianProduct` to `gauss2`, `SigmoidDifference` to `dsigmoid`, `SigmoidProduct` to
//! `psigmoid`, `SShape`/`ZShape`/`PiShape` to `s`/`z`/`pi`, `Concave`/`Cosine`/`Spike` to
//! `concave`/`cosine`/`spike`, `Discrete` to `points`, `Constant`, `Linear`); `Binary`,
//! `Function` and heights other than 1 are errors. Norms map by name (`AlgebraicProduct` to `prod`, `BoundedDifference` to
//! `lukasiewicz`, `AlgebraicSum` to `probsum`, `UnboundedSum` to the `sum` aggregation, ...).
//! Several rule blocks merge when their operators agree.
//!
//! What `.fz` has and FLL does not: exact integration (an output without `resolution` is an
//! [`ExportError`] unless [`WriteOptions::resolution`] says how finely fuzzylite should sample),
//! `not (...)` around a group, conclusions of one rule with different weights, `singleton`
//! terms on inputs (a weighted output's singleton is written as the `Constant` it stands for),
//! units and `///` documentation. The last two are written as `#` comments
//! (`# unit: m/s` right after a variable's header, other comments before the item they
//! document), which fuzzylite ignores and [`read`] reads back.

mod blocks;
mod lex;
mod outputs;
pub(crate) mod read;
mod rule;
mod terms;
mod write;

use crate::diag::Diagnostic;
use crate::ir::Controller;
use crate::span::SourceFile;

pub use write::{write, write_with, ExportError, WriteOptions};

pub use super::{Import, Note};

/// Reads an FLL file: its one controller, or every error found (sorted by position).
pub fn read(file: &SourceFile) -> Result<Vec<Controller>, Vec<Diagnostic>> {
    read_with_notes(file).map(|import| import.controllers)
}

/// Reads an FLL file with the notes on where fuzzylite's meaning differs from ours.
pub fn read_with_notes(file: &SourceFile) -> Result<Import, Vec<Diagnostic>> {
    read::read(file)
}

/// A number as fuzzylite writes it: decimal, exponent, `nan`, `inf`, `-inf`.
fn number(text: &str) -> Option<f64> {
    match text {
        "nan" | "NaN" => Some(f64::NAN),
        "inf" | "+inf" => Some(f64::INFINITY),
        "-inf" => Some(f64::NEG_INFINITY),
        _ if text.starts_with(|c: char| c.is_ascii_digit() || "+-.".contains(c)) => {
            text.parse().ok()
        }
        _ => None,
    }
}

/// Whether `name` is a `.fz` name (letters, digits and `_`, not first a digit, no keyword).
pub(crate) fn is_fz_name(name: &str) -> bool {
    names::is_name(name)
}

/// Names valid in `.fz`.
mod names {
    /// Whether `name` is a `.fz` name: letters, digits and `_`, not first a digit, not a keyword.
    pub fn is_name(name: &str) -> bool {
        name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
            && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            && !is_keyword(name)
    }

    /// Whether `name` is reserved in `.fz`.
    pub fn is_keyword(name: &str) -> bool {
        crate::parse::KEYWORDS.contains(&name)
    }
}
