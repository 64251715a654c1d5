//! The contract of `advance_to`: exact landing, no evaluation beyond the target,
//! independence of the communication points (RK4), bit-identical snapshot/restore,
//! work counters, Hairer's starting step against its definition, and the errors.

use std::cell::Cell;

use planetary_gear::solver::{
    DormandPrince, Integrator, OdeSystem, Rk4, SolverError, SolverStats, Tolerances, Vector,
};

/// A forced, damped Duffing oscillator `x'' = −x − 0.1 x'³ + cos 2t`.
struct Duffing;

impl OdeSystem<2> for Duffing {
    fn derivatives(&self, t: f64, y: &Vector<2>) -> Vector<2> {
        Vector::<2>::new(y[1], -y[0] - 0.1 * y[1].powi(3) + (2.0 * t).cos())
    }
}

/// Wraps a system and records every evaluation independently of the integrator.
struct Recorder<P> {
    inner: P,
    calls: Cell<u64>,
    max_t: Cell<f64>,
}

impl<P> Recorder<P> {
    fn new(inner: P) -> Self {
        Recorder {
            inner,
            calls: Cell::new(0),
            max_t: Cell::new(f64::NEG_INFINITY),
        }
    }

    /// The latest time evaluated since the last call of this function.
    fn take_max_t(&self) -> f64 {
        self.max_t.replace(f64::NEG_INFINITY)
    }
}

impl<const N: usize, P: OdeSystem<N>> OdeSystem<N> for Recorder<P> {
    fn derivatives(&self, t: f64, y: &Vector<N>) -> Vector<N> {
        self.calls.set(self.calls.get() + 1);
        self.max_t.set(self.max_t.get().max(t));
        self.inner.derivatives(t, y)
    }
}

/// `y' = −y`, but NaN at times after `poison` or, with `negative_poison`, at
/// negative `y` (which the exact solution `e^(−t)` never reaches).
struct Decay {
    poison: f64,
    negative_poison: bool,
}

impl OdeSystem<1> for Decay {
    fn derivatives(&self, t: f64, y: &Vector<1>) -> Vector<1> {
        if t > self.poison || (self.negative_poison && y[0] < 0.0) {
            Vector::<1>::new(f64::NAN)
        } else {
            Vector::<1>::new(-y[0])
        }
    }
}

fn y0() -> Vector<2> {
    Vector::<2>::new(1.0, 0.0)
}

fn dopri5(rtol: f64) -> DormandPrince<2> {
    let tol = Tolerances {
        rtol,
        atol: [rtol; 2],
    };
    DormandPrince::new(0.0, y0(), tol, 1.0)
}

fn bits<const N: usize>(y: &Vector<N>) -> [u64; N] {
    std::array::from_fn(|i| y[i].to_bits())
}

/// Everything observable about an integrator, bit for bit.
fn fingerprint<const N: usize, I: Integrator<N>>(i: &I) -> (u64, [u64; N], SolverStats) {
    (i.time().to_bits(), bits(i.state()), i.stats())
}

const H: f64 = 1e-3;

#[test]
fn rk4_lands_exactly_and_evaluates_nothing_beyond_the_target() {
    let system = Recorder::new(Duffing);
    let mut rk = Rk4::new(0.0, y0(), H);
    // Off the grid of multiples of H (strictly no evaluation beyond) and on it
    // (beyond by at most the landing tolerance 1e-9·H).
    let targets = [
        (0.0037, false),
        (0.0111, false),
        (0.05, true),
        (0.1234567, false),
        (0.2, true),
    ];
    for (t_end, on_grid) in targets {
        rk.advance_to(&system, t_end).unwrap();
        assert_eq!(rk.time().to_bits(), t_end.to_bits());
        let max_t = system.take_max_t();
        let allowed = if on_grid { t_end + 1e-9 * H } else { t_end };
        assert!(max_t <= allowed, "evaluated at {max_t} for t_end = {t_end}");
    }
    // 200 grid steps, plus one shortened step per off-grid target.
    let stats = rk.stats();
    assert_eq!(stats.steps, 203);
    assert_eq!(stats.rhs_calls, 4 * stats.steps);
    assert_eq!(stats.rhs_calls, system.calls.get());
    assert_eq!(stats.rejected, 0);
}

#[test]
fn rk4_result_is_independent_of_communication_points_on_the_grid() {
    let mut one = Rk4::new(0.0, y0(), H);
    one.advance_to(&Duffing, 0.1).unwrap();

    let mut indexed = Rk4::new(0.0, y0(), H);
    for i in 1..=10 {
        indexed.advance_to(&Duffing, i as f64 * 0.01).unwrap();
    }
    // A master that accumulates its time ends at 0.09999999999999999.
    let mut accumulated = Rk4::new(0.0, y0(), H);
    let mut t = 0.0;
    for _ in 0..10 {
        t += 0.01;
        accumulated.advance_to(&Duffing, t).unwrap();
    }
    assert_ne!(t, 0.1);

    for other in [&indexed, &accumulated] {
        assert_eq!(bits(other.state()), bits(one.state()));
        assert_eq!(other.stats(), one.stats());
    }
    assert_eq!(one.stats().steps, 100);
}

#[test]
fn rk4_off_grid_communication_points_do_not_shift_the_grid() {
    let system = Recorder::new(Duffing);
    let mut rk = Rk4::new(0.0, y0(), H);
    for i in 1..=20 {
        let t_end = i as f64 * 0.0015;
        rk.advance_to(&system, t_end).unwrap();
        assert_eq!(rk.time(), t_end);
        assert!(system.take_max_t() <= t_end + 1e-9 * H);
    }
    // 30 grid steps plus one shortened step at each of the 10 off-grid points.
    assert_eq!(rk.stats().steps, 40);
    let mut one = Rk4::new(0.0, y0(), H);
    one.advance_to(&Duffing, 0.03).unwrap();
    assert!((rk.state() - one.state()).amax() < 1e-13);
}

#[test]
fn dopri5_lands_exactly_and_evaluates_nothing_beyond_the_target() {
    let system = Recorder::new(Duffing);
    let mut dp = dopri5(1e-8);
    for t_end in [1e-4, 0.37, 0.370001, 1.0, 2.5, 2.5, 7.3] {
        dp.advance_to(&system, t_end).unwrap();
        assert_eq!(dp.time().to_bits(), t_end.to_bits());
        let max_t = system.take_max_t();
        assert!(max_t <= t_end, "evaluated at {max_t} for t_end = {t_end}");
        let at_end = dp.dense(t_end).unwrap();
        assert!((at_end - dp.state()).amax() < 1e-14);
    }
}

#[test]
fn dopri5_communication_points_do_not_throttle_the_step_size() {
    let mut dp = dopri5(1e-6);
    dp.advance_to(&Duffing, 1.0).unwrap();
    let h_free = dp.snapshot().h;
    let comm = 1e-3;
    assert!(
        h_free > 50.0 * comm,
        "unexpectedly small free step {h_free}"
    );
    let steps = dp.stats().steps;
    for i in 1..=200 {
        dp.advance_to(&Duffing, 1.0 + i as f64 * comm).unwrap();
        // The shortened steps' small errors must not shrink the proposal (they
        // may not grow it either), nor degrade it to a few times the comm step.
        assert!(dp.snapshot().h <= h_free);
        assert!(
            dp.snapshot().h > 0.9 * h_free,
            "proposal {}",
            dp.snapshot().h
        );
    }
    assert_eq!(
        dp.stats().steps,
        steps + 200,
        "one step per communication step"
    );
}

#[test]
fn dopri5_respects_h_max() {
    let tol = Tolerances {
        rtol: 1e-3,
        atol: [1e-3; 2],
    };
    let mut dp = DormandPrince::new(0.0, y0(), tol, 0.01);
    dp.advance_to(&Duffing, 1.0).unwrap();
    assert!(dp.stats().steps >= 100);
    assert!(dp.snapshot().h <= 0.01);
    let mut free = dopri5(1e-3);
    free.advance_to(&Duffing, 1.0).unwrap();
    assert!(
        free.stats().steps < 20,
        "h_max binds anyway: {:?}",
        free.stats()
    );
}

#[test]
fn dopri5_counts_six_evaluations_per_trial_plus_one_per_call() {
    let targets = [0.3, 0.3, 0.9, 1.7, 4.0];
    let integrating_calls = 4; // the repeated 0.3 integrates nothing

    // Automatic initial step: one more evaluation.
    let system = Recorder::new(Duffing);
    let mut dp = dopri5(1e-7);
    for t_end in targets {
        dp.advance_to(&system, t_end).unwrap();
    }
    let s = dp.stats();
    assert_eq!(s.rhs_calls, system.calls.get());
    assert_eq!(
        s.rhs_calls,
        6 * (s.steps + s.rejected) + integrating_calls + 1
    );

    // A far too large first step forces rejections.
    let system = Recorder::new(Duffing);
    let mut dp = dopri5(1e-9).with_initial_step(1.0);
    for t_end in targets {
        dp.advance_to(&system, t_end).unwrap();
    }
    let s = dp.stats();
    assert!(s.rejected > 0, "{s:?}");
    assert_eq!(s.rhs_calls, system.calls.get());
    assert_eq!(s.rhs_calls, 6 * (s.steps + s.rejected) + integrating_calls);
}

#[test]
fn dopri5_continuing_unchanged_takes_the_last_stage_as_the_first() {
    // Calls that integrate (the repeated 0.3 does not), told before each that the
    // system is unchanged, against the same calls told nothing.
    let targets = [0.3, 0.3, 0.9, 1.7, 4.0, 4.5];
    let (told, plain) = (Recorder::new(Duffing), Recorder::new(Duffing));
    let (mut a, mut b) = (dopri5(1e-7), dopri5(1e-7));
    for t_end in targets {
        a.continue_unchanged();
        a.advance_to(&told, t_end).unwrap();
        b.advance_to(&plain, t_end).unwrap();
        assert_eq!(a.time().to_bits(), b.time().to_bits());
        assert_eq!(bits(a.state()), bits(b.state()), "t = {t_end}");
    }
    let (sa, sb) = (a.stats(), b.stats());
    assert_eq!((sa.steps, sa.rejected), (sb.steps, sb.rejected));
    // The calls to 0.9, 1.7, 4.0 and 4.5 start where the last step landed (the
    // repeated 0.3 leaves it as it was): four evaluations fewer.
    assert_eq!(sb.rhs_calls - sa.rhs_calls, 4);
    assert_eq!(sa.rhs_calls, told.calls.get());

    // Not after a restore (the stages are not part of a snapshot): the call
    // evaluates its first stage.
    let snapshot = a.snapshot();
    a.restore(&snapshot);
    let before = told.calls.get();
    a.continue_unchanged();
    a.advance_to(&told, 5.0).unwrap();
    b.advance_to(&plain, 5.0).unwrap();
    assert_eq!(
        told.calls.get() - before,
        6 * (a.stats().steps + a.stats().rejected - sa.steps - sa.rejected) + 1
    );
    assert_eq!(bits(a.state()), bits(b.state()));
}

/// Advances `i` through `targets`.
fn run<const N: usize, I: Integrator<N>, S: OdeSystem<N>>(i: &mut I, system: &S, targets: &[f64]) {
    for t_end in targets {
        i.advance_to(system, *t_end).unwrap();
    }
}

#[test]
fn rk4_snapshot_restore_continues_bit_identically() {
    let mut original = Rk4::new(0.0, y0(), H);
    run(&mut original, &Duffing, &[0.02, 0.0505]); // ends off the grid
    let snapshot = original.snapshot();
    run(&mut original, &Duffing, &[0.08, 0.1234]);

    let mut restored = Rk4::new(3.0, Vector::<2>::new(-5.0, 2.0), H);
    run(&mut restored, &Duffing, &[3.5]);
    restored.restore(&snapshot);
    run(&mut restored, &Duffing, &[0.08, 0.1234]);
    assert_eq!(fingerprint(&restored), fingerprint(&original));
}

#[test]
fn dopri5_snapshot_restore_continues_bit_identically() {
    let continuation = [1.3, 1.3001, 2.0, 6.0];
    let mut original = dopri5(1e-6);
    run(&mut original, &Duffing, &[0.2, 0.7]);
    let snapshot = original.snapshot();
    assert!(original.dense(0.7).is_some());
    run(&mut original, &Duffing, &continuation);

    let mut restored = dopri5(1e-6);
    run(&mut restored, &Duffing, &[0.05, 3.0]);
    restored.restore(&snapshot);
    assert!(
        restored.dense(0.7).is_none(),
        "dense output survives a restore"
    );
    assert_eq!(restored.snapshot(), snapshot);
    run(&mut restored, &Duffing, &continuation);
    assert_eq!(fingerprint(&restored), fingerprint(&original));
    assert_eq!(restored.snapshot(), original.snapshot());

    // The controller memory is part of the state: without it the run differs.
    assert!(snapshot.err_prev > 1e-4);
    let mut forgetful = dopri5(1e-6);
    forgetful.restore(&planetary_gear::solver::Snapshot {
        err_prev: 1e-4,
        ..snapshot
    });
    run(&mut forgetful, &Duffing, &continuation);
    assert_ne!(bits(forgetful.state()), bits(original.state()));
}

#[test]
fn reset_starts_afresh() {
    let targets = [0.3, 1.1];
    let mut dp = dopri5(1e-6);
    run(&mut dp, &Duffing, &targets);
    let first = fingerprint(&dp);
    dp.reset(0.0, y0());
    assert_eq!(dp.stats(), SolverStats::default());
    assert!(dp.dense(1.1).is_none());
    run(&mut dp, &Duffing, &targets);
    assert_eq!(fingerprint(&dp), first);

    let mut rk = Rk4::new(0.0, y0(), H);
    run(&mut rk, &Duffing, &targets);
    let first = fingerprint(&rk);
    rk.reset(0.0, y0());
    assert_eq!(rk.stats(), SolverStats::default());
    run(&mut rk, &Duffing, &targets);
    assert_eq!(fingerprint(&rk), first);
}

#[test]
fn dense_output_is_limited_to_the_last_step() {
    let mut dp = dopri5(1e-6);
    assert!(dp.dense(0.0).is_none());
    dp.advance_to(&Duffing, 0.5).unwrap();
    let steps = dp.stats().steps;
    dp.advance_to(&Duffing, 0.5001).unwrap();
    assert_eq!(dp.stats().steps, steps + 1, "a single short step");
    assert!(dp.dense(0.49999).is_none());
    assert!(dp.dense(0.50011).is_none());
    let start = dp.dense(0.5).unwrap();
    let mut check = dopri5(1e-6);
    check.advance_to(&Duffing, 0.5).unwrap();
    assert!((start - check.state()).amax() < 1e-15);
    assert!(dp.dense(0.50005).is_some());
}

#[test]
fn going_backwards_is_refused_and_changes_nothing() {
    let mut rk = Rk4::new(0.0, y0(), H);
    rk.advance_to(&Duffing, 0.5).unwrap();
    let before = fingerprint(&rk);
    assert_eq!(
        rk.advance_to(&Duffing, 0.4),
        Err(SolverError::TargetBehind { t: 0.5, t_end: 0.4 })
    );
    assert!(matches!(
        rk.advance_to(&Duffing, f64::NAN),
        Err(SolverError::TargetBehind { .. })
    ));
    assert_eq!(fingerprint(&rk), before);

    let mut dp = dopri5(1e-6);
    dp.advance_to(&Duffing, 0.5).unwrap();
    let before = fingerprint(&dp);
    assert_eq!(
        dp.advance_to(&Duffing, 0.4),
        Err(SolverError::TargetBehind { t: 0.5, t_end: 0.4 })
    );
    assert!(matches!(
        dp.advance_to(&Duffing, f64::INFINITY),
        Err(SolverError::TargetBehind { .. })
    ));
    assert_eq!(fingerprint(&dp), before);
}

#[test]
fn non_finite_state_is_reported() {
    let nan = Vector::<2>::new(f64::NAN, 0.0);
    let mut rk = Rk4::new(0.25, nan, H);
    assert_eq!(
        rk.advance_to(&Duffing, 1.0),
        Err(SolverError::NonFinite { t: 0.25 })
    );
    let mut dp = dopri5(1e-6);
    dp.reset(0.25, nan);
    assert_eq!(
        dp.advance_to(&Duffing, 1.0),
        Err(SolverError::NonFinite { t: 0.25 })
    );
}

#[test]
fn rk4_stops_at_the_last_finite_state() {
    let poisoned = Decay {
        poison: 0.5,
        negative_poison: false,
    };
    let mut rk = Rk4::new(0.0, Vector::<1>::new(1.0), H);
    let Err(SolverError::NonFinite { t }) = rk.advance_to(&poisoned, 1.0) else {
        panic!("expected NonFinite");
    };
    // The failing step is the first one with a stage beyond 0.5: from 0.5.
    assert!((t - 0.5).abs() < 1e-12, "failed at {t}");
    assert_eq!(rk.time(), t);
    assert!((rk.state()[0] - (-t).exp()).abs() < 1e-12);
}

#[test]
fn dopri5_rejects_non_finite_trials_and_shrinks_the_step() {
    // A first step of 10 makes the stages negative (NaN); smaller steps recover.
    let system = Decay {
        poison: f64::INFINITY,
        negative_poison: true,
    };
    let tol = Tolerances {
        rtol: 1e-9,
        atol: [1e-12],
    };
    let mut dp = DormandPrince::new(0.0, Vector::<1>::new(1.0), tol, 100.0).with_initial_step(10.0);
    dp.advance_to(&system, 5.0).unwrap();
    assert!(dp.stats().rejected > 0);
    assert!((dp.state()[0] - (-5.0f64).exp()).abs() < 1e-10);

    // NaN beyond t = 0.5: the steps close in on 0.5 until they are too small.
    let system = Decay {
        poison: 0.5,
        negative_poison: false,
    };
    let mut dp = DormandPrince::new(0.0, Vector::<1>::new(1.0), tol, 1.0);
    let Err(SolverError::NonFinite { t }) = dp.advance_to(&system, 1.0) else {
        panic!("expected NonFinite");
    };
    assert!(t <= 0.5 && t > 0.5 - 1e-12, "failed at {t}");
    assert_eq!(dp.time(), t);
    assert!((dp.state()[0] - (-t).exp()).abs() < 1e-10);
}

/// `y' = 0` before `t = 1`, `y' = 1e10` after: no step across the jump meets a tight
/// tolerance.
struct Jump;

impl OdeSystem<1> for Jump {
    fn derivatives(&self, t: f64, _y: &Vector<1>) -> Vector<1> {
        Vector::<1>::new(if t < 1.0 { 0.0 } else { 1e10 })
    }
}

#[test]
fn dopri5_reports_a_step_below_the_round_off_limit() {
    let tol = Tolerances {
        rtol: 1e-10,
        atol: [1e-12],
    };
    let mut dp = DormandPrince::new(0.0, Vector::<1>::new(0.0), tol, 1.0);
    let Err(SolverError::StepTooSmall { t, h }) = dp.advance_to(&Jump, 2.0) else {
        panic!("expected StepTooSmall");
    };
    assert!(t < 1.0 && t > 1.0 - 1e-12, "stopped at {t}");
    assert!(h < 16.0 * f64::EPSILON * 2.0, "h = {h}");
    assert_eq!(dp.time(), t);
    assert_eq!(dp.state()[0], 0.0);
}

/// Hairer's starting step (Hairer, Nørsett & Wanner, §II.4), computed here from its
/// definition for the Duffing oscillator from `y`: the RMS norms scaled by
/// `atol + rtol |y_i|`, `h0` from the norms of `y` and `f(0, y)`, one explicit Euler
/// step to estimate the second derivative, then the fifth root.
fn starting_step_by_definition(y: Vector<2>, tol: f64, h_max: f64, t_end: f64) -> f64 {
    let f0 = Duffing.derivatives(0.0, &y);
    let norm = |v: &Vector<2>| {
        let s: f64 = (0..2)
            .map(|i| (v[i] / (tol + tol * y[i].abs())).powi(2))
            .sum();
        (s / 2.0).sqrt()
    };
    let (d0, d1) = (norm(&y), norm(&f0));
    let h0 = if d0 <= 1e-5 || d1 <= 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    let h0 = h0.min(h_max).min(t_end);
    let f1 = Duffing.derivatives(h0, &(y + f0 * h0));
    let d2 = norm(&(f1 - f0)) / h0;
    let larger = d1.max(d2);
    let h1 = if larger <= 1e-15 {
        (1e-3 * h0).max(1e-6)
    } else {
        (0.01 / larger).powf(0.2)
    };
    (100.0 * h0).min(h1).min(h_max)
}

#[test]
fn dopri5_takes_hairers_starting_step_first() {
    // One trial allowed: the integrator stops after its first step, which is the
    // starting step when that step is accepted (it is, at these tolerances). From
    // rest (y0 = (1, 0), where f = 0) the step would be 100 · 1e-6 at any tolerance;
    // from a moving state the fifth root decides.
    for (y, name) in [(y0(), "rest"), (Vector::<2>::new(1.0, 0.5), "moving")] {
        let mut first = Vec::new();
        for tol in [1e-3, 1e-6, 1e-9] {
            let expected = starting_step_by_definition(y, tol, 1.0, 10.0);
            let tolerances = Tolerances {
                rtol: tol,
                atol: [tol; 2],
            };
            let mut dp = DormandPrince::new(0.0, y, tolerances, 1.0);
            dp.set_step_budget(1);
            let result = dp.advance_to(&Duffing, 10.0);
            assert!(
                matches!(result, Err(SolverError::BudgetExhausted { .. })),
                "{result:?}"
            );
            assert_eq!(dp.stats().steps, 1, "{name}, tol {tol}: {:?}", dp.stats());
            let taken = dp.time();
            assert!(
                (taken / expected - 1.0).abs() < 1e-12,
                "{name}, tol {tol}: first step {taken:e}, by definition {expected:e}"
            );
            first.push(taken);
        }
        if name == "moving" {
            // A millionfold tighter tolerance: a step about 1e6^(1/5) = 16 times shorter.
            let ratio = first[0] / first[2];
            assert!((10.0..25.0).contains(&ratio), "{name}: ratio {ratio}");
        } else {
            assert!(
                first.iter().all(|h| *h == 100.0 * 1e-6),
                "{name}: {first:?}"
            );
        }
    }
}
