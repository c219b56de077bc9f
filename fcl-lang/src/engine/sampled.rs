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
    let tables: Vec<Tabulated> = activations
        .iter()
        .map(|a| Tabulated::new(range, a.shape, resolution, grid))
        .collect();
    let degrees: Vec<(f64, &Tabulated)> = activations
        .iter()
        .zip(&tables)
        .map(|(a, t)| (a.degree, t))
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

/// A term's membership at the sample points ([`table`]) and the samples where it is not 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Tabulated {
    /// The membership at every sample point.
    pub values: Vec<f64>,
    /// From the first sample where the membership is not 0 to the last (empty when none is).
    pub support: std::ops::Range<usize>,
}

impl Tabulated {
    /// The term's table on the grid.
    pub fn new(range: Range, shape: &crate::ir::Shape, resolution: u32, grid: Grid) -> Self {
        let values = table(range, shape, resolution, grid);
        let first = values.iter().position(|m| *m != 0.0).unwrap_or(0);
        let end = values.iter().rposition(|m| *m != 0.0).map_or(0, |i| i + 1);
        Tabulated {
            support: first..end.max(first),
            values,
        }
    }
}

/// The same as [`defuzzify`] from each activation's degree and its term's table: the same
/// numbers, folded in the same order, without evaluating a membership function.
///
/// Only each term's support is folded. Where a term is 0 its conclusion implies
/// `t(degree, 0) = 0` under every implication, and every aggregation leaves a sample as it is
/// when 0 is added (`s(a, 0) = a`), in floating point too (tested for every pair): skipping
/// those samples gives the same bits, in the time of the samples that matter.
pub fn defuzzify_tabulated(
    range: Range,
    activations: &[(f64, &Tabulated)],
    implication: Implication,
    aggregation: Aggregation,
    defuzzifier: Defuzzifier,
    resolution: u32,
    grid: Grid,
) -> Option<f64> {
    let samples = aggregated(activations, implication, aggregation, resolution);
    match grid {
        Grid::Midpoints => from_samples(range, &samples, defuzzifier, resolution),
        Grid::Endpoints => from_endpoint_samples(range, &samples, defuzzifier),
    }
}

/// The aggregated set at the sample points, each term folded over its support.
fn aggregated(
    activations: &[(f64, &Tabulated)],
    implication: Implication,
    aggregation: Aggregation,
    resolution: u32,
) -> Vec<f64> {
    let mut samples = vec![0.0; resolution as usize];
    for (degree, table) in activations {
        let support = table.support.clone();
        aggregate_into(
            &mut samples[support.clone()],
            &table.values[support],
            *degree,
            implication,
            aggregation,
        );
    }
    samples
}

/// `samples[i] = aggregation(samples[i], implication(degree, values[i]))`, with the operators
/// chosen once rather than at every sample for the usual pairs.
fn aggregate_into(
    samples: &mut [f64],
    values: &[f64],
    degree: f64,
    implication: Implication,
    aggregation: Aggregation,
) {
    fn fold(samples: &mut [f64], values: &[f64], step: impl Fn(f64, f64) -> f64) {
        for (s, v) in samples.iter_mut().zip(values) {
            *s = step(*s, *v);
        }
    }
    fn with_implication(
        samples: &mut [f64],
        values: &[f64],
        aggregation: Aggregation,
        implied: impl Fn(f64) -> f64,
    ) {
        match aggregation {
            Aggregation::Max => fold(samples, values, |s, v| s.max(implied(v))),
            Aggregation::Sum => fold(samples, values, |s, v| s + implied(v)),
            other => fold(samples, values, |s, v| other.apply(s, implied(v))),
        }
    }
    match implication {
        Implication::Min => with_implication(samples, values, aggregation, |v| degree.min(v)),
        Implication::Prod => with_implication(samples, values, aggregation, |v| degree * v),
        other => with_implication(samples, values, aggregation, |v| other.apply(degree, v)),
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
            // Exactly equal, as fuzzylite 6 (with its tolerance at 0) and pyfuzzylite 8 compare.
            let threshold = height;
            let first = x(samples.iter().position(|m| *m >= threshold)?);
            let last = x(samples.iter().rposition(|m| *m >= threshold)?);
            Some(match defuzzifier {
                Defuzzifier::SmallestOfMaximum => first,
                Defuzzifier::LargestOfMaximum => last,
                // The mean of every sample at the height, as pyfuzzylite 8 (and MATLAB on its
                // grid): with two plateaus of maxima, between them by their widths.
                _ => {
                    let (mut count, mut sum) = (0.0, 0.0);
                    for (i, m) in samples.iter().enumerate() {
                        if *m >= threshold {
                            count += 1.0;
                            sum += x(i) - range.lo;
                        }
                    }
                    range.lo + sum / count
                }
            })
        }
        Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Shape;

    const IMPLICATIONS: [Implication; 7] = [
        Implication::Min,
        Implication::Prod,
        Implication::Lukasiewicz,
        Implication::Drastic,
        Implication::Einstein,
        Implication::Hamacher,
        Implication::Nilpotent,
    ];
    const AGGREGATIONS: [Aggregation; 8] = [
        Aggregation::Max,
        Aggregation::Sum,
        Aggregation::ProbSum,
        Aggregation::BoundedSum,
        Aggregation::DrasticSum,
        Aggregation::EinsteinSum,
        Aggregation::HamacherSum,
        Aggregation::NilpotentMax,
    ];

    #[test]
    fn folding_only_the_supports_gives_the_bits_of_folding_every_sample() {
        let range = Range {
            lo: -1.0,
            hi: 3.0,
            span: Default::default(),
        };
        // Supports inside the range, over its end, touching it at one point, the whole range,
        // a degree of 1 (where the drastic and nilpotent operators switch), a curved term.
        let shapes = [
            Shape::Triangle {
                a: -0.5,
                b: 0.25,
                c: 1.0,
            },
            Shape::Triangle {
                a: 0.0,
                b: 1.0,
                c: 2.0,
            },
            Shape::Trapezoid {
                a: 1.5,
                b: 2.5,
                c: 3.0,
                d: 4.0,
            },
            Shape::Triangle {
                a: 3.0,
                b: 4.0,
                c: 5.0,
            },
            Shape::Gauss {
                mean: 1.0,
                sigma: 0.4,
            },
            Shape::Triangle {
                a: -2.0,
                b: 1.0,
                c: 4.0,
            },
        ];
        let degrees = [0.8, 0.35, 1.0, 0.6, 0.2, 0.45];
        for grid in [Grid::Midpoints, Grid::Endpoints] {
            let n = 101;
            let tables: Vec<Tabulated> = shapes
                .iter()
                .map(|s| Tabulated::new(range, s, n, grid))
                .collect();
            assert!(tables[0].support.len() < n as usize / 2);
            assert!(tables[3].support.is_empty());
            for implication in IMPLICATIONS {
                for aggregation in AGGREGATIONS {
                    let every_sample: Vec<f64> = (0..n as usize)
                        .map(|i| {
                            degrees.iter().zip(&tables).fold(0.0, |acc, (d, t)| {
                                aggregation.apply(acc, implication.apply(*d, t.values[i]))
                            })
                        })
                        .collect();
                    let activations: Vec<(f64, &Tabulated)> =
                        degrees.iter().copied().zip(&tables).collect();
                    let supports = aggregated(&activations, implication, aggregation, n);
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert_eq!(
                        bits(&supports),
                        bits(&every_sample),
                        "{implication:?} {aggregation:?} {grid:?}"
                    );
                }
            }
        }
    }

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
