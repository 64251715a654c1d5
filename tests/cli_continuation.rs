//! Continuation sweeps and the convergence check: a point continued from the end
//! state of a previous run is the same trajectory as one long run, and a sweep's
//! check window reports the later window.

use planetary_gear::analysis::classify::Motion;
use planetary_gear::cli::common::PLANET_ASYMMETRY;
use planetary_gear::cli::params::Config;
use planetary_gear::cli::sweep::{
    continuation, Direction, EndState, Integration, LoadKind, OmegaGrid, SweepSetup,
};

fn setup(transient: usize, sampled: usize) -> SweepSetup {
    let config = Config::default();
    SweepSetup {
        params: config.params.clone(),
        // The specification's cyclic source at 1 Hz: the load phase must run on too.
        load: LoadKind::Cyclic { ratio: None },
        integration: Integration::Rk4 {
            steps_per_period: 64,
            max_step: config.solver.rk4_step,
        },
        transient,
        sampled,
        samples_per_period: 16,
        lyapunov: false,
        keep_series: false,
        check: 0,
        asymmetry: PLANET_ASYMMETRY,
    }
}

/// The planets alike (`--symmetric`): with them apart, a continued start whose
/// asymmetry has decayed below round-off is set apart again, which a long run is
/// not (the next test).
fn symmetric(transient: usize, sampled: usize) -> SweepSetup {
    SweepSetup {
        asymmetry: 0.0,
        ..setup(transient, sampled)
    }
}

#[test]
fn continued_point_is_the_long_run() {
    let omega = 1.3;
    let first = symmetric(80, 40).run_point(omega).unwrap();
    let continued = symmetric(0, 30)
        .run_point_from(omega, Some(&first.end), None)
        .unwrap();
    let long = symmetric(120, 30).run_point(omega).unwrap();
    assert_eq!(continued.poincare.len(), 30);
    for (a, b) in continued.poincare.iter().zip(&long.poincare) {
        assert!(
            (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9,
            "{a:?} vs {b:?}"
        );
    }
    assert!((continued.end.t - long.end.t).abs() < 1e-12);
}

#[test]
fn a_continuation_sets_the_planets_apart_again_where_they_have_become_alike() {
    // The check grid's light load: the planet-symmetric motion is stable at Ω = 0.5
    // (the asymmetry of the start decays below round-off, the planets alike again)
    // and unstable at 1.45. Continued upwards, the later Ω is set apart again and
    // leaves the symmetric motion: the planets' dynamic factors differ there.
    let mut s = setup(300, 200);
    s.params.t_mean = 5e4;
    let kv = |p: &planetary_gear::cli::sweep::PointResult, i: usize| p.measures[i].dynamic_factor;
    let up = continuation(&s, &OmegaGrid::new(0.5, 1.45, 2).unwrap(), Direction::Up).unwrap();
    let alike = |p| (1..3).all(|i| kv(p, i) == kv(p, 0));
    assert!(alike(&up[0]), "Ω = 0.5: {:?}", up[0].measures);
    let (a, b) = (kv(&up[1], 0), kv(&up[1], 1));
    assert!((a - b).abs() > 1e-3 * a, "Ω = 1.45: K_v {a} and {b}");
    // With the planets kept alike it stays symmetric.
    let kept = continuation(
        &SweepSetup {
            asymmetry: 0.0,
            ..s.clone()
        },
        &OmegaGrid::new(0.5, 1.45, 2).unwrap(),
        Direction::Up,
    )
    .unwrap();
    assert!(alike(&kept[1]));
}

#[test]
fn continuation_runs_in_order_from_the_previous_end() {
    let grid = OmegaGrid::new(1.0, 1.2, 3).unwrap();
    let s = setup(30, 20);
    let up = continuation(&s, &grid, Direction::Up).unwrap();
    let down = continuation(&s, &grid, Direction::Down).unwrap();
    let omegas = |r: &[planetary_gear::cli::sweep::PointResult]| -> Vec<f64> {
        r.iter().map(|p| p.omega).collect()
    };
    assert_eq!(omegas(&up), [1.0, 1.1, 1.2]);
    assert_eq!(omegas(&down), [1.2, 1.1, 1.0]);
    // The first point of each direction starts from equilibrium, as an independent run.
    assert_eq!(up[0].poincare, s.run_point(1.0).unwrap().poincare);
    assert_eq!(down[0].poincare, s.run_point(1.2).unwrap().poincare);
    // The later ones continue: each starts at the mesh period nearest the previous end.
    for r in [&up, &down] {
        for w in r.windows(2) {
            let start = (w[0].end.t / w[1].period).round() * w[1].period;
            let expected = start + 50.0 * w[1].period;
            assert!((w[1].end.t - expected).abs() < 1e-9 * expected);
            assert_ne!(w[1].poincare, s.run_point(w[1].omega).unwrap().poincare);
        }
    }
}

#[test]
fn check_window_reports_the_later_window() {
    let mut s = setup(60, 40);
    s.lyapunov = true;
    s.check = 100;
    let checked = s.run_point(2.5).unwrap();
    let mut late = setup(60 + 40 + 100, 40);
    late.lyapunov = true;
    let late = late.run_point(2.5).unwrap();
    assert!(checked.first_motion.is_some());
    assert_eq!(checked.motion, late.motion);
    for (a, b) in checked.poincare.iter().zip(&late.poincare) {
        assert!((a[0] - b[0]).abs() < 1e-9, "{a:?} vs {b:?}");
    }
    // At rated torque and 1 Hz load the response is a forced torus in both windows.
    assert_eq!(checked.motion, Some(Motion::QuasiPeriodic));
    assert_eq!(checked.converged(), Some(true));
}

/// A point continued late in time (a long continuation reaches hundreds of seconds)
/// is the trajectory of the same start early in time: with the load locked to the
/// mesh frequency, the forcing at `kT` is the same for every `k`. When the sweep's
/// times `kT` and its samples fell off the RK4 grid (the integrator's time `kT − t₀`
/// from the continued start carries `kT`'s rounding, which the landing tolerance did
/// not cover), the sampled fiducial trajectory took shortened steps that its
/// unsampled partner did not, and the late start measured λT = −0.05 against the
/// early start's −0.15 (at Ω = 0.7 then; here at Ω = 0.6, where the full exponent is
/// −0.15 and not near zero, and that defect, put back, gave −0.046 against −0.149).
/// Since the perturbed trajectory is advanced through the same sample points
/// (`src/cli/sweep.rs`), steps off the grid no longer split the two trajectories,
/// and this test no longer sees that defect (put back, the Poincaré points moved
/// by 1.2e-11 instead of 2.3e-12, the exponent by 4e-7); the grid itself is tested
/// directly by `tests/simulation_start_time.rs`, which fails with it.
#[test]
fn late_continued_point_is_the_early_one() {
    let omega = 0.6;
    let mut s = setup(300, 200);
    s.params.ki = 1.0;
    s.params.t_mean = 1e5;
    s.params.zeta = 0.02;
    s.load = LoadKind::Cyclic { ratio: Some(1.0) };
    s.lyapunov = true;
    let first = s.run_point(omega).unwrap();
    let period = first.period;
    let late_start = EndState {
        t: first.end.t + (300.0 / period).round() * period,
        y: first.end.y,
    };
    let early = s.run_point_from(omega, Some(&first.end), None).unwrap();
    let late = s.run_point_from(omega, Some(&late_start), None).unwrap();
    let (l_early, l_late) = (
        early.lyapunov_per_period.unwrap(),
        late.lyapunov_per_period.unwrap(),
    );
    assert!(l_early < -0.05, "λT = {l_early}");
    assert!(
        (l_early - l_late).abs() < 1e-3,
        "λT {l_early} early, {l_late} late"
    );
    for (a, b) in early.poincare.iter().zip(&late.poincare) {
        assert!((a[0] - b[0]).abs() < 1e-6, "{a:?} vs {b:?}");
    }
}
