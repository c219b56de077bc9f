//! Defuzzification of an output that states `resolution = N` or `samples = N`: the aggregated set
//! at N points.
//!
//! With `resolution = N` ([`Grid::Midpoints`]) the set is read at `x_i = lo + (i + 1/2) h`, `h = (hi - lo) / N`, and each cell is taken as
//! constant: the centroid is `lo + sum((x_i - lo) m_i) / sum(m_i)`, the bisector the midpoint of
//! two sweeps over the cells (as in [`super::exact::bisector`]), and the maxima are the smallest
//! and largest midpoints within 4 ulps of the largest sample. This is what fuzzylite computes at
//! the same resolution, and what the code generator emits for outputs it cannot integrate
//! exactly; its error against the exact value is of order `h` for the maxima and `h^2` times the
//! set's curvature for the centroid.
//!
//! With `samples = N` ([`Grid::Endpoints`]) the set is read at `x_i = lo + i h`,
//! `h = (hi - lo) / (N - 1)`, both ends included, as MATLAB's and Octave's `evalfis` read it
//! (`linspace(lo, hi, N)`, N = 101 there): the centroid is the trapezoid rule's
//! `trapz(x, x y) / trapz(x, y)`, the bisector the first sample where the running sum of the
//! samples reaches half their total (MATLAB's `defuzz`), the mean of maxima the mean of every
//! sample equal to the largest (exactly, as there), and the smallest and largest of maxima the least and greatest of
//! them (signed, as the Octave toolkit and fuzzylite take them).

use super::Activation;
use crate::ir::{Aggregation, Defuzzifier, Grid, Implication, Range};

/// The defuzzified value, or `None` when every sample is 0.
pub fn defuzzify(
    range: Range,
    activations: &[Activation<'_>],
    implication: Implication,
    aggregation: Aggregation,
    defuzzifier: Defuzzifier,
    resolution: u32,
    grid: Grid,
) -> Option<f64> {
    let tables: Vec<Vec<f64>> = activations
        .iter()
        .map(|a| table(range, a.shape, resolution, grid))
        .collect();
    let degrees: Vec<(f64, &[f64])> = activations
        .iter()
        .zip(&tables)
        .map(|(a, t)| (a.degree, t.as_slice()))
        .collect();
    defuzzify_tabulated(
        range,
        &degrees,
        implication,
        aggregation,
        defuzzifier,
        resolution,
        grid,
    )
}

/// The same as [`defuzzify`] from each activation's degree and its term's membership at the
/// sample points ([`table`]): the same numbers, folded in the same order, without evaluating
/// a membership function.
pub fn defuzzify_tabulated(
    range: Range,
    activations: &[(f64, &[f64])],
    implication: Implication,
    aggregation: Aggregation,
    defuzzifier: Defuzzifier,
    resolution: u32,
    grid: Grid,
) -> Option<f64> {
    let samples: Vec<f64> = (0..resolution as usize)
        .map(|i| {
            activations
                .iter()
                .map(|(degree, table)| implication.apply(*degree, table[i]))
                .fold(0.0, |acc, m| aggregation.apply(acc, m))
        })
        .collect();
    match grid {
        Grid::Midpoints => from_samples(range, &samples, defuzzifier, resolution),
        Grid::Endpoints => from_endpoint_samples(range, &samples, defuzzifier),
    }
}

/// A term's membership at the `resolution` sample points of the grid.
pub fn table(range: Range, shape: &crate::ir::Shape, resolution: u32, grid: Grid) -> Vec<f64> {
    (0..resolution as usize)
        .map(|i| shape.membership(grid_point(range, resolution, grid, i)))
        .collect()
}

/// Sample point `i` of the grid.
pub fn grid_point(range: Range, resolution: u32, grid: Grid, i: usize) -> f64 {
    match grid {
        Grid::Midpoints => sample_point(range, resolution, i),
        Grid::Endpoints => endpoint(range, resolution, i),
    }
}

/// The midpoint of cell `i`: `lo + (i + 1/2) h`.
fn sample_point(range: Range, resolution: u32, i: usize) -> f64 {
    let h = (range.hi - range.lo) / resolution as f64;
    range.lo + (i as f64 + 0.5) * h
}

/// Point `i` of `linspace(lo, hi, n)`: `lo + i h`, and `hi` itself last (as Octave sets it).
fn endpoint(range: Range, n: u32, i: usize) -> f64 {
    if i + 1 == n as usize {
        return range.hi;
    }
    let h = (range.hi - range.lo) / f64::from(n - 1);
    range.lo + i as f64 * h
}

/// The defuzzified value of samples on [`Grid::Endpoints`], or `None` when every sample is 0.
fn from_endpoint_samples(range: Range, samples: &[f64], defuzzifier: Defuzzifier) -> Option<f64> {
    let n = samples.len() as u32;
    let x = |i: usize| endpoint(range, n, i);
    let last = samples.len().saturating_sub(1);
    match defuzzifier {
        Defuzzifier::Centroid => {
            // The trapezoid rule on a uniform grid: end samples count half; `h` cancels.
            let (mut area, mut moment) = (0.0, 0.0);
            for (i, m) in samples.iter().enumerate() {
                let w = if i == 0 || i == last { 0.5 } else { 1.0 };
                area += w * m;
                moment += w * x(i) * m;
            }
            (area > 0.0).then(|| moment / area)
        }
        Defuzzifier::Bisector => {
            let total: f64 = samples.iter().sum();
            if total <= 0.0 {
                return None;
            }
            let mut running = 0.0;
            let k = samples.iter().position(|m| {
                running += m;
                running >= total / 2.0
            })?;
            Some(x(k))
        }
        Defuzzifier::SmallestOfMaximum
        | Defuzzifier::LargestOfMaximum
        | Defuzzifier::MeanOfMaximum => {
            let height = samples.iter().copied().fold(0.0, f64::max);
            if height <= 0.0 {
                return None;
            }
            // Exactly equal, as MATLAB and Octave compare: samples a few ulps apart are
            // different maxima there, and a flat top that is not clipped is rarely exact.
            let maxima = samples.iter().enumerate().filter(|(_, m)| **m == height);
            let (mut count, mut sum) = (0.0, 0.0);
            let (mut smallest, mut largest) = (f64::INFINITY, f64::NEG_INFINITY);
            for (i, _) in maxima {
                count += 1.0;
                sum += x(i);
                smallest = smallest.min(x(i));
                largest = largest.max(x(i));
            }
            Some(match defuzzifier {
                Defuzzifier::SmallestOfMaximum => smallest,
                Defuzzifier::LargestOfMaximum => largest,
                _ => sum / count,
            })
        }
        Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum => None,
    }
}

/// The defuzzified value of the samples, or `None` when every sample is 0.
fn from_samples(
    range: Range,
    samples: &[f64],
    defuzzifier: Defuzzifier,
    resolution: u32,
) -> Option<f64> {
    let h = (range.hi - range.lo) / resolution as f64;
    let x = |i: usize| sample_point(range, resolution, i);
    match defuzzifier {
        Defuzzifier::Centroid => {
            let (mut area, mut moment) = (0.0, 0.0);
            for (i, m) in samples.iter().enumerate() {
                area += m;
                moment += (x(i) - range.lo) * m;
            }
            (area > 0.0).then(|| range.lo + moment / area)
        }
        Defuzzifier::Bisector => {
            let total: f64 = samples.iter().map(|m| m * h).sum();
            if total <= 0.0 {
                return None;
            }
            let target = 0.5 * total * (1.0 - 1e-12);
            let sweep = |order: &mut dyn Iterator<Item = &f64>| {
                let (mut passed, mut cumulative) = (0.0, 0.0);
                for m in order {
                    let area = m * h;
                    let left = target - cumulative;
                    passed += if left >= area {
                        h
                    } else if *m > 0.0 {
                        left.max(0.0) / m
                    } else {
                        0.0
                    };
                    cumulative += area;
                }
                passed
            };
            let from_left = range.lo + sweep(&mut samples.iter());
            let from_right = range.hi - sweep(&mut samples.iter().rev());
            Some(0.5 * (from_left + from_right))
        }
        Defuzzifier::SmallestOfMaximum
        | Defuzzifier::LargestOfMaximum
        | Defuzzifier::MeanOfMaximum => {
            let height = samples.iter().copied().fold(0.0, f64::max);
            if height <= 0.0 {
                return None;
            }
            let threshold = height * (1.0 - 4.0 * f64::EPSILON);
            let first = x(samples.iter().position(|m| *m >= threshold)?);
            let last = x(samples.iter().rposition(|m| *m >= threshold)?);
            Some(match defuzzifier {
                Defuzzifier::SmallestOfMaximum => first,
                Defuzzifier::LargestOfMaximum => last,
                _ => 0.5 * (first + last),
            })
        }
        Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Shape;

    #[test]
    fn a_full_triangle_sampled_has_its_centroid_and_peak() {
        let shape = Shape::Triangle {
            a: 0.0,
            b: 1.0,
            c: 4.0,
        };
        let acts = [Activation {
            shape: &shape,
            degree: 1.0,
        }];
        let range = Range {
            lo: 0.0,
            hi: 4.0,
            span: Default::default(),
        };
        let centroid = defuzzify(
            range,
            &acts,
            Implication::Min,
            Aggregation::Max,
            Defuzzifier::Centroid,
            4000,
            Grid::Midpoints,
        )
        .unwrap();
        // Exact 5/3; the midpoint rule errs by O(h^2) only at the kink.
        assert!((centroid - 5.0 / 3.0).abs() < 1e-6, "{centroid}");
        let som = defuzzify(
            range,
            &acts,
            Implication::Min,
            Aggregation::Max,
            Defuzzifier::SmallestOfMaximum,
            4,
            Grid::Midpoints,
        )
        .unwrap();
        // Midpoints 0.5, 1.5, 2.5, 3.5 have memberships 0.5, 5/6, 1/2, 1/6: the peak cell is 1.5.
        assert_eq!(som, 1.5);
    }
}
