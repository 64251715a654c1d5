//! The guarded RK4 (`solver::GuardedRk4`) against the two integrators it is made of:
//! where the system is smooth and RK4's error estimate passes it is RK4 bit for bit;
//! where the system asks for care everywhere it is Dormand–Prince stepped from grid
//! point to grid point, bit for bit; where RK4's estimate fails it hands the step to
//! Dormand–Prince and keeps its tolerance, at exactly the grid points its closed-form
//! estimate on `y' = λy` predicts; calls split on the grid and snapshots continue
//! bit-identically.

use planetary_gear::solver::{
    DormandPrince, GuardedRk4, Integrator, OdeSystem, Rk4, Tolerances, Vector,
};

/// `x'' = −ω² x`, `x(0) = 1`, `x'(0) = 0`: `x = cos ωt`; asks for care (tolerance
/// scale 1/100) wherever `careful(y)`.
struct Oscillator<F> {
    omega: f64,
    careful: F,
}

impl<F: Fn(&Vector<2>) -> bool> OdeSystem<2> for Oscillator<F> {
    fn derivatives(&self, _t: f64, y: &Vector<2>) -> Vector<2> {
        Vector::<2>::new(y[1], -self.omega * self.omega * y[0])
    }

    fn tolerance_scale(&self, y: &Vector<2>) -> f64 {
        if (self.careful)(y) {
            0.01
        } else {
            1.0
        }
    }
}

fn exact(omega: f64, t: f64) -> Vector<2> {
    Vector::<2>::new((omega * t).cos(), -omega * (omega * t).sin())
}

fn tolerances(tol: f64) -> Tolerances<2> {
    Tolerances {
        rtol: tol,
        atol: [tol; 2],
    }
}

const Y0: [f64; 2] = [1.0, 0.0];

fn same_bits(a: &Vector<2>, b: &Vector<2>) -> bool {
    a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

#[test]
fn where_smooth_and_accurate_it_is_rk4_bit_for_bit() {
    let system = Oscillator {
        omega: 2.0,
        careful: |_: &Vector<2>| false,
    };
    let h = 0.01;
    let mut guarded = GuardedRk4::new(0.0, Vector::from(Y0), h, tolerances(1e-3), 0.1);
    let mut rk4 = Rk4::new(0.0, Vector::from(Y0), h);
    // Communication points on and off the grid.
    for k in 1..=300 {
        let t = 0.05 * k as f64 + if k % 7 == 0 { 0.003 } else { 0.0 };
        guarded.advance_to(&system, t).unwrap();
        rk4.advance_to(&system, t).unwrap();
        assert!(
            same_bits(guarded.state(), rk4.state()),
            "t = {t}: {:?} vs {:?}",
            guarded.state(),
            rk4.state()
        );
    }
    let (g, r) = (guarded.stats(), rk4.stats());
    assert_eq!((g.steps, g.rejected), (r.steps, 0));
    // Four evaluations per step, plus the fresh derivative at the start of each call
    // (RK4 evaluates it as its k1 instead of reusing the last step's k5).
    assert_eq!(g.rhs_calls, r.rhs_calls + 300);
    let error = (guarded.state() - exact(2.0, guarded.time())).amax();
    assert!(error < 1e-7, "{error:e}");
}

#[test]
fn where_the_system_asks_for_care_it_is_dormand_prince_from_grid_point_to_grid_point() {
    let system = Oscillator {
        omega: 2.0,
        careful: |_: &Vector<2>| true,
    };
    let (h, tol, h_max) = (0.05, 1e-5, 0.02);
    let mut guarded = GuardedRk4::new(0.0, Vector::from(Y0), h, tolerances(tol), h_max);
    let mut dp5 = DormandPrince::new(0.0, Vector::from(Y0), tolerances(tol), h_max);
    guarded.advance_to(&system, 10.0).unwrap();
    for n in 1..=200 {
        dp5.advance_to(&system, n as f64 * h).unwrap();
    }
    assert!(same_bits(guarded.state(), dp5.state()));
    assert_eq!(guarded.stats(), dp5.stats());
    // The tolerance, tightened a hundredfold by the scale, holds.
    let error = (guarded.state() - exact(2.0, 10.0)).amax();
    assert!(error < 100.0 * tol * 0.01, "{error:e}");
}

#[test]
fn a_step_that_rk4_gets_wrong_goes_to_dormand_prince() {
    // hω = 0.5: RK4 alone is off by 0.15 after 20 s; its error estimate
    // exceeds a tolerance of 1e-8, so the steps go to Dormand–Prince.
    let (omega, h, t_end) = (5.0, 0.1, 20.0);
    let system = Oscillator {
        omega,
        careful: |_: &Vector<2>| false,
    };
    let mut rk4 = Rk4::new(0.0, Vector::from(Y0), h);
    rk4.advance_to(&system, t_end).unwrap();
    let rk4_error = (rk4.state() - exact(omega, t_end)).amax();
    for tol in [1e-6, 1e-8] {
        let mut guarded = GuardedRk4::new(0.0, Vector::from(Y0), h, tolerances(tol), 0.1);
        guarded.advance_to(&system, t_end).unwrap();
        let error = (guarded.state() - exact(omega, t_end)).amax();
        let stats = guarded.stats();
        println!("tol {tol:e}: {error:e} ({stats:?}); RK4 alone {rk4_error:e}");
        assert!(stats.rejected >= 100, "{stats:?}");
        // Dormand–Prince's global error over 20 s (about 30 periods) at its tolerance.
        assert!(error < 1e3 * tol && error < 1e-3 * rk4_error, "{error:e}");
    }
}

#[test]
fn calls_split_on_the_grid_and_snapshots_continue_bit_identically() {
    // Care asked for part of each period: RK4 and Dormand–Prince intervals alternate.
    let system = Oscillator {
        omega: 3.0,
        careful: |y: &Vector<2>| y[0] > 0.5,
    };
    let new = || GuardedRk4::new(0.0, Vector::from(Y0), 0.02, tolerances(1e-6), 0.01);
    let mut straight = new();
    straight.advance_to(&system, 5.0).unwrap();
    let s = straight.stats();
    assert!(s.rejected > 0 && s.steps > 250, "{s:?}");
    // Every interval ends on the grid: calls that end on grid points give the steps
    // of one long call.
    let mut split = new();
    for k in 1..=125 {
        split.advance_to(&system, 0.04 * k as f64).unwrap();
    }
    assert!(same_bits(split.state(), straight.state()));
    assert_eq!(
        (split.stats().steps, split.stats().rejected),
        (s.steps, s.rejected)
    );
    // Off the grid too, a snapshot continues as the integrator it was taken from.
    let mut first = new();
    first.advance_to(&system, 2.37).unwrap();
    let snapshot = first.snapshot();
    first.advance_to(&system, 5.0).unwrap();
    let mut second = new();
    second.restore(&snapshot);
    second.advance_to(&system, 5.0).unwrap();
    assert!(same_bits(second.state(), first.state()));
    assert_eq!(second.stats(), first.stats());
}

/// `y' = λ y` (one component): the guarded RK4's error estimate has a closed form.
struct Linear {
    lambda: f64,
}

impl OdeSystem<1> for Linear {
    fn derivatives(&self, _t: f64, y: &Vector<1>) -> Vector<1> {
        Vector::<1>::new(self.lambda * y[0])
    }
}

#[test]
fn it_keeps_exactly_the_rk4_steps_whose_closed_form_estimate_is_within_the_tolerance() {
    // For y' = λy RK4's stages give y_n + h k3 = (1 + z + z²/2 + z³/4) y_n and
    // y_n+1 = (1 + z + z²/2 + z³/6 + z⁴/24) y_n, z = λh, so the estimate is
    // h/6 (k4 − k5) = (z/6)(y_n + h k3 − y_n+1) = (z⁴/72 − z⁵/144) y_n. With rtol = 0
    // the step from y_n is RK4's (bit for bit) exactly where |that| ≤ atol. A decay
    // (the first steps refused, then all kept) and a growth (kept, then refused):
    // the guard switches on the estimate, at the predicted grid point, both ways.
    let h = 1e-3;
    for (lambda, y0) in [(-1000.0, 1.0), (1000.0, 1e-4)] {
        let system = Linear { lambda };
        let z: f64 = lambda * h;
        let estimate = (z.powi(4) / 72.0 - z.powi(5) / 144.0).abs();
        let atol = estimate * 0.1; // RK4 where |y_n| ≤ 0.1
        let tol = Tolerances {
            rtol: 0.0,
            atol: [atol],
        };
        let mut guarded = GuardedRk4::new(0.0, Vector::<1>::new(y0), h, tol, 1e-3);
        let (mut kept, mut refused) = (0, 0);
        for n in 0..12 {
            let y_n = *guarded.state();
            let margin = (estimate * y_n[0].abs() / atol - 1.0).abs();
            assert!(
                margin > 1e-6,
                "grid point {n} too close to the threshold to judge"
            );
            let predicted = estimate * y_n[0].abs() <= atol;
            let t_next = (n + 1) as f64 * h;
            guarded.advance_to(&system, t_next).unwrap();
            let mut rk4 = Rk4::new(n as f64 * h, y_n, h);
            rk4.advance_to(&system, t_next).unwrap();
            let is_rk4 = guarded.state()[0].to_bits() == rk4.state()[0].to_bits();
            assert_eq!(
                is_rk4, predicted,
                "λ = {lambda}, grid point {n}, y = {}",
                y_n[0]
            );
            if predicted {
                kept += 1;
            } else {
                refused += 1;
            }
        }
        assert!(
            kept >= 3 && refused >= 3,
            "λ = {lambda}: {kept} kept, {refused} refused"
        );
    }
}
