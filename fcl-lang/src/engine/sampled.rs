//! Defuzzification of an output that states `resolution = N`: the aggregated set at N midpoints.
//!
//! The set is read at `x_i = lo + (i + 1/2) h`, `h = (hi - lo) / N`, and each cell is taken as
//! constant: the centroid is `lo + sum((x_i - lo) m_i) / sum(m_i)`, the bisector the midpoint of
//! two sweeps over the cells (as in [`super::exact::bisector`]), and the maxima are the smallest
//! and largest midpoints within 4 ulps of the largest sample. This is what fuzzylite computes at
//! the same resolution, and what the code generator emits for outputs it cannot integrate
//! exactly; its error against the exact value is of order `h` for the maxima and `h^2` times the
//! set's curvature for the centroid.

use super::Activation;
use crate::ir::{Aggregation, Defuzzifier, Implication, Range};

/// The defuzzified value, or `None` when every sample is 0.
pub fn defuzzify(
    range: Range,
    activations: &[Activation<'_>],
    implication: Implication,
    aggregation: Aggregation,
    defuzzifier: Defuzzifier,
    resolution: u32,
) -> Option<f64> {
    let tables: Vec<Vec<f64>> = activations
        .iter()
        .map(|a| table(range, a.shape, resolution))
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
) -> Option<f64> {
    let samples: Vec<f64> = (0..resolution as usize)
        .map(|i| {
            activations
                .iter()
                .map(|(degree, table)| implication.apply(*degree, table[i]))
                .fold(0.0, |acc, m| aggregation.apply(acc, m))
        })
        .collect();
    from_samples(range, &samples, defuzzifier, resolution)
}

/// A term's membership at the `resolution` sample points.
pub fn table(range: Range, shape: &crate::ir::Shape, resolution: u32) -> Vec<f64> {
    (0..resolution as usize)
        .map(|i| shape.membership(sample_point(range, resolution, i)))
        .collect()
}

/// The midpoint of cell `i`: `lo + (i + 1/2) h`.
fn sample_point(range: Range, resolution: u32, i: usize) -> f64 {
    let h = (range.hi - range.lo) / resolution as f64;
    range.lo + (i as f64 + 0.5) * h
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
        )
        .unwrap();
        // Midpoints 0.5, 1.5, 2.5, 3.5 have memberships 0.5, 5/6, 1/2, 1/6: the peak cell is 1.5.
        assert_eq!(som, 1.5);
    }
}
