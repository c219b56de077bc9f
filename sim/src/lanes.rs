//! Several flights stepped at once: the SIMD lane type and moving values in and out of it.
//!
//! The physics, the cascade and the mission loop are generic over their scalar, `f64` for one
//! flight or [`Lanes`] for [`LANE_COUNT`] flights side by side. A lane holds one flight; every
//! operation acts lane by lane with the same IEEE operations as the scalar code, so lane `i` of
//! a batch is bit-identical to flying flight `i` alone. Branches that differ between flights
//! become per-lane selects; branches on shared data (the vehicle, the step, the settings) stay
//! branches. The lanes are plain arrays ([`simba::simd::AutoSimd`]), which LLVM vectorises for
//! whatever the calling function is compiled for (AVX-512 or AVX2 chosen at run time).

use nalgebra::{Quaternion, Scalar, UnitQuaternion, Vector3, Vector4};
use std::sync::atomic::{AtomicU8, Ordering};

use simba::simd::{SimdRealField, SimdValue};

/// Eight `f64` lanes: one AVX-512 register, two AVX2 registers.
pub type Lanes = simba::simd::AutoF64x8;

/// Flights per batch.
pub const LANE_COUNT: usize = 8;

/// A real scalar the simulator can run on: `f64` or [`Lanes`].
pub trait Real: SimdRealField<Element = f64> + Copy {
    /// The same value in every lane.
    fn all(value: f64) -> Self {
        Self::splat(value)
    }

    /// Runs `work`: inline for `f64`; for [`Lanes`], in a function of its own compiled for the
    /// widest instruction set the CPU has (see [`on_widest`]).
    #[inline(always)]
    fn out_of_line<R>(work: impl FnOnce() -> R) -> R {
        work()
    }

    /// One random stream key per lane ([`crate::random`]).
    type Keys: Copy + std::fmt::Debug + Send + Sync + 'static;

    /// `(m, e)` with `self = m 2^e`, `m` in [1, 2), for positive normal values, lane by lane
    /// (bit moves that vectorise, unlike libm's `frexp`).
    fn split_exponent(self) -> (Self, Self);

    /// Pair `n` of every lane's stream as uniform doubles ([`crate::random::uniform_pair`]).
    fn uniform_pair(keys: &Self::Keys, n: u64) -> (Self, Self);

    /// `2^self` for integer values in [-1022, 1023], built from the bits, lane by lane.
    fn power_of_two(self) -> Self;
}

/// [`Real::power_of_two`] of one double.
#[inline(always)]
fn power_of_two(n: f64) -> f64 {
    // n + 1023 as the low bits of 2^52's mantissa, then moved into the exponent field.
    let biased = (n + (1023.0 + 4_503_599_627_370_496.0)).to_bits() & 0x7ff;
    f64::from_bits(biased << 52)
}

/// [`Real::split_exponent`] of one double.
#[inline(always)]
fn split_exponent(x: f64) -> (f64, f64) {
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    let bits = x.to_bits();
    let mantissa = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    // The biased exponent as the low bits of 2^52's mantissa: exact, and no integer conversion
    // (which AVX2 lacks for 64-bit integers).
    let biased = f64::from_bits(0x4330_0000_0000_0000 | (bits >> 52)) - TWO_52;
    (mantissa, biased - 1023.0)
}

impl Real for f64 {
    type Keys = u64;

    #[inline(always)]
    fn split_exponent(self) -> (f64, f64) {
        split_exponent(self)
    }

    #[inline(always)]
    fn uniform_pair(key: &u64, n: u64) -> (f64, f64) {
        crate::random::uniform_pair(*key, n)
    }

    #[inline(always)]
    fn power_of_two(self) -> f64 {
        power_of_two(self)
    }
}

impl Real for Lanes {
    #[inline(always)]
    fn out_of_line<R>(work: impl FnOnce() -> R) -> R {
        on_widest(work)
    }

    type Keys = [u64; LANE_COUNT];

    #[inline(always)]
    fn split_exponent(self) -> (Lanes, Lanes) {
        let (mut m, mut e) = ([0.0; LANE_COUNT], [0.0; LANE_COUNT]);
        for i in 0..LANE_COUNT {
            (m[i], e[i]) = split_exponent(self.0[i]);
        }
        (simba::simd::AutoSimd(m), simba::simd::AutoSimd(e))
    }

    #[inline(always)]
    fn uniform_pair(keys: &[u64; LANE_COUNT], n: u64) -> (Lanes, Lanes) {
        let (mut a, mut b) = ([0.0; LANE_COUNT], [0.0; LANE_COUNT]);
        for i in 0..LANE_COUNT {
            (a[i], b[i]) = crate::random::uniform_pair(keys[i], n);
        }
        (simba::simd::AutoSimd(a), simba::simd::AutoSimd(b))
    }

    #[inline(always)]
    fn power_of_two(self) -> Lanes {
        simba::simd::AutoSimd(self.0.map(power_of_two))
    }
}

/// Runs `work` (which should be `#[inline(always)]`, as closures passed here are) in a function
/// compiled for the [`LaneLevel::selected`] instruction set: AVX-512, AVX2 or the baseline. Lane
/// code relies on LLVM's SLP vectoriser to turn `[f64; 8]` arithmetic into vector instructions;
/// in a large function it also merges unrelated statements and then shuffles between the
/// layouts, so the hot parts (the fuzzy surfaces, the controller) are compiled on their own.
/// The results are bit-identical at every level (no fused or reordered operations).
#[inline(always)]
pub fn on_widest<R>(work: impl FnOnce() -> R) -> R {
    match LaneLevel::selected() {
        // SAFETY: `selected` only returns levels the CPU supports.
        #[cfg(target_arch = "x86_64")]
        LaneLevel::Avx512 => unsafe { on_avx512(work) },
        // SAFETY: as above.
        #[cfg(target_arch = "x86_64")]
        LaneLevel::Avx2 => unsafe { on_avx2(work) },
        _ => on_baseline(work),
    }
}

/// The instruction sets lane code can run on, widest first. Every level gives bit-identical
/// results (no fused multiply-add, no reordering).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LaneLevel {
    /// AVX-512F with DQ (64-bit integer multiplies, for the random streams): one 8 x f64
    /// register per lane value. Every AVX-512 CPU but the Xeon Phi has both.
    Avx512,
    /// AVX2: two 4 x f64 registers per lane value.
    Avx2,
    /// Whatever the crate is compiled for (SSE2 on plain x86-64).
    Baseline,
}

/// The level lane code runs at, once chosen: 0 = not chosen yet, else 1 + the level's index.
static SELECTED: AtomicU8 = AtomicU8::new(0);

/// The environment variable that narrows the level for a whole process (`avx512`, `avx2` or
/// `baseline`), for measuring one machine at several levels.
pub const LANE_LEVEL_VARIABLE: &str = "QUADSIM_LANES";

impl LaneLevel {
    const ALL: [LaneLevel; 3] = [LaneLevel::Avx512, LaneLevel::Avx2, LaneLevel::Baseline];

    /// The widest level this CPU supports.
    pub fn detect() -> LaneLevel {
        #[cfg(target_arch = "x86_64")]
        {
            if LaneLevel::Avx512.is_supported() {
                return LaneLevel::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return LaneLevel::Avx2;
            }
        }
        LaneLevel::Baseline
    }

    /// True when this CPU can run `self`.
    pub fn is_supported(self) -> bool {
        match self {
            #[cfg(target_arch = "x86_64")]
            LaneLevel::Avx512 => {
                std::arch::is_x86_feature_detected!("avx512f")
                    && std::arch::is_x86_feature_detected!("avx512dq")
            }
            #[cfg(target_arch = "x86_64")]
            LaneLevel::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(not(target_arch = "x86_64"))]
            LaneLevel::Avx512 | LaneLevel::Avx2 => false,
            LaneLevel::Baseline => true,
        }
    }

    /// The level's name as [`LANE_LEVEL_VARIABLE`] spells it.
    pub fn name(self) -> &'static str {
        match self {
            LaneLevel::Avx512 => "avx512",
            LaneLevel::Avx2 => "avx2",
            LaneLevel::Baseline => "baseline",
        }
    }

    /// The level lane code runs at: [`LaneLevel::detect`], unless [`LANE_LEVEL_VARIABLE`] or
    /// [`LaneLevel::select`] chose another one this CPU supports. A variable naming no level or
    /// one the CPU lacks is reported once on stderr and ignored.
    #[inline]
    pub fn selected() -> LaneLevel {
        match SELECTED.load(Ordering::Relaxed) {
            0 => LaneLevel::select_from_environment(),
            n => LaneLevel::ALL[n as usize - 1],
        }
    }

    /// Makes lane code run at `level` from now on (benchmarks compare the levels this way);
    /// refused, with the reason, when this CPU lacks it. Results do not depend on it.
    pub fn select(level: LaneLevel) -> Result<(), String> {
        if !level.is_supported() {
            return Err(format!("this CPU cannot run {} lanes", level.name()));
        }
        SELECTED.store(1 + level as u8, Ordering::Relaxed);
        Ok(())
    }

    #[cold]
    fn select_from_environment() -> LaneLevel {
        let detected = LaneLevel::detect();
        let chosen = match std::env::var(LANE_LEVEL_VARIABLE) {
            Ok(name) => match LaneLevel::ALL.into_iter().find(|l| l.name() == name) {
                Some(level) if level.is_supported() => level,
                found => {
                    let why = if found.is_some() {
                        "this CPU lacks it"
                    } else {
                        "expected avx512, avx2 or baseline"
                    };
                    eprintln!(
                        "warning: {LANE_LEVEL_VARIABLE}={name} ignored ({why}); lanes run at {}",
                        detected.name()
                    );
                    detected
                }
            },
            Err(_) => detected,
        };
        // Another thread may have chosen meanwhile: the first choice stands.
        let _ =
            SELECTED.compare_exchange(0, 1 + chosen as u8, Ordering::Relaxed, Ordering::Relaxed);
        LaneLevel::selected()
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq")]
#[inline(never)]
unsafe fn on_avx512<R>(work: impl FnOnce() -> R) -> R {
    work()
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
unsafe fn on_avx2<R>(work: impl FnOnce() -> R) -> R {
    work()
}

#[inline(never)]
fn on_baseline<R>(work: impl FnOnce() -> R) -> R {
    work()
}

/// Moves per-flight values into lanes and back: `gather` lane `i` from `items[i]`, `lane(i)`
/// takes it out again.
pub trait Gather: Sized {
    /// The per-flight (scalar) form.
    type Single: Copy;
    /// Lane `i` holds `items[i]`.
    fn gather(items: &[Self::Single; LANE_COUNT]) -> Self;
    /// The value in lane `i`.
    fn lane(&self, i: usize) -> Self::Single;
}

impl Gather for Lanes {
    type Single = f64;
    #[inline]
    fn gather(items: &[f64; LANE_COUNT]) -> Self {
        simba::simd::AutoSimd(*items)
    }
    #[inline]
    fn lane(&self, i: usize) -> f64 {
        self.extract(i)
    }
}

impl Gather for Vector3<Lanes> {
    type Single = Vector3<f64>;
    #[inline]
    fn gather(items: &[Vector3<f64>; LANE_COUNT]) -> Self {
        Vector3::from_fn(|r, _| Lanes::gather(&std::array::from_fn(|i| items[i][r])))
    }
    #[inline]
    fn lane(&self, i: usize) -> Vector3<f64> {
        self.map(|x| x.extract(i))
    }
}

impl Gather for Vector4<Lanes> {
    type Single = Vector4<f64>;
    #[inline]
    fn gather(items: &[Vector4<f64>; LANE_COUNT]) -> Self {
        Vector4::from_fn(|r, _| Lanes::gather(&std::array::from_fn(|i| items[i][r])))
    }
    #[inline]
    fn lane(&self, i: usize) -> Vector4<f64> {
        self.map(|x| x.extract(i))
    }
}

impl Gather for Quaternion<Lanes> {
    type Single = Quaternion<f64>;
    #[inline]
    fn gather(items: &[Quaternion<f64>; LANE_COUNT]) -> Self {
        Quaternion::from(Vector4::gather(&std::array::from_fn(|i| items[i].coords)))
    }
    #[inline]
    fn lane(&self, i: usize) -> Quaternion<f64> {
        Quaternion::from(self.coords.lane(i))
    }
}

impl Gather for UnitQuaternion<Lanes> {
    type Single = UnitQuaternion<f64>;
    #[inline]
    fn gather(items: &[UnitQuaternion<f64>; LANE_COUNT]) -> Self {
        UnitQuaternion::new_unchecked(Quaternion::gather(&std::array::from_fn(|i| {
            *items[i].quaternion()
        })))
    }
    #[inline]
    fn lane(&self, i: usize) -> UnitQuaternion<f64> {
        UnitQuaternion::new_unchecked(self.quaternion().lane(i))
    }
}

/// `Scalar` is what nalgebra asks of a matrix entry; both [`Real`] types are.
const _: fn() = || {
    fn is_scalar<T: Scalar>() {}
    is_scalar::<f64>();
    is_scalar::<Lanes>();
};

/// A value with lane `i` set to `f(i)`, for `f64` (one lane) and [`Lanes`] alike.
#[inline]
pub fn from_lanes<T: Real>(f: impl Fn(usize) -> f64) -> T {
    let mut x = T::splat(f(0));
    for i in 1..T::LANES {
        x.replace(i, f(i));
    }
    x
}

/// A vector with lane `i` set to `f(i)`.
#[inline]
pub fn vector_from_lanes<T: Real>(f: impl Fn(usize) -> Vector3<f64>) -> Vector3<T> {
    Vector3::from_fn(|r, _| from_lanes(|i| f(i)[r]))
}

/// Lane `i` of a state, for `f64` (lane 0 only) and [`Lanes`] alike.
#[inline]
pub fn state_lane<T: Real>(s: &crate::State<T>, i: usize) -> crate::State {
    crate::State {
        position: s.position.map(|x| x.extract(i)),
        velocity: s.velocity.map(|x| x.extract(i)),
        attitude: UnitQuaternion::new_unchecked(Quaternion::from(
            s.attitude.coords.map(|x| x.extract(i)),
        )),
        body_rates: s.body_rates.map(|x| x.extract(i)),
        rotor_speeds: s.rotor_speeds.map(|x| x.extract(i)),
    }
}

/// The Hamilton product `a b`, written out so it is always inlined (nalgebra's is not, and a
/// batch loop would then call a function compiled without its vector instructions).
#[inline(always)]
pub fn quat_mul<T: Real>(a: &Quaternion<T>, b: &Quaternion<T>) -> Quaternion<T> {
    Quaternion::new(
        a.w * b.w - a.i * b.i - a.j * b.j - a.k * b.k,
        a.w * b.i + a.i * b.w + a.j * b.k - a.k * b.j,
        a.w * b.j - a.i * b.k + a.j * b.w + a.k * b.i,
        a.w * b.k + a.i * b.j - a.j * b.i + a.k * b.w,
    )
}

/// `q / |q|`.
#[inline(always)]
pub fn normalized<T: Real>(q: &Quaternion<T>) -> UnitQuaternion<T> {
    let inverse_norm = T::one() / (q.w * q.w + q.i * q.i + q.j * q.j + q.k * q.k).simd_sqrt();
    UnitQuaternion::new_unchecked(Quaternion::new(
        q.w * inverse_norm,
        q.i * inverse_norm,
        q.j * inverse_norm,
        q.k * inverse_norm,
    ))
}

/// `v` rotated by the unit quaternion `q` (`inverse`: by its inverse):
/// `v + w t + u x t` with `t = 2 u x v`, `u` the vector part.
#[inline(always)]
pub fn rotate<T: Real>(q: &UnitQuaternion<T>, v: &Vector3<T>, inverse: bool) -> Vector3<T> {
    let u = Vector3::new(q.i, q.j, q.k);
    let u = if inverse { -u } else { u };
    let cross = |a: &Vector3<T>, b: &Vector3<T>| {
        Vector3::new(
            a.y * b.z - a.z * b.y,
            a.z * b.x - a.x * b.z,
            a.x * b.y - a.y * b.x,
        )
    };
    let t = cross(&u, v) * T::all(2.0);
    v + t * q.w + cross(&u, &t)
}

/// `atan2(y, x)` for `y, x >= 0` (the first quadrant, [0, pi/2]), in straight-line arithmetic
/// that vectorises (libm's `atan2` is a call per lane, and a call in a batch loop spills every
/// vector register). Within 3 ulps of `f64::atan2` (tested: 2.6 at worst); NaN if both are 0 or either is NaN.
///
/// Reduction: the smaller over the larger of `y` and `x` gives `r` in [0, 1] (mirrored about
/// pi/4 when `y > x`); `r > tan(pi/8)` moves to `(r - 1)/(r + 1)` about pi/4; the half-angle
/// identity `atan t = 2 atan(t / (1 + sqrt(1 + t^2)))` leaves |h| <= tan(pi/16) = 0.199, where
/// ten terms of the Taylor series are exact to 5e-16 relative.
#[inline(always)]
pub fn atan2_first_quadrant<T: Real>(y: T, x: T) -> T {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};
    const TAN_PI_8: f64 = 0.414_213_562_373_095_03;
    let steep = y.simd_gt(x);
    let (small, large) = (x.select(steep, y), y.select(steep, x));
    let shifted = small.simd_gt(large * T::all(TAN_PI_8));
    let t = (small - large).select(shifted, small) / (small + large).select(shifted, large);
    let h = t / (T::one() + (T::one() + t * t).simd_sqrt());
    let z = h * h;
    // 1 - z/3 + z^2/5 - ... + z^9/19, by Horner from the smallest term.
    let mut series = T::all(-1.0 / 19.0);
    for k in (0..9).rev() {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        series = T::all(sign / (2 * k + 1) as f64) + z * series;
    }
    let angle = T::all(2.0) * h * series + T::all(FRAC_PI_4).select(shifted, T::zero());
    (T::all(FRAC_PI_2) - angle).select(steep, angle)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_quadrant_atan2_is_within_three_ulps_of_libm() {
        let mut worst = 0.0_f64;
        let n = 2000;
        for i in 0..=n {
            for scale in [1e-300, 1e-8, 1.0, 3.7, 1e8] {
                let phi = std::f64::consts::FRAC_PI_2 * i as f64 / n as f64;
                let (y, x) = (phi.sin() * scale, phi.cos() * scale);
                let ours = atan2_first_quadrant(y, x);
                let libm = y.atan2(x);
                let ulp = libm.abs().max(f64::MIN_POSITIVE) * f64::EPSILON;
                worst = worst.max((ours - libm).abs() / ulp);
            }
        }
        assert!(worst <= 3.0, "worst error {worst} ulps");
        assert_eq!(atan2_first_quadrant(0.0, 1.0), 0.0);
        assert_eq!(atan2_first_quadrant(1.0, 0.0), std::f64::consts::FRAC_PI_2);
        assert!(atan2_first_quadrant(f64::NAN, 1.0).is_nan());
        // Lanes give the scalar result lane by lane.
        let ys: [f64; LANE_COUNT] = std::array::from_fn(|i| 0.1 + i as f64);
        let lanes = atan2_first_quadrant(Lanes::gather(&ys), Lanes::all(2.5));
        for (i, y) in ys.iter().enumerate() {
            assert_eq!(
                lanes.lane(i).to_bits(),
                atan2_first_quadrant(*y, 2.5).to_bits()
            );
        }
    }
}
