//! `ln` and `sin`/`cos` in straight-line arithmetic, for one flight (`f64`) and for lanes alike.
//!
//! libm's functions are a call per lane: in a batch loop a call spills every vector register,
//! and the disturbances and sensors need a logarithm and a sine and cosine per random pair. These
//! use only IEEE additions, multiplications, divisions, square roots, selects and bit moves, in
//! the same order for every lane width, so lane `i` of a batch gets exactly the bits a single
//! flight gets (no fused or reordered operations). Both are within a few ulps of libm (tested).

use crate::lanes::Real;

/// 1.5 x 2^52: adding and subtracting it rounds a double of magnitude below 2^51 to the nearest
/// integer (ties to even) in two exact-by-construction operations, with no call and no branch.
const ROUNDER: f64 = 6_755_399_441_055_744.0;

/// ln 2 split so that `n * LN_2_HI` is exact for |n| < 2^20 (the high part has 32 zero bits).
const LN_2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
/// ln 2 minus the high part, rounded (fdlibm's `ln2_hi` and `ln2_lo`): `LN_2 - LN_2_HI` would
/// carry `LN_2`'s own rounding, a hundred ulps of `e^x` at the top of the range.
const LN_2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);

/// `x` rounded to the nearest integer, ties to even, for |x| < 2^51 (larger doubles are integers
/// already and come back unchanged up to the rounding of the sum; the callers' arguments are far
/// smaller).
#[inline(always)]
pub fn round_even<T: Real>(x: T) -> T {
    (x + T::all(ROUNDER)) - T::all(ROUNDER)
}

/// The natural logarithm of `x`, for positive normal `x` (what the random streams give: (0, 1]).
///
/// Reduction: `x = m 2^e` with `m` in [sqrt(1/2), sqrt(2)); `ln m = 2 atanh s` with
/// `s = (m - 1)/(m + 1)`, |s| <= 0.1716, where twelve terms of the odd series are exact to
/// 2e-20 relative; `e ln 2` is added in two parts so that it is exact.
#[inline(always)]
pub fn ln<T: Real>(x: T) -> T {
    let (m, e) = x.split_exponent();
    let big = m.simd_gt(T::all(std::f64::consts::SQRT_2));
    let m = (m * T::all(0.5)).select(big, m);
    let e = (e + T::one()).select(big, e);
    let f = m - T::one();
    let s = f / (T::all(2.0) + f);
    let z = s * s;
    // 1/3 + z/5 + z^2/7 + ... + z^10/23, by Horner from the smallest term.
    let mut series = T::all(1.0 / 23.0);
    for k in (1..11).rev() {
        series = T::all(1.0 / (2 * k + 1) as f64) + z * series;
    }
    let ln_m = T::all(2.0) * s + T::all(2.0) * s * z * series;
    e * T::all(LN_2_HI) + (ln_m + e * T::all(LN_2_LO))
}

/// `e^x`, with `x` clamped to [-708, 709] (where the result is a normal double).
///
/// Reduction: `x = n ln 2 + r` with `n` the nearest integer to `x / ln 2` and |r| <= 0.347
/// (`n ln 2` subtracted in the two parts [`ln`] uses); thirteen terms of the Taylor series of
/// `e^r` are exact to 4e-18 there; `2^n` is built from its bits.
#[inline(always)]
pub fn exp<T: Real>(x: T) -> T {
    let x = x.simd_max(T::all(-708.0)).simd_min(T::all(709.0));
    let n = round_even(x * T::all(std::f64::consts::LOG2_E));
    let r = (x - n * T::all(LN_2_HI)) - n * T::all(LN_2_LO);
    // Horner on 1/k!, k = 0..13 (the even-k signs of `taylor` do not apply: all terms are +).
    let mut series = T::all(taylor(13).abs());
    for k in (0..13).rev() {
        series = T::all(taylor(k).abs()) + r * series;
    }
    series * n.power_of_two()
}

/// `(sin 2 pi v, cos 2 pi v)`: the sine and cosine of `v` whole turns, for |v| < 2^51.
///
/// Turns make the reduction exact: `v` minus its nearest integer, then minus the nearest quarter,
/// leaves `w` in [-1/8, 1/8] with no rounding at all; `x = 2 pi w` is in [-pi/4, pi/4].
#[inline(always)]
pub fn sin_cos_turns<T: Real>(v: T) -> (T, T) {
    let w = v - round_even(v);
    let quarter = round_even(w * T::all(4.0));
    let x = (w - quarter * T::all(0.25)) * T::all(std::f64::consts::TAU);
    sin_cos_reduced(x, quarter)
}

/// `(sin x, cos x)` for an angle in radians, |x| < 1e6.
///
/// Reduction by the nearest multiple `q` of pi/2 in two parts (Cody and Waite): the first has 33
/// significant bits, so `q` times it is exact; the second is pi/2 minus the first, rounded (the
/// two are fdlibm's `pio2_1` and `pio2_1t`). For |x| <= pi/4 (`q` = 0) the argument is used as
/// it is, exactly.
#[inline(always)]
pub fn sin_cos<T: Real>(x: T) -> (T, T) {
    use std::f64::consts::FRAC_2_PI;
    const PI_2_HI: f64 = f64::from_bits(0x3ff9_21fb_5440_0000);
    const PI_2_LO: f64 = f64::from_bits(0x3dd0_b461_1a62_6331);
    let q = round_even(x * T::all(FRAC_2_PI));
    let r = (x - q * T::all(PI_2_HI)) - q * T::all(PI_2_LO);
    let quarter = q - T::all(4.0) * round_even(q * T::all(0.25));
    sin_cos_reduced(r, quarter)
}

/// The Taylor coefficient of x^n in sin (odd n) or cos (even n): (-1)^(n/2) / n!.
const fn taylor(n: u32) -> f64 {
    let mut factorial = 1.0;
    let mut k = 2;
    while k <= n {
        factorial *= k as f64;
        k += 1;
    }
    if (n / 2).is_multiple_of(2) {
        1.0 / factorial
    } else {
        -1.0 / factorial
    }
}

/// `(sin, cos)` of `x + quarter pi/2` for `x` in [-pi/4, pi/4] and `quarter` one of -2, -1, 0,
/// 1, 2: the Taylor series to x^15 (sine) and x^16 (cosine), exact to 5e-17 there, then the
/// quarter turns as swaps and sign changes.
#[inline(always)]
fn sin_cos_reduced<T: Real>(x: T, quarter: T) -> (T, T) {
    let x2 = x * x;
    // Horner in x^2 on the series' own coefficients, (-1)^k / (2k + 1)! and (-1)^k / (2k)!.
    let mut sin = T::all(taylor(15));
    for k in (1..7).rev() {
        sin = T::all(taylor(2 * k + 1)) + x2 * sin;
    }
    let sin = x + x * x2 * sin;
    let mut cos = T::all(taylor(16));
    for k in (1..8).rev() {
        cos = T::all(taylor(2 * k)) + x2 * cos;
    }
    let cos = T::one() + x2 * cos;
    let half = quarter.simd_abs().simd_eq(T::all(2.0));
    let up = quarter.simd_eq(T::one());
    let down = quarter.simd_eq(-T::one());
    let (sin, cos) = ((-sin).select(half, sin), (-cos).select(half, cos));
    let (sin, cos) = (cos.select(up, sin), (-sin).select(up, cos));
    let (sin, cos) = ((-cos).select(down, sin), sin.select(down, cos));
    (sin, cos)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::{Gather, Lanes, LANE_COUNT};

    fn ulps(ours: f64, libm: f64) -> f64 {
        (ours - libm).abs() / (libm.abs().max(1e-300) * f64::EPSILON)
    }

    #[test]
    fn logarithm_is_within_two_ulps_of_libm_on_the_unit_interval_and_beyond() {
        let mut worst = 0.0_f64;
        let mut x = 2f64.powi(-60);
        while x < 1e6 {
            let root2 = std::f64::consts::SQRT_2;
            for t in [
                1.0,
                1.0 + 1e-9,
                1.234_567,
                root2 - 1e-6,
                root2 + 1e-6,
                1.7,
                1.999_999,
            ] {
                let y = x * t;
                if (y - 1.0).abs() > 1e-3 {
                    worst = worst.max(ulps(ln(y), y.ln()));
                }
            }
            x *= 2.0;
        }
        assert!(worst <= 2.0, "worst error {worst} ulps");
        // Near 1 the result is small: measure against its own magnitude.
        for y in [1.0 - 1e-12, 1.0 + 1e-12, 0.999, 1.001] {
            assert!(ulps(ln(y), y.ln()) <= 2.0, "ln({y})");
        }
        assert_eq!(ln(1.0), 0.0);
        assert!(ulps(ln(2f64.powi(-52)), -52.0 * std::f64::consts::LN_2) <= 1.0);
    }

    #[test]
    fn sine_and_cosine_of_turns_are_within_three_ulps_of_libm_and_exact_at_quarters() {
        let mut worst = 0.0_f64;
        let n = 20_000;
        for i in -n..=n {
            let v = 1.37 * i as f64 / n as f64;
            let (s, c) = sin_cos_turns(v);
            // libm on the reduced turn, so that its own argument's rounding stays below an ulp.
            let (ls, lc) = (std::f64::consts::TAU * (v - v.round())).sin_cos();
            // Absolute error, in units of 2^-52: near the zeros a relative one means nothing.
            worst = worst.max((s - ls).abs().max((c - lc).abs()) / f64::EPSILON);
        }
        assert!(worst <= 3.0, "worst error {worst} x 2^-52");
        for (v, s, c) in [
            (0.0, 0.0_f64, 1.0),
            (0.25, 1.0, 0.0),
            (0.5, 0.0, -1.0),
            (-0.25, -1.0, 0.0),
            (3.0, 0.0, 1.0),
        ] {
            let (ours_s, ours_c) = sin_cos_turns(v);
            assert_eq!((ours_s.abs(), ours_c), (s.abs(), c), "v = {v}");
        }
        for x in [-3e-3, 0.5, 0.785, 0.786, 2.0, -7.0, 100.0, 12345.6] {
            let (s, c) = sin_cos(x);
            assert!((s - x.sin()).abs() <= 2.0 * f64::EPSILON, "sin {x}");
            assert!((c - x.cos()).abs() <= 2.0 * f64::EPSILON, "cos {x}");
        }
        // Small angles are not reduced at all: as accurate as the series.
        for x in [1e-300, 1e-9, 3.5e-3, -0.7] {
            assert!(ulps(sin_cos(x).0, x.sin()) <= 1.0, "sin {x}");
        }
    }

    #[test]
    fn exponential_is_within_two_ulps_of_libm() {
        let mut worst = 0.0_f64;
        let n = 100_000;
        for i in -n..=n {
            let x = 700.0 * (i as f64 / n as f64).powi(3);
            worst = worst.max(ulps(exp(x), x.exp()));
        }
        assert!(worst <= 2.0, "worst error {worst} ulps");
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(-1e4), exp(-708.0));
    }

    #[test]
    fn lanes_give_the_scalar_bits() {
        let xs: [f64; LANE_COUNT] = std::array::from_fn(|i| 0.013 + 0.37 * i as f64);
        let lanes = Lanes::gather(&xs);
        let (s, c) = sin_cos_turns(lanes);
        let (rs, rc) = sin_cos(lanes);
        let l = ln(lanes);
        let e = exp(-lanes);
        for (i, x) in xs.iter().enumerate() {
            assert_eq!(e.lane(i).to_bits(), exp(-*x).to_bits());
            let (si, ci) = sin_cos_turns(*x);
            assert_eq!(s.lane(i).to_bits(), si.to_bits());
            assert_eq!(c.lane(i).to_bits(), ci.to_bits());
            let (si, ci) = sin_cos(*x);
            assert_eq!(rs.lane(i).to_bits(), si.to_bits());
            assert_eq!(rc.lane(i).to_bits(), ci.to_bits());
            assert_eq!(l.lane(i).to_bits(), ln(*x).to_bits());
        }
    }
}
