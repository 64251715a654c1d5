//! The Weibull wind field against independent references: the published ChaCha20
//! keystream, golden samples from an independent Python implementation, the
//! Weibull moments and CDF, and its own purity in `(seed, t)`.

// Reference values are quoted with all the digits they were computed to.
#![allow(clippy::excessive_precision)]

use planetary_gear::load::weibull::{gamma, weibull_mean, weibull_variance};
use planetary_gear::load::wind::{self, WindField};
use planetary_gear::model::params::Params;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn default_field(seed: u64) -> WindField {
    let p = Params::default();
    WindField::new(seed, p.weibull_k, p.weibull_c, p.wind_sample_period)
}

fn to_uniform(w: u64) -> f64 {
    (w >> 11) as f64 * 2f64.powi(-53)
}

/// RFC 8439 A.1 test vectors #1 (block 0) and #2 (block 1): the ChaCha20 keystream
/// of the all-zero key with an all-zero nonce.
const RFC8439_A1_KEYSTREAM: [u8; 128] = [
    0x76, 0xb8, 0xe0, 0xad, 0xa0, 0xf1, 0x3d, 0x90, 0x40, 0x5d, 0x6a, 0xe5, 0x53, 0x86, 0xbd, 0x28,
    0xbd, 0xd2, 0x19, 0xb8, 0xa0, 0x8d, 0xed, 0x1a, 0xa8, 0x36, 0xef, 0xcc, 0x8b, 0x77, 0x0d, 0xc7,
    0xda, 0x41, 0x59, 0x7c, 0x51, 0x57, 0x48, 0x8d, 0x77, 0x24, 0xe0, 0x3f, 0xb8, 0xd8, 0x4a, 0x37,
    0x6a, 0x43, 0xb8, 0xf4, 0x15, 0x18, 0xa1, 0x1c, 0xc3, 0x87, 0xb6, 0x69, 0xb2, 0xee, 0x65, 0x86,
    0x9f, 0x07, 0xe7, 0xbe, 0x55, 0x51, 0x38, 0x7a, 0x98, 0xba, 0x97, 0x7c, 0x73, 0x2d, 0x08, 0x0d,
    0xcb, 0x0f, 0x29, 0xa0, 0x48, 0xe3, 0x65, 0x69, 0x12, 0xc6, 0x53, 0x3e, 0x32, 0xee, 0x7a, 0xed,
    0x29, 0xb7, 0x21, 0x76, 0x9c, 0xe6, 0x4e, 0x43, 0xd5, 0x71, 0x33, 0xb0, 0x74, 0xd8, 0x39, 0xd5,
    0x31, 0xed, 0x1f, 0x28, 0x51, 0x0a, 0xfb, 0x45, 0xac, 0xe1, 0x0a, 0x1f, 0x4b, 0x79, 0x4d, 0x6f,
];

#[test]
fn generator_is_chacha20_with_the_documented_layout() {
    // Keystream bytes 8j..8j+8 as a little-endian u64 (word 2j the low half).
    assert_eq!(to_uniform(0x903d_f1a0_ade0_b876), wind::uniform(0, 0));
    for j in 0..16u64 {
        let bytes: [u8; 8] = RFC8439_A1_KEYSTREAM[8 * j as usize..8 * j as usize + 8]
            .try_into()
            .unwrap();
        let w = u64::from_le_bytes(bytes);
        assert_eq!(
            wind::uniform(0, j).to_bits(),
            to_uniform(w).to_bits(),
            "j = {j}"
        );
    }
}

/// Seed 1, k = 4.5065, c = 13.1485: `(U_j, v_j)` for j = 0..8, from
/// `tests/golden/wind_seed1.py` (an independent ChaCha20 written from RFC 8439
/// §2.3, printed with 17 significant digits). Both must agree bit for bit: the
/// wind uses the pure-Rust `libm`, and the reference values are correctly rounded
/// here (Python's `math.log` and `**` from glibc agree with it on these samples).
const GOLDEN_SEED1: [(f64, f64); 8] = [
    (0.57449226860994007, 12.697547984682332),
    (0.52091166313795079, 12.283416693928338),
    (0.33429778455888104, 10.77020340361177),
    (0.7396836610356492, 14.044340155695764),
    (0.59905210924661356, 12.888490963649037),
    (0.91850666658397384, 16.123459535768056),
    (0.8453823901545916, 15.101958884935353),
    (0.75333237762555949, 14.167151780716615),
];

#[test]
fn golden_samples_of_seed_1() {
    let field = default_field(1);
    for (j, &(u, v)) in GOLDEN_SEED1.iter().enumerate() {
        let j = j as u64;
        assert_eq!(wind::uniform(1, j).to_bits(), u.to_bits(), "U_{j}");
        let got = field.sample(j);
        assert_eq!(got.to_bits(), v.to_bits(), "v_{j} = {got:?}, golden {v:?}");
        assert_eq!(field.speed(j as f64).to_bits(), got.to_bits());
    }
}

#[test]
fn same_seed_same_series_other_seed_other_series() {
    let (a, b, other) = (default_field(1), default_field(1), default_field(2));
    let mut differ = 0;
    for j in 0..2000u64 {
        assert_eq!(a.sample(j).to_bits(), b.sample(j).to_bits());
        if a.sample(j) != other.sample(j) {
            differ += 1;
        }
    }
    assert_eq!(differ, 2000, "seeds 1 and 2 share samples");
    let seed_0 = default_field(0);
    assert!((0..100).all(|j| seed_0.sample(j) != a.sample(j)));
}

/// Times that visit every kind of interval change: forward by less than a period,
/// by exactly one, by several, and back.
fn times() -> Vec<f64> {
    (0..3000).map(|i| i as f64 * 0.37).collect()
}

#[test]
fn speed_is_a_pure_function_of_time() {
    let times = times();
    // Reference: a fresh field per evaluation, so no cache is involved.
    let fresh: Vec<u64> = times
        .iter()
        .map(|&t| default_field(1).speed(t).to_bits())
        .collect();

    let field = default_field(1);
    let in_order: Vec<u64> = times.iter().map(|&t| field.speed(t).to_bits()).collect();
    assert_eq!(in_order, fresh);

    let mut order: Vec<usize> = (0..times.len()).collect();
    order.shuffle(&mut ChaCha8Rng::seed_from_u64(7));
    let shuffled = default_field(1);
    for &i in &order {
        assert_eq!(
            shuffled.speed(times[i]).to_bits(),
            fresh[i],
            "t = {}",
            times[i]
        );
    }

    // "Save" mid-way, run the original on, then "restore" the copy and replay.
    let original = default_field(1);
    let half = times.len() / 2;
    for &t in &times[..half] {
        original.speed(t);
    }
    let saved = original.clone();
    for (i, &t) in times.iter().enumerate().skip(half) {
        assert_eq!(original.speed(t).to_bits(), fresh[i]);
    }
    for (i, &t) in times.iter().enumerate().skip(half) {
        assert_eq!(saved.speed(t).to_bits(), fresh[i]);
    }
    // A copy taken after a far jump still starts from the right interval.
    original.speed(1.0e6);
    let restored = original.clone();
    for (i, &t) in times.iter().enumerate().take(100) {
        assert_eq!(restored.speed(t).to_bits(), fresh[i]);
    }
}

#[test]
fn linear_interpolation_between_samples() {
    let field = default_field(1);
    for j in 0..500u64 {
        let (v0, v1) = (field.sample(j), field.sample(j + 1));
        assert_eq!(field.speed(j as f64).to_bits(), v0.to_bits(), "j = {j}");
        let mid = field.speed(j as f64 + 0.5);
        assert!(
            (mid - 0.5 * (v0 + v1)).abs() <= 1e-14 * v1.max(v0),
            "j = {j}"
        );
        for f in [0.125, 0.3, 0.9] {
            let t = j as f64 + f;
            // The fraction actually represented by t (the subtraction is exact).
            let f = t - j as f64;
            let v = field.speed(t);
            assert!((v - ((1.0 - f) * v0 + f * v1)).abs() <= 1e-14 * v1.max(v0));
        }
    }
    // Another (dyadic) period: the sample instants stay exact.
    let p = Params::default();
    let half = WindField::new(1, p.weibull_k, p.weibull_c, 0.5);
    for j in 0..200u64 {
        assert_eq!(
            half.speed(0.5 * j as f64).to_bits(),
            field.sample(j).to_bits()
        );
    }
    // A non-dyadic period: at the sample instants up to the rounding of j·Δ/Δ.
    let tenth = WindField::new(1, p.weibull_k, p.weibull_c, 0.1);
    for j in 0..200u64 {
        let v = field.sample(j);
        assert!((tenth.speed(0.1 * j as f64) - v).abs() <= 1e-13 * v);
    }
}

#[test]
fn before_start_and_degenerate_times() {
    let field = default_field(1);
    let v0 = field.sample(0);
    for t in [-0.0, -1e-300, -0.5, -1.0, -1e9, f64::NEG_INFINITY, f64::NAN] {
        assert_eq!(field.speed(t).to_bits(), v0.to_bits(), "t = {t}");
    }
    // Far times neither panic nor give NaN.
    for t in [1e12, 1e20, f64::MAX, f64::INFINITY] {
        let v = field.speed(t);
        assert!(v.is_finite() && v >= 0.0, "t = {t}: {v}");
    }
}

const N: u64 = 100_000;

fn weibull_raw_moment(n: i32, k: f64, c: f64) -> f64 {
    c.powi(n) * gamma(1.0 + n as f64 / k)
}

#[test]
fn sample_moments_and_distribution() {
    let p = Params::default();
    let (k, c) = (p.weibull_k, p.weibull_c);
    let field = default_field(p.seed as u64);
    let mut v: Vec<f64> = (0..N).map(|j| field.sample(j)).collect();
    let n = N as f64;

    // Mean within 4 standard errors.
    let mu = weibull_mean(k, c);
    let var = weibull_variance(k, c);
    let mean = v.iter().sum::<f64>() / n;
    assert!(
        (mean - mu).abs() < 4.0 * (var / n).sqrt(),
        "mean {mean} vs {mu}"
    );

    // Variance within 4 standard errors; Var(s²) ≈ (μ₄ − σ⁴)/n with the fourth
    // central moment μ₄ from the raw moments E[vⁿ] = cⁿ Γ(1 + n/k).
    let m: Vec<f64> = (1..=4).map(|i| weibull_raw_moment(i, k, c)).collect();
    let mu4 = m[3] - 4.0 * m[2] * m[0] + 6.0 * m[1] * m[0] * m[0] - 3.0 * m[0].powi(4);
    assert!(mu4 > var * var, "μ₄ = {mu4}");
    let s2 = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let se = ((mu4 - var * var) / n).sqrt();
    assert!(
        (s2 - var).abs() < 4.0 * se,
        "variance {s2} vs {var} (SE {se})"
    );

    // Kolmogorov–Smirnov statistic below the 1 % critical value 1.63/√n.
    v.sort_by(f64::total_cmp);
    let cdf = |x: f64| 1.0 - (-(x / c).powf(k)).exp();
    let d = v
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            let f = cdf(x);
            (f - i as f64 / n).max((i + 1) as f64 / n - f)
        })
        .fold(0.0, f64::max);
    assert!(d < 1.63 / n.sqrt(), "KS statistic {d}");
}
