//! The typed intermediate representation every consumer works on: ids, not strings.

use crate::span::Span;

macro_rules! declare_id {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub struct $name(pub u32);

        impl $name {
            /// The id as an index into its owner's vector.
            pub fn index(self) -> usize {
                self.0 as usize
            }
        }
    };
}

declare_id!(
    /// An input of a controller: an index into [`Controller::inputs`].
    InputId
);
declare_id!(
    /// An output of a controller: an index into [`Controller::outputs`].
    OutputId
);
declare_id!(
    /// A term of one variable: an index into [`Variable::terms`].
    TermId
);
declare_id!(
    /// A rule of a controller: an index into [`Controller::rules`].
    RuleId
);

/// One fuzzy inference system.
#[derive(Debug, Clone, PartialEq)]
pub struct Controller {
    /// Its name.
    pub name: String,
    /// Where its name was written.
    pub name_span: Span,
    /// Its `///` documentation, one string per line.
    pub doc: Vec<String>,
    /// Input variables in declaration order.
    pub inputs: Vec<Variable>,
    /// Output variables in declaration order.
    pub outputs: Vec<Output>,
    /// The operators of inference.
    pub operators: Operators,
    /// Rules in the order written; table cells row by row, column by column.
    pub rules: Vec<Rule>,
    /// The numbers declared tunable (`in [lo, hi]` after them), in the order written.
    pub tunables: Vec<Tunable>,
    /// The whole `controller { ... }` block.
    pub span: Span,
}

impl Controller {
    /// Whether every output aggregates with `aggregation` (its own or the controller's).
    pub fn aggregates_with(&self, aggregation: Aggregation) -> bool {
        self.outputs
            .iter()
            .all(|o| o.operators(self.operators).aggregation == aggregation)
    }

    /// Whether an output has `default = hold(v)`: the controller then has state.
    pub fn holds(&self) -> bool {
        self.outputs.iter().any(|o| o.hold)
    }

    /// Whether a rule's condition reads an output (rules chained in fuzzylite's order).
    pub fn reads_outputs(&self) -> bool {
        self.rules.iter().any(|r| r.antecedent.reads_outputs())
    }

    /// The input with this name.
    pub fn input(&self, name: &str) -> Option<InputId> {
        self.inputs
            .iter()
            .position(|v| v.name == name)
            .map(|i| InputId(i as u32))
    }

    /// The output with this name.
    pub fn output(&self, name: &str) -> Option<OutputId> {
        self.outputs
            .iter()
            .position(|o| o.variable.name == name)
            .map(|i| OutputId(i as u32))
    }
}

/// A linguistic variable: a range and named terms.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Its name.
    pub name: String,
    /// Where its name was written.
    pub name_span: Span,
    /// Its `///` documentation.
    pub doc: Vec<String>,
    /// Its universe of discourse `[lo, hi]`.
    pub range: Range,
    /// Its unit, if written.
    pub unit: Option<String>,
    /// Its terms in declaration order.
    pub terms: Vec<Term>,
}

impl Variable {
    /// The term with this name.
    pub fn term(&self, name: &str) -> Option<TermId> {
        self.terms
            .iter()
            .position(|t| t.name == name)
            .map(|i| TermId(i as u32))
    }
}

/// A closed interval `[lo, hi]` with `lo < hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Where `[lo, hi]` was written.
    pub span: Span,
}

impl Range {
    /// `hi - lo`.
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }

    /// `x` clamped to the range (NaN stays NaN).
    pub fn clamp(&self, x: f64) -> f64 {
        // `f64::max` would turn NaN into `lo`; NaN must reach the engine as "no membership".
        if x.is_nan() {
            x
        } else {
            x.max(self.lo).min(self.hi)
        }
    }
}

/// An output variable and how its value is computed.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// The variable.
    pub variable: Variable,
    /// How the aggregated fuzzy set becomes a number.
    pub defuzzifier: Defuzzifier,
    /// The value when no rule fires for this output (with `hold`, until it has had a value).
    pub default: f64,
    /// `default = hold(v)`: where no rule fires, the output keeps the last value it had that is
    /// not NaN (as fuzzylite's `lock-previous` and FCL's `DEFAULT := NC`); `default` before it
    /// has one. Such a controller has state: see [`crate::engine::Memory`].
    pub hold: bool,
    /// Where `defuzzify = ...` was written, if it was.
    pub defuzzifier_span: Option<Span>,
    /// Where `default = ...` was written, if it was.
    pub default_span: Option<Span>,
    /// `resolution = N` or `samples = N`: the aggregated set is sampled at N points instead of
    /// being integrated exactly (area and maximum defuzzifiers; no effect on weighted ones).
    pub resolution: Option<u32>,
    /// Where those N points lie, when `resolution` is set.
    pub grid: Grid,
    /// Whether the value is clamped to the range (the default; `clamp = false` lets a weighted
    /// output leave it, as MATLAB's Sugeno systems and fuzzylite's `lock-range: false` do).
    pub clamp: bool,
    /// `aggregation = ...` in the output's block where it differs from the controller's (as
    /// fuzzylite's outputs and FCL's DEFUZZIFY blocks each have their own); `None`: the
    /// controller's.
    pub aggregation: Option<Aggregation>,
}

impl Output {
    /// The operators this output's conclusions are combined with: the controller's, with
    /// the output's own aggregation where it has one.
    pub fn operators(&self, controller: Operators) -> Operators {
        Operators {
            aggregation: self.aggregation.unwrap_or(controller.aggregation),
            ..controller
        }
    }
}

/// The sample points of an output that is not integrated exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Grid {
    /// `resolution = N`: N cell midpoints `lo + (i + 1/2) h`, `h = (hi - lo) / N`, each cell
    /// taken as constant (fuzzylite's grid).
    #[default]
    Midpoints,
    /// `samples = N`: N points `lo + i h`, `h = (hi - lo) / (N - 1)`, both ends included,
    /// integrated by the trapezoid rule; the maxima are all samples equal to the largest
    /// (MATLAB's and Octave's grid, 101 points by default there).
    Endpoints,
}

/// A named membership function.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// Its name.
    pub name: String,
    /// Where its name was written.
    pub name_span: Span,
    /// Its `///` documentation.
    pub doc: Vec<String>,
    /// Its membership function.
    pub shape: Shape,
    /// Where `shape(args)` was written.
    pub shape_span: Span,
}

/// A membership function (or, for Sugeno outputs, a value function).
///
/// Parameter names and order follow fuzzylite where it has the shape.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// `triangle(a, b, c)`: 0 at `a`, 1 at `b`, 0 at `c`.
    Triangle {
        /// Left foot.
        a: f64,
        /// Peak.
        b: f64,
        /// Right foot.
        c: f64,
    },
    /// `trapezoid(a, b, c, d)`: 0 at `a`, 1 on `[b, c]`, 0 at `d`.
    Trapezoid {
        /// Left foot.
        a: f64,
        /// Left shoulder.
        b: f64,
        /// Right shoulder.
        c: f64,
        /// Right foot.
        d: f64,
    },
    /// `rectangle(start, end)`: 1 on `[start, end]`, 0 elsewhere.
    Rectangle {
        /// Left edge.
        start: f64,
        /// Right edge.
        end: f64,
    },
    /// `ramp(start, end)`: 0 at and beyond `start`, 1 at and beyond `end` (either direction).
    Ramp {
        /// Where the membership is 0.
        start: f64,
        /// Where the membership is 1.
        end: f64,
    },
    /// `points((x, y), ...)`: linear between vertices, constant beyond the ends.
    Points(Vec<(f64, f64)>),
    /// `gauss(mean, sigma)`: `exp(-(x - mean)^2 / (2 sigma^2))`.
    Gauss {
        /// Centre.
        mean: f64,
        /// Standard deviation.
        sigma: f64,
    },
    /// `gauss2(mean1, sigma1, mean2, sigma2)`: a left and a right Gaussian flank, 1 in between.
    Gauss2 {
        /// Centre of the left flank.
        mean1: f64,
        /// Width of the left flank.
        sigma1: f64,
        /// Centre of the right flank.
        mean2: f64,
        /// Width of the right flank.
        sigma2: f64,
    },
    /// `bell(center, width, slope)`: `1 / (1 + |(x - center) / width|^(2 slope))`.
    Bell {
        /// Centre.
        center: f64,
        /// Half width at membership 0.5.
        width: f64,
        /// Steepness of the flanks.
        slope: f64,
    },
    /// `sigmoid(inflection, slope)`: `1 / (1 + exp(-slope (x - inflection)))`.
    Sigmoid {
        /// Where the membership is 0.5.
        inflection: f64,
        /// Steepness; negative for a falling sigmoid.
        slope: f64,
    },
    /// `dsigmoid(left, rising, falling, right)`: `|sigmoid(left, rising) - sigmoid(right, falling)|`.
    DSigmoid {
        /// Inflection of the first sigmoid.
        left: f64,
        /// Slope of the first sigmoid.
        rising: f64,
        /// Slope of the second sigmoid.
        falling: f64,
        /// Inflection of the second sigmoid.
        right: f64,
    },
    /// `psigmoid(left, rising, falling, right)`: `sigmoid(left, rising) * sigmoid(right, falling)`.
    PSigmoid {
        /// Inflection of the first sigmoid.
        left: f64,
        /// Slope of the first sigmoid.
        rising: f64,
        /// Slope of the second sigmoid.
        falling: f64,
        /// Inflection of the second sigmoid.
        right: f64,
    },
    /// `s(start, end)`: a smooth quadratic step from 0 at `start` to 1 at `end`.
    S {
        /// Where the membership leaves 0.
        start: f64,
        /// Where the membership reaches 1.
        end: f64,
    },
    /// `z(start, end)`: a smooth quadratic step from 1 at `start` to 0 at `end`.
    Z {
        /// Where the membership leaves 1.
        start: f64,
        /// Where the membership reaches 0.
        end: f64,
    },
    /// `pi(a, b, c, d)`: `s(a, b)` rising, 1 on `[b, c]`, `z(c, d)` falling.
    Pi {
        /// Left foot.
        a: f64,
        /// Left shoulder.
        b: f64,
        /// Right shoulder.
        c: f64,
        /// Right foot.
        d: f64,
    },
    /// `concave(inflection, end)`: fuzzylite's hyperbolic step, 1 beyond `end`, 0.5 at `inflection`.
    Concave {
        /// Where the membership is 0.5.
        inflection: f64,
        /// Where the membership reaches 1 (rising when `inflection < end`).
        end: f64,
    },
    /// `cosine(center, width)`: a raised cosine, 1 at `center`, 0 beyond `width / 2` from it.
    Cosine {
        /// The peak.
        center: f64,
        /// The support's width.
        width: f64,
    },
    /// `spike(center, width)`: `exp(-|10 (x - center) / width|)`.
    Spike {
        /// The peak.
        center: f64,
        /// A tenth of the decay length.
        width: f64,
    },
    /// `arc(start, end)`: a quarter circle (scaled to the width) from 0 at `start` to 1 at
    /// `end`, centred at `end`; 1 beyond `end`, 0 beyond `start` (pyfuzzylite 8's `Arc`).
    Arc {
        /// Where the membership is 0.
        start: f64,
        /// Where it reaches 1.
        end: f64,
    },
    /// `semiellipse(start, end)`: a half ellipse over `[start, end]`, 1 at the middle (pyfuzzylite
    /// 8's `SemiEllipse`).
    SemiEllipse {
        /// Left end (membership 0).
        start: f64,
        /// Right end (membership 0).
        end: f64,
    },
    /// `function("...")`: a formula (fuzzylite's `Function`). On an input or an area-defuzzified
    /// output, a membership function of `x`; on a weighted output, a value computed from the
    /// inputs and the outputs declared before it.
    Function(Box<crate::formula::Formula<crate::formula::Operand>>),
    /// `singleton(x)`: 1 at exactly `x`, 0 elsewhere; a Sugeno output value `x`.
    Singleton {
        /// The one point of the set.
        x: f64,
    },
    /// `constant(v)`: a Sugeno output value.
    Constant {
        /// The value.
        value: f64,
    },
    /// `linear(c1 * in1 + ... + c0)`: a Sugeno output that is affine in the inputs.
    Linear {
        /// One coefficient per input, indexed by [`InputId`].
        coefficients: Vec<f64>,
        /// The constant term.
        constant: f64,
    },
}

impl Shape {
    /// Whether the membership function is piecewise linear (integrable in closed form).
    pub fn is_piecewise_linear(&self) -> bool {
        matches!(
            self,
            Shape::Triangle { .. }
                | Shape::Trapezoid { .. }
                | Shape::Rectangle { .. }
                | Shape::Ramp { .. }
                | Shape::Points(_)
        )
    }

    /// Whether this is a Sugeno value function (`constant` or `linear`).
    pub fn is_sugeno(&self) -> bool {
        matches!(self, Shape::Constant { .. } | Shape::Linear { .. })
    }

    /// The shape's keyword in `.fz` text.
    pub fn keyword(&self) -> &'static str {
        match self {
            Shape::Triangle { .. } => "triangle",
            Shape::Trapezoid { .. } => "trapezoid",
            Shape::Rectangle { .. } => "rectangle",
            Shape::Ramp { .. } => "ramp",
            Shape::Points(_) => "points",
            Shape::Gauss { .. } => "gauss",
            Shape::Gauss2 { .. } => "gauss2",
            Shape::Bell { .. } => "bell",
            Shape::Sigmoid { .. } => "sigmoid",
            Shape::DSigmoid { .. } => "dsigmoid",
            Shape::PSigmoid { .. } => "psigmoid",
            Shape::S { .. } => "s",
            Shape::Z { .. } => "z",
            Shape::Pi { .. } => "pi",
            Shape::Concave { .. } => "concave",
            Shape::Cosine { .. } => "cosine",
            Shape::Spike { .. } => "spike",
            Shape::Arc { .. } => "arc",
            Shape::SemiEllipse { .. } => "semiellipse",
            Shape::Function(_) => "function",
            Shape::Singleton { .. } => "singleton",
            Shape::Constant { .. } => "constant",
            Shape::Linear { .. } => "linear",
        }
    }
}

/// Conjunction operators (t-norms), set with `and = ...`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TNorm {
    /// `min`: the minimum (default).
    #[default]
    Min,
    /// `prod`: the algebraic product.
    Prod,
    /// `lukasiewicz`: `max(0, a + b - 1)`.
    Lukasiewicz,
    /// `drastic`: `a` if `b == 1`, `b` if `a == 1`, else 0.
    Drastic,
    /// `einstein`: `ab / (2 - (a + b - ab))`.
    Einstein,
    /// `hamacher`: `ab / (a + b - ab)`, 0 when both are 0.
    Hamacher,
    /// `nilpotent`: `min(a, b)` if `a + b > 1`, else 0.
    Nilpotent,
}

impl TNorm {
    /// Every t-norm, in declaration order.
    pub const ALL: [TNorm; 7] = [
        TNorm::Min,
        TNorm::Prod,
        TNorm::Lukasiewicz,
        TNorm::Drastic,
        TNorm::Einstein,
        TNorm::Hamacher,
        TNorm::Nilpotent,
    ];
}

/// Disjunction operators (s-norms), set with `or = ...`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SNorm {
    /// `max`: the maximum (default).
    #[default]
    Max,
    /// `probsum`: `a + b - ab`.
    ProbSum,
    /// `bounded_sum`: `min(1, a + b)`.
    BoundedSum,
    /// `drastic_sum`: `a` if `b == 0`, `b` if `a == 0`, else 1.
    DrasticSum,
    /// `einstein_sum`: `(a + b) / (1 + ab)`.
    EinsteinSum,
    /// `hamacher_sum`: `(a + b - 2ab) / (1 - ab)`, 1 when both are 1.
    HamacherSum,
    /// `nilpotent_max`: `max(a, b)` if `a + b < 1`, else 1.
    NilpotentMax,
}

impl SNorm {
    /// Every s-norm, in declaration order.
    pub const ALL: [SNorm; 7] = [
        SNorm::Max,
        SNorm::ProbSum,
        SNorm::BoundedSum,
        SNorm::DrasticSum,
        SNorm::EinsteinSum,
        SNorm::HamacherSum,
        SNorm::NilpotentMax,
    ];
}

/// How a rule's activation shapes its output term, set with `implication = ...`: any t-norm
/// of the activation and the term's membership.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Implication {
    /// `min`: clip the term at the activation (Mamdani; default).
    #[default]
    Min,
    /// `prod`: scale the term by the activation (Larsen).
    Prod,
    /// `lukasiewicz`: `max(0, d + m - 1)`.
    Lukasiewicz,
    /// `drastic`: the drastic product of activation and membership.
    Drastic,
    /// `einstein`: the Einstein product.
    Einstein,
    /// `hamacher`: the Hamacher product.
    Hamacher,
    /// `nilpotent`: the nilpotent minimum.
    Nilpotent,
}

impl Implication {
    /// The t-norm it applies to (activation, membership).
    pub fn tnorm(self) -> TNorm {
        match self {
            Implication::Min => TNorm::Min,
            Implication::Prod => TNorm::Prod,
            Implication::Lukasiewicz => TNorm::Lukasiewicz,
            Implication::Drastic => TNorm::Drastic,
            Implication::Einstein => TNorm::Einstein,
            Implication::Hamacher => TNorm::Hamacher,
            Implication::Nilpotent => TNorm::Nilpotent,
        }
    }

    /// Whether an implied piecewise-linear term stays piecewise linear (`min`, `prod`), so that
    /// the engine integrates it in closed form and the code generator compiles it exactly.
    pub fn is_closed_form(self) -> bool {
        matches!(self, Implication::Min | Implication::Prod)
    }
}

/// How the implied sets of one output combine, set with `aggregation = ...`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Aggregation {
    /// `max`: the maximum (default).
    #[default]
    Max,
    /// `sum`: the plain sum (may exceed 1).
    Sum,
    /// `probsum`: `a + b - ab`.
    ProbSum,
    /// `bounded_sum`: `min(1, a + b)`.
    BoundedSum,
    /// `drastic_sum`: the drastic sum.
    DrasticSum,
    /// `einstein_sum`: the Einstein sum.
    EinsteinSum,
    /// `hamacher_sum`: the Hamacher sum.
    HamacherSum,
    /// `nilpotent_max`: the nilpotent maximum.
    NilpotentMax,
}

impl Aggregation {
    /// Whether the engine integrates the aggregate of piecewise-linear sets in closed form.
    pub fn is_closed_form(self) -> bool {
        matches!(
            self,
            Aggregation::Max | Aggregation::Sum | Aggregation::ProbSum | Aggregation::BoundedSum
        )
    }
}

/// How an output's fuzzy result becomes a number, set with `defuzzify = ...`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Defuzzifier {
    /// `centroid`: the centre of area (default).
    #[default]
    Centroid,
    /// `bisector`: the point splitting the area in half (the smallest such point).
    Bisector,
    /// `mom`: the midpoint of the smallest and largest maximiser.
    MeanOfMaximum,
    /// `som`: the smallest maximiser.
    SmallestOfMaximum,
    /// `lom`: the largest maximiser.
    LargestOfMaximum,
    /// `weighted_average`: Sugeno `sum(w z) / sum(w)`.
    WeightedAverage,
    /// `weighted_sum`: Sugeno `sum(w z)`.
    WeightedSum,
}

impl Defuzzifier {
    /// Whether it works on term values (Sugeno) rather than on the aggregated set's area.
    pub fn is_weighted(self) -> bool {
        matches!(
            self,
            Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum
        )
    }
}

/// The operators of one controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Operators {
    /// Conjunction.
    pub and: TNorm,
    /// Disjunction.
    pub or: SNorm,
    /// Implication.
    pub implication: Implication,
    /// Aggregation.
    pub aggregation: Aggregation,
}

/// A hedge applied to a term's membership degree.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Hedge {
    /// `not`: `1 - m`.
    Not,
    /// `very`: `m^2`.
    Very,
    /// `somewhat`: `sqrt(m)`.
    Somewhat,
    /// `extremely`: fuzzylite's contrast intensifier, `2m^2` below 0.5, `1 - 2(1 - m)^2` above.
    Extremely,
    /// `seldom`: fuzzylite's contrast diminisher, `sqrt(m / 2)` up to 0.5, `1 - sqrt((1 - m) / 2)`
    /// above (the inverse of `extremely`).
    Seldom,
    /// `power(p)`: `m^p` for a finite `p > 0` (the Octave toolkit's hedges: `.3` is `m^3`).
    Power(f64),
}

/// An antecedent.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// `input is [hedges] term`.
    Is {
        /// The input.
        input: InputId,
        /// Hedges outermost first, as written: `not very t` is `[Not, Very]`.
        hedges: Vec<Hedge>,
        /// The term of that input.
        term: TermId,
        /// Where the proposition was written.
        span: Span,
    },
    /// `output is [hedges] term` in a condition: the degree to which the rules before this one
    /// concluded that term (their activations aggregated with the controller's aggregation),
    /// 0 when none did. This is fuzzylite's order: rules fire one after another, and a rule
    /// reads what the rules above it have concluded so far.
    Concluded {
        /// The output read.
        output: OutputId,
        /// Hedges outermost first, as for an input.
        hedges: Vec<Hedge>,
        /// The term of that output.
        term: TermId,
        /// Where the proposition was written.
        span: Span,
    },
    /// Conjunction of two or more operands, folded left with the controller's t-norm.
    And(Vec<Expr>, Span),
    /// Disjunction of two or more operands, folded left with the controller's s-norm.
    Or(Vec<Expr>, Span),
    /// `not (...)`: `1 - value`.
    Not(Box<Expr>, Span),
}

impl Expr {
    /// Where the expression was written.
    pub fn span(&self) -> Span {
        match self {
            Expr::Is { span, .. }
            | Expr::Concluded { span, .. }
            | Expr::And(_, span)
            | Expr::Or(_, span)
            | Expr::Not(_, span) => *span,
        }
    }

    /// Whether the condition reads an output (an [`Expr::Concluded`] anywhere in it).
    pub fn reads_outputs(&self) -> bool {
        match self {
            Expr::Is { .. } => false,
            Expr::Concluded { .. } => true,
            Expr::And(items, _) | Expr::Or(items, _) => items.iter().any(Expr::reads_outputs),
            Expr::Not(inner, _) => inner.reads_outputs(),
        }
    }
}

/// `output is [hedges] term with weight`.
#[derive(Debug, Clone, PartialEq)]
pub struct Consequent {
    /// The output.
    pub output: OutputId,
    /// Hedges on the activation (firing strength times weight), outermost first as written:
    /// `very somewhat t` takes the square root first (fuzzylite's hedged conclusions).
    pub hedges: Vec<Hedge>,
    /// The term of that output.
    pub term: TermId,
    /// The weight in `[0, 1]` (1 unless written).
    pub weight: f64,
    /// Where it was written.
    pub span: Span,
}

/// Where a rule came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RuleOrigin {
    /// Written as `if ... then ...`.
    Written,
    /// A cell of a `table` block.
    Table {
        /// The whole table.
        table: Span,
    },
}

/// One if-then rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// Its `///` documentation.
    pub doc: Vec<String>,
    /// The condition.
    pub antecedent: Expr,
    /// The conclusions.
    pub consequents: Vec<Consequent>,
    /// The rule's text, or the table cell it came from.
    pub span: Span,
    /// Written or from a table.
    pub origin: RuleOrigin,
}

/// A number of the controller that a tuner may move: `0.2 in [0.1, 0.4]` in the text, and
/// with `as NAME` every place that names it (`NAME`, `-NAME`).
#[derive(Debug, Clone, PartialEq)]
pub struct Tunable {
    /// A Rust-field-like name, unique in the controller: the `as NAME` written, or one made
    /// from the place (`ez_near_b`, `rule3_thrust_weight`).
    pub name: String,
    /// Whether the file names it (`as NAME`).
    pub named: bool,
    /// The places that hold it, the declaration first; each holds the value or its negation.
    pub sites: Vec<Placement>,
    /// The lowest value it may take.
    pub lo: f64,
    /// The highest value it may take.
    pub hi: f64,
    /// Where its number was written (the literal, without a `-` operator before it).
    pub span: Span,
    /// Where `in [lo, hi]` (and `as NAME`) was written.
    pub bounds_span: Span,
}

/// One place of a tunable number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Placement {
    /// Which number of the IR.
    pub site: Site,
    /// Whether it holds the negation (`- 2 in [1, 3] * x` is the coefficient -2 of the
    /// number 2; `-k` refers to the negation of `k`).
    pub negated: bool,
}

/// Where a tunable number lives in the IR.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Site {
    /// A parameter of an input term's shape.
    Input {
        /// The input.
        variable: InputId,
        /// Its term.
        term: TermId,
        /// The parameter's index in [`Shape::parameters`].
        slot: usize,
    },
    /// A parameter of an output term's shape (a singleton's value, a `linear` coefficient).
    Output {
        /// The output.
        variable: OutputId,
        /// Its term.
        term: TermId,
        /// The parameter's index in [`Shape::parameters`].
        slot: usize,
    },
    /// A conclusion's weight.
    Weight {
        /// The rule.
        rule: RuleId,
        /// The conclusion's index in the rule.
        consequent: usize,
    },
}
