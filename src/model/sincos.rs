//! `sin x` and `cos x` together, for the mesh phase: the right-hand side needs both
//! at one angle per call, and the platform's `sin_cos` (a call into the C library,
//! with its own argument checks) was a fifth of the time of a simulation.
//!
//! Method (fdlibm's, whose coefficients are used): with `n` the integer nearest to
//! `x · 2/π` (ties to even) the
//! reduced argument `r = x − n π/2 ∈ [−π/4, π/4]` is computed with π/2 split into
//! two parts, `π/2 = P_hi + P_lo` (`P_hi` the nearest double, `P_lo` the nearest
//! double to the rest), by two fused multiply-adds: `r₁ = x − n·P_hi` is exact (for
//! `|x| ≥ 1` both `x` and `n·P_hi` are multiples of 2⁻⁵², and so is `r₁`, with
//! `|r₁| < 1`; below, `n ∈ {0, ±1}` and Sterbenz's lemma applies), then
//! `r = r₁ − n·P_lo` is rounded once; what is left out, `n·(π/2 − P_hi − P_lo)`, is
//! below `2⁻⁸⁹` for `|n| < 2²⁰` (`π/2 − P_hi − P_lo = −1.497·10⁻³³`). Two dependent
//! steps, where Cody–Waite's three-part split without fused multiply-adds takes
//! three: the right-hand side waits for this result. Then
//!
//! ```text
//! sin r = r + r³ (S1 + r² (S2 + … + r² S6))          (|error| < 2⁻⁵⁸ on [−π/4, π/4])
//!       (evaluated by Estrin's scheme, (S1 + z S2) + z²(S3 + z S4) + z⁴(S5 + z S6)
//!       with z = r², whose independent pairs shorten the chain of dependent
//!       operations: the right-hand side waits for this result)
//! cos r = 1 − r²/2 + r⁴ (C1 + r² (C2 + … + r² C6))
//! (sin x, cos x) = (sin r, cos r), (cos r, −sin r), (−sin r, −cos r), (−cos r, sin r)
//!                  for n mod 4 = 0, 1, 2, 3.
//! ```
//!
//! The result is within a few units in the last place of the exact value (the tests
//! compare with the standard library over the whole range). For `|x| ≥ 2²⁰·π/2 ≈
//! 1.6·10⁶` (a mesh phase after about an hour at rated speed) or a non-finite `x`
//! the standard library's `sin_cos` is used. Plain arithmetic and fused
//! multiply-adds only (the reduction's two steps, the rounding to
//! `n` and the polynomials' steps, each rounded once: FMA instructions in the
//! integrators' AVX copy, the library's exactly rounded `fma` elsewhere,
//! [`crate::solver::avx`]): the same bits on every platform.

/// π/2 in two parts: the nearest double and the nearest double to the rest.
const PIO2_HI: f64 = std::f64::consts::FRAC_PI_2;
const PIO2_LO: f64 = 6.123_233_995_736_766e-17;
/// 2/π.
const INV_PIO2: f64 = std::f64::consts::FRAC_2_PI;
/// 1.5·2⁵²: `(y + SHIFTER) − SHIFTER` rounds `y` (|y| < 2⁵¹) to the nearest
/// integer in plain arithmetic (`f64::round` is a library call on baseline x86-64).
const SHIFTER: f64 = 6_755_399_441_055_744.0;
/// Largest |x| reduced here (|n| < 2²⁰, so that the part of π/2 that the two
/// parts leave out contributes below 2⁻⁸⁹).
const REDUCTION_LIMIT: f64 = 1_048_576.0 * std::f64::consts::FRAC_PI_2;

const S1: f64 = -1.666_666_666_666_663_2e-1;
const S2: f64 = 8.333_333_333_322_49e-3;
const S3: f64 = -1.984_126_982_985_795e-4;
const S4: f64 = 2.755_731_370_707_006_8e-6;
const S5: f64 = -2.505_076_025_340_686_3e-8;
const S6: f64 = 1.589_690_995_211_55e-10;

const C1: f64 = 4.166_666_666_666_66e-2;
const C2: f64 = -1.388_888_888_887_411e-3;
const C3: f64 = 2.480_158_728_947_673e-5;
const C4: f64 = -2.755_731_435_139_066_3e-7;
const C5: f64 = 2.087_572_321_298_175e-9;
const C6: f64 = -1.135_964_755_778_819_5e-11;

/// `(sin x, cos x)`.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= REDUCTION_LIMIT {
        return x.sin_cos();
    }
    let (n, r1) = first_reduction(x);
    let r = (-n).mul_add(PIO2_LO, r1);
    let z = r * r;
    let w = z * z;
    // Estrin's scheme: three independent pairs, joined by z² and z⁴.
    let s = (r * z).mul_add(
        w.mul_add(z.mul_add(S4, S3), z.mul_add(S2, S1)) + (w * w) * z.mul_add(S6, S5),
        r,
    );
    let tail = z.mul_add(
        z.mul_add(z.mul_add(C3, C2), C1),
        (w * w) * z.mul_add(z.mul_add(C6, C5), C4),
    );
    let half = 0.5 * z;
    let one_minus_half = 1.0 - half;
    let c = one_minus_half + z.mul_add(tail, (1.0 - one_minus_half) - half);
    match (n as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `n`, the integer nearest to `x · 2/π`, and `r₁ = x − n·P_hi` (exact).
#[inline(always)]
fn first_reduction(x: f64) -> (f64, f64) {
    let n = x.mul_add(INV_PIO2, SHIFTER) - SHIFTER;
    (n, (-n).mul_add(PIO2_HI, x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// |a − b| in units of the last place of 1 (absolute, as the angle errors that
    /// matter are absolute).
    fn ulps_of_one(a: f64, b: f64) -> f64 {
        (a - b).abs() / f64::EPSILON
    }

    #[test]
    fn agrees_with_the_standard_library_over_the_range() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut worst = 0.0f64;
        for scale in [1.0, 10.0, 1e3, 1e5, 1.6e6] {
            for _ in 0..200_000 {
                let x = rng.random_range(-scale..scale);
                let (s, c) = sin_cos(x);
                let (s_ref, c_ref) = x.sin_cos();
                worst = worst.max(ulps_of_one(s, s_ref)).max(ulps_of_one(c, c_ref));
            }
        }
        // The reduced argument is rounded once (what the two parts of π/2 leave out
        // is below 2⁻⁸⁹); the kernels add about one unit.
        assert!(worst <= 2.0, "worst difference {worst} ulp of 1");
    }

    /// `x` as an integer multiple of 2⁻⁶⁴ (exact for 2⁻¹² ≤ |x| < 2⁶³).
    fn in_units_of_2_pow_minus_64(x: f64) -> i128 {
        let scaled = x * 18_446_744_073_709_551_616.0; // 2⁶⁴: exact scaling
        assert_eq!(scaled.fract(), 0.0, "{x} is no multiple of 2⁻⁶⁴");
        scaled as i128
    }

    #[test]
    fn the_first_reduction_step_is_exact() {
        // r₁ = x − n·P_hi, one fused multiply-add, equals the exact difference,
        // computed here in integers (all three are multiples of 2⁻⁶⁴ for the |x|
        // tested; below 2⁻¹², n = 0 and r₁ = x). Random x over the range and x next
        // to multiples of π/2, where the difference cancels most.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let mut xs: Vec<f64> = (0..200_000)
            .map(|i| {
                let scale = [1.0, 10.0, 1e3, 1e5, REDUCTION_LIMIT][i % 5];
                rng.random_range(-scale..scale)
            })
            .collect();
        for k in 1..2000i64 {
            let near = (k * 523) as f64 * PIO2_HI;
            let mut x = near;
            for _ in 0..4 {
                xs.extend([x, -x]);
                x = x.next_up();
            }
        }
        let mut tested = 0;
        for x in xs.into_iter().filter(|x| x.abs() >= 2f64.powi(-12)) {
            let (n, r1) = first_reduction(x);
            let exact =
                in_units_of_2_pow_minus_64(x) - n as i128 * in_units_of_2_pow_minus_64(PIO2_HI);
            assert_eq!(in_units_of_2_pow_minus_64(r1), exact, "x = {x:e}");
            tested += 1;
        }
        assert!(tested > 200_000);
    }

    #[test]
    fn quadrant_boundaries_and_special_values() {
        for k in -8..=8 {
            let x = k as f64 * std::f64::consts::FRAC_PI_4;
            let (s, c) = sin_cos(x);
            let (s_ref, c_ref) = x.sin_cos();
            assert!(
                ulps_of_one(s, s_ref) <= 1.0 && ulps_of_one(c, c_ref) <= 1.0,
                "x = {x}"
            );
        }
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let (s, c) = sin_cos(5e-324);
        assert_eq!((s, c), (5e-324, 1.0));
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
        // Beyond the reduction limit the standard library answers.
        assert_eq!(sin_cos(1e7), 1e7f64.sin_cos());
    }

    #[test]
    fn pythagoras_holds() {
        for k in 0..10_000 {
            let x = -3e5 + 61.7 * k as f64;
            let (s, c) = sin_cos(x);
            assert!((s * s + c * c - 1.0).abs() <= 4.0 * f64::EPSILON, "x = {x}");
        }
    }
}
