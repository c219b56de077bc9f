//! Exact, branch-free defuzzification of piecewise-linear Mamdani outputs.

use proc_macro2::TokenStream;
use quote::quote;

use super::emit::{Emitter, Slot};
use super::CodegenError;
use crate::ir::{Aggregation, Controller, Defuzzifier, Grid, Implication, Output, Shape};

/// One term's membership on a cut `[p, q]`, where it is linear: its values at both ends.
#[derive(Debug, Clone, Copy)]
struct Line {
    term: usize,
    at_p: f64,
    at_q: f64,
}

/// A piece of the aggregated set between two points, with its values there.
struct Piece {
    u: Slot,
    v: Slot,
    mu_u: Slot,
    mu_v: Slot,
    /// The set's slope on the piece when it is known at compile time (a plateau, or a piece
    /// that lies on one term's line): the sampled sums then need no division.
    slope: Option<f64>,
    /// No used term reaches the piece: the set is 0 on it whatever the degrees.
    empty: bool,
}

impl Piece {
    /// A piece whose slope is only known from its ends.
    fn new(u: Slot, v: Slot, mu_u: Slot, mu_v: Slot) -> Piece {
        Piece {
            u,
            v,
            mu_u,
            mu_v,
            slope: None,
            empty: false,
        }
    }

    /// A piece with a slope known at compile time.
    fn sloped(u: Slot, v: Slot, mu_u: Slot, mu_v: Slot, slope: f64) -> Piece {
        Piece {
            slope: Some(slope),
            ..Piece::new(u, v, mu_u, mu_v)
        }
    }
}

/// The value of this Mamdani output (area or maximum defuzzifier), bound to a slot.
pub(super) fn generate(
    e: &mut Emitter,
    c: &Controller,
    o: &Output,
    conclusions: &[(usize, Slot)],
) -> Result<Slot, CodegenError> {
    let unsupported = |what: &str| CodegenError::Unsupported {
        controller: c.name.clone(),
        output: o.variable.name.clone(),
        what: what.to_string(),
    };
    let ops = o.operators(c.operators);
    if let Some(n) = o.resolution {
        if sampled_in_closed_form(c, o) {
            return Ok(sampled_closed_form(e, c, o, conclusions, n));
        }
        return Ok(sampled(
            e,
            o,
            conclusions,
            ops.implication,
            ops.aggregation,
            n,
        ));
    }
    if let Some(t) = o
        .variable
        .terms
        .iter()
        .find(|t| !t.shape.is_piecewise_linear())
    {
        return Err(unsupported(&format!(
            "the curved term `{}` ({}) has no closed-form integral; add `resolution = N` to the output to compile it sampled at N midpoints (the engine then samples it the same way)",
            t.name,
            t.shape.keyword()
        )));
    }
    if ops.aggregation == Aggregation::ProbSum {
        return Err(unsupported(
            "`aggregation = probsum` makes the set's pieces nonlinear; add `resolution = N` to the output to compile it sampled at N midpoints (the engine then samples it the same way)",
        ));
    }
    if !ops.implication.is_closed_form() || !ops.aggregation.is_closed_form() {
        let what = if ops.implication.is_closed_form() {
            format!(
                "aggregation = {}",
                crate::formats::fz::aggregation(ops.aggregation)
            )
        } else {
            format!(
                "implication = {}",
                crate::formats::fz::implication(ops.implication)
            )
        };
        return Err(unsupported(&format!(
            "`{what}` makes the set's pieces nonlinear or discontinuous; add `resolution = N` to the output to compile it sampled at N midpoints (the engine then samples it the same way)"
        )));
    }
    let range = o.variable.range;
    let default = e.fallback(o);
    let Some(pieces) = aggregated_pieces(e, c, o, conclusions) else {
        return Ok(e.bind(default));
    };
    let zero = e.lit(0.0);
    let lo = e.lit(range.lo);
    let (lo_v, hi_v) = (lo.clone(), e.lit(range.hi));
    let value = match o.defuzzifier {
        Defuzzifier::Centroid => {
            // Twice the area and six times the moment about `lo`: the constant factors of the
            // trapezoid formulas are applied once, at the end.
            let (two, three) = (e.lit(2.0), e.lit(3.0));
            let mut area2 = e.bind(quote!(#zero));
            let mut moment6 = e.bind(quote!(#zero));
            for Piece {
                u, v, mu_u, mu_v, ..
            } in &pieces
            {
                let h = e.bind(quote!(#v - #u));
                area2 = e.bind(quote!(#area2 + #h * (#mu_u + #mu_v)));
                moment6 = e.bind(quote!(
                    #moment6 + #h * ((#u - #lo) * (#two * #mu_u + #mu_v) + (#v - #lo) * (#mu_u + #two * #mu_v))
                ));
            }
            let centroid = e.bind(quote!(#lo + #moment6 / (#three * #area2)));
            quote!(select(#area2 > #zero, #centroid, #default))
        }
        Defuzzifier::Bisector => bisector(e, &pieces, &lo_v, &hi_v, &default),
        _ => maxima(e, &pieces, o.defuzzifier, &default),
    };
    let value = e.bind(value);
    Ok(clamped(e, o, value))
}

/// The aggregated set of a piecewise-linear output as linear pieces that tile its range, in
/// order (`None` when no rule concludes any of its terms).
fn aggregated_pieces(
    e: &mut Emitter,
    c: &Controller,
    o: &Output,
    conclusions: &[(usize, Slot)],
) -> Option<Vec<Piece>> {
    let ops = o.operators(c.operators);
    let range = o.variable.range;
    let mut used: Vec<usize> = conclusions.iter().map(|(t, _)| *t).collect();
    used.sort_unstable();
    used.dedup();
    if used.is_empty() {
        return None;
    }

    // With max aggregation, conclusions naming one term combine into one degree first:
    // max_r min(d_r, m) = min(max_r d_r, m), and likewise for the product.
    let zero = e.lit(0.0);
    let merged: Vec<(usize, Slot)> = if ops.aggregation == Aggregation::Max {
        strongest_per_term(e, conclusions)
    } else {
        conclusions.to_vec()
    };

    let shapes: Vec<&Shape> = o.variable.terms.iter().map(|t| &t.shape).collect();
    // Crossings of the terms' lines are candidates inside the cuts, not cuts of their own:
    // half as many cuts to integrate for a partition of triangles.
    let cuts = static_cuts(range.lo, range.hi, &used, &shapes);
    let mut pieces: Vec<Piece> = Vec::new();
    for w in cuts.windows(2) {
        let (p, q) = (w[0], w[1]);
        let lines: Vec<Line> = used
            .iter()
            .map(|t| line(shapes[*t], *t, p, q))
            .filter(|l| l.at_p != 0.0 || l.at_q != 0.0)
            .collect();
        let p_id = e.bind_constant(p);
        let q_id = e.bind_constant(q);
        if lines.is_empty() {
            let z = e.bind(quote!(#zero));
            pieces.push(Piece {
                empty: true,
                ..Piece::sloped(p_id, q_id, z, z, 0.0)
            });
            continue;
        }
        if ops.implication == Implication::Min {
            if let Some(clipped) = lone_line(e, &lines, &merged, p, q, p_id, q_id) {
                pieces.extend(clipped);
                continue;
            }
        }
        if ops.implication == Implication::Min && ops.aggregation == Aggregation::Max {
            if let Some(envelope) = valley(e, &lines, &merged, p, q, p_id, q_id) {
                pieces.extend(envelope);
                continue;
            }
        }
        let (candidates, own_clips) =
            candidates(e, &lines, &merged, ops.implication, ops.aggregation, p, q);
        let sorted = sorting_network(e, candidates);
        let mut points = vec![p_id];
        points.extend(sorted);
        points.push(q_id);
        let values: Vec<Slot> = points
            .iter()
            .map(|x| {
                let value = aggregated_at(
                    e,
                    &lines,
                    &merged,
                    &own_clips,
                    ops.implication,
                    ops.aggregation,
                    p,
                    q,
                    x,
                );
                e.bind(value)
            })
            .collect();
        for i in 0..points.len() - 1 {
            let (u, v) = (points[i], points[i + 1]);
            let (mu_u, mu_v) = (values[i], values[i + 1]);
            if ops.aggregation == Aggregation::BoundedSum {
                // The unbounded sum is linear on [u, v]; split where it crosses 1.
                let one = e.lit(1.0);
                let cross = e.bind(
                    quote!((#u + (#one - #mu_u) * (#v - #u) / (#mu_v - #mu_u)).at_least(#u).at_most(#v)),
                );
                // A zero-width piece would give 0/0, which `min` would turn into 1.
                let fraction = e.bind(quote!(select(#v > #u, (#cross - #u) / (#v - #u), #zero)));
                let at_cross = e.bind(quote!((#mu_u + (#mu_v - #mu_u) * #fraction).at_most(#one)));
                let bu = e.bind(quote!(#mu_u.at_most(#one)));
                let bv = e.bind(quote!(#mu_v.at_most(#one)));
                pieces.push(Piece::new(u, cross, bu, at_cross));
                pieces.push(Piece::new(cross, v, at_cross, bv));
            } else {
                pieces.push(Piece::new(u, v, mu_u, mu_v));
            }
        }
    }

    Some(pieces)
}

/// One degree per concluded term, in term order: the largest of the conclusions naming it.
/// Under `max` aggregation with `min` or `prod` implication this changes no value:
/// `max_r min(d_r, m) = min(max_r d_r, m)`, and likewise for the product.
fn strongest_per_term(e: &mut Emitter, conclusions: &[(usize, Slot)]) -> Vec<(usize, Slot)> {
    let mut terms: Vec<usize> = conclusions.iter().map(|(t, _)| *t).collect();
    terms.sort_unstable();
    terms.dedup();
    let zero = e.lit(0.0);
    terms
        .into_iter()
        .map(|t| {
            let mut d = e.bind(quote!(#zero));
            for (_, degree) in conclusions.iter().filter(|(u, _)| *u == t) {
                d = e.bind(quote!(#d.at_least(#degree)));
            }
            (t, d)
        })
        .collect()
}

/// Cut points known at compile time: the range's ends and the used terms' vertices inside it.
fn static_cuts(lo: f64, hi: f64, used: &[usize], shapes: &[&Shape]) -> Vec<f64> {
    let mut cuts = vec![lo, hi];
    for t in used {
        cuts.extend(
            shapes[*t]
                .breakpoints()
                .into_iter()
                .filter(|x| *x > lo && *x < hi),
        );
    }
    sort_unique(&mut cuts);
    cuts
}

fn sort_unique(v: &mut Vec<f64>) {
    v.sort_by(f64::total_cmp);
    v.dedup();
}

/// The term's line on `[p, q]`, read from two interior points so that vertical edges at the
/// cut's ends do not leak in (as the reference engine does).
fn line(shape: &Shape, term: usize, p: f64, q: f64) -> Line {
    let h = q - p;
    let m1 = shape.membership(p + 0.25 * h);
    let m2 = shape.membership(p + 0.75 * h);
    let slope = 2.0 * (m2 - m1);
    let at_p = m1 - 0.25 * slope;
    Line {
        term,
        at_p,
        at_q: at_p + slope,
    }
}

/// One line clipped at its one degree on `[p, q]`: two pieces split at the clip point, with the
/// knots' values from constants and the degree only (`None` for any other cut).
///
/// The value at the clamped clip point is `min(d, line at the end the line rises to)`: `d` when
/// the clip lies in the cut or before it, the line's end value when the line stays below `d`.
fn lone_line(
    e: &mut Emitter,
    lines: &[Line],
    degrees: &[(usize, Slot)],
    p: f64,
    q: f64,
    p_id: Slot,
    q_id: Slot,
) -> Option<Vec<Piece>> {
    let [l] = lines else {
        return None;
    };
    let mut own = degrees.iter().filter(|(t, _)| *t == l.term);
    let (Some((_, d)), None) = (own.next(), own.next()) else {
        return None;
    };
    let (at_p, at_q) = (e.lit(l.at_p), e.lit(l.at_q));
    let mu_p = e.bind(quote!(#d.at_most(#at_p)));
    let mu_q = e.bind(quote!(#d.at_most(#at_q)));
    if l.at_p == l.at_q {
        return Some(vec![Piece::sloped(p_id, q_id, mu_p, mu_q, 0.0)]);
    }
    let slope = (l.at_q - l.at_p) / (q - p);
    let (p_l, q_l) = (e.lit(p), e.lit(q));
    let per_unit = e.lit((q - p) / (l.at_q - l.at_p));
    let clip = e.bind(quote!((#p_l + (#d - #at_p) * #per_unit).at_least(#p_l).at_most(#q_l)));
    Some(if l.at_q > l.at_p {
        vec![
            Piece::sloped(p_id, clip, mu_p, mu_q, slope),
            Piece::sloped(clip, q_id, mu_q, mu_q, 0.0),
        ]
    } else {
        vec![
            Piece::sloped(p_id, clip, mu_p, mu_p, 0.0),
            Piece::sloped(clip, q_id, mu_p, mu_q, slope),
        ]
    })
}

/// The max-min envelope of one falling and one rising line on `[p, q]`, without sorting.
///
/// The clipped falling line `f = min(d_a, a)` never rises and the clipped rising one
/// `g = min(d_b, b)` never falls, so `max(f, g)` is `f` up to the one point `X` where they meet and
/// `g` after it: four linear pieces, `f`'s plateau, `a`, `b`, `g`'s plateau, with `X` in closed
/// form. `None` when the cut's lines are not of that form (the general path handles them).
fn valley(
    e: &mut Emitter,
    lines: &[Line],
    degrees: &[(usize, Slot)],
    p: f64,
    q: f64,
    p_id: Slot,
    q_id: Slot,
) -> Option<Vec<Piece>> {
    let [first, second] = lines else {
        return None;
    };
    let falls = |l: &Line| l.at_q < l.at_p;
    let rises = |l: &Line| l.at_q > l.at_p;
    let (a, b) = if falls(first) && rises(second) {
        (first, second)
    } else if falls(second) && rises(first) {
        (second, first)
    } else {
        return None;
    };
    let degree = |t: usize| {
        degrees
            .iter()
            .find(|(term, _)| *term == t)
            .map(|(_, d)| *d)
            .expect("every line has a degree")
    };
    let (d_a, d_b) = (degree(a.term), degree(b.term));
    let (p_l, q_l) = (e.lit(p), e.lit(q));
    // Where a line reaches a level, unclamped: p + (level - at_p) * (q - p) / (at_q - at_p).
    let reach = |e: &mut Emitter, l: &Line, level: &Slot| {
        let (at_p, per_unit) = (e.lit(l.at_p), e.lit((q - p) / (l.at_q - l.at_p)));
        quote!((#p_l + (#level - #at_p) * #per_unit))
    };
    // The lines' own crossing, fixed at compile time (they cross inside the cut or not at all).
    // As a fraction of the cut, unclamped: one line falls and the other rises, so they meet once.
    let (d0, d1) = (a.at_p - b.at_p, a.at_q - b.at_q);
    let crossing_t = d0 / (d0 - d1);
    let crossing = e.lit(p + (q - p) * crossing_t);
    // f >= g  <=>  (d_a >= d_b or b <= d_a) and (a >= d_b or a >= b); X is the last such x.
    let a_at_db = reach(e, a, &d_b);
    let b_at_da = reach(e, b, &d_a);
    let inf = e.lit(f64::INFINITY);
    let plateau_bound = e.bind(quote!(select(#d_a >= #d_b, #inf, #b_at_da)));
    let x = e.bind(quote!(#a_at_db
        .at_least(#crossing)
        .at_most(#plateau_bound)
        .at_least(#p_l)
        .at_most(#q_l)));
    let a_at_da = reach(e, a, &d_a);
    let b_at_db = reach(e, b, &d_b);
    let a_end = e.bind(quote!(#a_at_da.at_least(#p_l).at_most(#x)));
    let b_start = e.bind(quote!(#b_at_db.at_least(#x).at_most(#q_l)));
    // The values at the knots from constants and degrees only: a line read back at its own clip
    // point loses digits to cancellation, and the maxima need plateaus at exactly their level.
    let (a_p, b_q) = (e.lit(a.at_p), e.lit(b.at_q));
    let f_p = e.bind(quote!(#d_a.at_most(#a_p)));
    let g_q = e.bind(quote!(#d_b.at_most(#b_q)));
    // max(f, g) at X: where they meet, min(d_a, d_b, the lines' crossing value); if they would
    // meet outside the cut, the larger end value, which then exceeds that minimum.
    let (a_q, b_p) = (e.lit(a.at_q), e.lit(b.at_p));
    let lines_meet = e.lit(a.at_p + (a.at_q - a.at_p) * (crossing_t));
    let top = e.bind(quote!(#d_a
        .at_most(#d_b)
        .at_most(#lines_meet)
        .at_least(#d_a.at_most(#a_q))
        .at_least(#d_b.at_most(#b_p))));
    let slope = |l: &Line| (l.at_q - l.at_p) / (q - p);
    Some(vec![
        Piece::sloped(p_id, a_end, f_p, f_p, 0.0),
        Piece::sloped(a_end, x, f_p, top, slope(a)),
        Piece::sloped(x, b_start, top, g_q, slope(b)),
        Piece::sloped(b_start, q_id, g_q, g_q, 0.0),
    ])
}

/// The points of `[p, q]` where the aggregate may kink, clamped into the cut; and, for `min`
/// implication, where each line meets its own degree, unclamped (see [`aggregated_at`]).
fn candidates(
    e: &mut Emitter,
    lines: &[Line],
    degrees: &[(usize, Slot)],
    implication: Implication,
    aggregation: Aggregation,
    p: f64,
    q: f64,
) -> (Vec<Slot>, Vec<(usize, Slot, Slot)>) {
    let (p_l, q_l) = (e.lit(p), e.lit(q));
    let mut out = Vec::new();
    let mut own_clips = Vec::new();
    match implication {
        Implication::Min => {
            for l in lines.iter().filter(|l| l.at_q != l.at_p) {
                let (at_p, per_unit) = (e.lit(l.at_p), e.lit((q - p) / (l.at_q - l.at_p)));
                // Clip points: where this line meets a level. With max aggregation every level
                // matters (a clipped neighbour's plateau), otherwise only the term's own.
                let levels = degrees.iter().filter(|(t, _)| {
                    aggregation == Aggregation::Max && lines.iter().any(|m| m.term == *t)
                        || *t == l.term
                });
                for (t, d) in levels {
                    let raw = e.bind(quote!(#p_l + (#d - #at_p) * #per_unit));
                    out.push(e.bind(quote!(#raw.at_least(#p_l).at_most(#q_l))));
                    if *t == l.term {
                        own_clips.push((l.term, *d, raw));
                    }
                }
            }
            if aggregation == Aggregation::Max {
                // Where two unclipped lines cross, the upper envelope switches: a fixed point.
                for (i, a) in lines.iter().enumerate() {
                    for b in &lines[i + 1..] {
                        let (d0, d1) = (a.at_p - b.at_p, a.at_q - b.at_q);
                        if d0 * d1 < 0.0 {
                            let x = e.lit(p + (q - p) * d0 / (d0 - d1));
                            out.push(e.bind(x));
                        }
                    }
                }
            }
        }
        Implication::Prod if aggregation == Aggregation::Max => {
            let slope = |l: &Line| (l.at_q - l.at_p) / (q - p);
            for (i, a) in lines.iter().enumerate() {
                for b in &lines[i + 1..] {
                    if a.at_p == b.at_p && a.at_q == b.at_q {
                        continue;
                    }
                    let da = &degrees
                        .iter()
                        .find(|(t, _)| *t == a.term)
                        .expect("every line has a degree")
                        .1;
                    let db = &degrees
                        .iter()
                        .find(|(t, _)| *t == b.term)
                        .expect("every line has a degree")
                        .1;
                    let (ap, ak, bp, bk) = (
                        e.lit(a.at_p),
                        e.lit(slope(a)),
                        e.lit(b.at_p),
                        e.lit(slope(b)),
                    );
                    // d_a (ap + ak t) = d_b (bp + bk t), t = x - p; 0/0 clamps to p.
                    out.push(e.bind(quote!(
                        (#p_l + (#db * #bp - #da * #ap) / (#da * #ak - #db * #bk)).at_least(#p_l).at_most(#q_l)
                    )));
                }
            }
        }
        Implication::Prod => {}
        _ => unreachable!("`defuzzified` compiles only min and prod implication, and max, sum and bounded_sum aggregation, exactly"),
    }
    (out, own_clips)
}

/// Orders values with compare-exchange steps of `min` / `max` (a bubble network).
fn sorting_network(e: &mut Emitter, mut values: Vec<Slot>) -> Vec<Slot> {
    let n = values.len();
    for pass in 0..n {
        for j in 0..n.saturating_sub(1 + pass) {
            let (a, b) = (values[j], values[j + 1]);
            values[j] = e.bind(quote!(#a.at_most(#b)));
            values[j + 1] = e.bind(quote!(#a.at_least(#b)));
        }
    }
    values
}

/// The aggregated membership at `x` in `[p, q]` (before `bounded_sum`'s cap).
#[allow(clippy::too_many_arguments)]
fn aggregated_at(
    e: &mut Emitter,
    lines: &[Line],
    degrees: &[(usize, Slot)],
    own_clips: &[(usize, Slot, Slot)],
    implication: Implication,
    aggregation: Aggregation,
    p: f64,
    q: f64,
    x: &Slot,
) -> TokenStream {
    let p_l = e.lit(p);
    let ty = e.float_type();
    let mut terms = Vec::new();
    for (t, d) in degrees {
        let Some(l) = lines.iter().find(|l| l.term == *t) else {
            continue;
        };
        let (at_p, slope) = (e.lit(l.at_p), e.lit((l.at_q - l.at_p) / (q - p)));
        let m = quote!((#at_p + #slope * (#x - #p_l)));
        let clip = own_clips
            .iter()
            .find(|(term, degree, _)| term == t && degree == d)
            .map(|(_, _, raw)| raw);
        terms.push(match (implication, clip) {
            // On the clipped side of its own clip point the value is the degree itself: read
            // back from the line it would lose digits, and the maxima need exact plateaus. The
            // clip point is compared unclamped, so a candidate clamped to the cut's end does not
            // count as reaching the level.
            // `d * flag` with a 0/1 float flag stays in the float registers, unlike a select.
            (Implication::Min, Some(raw)) if l.at_q > l.at_p => {
                quote!(#d.at_most(#m).at_least(#d * ((#x >= #raw) as u8 as #ty)))
            }
            (Implication::Min, Some(raw)) => {
                quote!(#d.at_most(#m).at_least(#d * ((#x <= #raw) as u8 as #ty)))
            }
            (Implication::Min, None) => quote!(#d.at_most(#m)),
            (Implication::Prod, _) => quote!(#d * #m),
            _ => unreachable!("`defuzzified` compiles only min and prod implication, and max, sum and bounded_sum aggregation, exactly"),
        });
    }
    let zero = e.lit(0.0);
    terms
        .into_iter()
        .fold(quote!(#zero), |acc, t| match aggregation {
            Aggregation::Max => quote!((#acc).at_least(#t)),
            _ => quote!(#acc + #t),
        })
}

/// Two sweeps that stop at half the area (less 1e-12 of it), as in the reference engine.
fn bisector(
    e: &mut Emitter,
    pieces: &[Piece],
    lo: &TokenStream,
    hi: &TokenStream,
    default: &TokenStream,
) -> TokenStream {
    let (zero, half, two) = (e.lit(0.0), e.lit(0.5), e.lit(2.0));
    let shrink = e.lit(1.0 - 1e-12);
    let areas: Vec<(Slot, Slot, Slot)> = pieces
        .iter()
        .map(
            |Piece {
                 u, v, mu_u, mu_v, ..
             }| {
                let w = e.bind(quote!(#v - #u));
                let area = e.bind(quote!(#w * (#mu_u + #mu_v) * #half));
                // The slope; a zero-width piece has none.
                let slope = e.bind(quote!(select(#w > #zero, (#mu_v - #mu_u) / #w, #zero)));
                (w, area, slope)
            },
        )
        .collect();
    let mut total = e.bind(quote!(#zero));
    for (_, a, _) in &areas {
        total = e.bind(quote!(#total + #a));
    }
    let target = e.bind(quote!(#total * #half * #shrink));
    // s with c0 s + c1 s^2 / 2 = t, without cancellation; 0 when the piece has no value.
    let solve = |e: &mut Emitter, c0: &Slot, c1: &Slot, t: &Slot, w: &Slot| {
        let root = e.sqrt(quote!((#c0 * #c0 + #two * #c1 * #t).at_least(#zero)));
        let den = e.bind(quote!(#c0 + #root));
        let s = e.bind(quote!(#two * #t / #den));
        e.bind(quote!(select(#den > #zero, #s.at_least(#zero).at_most(#w), #zero)))
    };
    let mut from_left = e.bind(quote!(#lo));
    let mut cumulative = e.bind(quote!(#zero));
    for (piece, (w, a, slope)) in pieces.iter().zip(&areas) {
        let left = e.bind(quote!(#target - #cumulative));
        let t = e.bind(quote!(#left.at_least(#zero)));
        let s = solve(e, &piece.mu_u, slope, &t, w);
        from_left = e.bind(quote!(#from_left + select(#left >= #a, #w, #s)));
        cumulative = e.bind(quote!(#cumulative + #a));
    }
    let mut from_right = e.bind(quote!(#hi));
    cumulative = e.bind(quote!(#zero));
    for (piece, (w, a, slope)) in pieces.iter().zip(&areas).rev() {
        let left = e.bind(quote!(#target - #cumulative));
        let t = e.bind(quote!((#a - #left).at_least(#zero)));
        let s = solve(e, &piece.mu_u, slope, &t, w);
        let partial = e.bind(quote!(select(#left <= #zero, #zero, #w - #s)));
        from_right = e.bind(quote!(#from_right - select(#left >= #a, #w, #partial)));
        cumulative = e.bind(quote!(#cumulative + #a));
    }
    let middle = e.bind(quote!((#from_left + #from_right) * #half));
    quote!(select(#total > #zero, #middle, #default))
}

/// Smallest, largest or mean of the points where the set is within 4 ulps of its height.
fn maxima(e: &mut Emitter, pieces: &[Piece], d: Defuzzifier, default: &TokenStream) -> TokenStream {
    let ty = e.float_type();
    let zero = e.lit(0.0);
    let mut points: Vec<(Slot, Slot)> = Vec::new();
    for piece in pieces {
        points.push((piece.u, piece.mu_u));
        points.push((piece.v, piece.mu_v));
    }
    let mut height = e.bind(quote!(#zero));
    for (_, m) in &points {
        height = e.bind(quote!(#height.at_least(#m)));
    }
    let four = e.lit(4.0);
    let threshold = e.bind(quote!(#height * (1.0 - #four * #ty::EPSILON)));
    let mut smallest = e.bind(quote!(#ty::INFINITY));
    let mut largest = e.bind(quote!(#ty::NEG_INFINITY));
    for (x, m) in &points {
        smallest = e.bind(quote!(#smallest.at_most(select(#m >= #threshold, #x, #ty::INFINITY))));
        largest =
            e.bind(quote!(#largest.at_least(select(#m >= #threshold, #x, #ty::NEG_INFINITY))));
    }
    let half = e.lit(0.5);
    let value = match d {
        Defuzzifier::SmallestOfMaximum => quote!(#smallest),
        Defuzzifier::LargestOfMaximum => quote!(#largest),
        // As `engine::exact::mean_of_maximum`: the pieces flat at the height, by width.
        _ => {
            let (mut width, mut moment) = (e.bind(quote!(#zero)), e.bind(quote!(#zero)));
            for piece in pieces {
                let (u, v, mu_u, mu_v) = (piece.u, piece.v, piece.mu_u, piece.mu_v);
                let flat = quote!((#mu_u >= #threshold) & (#mu_v >= #threshold));
                let w = e.bind(quote!(select(#flat, #v - #u, #zero)));
                width = e.bind(quote!(#width + #w));
                moment = e.bind(quote!(#moment + #w * (#u + #v) * #half));
            }
            quote!(select(#width > #zero, #moment / #width, (#smallest + #largest) * #half))
        }
    };
    let value = e.bind(value);
    quote!(select(#height > #zero, #value, #default))
}

/// Whether a sampled output's centroid is summed in closed form ([`sampled_closed_form`]):
/// every term piecewise linear and continuous, and min or prod implication with max, sum or
/// bounded-sum aggregation, so that the aggregated set is linear between knots.
pub(super) fn sampled_in_closed_form(c: &Controller, o: &Output) -> bool {
    let ops = o.operators(c.operators);
    let Some(n) = o.resolution else {
        return false;
    };
    // The grid index is found by rounding with 2^52 (2^23 in f32): far below that.
    let few_enough = (2..=1 << 22).contains(&n);
    few_enough
        && o.defuzzifier == Defuzzifier::Centroid
        && ops.implication.is_closed_form()
        && ops.aggregation.is_closed_form()
        && ops.aggregation != Aggregation::ProbSum
        && o.variable.terms.iter().all(|t| {
            continuous_piecewise_linear(&t.shape, o.variable.range.lo, o.variable.range.hi)
        })
}

/// Whether `shape` is piecewise linear and continuous on `[lo, hi]`: at every vertex the lines
/// on both sides meet its membership, so a sample exactly at a vertex reads what its line says.
fn continuous_piecewise_linear(shape: &Shape, lo: f64, hi: f64) -> bool {
    if !shape.is_piecewise_linear() {
        return false;
    }
    let mut cuts = vec![lo, hi];
    cuts.extend(
        shape
            .breakpoints()
            .into_iter()
            .filter(|x| *x > lo && *x < hi),
    );
    sort_unique(&mut cuts);
    cuts.windows(2).all(|w| {
        let l = line(shape, 0, w[0], w[1]);
        (l.at_p - shape.membership(w[0])).abs() <= 1e-12
            && (l.at_q - shape.membership(w[1])).abs() <= 1e-12
    })
}

/// A sampled centroid in closed form: the aggregated set is linear on each piece, so its sum
/// and first moment over the grid points inside a piece are arithmetic series, found from the
/// grid indices of the piece's ends (rounded without a branch). The same grid and weights as
/// [`sampled`], so the same answer to rounding, at the cost of the exact path.
fn sampled_closed_form(
    e: &mut Emitter,
    c: &Controller,
    o: &Output,
    conclusions: &[(usize, Slot)],
    n: u32,
) -> Slot {
    let range = o.variable.range;
    let default = e.fallback(o);
    let Some(pieces) = aggregated_pieces(e, c, o, conclusions) else {
        return e.bind(default);
    };
    let ty = e.float_type();
    let (zero, one, half) = (e.lit(0.0), e.lit(1.0), e.lit(0.5));
    let lo = e.lit(range.lo);
    // Midpoints: x_i = lo + (i + 1/2) h, i < n. Endpoints: x_i = lo + i h, i < n - 1, here,
    // and the sample at `hi` (the last piece's end) added on its own, since an index computed
    // from `hi` may round below n - 1.
    let (cells, offset, last_index) = match o.grid {
        Grid::Midpoints => (f64::from(n), 0.5, f64::from(n)),
        Grid::Endpoints => (f64::from(n - 1), 0.0, f64::from(n - 1)),
    };
    let h_value = (range.hi - range.lo) / cells;
    let (h, per_h, offset_l, last) = (
        e.lit(h_value),
        e.lit(1.0 / h_value),
        e.lit(offset),
        e.lit(last_index),
    );
    let (half_h, h2_sixth) = (e.lit(h_value * 0.5), e.lit(h_value * h_value / 6.0));
    // A knot known at compile time is a literal, so that what depends on it folds.
    let value = |e: &Emitter, x: Slot| match e.constant(x) {
        Some(known) => e.lit(known),
        None => quote!(#x),
    };
    // Adding and subtracting 2^52 (2^23) rounds a non-negative float to an integer.
    let magic = e.lit(match e.float() {
        super::Float::F64 => 4_503_599_627_370_496.0,
        super::Float::F32 => 8_388_608.0,
    });
    // The first grid index at or after each knot; a knot shared by two pieces is one slot.
    // For a knot known at compile time the same arithmetic runs here, in the same precision,
    // so that it agrees with a knot computed at run time that lands on it.
    let float = e.float();
    let static_index = |x: f64| -> f64 {
        match float {
            super::Float::F64 => ((x - range.lo) * (1.0 / h_value) - offset)
                .max(0.0)
                .min(last_index)
                .ceil(),
            super::Float::F32 => {
                let t = (x as f32 - range.lo as f32) * (1.0 / h_value) as f32 - offset as f32;
                f64::from(t.max(0.0).min(last_index as f32).ceil())
            }
        }
    };
    let mut indices: Vec<(Slot, TokenStream)> = Vec::new();
    let mut index_of = |e: &mut Emitter, x: Slot| -> TokenStream {
        if let Some((_, k)) = indices.iter().find(|(y, _)| *y == x) {
            return k.clone();
        }
        let k = match e.constant(x) {
            Some(known) => e.lit(static_index(known)),
            None => {
                let t = e
                    .bind(quote!(((#x - #lo) * #per_h - #offset_l).at_least(#zero).at_most(#last)));
                let nearest = e.bind(quote!((#t + #magic) - #magic));
                let k = e.bind(quote!(#nearest + ((#nearest < #t) as u8 as #ty)));
                quote!(#k)
            }
        };
        indices.push((x, k.clone()));
        k
    };
    let mut area = e.bind(quote!(#zero));
    let mut moment = e.bind(quote!(#zero));
    for piece in &pieces {
        let Piece {
            u, v, mu_u, mu_v, ..
        } = piece;
        // A plateau at a known 0 adds `count * 0` and `0 * sums`: +0 to non-negative sums,
        // the same bits as leaving it out.
        let flat = piece.slope == Some(0.0);
        if piece.empty || (flat && e.constant(*mu_u) == Some(0.0)) {
            continue;
        }
        let (a, b) = (index_of(e, *u), index_of(e, *v));
        let count = e.bind(quote!(#b - #a));
        let slope = match piece.slope {
            Some(known) => e.lit(known),
            None => {
                // A zero-width piece has no sample and no slope.
                let width = e.bind(quote!(#v - #u));
                let s = e.bind(quote!(select(#width > #zero, (#mu_v - #mu_u) / #width, #zero)));
                quote!(#s)
            }
        };
        // Distances of the piece's samples from `u`: d0, d0 + h, ...; their sum and sum of
        // squares, with sum j = c (c - 1) / 2 and sum j^2 = (c - 1) c (2c - 1) / 6.
        let u_value = value(e, *u);
        let d0 = e.bind(quote!(#lo + (#a + #offset_l) * #h - #u_value));
        let pairs = e.bind(quote!(#count * (#count - #one)));
        let t1 = e.bind(quote!(#count * #d0 + #pairs * #half_h));
        if flat {
            // No slope terms on a plateau: the products with 0 added nothing (the sums are
            // finite), and the sum of squares is not needed.
            let piece_area = e.bind(quote!(#count * #mu_u));
            area = e.bind(quote!(#area + #piece_area));
            moment = e.bind(quote!(#moment + (#u_value - #lo) * #piece_area + #mu_u * #t1));
            continue;
        }
        let t2 = e.bind(quote!(
            #count * #d0 * #d0 + #d0 * #pairs * #h + #pairs * (#count + #count - #one) * #h2_sixth
        ));
        let piece_area = e.bind(quote!(#count * #mu_u + #slope * #t1));
        area = e.bind(quote!(#area + #piece_area));
        moment =
            e.bind(quote!(#moment + (#u_value - #lo) * #piece_area + #mu_u * #t1 + #slope * #t2));
    }
    if o.grid == Grid::Endpoints {
        // The trapezoid rule: the sample at `lo` counts half, the one at `hi` (not counted
        // above) half.
        let first = pieces.first().expect("the pieces tile the range").mu_u;
        let end = pieces.last().expect("the pieces tile the range").mu_v;
        let width = e.lit(range.hi - range.lo);
        area = e.bind(quote!(#area - #half * #first + #half * #end));
        moment = e.bind(quote!(#moment + #half * #width * #end));
    }
    let centroid = e.bind(quote!(#lo + #moment / #area));
    let value = e.bind(quote!(select(#area > #zero, #centroid, #default)));
    clamped(e, o, value)
}

/// The same code with `at_most`/`at_least`/`select` as plain comparisons (`min_plain`, ...),
/// which vectorise: the branch-free forms are single scalar instructions or pass through `asm!`.
fn plain_selects(code: TokenStream) -> TokenStream {
    use proc_macro2::{Group, Ident, TokenTree};
    code.into_iter()
        .map(|tree| match tree {
            TokenTree::Group(g) => {
                let mut inner = Group::new(g.delimiter(), plain_selects(g.stream()));
                inner.set_span(g.span());
                TokenTree::Group(inner)
            }
            TokenTree::Ident(i) if i == "at_most" => Ident::new("min_plain", i.span()).into(),
            TokenTree::Ident(i) if i == "at_least" => Ident::new("max_plain", i.span()).into(),
            TokenTree::Ident(i) if i == "select" => Ident::new("select_plain", i.span()).into(),
            other => other,
        })
        .collect()
}

/// The most membership values tabulated for one sampled output.
const MAX_TABULATED: usize = 20_000;

/// An output with `resolution = N`: the aggregated set at N cell midpoints, as
/// `crate::engine::sampled` defines it, with loops of fixed trip count.
fn sampled(
    e: &mut Emitter,
    o: &Output,
    conclusions: &[(usize, Slot)],
    implication: Implication,
    aggregation: Aggregation,
    n: u32,
) -> Slot {
    let range = o.variable.range;
    let ty = e.float_type();
    let (lo, hi, default, zero, half) = (
        e.lit(range.lo),
        e.lit(range.hi),
        e.fallback(o),
        e.lit(0.0),
        e.lit(0.5),
    );
    let n_lit = proc_macro2::Literal::u32_unsuffixed(n);
    let grid = o.grid;
    let (h, point) = match grid {
        Grid::Midpoints => {
            let h = e.lit((range.hi - range.lo) / f64::from(n));
            (h.clone(), quote!(#lo + (i as #ty + #half) * #h))
        }
        Grid::Endpoints => {
            let h = e.lit((range.hi - range.lo) / f64::from(n - 1));
            (
                h.clone(),
                quote!(select(i + 1 == #n_lit, #hi, #lo + i as #ty * #h)),
            )
        }
    };
    // The aggregated set at the grid points, one pass per conclusion over an array, in rule
    // order as the engine folds them. A conclusion whose degree is 0 adds nothing (every
    // s-norm has 0 as identity and every t-norm gives 0 with it), so its pass is skipped; under
    // `max` aggregation with `min`/`prod` implication, conclusions naming one term combine
    // into one pass first (`max_r min(d_r, m) = min(max_r d_r, m)`, exactly).
    let samples = e.fresh_item("samples");
    e.statements
        .push(quote!(let mut #samples: [#ty; #n_lit] = [#zero; #n_lit];));
    let merged: Vec<(usize, Slot)> = if aggregation == Aggregation::Max
        && matches!(implication, Implication::Min | Implication::Prod)
    {
        strongest_per_term(e, conclusions)
    } else {
        conclusions.to_vec()
    };
    // A curved term's memberships at the sample points are constants: tabulated here, once
    // per term, instead of `exp`/`powf` at every sample of every evaluation.
    // Where the tables would be too large for the source (10^5 samples of many terms), the
    // loop computes the memberships instead.
    let mut curved: Vec<usize> = merged
        .iter()
        .map(|(t, _)| *t)
        .filter(|t| !o.variable.terms[*t].shape.is_piecewise_linear())
        .collect();
    curved.sort_unstable();
    curved.dedup();
    let tabulate = curved.len() * n as usize <= MAX_TABULATED;
    let mut tables: Vec<(usize, proc_macro2::Ident)> = Vec::new();
    for (t, d) in &merged {
        let shape = &o.variable.terms[*t].shape;
        let m = if shape.is_piecewise_linear() || !tabulate {
            // Grid points may round just outside the range: no domain is assumed.
            let unbounded = (f64::NEG_INFINITY, f64::INFINITY);
            let p = super::shapes::known(shape);
            super::shapes::membership(e, shape, &p, &quote!(x), unbounded)
        } else {
            let table = match tables.iter().find(|(u, _)| u == t) {
                Some((_, name)) => name.clone(),
                None => {
                    let name = e.fresh_item("SAMPLED_MEMBERSHIP");
                    // The engine's own table on the loops' grid (in f64: the f32 table is the
                    // f64 membership rounded once).
                    let values: Vec<TokenStream> =
                        crate::engine::sampled::table(range, shape, n, grid)
                            .into_iter()
                            .map(|m| e.lit(m))
                            .collect();
                    e.statements
                        .push(quote!(const #name: [#ty; #n_lit] = [#(#values),*];));
                    tables.push((*t, name.clone()));
                    name
                }
            };
            quote!(#table[i])
        };
        let implied = e.implied(implication, &quote!(degree), &quote!(m));
        let combined = e.aggregate(aggregation, &quote!(#samples[i]), &quote!(implied));
        // Plain compare-and-select `min`/`max` here, which LLVM vectorises across samples.
        let body = plain_selects(quote!(
            let x: #ty = #point;
            let m: #ty = #m;
            let implied: #ty = #implied;
            #samples[i] = #combined;
        ));
        e.statements.push(quote!(
            if #d > #zero {
                let degree: #ty = #d;
                for i in 0..#n_lit { #body }
            }
        ));
    }
    let at = quote!(#samples[i]);
    if grid == Grid::Endpoints {
        let result = endpoint_defuzzified(e, o, &point, &at, n_lit);
        let value = e.bind(result);
        return clamped(e, o, value);
    }
    let result = match o.defuzzifier {
        Defuzzifier::Centroid => {
            // Four running sums of each kind, so that the additions do not wait on each other
            // (one chain is bound by the adder's latency, 1000 samples in about 1 us); the
            // grid points are the same numbers, `(k + 1/2) h` with `k` counted in floats.
            let (area, moment) = (e.bind(quote!(#zero)), e.bind(quote!(#zero)));
            let whole = n / 4 * 4;
            let (whole_lit, chunks) = (
                proc_macro2::Literal::u32_unsuffixed(whole),
                proc_macro2::Literal::u32_unsuffixed(n / 4),
            );
            let four = e.lit(4.0);
            e.statements.push(quote!({
                let mut areas: [#ty; 4] = [#zero; 4];
                let mut moments: [#ty; 4] = [#zero; 4];
                let mut base: #ty = #half;
                for chunk in 0..#chunks {
                    for j in 0..4 {
                        let m: #ty = #samples[4 * chunk + j];
                        let offset: #ty = (base + j as #ty) * #h;
                        areas[j] = areas[j] + m;
                        moments[j] = moments[j] + offset * m;
                    }
                    base = base + #four;
                }
                for i in #whole_lit..#n_lit {
                    let m: #ty = #samples[i];
                    areas[0] = areas[0] + m;
                    moments[0] = moments[0] + (i as #ty + #half) * #h * m;
                }
                #area = (areas[0] + areas[1]) + (areas[2] + areas[3]);
                #moment = (moments[0] + moments[1]) + (moments[2] + moments[3]);
            }));
            let centroid = e.bind(quote!(#lo + #moment / #area));
            quote!(select(#area > #zero, #centroid, #default))
        }
        Defuzzifier::Bisector => {
            let total = e.bind(quote!(#zero));
            e.statements
                .push(quote!(for i in 0..#n_lit { #total = #total + #at * #h; }));
            let shrink = e.lit(1.0 - 1e-12);
            let target = e.bind(quote!(#total * #half * #shrink));
            let (from_left, from_right) = (e.bind(quote!(#zero)), e.bind(quote!(#zero)));
            for (order, out) in [
                (quote!(0..#n_lit), from_left),
                (quote!((0..#n_lit).rev()), from_right),
            ] {
                e.statements.push(quote!({
                    let mut cumulative: #ty = #zero;
                    for i in #order {
                        let m: #ty = #at;
                        let area = m * #h;
                        let left = #target - cumulative;
                        let partial = select(m > #zero, left.at_least(#zero) / m, #zero);
                        #out = #out + select(left >= area, #h, partial);
                        cumulative = cumulative + area;
                    }
                }));
            }
            let middle = e.bind(quote!(((#lo + #from_left) + (#hi - #from_right)) * #half));
            quote!(select(#total > #zero, #middle, #default))
        }
        _ => {
            let height = e.bind(quote!(#zero));
            e.statements
                .push(quote!(for i in 0..#n_lit { #height = #height.at_least(#at); }));
            // Exactly equal (`engine::sampled`), as fuzzylite compares.
            let threshold = height;
            let value = match o.defuzzifier {
                Defuzzifier::SmallestOfMaximum | Defuzzifier::LargestOfMaximum => {
                    let smallest = e.bind(quote!(#ty::INFINITY));
                    let largest = e.bind(quote!(#ty::NEG_INFINITY));
                    e.statements.push(quote!(
                        for i in 0..#n_lit {
                            let x: #ty = #lo + (i as #ty + #half) * #h;
                            let m: #ty = #at;
                            #smallest = #smallest.at_most(select(m >= #threshold, x, #ty::INFINITY));
                            #largest = #largest.at_least(select(m >= #threshold, x, #ty::NEG_INFINITY));
                        }
                    ));
                    match o.defuzzifier {
                        Defuzzifier::SmallestOfMaximum => quote!(#smallest),
                        _ => quote!(#largest),
                    }
                }
                // The mean of every sample at the height (`engine::sampled`), its offsets from
                // `lo` summed as the engine sums them.
                _ => {
                    let (count, sum) = (e.bind(quote!(#zero)), e.bind(quote!(#zero)));
                    let one = e.lit(1.0);
                    e.statements.push(quote!(
                        for i in 0..#n_lit {
                            let x: #ty = #lo + (i as #ty + #half) * #h;
                            let m: #ty = #at;
                            let at_height = m >= #threshold;
                            #count = #count + select(at_height, #one, #zero);
                            #sum = #sum + select(at_height, x - #lo, #zero);
                        }
                    ));
                    quote!(#lo + #sum / #count)
                }
            };
            let value = e.bind(value);
            quote!(select(#height > #zero, #value, #default))
        }
    };
    let value = e.bind(result);
    clamped(e, o, value)
}

/// A sampled output's value clamped to the range against rounding; a NaN default stays NaN
/// (`f64::max` and `maxsd` would turn it into `lo`).
fn clamped(e: &mut Emitter, o: &Output, value: Slot) -> Slot {
    let (lo, hi) = (e.lit(o.variable.range.lo), e.lit(o.variable.range.hi));
    if o.default.is_nan() {
        return e.bind(quote!(select(#value != #value, #value, #value.at_least(#lo).at_most(#hi))));
    }
    e.bind(quote!(#value.at_least(#lo).at_most(#hi)))
}

/// The defuzzified value of an output with `samples = N`, as `crate::engine::sampled` defines it
/// on the grid with both ends: the trapezoid rule, the first sample past half the total, and all
/// samples equal to the largest.
fn endpoint_defuzzified(
    e: &mut Emitter,
    o: &Output,
    point: &TokenStream,
    at: &TokenStream,
    n_lit: proc_macro2::Literal,
) -> TokenStream {
    let ty = e.float_type();
    let (default, zero, half, one) = (e.fallback(o), e.lit(0.0), e.lit(0.5), e.lit(1.0));
    match o.defuzzifier {
        Defuzzifier::Centroid => {
            let (area, moment) = (e.bind(quote!(#zero)), e.bind(quote!(#zero)));
            e.statements.push(quote!(
                for i in 0..#n_lit {
                    let x: #ty = #point;
                    let m: #ty = #at;
                    let w: #ty = select(i == 0 || i + 1 == #n_lit, #half, #one);
                    #area = #area + w * m;
                    #moment = #moment + w * x * m;
                }
            ));
            let centroid = e.bind(quote!(#moment / #area));
            quote!(select(#area > #zero, #centroid, #default))
        }
        Defuzzifier::Bisector => {
            let total = e.bind(quote!(#zero));
            e.statements
                .push(quote!(for i in 0..#n_lit { #total = #total + #at; }));
            let first = e.bind(quote!(#ty::INFINITY));
            e.statements.push(quote!({
                let mut running: #ty = #zero;
                for i in 0..#n_lit {
                    let x: #ty = #point;
                    running = running + #at;
                    #first = #first.at_most(select(running >= #total * #half, x, #ty::INFINITY));
                }
            }));
            quote!(select(#total > #zero, #first, #default))
        }
        _ => {
            let height = e.bind(quote!(#zero));
            e.statements
                .push(quote!(for i in 0..#n_lit { #height = #height.at_least(#at); }));
            let smallest = e.bind(quote!(#ty::INFINITY));
            let largest = e.bind(quote!(#ty::NEG_INFINITY));
            let (count, sum) = (e.bind(quote!(#zero)), e.bind(quote!(#zero)));
            e.statements.push(quote!(
                for i in 0..#n_lit {
                    let x: #ty = #point;
                    let m: #ty = #at;
                    let top = m == #height;
                    #smallest = #smallest.at_most(select(top, x, #ty::INFINITY));
                    #largest = #largest.at_least(select(top, x, #ty::NEG_INFINITY));
                    #count = #count + select(top, #one, #zero);
                    #sum = #sum + select(top, x, #zero);
                }
            ));
            let value = match o.defuzzifier {
                Defuzzifier::SmallestOfMaximum => quote!(#smallest),
                Defuzzifier::LargestOfMaximum => quote!(#largest),
                _ => quote!(#sum / #count),
            };
            let value = e.bind(value);
            quote!(select(#height > #zero, #value, #default))
        }
    }
}
