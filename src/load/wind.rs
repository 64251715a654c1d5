//! Two-parameter Weibull wind `v(seed, t)`: a pure function of the seed and time.
//!
//! Samples `v_j` at `t_j = j·Δ` (`Δ` = `wind_sample_period`, j = 0, 1, …) are drawn by
//! the inverse CDF
//!
//! ```text
//! v_j = c (−ln(1 − U_j))^(1/k)
//! ```
//!
//! and `v(t)` interpolates linearly between them (`v(t) = v_0` for `t < 0` and for a
//! NaN `t`; beyond `2⁵²` sample periods, where `f64` times no longer resolve a
//! period, `v(t)` holds the sample there).
//!
//! `U_j` comes from a counter-addressable generator, so any sample can be computed
//! without its predecessors: the ChaCha20 block function (20 rounds; the original
//! Bernstein layout with a 64-bit block counter and a 64-bit stream id, as in the
//! `rand_chacha` crate) with key = the seed as a little-endian `u64` padded with
//! zeros to 32 bytes and stream id 0. Sample `j` takes keystream words `2j` and
//! `2j + 1` as a little-endian `u64` `w` (word `2j` is the low half), and
//! `U_j = (w >> 11) · 2⁻⁵³ ∈ [0, 1)`. With stream id 0 this is the layout of
//! RFC 8439 §2.3 with the block counter widened into the first nonce word: for the
//! all-zero key `U_0 = (0x903df1a0ade0b876 >> 11) · 2⁻⁵³`, from the keystream
//! `76 b8 e0 ad a0 f1 3d 90 …` of RFC 8439 A.1 test vector #1.
//!
//! `ln` and `pow` come from the pure-Rust `libm` crate (a port of musl's libm), not
//! from the platform's C library, so `U_j`, `v_j` and `v(t)` are bit-identical
//! whatever the order, pattern or platform of evaluation.

use std::cell::Cell;

use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha20Rng;

/// Largest sample index `v(t)` interpolates from: `2⁵²`, where the spacing of
/// `f64` reaches one sample period.
const LAST_INDEX: f64 = 4_503_599_627_370_496.0;

/// Uniform number `U_j ∈ [0, 1)` of sample `j` for `seed`.
pub fn uniform(seed: u64, j: u64) -> f64 {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    let mut rng = ChaCha20Rng::from_seed(key);
    rng.set_word_pos(2 * j as u128);
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Inverse Weibull CDF: the wind speed of probability `u`.
pub fn weibull_quantile(u: f64, shape_k: f64, scale_c: f64) -> f64 {
    scale_c * libm::pow(-libm::log(1.0 - u), 1.0 / shape_k)
}

/// Interpolated Weibull wind of one seed.
#[derive(Clone, Debug)]
pub struct WindField {
    seed: u64,
    shape_k: f64,
    scale_c: f64,
    /// `1/Δ`, the samples per second.
    rate: f64,
    /// The last interval used: (j, v_j, v_{j+1}); a transparent cache.
    interval: Cell<(u64, f64, f64)>,
}

impl WindField {
    /// The wind of `seed` with Weibull shape `shape_k`, scale `scale_c` \[m/s\] and
    /// sample period `period` \[s\].
    pub fn new(seed: u64, shape_k: f64, scale_c: f64, period: f64) -> Self {
        let field = WindField {
            seed,
            shape_k,
            scale_c,
            rate: 1.0 / period,
            interval: Cell::new((0, 0.0, 0.0)),
        };
        field.interval.set((0, field.sample(0), field.sample(1)));
        field
    }

    /// Sample `j` \[m/s\].
    pub fn sample(&self, j: u64) -> f64 {
        weibull_quantile(uniform(self.seed, j), self.shape_k, self.scale_c)
    }

    /// Wind speed at time `t` \[m/s\].
    #[inline(always)]
    pub fn speed(&self, t: f64) -> f64 {
        // A NaN time counts as 0; the upper bound keeps `j + 1` in range.
        let s = t * self.rate;
        let s = if s.is_nan() {
            0.0
        } else {
            s.clamp(0.0, LAST_INDEX)
        };
        // s ≥ 0: truncation is the floor. Through i64 (s < 2⁵²): a single
        // instruction each way on every x86-64, where `floor` and the conversions
        // between f64 and u64 are several.
        let whole = s as i64;
        let frac = s - whole as f64;
        let j = whole as u64;
        let (cached, mut v0, mut v1) = self.interval.get();
        if cached != j {
            (v0, v1) = self.enter_interval(j);
        }
        v0 + frac * (v1 - v0)
    }

    /// The samples at both ends of interval `j`, cached (drawing a sample is
    /// microseconds of work, once per sample period: kept out of line).
    #[cold]
    #[inline(never)]
    fn enter_interval(&self, j: u64) -> (f64, f64) {
        let (cached, _, v1) = self.interval.get();
        let v0 = if j == cached.wrapping_add(1) {
            v1
        } else {
            self.sample(j)
        };
        let v1 = self.sample(j + 1);
        self.interval.set((j, v0, v1));
        (v0, v1)
    }
}
