//! The syntax tree of a `.fz` file, as written, with a span on every node.

use crate::span::Span;

/// A name and where it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Name {
    /// The name's text.
    pub text: String,
    /// Where it was written.
    pub span: Span,
}

/// A number literal and where it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Number {
    /// The literal's value.
    pub value: f64,
    /// Where it was written.
    pub span: Span,
    /// `in [lo, hi]` after it: the interval a tuner may move it in (shape parameters and
    /// weights only). Boxed, as the rest: most numbers have neither.
    pub bounds: Option<Box<Bounds>>,
    /// When a tunable number's name stands in place of the literal (`k`, `-k`): the name. The
    /// value is NaN until lowering resolves it.
    pub reference: Option<Box<Reference>>,
}

impl Number {
    /// A number with no tuning bounds.
    pub fn plain(value: f64, span: Span) -> Number {
        Number {
            value,
            span,
            bounds: None,
            reference: None,
        }
    }
}

/// `NAME` or `-NAME` where a number goes: the tunable number declared `... as NAME`.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// The name.
    pub name: Name,
    /// Whether it is written `-NAME`.
    pub negated: bool,
}

/// `in [lo, hi]` after a number: a tunable number's interval, as written.
#[derive(Debug, Clone, PartialEq)]
pub struct Bounds {
    /// The lowest value a tuner may give the number.
    pub lo: f64,
    /// The highest value a tuner may give the number.
    pub hi: f64,
    /// Where the first end was written (in a sum, before a `-` is folded into `lo` and `hi`).
    pub lo_span: Span,
    /// Where the second end was written.
    pub hi_span: Span,
    /// `as NAME` after it, if written.
    pub name: Option<Name>,
    /// The `in [lo, hi]` text (and `as NAME`).
    pub span: Span,
}

/// A whole file.
#[derive(Debug, Clone, PartialEq)]
pub struct File {
    /// The controllers in the order written.
    pub controllers: Vec<Controller>,
}

/// `controller NAME { ... }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Controller {
    /// The `///` lines before it.
    pub doc: Vec<String>,
    /// Its name.
    pub name: Name,
    /// Its items in the order written.
    pub items: Vec<Item>,
    /// The whole block.
    pub span: Span,
}

/// Something inside a controller.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// An `input` or `output` block.
    Variable(Variable),
    /// A `key = value` setting.
    Setting(Setting),
    /// A rule written in a `rules` block.
    Rule(Rule),
    /// A `table` block.
    Table(Table),
}

/// Whether a variable is an input or an output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarKind {
    /// `input`.
    Input,
    /// `output`.
    Output,
}

/// `input NAME in [lo, hi] UNIT { ... }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// The `///` lines before it.
    pub doc: Vec<String>,
    /// Input or output.
    pub kind: VarKind,
    /// Its name.
    pub name: Name,
    /// Lower end of the range.
    pub lo: Number,
    /// Upper end of the range.
    pub hi: Number,
    /// The `[lo, hi]` text.
    pub range_span: Span,
    /// The unit, if written.
    pub unit: Option<Name>,
    /// Its terms.
    pub terms: Vec<Term>,
    /// Settings written inside the block.
    pub settings: Vec<Setting>,
    /// The whole block.
    pub span: Span,
}

/// `NAME = shape(args)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// The `///` lines before it.
    pub doc: Vec<String>,
    /// Its name.
    pub name: Name,
    /// The shape's name, such as `triangle`.
    pub shape: Name,
    /// The arguments.
    pub args: Vec<Arg>,
    /// The whole `shape(args)` call.
    pub call_span: Span,
}

/// One argument of a shape call.
#[derive(Debug, Clone, PartialEq)]
pub enum Arg {
    /// `(x, y)`.
    Point(Number, Number, Span),
    /// A sum of `number` or `number * input` terms; a plain number is a sum of one.
    Sum(Vec<SumTerm>, Span),
    /// A quoted formula (`function("sin(x) / x")`): the text between the quotes, and where
    /// the whole argument is, quotes included.
    Text(String, Span),
}

impl Arg {
    /// Where the argument was written.
    pub fn span(&self) -> Span {
        match self {
            Arg::Point(_, _, span) | Arg::Sum(_, span) | Arg::Text(_, span) => *span,
        }
    }
}

/// `c` or `c * input` inside a sum; the sign of a `-` before it is folded into `coefficient`.
#[derive(Debug, Clone, PartialEq)]
pub struct SumTerm {
    /// The coefficient (or constant).
    pub coefficient: f64,
    /// Where the coefficient's number was written (without a `-` before the term).
    pub number_span: Span,
    /// Its tuning bounds, as written: for the number written, not for `coefficient` when a
    /// `-` comes before the term.
    pub bounds: Option<Box<Bounds>>,
    /// Whether a `-` before a bounded or referring term negated the number written (and its
    /// bounds); false for a plain literal, where the formatter may rewrite `- -1` as `+ 1` and
    /// the sign is all in `coefficient`.
    pub negated: bool,
    /// When the coefficient is a tunable number's name: the name (its own `-` in `negated`).
    pub reference: Option<Box<Reference>>,
    /// The input it multiplies, if any.
    pub variable: Option<Name>,
    /// Where it was written.
    pub span: Span,
}

/// The value side of a setting.
#[derive(Debug, Clone, PartialEq)]
pub enum SettingValue {
    /// A name such as `min` or `centroid`.
    Name(Name),
    /// A number such as the `0` of `default = 0`.
    Number(Number),
    /// `hold(v)` of `default = hold(v)`: the output keeps its last value where no rule fires,
    /// `v` (a number or `nan`) before it has one.
    Hold {
        /// The value before there is a last one.
        initial: Box<SettingValue>,
        /// `hold(...)` as written.
        span: Span,
    },
}

/// `key = value`.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The key: `and`, `or`, `implication`, `aggregation`, `defuzzify` or `default`.
    pub key: Name,
    /// The value.
    pub value: SettingValue,
    /// The whole setting.
    pub span: Span,
}

/// A hedge word in a proposition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HedgeWord {
    /// `not`.
    Not,
    /// `very`.
    Very,
    /// `somewhat`.
    Somewhat,
    /// `extremely`.
    Extremely,
    /// `seldom`.
    Seldom,
    /// `power(p)`, with the exponent as written.
    Power(f64),
}

/// An antecedent expression.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// `INPUT is [hedges] TERM`.
    Is {
        /// The input.
        variable: Name,
        /// Hedges in the order written (the first applies last).
        hedges: Vec<(HedgeWord, Span)>,
        /// The term.
        term: Name,
        /// The whole proposition.
        span: Span,
    },
    /// Operands joined by `and`.
    And(Vec<Expr>, Span),
    /// Operands joined by `or`.
    Or(Vec<Expr>, Span),
    /// `not ( ... )`.
    Not(Box<Expr>, Span),
}

impl Expr {
    /// Where the expression was written.
    pub fn span(&self) -> Span {
        match self {
            Expr::Is { span, .. } | Expr::And(_, span) | Expr::Or(_, span) | Expr::Not(_, span) => {
                *span
            }
        }
    }
}

/// `OUTPUT is [hedges] TERM [with W]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Consequent {
    /// The output.
    pub variable: Name,
    /// Hedges on the activation, in the order written (the first applies last).
    pub hedges: Vec<(HedgeWord, Span)>,
    /// The term.
    pub term: Name,
    /// The weight, if written.
    pub weight: Option<Number>,
    /// The whole consequent.
    pub span: Span,
}

/// `if ... then ...`.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// The `///` lines before it.
    pub doc: Vec<String>,
    /// The condition.
    pub antecedent: Expr,
    /// The conclusions.
    pub consequents: Vec<Consequent>,
    /// The whole rule.
    pub span: Span,
}

/// One cell of a rule table.
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// An output term.
    Term(Name),
    /// `-`: no rule.
    Empty(Span),
}

/// One row of a rule table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The term of the row input.
    pub label: Name,
    /// The cells, one per column.
    pub cells: Vec<Cell>,
    /// The whole row.
    pub span: Span,
}

/// `table OUTPUT(ROW_INPUT, COLUMN_INPUT) { ... }`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The `///` lines before it.
    pub doc: Vec<String>,
    /// The output the cells name terms of.
    pub output: Name,
    /// The input whose terms label the rows.
    pub row_input: Name,
    /// The input whose terms label the columns.
    pub column_input: Name,
    /// The column labels.
    pub columns: Vec<Name>,
    /// The rows.
    pub rows: Vec<Row>,
    /// The whole table.
    pub span: Span,
}
