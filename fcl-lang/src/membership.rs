//! Membership functions: the degree of a point in each shape, and the points where shapes bend.

use crate::ir::Shape;

fn sigmoid(x: f64, inflection: f64, slope: f64) -> f64 {
    1.0 / (1.0 + (-slope * (x - inflection)).exp())
}

fn s_curve(x: f64, start: f64, end: f64) -> f64 {
    if x <= start {
        0.0
    } else if x >= end {
        1.0
    } else if x <= 0.5 * (start + end) {
        let t = (x - start) / (end - start);
        2.0 * t * t
    } else {
        let t = (x - end) / (end - start);
        1.0 - 2.0 * t * t
    }
}

fn gauss(x: f64, mean: f64, sigma: f64) -> f64 {
    let z = (x - mean) / sigma;
    (-0.5 * z * z).exp()
}

impl Shape {
    /// Whether the shape is monotonic, so that a membership degree names one point: the terms
    /// of a Tsukamoto output (`ramp`, `sigmoid`, `s`, `z`, `concave`).
    pub fn is_monotonic(&self) -> bool {
        matches!(
            self,
            Shape::Ramp { .. }
                | Shape::Sigmoid { .. }
                | Shape::S { .. }
                | Shape::Z { .. }
                | Shape::Concave { .. }
        )
    }

    /// Tsukamoto's value of a monotonic term at activation `w` in `(0, 1]`: the point where its
    /// membership is `w` (the inverse of [`Shape::membership`]; a sigmoid, which reaches 0 and
    /// 1 only at infinity, gives an infinity there, as pyfuzzylite 8 does). `None` for a shape
    /// that is not monotonic.
    pub fn tsukamoto(&self, w: f64) -> Option<f64> {
        Some(match *self {
            Shape::Ramp { start, end } => start + w * (end - start),
            Shape::Sigmoid { inflection, slope } => {
                // A sigmoid reaches 1 (and 0) only at infinity: pyfuzzylite 8's inverse there. A
                // clamped output then takes its range's end, which fuzzylite 6 gives outright.
                let side = if slope >= 0.0 { 1.0 } else { -1.0 };
                if w >= 1.0 {
                    side * f64::INFINITY
                } else if w <= 0.0 {
                    -side * f64::INFINITY
                } else {
                    inflection - (1.0 / w - 1.0).ln() / slope
                }
            }
            Shape::S { start, end } => {
                if w <= 0.5 {
                    start + (end - start) * (0.5 * w).sqrt()
                } else {
                    end - (end - start) * (0.5 * (1.0 - w)).sqrt()
                }
            }
            Shape::Z { start, end } => {
                if w >= 0.5 {
                    start + (end - start) * (0.5 * (1.0 - w)).sqrt()
                } else {
                    end - (end - start) * (0.5 * w).sqrt()
                }
            }
            Shape::Concave { inflection, end } => {
                if inflection <= end {
                    2.0 * end - inflection - (end - inflection) / w
                } else {
                    2.0 * end - inflection + (inflection - end) / w
                }
            }
            _ => return None,
        })
    }

    /// The membership degree of `x` (which must not be NaN) in this shape.
    ///
    /// Sugeno terms (`constant`, `linear`) have no membership function and return 0.
    pub fn membership(&self, x: f64) -> f64 {
        match *self {
            Shape::Triangle { a, b, c } => {
                if x < a || x > c {
                    0.0
                } else if x < b {
                    (x - a) / (b - a)
                } else if x > b {
                    (c - x) / (c - b)
                } else {
                    1.0
                }
            }
            Shape::Trapezoid { a, b, c, d } => {
                if x < a || x > d {
                    0.0
                } else if x < b {
                    (x - a) / (b - a)
                } else if x > c {
                    (d - x) / (d - c)
                } else {
                    1.0
                }
            }
            Shape::Rectangle { start, end } => f64::from(u8::from(x >= start && x <= end)),
            Shape::Ramp { start, end } => ((x - start) / (end - start)).clamp(0.0, 1.0),
            Shape::Points(ref p) => points(p, x),
            Shape::Gauss { mean, sigma } => gauss(x, mean, sigma),
            Shape::Gauss2 {
                mean1,
                sigma1,
                mean2,
                sigma2,
            } => {
                let left = if x < mean1 {
                    gauss(x, mean1, sigma1)
                } else {
                    1.0
                };
                let right = if x > mean2 {
                    gauss(x, mean2, sigma2)
                } else {
                    1.0
                };
                left * right
            }
            Shape::Bell {
                center,
                width,
                slope,
            } => 1.0 / (1.0 + ((x - center) / width).abs().powf(2.0 * slope)),
            Shape::Sigmoid { inflection, slope } => sigmoid(x, inflection, slope),
            Shape::DSigmoid {
                left,
                rising,
                falling,
                right,
            } => (sigmoid(x, left, rising) - sigmoid(x, right, falling)).abs(),
            Shape::PSigmoid {
                left,
                rising,
                falling,
                right,
            } => sigmoid(x, left, rising) * sigmoid(x, right, falling),
            Shape::S { start, end } => s_curve(x, start, end),
            Shape::Z { start, end } => 1.0 - s_curve(x, start, end),
            Shape::Pi { a, b, c, d } => {
                if x <= c {
                    s_curve(x, a, b)
                } else {
                    1.0 - s_curve(x, c, d)
                }
            }
            Shape::Concave { inflection, end } => {
                // fuzzylite's Concave: a hyperbola through 0.5 at `inflection` and 1 at `end`.
                if inflection <= end && x < end {
                    (end - inflection) / (2.0 * end - inflection - x)
                } else if inflection > end && x > end {
                    (inflection - end) / (inflection - 2.0 * end + x)
                } else {
                    1.0
                }
            }
            Shape::Cosine { center, width } => {
                if (x - center).abs() > 0.5 * width {
                    0.0
                } else {
                    0.5 * (1.0 + (2.0 * std::f64::consts::PI * (x - center) / width).cos())
                }
            }
            Shape::Spike { center, width } => (-(10.0 * (x - center) / width).abs()).exp(),
            Shape::Arc { start, end } => arc(x, start, end),
            Shape::SemiEllipse { start, end } => semi_ellipse(x, start, end),
            // A formula on an input or an area-defuzzified output reads only `x` (checked).
            Shape::Function(ref f) => f.eval(x, &[], &[]),
            Shape::Singleton { x: at } => f64::from(u8::from(x == at)),
            Shape::Constant { .. } | Shape::Linear { .. } => 0.0,
        }
    }

    /// The x where a piecewise-linear shape changes slope (its vertices), in increasing order.
    ///
    /// For curved shapes: the points where they change character (means, inflections, joins),
    /// used to split numerical integration. Empty for Sugeno terms.
    pub fn breakpoints(&self) -> Vec<f64> {
        match *self {
            Shape::Triangle { a, b, c } => vec![a, b, c],
            Shape::Trapezoid { a, b, c, d } | Shape::Pi { a, b, c, d } => vec![a, b, c, d],
            Shape::Rectangle { start, end } | Shape::S { start, end } | Shape::Z { start, end } => {
                vec![start, 0.5 * (start + end), end]
            }
            Shape::Ramp { start, end } => vec![start.min(end), start.max(end)],
            Shape::Points(ref p) => p.iter().map(|(x, _)| *x).collect(),
            Shape::Gauss { mean, sigma } => {
                vec![
                    mean - 3.0 * sigma,
                    mean - sigma,
                    mean,
                    mean + sigma,
                    mean + 3.0 * sigma,
                ]
            }
            Shape::Gauss2 {
                mean1,
                sigma1,
                mean2,
                sigma2,
            } => {
                vec![
                    mean1 - 3.0 * sigma1,
                    mean1 - sigma1,
                    mean1,
                    mean2,
                    mean2 + sigma2,
                    mean2 + 3.0 * sigma2,
                ]
            }
            Shape::Bell { center, width, .. } => {
                vec![
                    center - 2.0 * width,
                    center - width,
                    center,
                    center + width,
                    center + 2.0 * width,
                ]
            }
            Shape::Sigmoid { inflection, slope } => sigmoid_points(inflection, slope),
            Shape::DSigmoid {
                left,
                rising,
                falling,
                right,
            }
            | Shape::PSigmoid {
                left,
                rising,
                falling,
                right,
            } => {
                let mut p = sigmoid_points(left, rising);
                p.extend(sigmoid_points(right, falling));
                p.sort_by(f64::total_cmp);
                p
            }
            Shape::Concave { inflection, end } => {
                let reach = 4.0 * (end - inflection);
                let mut p = vec![inflection - reach, inflection, end];
                p.sort_by(f64::total_cmp);
                p
            }
            Shape::Cosine { center, width } => vec![
                center - 0.5 * width,
                center - 0.25 * width,
                center,
                center + 0.25 * width,
                center + 0.5 * width,
            ],
            Shape::Spike { center, width } => vec![
                center - 0.5 * width,
                center - 0.1 * width,
                center,
                center + 0.1 * width,
                center + 0.5 * width,
            ],
            // The vertical tangent at the circle's foot, the middle, and the top.
            Shape::Arc { start, end } => {
                let mut p = vec![start, 0.5 * (start + end), end];
                p.sort_by(f64::total_cmp);
                p
            }
            Shape::SemiEllipse { start, end } => {
                let (s, e) = (start.min(end), start.max(end));
                vec![s, 0.5 * (s + e), e]
            }
            Shape::Singleton { x } => vec![x],
            // A formula's kinks are unknown: integration adapts to them.
            Shape::Constant { .. } | Shape::Linear { .. } | Shape::Function(_) => Vec::new(),
        }
    }
}

/// pyfuzzylite 8's `Arc`: the quarter circle of radius `|end - start|` centred at `(end, 0)`,
/// scaled to height 1: `sqrt(r^2 - (x - end)^2) / |r|` between the two, 1 past `end`.
pub(crate) fn arc(x: f64, start: f64, end: f64) -> f64 {
    let r = end - start;
    let inside = if r > 0.0 {
        start <= x && x <= end
    } else {
        end <= x && x <= start
    };
    if inside {
        (r * r - (x - end) * (x - end)).max(0.0).sqrt() / r.abs()
    } else {
        f64::from(u8::from((r > 0.0 && x > end) || (r < 0.0 && x < end)))
    }
}

/// pyfuzzylite 8's `SemiEllipse`: `sqrt(r^2 - (x - c)^2) / r` on `[start, end]` (either order),
/// `c` the middle and `r` the half width; 0 outside.
pub(crate) fn semi_ellipse(x: f64, start: f64, end: f64) -> f64 {
    let (s, e) = (start.min(end), start.max(end));
    let r = 0.5 * (e - s);
    let c = s + r;
    if s <= x && x <= e {
        (r * r - (x - c) * (x - c)).max(0.0).sqrt() / r
    } else {
        0.0
    }
}

fn sigmoid_points(inflection: f64, slope: f64) -> Vec<f64> {
    let w = 4.0 / slope.abs();
    vec![inflection - w, inflection, inflection + w]
}

fn points(p: &[(f64, f64)], x: f64) -> f64 {
    // NaN has membership 0 in every term; the search below would find no segment for it.
    if x.is_nan() || p.is_empty() {
        return 0.0;
    }
    let (first, last) = (p[0], p[p.len() - 1]);
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    let i = p.partition_point(|(px, _)| *px <= x);
    let (x0, y0) = p[i - 1];
    let (x1, y1) = p[i];
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn piecewise_linear_values() {
        let t = Shape::Triangle {
            a: 0.0,
            b: 1.0,
            c: 3.0,
        };
        assert_eq!(t.membership(-1.0), 0.0);
        assert_eq!(t.membership(0.5), 0.5);
        assert_eq!(t.membership(1.0), 1.0);
        assert_eq!(t.membership(2.0), 0.5);
        let shoulder = Shape::Triangle {
            a: 0.0,
            b: 0.0,
            c: 1.0,
        };
        assert_eq!(shoulder.membership(0.0), 1.0);
        assert_eq!(shoulder.membership(-0.1), 0.0);
        let falling = Shape::Ramp {
            start: 2.0,
            end: 0.0,
        };
        assert_eq!(falling.membership(3.0), 0.0);
        assert_eq!(falling.membership(0.5), 0.75);
        assert_eq!(falling.membership(-1.0), 1.0);
        let p = Shape::Points(vec![(0.0, 0.2), (1.0, 1.0), (2.0, 0.0)]);
        assert_eq!(p.membership(-5.0), 0.2);
        assert!((p.membership(0.5) - 0.6).abs() < 1e-15);
        assert_eq!(p.membership(1.0), 1.0);
        assert_eq!(p.membership(7.0), 0.0);
    }

    #[test]
    fn curved_values() {
        assert_eq!(
            Shape::Gauss {
                mean: 1.0,
                sigma: 2.0
            }
            .membership(1.0),
            1.0
        );
        assert!(
            (Shape::Gauss {
                mean: 0.0,
                sigma: 1.0
            }
            .membership(1.0)
                - (-0.5f64).exp())
            .abs()
                < 1e-15
        );
        assert_eq!(
            Shape::Bell {
                center: 0.0,
                width: 2.0,
                slope: 3.0
            }
            .membership(2.0),
            0.5
        );
        assert_eq!(
            Shape::Sigmoid {
                inflection: 1.0,
                slope: 5.0
            }
            .membership(1.0),
            0.5
        );
        let s = Shape::S {
            start: 0.0,
            end: 2.0,
        };
        assert_eq!(s.membership(0.5), 0.125);
        assert_eq!(s.membership(1.0), 0.5);
        assert_eq!(s.membership(1.5), 0.875);
        assert_eq!(
            Shape::Z {
                start: 0.0,
                end: 2.0
            }
            .membership(0.5),
            0.875
        );
        let pi = Shape::Pi {
            a: 0.0,
            b: 1.0,
            c: 2.0,
            d: 4.0,
        };
        assert_eq!(pi.membership(1.5), 1.0);
        assert_eq!(pi.membership(3.0), 0.5);
        let g2 = Shape::Gauss2 {
            mean1: 0.0,
            sigma1: 1.0,
            mean2: 1.0,
            sigma2: 1.0,
        };
        assert_eq!(g2.membership(0.5), 1.0);
        assert!((g2.membership(2.0) - (-0.5f64).exp()).abs() < 1e-15);
    }

    #[test]
    fn fuzzylite_concave_cosine_spike() {
        let rise = Shape::Concave {
            inflection: 1.0,
            end: 3.0,
        };
        assert_eq!(rise.membership(1.0), 0.5);
        assert_eq!(rise.membership(3.0), 1.0);
        assert_eq!(rise.membership(9.0), 1.0);
        assert_eq!(rise.membership(-1.0), 2.0 / 6.0);
        let fall = Shape::Concave {
            inflection: 1.0,
            end: -1.0,
        };
        assert_eq!(fall.membership(1.0), 0.5);
        assert_eq!(fall.membership(-1.0), 1.0);
        assert_eq!(fall.membership(3.0), 2.0 / 6.0);
        let cosine = Shape::Cosine {
            center: 2.0,
            width: 4.0,
        };
        assert_eq!(cosine.membership(2.0), 1.0);
        assert!((cosine.membership(3.0) - 0.5).abs() < 1e-15);
        assert!(cosine.membership(4.0).abs() < 1e-15);
        assert_eq!(cosine.membership(4.5), 0.0);
        let spike = Shape::Spike {
            center: 0.0,
            width: 10.0,
        };
        assert_eq!(spike.membership(0.0), 1.0);
        assert_eq!(spike.membership(-1.0), (-1.0f64).exp());
        let overlap = Shape::Gauss2 {
            mean1: 1.0,
            sigma1: 1.0,
            mean2: -1.0,
            sigma2: 1.0,
        };
        // Both flanks apply between the means: the peak stays below 1, as in fuzzylite.
        assert_eq!(overlap.membership(0.0), (-0.5f64).exp() * (-0.5f64).exp());
    }

    #[test]
    fn huge_exponents_do_not_make_nan() {
        let s = Shape::Sigmoid {
            inflection: 0.0,
            slope: 1e6,
        };
        assert_eq!(s.membership(-1.0), 0.0);
        assert_eq!(s.membership(1.0), 1.0);
        let d = Shape::DSigmoid {
            left: -1.0,
            rising: 1e6,
            falling: 1e6,
            right: 1.0,
        };
        assert_eq!(d.membership(0.0), 1.0);
    }

    #[test]
    fn tsukamoto_inverts_every_monotonic_shape() {
        let shapes = [
            Shape::Ramp {
                start: 0.2,
                end: 0.7,
            },
            Shape::Ramp {
                start: 0.9,
                end: 0.1,
            },
            Shape::Sigmoid {
                inflection: 0.4,
                slope: 12.0,
            },
            Shape::Sigmoid {
                inflection: 0.6,
                slope: -8.0,
            },
            Shape::S {
                start: 0.1,
                end: 0.8,
            },
            Shape::Z {
                start: 0.2,
                end: 0.9,
            },
            Shape::Concave {
                inflection: 0.3,
                end: 0.6,
            },
            Shape::Concave {
                inflection: 0.7,
                end: 0.4,
            },
        ];
        for shape in shapes {
            assert!(shape.is_monotonic());
            for k in 1..100 {
                let w = k as f64 / 100.0;
                let x = shape.tsukamoto(w).unwrap();
                let back = shape.membership(x);
                assert!(
                    (back - w).abs() < 1e-12,
                    "{shape:?} at {w}: x = {x}, membership {back}"
                );
            }
        }
        let rising = Shape::Sigmoid {
            inflection: 0.5,
            slope: 10.0,
        };
        assert_eq!(rising.tsukamoto(1.0), Some(f64::INFINITY));
        assert_eq!(rising.tsukamoto(0.0), Some(f64::NEG_INFINITY));
        let triangle = Shape::Triangle {
            a: 0.0,
            b: 0.5,
            c: 1.0,
        };
        assert!(!triangle.is_monotonic());
        assert_eq!(triangle.tsukamoto(0.5), None);
    }
}
