//! MATLAB's and Octave's fuzzy inference system files (`.fis`): read into the IR and written.
//!
//! [`read`] takes one `[System]` with its `[InputN]`, `[OutputN]` and `[Rules]` sections, as
//! MATLAB's Fuzzy Logic Toolbox and Octave's fuzzy-logic-toolkit write them, and gives one
//! controller; [`write()`] gives the `.fis` text of a controller. Whatever one side cannot say
//! is an error naming the construct and its line; where MATLAB (or the toolkit) means something
//! else by what the file says, [`read_with_notes`] returns a [`Note`] for it.
//!
//! # How MATLAB's meaning maps to ours
//!
//! | `.fis` | `.fz` | agreement |
//! | --- | --- | --- |
//! | a mamdani output | `samples = 101`: 101 points with both ends | `evalfis` samples `linspace(lo, hi, 101)`; the centroid is the trapezoid rule's, as MATLAB and the toolkit compute it |
//! | `centroid`, `mom`, `som`, `lom` | the same on that grid | `mom` is the mean of every maximising sample (MATLAB and the toolkit); `som`/`lom` are the least and greatest maximising value, as the toolkit takes them, read with a [`Note`]: MATLAB takes the maximiser smallest or largest in magnitude, which differs on ranges that straddle 0 |
//! | `bisector` | the first sample where the running sum reaches half the total (MATLAB's `defuzz`) | read with a [`Note`]: the toolkit 0.4.6 returns that sample's index instead of its value |
//! | `wtaver`, `wtsum` | `weighted_average`, `weighted_sum` with `aggregation = sum` | MATLAB weighs each rule's value by its own firing strength whatever `AggMethod` says; the toolkit merges conclusions at one value with `AggMethod` first: a [`Note`] when it is not `sum` |
//! | no rule fires | `default` = the middle of the output's range | MATLAB's documented rule; the toolkit answers NaN (0/0) |
//! | an input outside its range | clamped to the range | MATLAB clamps too; the toolkit evaluates the functions beyond it |
//! | `AndMethod` `min`, `prod` (and the toolkit's `algebraic_product`, `bounded_difference`, `einstein_product`, `hamacher_product`, `drastic_product`) | `and = min`, `prod`, `lukasiewicz`, `einstein`, `hamacher`, `drastic` | the same functions, folded over the rule's inputs left to right |
//! | `OrMethod` `max`, `probor` (and `algebraic_sum`, `bounded_sum`, `einstein_sum`, `hamacher_sum`, `drastic_sum`) | `or = max`, `probsum`, `bounded_sum`, `einstein_sum`, `hamacher_sum`, `drastic_sum` | the same |
//! | `ImpMethod` `min`, `prod` (and the toolkit's t-norms above) | `implication = min`, `prod`, `lukasiewicz`, `einstein`, `hamacher`, `drastic` | the same; other functions are errors |
//! | `AggMethod` `max`, `sum`, `probor` (and the toolkit's s-norms above) | `aggregation = max`, `sum`, `probsum`, `bounded_sum`, `einstein_sum`, `hamacher_sum`, `drastic_sum` | the same; other functions are errors |
//! | a rule `a b, c (w) : 1` | `if x is A and y is B then z is C with w` | the weight scales the firing strength in both; index 0 leaves the input out; `: 2` joins with `or` |
//! | a negative index | `is not` | `1 - m` |
//! | the toolkit's hedge suffix `.2`, `.05`, any other `.XY` | `very`, `somewhat`, `power(XY / 10)` | `m^2`, `m^0.5`, `m^p`, applied before `not` |
//! | a hedged sugeno conclusion (`.2`, `.05`, `.XY`) | `somewhat`, `very`, `power(10 / XY)` on the activation | the toolkit raises the strength to 1 / power |
//! | a hedged mamdani conclusion, a negated conclusion | - | error |
//! | a name `.fz` cannot write (`Food-Quality`, a keyword) | rewritten (`Food_Quality`), with a [`Note`] | the same meaning |
//!
//! Membership functions map one to one: `trimf` to `triangle`, `trapmf` to `trapezoid`,
//! `gaussmf [sigma c]` to `gauss(c, sigma)`, `gauss2mf` to `gauss2`, `gbellmf [a b c]` to
//! `bell(c, a, b)`, `sigmf [a c]` to `sigmoid(c, a)`, `psigmf` to `psigmoid`, `smf`/`zmf`/`pimf`
//! to `s`/`z`/`pi`, `linsmf`/`linzmf` to `ramp`, `constant` and `linear` (one coefficient per
//! input, then the constant); fuzzylite's own exports add `rampmf`, `rectmf`, `concavemf`,
//! `cosinemf`, `spikemf` and `discretemf` (its Ramp, Rectangle, Concave, Cosine, Spike and
//! Discrete, parameters in its order), which the writer also uses for those shapes (MATLAB and
//! the toolkit do not have them). `dsigmf` is `max(0, s1 - s2)` in MATLAB and `|s1 - s2|` in
//! `dsigmoid`: it is read where the first sigmoid is the larger over the whole range (checked at
//! 10,001 points) and refused elsewhere.
//!
//! Where the toolkit departs from MATLAB we follow MATLAB, and the tests pin each choice: a
//! one-rule mamdani system (the toolkit's `max` of a single row collapses the set to its
//! height, so its centroid is the middle of the range; ours is the clipped set's), the bisector,
//! Sugeno merging, and NaN where nothing fires. The toolkit's `drastic_product` and
//! `drastic_sum` of more or fewer than two operands are not the binary norms folded (a single
//! operand below 1 gives 0; a vector holding a 0 gives its maximum, so the aggregate of several
//! rules depends on the rules that did not fire): we fold the binary norm left to right, as
//! fuzzylite does, and the two agree on two operands. `scripts/conformance-fis` measures the
//! rest.

mod lex;
mod read;
mod write;

use crate::diag::Diagnostic;
use crate::ir::{Aggregation, Controller, Defuzzifier, Implication, SNorm, TNorm};
use crate::span::SourceFile;

pub use super::{Import, Note};
pub use write::{write, ExportError};

/// Whether a `dsigmoid` has its second sigmoid above the first somewhere in `range` (checked
/// at 10,001 points), where MATLAB's `dsigmf` (`max(0, s1 - s2)`) and `dsigmoid`
/// (`|s1 - s2|`) part.
fn dsigmf_goes_negative(shape: &crate::ir::Shape, range: crate::ir::Range) -> bool {
    let crate::ir::Shape::DSigmoid {
        left,
        rising,
        falling,
        right,
    } = *shape
    else {
        return false;
    };
    let sigmoid = |x: f64, c: f64, a: f64| 1.0 / (1.0 + (-a * (x - c)).exp());
    (0..=10_000).any(|i| {
        let x = range.lo + range.width() * f64::from(i) / 10_000.0;
        sigmoid(x, left, rising) < sigmoid(x, right, falling)
    })
}

/// MATLAB's number of samples of a mamdani output (`evalfis`'s default).
pub const SAMPLES: u32 = 101;

/// Reads a `.fis` file: its one controller, or every error found (sorted by position).
pub fn read(file: &SourceFile) -> Result<Vec<Controller>, Vec<Diagnostic>> {
    read_with_notes(file).map(|import| import.controllers)
}

/// Reads a `.fis` file with the notes on where MATLAB's meaning differs from ours.
pub fn read_with_notes(file: &SourceFile) -> Result<Import, Vec<Diagnostic>> {
    read::read(file)
}

/// `AndMethod` names, MATLAB's and the toolkit's, the first of each the one written.
const TNORMS: &[(&str, TNorm)] = &[
    ("min", TNorm::Min),
    ("prod", TNorm::Prod),
    ("algebraic_product", TNorm::Prod),
    ("bounded_difference", TNorm::Lukasiewicz),
    ("einstein_product", TNorm::Einstein),
    ("hamacher_product", TNorm::Hamacher),
    ("drastic_product", TNorm::Drastic),
];
/// `OrMethod` names.
const SNORMS: &[(&str, SNorm)] = &[
    ("max", SNorm::Max),
    ("probor", SNorm::ProbSum),
    ("algebraic_sum", SNorm::ProbSum),
    ("bounded_sum", SNorm::BoundedSum),
    ("einstein_sum", SNorm::EinsteinSum),
    ("hamacher_sum", SNorm::HamacherSum),
    ("drastic_sum", SNorm::DrasticSum),
];
/// `ImpMethod` names.
const IMPLICATIONS: &[(&str, Implication)] = &[
    ("min", Implication::Min),
    ("prod", Implication::Prod),
    ("algebraic_product", Implication::Prod),
    ("bounded_difference", Implication::Lukasiewicz),
    ("einstein_product", Implication::Einstein),
    ("hamacher_product", Implication::Hamacher),
    ("drastic_product", Implication::Drastic),
];
/// `AggMethod` names.
const AGGREGATIONS: &[(&str, Aggregation)] = &[
    ("max", Aggregation::Max),
    ("sum", Aggregation::Sum),
    ("probor", Aggregation::ProbSum),
    ("algebraic_sum", Aggregation::ProbSum),
    ("bounded_sum", Aggregation::BoundedSum),
    ("einstein_sum", Aggregation::EinsteinSum),
    ("hamacher_sum", Aggregation::HamacherSum),
    ("drastic_sum", Aggregation::DrasticSum),
];
/// `DefuzzMethod` names.
const DEFUZZIFIERS: &[(&str, Defuzzifier)] = &[
    ("centroid", Defuzzifier::Centroid),
    ("bisector", Defuzzifier::Bisector),
    ("mom", Defuzzifier::MeanOfMaximum),
    ("som", Defuzzifier::SmallestOfMaximum),
    ("lom", Defuzzifier::LargestOfMaximum),
    ("wtaver", Defuzzifier::WeightedAverage),
    ("wtsum", Defuzzifier::WeightedSum),
];
