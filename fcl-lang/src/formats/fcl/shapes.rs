//! Terms: FCL point lists, singletons and the dialects' shape functions as `.fz` shapes, with
//! the extent jFuzzyLogic would infer a universe from.

use super::build::{name, unsupported, Builder};
use super::parser::{ShapeArg, ShapeDecl, TermDecl};
use crate::ast::{self, Name, Number};
use crate::diag::{Code, Diagnostic};
use crate::span::Span;

pub(super) fn number_arg(n: Number) -> ast::Arg {
    ast::Arg::Sum(
        vec![ast::SumTerm {
            coefficient: n.value,
            number_span: n.span,
            bounds: None,
            negated: false,
            reference: None,
            variable: None,
            span: n.span,
        }],
        n.span,
    )
}

impl Builder<'_> {
    /// One term and its extent (jFuzzyLogic's estimate of where it is non-zero).
    pub(super) fn term(
        &mut self,
        t: &TermDecl,
        inputs: &[String],
    ) -> Option<(ast::Term, Option<(f64, f64)>)> {
        let (keyword, args, extent) = match &t.shape {
            ShapeDecl::Points(points) => {
                let xs = points.iter().map(|p| p.0.value);
                let extent = (
                    xs.clone().fold(f64::INFINITY, f64::min),
                    xs.fold(f64::NEG_INFINITY, f64::max),
                );
                let args = points
                    .iter()
                    .map(|(x, y, span)| ast::Arg::Point(x.clone(), y.clone(), *span))
                    .collect();
                ("points", args, Some(extent))
            }
            ShapeDecl::Number(n) => (
                "singleton",
                vec![number_arg(n.clone())],
                Some((n.value, n.value)),
            ),
            ShapeDecl::Call { function, args } => self.call(t, function, args, inputs)?,
            // The argument's span reaches one byte past the formula on each side, as a quoted
            // `.fz` formula's does, so that its diagnostics point into the file.
            ShapeDecl::Formula(text, span) => (
                "function",
                vec![ast::Arg::Text(
                    text.clone(),
                    Span::new(span.start.saturating_sub(1), span.end + 1),
                )],
                None,
            ),
        };
        Some((
            ast::Term {
                doc: t.doc.clone(),
                name: t.name.clone(),
                shape: name(keyword, t.shape_span),
                args,
                call_span: t.shape_span,
            },
            extent,
        ))
    }

    #[allow(clippy::type_complexity)]
    fn call(
        &mut self,
        t: &TermDecl,
        function: &Name,
        args: &[ShapeArg],
        inputs: &[String],
    ) -> Option<(&'static str, Vec<ast::Arg>, Option<(f64, f64)>)> {
        let mut upper = function.text.to_ascii_uppercase();
        // jFuzzyLogic's `COSINE net_max offset` and fuzzylite's `Cosine center width` share a
        // word: fuzzylite writes its class name exactly, jFuzzyLogic users write keywords in
        // upper (or lower) case; anything else is ambiguous.
        if upper == "COSINE" && function.text == "Cosine" {
            upper = "FUZZYLITE_COSINE".into();
        } else if upper == "COSINE" && function.text != "COSINE" && function.text != "cosine" {
            self.errors.push(unsupported(
                format!("`{}` is ambiguous", function.text),
                function.span,
                "jFuzzyLogic's or fuzzylite's cosine?",
                "write `COSINE net_max offset` (jFuzzyLogic) or `Cosine center width` (fuzzylite)",
            ));
            return None;
        }
        // (FCL name, .fz shape, FCL parameter names, order of the .fz parameters in FCL's)
        let table: &[(&str, &str, &str, &[usize])] = &[
            ("TRIAN", "triangle", "min mid max", &[0, 1, 2]),
            (
                "TRAPE",
                "trapezoid",
                "min midLow midHigh max",
                &[0, 1, 2, 3],
            ),
            ("GAUSS", "gauss", "mean stdev", &[0, 1]),
            (
                "GAUSS2",
                "gauss2",
                "mean1 stdev1 mean2 stdev2",
                &[0, 1, 2, 3],
            ),
            ("GBELL", "bell", "a b mean", &[2, 0, 1]),
            ("SIGM", "sigmoid", "gain center", &[1, 0]),
            (
                "DSIGM",
                "dsigmoid",
                "gain1 center1 gain2 center2",
                &[1, 0, 2, 3],
            ),
            ("TRIANGLE", "triangle", "a b c", &[0, 1, 2]),
            ("TRAPEZOID", "trapezoid", "a b c d", &[0, 1, 2, 3]),
            ("RECTANGLE", "rectangle", "start end", &[0, 1]),
            ("RAMP", "ramp", "start end", &[0, 1]),
            ("GAUSSIAN", "gauss", "mean standardDeviation", &[0, 1]),
            (
                "GAUSSIANPRODUCT",
                "gauss2",
                "meanA standardDeviationA meanB standardDeviationB",
                &[0, 1, 2, 3],
            ),
            ("BELL", "bell", "center width slope", &[0, 1, 2]),
            ("SIGMOID", "sigmoid", "inflection slope", &[0, 1]),
            (
                "DSIGMOID",
                "dsigmoid",
                "left rising falling right",
                &[0, 1, 2, 3],
            ),
            (
                "PSIGMOID",
                "psigmoid",
                "left rising falling right",
                &[0, 1, 2, 3],
            ),
            // fuzzylite 6 writes its class names.
            (
                "SIGMOIDDIFFERENCE",
                "dsigmoid",
                "left rising falling right",
                &[0, 1, 2, 3],
            ),
            (
                "SIGMOIDPRODUCT",
                "psigmoid",
                "left rising falling right",
                &[0, 1, 2, 3],
            ),
            ("SSHAPE", "s", "start end", &[0, 1]),
            ("ZSHAPE", "z", "start end", &[0, 1]),
            (
                "PISHAPE",
                "pi",
                "bottomLeft topLeft topRight bottomRight",
                &[0, 1, 2, 3],
            ),
            // width = 2 net_max, set below
            ("COSINE", "cosine", "net_max offset", &[1, 0]),
            ("FUZZYLITE_COSINE", "cosine", "center width", &[0, 1]),
            ("SPIKE", "spike", "center width", &[0, 1]),
            ("CONCAVE", "concave", "inflection end", &[0, 1]),
            ("CONSTANT", "constant", "value", &[0]),
            ("SINGLETON", "singleton", "value", &[0]),
        ];
        if let Some(ShapeArg::Point(span)) = args.iter().find(|a| matches!(a, ShapeArg::Point(_))) {
            self.errors.push(
                Diagnostic::new(
                    Code::ShapeArgument,
                    format!("`{}` takes numbers, not points", function.text),
                    *span,
                )
                .with_primary("a point")
                .with_help("only a bare point list `(x, y) (x, y) ...` takes points"),
            );
            return None;
        }
        let numbers: Option<Vec<Number>> = args
            .iter()
            .map(|a| match a {
                ShapeArg::Number(n) => Some(n.clone()),
                ShapeArg::Point(_) => None,
            })
            .collect();
        if upper == "LINEAR" {
            let Some(numbers) = numbers.filter(|n| n.len() == inputs.len() + 1) else {
                self.errors.push(unsupported(
                    format!("`{}` takes {} numbers here", function.text, inputs.len() + 1),
                    t.shape_span,
                    "wrong parameters",
                    "fuzzylite's `Linear c1 ... cn c0`: one coefficient per input, in declaration order, then the constant",
                ));
                return None;
            };
            let mut terms: Vec<ast::SumTerm> = numbers
                .iter()
                .zip(inputs)
                .map(|(c, input)| ast::SumTerm {
                    coefficient: c.value,
                    number_span: c.span,
                    bounds: None,
                    negated: false,
                    reference: None,
                    variable: Some(name(input, c.span)),
                    span: c.span,
                })
                .collect();
            let c0 = &numbers[inputs.len()];
            terms.push(ast::SumTerm {
                coefficient: c0.value,
                number_span: c0.span,
                bounds: None,
                negated: false,
                reference: None,
                variable: None,
                span: c0.span,
            });
            return Some(("linear", vec![ast::Arg::Sum(terms, t.shape_span)], None));
        }
        let Some((_, keyword, params, order)) = table.iter().find(|(n, ..)| *n == upper) else {
            let help = match upper.as_str() {
                "SINGLETONS" | "FUNCTION" | "BINARY" | "DISCRETE" => {
                    "this shape has no `.fz` equivalent; approximate it with a point list `(x, y) ...`"
                }
                _ => "IEC shapes are point lists `(x, y) ...` and singletons; jFuzzyLogic adds TRIAN, TRAPE, GAUSS, GAUSS2, GBELL, SIGM, DSIGM; fuzzylite writes Triangle, Trapezoid, Rectangle, Ramp, Gaussian, GaussianProduct, Bell, Sigmoid, SigmoidDifference, SigmoidProduct, SShape, ZShape, PiShape, Constant, Linear, Function",
            };
            self.errors.push(unsupported(
                format!("membership function `{}` is not supported", function.text),
                function.span,
                "unsupported shape",
                help,
            ));
            return None;
        };
        let numbers = match numbers {
            Some(n) if n.len() == order.len() => n,
            _ => {
                self.errors.push(
                    Diagnostic::new(
                        Code::ShapeArity,
                        format!("`{}` takes {} numbers", function.text, order.len()),
                        t.shape_span,
                    )
                    .with_primary(format!(
                        "{} argument{} here",
                        args.len(),
                        if args.len() == 1 { "" } else { "s" }
                    ))
                    .with_help(format!("write `{} {params}`", function.text)),
                );
                return None;
            }
        };
        let mut fz: Vec<Number> = order.iter().map(|i| numbers[*i].clone()).collect();
        if upper == "COSINE" {
            // jFuzzyLogic: (1 + cos(pi (x - offset) / net_max)) / 2 on offset +- net_max.
            fz[1].value *= 2.0;
        }
        let v: Vec<f64> = fz.iter().map(|n| n.value).collect();
        if upper == "GAUSS2" && v[0] > v[2] {
            self.errors.push(unsupported(
                "GAUSS2 with mean1 > mean2".into(),
                t.shape_span,
                "jFuzzyLogic rejects this",
                "jFuzzyLogic's GAUSS2 needs mean1 <= mean2; fuzzylite's `GaussianProduct` is the product of the flanks for any order",
            ));
            return None;
        }
        if upper == "DSIGM" && !super::build_dsigm_ok(v[1], v[0], v[2], v[3]) {
            self.errors.push(unsupported(
                "DSIGM whose difference turns negative".into(),
                t.shape_span,
                "jFuzzyLogic clips the difference at 0 here",
                "jFuzzyLogic's DSIGM is max(0, sigm1 - sigm2), `.fz`'s dsigmoid is |sigm1 - sigm2|; \
                 they agree when both gains are equal and the first sigmoid is ahead; approximate \
                 the shape with a point list",
            ));
            return None;
        }
        let extent = extent(keyword, &v);
        Some((keyword, fz.into_iter().map(number_arg).collect(), extent))
    }
}

/// Where a shape lives, as jFuzzyLogic estimates a universe: feet of piecewise-linear shapes,
/// mean +- 4 sigma, a bell's 0.001 level, a sigmoid's centre +- 9 / |gain|.
fn extent(keyword: &str, v: &[f64]) -> Option<(f64, f64)> {
    let sig = |c: f64, g: f64| (c - 9.0 / g.abs(), c + 9.0 / g.abs());
    Some(match keyword {
        "triangle" => (v[0], v[2]),
        "trapezoid" | "pi" => (v[0], v[3]),
        "rectangle" | "ramp" | "s" | "z" => (v[0].min(v[1]), v[0].max(v[1])),
        "gauss" => (v[0] - 4.0 * v[1], v[0] + 4.0 * v[1]),
        "gauss2" => (v[0] - 4.0 * v[1], v[2] + 4.0 * v[3]),
        "bell" => {
            let delta = 999f64.powf(1.0 / (2.0 * v[2])) * v[1];
            (v[0] - delta, v[0] + delta)
        }
        "sigmoid" => sig(v[0], v[1]),
        "dsigmoid" | "psigmoid" => {
            let (a, b) = (sig(v[0], v[1]), sig(v[3], v[2]));
            (a.0.min(b.0), a.1.max(b.1))
        }
        "singleton" => (v[0], v[0]),
        "cosine" => (v[0] - 0.5 * v[1], v[0] + 0.5 * v[1]),
        _ => return None,
    })
}
