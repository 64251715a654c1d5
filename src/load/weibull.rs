//! Two-parameter Weibull distribution of the wind speed: the gamma function, the
//! moments, and the shape `k` and scale `c` from a given mean and variance.
//!
//! With `v ~ Weibull(k, c)`, CDF `F(v) = 1 − exp(−(v/c)^k)` for `v ≥ 0`, the raw
//! moments are `E[vⁿ] = cⁿ Γ(1 + n/k)`, so
//!
//! ```text
//! mean      μ  = c Γ(1 + 1/k)
//! variance  σ² = c² [Γ(1 + 2/k) − Γ(1 + 1/k)²]
//! ```
//!
//! The scale drops out of the coefficient of variation,
//!
//! ```text
//! (σ/μ)² = Γ(1 + 2/k) / Γ(1 + 1/k)² − 1,
//! ```
//!
//! which decreases strictly with `k`. Two ways to invert it:
//!
//! - exact ([`fit_moments_exact`]): solve that equation for `k` by bisection on
//!   `ln k` over `[0.05, 10⁴]`, which covers coefficients of variation `σ/μ` from
//!   ≈ 1.28·10⁻⁴ to ≈ 3.7·10⁵, then `c = μ / Γ(1 + 1/k)`;
//! - empirical ([`fit_moments_empirical`], the rule of Justus et al., used by the
//!   source paper): `k = (σ/μ)^−1.086`, `c = μ / Γ(1 + 1/k)`.
//!
//! For `μ = 12 m/s`, `σ² = 9 m²/s²` the empirical rule gives `k = 4.5065`,
//! `c = 13.1485` (the defaults, as in the paper) and the exact solution
//! `k = 4.5422`, `c = 13.1425`.
//!
//! `Γ` is the Lanczos approximation with `g = 7` and 9 coefficients
//!
//! ```text
//! Γ(x) = √(2π) t^(x − 1/2) e^(−t) A(x),   t = x + g − 1/2,
//! A(x) = p₀ + Σᵢ₌₁..₈ pᵢ / (x − 1 + i),
//! ```
//!
//! with the reflection `Γ(x) = π / (sin(πx) Γ(1 − x))` for `x < 1/2`. Its relative
//! error is below 3·10⁻¹⁵ on `[1/2, 3]` (checked against 30-digit values; this
//! holds the arguments `1 + 1/k`, `1 + 2/k` of every shape `k ≥ 1`); spot checks at
//! 0.1, 0.25, 10.3 and −1.5 are within 10⁻¹⁴. `Γ` overflows beyond `x ≈ 171.6`.

use std::f64::consts::PI;

/// Lanczos coefficients for `g = 7`, `n = 9`.
const LANCZOS_G: f64 = 7.0;
#[allow(clippy::excessive_precision)]
const LANCZOS_P: [f64; 9] = [
    0.999_999_999_999_809_93,
    676.520_368_121_885_1,
    -1_259.139_216_722_402_8,
    771.323_428_777_653_13,
    -176.615_029_162_140_59,
    12.507_343_278_686_905,
    -0.138_571_095_265_720_12,
    9.984_369_578_019_571_6e-6,
    1.505_632_735_149_311_6e-7,
];

/// Bracket of the exact shape solver.
const K_MIN: f64 = 0.05;
const K_MAX: f64 = 1.0e4;

/// The gamma function `Γ(x)`. NaN at the poles `x = 0, −1, −2, …` and for NaN;
/// `+∞` beyond `x ≈ 171.6`.
pub fn gamma(x: f64) -> f64 {
    if x.is_nan() || (x <= 0.0 && x == x.floor()) {
        return f64::NAN;
    }
    if x < 0.5 {
        return PI / ((PI * x).sin() * gamma(1.0 - x));
    }
    let z = x - 1.0;
    let mut a = LANCZOS_P[0];
    for (i, p) in LANCZOS_P.iter().enumerate().skip(1) {
        a += p / (z + i as f64);
    }
    let t = z + LANCZOS_G + 0.5;
    // t^(z + 1/2) as two half powers so that it does not overflow before Γ does.
    let half = t.powf(0.5 * (z + 0.5));
    (2.0 * PI).sqrt() * half * (-t).exp() * half * a
}

/// Mean `c Γ(1 + 1/k)` of the Weibull distribution with shape `k` and scale `c`.
pub fn weibull_mean(k: f64, c: f64) -> f64 {
    c * gamma(1.0 + 1.0 / k)
}

/// Variance `c² [Γ(1 + 2/k) − Γ(1 + 1/k)²]` of the Weibull distribution with shape
/// `k` and scale `c`.
pub fn weibull_variance(k: f64, c: f64) -> f64 {
    let g1 = gamma(1.0 + 1.0 / k);
    c * c * (gamma(1.0 + 2.0 / k) - g1 * g1)
}

/// Squared coefficient of variation `Γ(1 + 2/k)/Γ(1 + 1/k)² − 1` of shape `k`.
fn cv_squared(k: f64) -> f64 {
    let g1 = gamma(1.0 + 1.0 / k);
    gamma(1.0 + 2.0 / k) / (g1 * g1) - 1.0
}

/// Refuses a mean or variance that is not a positive finite number.
fn check_moments(mean: f64, variance: f64) -> Result<(), String> {
    if !(mean.is_finite() && mean > 0.0) {
        return Err(format!(
            "Weibull fit: the mean wind speed must be positive and finite, got {mean}"
        ));
    }
    if !(variance.is_finite() && variance > 0.0) {
        return Err(format!(
            "Weibull fit: the wind speed variance must be positive and finite, got {variance}"
        ));
    }
    Ok(())
}

/// Shape `k` and scale `c` whose Weibull distribution has exactly the given `mean`
/// \[m/s\] and `variance` [m²/s²]: the root of the coefficient-of-variation equation
/// by bisection on `ln k` in `[0.05, 10⁴]`, then `c = mean / Γ(1 + 1/k)`.
///
/// Refuses a non-positive or non-finite mean or variance, and a coefficient of
/// variation outside what shapes in the bracket can produce.
pub fn fit_moments_exact(mean: f64, variance: f64) -> Result<(f64, f64), String> {
    check_moments(mean, variance)?;
    let target = variance / (mean * mean);
    // cv_squared decreases with k: f(lo) > 0 > f(hi).
    let f = |k: f64| cv_squared(k) - target;
    let (mut lo, mut hi) = (K_MIN, K_MAX);
    if f(lo) < 0.0 || f(hi) > 0.0 {
        return Err(format!(
            "Weibull fit: coefficient of variation {} outside [{:.3e}, {:.3e}] \
             (shape k outside [{K_MIN}, {K_MAX}])",
            target.sqrt(),
            cv_squared(K_MAX).sqrt(),
            cv_squared(K_MIN).sqrt()
        ));
    }
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if mid <= lo || mid >= hi {
            break;
        }
        let fm = f(mid);
        if fm == 0.0 {
            lo = mid;
            hi = mid;
            break;
        }
        if fm > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let k = 0.5 * (lo + hi);
    Ok((k, mean / gamma(1.0 + 1.0 / k)))
}

/// Shape `k = (σ/μ)^−1.086` and scale `c = μ / Γ(1 + 1/k)` by the empirical rule
/// (Justus et al.), for a `mean` μ \[m/s\] and `variance` σ² [m²/s²].
///
/// Refuses a non-positive or non-finite mean or variance.
pub fn fit_moments_empirical(mean: f64, variance: f64) -> Result<(f64, f64), String> {
    check_moments(mean, variance)?;
    let k = (variance.sqrt() / mean).powf(-1.086);
    Ok((k, mean / gamma(1.0 + 1.0 / k)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_of_integers_is_factorial() {
        let mut factorial = 1.0;
        for n in 1..=20 {
            let g = gamma(n as f64);
            assert!((g / factorial - 1.0).abs() < 1e-14, "Γ({n}) = {g}");
            factorial *= n as f64;
        }
    }

    #[test]
    fn fits_reproduce_their_moments() {
        for &(m, v) in &[(12.0, 9.0), (8.0, 16.0), (5.0, 0.25)] {
            for (k, c) in [
                fit_moments_exact(m, v).unwrap(),
                fit_moments_empirical(m, v).unwrap(),
            ] {
                assert!((weibull_mean(k, c) / m - 1.0).abs() < 1e-14);
                assert!(k > 0.0 && c > 0.0);
            }
            let (k, c) = fit_moments_exact(m, v).unwrap();
            assert!((weibull_variance(k, c) / v - 1.0).abs() < 1e-12);
        }
    }
}
