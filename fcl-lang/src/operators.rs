//! The fuzzy operators: t-norms, s-norms, hedges, implication and aggregation on degrees.

use crate::ir::{Aggregation, Hedge, Implication, SNorm, TNorm};

impl TNorm {
    /// `a AND b`.
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Min => a.min(b),
            TNorm::Prod => a * b,
            TNorm::Lukasiewicz => (a + b - 1.0).max(0.0),
            TNorm::Drastic => {
                if b == 1.0 {
                    a
                } else if a == 1.0 {
                    b
                } else {
                    0.0
                }
            }
            TNorm::Einstein => a * b / (2.0 - (a + b - a * b)),
            TNorm::Hamacher => {
                let denominator = a + b - a * b;
                if denominator == 0.0 {
                    0.0
                } else {
                    a * b / denominator
                }
            }
            TNorm::Nilpotent => {
                if a + b > 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
        }
    }
}

impl SNorm {
    /// `a OR b`.
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Max => a.max(b),
            SNorm::ProbSum => a + b - a * b,
            SNorm::BoundedSum => (a + b).min(1.0),
            SNorm::DrasticSum => {
                if b == 0.0 {
                    a
                } else if a == 0.0 {
                    b
                } else {
                    1.0
                }
            }
            SNorm::EinsteinSum => (a + b) / (1.0 + a * b),
            SNorm::HamacherSum => {
                let denominator = 1.0 - a * b;
                if denominator == 0.0 {
                    1.0
                } else {
                    (a + b - 2.0 * a * b) / denominator
                }
            }
            SNorm::NilpotentMax => {
                if a + b < 1.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
        }
    }
}

impl Hedge {
    /// The hedged degree.
    pub fn apply(self, m: f64) -> f64 {
        match self {
            Hedge::Not => 1.0 - m,
            Hedge::Very => m * m,
            Hedge::Somewhat => m.sqrt(),
            Hedge::Extremely => {
                if m <= 0.5 {
                    2.0 * m * m
                } else {
                    let r = 1.0 - m;
                    1.0 - 2.0 * r * r
                }
            }
            Hedge::Seldom => {
                if m <= 0.5 {
                    (0.5 * m).sqrt()
                } else {
                    1.0 - (0.5 * (1.0 - m)).sqrt()
                }
            }
            Hedge::Power(p) => m.powf(p),
        }
    }
}

impl Implication {
    /// The implied degree at a point where the term has degree `m`, for activation `d`.
    pub fn apply(self, d: f64, m: f64) -> f64 {
        match self {
            Implication::Min => d.min(m),
            Implication::Prod => d * m,
            other => other.tnorm().apply(d, m),
        }
    }
}

impl Aggregation {
    /// Combines two implied degrees.
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Aggregation::Max => a.max(b),
            Aggregation::Sum => a + b,
            Aggregation::ProbSum => a + b - a * b,
            Aggregation::BoundedSum => (a + b).min(1.0),
            Aggregation::DrasticSum => SNorm::DrasticSum.apply(a, b),
            Aggregation::EinsteinSum => SNorm::EinsteinSum.apply(a, b),
            Aggregation::HamacherSum => SNorm::HamacherSum.apply(a, b),
            Aggregation::NilpotentMax => SNorm::NilpotentMax.apply(a, b),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const TNORMS: [TNorm; 7] = TNorm::ALL;
    const SNORMS: [SNorm; 7] = SNorm::ALL;

    #[test]
    fn hand_values() {
        assert_eq!(TNorm::Lukasiewicz.apply(0.7, 0.6), 0.7 + 0.6 - 1.0);
        assert_eq!(TNorm::Drastic.apply(0.7, 0.6), 0.0);
        assert!((TNorm::Einstein.apply(0.5, 0.5) - 0.25 / 1.25).abs() < 1e-15);
        assert!((TNorm::Hamacher.apply(0.5, 0.5) - 0.25 / 0.75).abs() < 1e-15);
        assert_eq!(TNorm::Nilpotent.apply(0.5, 0.4), 0.0);
        assert_eq!(TNorm::Nilpotent.apply(0.7, 0.4), 0.4);
        assert!((SNorm::EinsteinSum.apply(0.5, 0.5) - 1.0 / 1.25).abs() < 1e-15);
        assert!((SNorm::HamacherSum.apply(0.5, 0.5) - 0.5 / 0.75).abs() < 1e-15);
        assert_eq!(SNorm::NilpotentMax.apply(0.5, 0.4), 0.5);
        assert_eq!(SNorm::NilpotentMax.apply(0.7, 0.4), 1.0);
        assert_eq!(Hedge::Extremely.apply(0.25), 0.125);
        assert_eq!(Hedge::Extremely.apply(0.75), 0.875);
        assert_eq!(Hedge::Seldom.apply(0.125), 0.25);
        assert_eq!(Hedge::Seldom.apply(0.875), 0.75);
        assert_eq!(Hedge::Seldom.apply(Hedge::Extremely.apply(0.3)), 0.3);
    }

    proptest! {
        #[test]
        fn norms_are_commutative_bounded_with_identities(a in 0.0..=1.0f64, b in 0.0..=1.0f64) {
            for t in TNORMS {
                let v = t.apply(a, b);
                prop_assert!((v - t.apply(b, a)).abs() < 1e-12, "{t:?} not commutative");
                prop_assert!((-1e-15..=1.0 + 1e-15).contains(&v), "{t:?} out of [0,1]: {v}");
                prop_assert!(v <= a.min(b) + 1e-12, "{t:?} above min");
                prop_assert!((t.apply(a, 1.0) - a).abs() < 1e-12, "{t:?}: 1 is not the identity");
            }
            for s in SNORMS {
                let v = s.apply(a, b);
                prop_assert!((v - s.apply(b, a)).abs() < 1e-12, "{s:?} not commutative");
                prop_assert!((-1e-15..=1.0 + 1e-15).contains(&v), "{s:?} out of [0,1]: {v}");
                prop_assert!(v >= a.max(b) - 1e-12, "{s:?} below max");
                prop_assert!((s.apply(a, 0.0) - a).abs() < 1e-12, "{s:?}: 0 is not the identity");
            }
        }
    }
}
