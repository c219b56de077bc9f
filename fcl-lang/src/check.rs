//! Value checks on lowered controllers: ranges, shape parameters, weights, defuzzifier fit.

use crate::diag::{Code, Diagnostic};
use crate::display::Num;
use crate::ir::*;

/// Every value error in the controllers, in source order.
pub fn check(controllers: &[Controller]) -> Vec<Diagnostic> {
    let mut errors = Vec::new();
    for c in controllers {
        for v in &c.inputs {
            check_variable(v, &mut errors);
            for t in &v.terms {
                if t.shape.is_sugeno() {
                    errors.push(
                        Diagnostic::new(
                            Code::SugenoTermOnInput,
                            format!("input term `{}` is a Sugeno `{}` term", t.name, t.shape.keyword()),
                            t.shape_span,
                        )
                        .with_primary("not a membership function")
                        .with_help("`constant` and `linear` are output values; give inputs membership shapes such as `triangle`"),
                    );
                }
            }
        }
        for o in &c.outputs {
            check_variable(&o.variable, &mut errors);
            check_output(o, &mut errors);
        }
        check_formulas(c, &mut errors);
        check_tunables(c, &mut errors);
        for r in &c.rules {
            for q in &r.consequents {
                if !(0.0..=1.0).contains(&q.weight) {
                    errors.push(
                        Diagnostic::new(
                            Code::WeightOutOfRange,
                            format!("rule weight {} is outside [0, 1]", Num(q.weight)),
                            q.span,
                        )
                        .with_primary("weight out of range")
                        .with_help("a weight scales the rule's activation and must lie in [0, 1]"),
                    );
                }
            }
        }
    }
    errors.sort_by_key(|d| (d.span.start, d.code));
    errors
}

fn check_variable(v: &Variable, errors: &mut Vec<Diagnostic>) {
    let r = v.range;
    // A width `hi - lo` that overflows to infinity would make every step derived from it
    // (sampling, centroids, plots) infinite or NaN; refused here, once, for every reader.
    let wide = r.lo.is_finite() && r.hi.is_finite() && !r.width().is_finite();
    if !r.lo.is_finite() || !r.hi.is_finite() || r.lo >= r.hi || wide {
        let why = if wide {
            "is too wide: `hi - lo` overflows to infinity (at most about 1.8e308)"
        } else if !r.lo.is_finite() || !r.hi.is_finite() {
            "is not finite"
        } else if r.lo == r.hi {
            "is empty"
        } else {
            "is inverted"
        };
        errors.push(
            Diagnostic::new(
                Code::BadRange,
                format!("range of `{}` {why}", v.name),
                r.span,
            )
            .with_primary(format!("[{}, {}]", Num(r.lo), Num(r.hi)))
            .with_help("write `[lo, hi]` with finite lo < hi"),
        );
    }
    for t in &v.terms {
        if let Some(d) = shape_error(&t.shape, t) {
            errors.push(d);
        }
    }
}

/// What each formula term may read: on an input or an area-defuzzified output, only `x` (the
/// value its membership is asked at); on a weighted output, the inputs and the outputs
/// declared before it (computed first, as fuzzylite computes them in order), not `x`.
fn check_formulas(c: &Controller, errors: &mut Vec<Diagnostic>) {
    use crate::formula::Operand;
    let name = |o: Operand| match o {
        Operand::X => "x".to_string(),
        Operand::Input(i) => c.inputs[i.index()].name.clone(),
        Operand::Output(k) => c.outputs[k.index()].variable.name.clone(),
    };
    let membership_terms = c.inputs.iter().chain(
        c.outputs
            .iter()
            .filter(|o| !o.defuzzifier.is_weighted())
            .map(|o| &o.variable),
    );
    for t in membership_terms.flat_map(|v| &v.terms) {
        let Shape::Function(f) = &t.shape else {
            continue;
        };
        if let Some(other) = f.operands().into_iter().find(|o| **o != Operand::X) {
            errors.push(
                Diagnostic::new(
                    Code::WrongRole,
                    format!("the membership function `{}` reads `{}`", t.name, name(*other)),
                    t.shape_span,
                )
                .with_primary("a membership formula of another variable")
                .with_help("a membership function is a function of `x` alone; formulas that read inputs and outputs are the values of a weighted output's terms"),
            );
        }
    }
    for (k, o) in c.outputs.iter().enumerate() {
        if !o.defuzzifier.is_weighted() {
            continue;
        }
        for t in &o.variable.terms {
            let Shape::Function(f) = &t.shape else {
                continue;
            };
            let wrong = f.operands().into_iter().find(|op| match op {
                Operand::X => true,
                Operand::Input(_) => false,
                Operand::Output(j) => j.index() >= k,
            });
            if let Some(op) = wrong {
                let why = match op {
                    Operand::X => "a weighted output's value reads the inputs by name: `x` is a membership function's argument".to_string(),
                    _ => format!("an output's value is known only after its own evaluation: read outputs declared before `{}`", o.variable.name),
                };
                errors.push(
                    Diagnostic::new(
                        Code::WrongRole,
                        format!(
                            "the value `{}` of `{}` reads `{}`",
                            t.name,
                            o.variable.name,
                            name(*op)
                        ),
                        t.shape_span,
                    )
                    .with_primary("not known here")
                    .with_help(why),
                );
            }
        }
    }
}

fn check_output(o: &Output, errors: &mut Vec<Diagnostic>) {
    let v = &o.variable;
    let defuzz_label = |d: Diagnostic| match o.defuzzifier_span {
        Some(span) => d.with_label(span, "defuzzifier set here"),
        None => d,
    };
    for t in &v.terms {
        let weighted = o.defuzzifier.is_weighted();
        let d = match (&t.shape, weighted) {
            (Shape::Constant { .. } | Shape::Linear { .. }, false) => Diagnostic::new(
                Code::SugenoWithIntegralDefuzzifier,
                format!("Sugeno term `{}` in an output defuzzified by area or maximum", t.name),
                t.shape_span,
            )
            .with_primary(format!("a `{}` term", t.shape.keyword()))
            .with_help("Sugeno outputs need `defuzzify = weighted_average` or `weighted_sum`"),
            (Shape::Singleton { .. }, false) => Diagnostic::new(
                Code::SingletonWithIntegralDefuzzifier,
                format!("singleton `{}` has no area for an area or maximum defuzzifier", t.name),
                t.shape_span,
            )
            .with_primary("a singleton")
            .with_help("use `defuzzify = weighted_average` for singleton outputs"),
            (Shape::Constant { .. } | Shape::Linear { .. } | Shape::Singleton { .. } | Shape::Function(_), true) | (_, false) => continue,
            // Tsukamoto: a monotonic term's value is where its membership equals its weight.
            (shape, true) if shape.is_monotonic() => continue,
            (_, true) => Diagnostic::new(
                Code::MamdaniWithWeightedDefuzzifier,
                format!("term `{}` is a `{}`, but weighted defuzzifiers need a value per term", t.name, t.shape.keyword()),
                t.shape_span,
            )
            .with_primary("a membership function")
            .with_help("use `singleton(x)`, `constant(v)` or `linear(...)` terms, monotonic ones (`ramp`, `sigmoid`, `s`, `z`, `concave`: Tsukamoto), or an area defuzzifier such as `centroid`"),
        };
        errors.push(defuzz_label(d));
    }
    let r = v.range;
    if r.lo < r.hi && !o.default.is_nan() && !(r.lo..=r.hi).contains(&o.default) {
        let span = o.default_span.unwrap_or(v.name_span);
        errors.push(
            Diagnostic::new(
                Code::DefaultOutOfRange,
                format!(
                    "default {} of `{}` is outside its range [{}, {}]",
                    Num(o.default),
                    v.name,
                    Num(r.lo),
                    Num(r.hi)
                ),
                span,
            )
            .with_primary("default out of range")
            .with_label(r.span, "the range")
            .with_help("the value when no rule fires must lie in the output's range"),
        );
    }
}

/// Tuning bounds: each a finite, non-empty interval around its number, and no value inside
/// them (several moved at once) able to break a term or a weight, at any place that holds it.
fn check_tunables(c: &Controller, errors: &mut Vec<Diagnostic>) {
    let mut sound = Vec::new();
    for t in &c.tunables {
        let value = c.tunable_value(t);
        let why = if !t.lo.is_finite() || !t.hi.is_finite() {
            Some("are not finite")
        } else if t.lo >= t.hi {
            Some(if t.lo == t.hi {
                "are empty"
            } else {
                "are inverted"
            })
        } else if !(t.lo..=t.hi).contains(&value) {
            Some("do not contain the number")
        } else {
            None
        };
        match why {
            Some(why) => errors.push(
                Diagnostic::new(
                    Code::BadBounds,
                    format!("the bounds of `{}` {why}", t.name),
                    t.bounds_span,
                )
                .with_primary(format!(
                    "[{}, {}] around {}",
                    Num(t.lo),
                    Num(t.hi),
                    Num(value)
                ))
                .with_help("write `NUMBER in [lo, hi]` with finite lo < hi and lo <= NUMBER <= hi"),
            ),
            None => sound.push(t),
        }
    }
    // The tunables at each term's slots, with the interval each slot moves in: every pair of
    // a term's numbers is tried at the values where its conditions (orders, signs, distinct
    // ends) can first fail.
    let mut terms: Vec<(&Term, Vec<Moving<'_>>)> = Vec::new();
    for t in &sound {
        for p in &t.sites {
            let (lo, hi) = if p.negated {
                (-t.hi, -t.lo)
            } else {
                (t.lo, t.hi)
            };
            let (term, slot) = match p.site {
                Site::Input {
                    variable,
                    term,
                    slot,
                } => (&c.inputs[variable.index()].terms[term.index()], slot),
                Site::Output {
                    variable,
                    term,
                    slot,
                } => (
                    &c.outputs[variable.index()].variable.terms[term.index()],
                    slot,
                ),
                Site::Weight { .. } => {
                    if lo < 0.0 || hi > 1.0 {
                        errors.push(
                            Diagnostic::new(
                                Code::WeightOutOfRange,
                                format!("the bounds of `{}` reach outside [0, 1]", t.name),
                                t.bounds_span,
                            )
                            .with_primary("weight bounds out of range")
                            .with_help(
                                "a weight must lie in [0, 1] for every value a tuner may give it",
                            ),
                        );
                    }
                    continue;
                }
            };
            let moving = Moving {
                slot,
                lo,
                hi,
                tunable: t,
                negated: p.negated,
            };
            match terms
                .iter_mut()
                .find(|(known, _)| std::ptr::eq(*known, term))
            {
                Some((_, list)) => list.push(moving),
                None => terms.push((term, vec![moving])),
            }
        }
    }
    for (term, moving) in terms {
        if shape_error(&term.shape, term).is_some() {
            continue; // reported for the numbers as written
        }
        if let Some(d) = bounds_break_term(term, &moving) {
            errors.push(d);
        }
    }
}

/// A slot of a term that a tunable number moves, and the interval it moves in there.
struct Moving<'c> {
    slot: usize,
    lo: f64,
    hi: f64,
    tunable: &'c Tunable,
    /// Whether the slot holds the number's negation (`-k`).
    negated: bool,
}

/// A slot's interval, and the tunable moving it with whether the slot holds its negation.
type SlotInterval<'c> = (f64, f64, Option<(&'c Tunable, bool)>);

/// The first pair of values inside the bounds of a term's tunables that makes it invalid. A
/// number that appears twice in a term is tried as two (a safe over-approximation).
fn bounds_break_term(term: &Term, moving: &[Moving<'_>]) -> Option<Diagnostic> {
    let base = term.shape.parameters();
    let mut bounds: Vec<SlotInterval<'_>> = base.iter().map(|&v| (v, v, None)).collect();
    for m in moving {
        bounds[m.slot] = (m.lo, m.hi, Some((m.tunable, m.negated)));
    }
    // The number's own value at a slot's value (a `-k` slot at -0.3 is k = 0.3).
    let own = |v: f64, negated: bool| Num(if negated { -v } else { v });
    // Where a condition on slots i and j can first fail: the ends of i's interval, and j's
    // ends and 0 where they fall inside it (orders fail at corners, `!=` where the intervals
    // meet, signs at 0).
    let candidates = |i: usize, j: usize| {
        let (lo, hi, _) = bounds[i];
        [
            lo,
            hi,
            bounds[j].0.clamp(lo, hi),
            bounds[j].1.clamp(lo, hi),
            0.0_f64.clamp(lo, hi),
        ]
    };
    for i in 0..bounds.len() {
        let Some((moved, moved_negated)) = bounds[i].2 else {
            continue;
        };
        // The number alone first, so that a message names a second one only when it takes two.
        for j in std::iter::once(i).chain(0..bounds.len()) {
            for vi in candidates(i, j) {
                for vj in candidates(j, i) {
                    let mut shape = term.shape.clone();
                    {
                        let mut p = shape.parameters_mut();
                        *p[j] = vj;
                        *p[i] = vi;
                    }
                    let Some(d) = shape_error(&shape, term) else {
                        continue;
                    };
                    let mut at = format!("at {} = {}", moved.name, own(vi, moved_negated));
                    let mut out = Diagnostic::new(
                        d.code,
                        format!(
                            "the bounds of `{}` allow an invalid term: {}",
                            moved.name, d.message
                        ),
                        moved.bounds_span,
                    );
                    if let (Some((other, other_negated)), true) = (bounds[j].2, j != i) {
                        at.push_str(&format!(", {} = {}", other.name, own(vj, other_negated)));
                        if other.bounds_span != moved.bounds_span {
                            out = out.with_label(other.bounds_span, "with these bounds");
                        }
                    }
                    return Some(
                        out.with_primary(at)
                            .with_label(term.shape_span, "the term")
                            .with_help("narrow the bounds so that every value inside them keeps the term valid (the order of its numbers cannot change while it is tuned)"),
                    );
                }
            }
        }
    }
    None
}

/// The first problem with a shape's parameters, if any.
fn shape_error(shape: &Shape, t: &Term) -> Option<Diagnostic> {
    let non_finite = match shape {
        Shape::Points(p) => p.iter().any(|(x, y)| !x.is_finite() || !y.is_finite()),
        Shape::Linear {
            coefficients,
            constant,
        } => !constant.is_finite() || coefficients.iter().any(|c| !c.is_finite()),
        other => other.parameters().iter().any(|p| !p.is_finite()),
    };
    if non_finite {
        return Some(
            Diagnostic::new(
                Code::NonFinite,
                format!("term `{}` has a parameter that is not finite", t.name),
                t.shape_span,
            )
            .with_primary("overflows to infinity")
            .with_help("parameters must be finite numbers"),
        );
    }
    let order = |what: &str, help: &str| {
        Some(
            Diagnostic::new(
                Code::ShapeOrder,
                format!("parameters of `{}` are out of order: {what}", t.name),
                t.shape_span,
            )
            .with_primary(format!("`{}` parameters", shape.keyword()))
            .with_help(help.to_string()),
        )
    };
    let degenerate = |what: &str, help: &str| {
        Some(
            Diagnostic::new(
                Code::DegenerateShape,
                format!("term `{}` is degenerate: {what}", t.name),
                t.shape_span,
            )
            .with_primary(format!("degenerate `{}`", shape.keyword()))
            .with_help(help.to_string()),
        )
    };
    match *shape {
        Shape::Triangle { a, b, c } => {
            if !(a <= b && b <= c) {
                return order(
                    "need a <= b <= c",
                    "write `triangle(left foot, peak, right foot)`",
                );
            }
            if a == c {
                return degenerate(
                    "a == c gives zero width",
                    "use `singleton(x)` for a single point",
                );
            }
        }
        Shape::Trapezoid { a, b, c, d } | Shape::Pi { a, b, c, d } => {
            let pi = matches!(shape, Shape::Pi { .. });
            if !(a <= b && b <= c && c <= d) {
                return order(
                    "need a <= b <= c <= d",
                    "write the feet and shoulders left to right",
                );
            }
            if pi && (a == b || c == d) {
                return degenerate(
                    "a pi shape needs a < b and c < d",
                    "give both flanks a width",
                );
            }
            if a == d {
                return degenerate(
                    "a == d gives zero width",
                    "use `singleton(x)` for a single point",
                );
            }
        }
        Shape::Rectangle { start, end } | Shape::S { start, end } | Shape::Z { start, end } => {
            if start > end {
                return order("need start < end", "write the left end first");
            }
            if start == end {
                return degenerate("start == end gives zero width", "give the shape a width");
            }
        }
        Shape::Ramp { start, end } => {
            if start == end {
                return degenerate(
                    "start == end gives a vertical ramp",
                    "give the ramp a width; `end` is where the membership reaches 1",
                );
            }
        }
        Shape::Points(ref p) => {
            if p.windows(2).any(|w| w[0].0 >= w[1].0) {
                return order(
                    "x must increase strictly from vertex to vertex",
                    "list the vertices left to right, each x once",
                );
            }
            if p.iter().any(|(_, y)| !(0.0..=1.0).contains(y)) {
                return Some(
                    Diagnostic::new(
                        Code::MembershipOutOfRange,
                        format!("term `{}` has a membership degree outside [0, 1]", t.name),
                        t.shape_span,
                    )
                    .with_primary("degree out of range")
                    .with_help("every y of `points((x, y), ...)` must lie in [0, 1]"),
                );
            }
        }
        Shape::Gauss { sigma, .. } => {
            if sigma <= 0.0 {
                return degenerate(
                    "sigma must be > 0",
                    "write `gauss(mean, sigma)` with a positive sigma",
                );
            }
        }
        // mean1 > mean2 is allowed, as in fuzzylite: both flanks then overlap and the peak
        // stays below 1.
        Shape::Gauss2 { sigma1, sigma2, .. } => {
            if sigma1 <= 0.0 || sigma2 <= 0.0 {
                return degenerate(
                    "both sigmas must be > 0",
                    "write `gauss2(mean1, sigma1, mean2, sigma2)` with positive sigmas",
                );
            }
        }
        Shape::Bell { width, slope, .. } => {
            if width <= 0.0 || slope <= 0.0 {
                return degenerate(
                    "width and slope must be > 0",
                    "write `bell(center, width, slope)` with positive width and slope",
                );
            }
        }
        Shape::Sigmoid { slope, .. } => {
            if slope == 0.0 {
                return degenerate(
                    "slope 0 is a constant 0.5",
                    "use a positive slope to rise, a negative one to fall",
                );
            }
        }
        Shape::DSigmoid {
            rising, falling, ..
        }
        | Shape::PSigmoid {
            rising, falling, ..
        } => {
            if rising == 0.0 || falling == 0.0 {
                return degenerate(
                    "slopes must be non-zero",
                    "give both sigmoids a non-zero slope",
                );
            }
        }
        Shape::Concave { inflection, end } => {
            if inflection == end {
                return degenerate(
                    "inflection == end gives a step",
                    "put the inflection (membership 0.5) away from the end (membership 1)",
                );
            }
        }
        Shape::Cosine { width, .. } | Shape::Spike { width, .. } => {
            if width <= 0.0 {
                return degenerate("width must be > 0", "give the shape a positive width");
            }
        }
        Shape::Arc { start, end } | Shape::SemiEllipse { start, end } => {
            if start == end {
                return degenerate(
                    "start == end gives zero width",
                    "give the shape two different ends",
                );
            }
        }
        Shape::Singleton { .. }
        | Shape::Constant { .. }
        | Shape::Linear { .. }
        | Shape::Function(_) => {}
    }
    None
}
