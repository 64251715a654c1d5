//! Largest Lyapunov exponent against known references.

use planetary_gear::analysis::lyapunov::{
    largest_lyapunov, largest_lyapunov_map, largest_lyapunov_with, DistanceMetric,
    LyapunovEstimate, LyapunovParams, MapLyapunovParams,
};
use planetary_gear::solver::{Integrator, OdeSystem, Rk4, Vector};

/// The damped oscillator ẍ + 2ζω ẋ + ω² x = 0 as a first-order system.
struct Oscillator {
    zeta: f64,
    omega: f64,
}

impl OdeSystem<2> for Oscillator {
    fn derivatives(&self, _t: f64, y: &Vector<2>) -> Vector<2> {
        let (z, w) = (self.zeta, self.omega);
        Vector::<2>::new(y[1], -2.0 * z * w * y[1] - w * w * y[0])
    }
}

/// Advances `y` from `t0` to `t1` with the crate's RK4 at step `h`.
fn rk4_step<const N: usize>(
    system: &impl OdeSystem<N>,
    y: &mut Vector<N>,
    t0: f64,
    t1: f64,
    h: f64,
) {
    let mut rk4 = Rk4::new(t0, *y, h);
    rk4.advance_to(system, t1).unwrap();
    *y = *rk4.state();
}

struct Lorenz;

impl OdeSystem<3> for Lorenz {
    fn derivatives(&self, _t: f64, y: &Vector<3>) -> Vector<3> {
        let (sigma, rho, beta) = (10.0, 28.0, 8.0 / 3.0);
        Vector::<3>::new(
            sigma * (y[1] - y[0]),
            y[0] * (rho - y[2]) - y[1],
            y[0] * y[1] - beta * y[2],
        )
    }
}

/// Lorenz (σ = 10, ρ = 28, β = 8/3): λ₁ ≈ 0.9056 (Sprott, Chaos and Time-Series Analysis).
#[test]
fn lorenz_largest_exponent() {
    let params = LyapunovParams {
        d0: 1e-8,
        renorm_interval: 0.5,
        transient: 10.0,
        duration: 1000.0,
        metric: DistanceMetric::all(3),
    };
    let y0 = Vector::<3>::new(1.0, 1.0, 20.0);
    let mut fiducial = Rk4::new(0.0, y0, 0.01);
    let mut perturbed = Rk4::new(0.0, y0, 0.01);
    let est = largest_lyapunov(&Lorenz, &mut fiducial, &mut perturbed, &params).unwrap();
    println!("Lorenz: {est:?}");
    // Within three of its own standard errors of the published value, which must be
    // a small fraction of it (a fixed ±0.05 would pass an estimator six errors off).
    assert!(est.std_error < 0.015, "{est:?}");
    assert!(
        (est.exponent - 0.9056).abs() < 3.0 * est.std_error,
        "{est:?}"
    );
    assert_eq!(est.intervals, 2000);
    assert!((fiducial.time() - 1010.0).abs() < 1e-9);
}

/// ẍ + 2ζω ẋ + ω² x = 0, underdamped: both exponents equal −ζω.
#[test]
fn damped_oscillator_exponent() {
    let (zeta, omega) = (0.05, 2.0 * std::f64::consts::PI);
    let f = Oscillator { zeta, omega };
    let params = LyapunovParams {
        d0: 1e-6,
        renorm_interval: 0.25,
        transient: 2.0,
        duration: 60.0,
        metric: DistanceMetric::new(vec![0, 1], vec![1.0, omega]),
    };
    let est = largest_lyapunov_with(
        |y: &mut Vector<2>, t0, t1| {
            rk4_step(&f, y, t0, t1, 1e-3);
            Ok::<(), ()>(())
        },
        0.0,
        Vector::<2>::new(1.0, 0.0),
        &params,
    )
    .unwrap();
    let exact = -zeta * omega;
    println!("oscillator: {est:?}, exact {exact}");
    assert!(
        ((est.exponent - exact) / exact).abs() < 0.02,
        "λ₁ = {}",
        est.exponent
    );
}

/// A metric on a single component still converges for the oscillator (the
/// direction rotates into the measured component).
#[test]
fn damped_oscillator_single_component_metric() {
    let (zeta, omega) = (0.1, 3.0);
    let f = Oscillator { zeta, omega };
    let params = LyapunovParams {
        d0: 1e-7,
        renorm_interval: 2.0 * std::f64::consts::PI / omega,
        transient: 5.0,
        duration: 40.0,
        metric: DistanceMetric::new(vec![0], vec![1.0]),
    };
    let est = largest_lyapunov_with(
        |y: &mut Vector<2>, t0, t1| {
            rk4_step(&f, y, t0, t1, 1e-3);
            Ok::<(), ()>(())
        },
        0.0,
        Vector::<2>::new(0.3, 0.0),
        &params,
    )
    .unwrap();
    let exact = -zeta * omega;
    assert!(
        ((est.exponent - exact) / exact).abs() < 0.03,
        "λ₁ = {}",
        est.exponent
    );
}

/// Logistic map at r = 4: λ = ln 2 per iterate.
#[test]
fn logistic_map_exponent() {
    let params = MapLyapunovParams {
        d0: 1e-9,
        transient: 100,
        iterations: 100_000,
        metric: DistanceMetric::all(1),
    };
    let est = largest_lyapunov_map(
        |y: &Vector<1>| Vector::<1>::new(4.0 * y[0] * (1.0 - y[0])),
        Vector::<1>::new(0.3),
        &params,
    )
    .unwrap();
    println!("logistic: {est:?}");
    assert!(
        (est.exponent - std::f64::consts::LN_2).abs() < 0.02,
        "λ = {}",
        est.exponent
    );
}

/// The standard error by batch means is the spread of the estimate when consecutive
/// intervals are correlated, as a forced oscillator's are. A linear "map" whose
/// log-stretch per iterate is a Gaussian AR(1) process, `a_k = μ + ρ (a_{k−1} − μ) +
/// σ ξ_k` with ρ = 0.8: the exponent is μ exactly, and the mean of n = 2000 values
/// has the standard deviation `σ/(1 − ρ)/√n` (to O(1/n)), three times the spread of
/// single values over √n. Over 40 seeds, `|λ̂ − μ| ≤ 2 SE` for at least 34 (95 %
/// expected), and the SE agrees with the true standard deviation within 30 %
/// (the spread of single intervals would be 3 times too small).
#[test]
fn batch_standard_error_allows_for_correlated_intervals() {
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let (mu, rho, sigma, n) = (0.3, 0.8, 0.5, 2000);
    let params = LyapunovParams {
        d0: 1e-9,
        renorm_interval: 1.0,
        transient: 0.0,
        duration: n as f64,
        metric: DistanceMetric::all(1),
    };
    let exact_sd = sigma / (1.0 - rho) / (n as f64).sqrt();
    let estimates: Vec<LyapunovEstimate> = (0..40u64)
        .map(|seed| {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let mut a = mu
                + sigma / (1.0 - rho * rho).sqrt() * {
                    let x: f64 = StandardNormal.sample(&mut rng);
                    x
                };
            let stretch: Vec<f64> = (0..n + 1)
                .map(|_| {
                    let x: f64 = StandardNormal.sample(&mut rng);
                    a = mu + rho * (a - mu) + sigma * x;
                    a
                })
                .collect();
            largest_lyapunov_with(
                |y: &mut Vector<1>, t_from: f64, _| {
                    y[0] *= stretch[t_from.round() as usize].exp();
                    Ok::<(), std::convert::Infallible>(())
                },
                0.0,
                // The fixed point 0: the perturbed trajectory is the linear part.
                Vector::<1>::new(0.0),
                &params,
            )
            .unwrap()
        })
        .collect();
    let covered = estimates
        .iter()
        .filter(|e| (e.exponent - mu).abs() <= 2.0 * e.std_error)
        .count();
    let mean_se = estimates.iter().map(|e| e.std_error).sum::<f64>() / 40.0;
    println!("covered {covered} of 40, mean SE {mean_se}, exact {exact_sd}");
    assert!(covered >= 34, "covered {covered} of 40");
    assert!(
        (mean_se / exact_sd - 1.0).abs() < 0.3,
        "{mean_se} vs {exact_sd}"
    );
}

/// Hénon map (a = 1.4, b = 0.3): λ₁ ≈ 0.41922 per iterate (Sprott, Chaos and
/// Time-Series Analysis).
#[test]
fn henon_map_exponent() {
    let params = MapLyapunovParams {
        d0: 1e-9,
        transient: 1000,
        iterations: 100_000,
        metric: DistanceMetric::all(2),
    };
    let henon = |y: &Vector<2>| Vector::<2>::new(1.0 - 1.4 * y[0] * y[0] + y[1], 0.3 * y[0]);
    let est = largest_lyapunov_map(henon, Vector::<2>::new(0.1, 0.1), &params).unwrap();
    println!("Hénon: {est:?}");
    assert!(est.std_error < 0.002, "{est:?}");
    assert!(
        (est.exponent - 0.41922).abs() < 3.0 * est.std_error,
        "{est:?}"
    );
}

#[test]
fn invalid_settings_are_rejected() {
    let params = LyapunovParams {
        d0: 0.0,
        renorm_interval: 1.0,
        transient: 0.0,
        duration: 1.0,
        metric: DistanceMetric::all(1),
    };
    let r = largest_lyapunov_with(
        |_y: &mut Vector<1>, _, _| Ok::<(), ()>(()),
        0.0,
        Vector::<1>::new(1.0),
        &params,
    );
    assert!(r.is_err());
    let params = LyapunovParams {
        d0: 1e-8,
        metric: DistanceMetric::new(vec![3], vec![1.0]),
        ..params
    };
    let r = largest_lyapunov_with(
        |_y: &mut Vector<1>, _, _| Ok::<(), ()>(()),
        0.0,
        Vector::<1>::new(1.0),
        &params,
    );
    assert!(r.is_err());
}
