//! FLL term classes to and from our shapes: `term: NAME CLASS PARAMETERS...`.

use super::lex::Tok;
use super::number;
use crate::diag::{did_you_mean, Code, Diagnostic};
use crate::ir::Shape;

/// fuzzylite's term classes that have a shape of the same function in `.fz`, with their number
/// of parameters (fuzzylite accepts one more: the term's height).
const MAPPED: &[(&str, usize)] = &[
    ("Triangle", 3),
    ("Trapezoid", 4),
    ("Rectangle", 2),
    ("Ramp", 2),
    ("Gaussian", 2),
    ("GaussianProduct", 4),
    ("Bell", 3),
    ("Sigmoid", 2),
    ("SigmoidDifference", 4),
    ("SigmoidProduct", 4),
    ("SShape", 2),
    ("ZShape", 2),
    ("PiShape", 4),
    ("Concave", 2),
    ("Cosine", 2),
    ("Spike", 2),
    ("Binary", 2),
    ("Arc", 2),
    ("SemiEllipse", 2),
    ("Constant", 1),
    ("Discrete", 0),
    ("Linear", 0),
];

/// fuzzylite's term classes that `.fz` has no shape for, with why.
const UNSUPPORTED: &[(&str, &str)] = &[
    (
        "Activated",
        "an activated term is an engine state, not a term",
    ),
    (
        "Aggregated",
        "an aggregated term is an engine state, not a term",
    ),
];

/// Reads a term's class and parameters; `inputs` is the engine's number of input variables
/// (a `Linear` term has one coefficient per input and an optional constant).
pub(super) fn shape(
    class: Tok<'_>,
    params: &[Tok<'_>],
    inputs: usize,
    errors: &mut Vec<Diagnostic>,
) -> Option<Shape> {
    if let Some((_, why)) = UNSUPPORTED.iter().find(|(c, _)| *c == class.text) {
        errors.push(
            Diagnostic::new(
                Code::ImportUnsupported,
                format!("term class `{}` cannot be expressed", class.text),
                class.span,
            )
            .with_primary("unsupported term")
            .with_help(format!(
                "{why}; the term classes that map are {}",
                MAPPED
                    .iter()
                    .map(|(c, _)| format!("`{c}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
        );
        return None;
    }
    let Some(&(_, arity)) = MAPPED.iter().find(|(c, _)| *c == class.text) else {
        let known = MAPPED
            .iter()
            .map(|(c, _)| *c)
            .chain(UNSUPPORTED.iter().map(|(c, _)| *c));
        let d = Diagnostic::new(
            Code::UnknownShape,
            format!("unknown term class `{}`", class.text),
            class.span,
        )
        .with_primary("not a fuzzylite term");
        errors.push(match did_you_mean(class.text, known) {
            Some(close) => d.with_help(format!("did you mean `{close}`?")),
            None => d.with_help("fuzzylite's term classes are written like `Triangle`, `Gaussian`"),
        });
        return None;
    };
    let mut values = Vec::with_capacity(params.len());
    let mut ok = true;
    for p in params {
        match number(p.text) {
            Some(v) => values.push(v),
            None => {
                ok = false;
                errors.push(not_a_number(*p));
            }
        }
    }
    if !ok {
        return None;
    }
    let whole = params
        .first()
        .map_or(class.span, |f| f.span.join(params[params.len() - 1].span));
    let arity = match class.text {
        "Discrete" => values.len() - values.len() % 2,
        "Linear" => inputs,
        _ => arity,
    };
    let too_few = values.len() < arity || (class.text == "Discrete" && arity < 4);
    if too_few || values.len() > arity + 1 {
        errors.push(
            Diagnostic::new(
                Code::ShapeArity,
                format!(
                    "`{}` takes {}, found {} parameter{}",
                    class.text,
                    expected(class.text, arity, inputs),
                    values.len(),
                    if values.len() == 1 { "" } else { "s" }
                ),
                whole,
            )
            .with_primary("wrong number of parameters")
            .with_help(format!("write `term: NAME {}`", example(class.text))),
        );
        return None;
    }
    let extra = values.len() - arity;
    if class.text != "Linear" && extra == 1 && values[arity] != 1.0 {
        errors.push(
            Diagnostic::new(
                Code::ImportUnsupported,
                format!("term height {} cannot be expressed", values[arity]),
                params[arity].span,
            )
            .with_primary("height other than 1")
            .with_help("`.fz` terms reach membership 1; drop the height or scale the term"),
        );
        return None;
    }
    let v = |i: usize| values[i];
    Some(match class.text {
        "Triangle" => Shape::Triangle {
            a: v(0),
            b: v(1),
            c: v(2),
        },
        "Trapezoid" => Shape::Trapezoid {
            a: v(0),
            b: v(1),
            c: v(2),
            d: v(3),
        },
        "Rectangle" => Shape::Rectangle {
            start: v(0),
            end: v(1),
        },
        "Ramp" => Shape::Ramp {
            start: v(0),
            end: v(1),
        },
        "Gaussian" => Shape::Gauss {
            mean: v(0),
            sigma: v(1),
        },
        "GaussianProduct" => Shape::Gauss2 {
            mean1: v(0),
            sigma1: v(1),
            mean2: v(2),
            sigma2: v(3),
        },
        "Bell" => Shape::Bell {
            center: v(0),
            width: v(1),
            slope: v(2),
        },
        "Sigmoid" => Shape::Sigmoid {
            inflection: v(0),
            slope: v(1),
        },
        "SigmoidDifference" => Shape::DSigmoid {
            left: v(0),
            rising: v(1),
            falling: v(2),
            right: v(3),
        },
        "SigmoidProduct" => Shape::PSigmoid {
            left: v(0),
            rising: v(1),
            falling: v(2),
            right: v(3),
        },
        "SShape" => Shape::S {
            start: v(0),
            end: v(1),
        },
        "ZShape" => Shape::Z {
            start: v(0),
            end: v(1),
        },
        "PiShape" => Shape::Pi {
            a: v(0),
            b: v(1),
            c: v(2),
            d: v(3),
        },
        "Concave" => Shape::Concave {
            inflection: v(0),
            end: v(1),
        },
        "Cosine" => Shape::Cosine {
            center: v(0),
            width: v(1),
        },
        "Spike" => Shape::Spike {
            center: v(0),
            width: v(1),
        },
        // 1 from `start` towards `direction`: a rectangle to the range's end on that side
        // (infinite here; the variable's range replaces it once read).
        "Binary" if v(1) > v(0) => Shape::Rectangle {
            start: v(0),
            end: f64::INFINITY,
        },
        "Binary" if v(1) < v(0) => Shape::Rectangle {
            start: f64::NEG_INFINITY,
            end: v(0),
        },
        "Binary" => {
            errors.push(
                Diagnostic::new(
                    Code::ImportUnsupported,
                    "a `Binary` term whose direction is its start is 0 everywhere",
                    whole,
                )
                .with_primary("no direction")
                .with_help("write the direction as `inf` or `-inf`"),
            );
            return None;
        }
        "Arc" => Shape::Arc {
            start: v(0),
            end: v(1),
        },
        "SemiEllipse" => Shape::SemiEllipse {
            start: v(0),
            end: v(1),
        },
        "Constant" => Shape::Constant { value: v(0) },
        "Discrete" => Shape::Points(values[..arity].chunks(2).map(|p| (p[0], p[1])).collect()),
        _ => {
            let mut coefficients = values[..arity].to_vec();
            coefficients.resize(inputs, 0.0);
            Shape::Linear {
                coefficients,
                constant: values.get(inputs).copied().unwrap_or(0.0),
            }
        }
    })
}

fn expected(class: &str, arity: usize, inputs: usize) -> String {
    match class {
        "Discrete" => "at least 2 (x, y) pairs".to_string(),
        "Linear" => format!("{inputs} coefficients (one per input) and an optional constant"),
        _ => format!("{arity} parameters (and an optional height)"),
    }
}

fn example(class: &str) -> &'static str {
    match class {
        "Triangle" => "Triangle a b c",
        "Trapezoid" => "Trapezoid a b c d",
        "Rectangle" => "Rectangle start end",
        "Ramp" => "Ramp start end",
        "Gaussian" => "Gaussian mean sigma",
        "GaussianProduct" => "GaussianProduct mean1 sigma1 mean2 sigma2",
        "Bell" => "Bell center width slope",
        "Sigmoid" => "Sigmoid inflection slope",
        "SigmoidDifference" | "SigmoidProduct" => "SigmoidDifference left rising falling right",
        "SShape" | "ZShape" => "SShape start end",
        "PiShape" => "PiShape a b c d",
        "Concave" => "Concave inflection end",
        "Cosine" | "Spike" => "Cosine center width",
        "Binary" => "Binary start direction",
        "Arc" | "SemiEllipse" => "Arc start end",
        "Constant" => "Constant value",
        "Discrete" => "Discrete x1 y1 x2 y2 ...",
        _ => "Linear c1 c2 ... c0",
    }
}

/// The diagnostic for a parameter that is not a number.
pub(super) fn not_a_number(tok: Tok<'_>) -> Diagnostic {
    Diagnostic::new(
        Code::ImportSyntax,
        format!("`{}` is not a number", tok.text),
        tok.span,
    )
    .with_primary("expected a number")
    .with_help("write numbers like `0.5`, `-2`, `1e-3`")
}

/// The FLL class and parameters of a shape, or why FLL cannot hold it.
pub(super) fn class_of(shape: &Shape) -> Result<(&'static str, Vec<f64>), &'static str> {
    Ok(match shape {
        Shape::Triangle { a, b, c } => ("Triangle", vec![*a, *b, *c]),
        Shape::Trapezoid { a, b, c, d } => ("Trapezoid", vec![*a, *b, *c, *d]),
        Shape::Rectangle { start, end } => ("Rectangle", vec![*start, *end]),
        Shape::Ramp { start, end } => ("Ramp", vec![*start, *end]),
        Shape::Points(p) => ("Discrete", p.iter().flat_map(|(x, y)| [*x, *y]).collect()),
        Shape::Gauss { mean, sigma } => ("Gaussian", vec![*mean, *sigma]),
        Shape::Gauss2 {
            mean1,
            sigma1,
            mean2,
            sigma2,
        } => ("GaussianProduct", vec![*mean1, *sigma1, *mean2, *sigma2]),
        Shape::Bell {
            center,
            width,
            slope,
        } => ("Bell", vec![*center, *width, *slope]),
        Shape::Sigmoid { inflection, slope } => ("Sigmoid", vec![*inflection, *slope]),
        Shape::DSigmoid {
            left,
            rising,
            falling,
            right,
        } => ("SigmoidDifference", vec![*left, *rising, *falling, *right]),
        Shape::PSigmoid {
            left,
            rising,
            falling,
            right,
        } => ("SigmoidProduct", vec![*left, *rising, *falling, *right]),
        Shape::S { start, end } => ("SShape", vec![*start, *end]),
        Shape::Z { start, end } => ("ZShape", vec![*start, *end]),
        Shape::Pi { a, b, c, d } => ("PiShape", vec![*a, *b, *c, *d]),
        Shape::Concave { inflection, end } => ("Concave", vec![*inflection, *end]),
        Shape::Cosine { center, width } => ("Cosine", vec![*center, *width]),
        Shape::Spike { center, width } => ("Spike", vec![*center, *width]),
        Shape::Function(_) => return Err("a formula is written with its text (`Function ...`)"),
        Shape::Arc { start, end } => ("Arc", vec![*start, *end]),
        Shape::SemiEllipse { start, end } => ("SemiEllipse", vec![*start, *end]),
        Shape::Singleton { .. } => return Err(
            "fuzzylite 6 has no singleton term (on a weighted output it is written as `Constant`)",
        ),
        Shape::Constant { value } => ("Constant", vec![*value]),
        Shape::Linear {
            coefficients,
            constant,
        } => {
            let mut values = coefficients.clone();
            values.push(*constant);
            ("Linear", values)
        }
    })
}
