//! Forced quasi-periodic motion: a damped linear oscillator under two-frequency
//! forcing, whose answer is known in closed form.
//!
//! `ẍ + 2ζω ẋ + ω² x = cos t + a cos(r t)`: every solution converges at the rate
//! `ζω` to `x(t) = A₁ cos(t − φ₁) + A₂ cos(r t − φ₂)` with
//! `Aⱼ = Fⱼ/√((ω² − νⱼ²)² + (2ζω νⱼ)²)`, `tan φⱼ = 2ζω νⱼ/(ω² − νⱼ²)`. Sampled at
//! the period `T = 2π` of the first forcing, the points `(x, ẋ)(kT)` lie on the
//! ellipse traced by the second term: a stable torus (`λ = −ζω < 0`), quasi-periodic
//! for irrational `r`, periodic with period `q` for `r = p/q`.

use std::f64::consts::PI;

use planetary_gear::analysis::classify::{classify, ClassifyParams, Forcing, Motion};
use planetary_gear::analysis::lyapunov::{largest_lyapunov_with, DistanceMetric, LyapunovParams};
use planetary_gear::solver::{Integrator, OdeSystem, Rk4, Vector};

const ZETA: f64 = 0.1;
const OMEGA: f64 = 1.7;
const SECOND_AMPLITUDE: f64 = 0.6;

struct TwoFrequency {
    ratio: f64,
}

impl OdeSystem<2> for TwoFrequency {
    fn derivatives(&self, t: f64, y: &Vector<2>) -> Vector<2> {
        let force = t.cos() + SECOND_AMPLITUDE * (self.ratio * t).cos();
        Vector::<2>::new(
            y[1],
            force - 2.0 * ZETA * OMEGA * y[1] - OMEGA * OMEGA * y[0],
        )
    }
}

/// The closed-form steady state `(x, ẋ)` at `t`.
fn steady_state(ratio: f64, t: f64) -> [f64; 2] {
    let term = |nu: f64, f: f64| {
        let (re, im) = (OMEGA * OMEGA - nu * nu, 2.0 * ZETA * OMEGA * nu);
        let amplitude = f / (re * re + im * im).sqrt();
        let phase = im.atan2(re);
        (
            amplitude * (nu * t - phase).cos(),
            -amplitude * nu * (nu * t - phase).sin(),
        )
    };
    let (a, da) = term(1.0, 1.0);
    let (b, db) = term(ratio, SECOND_AMPLITUDE);
    [a + b, da + db]
}

const STEPS_PER_PERIOD: usize = 200;

/// Section points at `t = kT`, `k = transient+1 ..= transient+sampled`, from rest.
fn section(ratio: f64, transient: usize, sampled: usize) -> Vec<[f64; 2]> {
    let system = TwoFrequency { ratio };
    let period = 2.0 * PI;
    let mut rk4 = Rk4::new(0.0, Vector::<2>::zeros(), period / STEPS_PER_PERIOD as f64);
    let mut points = Vec::with_capacity(sampled);
    for k in 1..=transient + sampled {
        rk4.advance_to(&system, k as f64 * period).unwrap();
        if k > transient {
            let y = rk4.state();
            points.push([y[0], y[1]]);
        }
    }
    points
}

/// `λT` of the system by the two-trajectory method on the crate's RK4.
fn exponent_per_period(ratio: f64) -> f64 {
    let system = TwoFrequency { ratio };
    let period = 2.0 * PI;
    let params = LyapunovParams {
        d0: 1e-8,
        renorm_interval: period,
        transient: 5.0 * period,
        duration: 40.0 * period,
        metric: DistanceMetric::all(2),
    };
    let estimate = largest_lyapunov_with(
        |y: &mut Vector<2>, t0, t1| {
            let mut rk4 = Rk4::new(t0, *y, period / STEPS_PER_PERIOD as f64);
            rk4.advance_to(&system, t1)?;
            *y = *rk4.state();
            Ok::<(), planetary_gear::solver::SolverError>(())
        },
        0.0,
        Vector::<2>::zeros(),
        &params,
    )
    .unwrap();
    estimate.exponent * period
}

fn two_frequency(ratio: f64) -> ClassifyParams {
    ClassifyParams {
        forcing: Forcing::TwoFrequency { ratio },
        ..ClassifyParams::default()
    }
}

#[test]
fn section_points_lie_on_the_closed_form_torus() {
    let ratio = 0.0618;
    let points = section(ratio, 60, 100);
    for (j, p) in points.iter().enumerate() {
        let exact = steady_state(ratio, (61 + j) as f64 * 2.0 * PI);
        assert!(
            (p[0] - exact[0]).abs() < 1e-6 && (p[1] - exact[1]).abs() < 1e-6,
            "{p:?} against {exact:?}"
        );
    }
}

#[test]
fn exponent_is_the_decay_rate() {
    let expected = -ZETA * OMEGA * 2.0 * PI;
    let measured = exponent_per_period(0.0618);
    assert!(
        (measured - expected).abs() < 0.01 * expected.abs(),
        "{measured} against {expected}"
    );
}

#[test]
fn stable_torus_is_quasi_periodic() {
    let lambda = exponent_per_period(0.0618);
    // Closed curve: the window covers 12 turns of the slow phase.
    let ring = section(0.0618, 60, 200);
    assert_eq!(
        classify(&ring, Some(lambda), &two_frequency(0.0618)),
        Motion::QuasiPeriodic
    );
    // An arc of it: a slow second frequency (r = 0.0012, as a 1 Hz load beside an
    // 833 Hz mesh frequency) turns a quarter of the curve in the window.
    let arc = section(0.0012, 60, 200);
    assert_eq!(
        classify(&arc, Some(lambda), &two_frequency(0.0012)),
        Motion::QuasiPeriodic
    );
    // Points that do not follow the second phase (here scrambled in time) are not
    // taken for a torus.
    let mut scrambled = ring.clone();
    for k in 0..scrambled.len() {
        scrambled.swap(k, (k * 7919 + 13) % ring.len());
    }
    assert_ne!(
        classify(&scrambled, Some(lambda), &two_frequency(0.0618)),
        Motion::QuasiPeriodic
    );
    // Under the assumption of periodic forcing the same points are forced into a
    // period (the rule that called such a ring "period-16").
    assert!(matches!(
        classify(&ring, Some(lambda), &ClassifyParams::default()),
        Motion::Periodic(_)
    ));
}

#[test]
fn commensurate_second_frequency_is_periodic() {
    // r = 1/2 and 1/3: the combined forcing has period 2T and 3T.
    for (ratio, n) in [(0.5, 2), (1.0 / 3.0, 3)] {
        let lambda = exponent_per_period(ratio);
        let points = section(ratio, 60, 60);
        assert_eq!(
            classify(&points, Some(lambda), &two_frequency(ratio)),
            Motion::Periodic(n),
            "r = {ratio}"
        );
    }
}
