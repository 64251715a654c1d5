//! Wind model against the Kaimal spectrum, the NTM σ and the Weibull distribution.

use companion_wind::{WindField, WindMode, WindParams};
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;

/// Wilson–Hilferty approximation of the χ²_ν quantile at standard-normal quantile z.
fn chi2_quantile(nu: f64, z: f64) -> f64 {
    let a = 2.0 / (9.0 * nu);
    nu * (1.0 - a + z * a.sqrt()).powi(3)
}

fn fixed_mean(v: f64, seed: u64) -> WindParams {
    WindParams {
        mode: WindMode::FixedMean,
        v_mean: v,
        seed,
        ..WindParams::default()
    }
}

#[test]
fn band_scale_matches_the_integral_of_the_kaimal_spectrum() {
    // ∫ S df from f1 to f2 = σ² [(1 + 6 f1 L/V)^(−2/3) − (1 + 6 f2 L/V)^(−2/3)]: the
    // synthesised band (harmonics 1/T … f_Nyquist, each standing for ±1/(2T)) holds that
    // fraction of σ², and γ is its inverse.
    for v in [6.0, 10.0, 18.0] {
        let p = fixed_mean(v, 1);
        let l = 8.1 * 42.0;
        let t = p.segment_length;
        let f1 = 0.5 / t;
        let f2 = (p.points() / 2) as f64 / t - 0.5 / t;
        let fraction =
            (1.0 + 6.0 * f1 * l / v).powf(-2.0 / 3.0) - (1.0 + 6.0 * f2 * l / v).powf(-2.0 / 3.0);
        let gamma = p.band_scale(v);
        assert!(
            (gamma * fraction - 1.0).abs() < 0.01,
            "V = {v}: γ = {gamma}, band fraction {fraction}"
        );
    }
    // And the spectrum itself integrates to σ² (numerically, substitution x = ln f).
    let p = fixed_mean(10.0, 1);
    let (mut sum, n) = (0.0, 200_000);
    let (a, b) = ((1e-7f64).ln(), (1e4f64).ln());
    for i in 0..n {
        let x = a + (f64::from(i) + 0.5) * (b - a) / f64::from(n);
        sum += p.kaimal(x.exp(), 10.0) * x.exp() * (b - a) / f64::from(n);
    }
    assert!((sum / p.sigma(10.0).powi(2) - 1.0).abs() < 1e-3);
}

#[test]
fn periodogram_matches_the_kaimal_spectrum_within_its_chi_square_band() {
    let v = 10.0;
    let p = fixed_mean(v, 7);
    let n = p.points();
    let t = p.segment_length;
    let gamma = p.band_scale(v);
    let mut field = WindField::new(p.clone()).unwrap();
    let segments = 40;
    let mut periodogram = vec![0.0; n / 2];
    let mut planner = FftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    for j in 0..segments {
        let seg = field.synthesise(j);
        let mut buf: Vec<Complex<f64>> = seg
            .turbulence
            .iter()
            .map(|&x| Complex::new(x, 0.0))
            .collect();
        fft.process(&mut buf);
        // One-sided PSD estimate of the full (periodic) record: 2 |X_k|² Δt / N.
        for k in 1..n / 2 {
            periodogram[k] +=
                2.0 * buf[k].norm_sqr() * p.grid_step / n as f64 / f64::from(segments as u32);
        }
    }
    // Logarithmic bins from 1/T to 4 Hz; per bin Satterthwaite's degrees of freedom of
    // the weighted χ²₂ sum; the two-sided band at 1e-4 per bin.
    let z = 3.89;
    let mut k0 = 1usize;
    let mut bins = 0;
    while (k0 as f64) / t < 4.0 {
        let k1 = ((k0 as f64 * 1.25).ceil() as usize).max(k0 + 1).min(n / 2);
        let expected: Vec<f64> = (k0..k1)
            .map(|k| gamma * p.kaimal(k as f64 / t, v))
            .collect();
        let e_sum: f64 = expected.iter().sum();
        let e_sq: f64 = expected.iter().map(|e| e * e).sum();
        let nu = 2.0 * f64::from(segments as u32) * e_sum * e_sum / e_sq;
        let observed: f64 = (k0..k1).map(|k| periodogram[k]).sum();
        let ratio = observed / e_sum;
        let (lo, hi) = (chi2_quantile(nu, -z) / nu, chi2_quantile(nu, z) / nu);
        assert!(ratio > lo && ratio < hi, "bin {k0}..{k1} (f = {:.4} Hz): ratio {ratio:.4} outside [{lo:.4}, {hi:.4}] (ν = {nu:.0})", k0 as f64 / t);
        bins += 1;
        k0 = k1;
    }
    assert!(bins > 20);
}

#[test]
fn standard_deviation_matches_the_normal_turbulence_model() {
    for (v, i_ref) in [(8.0, 0.16), (15.0, 0.12)] {
        let p = WindParams {
            i_ref,
            ..fixed_mean(v, 3)
        };
        let sigma = i_ref * (0.75 * v + 5.6);
        let n = p.points();
        let gamma = p.band_scale(v);
        let mut field = WindField::new(p.clone()).unwrap();
        let m = 30;
        let mut var = 0.0;
        for j in 0..m {
            let seg = field.synthesise(j);
            let mean = seg.turbulence.iter().sum::<f64>() / n as f64;
            assert!(mean.abs() < 1e-9);
            var +=
                seg.turbulence.iter().map(|x| x * x).sum::<f64>() / n as f64 / f64::from(m as u32);
        }
        // Sampling uncertainty: the variance of a record is Σ_k s_k² E_k, E_k ~ Exp(1).
        let df = 1.0 / p.segment_length;
        let s4: f64 = (1..n / 2)
            .map(|k| (gamma * p.kaimal(k as f64 * df, v) * df).powi(2))
            .sum();
        let sd = (s4 / f64::from(m as u32)).sqrt();
        assert!(
            (var - sigma * sigma).abs() < 4.0 * sd,
            "V = {v}: variance {var} vs σ² = {}, sd {sd}",
            sigma * sigma
        );
    }
}

#[test]
fn segment_means_follow_the_weibull_distribution() {
    let p = WindParams::default();
    let field = WindField::new(p.clone()).unwrap();
    let n = 5000;
    let mut means: Vec<f64> = (0..n).map(|j| field.segment_mean(j)).collect();
    means.sort_by(f64::total_cmp);
    let cdf = |x: f64| 1.0 - (-(x / p.weibull_c).powf(p.weibull_k)).exp();
    let d = means
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            let f = cdf(x);
            (f - i as f64 / n as f64)
                .abs()
                .max((f - (i + 1) as f64 / n as f64).abs())
        })
        .fold(0.0, f64::max);
    // Kolmogorov–Smirnov at the 1 % level.
    assert!(d < 1.63 / (n as f64).sqrt(), "KS statistic {d}");
    // Mean and variance against the distribution's, E = ∫(1 − F), E[V²] = ∫ 2v(1 − F).
    let (mut m1, mut m2) = (0.0, 0.0);
    let h = 1e-3;
    for i in 0..60_000 {
        let x = (f64::from(i) + 0.5) * h;
        m1 += (1.0 - cdf(x)) * h;
        m2 += 2.0 * x * (1.0 - cdf(x)) * h;
    }
    let var = m2 - m1 * m1;
    let sample_mean = means.iter().sum::<f64>() / n as f64;
    let sample_var = means.iter().map(|x| (x - sample_mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    assert!((sample_mean - m1).abs() < 4.0 * (var / n as f64).sqrt());
    assert!((sample_var / var - 1.0).abs() < 4.0 * (2.0 / n as f64).sqrt() * 1.2);
    // The spec's moments: E(v) ≈ 12 m/s, D(v) ≈ 9 m²/s².
    assert!(
        (m1 - 12.0).abs() < 0.05 && (var - 9.0).abs() < 0.3,
        "E = {m1}, D = {var}"
    );
}

#[test]
fn wind_is_a_pure_function_of_seed_and_time() {
    let p = WindParams {
        seed: 42,
        ..WindParams::default()
    };
    // Pattern 1: fine regular steps over two segment boundaries.
    let mut a = WindField::new(p.clone()).unwrap();
    let times: Vec<f64> = (0..13_000).map(|i| f64::from(i) * 0.1).collect();
    let va: Vec<f64> = times.iter().map(|&t| a.speed(t)).collect();
    // Pattern 2: a fresh instance queried backwards, with detours to far segments.
    let mut b = WindField::new(p.clone()).unwrap();
    for (i, &t) in times.iter().enumerate().rev() {
        if i % 997 == 0 {
            b.speed(1e6 + t);
        }
        assert_eq!(b.speed(t).to_bits(), va[i].to_bits(), "t = {t}");
    }
    // Pattern 3: the model stepping with an irregular communication step.
    let mut w = companion_wind::Wind::new(p.clone()).unwrap();
    let mut c = WindField::new(p.clone()).unwrap();
    let mut dt = 0.013;
    while w.time() < 1300.0 {
        w.step(dt);
        let t = w.time();
        assert_eq!(w.outputs().speed.to_bits(), c.speed(t).to_bits());
        dt = if dt > 1.0 { 0.013 } else { dt * 1.7 };
    }
    // Another seed gives another wind.
    let mut d = WindField::new(WindParams { seed: 43, ..p }).unwrap();
    assert!((d.speed(100.0) - va[1000]).abs() > 1e-6);
}

#[test]
fn wind_is_continuous_across_segment_boundaries() {
    let p = WindParams::default();
    let mut f = WindField::new(p.clone()).unwrap();
    for j in 1..20 {
        let t = 600.0 * f64::from(j);
        let before = f.speed(t - 1e-9);
        let after = f.speed(t);
        assert!(
            (before - after).abs() < 1e-6,
            "jump {before} → {after} at t = {t}"
        );
        // After the blend the wind is the new segment's mean plus its turbulence.
        let seg = f.synthesise(i64::from(j));
        let v = f.speed(t + 20.0);
        assert!((v - (seg.mean + seg.turbulence[200]).max(0.0)).abs() < 1e-12);
    }
}

#[test]
fn steady_mode_is_constant() {
    let mut f = WindField::new(WindParams {
        mode: WindMode::Steady,
        v_mean: 9.0,
        ..WindParams::default()
    })
    .unwrap();
    for t in [0.0, 0.5, 599.99, 600.0, 1e5] {
        assert_eq!(f.speed(t), 9.0);
    }
}

#[test]
fn bad_parameters_are_refused() {
    let err = WindField::new(WindParams {
        i_ref: 0.9,
        ..WindParams::default()
    })
    .unwrap_err();
    assert_eq!((err.name, err.value), ("I_ref", 0.9));
    assert!(WindField::new(WindParams {
        grid_step: 0.07,
        ..WindParams::default()
    })
    .is_err());
    assert_eq!(WindMode::from_code(5).unwrap_err().name, "mode");
}

#[test]
fn welch_spectrum_of_the_sampled_wind_matches_kaimal() {
    // A second, independent estimate: v(t) sampled through the public interface (with
    // the interpolation and the segment blends) over 40 segments, Hann-windowed Welch
    // averages of 4096 samples with 50 % overlap, against γ S(f) for 0.01–2 Hz.
    let v = 12.0;
    let p = fixed_mean(v, 11);
    let gamma = p.band_scale(v);
    let dt = p.grid_step;
    let mut field = WindField::new(p.clone()).unwrap();
    let total = 40 * p.points();
    let record: Vec<f64> = (0..total).map(|i| field.speed(i as f64 * dt) - v).collect();
    let m = 4096;
    let window: Vec<f64> = (0..m)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / m as f64).cos())
        .collect();
    let u: f64 = window.iter().map(|w| w * w).sum::<f64>();
    let fft = FftPlanner::<f64>::new().plan_fft_forward(m);
    let mut psd = vec![0.0; m / 2];
    let mut count = 0;
    let mut start = 0;
    while start + m <= total {
        let mut buf: Vec<Complex<f64>> = (0..m)
            .map(|i| Complex::new(record[start + i] * window[i], 0.0))
            .collect();
        fft.process(&mut buf);
        for k in 1..m / 2 {
            psd[k] += 2.0 * buf[k].norm_sqr() * dt / u;
        }
        count += 1;
        start += m / 2;
    }
    let df = 1.0 / (m as f64 * dt);
    // Equivalent degrees of freedom: Hann, 50 % overlap ≈ 1.89 per segment and bin; the
    // bins of a group are counted at half weight (the window correlates neighbours).
    let z = 3.89;
    let mut k0 = (0.01 / df).ceil() as usize;
    while (k0 as f64) * df < 2.0 {
        let k1 = ((k0 as f64 * 1.3).ceil() as usize).max(k0 + 1);
        let observed: f64 = (k0..k1).map(|k| psd[k] / f64::from(count)).sum();
        let expected: f64 = (k0..k1).map(|k| gamma * p.kaimal(k as f64 * df, v)).sum();
        let nu = 1.89 * f64::from(count) * ((k1 - k0) as f64 / 2.0).max(1.0);
        let ratio = observed / expected;
        let (lo, hi) = (chi2_quantile(nu, -z) / nu, chi2_quantile(nu, z) / nu);
        assert!(
            ratio > lo && ratio < hi,
            "f = {:.4} Hz: ratio {ratio:.4} outside [{lo:.4}, {hi:.4}]",
            k0 as f64 * df
        );
        k0 = k1;
    }
}
