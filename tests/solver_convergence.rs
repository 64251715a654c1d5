//! Observed orders of convergence against problems with exact solutions.
//!
//! The order is the least-squares slope of `log(error)` against `log(h)` over a
//! sequence of halved steps.

use planetary_gear::solver::{DormandPrince, Integrator, OdeSystem, Rk4, Tolerances, Vector};

/// A test problem with its exact solution.
trait Exact<const N: usize>: OdeSystem<N> {
    fn exact(&self, t: f64) -> Vector<N>;
}

/// `y' = −2 t y²`, `y(0) = 1`: `y = 1/(1 + t²)` (non-autonomous, nonlinear).
struct Rational;

impl OdeSystem<1> for Rational {
    fn derivatives(&self, t: f64, y: &Vector<1>) -> Vector<1> {
        Vector::<1>::new(-2.0 * t * y[0] * y[0])
    }
}

impl Exact<1> for Rational {
    fn exact(&self, t: f64) -> Vector<1> {
        Vector::<1>::new(1.0 / (1.0 + t * t))
    }
}

/// `x'' = −ω² x`, `x(0) = 1`, `x'(0) = 0`: `x = cos ωt`.
struct Oscillator {
    omega: f64,
}

impl OdeSystem<2> for Oscillator {
    fn derivatives(&self, _t: f64, y: &Vector<2>) -> Vector<2> {
        Vector::<2>::new(y[1], -self.omega * self.omega * y[0])
    }
}

impl Exact<2> for Oscillator {
    fn exact(&self, t: f64) -> Vector<2> {
        let w = self.omega;
        Vector::<2>::new((w * t).cos(), -w * (w * t).sin())
    }
}

/// The Hopf normal form `y' = (1 − r²) y + J y` (rotation `J`), from radius `r0` on
/// the x axis: `r = (1 + (1/r0² − 1) e^(−2t))^(−1/2)`, angle `t`.
struct LimitCycle {
    r0: f64,
}

impl OdeSystem<2> for LimitCycle {
    fn derivatives(&self, _t: f64, y: &Vector<2>) -> Vector<2> {
        let g = 1.0 - y.norm_squared();
        Vector::<2>::new(g * y[0] - y[1], g * y[1] + y[0])
    }
}

impl Exact<2> for LimitCycle {
    fn exact(&self, t: f64) -> Vector<2> {
        let r = (1.0 + (1.0 / (self.r0 * self.r0) - 1.0) * (-2.0 * t).exp()).powf(-0.5);
        Vector::<2>::new(r * t.cos(), r * t.sin())
    }
}

/// `x'' = −sin x + g(t)`, with `g = sin(sin t) − sin t` manufactured so that
/// `x = sin t` (a forced pendulum; nonlinear, non-autonomous).
struct Pendulum;

impl OdeSystem<2> for Pendulum {
    fn derivatives(&self, t: f64, y: &Vector<2>) -> Vector<2> {
        Vector::<2>::new(y[1], -y[0].sin() + t.sin().sin() - t.sin())
    }
}

impl Exact<2> for Pendulum {
    fn exact(&self, t: f64) -> Vector<2> {
        Vector::<2>::new(t.sin(), t.cos())
    }
}

/// Least-squares slope of `log e` against `log h` (of any quantity against another).
fn slope(h: &[f64], e: &[f64]) -> f64 {
    let x: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = e.iter().map(|v| v.ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

fn sci(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:.2e}")).collect();
    items.join(" ")
}

fn max_error<const N: usize>(a: &Vector<N>, b: &Vector<N>) -> f64 {
    (a - b).amax()
}

/// RK4 with `n` steps over `[0, t_end]`: the error at `t_end`.
fn rk4_error<const N: usize, P: Exact<N>>(p: &P, t_end: f64, n: usize) -> f64 {
    let h = t_end / n as f64;
    let mut rk = Rk4::new(0.0, p.exact(0.0), h);
    rk.advance_to(p, t_end).unwrap();
    assert_eq!(rk.stats().steps, n as u64);
    max_error(rk.state(), &p.exact(t_end))
}

/// DOPRI5 forced onto fixed steps `h`: error control disabled by a huge `atol`,
/// first step `h`, and `h_max = h`.
fn fixed_dopri5<const N: usize>(y0: Vector<N>, h: f64) -> DormandPrince<N> {
    let tol = Tolerances {
        rtol: 0.0,
        atol: [1e10; N],
    };
    DormandPrince::new(0.0, y0, tol, h).with_initial_step(h)
}

fn dopri5_fixed_error<const N: usize, P: Exact<N>>(p: &P, t_end: f64, n: usize) -> f64 {
    let h = t_end / n as f64;
    let mut dp = fixed_dopri5(p.exact(0.0), h);
    dp.advance_to(p, t_end).unwrap();
    assert_eq!(dp.stats().steps, n as u64);
    assert_eq!(dp.stats().rejected, 0);
    max_error(dp.state(), &p.exact(t_end))
}

/// The observed order of `error(p, t_end, n)` over `n` steps of `t_end / n`.
fn observed_order<const N: usize, P: Exact<N>>(
    p: &P,
    name: &str,
    t_end: f64,
    steps: &[usize],
    error: fn(&P, f64, usize) -> f64,
) -> f64 {
    let h: Vec<f64> = steps.iter().map(|n| t_end / *n as f64).collect();
    let e: Vec<f64> = steps.iter().map(|n| error(p, t_end, *n)).collect();
    let order = slope(&h, &e);
    println!("{name}: errors {} → order {order:.3}", sci(&e));
    order
}

#[test]
fn rk4_converges_with_order_4() {
    let steps = [20, 40, 80, 160, 320];
    let orders = [
        observed_order(&Rational, "RK4 rational", 2.0, &steps, rk4_error),
        observed_order(
            &Oscillator { omega: 2.0 },
            "RK4 oscillator",
            2.0,
            &steps,
            rk4_error,
        ),
        observed_order(
            &LimitCycle { r0: 0.5 },
            "RK4 limit cycle",
            2.0,
            &steps,
            rk4_error,
        ),
        observed_order(&Pendulum, "RK4 pendulum", 2.0, &steps, rk4_error),
    ];
    for order in orders {
        assert!((order - 4.0).abs() < 0.3, "RK4 order {order}");
    }
}

#[test]
fn dopri5_on_fixed_steps_converges_with_order_5() {
    // Errors from 1e-5 down to 1e-13, above round-off. (On the limit cycle the
    // error is still pre-asymptotic, slope ≈ 6, down to round-off: not used here.)
    let steps = [10, 20, 40, 80];
    let orders = [
        observed_order(
            &Rational,
            "DOPRI5 rational",
            1.0,
            &steps,
            dopri5_fixed_error,
        ),
        observed_order(
            &Oscillator { omega: 2.0 },
            "DOPRI5 oscillator",
            1.0,
            &steps,
            dopri5_fixed_error,
        ),
        observed_order(
            &Pendulum,
            "DOPRI5 pendulum",
            1.0,
            &steps,
            dopri5_fixed_error,
        ),
    ];
    for order in orders {
        assert!((order - 5.0).abs() < 0.3, "DOPRI5 order {order}");
    }
}

/// Adaptive DOPRI5 with `rtol = atol = tol` over `[0, 2]`: the error at the end and
/// the number of steps.
fn adaptive<const N: usize, P: Exact<N>>(p: &P, tol: f64) -> (f64, u64) {
    adaptive_to(p, tol, 2.0)
}

/// [`adaptive`] over `[0, t_end]`.
fn adaptive_to<const N: usize, P: Exact<N>>(p: &P, tol: f64, t_end: f64) -> (f64, u64) {
    let tolerances = Tolerances {
        rtol: tol,
        atol: [tol; N],
    };
    let mut dp = DormandPrince::new(0.0, p.exact(0.0), tolerances, 1.0);
    dp.advance_to(p, t_end).unwrap();
    (max_error(dp.state(), &p.exact(t_end)), dp.stats().steps)
}

fn assert_tolerance_proportional<const N: usize, P: Exact<N>>(p: &P, name: &str) {
    let tols = [1e-3, 1e-5, 1e-7, 1e-9, 1e-11];
    let runs: Vec<(f64, u64)> = tols.iter().map(|tol| adaptive(p, *tol)).collect();
    let errors: Vec<f64> = runs.iter().map(|r| r.0).collect();
    let steps: Vec<u64> = runs.iter().map(|r| r.1).collect();
    println!("adaptive {name}: errors {}, steps {steps:?}", sci(&errors));
    for (tol, err) in tols.iter().zip(&errors) {
        assert!(*err < 10.0 * tol, "{name}: error {err:e} at tol {tol:e}");
    }
    for i in 1..tols.len() {
        let (e0, e1) = (errors[i - 1], errors[i]);
        assert!(
            e1 < e0 / 10.0,
            "{name}: error {e0:e} → {e1:e} for a 100× tighter tol"
        );
        assert!(
            steps[i] > steps[i - 1],
            "{name}: no more steps for a tighter tol"
        );
    }
    // Beyond the loosest tolerance (where a few steps are too few for asymptotics):
    // the global error of a method of order 5 whose local error per step the
    // controller holds at the tolerance grows like the tolerance itself, and the
    // step count like tol^(−1/5) (Hairer, Nørsett & Wanner, §II.4). Measured slopes
    // 0.96–1.08 and 0.16–0.19 on the four problems; an error falling only like
    // tol^0.5 (which the pairwise check above lets pass) fails here.
    let error_slope = slope(&tols[1..], &errors[1..]);
    let counts: Vec<f64> = steps[1..].iter().map(|&n| n as f64).collect();
    let step_slope = -slope(&tols[1..], &counts);
    println!("adaptive {name}: error ∝ tol^{error_slope:.3}, steps ∝ tol^(−{step_slope:.3})");
    assert!(
        (0.85..=1.2).contains(&error_slope),
        "{name}: error ∝ tol^{error_slope}"
    );
    assert!(
        (0.13..=0.25).contains(&step_slope),
        "{name}: steps ∝ tol^(−{step_slope})"
    );
}

#[test]
fn adaptive_dopri5_error_falls_with_tolerance() {
    assert_tolerance_proportional(&Rational, "rational");
    assert_tolerance_proportional(&Oscillator { omega: 2.0 }, "oscillator");
    assert_tolerance_proportional(&LimitCycle { r0: 0.5 }, "limit cycle");
    assert_tolerance_proportional(&Pendulum, "pendulum");
}

/// Largest error of the dense output at the step midpoints over `[0, t_end]`, with
/// `n` fixed steps taken one per call. With `local`, each step restarts from the
/// exact solution, so the error is the interpolant's own local error.
fn dense_midpoint_error<const N: usize, P: Exact<N>>(
    p: &P,
    t_end: f64,
    n: usize,
    local: bool,
) -> f64 {
    let h = t_end / n as f64;
    let mut dp = fixed_dopri5(p.exact(0.0), h);
    let mut worst: f64 = 0.0;
    for i in 0..n {
        let t0 = i as f64 * h;
        if local {
            dp.reset(t0, p.exact(t0));
        }
        dp.advance_to(p, (i + 1) as f64 * h).unwrap();
        let mid = t0 + 0.5 * h;
        worst = worst.max(max_error(&dp.dense(mid).unwrap(), &p.exact(mid)));
    }
    worst
}

fn dense_local<const N: usize, P: Exact<N>>(p: &P, t_end: f64, n: usize) -> f64 {
    dense_midpoint_error(p, t_end, n, true)
}

fn dense_global<const N: usize, P: Exact<N>>(p: &P, t_end: f64, n: usize) -> f64 {
    dense_midpoint_error(p, t_end, n, false)
}

#[test]
fn dense_output_at_midpoints_converges_with_local_order_4() {
    let steps = [10, 20, 40, 80];
    // Local error of an order-4 continuous extension: O(h⁵).
    let local = [
        observed_order(&Rational, "dense local rational", 2.0, &steps, dense_local),
        observed_order(
            &Oscillator { omega: 2.0 },
            "dense local oscillator",
            2.0,
            &steps,
            dense_local,
        ),
        observed_order(&Pendulum, "dense local pendulum", 2.0, &steps, dense_local),
    ];
    for order in local {
        assert!(
            (order - 5.0).abs() < 0.3,
            "local dense error ∝ h^{order}, h⁵ expected"
        );
    }
    // Along a run: global error O(h⁵) plus the local interpolation error O(h⁵).
    for order in [
        observed_order(
            &LimitCycle { r0: 0.5 },
            "dense limit cycle",
            2.0,
            &steps,
            dense_global,
        ),
        observed_order(&Pendulum, "dense pendulum", 2.0, &steps, dense_global),
    ] {
        assert!(
            order > 4.0 - 0.3,
            "dense output error along a run ∝ h^{order}"
        );
    }
}

/// `inner` with the tolerance scale `scale` where `tight(y)` holds.
struct Scaled<P, F> {
    inner: P,
    scale: f64,
    tight: F,
}

impl<const N: usize, P: OdeSystem<N>, F: Fn(&Vector<N>) -> bool> OdeSystem<N> for Scaled<P, F> {
    fn derivatives(&self, t: f64, y: &Vector<N>) -> Vector<N> {
        self.inner.derivatives(t, y)
    }

    fn tolerance_scale(&self, y: &Vector<N>) -> f64 {
        if (self.tight)(y) {
            self.scale
        } else {
            1.0
        }
    }
}

impl<const N: usize, P: Exact<N>, F: Fn(&Vector<N>) -> bool> Exact<N> for Scaled<P, F> {
    fn exact(&self, t: f64) -> Vector<N> {
        self.inner.exact(t)
    }
}

#[test]
fn a_tolerance_scale_tightens_the_tolerances_where_the_system_asks() {
    let oscillator = || Oscillator { omega: 2.0 };
    let (tol, scale, t_end) = (1e-5, 1e-2, 20.0);
    // Everywhere: the steps and the error of tolerances a hundred times tighter
    // (not bit for bit: the error is divided by the scale instead of the tolerances
    // multiplied by it).
    let everywhere = Scaled {
        inner: oscillator(),
        scale,
        tight: |_: &Vector<2>| true,
    };
    let (error, steps) = adaptive_to(&everywhere, tol, t_end);
    let (tight_error, tight_steps) = adaptive_to(&oscillator(), tol * scale, t_end);
    println!(
        "scaled everywhere: {error:e} in {steps} steps; tolerance {:e}: {tight_error:e} in \
         {tight_steps} steps",
        tol * scale
    );
    assert!(
        steps.abs_diff(tight_steps) <= 1 + tight_steps / 50,
        "{steps} vs {tight_steps} steps"
    );
    assert!(
        (error / tight_error - 1.0).abs() < 0.2,
        "error {error:e} vs {tight_error:e}"
    );
    // Where x > 0 only, half of the time: about halfway between in steps, a little
    // above (a step across x = 0 is judged by the tighter of its two ends, and the
    // first step into the tight half is rejected), and more accurate than without.
    let (loose_error, loose_steps) = adaptive_to(&oscillator(), tol, t_end);
    let half = Scaled {
        inner: oscillator(),
        scale,
        tight: |y: &Vector<2>| y[0] > 0.0,
    };
    let (half_error, half_steps) = adaptive_to(&half, tol, t_end);
    println!(
        "scaled where x > 0: {half_error:e} in {half_steps} steps; unscaled: {loose_error:e} \
         in {loose_steps} steps"
    );
    let midway = 0.5 * (loose_steps + tight_steps) as f64;
    let spread = (tight_steps - loose_steps) as f64;
    assert!(
        half_steps as f64 > midway - 0.1 * spread && (half_steps as f64) < midway + 0.25 * spread,
        "{half_steps} steps, midway between {loose_steps} and {tight_steps} is {midway}"
    );
    assert!(
        half_error < loose_error,
        "{half_error:e} vs {loose_error:e}"
    );

    // No scale takes the relative tolerance below 1e-10: at 1e-9 the hundredth acts as
    // a tenth, at 1e-11 not at all (bit for bit the unscaled run).
    let (_, floored_steps) = adaptive_to(&everywhere, 1e-9, t_end);
    let (_, steps_at_floor) = adaptive_to(&oscillator(), 1e-10, t_end);
    assert!(
        floored_steps.abs_diff(steps_at_floor) <= 1 + steps_at_floor / 50,
        "{floored_steps} vs {steps_at_floor} steps"
    );
    assert_eq!(
        adaptive_to(&everywhere, 1e-11, t_end),
        adaptive_to(&oscillator(), 1e-11, t_end)
    );
}
