//! Reference membership functions and brute-force defuzzification, shared by the engine tests.
//!
//! Written from the textbook formulas, independently of the engine's code.
#![allow(dead_code)]

/// Neumaier's compensated running sum: exact enough for 10^7 terms.
#[derive(Default)]
pub struct Accumulator {
    total: f64,
    compensation: f64,
}

impl Accumulator {
    /// Adds one term.
    pub fn add(&mut self, v: f64) {
        let t = self.total + v;
        self.compensation += if self.total.abs() >= v.abs() {
            (self.total - t) + v
        } else {
            (v - t) + self.total
        };
        self.total = t;
    }

    /// The sum so far.
    pub fn value(&self) -> f64 {
        self.total + self.compensation
    }
}

/// A compensated sum.
pub fn sum(values: impl Iterator<Item = f64>) -> f64 {
    let mut acc = Accumulator::default();
    values.for_each(|v| acc.add(v));
    acc.value()
}

fn sigmoid(x: f64, c: f64, a: f64) -> f64 {
    1.0 / (1.0 + (-a * (x - c)).exp())
}

fn smooth_step(x: f64, a: f64, b: f64) -> f64 {
    let m = 0.5 * (a + b);
    if x <= a {
        0.0
    } else if x <= m {
        2.0 * ((x - a) / (b - a)).powi(2)
    } else if x <= b {
        1.0 - 2.0 * ((x - b) / (b - a)).powi(2)
    } else {
        1.0
    }
}

fn interpolate(points: &[(f64, f64)], x: f64) -> f64 {
    if x <= points[0].0 {
        return points[0].1;
    }
    for w in points.windows(2) {
        if x <= w[1].0 {
            return w[0].1 + (w[1].1 - w[0].1) * (x - w[0].0) / (w[1].0 - w[0].0);
        }
    }
    points[points.len() - 1].1
}

/// A term written as text, parsed once: its shape name and numbers.
pub struct Reference {
    name: String,
    p: Vec<f64>,
}

impl Reference {
    pub fn parse(term: &str) -> Self {
        let (name, rest) = term.split_once('(').unwrap();
        let body = rest.strip_suffix(')').unwrap().replace(['(', ')'], "");
        let p = body.split(',').map(|n| n.trim().parse().unwrap()).collect();
        Reference {
            name: name.to_string(),
            p,
        }
    }

    /// The membership of `x`, from the textbook formulas.
    pub fn membership(&self, x: f64) -> f64 {
        let p = &self.p;
        match self.name.as_str() {
            "points" => {
                let vertices: Vec<(f64, f64)> = p.chunks(2).map(|c| (c[0], c[1])).collect();
                interpolate(&vertices, x)
            }
            "triangle" => interpolate(&[(p[0], 0.0), (p[1], 1.0), (p[2], 0.0)], x),
            "trapezoid" => interpolate(&[(p[0], 0.0), (p[1], 1.0), (p[2], 1.0), (p[3], 0.0)], x),
            "rectangle" => f64::from(u8::from(x >= p[0] && x <= p[1])),
            "ramp" if p[0] < p[1] => interpolate(&[(p[0], 0.0), (p[1], 1.0)], x),
            "ramp" => interpolate(&[(p[1], 1.0), (p[0], 0.0)], x),
            "gauss" => (-(x - p[0]).powi(2) / (2.0 * p[1] * p[1])).exp(),
            "gauss2" => {
                let left = if x < p[0] {
                    (-(x - p[0]).powi(2) / (2.0 * p[1] * p[1])).exp()
                } else {
                    1.0
                };
                let right = if x > p[2] {
                    (-(x - p[2]).powi(2) / (2.0 * p[3] * p[3])).exp()
                } else {
                    1.0
                };
                left * right
            }
            "bell" => 1.0 / (1.0 + ((x - p[0]) / p[1]).abs().powf(2.0 * p[2])),
            "sigmoid" => sigmoid(x, p[0], p[1]),
            "dsigmoid" => (sigmoid(x, p[0], p[1]) - sigmoid(x, p[3], p[2])).abs(),
            "psigmoid" => sigmoid(x, p[0], p[1]) * sigmoid(x, p[3], p[2]),
            "s" => smooth_step(x, p[0], p[1]),
            "z" => 1.0 - smooth_step(x, p[0], p[1]),
            "pi" => {
                if x <= p[2] {
                    smooth_step(x, p[0], p[1])
                } else {
                    1.0 - smooth_step(x, p[2], p[3])
                }
            }
            other => panic!("no reference for {other}"),
        }
    }
}

/// Brute-force defuzzification of sampled memberships on the midpoint grid.
pub struct Sampled {
    lo: f64,
    hi: f64,
    xs: Vec<f64>,
    mu: Vec<f64>,
    /// The sample spacing.
    pub h: f64,
}

impl Sampled {
    /// Samples `f` at the midpoints of `n` equal cells of `[lo, hi]`.
    pub fn new(lo: f64, hi: f64, n: usize, f: impl Fn(f64) -> f64) -> Self {
        let h = (hi - lo) / n as f64;
        let xs: Vec<f64> = (0..n).map(|i| lo + (i as f64 + 0.5) * h).collect();
        let mu = xs.iter().map(|x| f(*x)).collect();
        Sampled { lo, hi, xs, mu, h }
    }

    /// Centre of area by compensated summation.
    pub fn centroid(&self) -> f64 {
        let area = sum(self.mu.iter().copied());
        let moment = sum(self.xs.iter().zip(&self.mu).map(|(x, m)| (x - self.lo) * m));
        self.lo + moment / area
    }

    /// The midpoint of the first x with half the area to its left and the last x with half the
    /// area to its right (they differ only when a gap in the set straddles the half-way point).
    pub fn bisector(&self) -> f64 {
        let half = 0.5 * sum(self.mu.iter().copied()) * (1.0 - 1e-12);
        let crossing = |order: &mut dyn Iterator<Item = (f64, f64)>| {
            let mut cumulative = Accumulator::default();
            for (x, m) in order {
                let before = cumulative.value();
                if before + m >= half {
                    // Within one cell the membership is nearly constant: interpolate linearly.
                    return Some((x, (half - before) / m));
                }
                cumulative.add(m);
            }
            None
        };
        let (xl, fl) = crossing(&mut self.xs.iter().copied().zip(self.mu.iter().copied())).unwrap();
        let (xr, fr) =
            crossing(&mut self.xs.iter().copied().zip(self.mu.iter().copied()).rev()).unwrap();
        let from_left = xl - 0.5 * self.h + self.h * fl;
        let from_right = xr + 0.5 * self.h - self.h * fr;
        0.5 * (from_left + from_right)
    }

    /// The first and last sample at the height (within 4 ulps).
    pub fn maxima(&self) -> (f64, f64) {
        let height = self.mu.iter().copied().fold(0.0, f64::max);
        let threshold = height * (1.0 - 4.0 * f64::EPSILON);
        let first = self.mu.iter().position(|m| *m >= threshold).unwrap();
        let last = self.mu.iter().rposition(|m| *m >= threshold).unwrap();
        (self.xs[first], self.xs[last])
    }
}
