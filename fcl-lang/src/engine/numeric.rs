//! Adaptive quadrature for output sets with curved terms (gauss, bell, sigmoids, s, z, pi).
//!
//! The range is first cut at every term's characteristic points (means, inflections, joins,
//! vertices). Each cut is integrated with a 7-point Gauss / 15-point Kronrod pair and bisected
//! until the Gauss-Kronrod difference of both the area and the first moment is below
//! `max(1e-13 x coarse area / range width, 1e-14 x ceiling) x interval width`, where the ceiling
//! bounds the membership (the largest activation, or their sum for `sum` aggregation); at most
//! 48 levels deep and 4096 intervals per cut. For a set whose area is at least 1e-4 x ceiling x
//! range the centroid's estimated error is below 1e-10 x range, inside the documented bound of
//! 1e-9 x range; the tests check it against 10^6-point midpoint sums.
//!
//! Maxima of curved sets are located by sampling every cut at 512 points, refining the best
//! sample by golden-section search, and finding the first and last points at the height by
//! bisection. A flat top (a clipped term) is found to rounding; a smooth peak, where
//! the set is within 4 ulps of its height over a width of about 3e-8 of the peak's scale, is
//! found to that width.

use super::{cuts, Activation};
use crate::ir::{Aggregation, Defuzzifier, Implication, Range};

/// Kronrod abscissae on [-1, 1] (non-negative half, largest first), from QUADPACK's qk15.
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights matching [`XGK`].
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// Gauss weights for the odd-indexed Kronrod abscissae (XGK[1], XGK[3], XGK[5], XGK[7]).
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

const MAX_DEPTH: u32 = 48;

/// The aggregated membership at `x`.
pub fn aggregated(
    x: f64,
    activations: &[Activation<'_>],
    implication: Implication,
    aggregation: Aggregation,
) -> f64 {
    activations
        .iter()
        .map(|a| implication.apply(a.degree, a.shape.membership(x)))
        .fold(0.0, |acc, m| aggregation.apply(acc, m))
}

/// An accepted interval of the adaptive integration.
#[derive(Debug, Clone, Copy)]
struct Leaf {
    a: f64,
    b: f64,
    area: f64,
    moment: f64,
}

/// Gauss-Kronrod estimates of `(area, moment about origin, error)` on `[a, b]`.
fn gk15(f: &impl Fn(f64) -> f64, a: f64, b: f64, origin: f64) -> (f64, f64, f64) {
    let centre = 0.5 * (a + b);
    let half = 0.5 * (b - a);
    let mut k_area = 0.0;
    let mut k_moment = 0.0;
    let mut g_area = 0.0;
    let mut g_moment = 0.0;
    for (i, (x, w)) in XGK.iter().zip(WGK).enumerate() {
        let nodes: &[f64] = if *x == 0.0 { &[0.0] } else { &[-*x, *x] };
        for n in nodes {
            let xi = centre + half * n;
            let fx = f(xi);
            k_area += w * fx;
            k_moment += w * fx * (xi - origin);
            if i % 2 == 1 {
                g_area += WG[i / 2] * fx;
                g_moment += WG[i / 2] * fx * (xi - origin);
            }
        }
    }
    // The moment's error, divided by the largest lever arm in the interval, is in area units.
    let lever = (b - origin)
        .abs()
        .max((a - origin).abs())
        .max(f64::MIN_POSITIVE);
    let error = ((k_area - g_area) * half).abs() + ((k_moment - g_moment) * half).abs() / lever;
    (k_area * half, k_moment * half, error)
}

/// Most accepted intervals per cut: a budget that bounds the work on pathological sets.
const MAX_LEAVES_PER_CUT: usize = 4096;

fn integrate(
    f: &impl Fn(f64) -> f64,
    (a, b): (f64, f64),
    origin: f64,
    tolerance_per_width: f64,
    leaves: &mut Vec<Leaf>,
) {
    let budget = leaves.len() + MAX_LEAVES_PER_CUT;
    let mut stack = vec![(a, b, 0u32)];
    while let Some((a, b, depth)) = stack.pop() {
        let (area, moment, error) = gk15(f, a, b, origin);
        let mid = 0.5 * (a + b);
        let settled = error <= tolerance_per_width * (b - a);
        let exhausted = depth >= MAX_DEPTH || leaves.len() + stack.len() >= budget;
        if settled || exhausted || mid <= a || mid >= b {
            leaves.push(Leaf { a, b, area, moment });
        } else {
            // Right half first so that the left half is popped (and its leaves pushed) first.
            stack.push((mid, b, depth + 1));
            stack.push((a, mid, depth + 1));
        }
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
    let f = |x: f64| aggregated(x, activations, implication, aggregation);
    let cuts = cuts(range, activations);
    match defuzzifier {
        Defuzzifier::Centroid | Defuzzifier::Bisector => {
            // An upper bound of the aggregated membership.
            let ceiling = match aggregation {
                Aggregation::Sum => activations.iter().map(|a| a.degree).sum(),
                _ => activations
                    .iter()
                    .map(|a| a.degree)
                    .fold(0.0, f64::max)
                    .min(1.0),
            };
            let leaves = leaves(&f, range, &cuts, ceiling);
            let area: f64 = leaves.iter().map(|l| l.area).sum();
            if area <= 0.0 {
                return None;
            }
            if defuzzifier == Defuzzifier::Centroid {
                let moment: f64 = leaves.iter().map(|l| l.moment).sum();
                return Some(range.lo + moment / area);
            }
            bisector(&f, &leaves, range, area)
        }
        Defuzzifier::SmallestOfMaximum
        | Defuzzifier::LargestOfMaximum
        | Defuzzifier::MeanOfMaximum => {
            let (som, lom) = maximum(&f, range, &cuts)?;
            Some(match defuzzifier {
                Defuzzifier::SmallestOfMaximum => som,
                Defuzzifier::LargestOfMaximum => lom,
                _ => 0.5 * (som + lom),
            })
        }
        Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum => None,
    }
}

fn leaves(f: &impl Fn(f64) -> f64, range: Range, cuts: &[f64], ceiling: f64) -> Vec<Leaf> {
    let coarse: f64 = cuts
        .windows(2)
        .map(|w| gk15(f, w[0], w[1], range.lo).0)
        .sum();
    // Relative to the area, but never below what rounding lets the estimate reach.
    let tolerance_per_width = (1e-13 * coarse / range.width()).max(1e-14 * ceiling);
    let mut leaves = Vec::new();
    for w in cuts.windows(2) {
        integrate(f, (w[0], w[1]), range.lo, tolerance_per_width, &mut leaves);
    }
    leaves
}

/// The bisector, defined as in [`super::exact::bisector`]: the midpoint of the solutions found
/// from the left and from the right.
fn bisector(f: &impl Fn(f64) -> f64, leaves: &[Leaf], range: Range, area: f64) -> Option<f64> {
    let half = 0.5 * area;
    let reached = |cumulative: f64, leaf: &Leaf| {
        leaf.area > 0.0 && cumulative + leaf.area >= half * (1.0 - 1e-12)
    };
    // The x in `leaf` whose partial area from the leaf's left end is `target`.
    let solve = |leaf: &Leaf, target: f64| {
        let (mut lo, mut hi) = (leaf.a, leaf.b);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if gk15(f, leaf.a, mid, range.lo).0 < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let mut cumulative = 0.0;
    let mut from_left = None;
    for leaf in leaves {
        if reached(cumulative, leaf) {
            from_left = Some(solve(leaf, half - cumulative));
            break;
        }
        cumulative += leaf.area;
    }
    cumulative = 0.0;
    let mut from_right = None;
    for leaf in leaves.iter().rev() {
        if reached(cumulative, leaf) {
            from_right = Some(solve(leaf, (leaf.area - (half - cumulative)).max(0.0)));
            break;
        }
        cumulative += leaf.area;
    }
    Some(0.5 * (from_left? + from_right?))
}

/// Samples per cut when looking for the height of a curved set.
const SAMPLES_PER_CUT: usize = 512;

fn maximum(f: &impl Fn(f64) -> f64, range: Range, cuts: &[f64]) -> Option<(f64, f64)> {
    let mut grid = Vec::with_capacity(cuts.len() * SAMPLES_PER_CUT);
    for w in cuts.windows(2) {
        for i in 0..SAMPLES_PER_CUT {
            grid.push(w[0] + (w[1] - w[0]) * i as f64 / SAMPLES_PER_CUT as f64);
        }
    }
    grid.push(range.hi);
    let values: Vec<f64> = grid.iter().map(|x| f(*x)).collect();
    let (best, &sampled_height) = values
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    if sampled_height <= 0.0 {
        return None;
    }
    // Refine the height between the best sample's neighbours (golden-section search).
    let (mut a, mut b) = (
        grid[best.saturating_sub(1)],
        grid[(best + 1).min(grid.len() - 1)],
    );
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..100 {
        let c = b - ratio * (b - a);
        let d = a + ratio * (b - a);
        if f(c) >= f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let height = sampled_height.max(f(0.5 * (a + b)));
    let threshold = height * (1.0 - 4.0 * f64::EPSILON);
    let reaches = |x: f64| f(x) >= threshold;
    let first = values.iter().position(|v| *v >= threshold);
    let last = values.iter().rposition(|v| *v >= threshold);
    let peak = 0.5 * (a + b);
    let smallest = match first {
        Some(0) => grid[0],
        Some(i) => edge(&reaches, grid[i - 1], grid[i]),
        None => edge(&reaches, grid[best.saturating_sub(1)], peak),
    };
    let largest = match last {
        Some(i) if i == grid.len() - 1 => grid[i],
        Some(i) => edge(&reaches, grid[i + 1], grid[i]),
        None => edge(&reaches, grid[(best + 1).min(grid.len() - 1)], peak),
    };
    Some((smallest.min(largest), largest.max(smallest)))
}

/// Bisects between `outside` (not at the height) and `inside` (at the height) for the boundary.
fn edge(reaches: &impl Fn(f64) -> bool, mut outside: f64, mut inside: f64) -> f64 {
    if reaches(outside) {
        return outside;
    }
    for _ in 0..200 {
        let mid = 0.5 * (outside + inside);
        if mid == outside || mid == inside {
            break;
        }
        if reaches(mid) {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gauss_kronrod_is_exact_for_low_degree_polynomials() {
        let (area, moment, error) =
            gk15(&|x: f64| x.powi(6) - 2.0 * x.powi(3) + 1.0, -1.0, 2.0, 0.0);
        let exact_area = (2f64.powi(7) + 1.0) / 7.0 - (2f64.powi(4) - 1.0) / 2.0 + 3.0;
        let exact_moment = (2f64.powi(8) - 1.0) / 8.0 - 2.0 * (2f64.powi(5) + 1.0) / 5.0 + 1.5;
        assert!((area - exact_area).abs() < 1e-12, "{area} vs {exact_area}");
        assert!(
            (moment - exact_moment).abs() < 1e-12,
            "{moment} vs {exact_moment}"
        );
        assert!(error < 1e-10);
    }
}
