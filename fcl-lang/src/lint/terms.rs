//! Terms against their ranges (FZW0202, FZW0203, FZN0204), tuning bounds against them
//! (FZW0208) and what no rule uses (FZW0301-FZW0303).

use super::{num, Lint, LintCode};
use crate::ir::{Controller, Defuzzifier, Expr, Output, Shape, Site, Term, Variable};

/// Evenly spaced points for a term's largest degree and a clipped term's centroid.
const GRID: usize = 2000;
/// A curved term that never reaches this degree inside its range is reported (FZW0202, FZW0203).
pub const CURVED_PEAK: f64 = 0.9;
/// FZN0204 when an output term is at least this high at a range end.
pub const FLANK_CUT: f64 = 0.05;

/// The lints of every variable and of what the rules use.
pub(crate) fn lint(c: &Controller) -> Vec<Lint> {
    let mut found = Vec::new();
    for v in &c.inputs {
        for t in &v.terms {
            found.extend(outside(v, t, "input"));
        }
    }
    for o in &c.outputs {
        for t in &o.variable.terms {
            found.extend(output_term(o, t));
        }
    }
    found.extend(bounds_outside(c));
    found.extend(unused(c));
    found
}

/// Whether a shape's parameter slot is a position on the variable's axis (a foot, a peak, a
/// centre, a value), as opposed to a width, a slope, a degree or a coefficient.
fn is_position(shape: &Shape, slot: usize) -> bool {
    match shape {
        Shape::Triangle { .. }
        | Shape::Trapezoid { .. }
        | Shape::Rectangle { .. }
        | Shape::Ramp { .. }
        | Shape::S { .. }
        | Shape::Z { .. }
        | Shape::Pi { .. }
        | Shape::Concave { .. }
        | Shape::Arc { .. }
        | Shape::SemiEllipse { .. }
        | Shape::Singleton { .. }
        | Shape::Constant { .. } => true,
        Shape::Points(_) => slot.is_multiple_of(2),
        Shape::Gauss2 { .. } => slot == 0 || slot == 2,
        Shape::DSigmoid { .. } | Shape::PSigmoid { .. } => slot == 0 || slot == 3,
        Shape::Gauss { .. }
        | Shape::Bell { .. }
        | Shape::Sigmoid { .. }
        | Shape::Cosine { .. }
        | Shape::Spike { .. } => slot == 0,
        Shape::Linear { .. } | Shape::Function(_) => false,
    }
}

/// FZW0208: bounds that reach past the range from a number written inside it (a shoulder's
/// foot written outside the range may move anywhere on that side).
fn bounds_outside(c: &Controller) -> Vec<Lint> {
    let mut found = Vec::new();
    for (t, p) in c
        .tunables
        .iter()
        .flat_map(|t| t.sites.iter().map(move |p| (t, p)))
    {
        let (v, term, slot) = match p.site {
            Site::Input {
                variable,
                term,
                slot,
            } => (&c.inputs[variable.index()], term, slot),
            Site::Output {
                variable,
                term,
                slot,
            } => (&c.outputs[variable.index()].variable, term, slot),
            Site::Weight { .. } => continue,
        };
        let shape = &v.terms[term.index()].shape;
        if !is_position(shape, slot) {
            continue;
        }
        // The interval this place moves in (`-k` moves in [-hi, -lo]).
        let (lo, hi) = if p.negated {
            (-t.hi, -t.lo)
        } else {
            (t.lo, t.hi)
        };
        let value = c.value_at(p.site);
        let past = if lo < v.range.lo && value >= v.range.lo {
            lo
        } else if hi > v.range.hi && value <= v.range.hi {
            hi
        } else {
            continue;
        };
        found.push(
            Lint::new(
                LintCode::BoundsOutsideRange,
                format!(
                    "the bounds of `{}` reach {}, outside the range [{}, {}] of `{}`",
                    t.name,
                    num(past),
                    num(v.range.lo),
                    num(v.range.hi),
                    v.name
                ),
                t.bounds_span,
            )
            .with_primary("reaches outside the range")
            .with_label(v.range.span, "the range")
            .with_help(
                "a tuner may move the number there, where an input never is and an output is \
                 clamped; keep the bounds inside the range",
            ),
        );
    }
    found
}

/// The largest degree of a term inside its variable's range (exact for piecewise-linear
/// terms, whose maximum is at a vertex or a range end).
fn peak_in_range(v: &Variable, t: &Term) -> (f64, f64) {
    let (lo, hi) = (v.range.lo, v.range.hi);
    let mut xs: Vec<f64> = (0..=GRID)
        .map(|i| lo + (hi - lo) * i as f64 / GRID as f64)
        .collect();
    xs.extend(
        t.shape
            .breakpoints()
            .into_iter()
            .filter(|x| *x >= lo && *x <= hi),
    );
    xs.into_iter()
        .map(|x| (t.shape.membership(x), x))
        .fold((0.0, lo), |best, p| if p.0 > best.0 { p } else { best })
}

/// The term's own height over the whole line: a `points` term may never reach 1, and only a
/// peak lower inside the range than outside it is cut off.
fn full_degree(t: &Term) -> f64 {
    if t.shape.is_piecewise_linear() {
        // The maximum of a piecewise-linear term is at a vertex or on a plateau between two.
        let xs = t.shape.breakpoints();
        let midpoints = xs.windows(2).map(|w| 0.5 * (w[0] + w[1]));
        let height = xs
            .iter()
            .copied()
            .chain(midpoints)
            .map(|x| t.shape.membership(x))
            .fold(0.0, f64::max);
        if height > 0.0 {
            height
        } else {
            1.0
        }
    } else {
        CURVED_PEAK
    }
}

/// FZW0202 for a term that is 0 in the range or never (nearly) 1 there.
fn outside(v: &Variable, t: &Term, role: &str) -> Option<Lint> {
    if matches!(t.shape, Shape::Singleton { .. }) {
        return value_outside(v, t);
    }
    let (peak, _) = peak_in_range(v, t);
    let range = format!("[{}, {}]", num(v.range.lo), num(v.range.hi));
    if peak == 0.0 {
        return Some(
            Lint::new(
                LintCode::TermOutsideRange,
                format!(
                    "term `{}` of {role} `{}` is 0 everywhere in its range {range}",
                    t.name, v.name
                ),
                t.shape_span,
            )
            .with_primary("lies entirely outside the range")
            .with_label(v.range.span, "the range")
            .with_help("move the term into the range or widen the range"),
        );
    }
    if peak < full_degree(t) && role == "input" {
        return Some(
            Lint::new(
                LintCode::TermOutsideRange,
                format!(
                    "term `{}` of input `{}` peaks outside its range {range}: inside it, at most {}",
                    t.name,
                    v.name,
                    num(peak)
                ),
                t.shape_span,
            )
            .with_primary("its peak lies outside the range")
            .with_label(v.range.span, "inputs are clamped to this range")
            .with_help(
                "inputs are clamped to the range, so the term is never fully true; move its peak \
                 to the range end (a shoulder) or widen the range",
            ),
        );
    }
    None
}

fn value_outside(v: &Variable, t: &Term) -> Option<Lint> {
    let value = match t.shape {
        Shape::Singleton { x } => x,
        Shape::Constant { value } => value,
        _ => return None,
    };
    if value >= v.range.lo && value <= v.range.hi {
        return None;
    }
    Some(
        Lint::new(
            LintCode::TermOutsideRange,
            format!(
                "term `{}` of `{}` is at {}, outside the range [{}, {}]",
                t.name,
                v.name,
                num(value),
                num(v.range.lo),
                num(v.range.hi)
            ),
            t.shape_span,
        )
        .with_primary("outside the range")
        .with_label(v.range.span, "the range")
        .with_help(
            "an input never reaches it and an output is clamped to the range; move it inside",
        ),
    )
}

fn output_term(o: &Output, t: &Term) -> Option<Lint> {
    let v = &o.variable;
    if matches!(t.shape, Shape::Constant { .. } | Shape::Singleton { .. }) {
        return value_outside(v, t);
    }
    // A weighted output's formula is a value, not a membership function.
    let value = o.defuzzifier.is_weighted() && matches!(t.shape, Shape::Function(_));
    if t.shape.is_sugeno() || value {
        return None;
    }
    if let Some(lint) = outside(v, t, "output") {
        return Some(lint);
    }
    let (peak, _) = peak_in_range(v, t);
    if peak < full_degree(t) {
        return Some(
            Lint::new(
                LintCode::OutputTermClipped,
                format!(
                    "output term `{}` of `{}` peaks outside the range [{}, {}]: inside it, at most {}",
                    t.name,
                    v.name,
                    num(v.range.lo),
                    num(v.range.hi),
                    num(peak)
                ),
                t.shape_span,
            )
            .with_primary("its peak is cut off")
            .with_label(v.range.span, "implied sets are cut at this range")
            .with_help("move the term's peak inside the range or widen the range"),
        );
    }
    if !matches!(o.defuzzifier, Defuzzifier::Centroid | Defuzzifier::Bisector) {
        return None;
    }
    let (lo, hi) = (v.range.lo, v.range.hi);
    let reach = 1e-3 * (hi - lo);
    let cut_lo = t.shape.membership(lo) >= FLANK_CUT && t.shape.membership(lo - reach) > 0.0;
    let cut_hi = t.shape.membership(hi) >= FLANK_CUT && t.shape.membership(hi + reach) > 0.0;
    if !cut_lo && !cut_hi {
        return None;
    }
    let end = if cut_lo { lo } else { hi };
    // A set with no area inside the range has no centroid: the engine gives the default.
    let Some(centroid) = clipped_centroid(v, t) else {
        return Some(
            Lint::new(
                LintCode::OutputFlankClipped,
                format!(
                    "output term `{}` touches the range of `{}` only at {}: alone and fully \
                     active it has no area inside the range, so `{}` takes its default {}",
                    t.name,
                    v.name,
                    num(end),
                    v.name,
                    num(o.default)
                ),
                t.shape_span,
            )
            .with_primary("no area inside the range")
            .with_label(v.range.span, "implied sets are cut at this range")
            .with_help(format!(
                "move the term inside the range, or use `mom`/`som`/`lom` if `{}` should reach {}",
                v.name,
                num(end)
            )),
        );
    };
    Some(
        Lint::new(
            LintCode::OutputFlankClipped,
            format!(
                "output term `{}` is cut at {} by the range of `{}`: alone and fully active it \
                 gives {}, so `{}` never reaches {}",
                t.name,
                num(end),
                v.name,
                num(centroid),
                v.name,
                num(end)
            ),
            t.shape_span,
        )
        .with_primary("reaches past the range end")
        .with_label(v.range.span, "implied sets are cut at this range")
        .with_help(format!(
            "if `{}` should reach {}, centre the term on the end and extend the range by half \
             its width, or use `mom`/`som`/`lom`",
            v.name,
            num(end)
        )),
    )
}

/// The centroid of a term cut at its output's range (midpoint rule on a fine grid); `None`
/// when the cut set has no area there.
fn clipped_centroid(v: &Variable, t: &Term) -> Option<f64> {
    let (lo, hi) = (v.range.lo, v.range.hi);
    let (mut area, mut moment) = (0.0, 0.0);
    for i in 0..GRID {
        let x = lo + (hi - lo) * (i as f64 + 0.5) / GRID as f64;
        let m = t.shape.membership(x);
        area += m;
        moment += m * x;
    }
    (area > 0.0).then(|| moment / area)
}

fn mark(e: &Expr, used: &mut [Vec<bool>]) {
    match e {
        Expr::Is { input, term, .. } => used[input.index()][term.index()] = true,
        Expr::Concluded { .. } => {}
        Expr::And(items, _) | Expr::Or(items, _) => items.iter().for_each(|i| mark(i, used)),
        Expr::Not(inner, _) => mark(inner, used),
    }
}

/// FZW0301 unused terms, FZW0302 unused inputs, FZW0303 outputs no rule concludes.
fn unused(c: &Controller) -> Vec<Lint> {
    let mut found = Vec::new();
    let mut inputs_used: Vec<Vec<bool>> = c
        .inputs
        .iter()
        .map(|v| vec![false; v.terms.len()])
        .collect();
    let mut outputs_used: Vec<Vec<bool>> = c
        .outputs
        .iter()
        .map(|o| vec![false; o.variable.terms.len()])
        .collect();
    for r in &c.rules {
        mark(&r.antecedent, &mut inputs_used);
        for q in &r.consequents {
            outputs_used[q.output.index()][q.term.index()] = true;
        }
    }
    let in_linear = |i: usize| {
        c.outputs.iter().any(|o| {
            o.variable.terms.iter().any(|t| match &t.shape {
                Shape::Linear { coefficients, .. } => {
                    coefficients.get(i).is_some_and(|k| *k != 0.0)
                }
                _ => false,
            })
        })
    };
    for (i, (v, used)) in c.inputs.iter().zip(&inputs_used).enumerate() {
        if !used.iter().any(|u| *u) && !in_linear(i) {
            found.push(
                Lint::new(
                    LintCode::UnusedInput,
                    format!("input `{}` is not used by any rule", v.name),
                    v.name_span,
                )
                .with_primary("declared here, never read")
                .with_help("use it in a rule or delete it"),
            );
            continue;
        }
        found.extend(unused_terms(
            v,
            used,
            "input",
            "no rule's condition mentions it",
        ));
    }
    for (o, used) in c.outputs.iter().zip(&outputs_used) {
        let v = &o.variable;
        if !used.iter().any(|u| *u) {
            found.push(
                Lint::new(
                    LintCode::OutputNeverConcluded,
                    format!("no rule concludes output `{}`", v.name),
                    v.name_span,
                )
                .with_primary(format!("always {} (its default)", num(o.default)))
                .with_help(format!(
                    "add rules `then {} is ...`, or delete the output",
                    v.name
                )),
            );
            continue;
        }
        found.extend(unused_terms(v, used, "output", "no rule concludes it"));
    }
    found
}

fn unused_terms(v: &Variable, used: &[bool], role: &str, why: &str) -> Vec<Lint> {
    v.terms
        .iter()
        .zip(used)
        .filter(|(_, u)| !**u)
        .map(|(t, _)| {
            Lint::new(
                LintCode::UnusedTerm,
                format!(
                    "term `{}` of {role} `{}` is not used by any rule",
                    t.name, v.name
                ),
                t.name_span,
            )
            .with_primary(why)
            .with_help("use it in a rule or delete it")
        })
        .collect()
}
