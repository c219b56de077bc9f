//! How an input's terms cover its range: holes (FZW0201) and partition quality notes
//! (FZN0205 sum far from 1, FZN0206 weak overlap, FZN0207 heavy overlap).
//!
//! Holes come from the exact cell decomposition (sampled for curved terms). The quality notes
//! read the memberships at every term vertex plus [`GRID`] evenly spaced points; between
//! vertices a piecewise-linear sum is linear, so its extremes are among those points.

use super::cells::{Analysis, ZERO};
use super::{exact, list, num, Lint, LintCode, RegionPart};
use crate::ir::{Controller, Variable};

/// Evenly spaced points for the partition quality notes.
const GRID: usize = 1000;
/// FZN0205 below this sum (where some term is positive).
pub const SUM_LOW: f64 = 0.5;
/// FZN0205 above this sum.
pub const SUM_HIGH: f64 = 1.5;
/// FZN0206 when neighbouring terms never both reach this degree.
pub const OVERLAP_LOW: f64 = 0.1;
/// FZN0207 when neighbouring terms both reach this degree somewhere.
pub const OVERLAP_HIGH: f64 = 0.9;

/// The lints of every input.
pub(crate) fn lint(c: &Controller, a: &Analysis) -> Vec<Lint> {
    let mut found = Vec::new();
    for (v, cells) in c.inputs.iter().zip(&a.inputs) {
        let holes = cells.runs(|g| cells.groups[g].classes.iter().all(|&k| k == ZERO));
        if let Some(first) = holes.first() {
            let texts: Vec<String> = holes.iter().take(3).map(|h| h.text(&v.name)).collect();
            let mut more = if holes.len() > 3 {
                format!(" and {} more", holes.len() - 3)
            } else {
                String::new()
            };
            if !cells.exact {
                more.push_str(" (sampled: the input has a curved term)");
            }
            found.push(
                Lint::new(
                    LintCode::PartitionHole,
                    format!(
                        "every term of `{}` is 0 where {}{more}",
                        v.name,
                        list(&texts)
                    ),
                    v.name_span,
                )
                .with_primary(format!(
                    "at {} = {} no proposition about `{}` is true at all",
                    v.name,
                    exact(first.witness()),
                    v.name
                ))
                .with_help(
                    "widen the neighbouring terms until they overlap, or add a term for the hole",
                )
                .with_witness(vec![(v.name.clone(), first.witness())])
                .with_region(vec![RegionPart {
                    input: v.name.clone(),
                    intervals: holes.clone(),
                }]),
            );
        }
        found.extend(quality(v, &holes));
    }
    found
}

fn grid(v: &Variable) -> Vec<f64> {
    let (lo, hi) = (v.range.lo, v.range.hi);
    let mut xs: Vec<f64> = (0..=GRID)
        .map(|i| lo + (hi - lo) * i as f64 / GRID as f64)
        .collect();
    for t in &v.terms {
        xs.extend(
            t.shape
                .breakpoints()
                .into_iter()
                .filter(|x| *x >= lo && *x <= hi),
        );
    }
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs
}

fn quality(v: &Variable, holes: &[super::Interval]) -> Vec<Lint> {
    let mut found = Vec::new();
    let xs = grid(v);
    let m: Vec<Vec<f64>> = v
        .terms
        .iter()
        .map(|t| xs.iter().map(|&x| t.shape.membership(x)).collect())
        .collect();
    let sums: Vec<f64> = (0..xs.len())
        .map(|i| m.iter().map(|t| t[i]).sum())
        .collect();
    // Next to a hole the sum falls to 0 anyway; FZW0201 already says so.
    let worst_low = (0..xs.len())
        .filter(|&i| holes.is_empty() && sums[i] > 0.0 && sums[i] < SUM_LOW)
        .min_by(|&i, &j| sums[i].total_cmp(&sums[j]));
    let worst_high = (0..xs.len())
        .filter(|&i| sums[i] > SUM_HIGH)
        .max_by(|&i, &j| sums[i].total_cmp(&sums[j]));
    for i in worst_low.into_iter().chain(worst_high) {
        found.push(
            Lint::new(
                LintCode::PartitionSum,
                format!(
                    "the terms of `{}` sum to {} at {} = {}",
                    v.name,
                    num(sums[i]),
                    v.name,
                    num(xs[i])
                ),
                v.name_span,
            )
            .with_primary(format!(
                "memberships should sum to about 1 (here outside [{SUM_LOW}, {SUM_HIGH}])"
            ))
            .with_help(if sums[i] < SUM_LOW {
                "no term is clearly true there; widen the terms so neighbours cross near 0.5"
            } else {
                "several terms are strongly true at once; narrow them or remove a redundant one"
            })
            .with_witness(vec![(v.name.clone(), xs[i])]),
        );
    }
    // Neighbours in the order of their peaks (the middle of where each term is highest).
    let mut order: Vec<(f64, usize)> = m
        .iter()
        .enumerate()
        .map(|(t, values)| {
            let top = values.iter().copied().fold(0.0, f64::max);
            let at: Vec<f64> = xs
                .iter()
                .zip(values)
                .filter(|(_, y)| **y >= top && top > 0.0)
                .map(|(x, _)| *x)
                .collect();
            let centre = if at.is_empty() {
                f64::NAN
            } else {
                0.5 * (at[0] + at[at.len() - 1])
            };
            (centre, t)
        })
        .filter(|(centre, _)| centre.is_finite())
        .collect();
    order.sort_by(|p, q| p.0.total_cmp(&q.0));
    for pair in order.windows(2) {
        let ((ca, ta), (cb, tb)) = (pair[0], pair[1]);
        let (overlap, at) = (0..xs.len()).map(|i| (m[ta][i].min(m[tb][i]), xs[i])).fold(
            (0.0, f64::NAN),
            |best, p| if p.0 > best.0 { p } else { best },
        );
        let hole_between = holes.iter().any(|h| h.hi > ca && h.lo < cb);
        let (a, b) = (&v.terms[ta], &v.terms[tb]);
        if overlap < OVERLAP_LOW && !hole_between {
            found.push(
                Lint::new(
                    LintCode::WeakOverlap,
                    format!(
                        "neighbouring terms `{}` and `{}` of `{}` barely overlap (both at most {})",
                        a.name,
                        b.name,
                        v.name,
                        num(overlap)
                    ),
                    b.shape_span,
                )
                .with_primary("its rising side")
                .with_label(a.shape_span, "meets this term only near 0")
                .with_help(
                    "the output jumps where one term hands over to the next; let them cross \
                     near 0.5",
                ),
            );
        } else if overlap >= OVERLAP_HIGH {
            found.push(
                Lint::new(
                    LintCode::HeavyOverlap,
                    format!(
                        "neighbouring terms `{}` and `{}` of `{}` are both {} at {} = {}",
                        a.name,
                        b.name,
                        v.name,
                        num(overlap),
                        v.name,
                        num(at)
                    ),
                    b.shape_span,
                )
                .with_primary("almost the same as the other term here")
                .with_label(a.shape_span, "this term")
                .with_help(
                    "terms that are true together cannot tell inputs apart; move them apart or \
                     merge them",
                )
                .with_witness(vec![(v.name.clone(), at)]),
            );
        }
    }
    found
}
