//! A tuning run's search space: named numbers with bounds, searched in unit coordinates.
//!
//! The optimiser works in `[0, 1]^n` (one unit per bound width, so that one step size suits
//! every number); a point outside the unit box is mirrored back into it, so every candidate is
//! inside the bounds and none is wasted on a penalty. A gain whose bounds span decades is
//! searched on a log scale.

/// How a number maps to its unit coordinate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// `lo + t (hi - lo)`.
    Linear,
    /// `lo (hi / lo)^t`, for a positive gain whose bounds span decades.
    Log,
}

/// One tunable number.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Dimension {
    /// Its name, `controller.number` (`lateral.ep_knot`, `pid.lateral.kp`).
    pub name: String,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// Where the search starts.
    pub start: f64,
    /// How it maps to its unit coordinate.
    pub scale: Scale,
}

impl Dimension {
    /// The unit coordinate of `x` (0 at `lo`, 1 at `hi`).
    pub fn to_unit(&self, x: f64) -> f64 {
        if self.hi == self.lo {
            return 0.5;
        }
        match self.scale {
            Scale::Linear => (x - self.lo) / (self.hi - self.lo),
            Scale::Log => (x / self.lo).ln() / (self.hi / self.lo).ln(),
        }
    }

    /// The number at unit coordinate `t`, mirrored into `[0, 1]` first.
    pub fn from_unit(&self, t: f64) -> f64 {
        let t = mirror(t);
        let x = match self.scale {
            Scale::Linear => self.lo + t * (self.hi - self.lo),
            Scale::Log => self.lo * (self.hi / self.lo).powf(t),
        };
        // Rounding must not leave the bounds the file declared.
        x.clamp(self.lo, self.hi)
    }
}

/// `t` folded into `[0, 1]` by reflection at both ends (period 2).
fn mirror(t: f64) -> f64 {
    if !t.is_finite() {
        return 0.5;
    }
    let r = t.rem_euclid(2.0);
    if r > 1.0 {
        2.0 - r
    } else {
        r
    }
}

/// The numbers a run tunes, in a fixed order.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Space {
    /// The dimensions.
    pub dimensions: Vec<Dimension>,
}

impl Space {
    /// The number of dimensions.
    pub fn len(&self) -> usize {
        self.dimensions.len()
    }

    /// Whether nothing is tunable.
    pub fn is_empty(&self) -> bool {
        self.dimensions.is_empty()
    }

    /// The starting point's numbers.
    pub fn start(&self) -> Vec<f64> {
        self.dimensions.iter().map(|d| d.start).collect()
    }

    /// The unit coordinates of `x`.
    pub fn to_unit(&self, x: &[f64]) -> Vec<f64> {
        self.dimensions
            .iter()
            .zip(x)
            .map(|(d, &x)| d.to_unit(x))
            .collect()
    }

    /// The numbers at unit coordinates `u` (mirrored into the unit box).
    pub fn from_unit(&self, u: &[f64]) -> Vec<f64> {
        self.dimensions
            .iter()
            .zip(u)
            .map(|(d, &t)| d.from_unit(t))
            .collect()
    }
}

/// `x` rounded to `digits` significant digits (`x` itself if that leaves `[lo, hi]`).
pub fn round_to(x: f64, digits: u32, lo: f64, hi: f64) -> f64 {
    if x == 0.0 || !x.is_finite() || digits == 0 {
        return x;
    }
    let exponent = x.abs().log10().floor() as i32 + 1 - digits as i32;
    // Parsing the decimal text gives the double nearest to it, as the rule file will.
    let rounded: f64 = if exponent >= 0 {
        let scale = 10f64.powi(exponent);
        (x / scale).round() * scale
    } else {
        format!("{x:.prec$}", prec = (-exponent) as usize)
            .parse()
            .unwrap_or(x)
    };
    if (lo..=hi).contains(&rounded) {
        rounded
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_keeps_significant_digits_inside_the_bounds() {
        assert_eq!(round_to(0.41275702483501553, 4, 0.05, 0.9), 0.4128);
        assert_eq!(round_to(13.886102633290104, 4, 4.0, 14.0), 13.89);
        assert_eq!(round_to(13.99996, 4, 4.0, 14.0), 14.0);
        assert_eq!(round_to(123456.0, 2, 0.0, 1e6), 120000.0);
        // Rounding up past a bound keeps the exact value.
        assert_eq!(round_to(0.89896, 2, 0.05, 0.899), 0.89896);
        assert_eq!(round_to(-0.5, 4, -1.0, 0.0), -0.5);
    }

    #[test]
    fn mirroring_folds_every_real_into_the_unit_interval() {
        assert_eq!(mirror(0.25), 0.25);
        assert_eq!(mirror(1.25), 0.75);
        assert_eq!(mirror(-0.25), 0.25);
        assert_eq!(mirror(2.25), 0.25);
        assert_eq!(mirror(-1.5), 0.5);
        assert_eq!(mirror(f64::NAN), 0.5);
    }

    #[test]
    fn unit_coordinates_round_trip_on_both_scales() {
        for scale in [Scale::Linear, Scale::Log] {
            let d = Dimension {
                name: "k".into(),
                lo: 0.5,
                hi: 32.0,
                start: 4.0,
                scale,
            };
            let t = d.to_unit(4.0);
            assert!((d.from_unit(t) - 4.0).abs() < 1e-12, "{scale:?}");
            assert_eq!(d.from_unit(0.0), 0.5);
            assert_eq!(d.from_unit(1.0), 32.0);
            assert!((0.5..=32.0).contains(&d.from_unit(7.3)));
        }
    }
}
