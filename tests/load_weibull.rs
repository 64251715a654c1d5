//! The Weibull helper against known values of Γ, the values of the paper and the
//! specification, and the moment equations it inverts.

// Reference values are quoted with all the digits they were computed to.
#![allow(clippy::excessive_precision)]

use planetary_gear::load::weibull::{
    fit_moments_empirical, fit_moments_exact, gamma, weibull_mean, weibull_variance,
};
use std::f64::consts::PI;

fn assert_rel(got: f64, want: f64, tol: f64, what: &str) {
    let rel = ((got - want) / want).abs();
    assert!(rel <= tol, "{what}: {got:?} vs {want:?} (relative {rel:e})");
}

#[test]
fn gamma_known_values() {
    assert_rel(gamma(0.5), PI.sqrt(), 1e-14, "Γ(1/2)");
    assert_rel(gamma(1.5), 0.5 * PI.sqrt(), 1e-14, "Γ(3/2)");
    assert_rel(gamma(2.5), 0.75 * PI.sqrt(), 1e-14, "Γ(5/2)");
    let mut factorial = 1.0;
    for n in 1..=15 {
        assert_rel(gamma(n as f64), factorial, 1e-14, &format!("Γ({n})"));
        factorial *= n as f64;
    }
    // Reference values to 20 digits (mpmath at 30 digits; Γ(1/3), Γ(1/4) and the
    // minimum are classical constants).
    let table: [(f64, f64); 12] = [
        (1.0 + 1.0 / 4.5, 0.912_573_237_048_013_599_25),
        (1.0 + 2.0 / 4.5, 0.885_730_454_558_632_336_76),
        (1.0 + 3.0 / 4.5, 0.902_745_292_950_933_611_3),
        (1.0 + 4.0 / 4.5, 0.958_007_851_674_218_486_45),
        (1.0 + 1.0 / 4.5065, 0.912_649_710_010_872_859_43),
        (1.0 + 2.0 / 4.5065, 0.885_740_152_223_247_312_46),
        (1.0 + 1.0 / 4.5422, 0.913_067_965_721_519_527_61),
        (1.461_632_144_968_362_3, 0.885_603_194_410_888_700_28),
        (1.0 / 3.0, 2.678_938_534_707_747_633_7),
        (0.25, 3.625_609_908_221_908_311_9),
        (0.1, 9.513_507_698_668_731_836_3),
        (10.3, 716_430.689_062_375_244_55),
    ];
    for (x, want) in table {
        assert_rel(gamma(x), want, 1e-14, &format!("Γ({x})"));
    }
    // Reflection branch.
    assert_rel(gamma(-1.5), 2.363_271_801_207_354_703_1, 1e-14, "Γ(−3/2)");
    assert_rel(gamma(-0.5), -2.0 * PI.sqrt(), 1e-14, "Γ(−1/2)");
    // Poles and NaN.
    for x in [0.0, -1.0, -2.0, f64::NAN] {
        assert!(gamma(x).is_nan(), "Γ({x})");
    }
    // Large arguments: Γ(171) = 170! is finite, Γ(172) overflows.
    assert!(gamma(171.0).is_finite() && gamma(171.0) > 7.25e306);
    assert_eq!(gamma(172.0), f64::INFINITY);
}

#[test]
fn gamma_recurrence_on_the_weibull_range() {
    // Γ(x + 1) = x Γ(x) links [1, 2] to [2, 3] through different Lanczos terms.
    for i in 0..=1000 {
        let x = 1.0 + i as f64 / 1000.0;
        assert_rel(gamma(x + 1.0), x * gamma(x), 1e-14, &format!("x = {x}"));
    }
}

#[test]
fn moments_of_exponential_and_rayleigh() {
    // k = 1 is the exponential distribution: mean c, variance c².
    assert_rel(weibull_mean(1.0, 3.0), 3.0, 1e-14, "exponential mean");
    assert_rel(
        weibull_variance(1.0, 3.0),
        9.0,
        1e-14,
        "exponential variance",
    );
    // k = 2 is the Rayleigh distribution: mean c√π/2, variance c²(1 − π/4).
    assert_rel(
        weibull_mean(2.0, 3.0),
        1.5 * PI.sqrt(),
        1e-14,
        "Rayleigh mean",
    );
    assert_rel(
        weibull_variance(2.0, 3.0),
        9.0 * (1.0 - PI / 4.0),
        1e-13,
        "Rayleigh variance",
    );
}

fn round4(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

#[test]
fn paper_and_specification_values() {
    // E(v) = 12 m/s, D(v) = 9 m²/s².
    let (k, c) = fit_moments_empirical(12.0, 9.0).unwrap();
    assert_eq!(
        (round4(k), round4(c)),
        (4.5065, 13.1485),
        "empirical {k} {c}"
    );
    // mpmath: k = 0.25^−1.086 = 4.50647691398911773, c = 13.1485316187944786.
    assert_rel(k, 4.506_476_913_989_117_7, 1e-13, "empirical k");
    assert_rel(c, 13.148_531_618_794_478_6, 1e-13, "empirical c");

    let (k, c) = fit_moments_exact(12.0, 9.0).unwrap();
    assert_eq!((round4(k), round4(c)), (4.5422, 13.1425), "exact {k} {c}");
    // mpmath findroot: k = 4.54221309213903876, c = 13.1425024661990271.
    assert_rel(k, 4.542_213_092_139_038_8, 1e-12, "exact k");
    assert_rel(c, 13.142_502_466_199_027_1, 1e-12, "exact c");
    assert_rel(weibull_mean(k, c), 12.0, 1e-14, "exact mean");
    assert_rel(weibull_variance(k, c), 9.0, 1e-12, "exact variance");
}

#[test]
fn exact_fit_inverts_the_moments() {
    for k in [0.3, 0.7, 1.0, 1.5, 2.0, 3.0, 4.5, 8.0, 20.0, 100.0] {
        for c in [0.5, 7.0, 13.1485] {
            let (fk, fc) = fit_moments_exact(weibull_mean(k, c), weibull_variance(k, c)).unwrap();
            assert_rel(fk, k, 1e-10, &format!("k of ({k}, {c})"));
            assert_rel(fc, c, 1e-10, &format!("c of ({k}, {c})"));
        }
    }
    // Exponential: σ = μ gives k = 1, c = μ.
    let (k, c) = fit_moments_exact(5.0, 25.0).unwrap();
    assert_rel(k, 1.0, 1e-12, "exponential k");
    assert_rel(c, 5.0, 1e-12, "exponential c");
}

#[test]
fn refuses_bad_moments() {
    for (m, v) in [
        (0.0, 9.0),
        (-12.0, 9.0),
        (12.0, 0.0),
        (12.0, -9.0),
        (f64::NAN, 9.0),
        (12.0, f64::NAN),
        (f64::INFINITY, 9.0),
        (12.0, f64::INFINITY),
    ] {
        for fit in [fit_moments_exact, fit_moments_empirical] {
            let err = fit(m, v).unwrap_err();
            assert!(
                err.contains("must be positive"),
                "({m}, {v}): unclear message {err:?}"
            );
        }
    }
    let err = fit_moments_exact(12.0, 9.0e-12).unwrap_err();
    assert!(err.contains("coefficient of variation"), "{err}");
}
