//! Period detection and motion classification on synthetic Poincaré sequences.

use planetary_gear::analysis::classify::Forcing;
use planetary_gear::analysis::lyapunov::{largest_lyapunov_map, DistanceMetric, MapLyapunovParams};
use planetary_gear::analysis::poincare::{
    as_points, delay_embed, detect_period, neighbour_stretching, period_residual,
};
use planetary_gear::analysis::{classify, classify_scalar, ClassifyParams, Motion};
use planetary_gear::solver::Vector;

/// Deterministic uniform noise in [-1, 1] (64-bit LCG).
struct Noise(u64);

impl Noise {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

fn cycle(values: &[f64], len: usize, noise: f64, seed: u64) -> Vec<f64> {
    let mut rng = Noise(seed);
    (0..len)
        .map(|k| values[k % values.len()] + noise * rng.next())
        .collect()
}

fn logistic(len: usize) -> Vec<f64> {
    let mut x = 0.3_f64;
    for _ in 0..100 {
        x = 4.0 * x * (1.0 - x);
    }
    (0..len)
        .map(|_| {
            x = 4.0 * x * (1.0 - x);
            x
        })
        .collect()
}

fn golden_rotation(len: usize) -> Vec<f64> {
    let alpha = (5.0_f64.sqrt() - 1.0) / 2.0;
    (0..len)
        .map(|n| (2.0 * std::f64::consts::PI * n as f64 * alpha).cos())
        .collect()
}

#[test]
fn detects_periods_with_small_noise() {
    // Reference size: the extent of the (notional) whole trajectory.
    let p = ClassifyParams {
        reference_size: 2.0,
        ..ClassifyParams::default()
    };
    let cases: [(&[f64], usize); 4] = [
        (&[0.37], 1),
        (&[0.2, -0.9], 2),
        (&[0.1, 0.7, -0.4], 3),
        (&[0.0, 1.0, 0.3, -0.6, 0.8], 5),
    ];
    for (values, n) in cases {
        let s = cycle(values, 200, 1e-5, n as u64);
        assert_eq!(
            detect_period(&as_points(&s), 16, 1e-3, 2.0),
            Some(n),
            "period-{n}"
        );
        if n > 1 {
            // The Poincaré set's own extent suffices when it has several points.
            assert_eq!(
                detect_period(&as_points(&s), 16, 1e-3, 0.0),
                Some(n),
                "period-{n}"
            );
        }
        // Whatever the exponent says, a repeating set is periodic.
        assert_eq!(classify_scalar(&s, Some(0.5), &p), Motion::Periodic(n));
        assert_eq!(classify_scalar(&s, None, &p), Motion::Periodic(n));
    }
}

#[test]
fn period_one_needs_a_reference_unless_spread_is_tiny() {
    // Spread 1e-5 on a single point: relative to the point's own extent it is all
    // spread; against the trajectory size it is a fixed point.
    let s = cycle(&[0.37], 200, 1e-5, 3);
    assert_eq!(detect_period(&as_points(&s), 16, 1e-3, 0.0), None);
    assert_eq!(detect_period(&as_points(&s), 16, 1e-3, 1.0), Some(1));
    // Spread at integration-error level (1e-9) is a fixed point even without one.
    let s = cycle(&[0.37], 200, 1e-9, 3);
    assert_eq!(detect_period(&as_points(&s), 16, 1e-3, 0.0), Some(1));
}

#[test]
fn smallest_true_period_is_reported() {
    // a, b, a, c: period 4, not 2 (x_{k+2} ≠ x_k at odd k).
    let s = cycle(&[0.0, 1.0, 0.0, 0.5], 100, 0.0, 0);
    assert_eq!(detect_period(&as_points(&s), 16, 1e-3, 0.0), Some(4));
    // A period-6 sequence also repeats at 12, the answer is 6.
    let s = cycle(&[1.0, 2.0, 3.0, 1.0, 2.0, 4.0], 100, 0.0, 0);
    assert_eq!(detect_period(&as_points(&s), 16, 1e-3, 0.0), Some(6));
    // Period above n_max is not detected.
    assert_eq!(detect_period(&as_points(&s), 5, 1e-3, 0.0), None);
}

#[test]
fn noise_above_tolerance_is_not_periodic() {
    let s = cycle(&[0.2, -0.9], 200, 0.05, 9);
    assert_eq!(detect_period(&as_points(&s), 16, 1e-3, 0.0), None);
    let r = period_residual(&as_points(&s), 2, 0.0).unwrap();
    assert!(r > 0.01 && r < 0.2, "residual {r}");
}

#[test]
fn too_few_samples_for_a_period() {
    // Three samples cannot establish period 2 (two full cycles needed).
    let s = [0.1, 0.5, 0.1];
    assert_eq!(period_residual(&as_points(&s), 2, 0.0), None);
    assert_eq!(detect_period(&as_points(&s), 16, 1e-3, 0.0), None);
}

#[test]
fn fixed_point_is_period_one() {
    let s = vec![[2.5, -1.0]; 50];
    assert_eq!(
        classify(&s, Some(-0.3), &ClassifyParams::default()),
        Motion::Periodic(1)
    );
}

#[test]
fn two_dimensional_period_two() {
    // Same X on both points, different velocity: only the 2-D point shows period 2.
    let pts: Vec<[f64; 2]> = (0..100)
        .map(|k| if k % 2 == 0 { [0.5, 1.0] } else { [0.5, -1.0] })
        .collect();
    assert_eq!(
        classify(&pts, Some(-0.1), &ClassifyParams::default()),
        Motion::Periodic(2)
    );
}

#[test]
fn golden_mean_rotation_is_quasi_periodic() {
    let s = golden_rotation(1500);
    let p = ClassifyParams::default();
    assert_eq!(
        detect_period(&as_points(&s), p.n_max, p.period_tol, 0.0),
        None
    );
    let sigma = neighbour_stretching(&delay_embed(&s), 2000).unwrap();
    println!("rotation stretching {sigma}");
    assert!(sigma.abs() < 0.05, "σ = {sigma}");
    assert_eq!(classify_scalar(&s, Some(0.0), &p), Motion::QuasiPeriodic);
    assert_eq!(classify_scalar(&s, Some(0.004), &p), Motion::QuasiPeriodic);
    assert_eq!(classify_scalar(&s, None, &p), Motion::QuasiPeriodic);
    // The same orbit as 2-D points on a closed curve.
    let alpha = (5.0_f64.sqrt() - 1.0) / 2.0;
    let pts: Vec<[f64; 2]> = (0..1500)
        .map(|n| {
            let th = 2.0 * std::f64::consts::PI * n as f64 * alpha;
            [th.cos() + 0.3 * (2.0 * th).cos(), 2.0 * th.sin()]
        })
        .collect();
    assert_eq!(classify(&pts, Some(0.0), &p), Motion::QuasiPeriodic);
}

#[test]
fn logistic_map_is_chaotic() {
    let s = logistic(1500);
    let p = ClassifyParams::default();
    let lambda = largest_lyapunov_map(
        |y: &Vector<1>| Vector::<1>::new(4.0 * y[0] * (1.0 - y[0])),
        Vector::<1>::new(0.3),
        &MapLyapunovParams {
            d0: 1e-9,
            transient: 100,
            iterations: 20_000,
            metric: DistanceMetric::all(1),
        },
    )
    .unwrap()
    .exponent;
    assert_eq!(
        detect_period(&as_points(&s), p.n_max, p.period_tol, 0.0),
        None
    );
    assert_eq!(classify_scalar(&s, Some(lambda), &p), Motion::Chaotic);
    // The point set alone also says chaos, even against a (wrong) zero exponent.
    let sigma = neighbour_stretching(&delay_embed(&s), 2000).unwrap();
    println!("logistic stretching {sigma}, λ {lambda}");
    assert!(sigma > 0.3, "σ = {sigma}");
    assert_eq!(classify_scalar(&s, None, &p), Motion::Chaotic);
    assert_eq!(classify_scalar(&s, Some(0.0), &p), Motion::Chaotic);
}

#[test]
fn under_random_forcing_a_near_zero_exponent_is_random_neutral_whatever_the_point_set() {
    // The logistic map's points stretch (σ > 0.3) and the rotation's do not: under
    // random forcing neither says anything (neighbouring points see different
    // forcing), so a zero exponent within the tolerance gives RandomNeutral, a
    // negative one RandomStable, a positive one Chaotic, for both sets.
    let random = ClassifyParams {
        forcing: Forcing::Random,
        ..ClassifyParams::default()
    };
    for s in [logistic(1500), golden_rotation(1500)] {
        for l in [0.0, 0.009, -0.009] {
            assert_eq!(
                classify_scalar(&s, Some(l), &random),
                Motion::RandomNeutral,
                "Λ = {l}"
            );
        }
        assert_eq!(
            classify_scalar(&s, Some(-0.02), &random),
            Motion::RandomStable
        );
        assert_eq!(classify_scalar(&s, Some(0.02), &random), Motion::Chaotic);
    }
    // Repeating points are periodic under any forcing.
    let periodic = cycle(&[0.1, 0.7], 400, 0.0, 3);
    assert_eq!(
        classify_scalar(&periodic, Some(0.0), &random),
        Motion::Periodic(2)
    );
}

#[test]
fn negative_exponent_without_repetition_is_best_period() {
    // A period-3 orbit still settling (decaying deviation): not periodic to 1e-3 over
    // the window, but λ < 0 says a stable periodic orbit.
    let s: Vec<f64> = (0..120)
        .map(|k| {
            [0.1, 0.7, -0.4][k % 3] + 0.05 * (-0.02 * k as f64).exp() * [1.0, -1.0, 0.5][k % 3]
        })
        .collect();
    let p = ClassifyParams::default();
    assert_eq!(
        detect_period(&as_points(&s), p.n_max, p.period_tol, 0.0),
        None
    );
    assert_eq!(classify_scalar(&s, Some(-0.2), &p), Motion::Periodic(3));
}

#[test]
fn labels_are_stable() {
    assert_eq!(Motion::Periodic(1).label(), "period-1");
    assert_eq!(Motion::Periodic(3).label(), "period-3");
    assert_eq!(Motion::QuasiPeriodic.label(), "quasi-periodic");
    assert_eq!(Motion::Chaotic.label(), "chaotic");
    assert_eq!(Motion::RandomNeutral.label(), "random-neutral");
    for m in [
        Motion::Periodic(1),
        Motion::Periodic(12),
        Motion::QuasiPeriodic,
        Motion::Chaotic,
        Motion::RandomStable,
        Motion::RandomNeutral,
    ] {
        assert_eq!(Motion::from_label(&m.to_string()), Some(m));
    }
    assert_eq!(Motion::from_label("period-0"), None);
    assert_eq!(Motion::from_label("periodic"), None);
}
