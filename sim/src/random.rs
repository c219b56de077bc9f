//! Counter-based random streams with normal samples drawn in lanes.
//!
//! A stream is a 64-bit key; its `n`-th 64-bit value is SplitMix64's output mixer (Steele, Lea
//! and Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014; the constants are
//! theirs) applied to `key + (n + 1) x 0x9e3779b97f4a7c15`, which is exactly the sequence a
//! SplitMix64 generator seeded with `key` produces (it passes BigCrush). Being a function of the
//! counter, a value needs no state carried from the one before: eight flights' streams are
//! eight keys and one shared counter, drawn in one vector loop, and lane `i` gets exactly the
//! values flight `i` flown alone gets. Normal samples come in pairs by Box-Muller, with
//! [`crate::lane_math`]'s logarithm, sine and cosine, so they vectorise as well.
//!
//! Keys are the mixer applied to the caller's seed, so that seeds 0, 1, 2, ... give unrelated
//! streams. Two keys give overlapping sequences only if they differ by a multiple of the
//! increment smaller than the draws made, a chance of about 2^-40 for 10^7 draws per flight.

use crate::lane_math::{ln, sin_cos_turns};
use crate::lanes::Real;

/// SplitMix64's increment (the odd integer nearest 2^64 / golden ratio).
const INCREMENT: u64 = 0x9e37_79b9_7f4a_7c15;

/// SplitMix64's output mixer: a bijection of 64-bit words that spreads every bit over all.
#[inline(always)]
fn mix(z: u64) -> u64 {
    let z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    let z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The stream key for `seed`.
pub fn key(seed: u64) -> u64 {
    mix(seed)
}

/// The `n`-th 64-bit value of stream `key`.
#[inline(always)]
pub fn value(key: u64, n: u64) -> u64 {
    mix(key.wrapping_add(n.wrapping_add(1).wrapping_mul(INCREMENT)))
}

/// The top 52 bits of `bits` as a double in [1, 2).
#[inline(always)]
fn one_to_two(bits: u64) -> f64 {
    f64::from_bits(0x3ff0_0000_0000_0000 | (bits >> 12))
}

/// Pair `n` of stream `key` as two uniform doubles: the first in (0, 1] (a logarithm's
/// argument: never 0), the second in [0, 1); both on the grid of 2^-52.
#[inline(always)]
pub fn uniform_pair(key: u64, n: u64) -> (f64, f64) {
    let a = value(key, 2 * n);
    let b = value(key, 2 * n + 1);
    (2.0 - one_to_two(a), one_to_two(b) - 1.0)
}

/// A uniform double in [0, 1): the first value of pair `n`, for draws made once (a heading).
pub fn uniform(key: u64, n: u64) -> f64 {
    one_to_two(value(key, 2 * n)) - 1.0
}

/// Pair `n` of every lane's stream as two independent standard normal samples (Box-Muller:
/// `sqrt(-2 ln u1) (cos 2 pi u2, sin 2 pi u2)`). The smallest `u1` is 2^-52, so a sample's
/// magnitude never exceeds 8.49, which a normal distribution exceeds with probability 2e-17.
#[inline(always)]
pub fn normal_pair<T: Real>(keys: &T::Keys, n: u64) -> (T, T) {
    let (u1, u2) = T::uniform_pair(keys, n);
    let radius = (T::all(-2.0) * ln(u1)).simd_sqrt();
    let (sin, cos) = sin_cos_turns(u2);
    (radius * cos, radius * sin)
}

/// Normal pairs drawn per block.
const BLOCK: usize = 32;

/// A stream's normal pairs (every lane's, for [`crate::lanes::Lanes`]) handed out in order and
/// drawn [`BLOCK`] at a time. Drawn one at a time, each pair's chain of operations (hash,
/// logarithm, square root, sine) sat in the step's critical path; drawn in blocks, the pairs are
/// independent work the CPU overlaps. The values are the stream's, whatever the block: pair `n`
/// is a function of `n` alone.
#[derive(Clone, Debug)]
pub struct Normals<T: Real> {
    keys: T::Keys,
    /// The next pair handed out.
    position: u64,
    /// The stream index of `block[0]`, and how many entries of `block` are drawn.
    block_start: u64,
    drawn: usize,
    block: [(T, T); BLOCK],
}

impl<T: Real> Normals<T> {
    /// Stream `keys` from pair `position` on.
    pub fn new(keys: T::Keys, position: u64) -> Self {
        Normals {
            keys,
            position,
            block_start: position,
            drawn: 0,
            block: [(T::zero(), T::zero()); BLOCK],
        }
    }

    /// The stream keys.
    pub fn keys(&self) -> &T::Keys {
        &self.keys
    }

    /// The index of the next pair [`Normals::next_pair`] hands out.
    pub fn position(&self) -> u64 {
        self.position
    }

    /// The next pair of independent standard normal samples ([`normal_pair`]).
    #[inline(always)]
    pub fn next_pair(&mut self) -> (T, T) {
        let mut at = (self.position - self.block_start) as usize;
        if at >= self.drawn {
            self.block_start = self.position;
            for (j, pair) in self.block.iter_mut().enumerate() {
                *pair = normal_pair(&self.keys, self.position + j as u64);
            }
            self.drawn = BLOCK;
            at = 0;
        }
        self.position += 1;
        self.block[at]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::{Gather, Lanes, LANE_COUNT};

    #[test]
    fn the_stream_is_splitmix64_seeded_with_its_key() {
        // SplitMix64 written the usual stateful way, from its published definition.
        let mut state = 1234_u64;
        let mut next = || {
            state = state.wrapping_add(INCREMENT);
            mix(state)
        };
        for n in 0..100 {
            assert_eq!(value(1234, n), next());
        }
        // The mixer's first output from state 0 + increment, as published with SplitMix64.
        assert_eq!(value(0, 0), 0xe220_a839_7b1d_cdaf);
    }

    #[test]
    fn normal_samples_have_the_moments_and_tails_of_a_standard_normal() {
        let k = key(7);
        let n = 200_000;
        let (mut sum, mut sum2, mut sum4, mut beyond3, mut corr) = (0.0, 0.0, 0.0, 0usize, 0.0);
        for i in 0..n {
            let (a, b): (f64, f64) = normal_pair(&k, i);
            for x in [a, b] {
                sum += x;
                sum2 += x * x;
                sum4 += x * x * x * x;
                beyond3 += usize::from(x.abs() > 3.0);
            }
            corr += a * b;
        }
        let m = 2.0 * n as f64;
        let mean = sum / m;
        let variance = sum2 / m - mean * mean;
        // Standard errors: mean 1/sqrt(m) = 0.0016, variance sqrt(2/m) = 0.0022, fourth moment
        // sqrt(96/m) = 0.015; allow about four of each.
        assert!(mean.abs() < 0.007, "mean {mean}");
        assert!((variance - 1.0).abs() < 0.01, "variance {variance}");
        assert!((sum4 / m - 3.0).abs() < 0.06, "fourth moment {}", sum4 / m);
        // P(|x| > 3) = 0.0027: 1,080 of 400,000 expected, standard deviation 33.
        assert!((940..=1220).contains(&beyond3), "{beyond3} beyond 3 sigma");
        assert!(
            (corr / n as f64).abs() < 0.01,
            "pair correlation {}",
            corr / n as f64
        );
    }

    #[test]
    fn lanes_draw_each_flights_own_stream() {
        let keys: [u64; LANE_COUNT] = std::array::from_fn(|i| key(i as u64));
        for n in [0, 1, 17, 1_000_003] {
            let (a, b): (Lanes, Lanes) = normal_pair(&keys, n);
            for (i, k) in keys.iter().enumerate() {
                let (x, y): (f64, f64) = normal_pair(k, n);
                assert_eq!(
                    (a.lane(i).to_bits(), b.lane(i).to_bits()),
                    (x.to_bits(), y.to_bits())
                );
            }
        }
    }

    #[test]
    fn blocks_hand_out_the_streams_pairs_in_order() {
        let k = key(3);
        let mut normals = Normals::<f64>::new(k, 5);
        for n in 5..(5 + 3 * BLOCK as u64 + 7) {
            let (a, b) = normals.next_pair();
            let (x, y): (f64, f64) = normal_pair(&k, n);
            assert_eq!(
                (a.to_bits(), b.to_bits()),
                (x.to_bits(), y.to_bits()),
                "pair {n}"
            );
        }
        assert_eq!(normals.position(), 5 + 3 * BLOCK as u64 + 7);
    }
}
