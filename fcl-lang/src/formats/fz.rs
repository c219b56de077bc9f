//! The IR written as `.fz` text: any controller, imported or not, saved in our language.
//!
//! Every setting is written out (operators, each output's `defuzzify`, `default` and
//! `resolution`), rules are written one per line (table cells as the rules they stand for),
//! and numbers use Rust's shortest round-trip form, so that compiling the text gives back the
//! same IR up to spans, rule origins and the settings' written-or-implicit status.

use std::fmt::Write as _;

use crate::ir::*;

/// The `.fz` text of one controller, in `fuzzc fmt`'s layout.
pub fn write(controller: &Controller) -> String {
    let text = unformatted(controller);
    // The text is the writer's own and parses; were it not to, it is still the controller.
    crate::format::format(&crate::span::SourceFile::new("written.fz", text.as_str()))
        .unwrap_or(text)
}

/// The `.fz` text of one controller, one item a line, before the formatter aligns it.
fn unformatted(controller: &Controller) -> String {
    let mut out = String::new();
    doc(&mut out, "", &controller.doc);
    let _ = writeln!(out, "controller {} {{", controller.name);
    let tunable = |wanted: Site| tuned_at(controller, wanted);
    for (i, v) in controller.inputs.iter().enumerate() {
        let variable_id = InputId(i as u32);
        let bounds = |term, slot| {
            tunable(Site::Input {
                variable: variable_id,
                term,
                slot,
            })
        };
        variable(&mut out, "input", v, controller, &[], &bounds);
    }
    for (i, o) in controller.outputs.iter().enumerate() {
        let mut settings = vec![format!("defuzzify = {}", defuzzifier(o.defuzzifier)), {
            let value = match o.default.is_nan() {
                true => "nan".to_string(),
                false => number(o.default),
            };
            match o.hold {
                true => format!("default = hold({value})"),
                false => format!("default = {value}"),
            }
        }];
        match (o.resolution, o.grid) {
            (Some(n), crate::ir::Grid::Midpoints) => settings.push(format!("resolution = {n}")),
            (Some(n), crate::ir::Grid::Endpoints) => settings.push(format!("samples = {n}")),
            (None, _) => {}
        }
        if !o.clamp {
            settings.push("clamp = false".to_string());
        }
        if let Some(a) = o.aggregation {
            settings.push(format!("aggregation = {}", aggregation(a)));
        }
        let variable_id = OutputId(i as u32);
        let bounds = |term, slot| {
            tunable(Site::Output {
                variable: variable_id,
                term,
                slot,
            })
        };
        variable(
            &mut out,
            "output",
            &o.variable,
            controller,
            &settings,
            &bounds,
        );
    }
    let ops = controller.operators;
    let _ = writeln!(
        out,
        "    and = {}  or = {}  implication = {}  aggregation = {}",
        tnorm(ops.and),
        snorm(ops.or),
        implication(ops.implication),
        aggregation(ops.aggregation)
    );
    if !controller.rules.is_empty() {
        out.push_str("\n    rules {\n");
        for (k, r) in controller.rules.iter().enumerate() {
            doc(&mut out, "        ", &r.doc);
            let weight_bounds = |consequent| {
                tunable(Site::Weight {
                    rule: RuleId(k as u32),
                    consequent,
                })
            };
            for line in rule(controller, r, &weight_bounds) {
                let _ = writeln!(out, "        {line}");
            }
        }
        out.push_str("    }\n");
    }
    out.push_str("}\n");
    out
}

/// Every controller, separated by a blank line.
pub fn write_all(controllers: &[Controller]) -> String {
    controllers.iter().map(write).collect::<Vec<_>>().join("\n")
}

fn doc(out: &mut String, indent: &str, lines: &[String]) {
    for line in super::doc_lines(lines) {
        // The parser drops one blank after `///` and trailing blanks.
        let sep = if line.is_empty() { "" } else { " " };
        let _ = writeln!(out, "{indent}///{sep}{line}");
    }
}

/// How a tunable place is written.
#[derive(Debug, Clone)]
enum Tuned {
    /// `NUMBER in [lo, hi]` (`as NAME`); `negated`: the place holds the number's negation
    /// (a sum term after ` - `).
    Declared {
        lo: f64,
        hi: f64,
        name: Option<String>,
        negated: bool,
    },
    /// `NAME`, or `-NAME` when `negated`.
    Reference { name: String, negated: bool },
}

impl Tuned {
    /// Whether the place holds the negation of the tunable number.
    fn negated(&self) -> bool {
        match self {
            Tuned::Declared { negated, .. } | Tuned::Reference { negated, .. } => *negated,
        }
    }

    /// The text for the number `written` (the tunable number itself, not the negation).
    fn text(&self, written: f64) -> String {
        match self {
            Tuned::Declared { lo, hi, name, .. } => {
                let named = name.as_ref().map_or(String::new(), |n| format!(" as {n}"));
                format!(
                    "{} in [{}, {}]{named}",
                    number(written),
                    number(*lo),
                    number(*hi)
                )
            }
            Tuned::Reference { name, .. } => name.clone(),
        }
    }
}

/// How the place `wanted` is written, if a tunable number is there.
fn tuned_at(c: &Controller, wanted: Site) -> Option<Tuned> {
    c.tunables.iter().find_map(|t| {
        let k = t.sites.iter().position(|p| p.site == wanted)?;
        let negated = t.sites[k].negated;
        Some(match k {
            0 => Tuned::Declared {
                lo: t.lo,
                hi: t.hi,
                name: t.named.then(|| t.name.clone()),
                negated,
            },
            _ => Tuned::Reference {
                name: t.name.clone(),
                negated,
            },
        })
    })
}

/// The tuning bounds of a term's parameter slot, if it is tunable.
type TermBounds<'a> = &'a dyn Fn(TermId, usize) -> Option<Tuned>;

fn variable(
    out: &mut String,
    kind: &str,
    v: &Variable,
    controller: &Controller,
    settings: &[String],
    bounds: TermBounds<'_>,
) {
    doc(out, "    ", &v.doc);
    let unit = v.unit.as_ref().map_or(String::new(), |u| format!(" {u}"));
    let _ = writeln!(
        out,
        "    {kind} {} in [{}, {}]{unit} {{",
        v.name,
        number(v.range.lo),
        number(v.range.hi)
    );
    for (id, t) in v.terms.iter().enumerate() {
        doc(out, "        ", &t.doc);
        let shape = shape_text_with(&t.shape, controller, &|slot| {
            bounds(TermId(id as u32), slot)
        });
        let _ = writeln!(out, "        {} = {shape}", t.name);
    }
    for s in settings {
        let _ = writeln!(out, "        {s}");
    }
    out.push_str("    }\n");
}

/// A shape call of a term of `controller` as `.fz` text, such as `triangle(0, 0.5, 1)`.
pub fn shape_text(shape: &Shape, controller: &Controller) -> String {
    shape_text_with(shape, controller, &|_| None)
}

/// A formula's text with the controller's names (`x` for a membership's argument).
pub fn formula_text(
    f: &crate::formula::Formula<crate::formula::Operand>,
    controller: &Controller,
) -> String {
    use crate::formula::Operand;
    f.text(&|op: &Operand| match *op {
        Operand::X => "x".to_string(),
        Operand::Input(i) => controller.inputs[i.index()].name.clone(),
        Operand::Output(k) => controller.outputs[k.index()].variable.name.clone(),
    })
}

/// How a parameter slot is written, if it is tunable.
type SlotBounds<'a> = &'a dyn Fn(usize) -> Option<Tuned>;

/// [`shape_text`] with the tunable numbers written as declared (`in [lo, hi]`, `as NAME`) or
/// by name.
fn shape_text_with(shape: &Shape, controller: &Controller, bounds: SlotBounds<'_>) -> String {
    let input_names: Vec<&str> = controller.inputs.iter().map(|v| v.name.as_str()).collect();
    let param = |slot: usize, value: f64| match bounds(slot) {
        // A shape parameter has no operator before it: a `-` is the reference's own.
        Some(t @ Tuned::Reference { negated: true, .. }) => format!("-{}", t.text(-value)),
        Some(t) => t.text(value),
        None => number(value),
    };
    let args = match shape {
        Shape::Points(p) => p
            .iter()
            .enumerate()
            .map(|(k, (x, y))| format!("({}, {})", param(2 * k, *x), param(2 * k + 1, *y)))
            .collect::<Vec<_>>()
            .join(", "),
        Shape::Linear {
            coefficients,
            constant,
        } => linear(coefficients, *constant, &input_names, bounds),
        Shape::Function(f) => format!("\"{}\"", formula_text(f, controller)),
        other => other
            .parameters()
            .iter()
            .enumerate()
            .map(|(slot, v)| param(slot, *v))
            .collect::<Vec<_>>()
            .join(", "),
    };
    format!("{}({args})", shape.keyword())
}

fn linear(
    coefficients: &[f64],
    constant: f64,
    input_names: &[&str],
    bounds: SlotBounds<'_>,
) -> String {
    // (slot, value, input name) of each term written, the constant last.
    let mut terms: Vec<(usize, f64, Option<&str>)> = coefficients
        .iter()
        .zip(input_names)
        .enumerate()
        .filter(|(slot, (c, _))| **c != 0.0 || bounds(*slot).is_some())
        .map(|(slot, (c, name))| (slot, *c, Some(*name)))
        .collect();
    let constant_slot = coefficients.len();
    if constant != 0.0 || terms.is_empty() || bounds(constant_slot).is_some() {
        terms.push((constant_slot, constant, None));
    }
    let mut text = String::new();
    for (i, (slot, value, name)) in terms.into_iter().enumerate() {
        match bounds(slot) {
            // A tunable term keeps its operator: `- 2 in [1, 3]` holds the negation of 2, and
            // so does `- k` (or `-k` first).
            Some(tuned) => {
                let negated = tuned.negated();
                let own = if negated { -value } else { value };
                text.push_str(match (i, negated) {
                    (0, true) => "-",
                    (0, false) => "",
                    (_, true) => " - ",
                    (_, false) => " + ",
                });
                text.push_str(&tuned.text(own));
            }
            None => {
                // The first term's sign belongs to its literal; a later negative one is
                // written as its magnitude after ` - `.
                let after_minus = i > 0 && value < 0.0;
                text.push_str(match (i, after_minus) {
                    (0, _) => "",
                    (_, true) => " - ",
                    (_, false) => " + ",
                });
                text.push_str(&number(if after_minus { -value } else { value }));
            }
        }
        if let Some(name) = name {
            text.push_str(" * ");
            text.push_str(name);
        }
    }
    text
}

/// A rule as lines of `.fz` text: one per group of [`super::conclusion_groups`].
fn rule(controller: &Controller, r: &Rule, weight_bounds: SlotBounds<'_>) -> Vec<String> {
    let condition = condition(controller, &r.antecedent, false)
        .unwrap_or_else(|_| unreachable!("`.fz` writes every condition"));
    super::conclusion_groups(r)
        .iter()
        .map(|group| {
            let conclusions: Vec<String> = group
                .iter()
                .map(|q| {
                    let o = &controller.outputs[q.output.index()].variable;
                    let term = &o.terms[q.term.index()].name;
                    let hedged: String = q.hedges.iter().map(|h| hedge_word(*h) + " ").collect();
                    let term = format!("{hedged}{term}");
                    let k = r
                        .consequents
                        .iter()
                        .position(|c| std::ptr::eq(c, *q))
                        .unwrap_or(usize::MAX);
                    match weight_bounds(k) {
                        Some(t @ Tuned::Reference { negated: true, .. }) => {
                            format!("{} is {term} with -{}", o.name, t.text(-q.weight))
                        }
                        Some(t) => format!("{} is {term} with {}", o.name, t.text(q.weight)),
                        None if q.weight == 1.0 => format!("{} is {term}", o.name),
                        None => format!("{} is {term} with {}", o.name, number(q.weight)),
                    }
                })
                .collect();
            format!("if {condition} then {}", conclusions.join(", "))
        })
        .collect()
}

/// A condition as text in the words `.fz` and FLL share (`is`, hedges, `and`, `or`, parentheses).
///
/// Nested groups are parenthesised unless they are `and` inside `or`, so that reading the text
/// builds the same tree. `.fz` writes `not (...)`; with `fll`, FLL has no negated group: `not`
/// around a single proposition becomes its first hedge, and any other is `Err` with its span.
pub fn condition(
    controller: &Controller,
    e: &Expr,
    fll: bool,
) -> Result<String, crate::span::Span> {
    if let Some((v, hedges, term)) = subject(controller, e) {
        return Ok(proposition(v, hedges, term, false));
    }
    Ok(match e {
        Expr::And(items, _) | Expr::Or(items, _) => {
            let is_and = matches!(e, Expr::And(..));
            let mut parts = Vec::with_capacity(items.len());
            for item in items {
                let text = condition(controller, item, fll)?;
                let group = match item {
                    Expr::And(..) => is_and,
                    Expr::Or(..) => true,
                    _ => false,
                };
                parts.push(if group { format!("({text})") } else { text });
            }
            parts.join(if is_and { " and " } else { " or " })
        }
        Expr::Not(inner, span) => match (fll, subject(controller, inner)) {
            (false, _) => format!("not ({})", condition(controller, inner, fll)?),
            (true, Some((v, hedges, term))) => proposition(v, hedges, term, true),
            (true, None) => return Err(*span),
        },
        Expr::Is { .. } | Expr::Concluded { .. } => unreachable!("a proposition, written above"),
    })
}

/// The variable, hedges and term of a proposition on an input or an output; `None` for a group.
fn subject<'c>(c: &'c Controller, e: &'c Expr) -> Option<(&'c Variable, &'c [Hedge], TermId)> {
    match e {
        Expr::Is {
            input,
            hedges,
            term,
            ..
        } => Some((&c.inputs[input.index()], hedges, *term)),
        Expr::Concluded {
            output,
            hedges,
            term,
            ..
        } => Some((&c.outputs[output.index()].variable, hedges, *term)),
        _ => None,
    }
}

fn proposition(v: &Variable, hedges: &[Hedge], term: TermId, negated: bool) -> String {
    let mut words = vec![v.name.clone(), "is".to_string()];
    if negated {
        words.push("not".to_string());
    }
    words.extend(hedges.iter().map(|h| hedge_word(*h)));
    words.push(v.terms[term.index()].name.clone());
    words.join(" ")
}

/// A number as written in files and messages: [`crate::display::number`].
pub use crate::display::number;

/// The `.fz` (and FLL) word of a hedge; `power(p)` is `.fz`'s only.
pub fn hedge_word(h: Hedge) -> String {
    match h {
        Hedge::Not => "not".into(),
        Hedge::Very => "very".into(),
        Hedge::Somewhat => "somewhat".into(),
        Hedge::Extremely => "extremely".into(),
        Hedge::Seldom => "seldom".into(),
        Hedge::Power(p) => format!("power({})", number(p)),
    }
}

/// The `.fz` name of a t-norm.
pub fn tnorm(t: TNorm) -> &'static str {
    match t {
        TNorm::Min => "min",
        TNorm::Prod => "prod",
        TNorm::Lukasiewicz => "lukasiewicz",
        TNorm::Drastic => "drastic",
        TNorm::Einstein => "einstein",
        TNorm::Hamacher => "hamacher",
        TNorm::Nilpotent => "nilpotent",
    }
}

/// The `.fz` name of an s-norm.
pub fn snorm(s: SNorm) -> &'static str {
    match s {
        SNorm::Max => "max",
        SNorm::ProbSum => "probsum",
        SNorm::BoundedSum => "bounded_sum",
        SNorm::DrasticSum => "drastic_sum",
        SNorm::EinsteinSum => "einstein_sum",
        SNorm::HamacherSum => "hamacher_sum",
        SNorm::NilpotentMax => "nilpotent_max",
    }
}

/// The `.fz` name of an implication.
pub fn implication(i: Implication) -> &'static str {
    match i {
        Implication::Min => "min",
        Implication::Prod => "prod",
        Implication::Lukasiewicz => "lukasiewicz",
        Implication::Drastic => "drastic",
        Implication::Einstein => "einstein",
        Implication::Hamacher => "hamacher",
        Implication::Nilpotent => "nilpotent",
    }
}

/// The `.fz` name of an aggregation.
pub fn aggregation(a: Aggregation) -> &'static str {
    match a {
        Aggregation::Max => "max",
        Aggregation::Sum => "sum",
        Aggregation::ProbSum => "probsum",
        Aggregation::BoundedSum => "bounded_sum",
        Aggregation::DrasticSum => "drastic_sum",
        Aggregation::EinsteinSum => "einstein_sum",
        Aggregation::HamacherSum => "hamacher_sum",
        Aggregation::NilpotentMax => "nilpotent_max",
    }
}

/// The `.fz` name of a defuzzifier.
pub fn defuzzifier(d: Defuzzifier) -> &'static str {
    match d {
        Defuzzifier::Centroid => "centroid",
        Defuzzifier::Bisector => "bisector",
        Defuzzifier::MeanOfMaximum => "mom",
        Defuzzifier::SmallestOfMaximum => "som",
        Defuzzifier::LargestOfMaximum => "lom",
        Defuzzifier::WeightedAverage => "weighted_average",
        Defuzzifier::WeightedSum => "weighted_sum",
    }
}
