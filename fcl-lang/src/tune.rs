//! Tunable numbers: reading and moving the numbers a file declares with `in [lo, hi]`, in the
//! IR and in the text.
//!
//! A tuner works on the vector [`Controller::tunable_values`] (one entry per
//! [`Controller::tunables`], in the order written), evaluates candidates with
//! [`Controller::with_values`] and writes the winner back with [`retune_text`], which changes
//! only the declared numbers and keeps every comment, blank, bound and name as written.

use crate::display::number;
use crate::ir::{Controller, Placement, Shape, Site, Tunable};
use crate::span::Span;

impl Shape {
    /// The shape's numbers in their slot order: the written order for the fixed-arity shapes,
    /// `x1, y1, x2, y2, ...` for `points`, one coefficient per input then the constant for
    /// `linear`.
    pub fn parameters(&self) -> Vec<f64> {
        self.clone()
            .parameters_mut()
            .into_iter()
            .map(|p| *p)
            .collect()
    }

    /// The shape's numbers in the slot order of [`Shape::parameters`], to be changed in place.
    pub fn parameters_mut(&mut self) -> Vec<&mut f64> {
        match self {
            Shape::Triangle { a, b, c } => vec![a, b, c],
            Shape::Trapezoid { a, b, c, d } | Shape::Pi { a, b, c, d } => vec![a, b, c, d],
            Shape::Rectangle { start, end }
            | Shape::Ramp { start, end }
            | Shape::S { start, end }
            | Shape::Z { start, end } => vec![start, end],
            Shape::Points(vertices) => vertices.iter_mut().flat_map(|(x, y)| [x, y]).collect(),
            Shape::Gauss { mean, sigma } => vec![mean, sigma],
            Shape::Gauss2 {
                mean1,
                sigma1,
                mean2,
                sigma2,
            } => vec![mean1, sigma1, mean2, sigma2],
            Shape::Bell {
                center,
                width,
                slope,
            } => vec![center, width, slope],
            Shape::Sigmoid { inflection, slope } => vec![inflection, slope],
            Shape::DSigmoid {
                left,
                rising,
                falling,
                right,
            }
            | Shape::PSigmoid {
                left,
                rising,
                falling,
                right,
            } => vec![left, rising, falling, right],
            Shape::Concave { inflection, end } => vec![inflection, end],
            Shape::Cosine { center, width } | Shape::Spike { center, width } => {
                vec![center, width]
            }
            Shape::Arc { start, end } | Shape::SemiEllipse { start, end } => vec![start, end],
            Shape::Function(_) => Vec::new(),
            Shape::Singleton { x } => vec![x],
            Shape::Constant { value } => vec![value],
            Shape::Linear {
                coefficients,
                constant,
            } => coefficients.iter_mut().chain([constant]).collect(),
        }
    }
}

/// Why a vector of values cannot be given to a controller's tunable numbers.
#[derive(Debug, Clone, PartialEq)]
pub enum TuneError {
    /// The vector's length is not the number of tunables.
    Length {
        /// How many tunables the controller has.
        expected: usize,
        /// How many values were given.
        found: usize,
    },
    /// A value is NaN or outside its tunable's bounds.
    OutOfBounds {
        /// The tunable's name.
        name: String,
        /// The value given.
        value: f64,
        /// Its lower bound.
        lo: f64,
        /// Its upper bound.
        hi: f64,
    },
}

impl std::fmt::Display for TuneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TuneError::Length { expected, found } => {
                write!(f, "expected {expected} tunable values, found {found}")
            }
            TuneError::OutOfBounds {
                name,
                value,
                lo,
                hi,
            } => write!(
                f,
                "`{name}` = {} is outside its bounds [{}, {}]",
                number(*value),
                number(*lo),
                number(*hi)
            ),
        }
    }
}

impl std::error::Error for TuneError {}

impl Controller {
    /// The current value of every tunable number (the number as written in its declaration),
    /// in the order of [`Controller::tunables`].
    pub fn tunable_values(&self) -> Vec<f64> {
        self.tunables
            .iter()
            .map(|t| self.tunable_value(t))
            .collect()
    }

    /// The value of one tunable number: its declaration's place, with its sign.
    pub fn tunable_value(&self, t: &Tunable) -> f64 {
        let first = t.sites[0];
        let value = self.value_at(first.site);
        if first.negated {
            -value
        } else {
            value
        }
    }

    /// The number a site holds.
    pub fn value_at(&self, site: Site) -> f64 {
        match site {
            Site::Input {
                variable,
                term,
                slot,
            } => self.inputs[variable.index()].terms[term.index()]
                .shape
                .parameters()[slot],
            Site::Output {
                variable,
                term,
                slot,
            } => self.outputs[variable.index()].variable.terms[term.index()]
                .shape
                .parameters()[slot],
            Site::Weight { rule, consequent } => {
                self.rules[rule.index()].consequents[consequent].weight
            }
        }
    }

    /// The controller with its tunable numbers set to `values` (one per
    /// [`Controller::tunables`], each inside its bounds) at every place that holds them;
    /// everything else unchanged.
    pub fn with_values(&self, values: &[f64]) -> Result<Controller, TuneError> {
        if values.len() != self.tunables.len() {
            return Err(TuneError::Length {
                expected: self.tunables.len(),
                found: values.len(),
            });
        }
        let mut out = self.clone();
        for (t, &value) in self.tunables.iter().zip(values) {
            if !(t.lo..=t.hi).contains(&value) {
                return Err(TuneError::OutOfBounds {
                    name: t.name.clone(),
                    value,
                    lo: t.lo,
                    hi: t.hi,
                });
            }
            for &Placement { site, negated } in &t.sites {
                *out.site_mut(site) = if negated { -value } else { value };
            }
        }
        Ok(out)
    }

    fn site_mut(&mut self, site: Site) -> &mut f64 {
        match site {
            Site::Input {
                variable,
                term,
                slot,
            } => self.inputs[variable.index()].terms[term.index()]
                .shape
                .parameters_mut()
                .swap_remove(slot),
            Site::Output {
                variable,
                term,
                slot,
            } => self.outputs[variable.index()].variable.terms[term.index()]
                .shape
                .parameters_mut()
                .swap_remove(slot),
            Site::Weight { rule, consequent } => {
                &mut self.rules[rule.index()].consequents[consequent].weight
            }
        }
    }
}

/// The file's text with each tunable's number replaced by its new value (in
/// [`crate::display::number`]'s round-trip form), everything else byte for byte as it was.
/// `changes` pairs tunables of the file's controllers with their values.
pub fn retune_text(text: &str, changes: &[(&Tunable, f64)]) -> String {
    // The declaration holds the number as written; the places that name it keep the name.
    let mut edits: Vec<(Span, String)> = changes
        .iter()
        .map(|(t, value)| (t.span, number(*value)))
        .collect();
    edits.sort_by_key(|(span, _)| span.start);
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    for (span, replacement) in edits {
        if span.start < at {
            continue;
        }
        out.push_str(&text[at..span.start]);
        out.push_str(&replacement);
        at = span.end;
    }
    out.push_str(&text[at..]);
    out
}
