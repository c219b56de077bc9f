//! Closed-form defuzzification of piecewise-linear output sets.
//!
//! The aggregated set is cut into pieces on which it is a polynomial in `t = x - a`: linear for
//! `max`, `sum` and `bounded_sum` aggregation, of degree up to the number of active conclusions
//! for `probsum`. Cuts are the terms' vertices, the points where a clipped term meets its
//! activation, the crossings of neighbouring implied sets (`max`) and the points where the sum
//! reaches 1 (`bounded_sum`). Each piece is then integrated exactly.

use super::{cuts, Activation};
use crate::ir::{Aggregation, Defuzzifier, Implication, Range};

/// A piece `[a, b]` of the aggregated set: `sum(poly[k] * (x - a)^k)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// Left end.
    pub a: f64,
    /// Right end.
    pub b: f64,
    /// Coefficients in `t = x - a`, lowest degree first.
    pub poly: Vec<f64>,
}

impl Piece {
    fn width(&self) -> f64 {
        self.b - self.a
    }

    /// The value at `a + t`.
    pub fn at(&self, t: f64) -> f64 {
        self.poly
            .iter()
            .rev()
            .fold(0.0, |acc, c| acc.mul_add(t, *c))
    }

    /// `integral_0^s P(t) dt`.
    fn integral_to(&self, s: f64) -> f64 {
        let mut power = s;
        let mut sum = 0.0;
        for (k, c) in self.poly.iter().enumerate() {
            sum += c * power / (k + 1) as f64;
            power *= s;
        }
        sum
    }

    /// The area and the centroid's offset from `a`, or `None` for a piece without area.
    fn area_and_centroid(&self) -> Option<(f64, f64)> {
        let w = self.width();
        // Sums of c_k w^k / (k + 1) and / (k + 2): the area and first moment divided by w and
        // w^2, which stay finite where the moment itself would overflow.
        let (mut area, mut moment, mut power) = (0.0, 0.0, 1.0);
        for (k, c) in self.poly.iter().enumerate() {
            if *c != 0.0 {
                area += c * power / (k + 1) as f64;
                moment += c * power / (k + 2) as f64;
            }
            power *= w;
        }
        let total = area * w;
        (total > 0.0 && total.is_finite()).then(|| (total, (w * (moment / area)).clamp(0.0, w)))
    }
}

/// The defuzzified value, or `None` when the aggregated set has no area (or no height).
pub fn defuzzify(
    range: Range,
    activations: &[Activation<'_>],
    implication: Implication,
    aggregation: Aggregation,
    defuzzifier: Defuzzifier,
) -> Option<f64> {
    let pieces = aggregate(range, activations, implication, aggregation);
    match defuzzifier {
        Defuzzifier::Centroid => centroid(range, &pieces),
        Defuzzifier::Bisector => bisector(&pieces),
        Defuzzifier::SmallestOfMaximum => maximum(&pieces).map(|m| m.0),
        Defuzzifier::LargestOfMaximum => maximum(&pieces).map(|m| m.1),
        Defuzzifier::MeanOfMaximum => mean_of_maximum(&pieces),
        Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum => None,
    }
}

/// The aggregated set over the range as exact polynomial pieces.
pub fn aggregate(
    range: Range,
    activations: &[Activation<'_>],
    implication: Implication,
    aggregation: Aggregation,
) -> Vec<Piece> {
    let cuts = cuts(range, activations);
    let mut pieces = Vec::new();
    for w in cuts.windows(2) {
        let (p, q) = (w[0], w[1]);
        if q <= p {
            continue;
        }
        // Each term is linear on (p, q); read its line from two interior points so that a
        // vertical edge at p or q (a rectangle, a shoulder) does not leak into the piece.
        let h = q - p;
        let lines: Vec<Line> = activations
            .iter()
            .map(|act| {
                let m1 = act.shape.membership(p + 0.25 * h);
                let m2 = act.shape.membership(p + 0.75 * h);
                let slope = (m2 - m1) * 2.0;
                Line {
                    at_p: m1 - 0.25 * slope,
                    slope,
                    degree: act.degree,
                }
            })
            .collect();
        let mut splits = vec![0.0, 1.0];
        if implication == Implication::Min {
            splits.extend(lines.iter().filter_map(|l| l.crossing(l.degree)));
        }
        sorted_unique(&mut splits);
        for s in splits.windows(2) {
            let implied: Vec<Segment> = lines
                .iter()
                .map(|l| l.implied(implication, s[0], s[1]))
                .collect();
            aggregate_segment(p, h, s[0], s[1], &implied, aggregation, &mut pieces);
        }
    }
    pieces
}

/// A term's membership on one cut interval, in the fraction `u` of the interval.
#[derive(Debug, Clone, Copy)]
struct Line {
    at_p: f64,
    slope: f64,
    degree: f64,
}

impl Line {
    fn at(&self, u: f64) -> f64 {
        self.slope.mul_add(u, self.at_p)
    }

    /// The fraction in (0, 1) where the line crosses `level`, if it does.
    fn crossing(&self, level: f64) -> Option<f64> {
        let (v0, v1) = (self.at(0.0) - level, self.at(1.0) - level);
        (v0 * v1 < 0.0).then(|| v0 / (v0 - v1))
    }

    /// The implied set on `[u0, u1]`, where it is linear.
    fn implied(&self, implication: Implication, u0: f64, u1: f64) -> Segment {
        match implication {
            Implication::Prod => Segment {
                v0: self.degree * self.at(u0),
                v1: self.degree * self.at(u1),
            },
            Implication::Min => {
                if self.at(0.5 * (u0 + u1)) >= self.degree {
                    Segment {
                        v0: self.degree,
                        v1: self.degree,
                    }
                } else {
                    Segment {
                        v0: self.at(u0).min(self.degree),
                        v1: self.at(u1).min(self.degree),
                    }
                }
            }
            _ => unreachable!(
                "the engine integrates only closed-form operators exactly (`is_closed_form`)"
            ),
        }
    }
}

/// A linear function given by its values at the ends of a sub-interval.
#[derive(Debug, Clone, Copy)]
struct Segment {
    v0: f64,
    v1: f64,
}

impl Segment {
    fn at(&self, f: f64) -> f64 {
        if f == 0.0 {
            self.v0
        } else if f == 1.0 {
            self.v1
        } else {
            (self.v1 - self.v0).mul_add(f, self.v0)
        }
    }
}

fn sorted_unique(v: &mut Vec<f64>) {
    v.sort_by(f64::total_cmp);
    v.dedup();
}

/// Aggregates linear implied sets on the fraction interval `[u0, u1]` of the cut `[p, p + h]`.
fn aggregate_segment(
    p: f64,
    h: f64,
    u0: f64,
    u1: f64,
    implied: &[Segment],
    aggregation: Aggregation,
    out: &mut Vec<Piece>,
) {
    let x_of = |u: f64| if u == 1.0 { p + h } else { u.mul_add(h, p) };
    let (x0, x1) = (x_of(u0), x_of(u1));
    if x1 <= x0 {
        return;
    }
    // Fractions f in [0, 1] of this sub-interval where the aggregate may kink.
    let mut splits = vec![0.0, 1.0];
    match aggregation {
        Aggregation::Max => {
            for (i, a) in implied.iter().enumerate() {
                for b in &implied[i + 1..] {
                    let (d0, d1) = (a.v0 - b.v0, a.v1 - b.v1);
                    if d0 * d1 < 0.0 {
                        splits.push(d0 / (d0 - d1));
                    }
                }
            }
        }
        Aggregation::BoundedSum => {
            let (s0, s1): (f64, f64) = implied
                .iter()
                .fold((0.0, 0.0), |(a, b), s| (a + s.v0, b + s.v1));
            let (d0, d1) = (s0 - 1.0, s1 - 1.0);
            if d0 * d1 < 0.0 {
                splits.push(d0 / (d0 - d1));
            }
        }
        Aggregation::Sum | Aggregation::ProbSum => {}
        _ => unreachable!(
            "the engine integrates only closed-form operators exactly (`is_closed_form`)"
        ),
    }
    sorted_unique(&mut splits);
    for f in splits.windows(2) {
        let (f0, f1) = (f[0], f[1]);
        let a = if f0 == 0.0 {
            x0
        } else {
            f0.mul_add(x1 - x0, x0)
        };
        let b = if f1 == 1.0 {
            x1
        } else {
            f1.mul_add(x1 - x0, x0)
        };
        if b <= a {
            continue;
        }
        let mid = 0.5 * (f0 + f1);
        let linear = |v0: f64, v1: f64| vec![v0, (v1 - v0) / (b - a)];
        let poly = match aggregation {
            Aggregation::Max => {
                let best = implied
                    .iter()
                    .max_by(|s, t| s.at(mid).total_cmp(&t.at(mid)))
                    .copied()
                    .unwrap_or(Segment { v0: 0.0, v1: 0.0 });
                if best.v0 == best.v1 {
                    vec![best.v0]
                } else {
                    linear(best.at(f0), best.at(f1))
                }
            }
            Aggregation::Sum => {
                let (v0, v1) = implied
                    .iter()
                    .fold((0.0, 0.0), |(a, b), s| (a + s.at(f0), b + s.at(f1)));
                linear(v0, v1)
            }
            Aggregation::BoundedSum => {
                let sum_mid: f64 = implied.iter().map(|s| s.at(mid)).sum();
                if sum_mid >= 1.0 {
                    vec![1.0]
                } else {
                    let (v0, v1) = implied
                        .iter()
                        .fold((0.0, 0.0), |(a, b), s| (a + s.at(f0), b + s.at(f1)));
                    linear(v0.min(1.0), v1.min(1.0))
                }
            }
            Aggregation::ProbSum => {
                // 1 - prod(1 - s_i(t)), multiplied out in t = x - a.
                let mut product = vec![1.0];
                for s in implied {
                    let (v0, v1) = (s.at(f0), s.at(f1));
                    let factor = [1.0 - v0, -(v1 - v0) / (b - a)];
                    product = multiply(&product, &factor);
                }
                let mut poly: Vec<f64> = product.iter().map(|c| -c).collect();
                poly[0] += 1.0;
                poly
            }
            _ => unreachable!(
                "the engine integrates only closed-form operators exactly (`is_closed_form`)"
            ),
        };
        out.push(Piece { a, b, poly });
    }
}

fn multiply(p: &[f64], q: &[f64]) -> Vec<f64> {
    let mut r = vec![0.0; p.len() + q.len() - 1];
    for (i, a) in p.iter().enumerate() {
        for (j, b) in q.iter().enumerate() {
            r[i + j] += a * b;
        }
    }
    r
}

/// The centre of area, or `None` for a set with no area.
///
/// Each piece's area and centroid are found on their own, then averaged weighted by area
/// relative to the largest, about the first piece with area. So nothing overflows on a range
/// as wide as f64 allows (`[-1e300, 1e300]`), and the answer is as precise as the set's own
/// extent, not the range's (a set at 1 in `[-1e16, 1e16]` gives 1, not 0 from `lo + 1e16`).
pub fn centroid(_range: Range, pieces: &[Piece]) -> Option<f64> {
    let parts: Vec<(f64, f64)> = pieces
        .iter()
        .filter_map(|p| {
            let (area, offset) = p.area_and_centroid()?;
            Some((area, p.a + offset))
        })
        .collect();
    let largest = parts.iter().map(|p| p.0).fold(0.0, f64::max);
    if !(largest > 0.0 && largest.is_finite()) {
        return None;
    }
    let origin = parts[0].1;
    // A running weighted mean of the offsets from `origin`: no sum of moments to overflow.
    let (mut weight, mut mean) = (0.0, 0.0);
    for (area, x) in parts {
        let w = area / largest;
        weight += w;
        mean += (w / weight) * ((x - origin) - mean);
    }
    Some(origin + mean)
}

/// The bisector, or `None` for a set with no area.
///
/// It is the midpoint of a sweep from the left and a sweep from the right, each stopping where
/// the area it has passed reaches half the total (less 1e-12 of it, so that rounding cannot
/// carry a sweep across a gap). That is one point unless a gap in the set straddles the
/// half-way mark, in which case it is the middle of the gap. Every piece contributes either its
/// whole width or a partial one, so the same sum is computed without branches by the generator.
pub fn bisector(pieces: &[Piece]) -> Option<f64> {
    let areas: Vec<f64> = pieces.iter().map(|p| p.integral_to(p.width())).collect();
    let total: f64 = areas.iter().sum();
    if total <= 0.0 || pieces.is_empty() {
        return None;
    }
    let target = 0.5 * total * (1.0 - 1e-12);
    let mut from_left = pieces[0].a;
    let mut cumulative = 0.0;
    for (piece, area) in pieces.iter().zip(&areas) {
        let left = target - cumulative;
        from_left += if left >= *area {
            piece.width()
        } else {
            solve_partial_area(piece, left.max(0.0))
        };
        cumulative += area;
    }
    let mut from_right = pieces[pieces.len() - 1].b;
    cumulative = 0.0;
    for (piece, area) in pieces.iter().zip(&areas).rev() {
        let left = target - cumulative;
        from_right -= if left >= *area {
            piece.width()
        } else if left <= 0.0 {
            0.0
        } else {
            piece.width() - solve_partial_area(piece, area - left)
        };
        cumulative += area;
    }
    Some(0.5 * (from_left + from_right))
}

/// `s` in `[0, w]` with `integral_0^s P = target`.
fn solve_partial_area(piece: &Piece, target: f64) -> f64 {
    let w = piece.width();
    if target <= 0.0 {
        return 0.0;
    }
    let s = match piece.poly.as_slice() {
        // A piece with no area cannot hold a positive target: it is passed whole.
        [c0] if *c0 <= 0.0 => w,
        [c0] => target / c0,
        [c0, c1] => {
            // c0 s + c1 s^2 / 2 = target, in the form that does not cancel.
            let root = (c0 * c0 + 2.0 * c1 * target).max(0.0).sqrt();
            let denominator = c0 + root;
            if denominator > 0.0 {
                2.0 * target / denominator
            } else {
                0.0
            }
        }
        _ => {
            let (mut lo, mut hi) = (0.0, w);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                if piece.integral_to(mid) < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        }
    };
    s.clamp(0.0, w)
}

/// The smallest and the largest x where the set reaches its height, or `None` if it is 0.
///
/// Every piece takes its maximum at an end: linear pieces trivially, `probsum` pieces because
/// a product of non-negative linear factors is log-concave. Values within 4 ulps (relative) of
/// the height count as the height, which absorbs rounding in sums of linear pieces.
/// The mean of the set where the aggregate is at its height: over the pieces flat at the
/// height, weighted by their widths, as the sampled `mom` (every sample at the height) tends
/// to; the midpoint of the smallest and largest maximum where the height is reached at points
/// only.
pub fn mean_of_maximum(pieces: &[Piece]) -> Option<f64> {
    let (smallest, largest) = maximum(pieces)?;
    let height = pieces
        .iter()
        .map(|p| p.at(0.0).max(p.at(p.width())))
        .fold(0.0, f64::max);
    let at_height = |v: f64| v >= height * (1.0 - 4.0 * f64::EPSILON);
    let (mut width, mut moment) = (0.0, 0.0);
    for p in pieces {
        let flat =
            at_height(p.at(0.0)) && at_height(p.at(p.width())) && at_height(p.at(0.5 * p.width()));
        if flat {
            width += p.width();
            moment += p.width() * (p.a + p.b) * 0.5;
        }
    }
    Some(match width > 0.0 {
        true => moment / width,
        false => 0.5 * (smallest + largest),
    })
}

/// The smallest and largest points where the aggregate is at its height (within 4 ulps).
pub fn maximum(pieces: &[Piece]) -> Option<(f64, f64)> {
    let ends = |p: &Piece| (p.at(0.0), p.at(p.width()));
    let height = pieces
        .iter()
        .map(|p| ends(p).0.max(ends(p).1))
        .fold(0.0, f64::max);
    if height <= 0.0 {
        return None;
    }
    let at_height = |v: f64| v >= height * (1.0 - 4.0 * f64::EPSILON);
    let smallest = pieces.iter().find_map(|p| {
        let (v0, v1) = ends(p);
        if at_height(v0) {
            Some(p.a)
        } else if at_height(v1) {
            Some(p.b)
        } else {
            None
        }
    })?;
    let largest = pieces.iter().rev().find_map(|p| {
        let (v0, v1) = ends(p);
        if at_height(v1) {
            Some(p.b)
        } else if at_height(v0) {
            Some(p.a)
        } else {
            None
        }
    })?;
    Some((smallest, largest))
}
