//! Accuracy of the solvers against a tight reference: 600 s of the default
//! Weibull wind at 10 ms communication steps, every mesh force at every
//! communication point compared with the same simulation at `rtol = 1e-10`, as a
//! fraction of the rated static mesh force `F_mesh_rated` (275.9 kN). Asked: 0.1 %.
//!
//! The run holds quasi-static stretches (rated torque, constant speed) and stretches
//! where a mesh works inside its backlash (|x| < b): the test checks that both occur,
//! so the comparison covers the non-smooth part of the force law too. Seed 8, because
//! two of its first 600 wind samples (j = 338 and one more) fall below cut-in
//! (3 m/s): the torque drops to zero and the meshes open (the default seed 1 stays
//! loaded for the whole 600 s; `tests/golden/wind_seed1.py 8 601` lists the samples).
//! Seed 7 opens them once, at t = 461 s. Near the gaps the adaptive solver works at a
//! hundredth of its tolerances (`model::CONTACT_TOLERANCE_SCALE`). The reference is
//! itself checked against fixed-step RK4 at 5 µs over the first 10 s of seed 8 and
//! against `rtol = 1e-11` over its first 360 s, through the first opening of a gap.

use planetary_gear::load::LoadInputs;
use planetary_gear::model::{Derived, Params};
use planetary_gear::simulation::{Simulation, SolverKind, SolverSettings};

const STEP: f64 = 0.01;
const STEPS: usize = 60_000;

/// The six mesh forces after every step of the wind of `seed`, and the number of
/// communication points at which some mesh is inside its backlash.
fn run(settings: SolverSettings, seed: i32) -> (Vec<[f64; 6]>, usize) {
    run_for(settings, seed, STEPS)
}

/// [`run`] over the first `steps` communication steps.
fn run_for(settings: SolverSettings, seed: i32, steps: usize) -> (Vec<[f64; 6]>, usize) {
    let params = Params {
        seed,
        ..Params::default()
    };
    let b_sp = params.b_sp;
    let b_rp = params.b_rp;
    let mut sim = Simulation::new(params, settings, LoadInputs::default(), 0.0).unwrap();
    let mut forces = Vec::with_capacity(steps);
    let mut in_gap = 0;
    for k in 1..=steps {
        sim.advance_to(k as f64 * STEP).unwrap();
        let o = sim.outputs();
        forces.push([
            o.f_sp[0], o.f_sp[1], o.f_sp[2], o.f_rp[0], o.f_rp[1], o.f_rp[2],
        ]);
        let gap = o.x_sp.iter().any(|x| x.abs() < b_sp) || o.x_rp.iter().any(|x| x.abs() < b_rp);
        in_gap += usize::from(gap);
    }
    (forces, in_gap)
}

/// The tight reference: the default settings at `rtol = 1e-10`.
fn tight() -> SolverSettings {
    SolverSettings {
        rtol: 1e-10,
        ..SolverSettings::default()
    }
}

fn rated_mesh_force() -> f64 {
    Derived::new(&Params::default()).unwrap().rated_mesh_force
}

fn worst(a: &[[f64; 6]], b: &[[f64; 6]]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn mesh_forces_of_600_s_of_wind_are_within_0_1_percent_of_a_tight_reference() {
    let f_rated = rated_mesh_force();
    let (reference, in_gap) = run(tight(), 8);
    assert!(in_gap > 0, "no backlash-active stretch in the run");
    assert!(in_gap < STEPS, "no loaded stretch in the run");
    // The reference itself. Against another integrator, fixed-step RK4 at 5 µs (hω =
    // 0.027 for the stiffest mode, 856 Hz), over the first 10 s (loaded, the wind's
    // steps every second included): 2.0e-8 of F_mesh_rated, where RK4 at 10 µs and
    // at 5 µs differ by 1.3e-8. (Not across a gap: there the force law has kinks,
    // across which a fixed step converges at a low order; at the opening at 338 s
    // RK4 at 10 µs and 5 µs differ by 4.9e-4.) And against itself ten times tighter,
    // rtol 1e-11, over the first 360 s, through that opening: 7.5e-8. Checked only
    // against itself at one tolerance, a fault shared by the runs would cancel.
    let smooth = 1_000;
    let rk4 = SolverSettings {
        kind: SolverKind::Rk4,
        rk4_step: 5e-6,
        ..SolverSettings::default()
    };
    let (independent, _) = run_for(rk4, 8, smooth);
    let against_rk4 = worst(&independent, &reference[..smooth]) / f_rated;
    println!("reference against RK4 at 5 µs over 10 s: {against_rk4:e} of F_mesh_rated");
    assert!(
        against_rk4 < 1e-7,
        "reference against RK4: {against_rk4:e} of F_mesh_rated"
    );
    let first = 36_000;
    let tighter = SolverSettings {
        rtol: 1e-11,
        ..SolverSettings::default()
    };
    let (tightest, in_gap_first) = run_for(tighter, 8, first);
    assert!(
        in_gap_first > 0,
        "no backlash-active stretch in the first 360 s"
    );
    let resolved = worst(&tightest, &reference[..first]) / f_rated;
    println!("reference against rtol 1e-11 over 360 s: {resolved:e} of F_mesh_rated");
    // A hundred times below the defaults' bound (2e-5): what they are judged by.
    assert!(
        resolved < 2e-7,
        "reference against rtol 1e-11: {resolved:e} of F_mesh_rated"
    );
    let (default, _) = run(SolverSettings::default(), 8);
    let error = worst(&default, &reference) / f_rated;
    println!("default settings: {error:e} of F_mesh_rated");
    // 7.8e-6 (seed 1, always loaded: 1.0e-5); 4.4e-4 before the tolerances tightened
    // near the gaps. The README promises the defaults keep 1e-5: the bound is a
    // little above the measured figure, not the 0.1 % of the fast settings, so that
    // a loss of accuracy at the defaults (a tolerance or a tightening lost) fails.
    assert!(error < 2e-5, "default settings: {error:e} of F_mesh_rated");
    // The fast settings of the speed benchmark, and rtol 1e-5 without a cap on the
    // step below the communication step: guarded RK4 2.7e-4 (at the re-loading,
    // t = 477 s), adaptive 5.8e-4 (at the start, as for seed 1) and 2.6e-4; the
    // adaptive ones before the tightening 1.1e-2 and 7.9e-4.
    for (name, settings) in fast_error_controlled_settings() {
        let (fast, _) = run(settings, 8);
        let error = worst(&fast, &reference) / f_rated;
        println!("{name}: {error:e} of F_mesh_rated");
        assert!(error < 1e-3, "{name}: {error:e} of F_mesh_rated");
    }
}

/// The error-controlled fast settings: the adaptive solver's of the speed
/// benchmark (README, "Speed"), rtol 1e-5 with no cap on the step below the
/// communication step, and the guarded RK4 of the speed benchmark.
fn fast_error_controlled_settings() -> [(&'static str, SolverSettings); 3] {
    [
        guarded_rk4_setting(),
        (
            "rtol 1e-4, max_step 0.4 ms",
            SolverSettings {
                rtol: 1e-4,
                max_step: 4e-4,
                ..SolverSettings::default()
            },
        ),
        (
            "rtol 1e-5, max_step 10 ms",
            SolverSettings {
                rtol: 1e-5,
                max_step: 0.01,
                ..SolverSettings::default()
            },
        ),
    ]
}

/// The guarded RK4 of the speed benchmark: RK4 at 0.25 ms where every mesh is in
/// contact and its error estimate within rtol 1e-4, Dormand–Prince at rtol 1e-4 and
/// `max_step` 0.4 ms over the other steps.
fn guarded_rk4_setting() -> (&'static str, SolverSettings) {
    (
        "guarded RK4, rk4_step 0.25 ms, rtol 1e-4, max_step 0.4 ms",
        SolverSettings {
            kind: SolverKind::Rk4Guarded,
            rk4_step: 2.5e-4,
            rtol: 1e-4,
            max_step: 4e-4,
            ..SolverSettings::default()
        },
    )
}

/// A second wind whose meshes open (once, at t = 461 s): the guarded RK4 gives
/// 2.5e-4 (at the opening; 3.5e-3 without its error estimate and stage checks), the
/// fast adaptive settings 5.7e-4 and 2.8e-4 (at the start; 2.8e-3 and — for the
/// first — 1.7e-2 at the opening before the tolerances tightened near the gaps).
#[test]
fn the_fast_error_controlled_settings_keep_0_1_percent_where_the_meshes_open() {
    let f_rated = rated_mesh_force();
    let (reference, in_gap) = run(tight(), 7);
    assert!(in_gap > 0, "no backlash-active stretch in the run");
    for (name, settings) in fast_error_controlled_settings() {
        let (fast, _) = run(settings, 7);
        let error = worst(&fast, &reference) / f_rated;
        println!("{name}: {error:e} of F_mesh_rated");
        assert!(error < 1e-3, "{name}: {error:e} of F_mesh_rated");
    }
}

/// The fast settings of the speed benchmark (README, "Speed") hold 0.1 % for the
/// default wind (seed 1, loaded all the 600 s: adaptive 5.8e-4 and RK4 3.2e-4, both
/// at the start; guarded RK4 2.4e-4). Where the meshes open only the error-controlled
/// ones do (above): RK4's fixed step
/// has no tolerance to tighten, and for seed 8 it is off by 4.0e-2 of F_mesh_rated
/// at the re-loading at t = 477 s and by 1.75e-3 for the rest of the run (its
/// damping of the 856 Hz mode at h·ω = 1.3 leaves the loaded response after the
/// impacts on another course).
#[test]
fn the_fast_settings_keep_0_1_percent_for_the_default_wind() {
    let f_rated = rated_mesh_force();
    let (reference, in_gap) = run(tight(), 1);
    assert_eq!(in_gap, 0, "the default wind keeps the meshes loaded");
    for (name, settings) in [
        (
            "rtol 1e-4, max_step 0.4 ms",
            SolverSettings {
                rtol: 1e-4,
                max_step: 4e-4,
                ..SolverSettings::default()
            },
        ),
        (
            "RK4, rk4_step 0.25 ms",
            SolverSettings {
                kind: SolverKind::Rk4,
                rk4_step: 2.5e-4,
                ..SolverSettings::default()
            },
        ),
        guarded_rk4_setting(),
    ] {
        let (fast, _) = run(settings, 1);
        let error = worst(&fast, &reference) / f_rated;
        println!("{name}: {error:e} of F_mesh_rated");
        assert!(error < 1e-3, "{name}: {error:e} of F_mesh_rated");
    }
}
