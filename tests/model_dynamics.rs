//! Behaviour of the equations of motion against physical laws: energy
//! conservation and dissipation, static load sharing, contact loss in the backlash,
//! two independent integrators agreeing on a nonlinear case, and the mesh rates as
//! the time derivatives of the mesh displacements along the flow.

use planetary_gear::load::LoadInputs;
use planetary_gear::model::dynamics::index::*;
use planetary_gear::model::{Derived, GearModel, LoadSource, Params, State, PLANETS};
use planetary_gear::simulation::{Simulation, SolverKind, SolverSettings};
use planetary_gear::solver::{DormandPrince, Integrator, OdeSystem, Rk4, Tolerances};

/// Cyclic source with a constant torque `torque` at carrier speed `omega`.
fn steady(torque: f64, omega: f64) -> Params {
    Params {
        load_source: LoadSource::Cyclic,
        t_mean: torque,
        cyclic_amplitude: 0.0,
        omega_const: omega,
        ..Params::default()
    }
}

fn conservative(b: f64) -> Params {
    Params {
        k_fluct: 0.0,
        e_sp: 0.0,
        e_rp: 0.0,
        zeta: 0.0,
        b_sp: b,
        b_rp: b,
        ..steady(0.0, 2.0)
    }
}

/// Kinetic energy of the elastic motion plus the mesh potential ½ k g(x)².
fn energy(model: &GearModel, y: &State) -> f64 {
    let p = model.params();
    let d = model.derived();
    let w_c = y[OMEGA_DEV];
    let w_s = (y[DW_S] + 2.0 * d.rb_c * w_c) / d.rb_s;
    let mut kinetic = 0.5 * (d.i_c * w_c * w_c + p.j_s * w_s * w_s);
    let mut potential = 0.0;
    let out = model.outputs(0.0, y);
    for i in 0..PLANETS {
        let w_p = (y[DW_P + i] + d.rb_c * w_c) / d.rb_p;
        kinetic += 0.5 * p.j_p * w_p * w_p;
        let g = |x: f64, b: f64| planetary_gear::model::mesh::backlash(x, b);
        potential += 0.5 * p.k_sp * g(out.x_sp[i], p.b_sp).powi(2);
        potential += 0.5 * d.k_rp * g(out.x_rp[i], p.b_rp).powi(2);
    }
    kinetic + potential
}

fn displaced(model: &GearModel) -> State {
    let mut y = model.initial_state(0.0);
    y[W_S] = 3e-4;
    y[W_P] = -2e-4;
    y[W_P + 1] = 1e-4;
    y[DW_P + 2] = 0.3;
    y
}

/// Largest relative energy error over 10⁴ periods of the lowest elastic mode
/// (≈ 447 Hz: 22.4 s), integrated by DP5 at `rtol`.
fn energy_drift(b: f64, rtol: f64) -> f64 {
    let model = GearModel::new(conservative(b), LoadInputs::default()).unwrap();
    let y0 = displaced(&model);
    let e0 = energy(&model, &y0);
    let atol = [1e-13; planetary_gear::model::STATES];
    let mut solver = DormandPrince::new(0.0, y0, Tolerances { rtol, atol }, 2.5e-4);
    let mut worst: f64 = 0.0;
    for k in 1..=224 {
        solver.advance_to(&model, 0.1 * k as f64).unwrap();
        worst = worst.max((energy(&model, solver.state()) / e0 - 1.0).abs());
    }
    worst
}

/// DP5 is not symplectic, so the integrated energy drifts by an amount set by the
/// tolerance; the model conserves energy if that drift vanishes with the tolerance
/// (measured: 2.6e-5 at rtol 1e-9, 4.6e-6 at 1e-10).
#[test]
fn undamped_energy_is_conserved_over_ten_thousand_periods() {
    let (loose, tight) = (energy_drift(0.0, 1e-9), energy_drift(0.0, 1e-10));
    assert!(loose < 1e-4, "relative energy drift {loose:e} at rtol 1e-9");
    assert!(
        tight < loose / 4.0,
        "drift does not vanish with the tolerance: {loose:e} -> {tight:e}"
    );
}

/// With backlash the potential is ½ k g(x)², still conservative. The drift stays at
/// the 1e-5 level (measured 1.3e-5 at rtol 1e-9, 1.1e-5 at 1e-10): at every gap
/// edge the force is only Lipschitz and the embedded error estimate no longer
/// measures the local error, so the drift stops shrinking with the tolerance.
#[test]
fn undamped_energy_with_backlash_is_conserved_to_the_edge_crossing_error() {
    let drift = energy_drift(100e-6, 1e-10);
    assert!(
        drift < 3e-5,
        "relative energy drift {drift:e} at rtol 1e-10"
    );
}

#[test]
fn damped_energy_never_increases() {
    let p = Params {
        zeta: 0.05,
        ..conservative(100e-6)
    };
    let model = GearModel::new(p, LoadInputs::default()).unwrap();
    let mut solver = Rk4::new(0.0, displaced(&model), 2e-5);
    let mut previous = energy(&model, solver.state());
    let first = previous;
    for k in 1..=2000 {
        solver.advance_to(&model, 1e-4 * k as f64).unwrap();
        let e = energy(&model, solver.state());
        // Round-off allowance far below the dissipation per sample.
        assert!(
            e <= previous * (1.0 + 1e-9),
            "energy rose at sample {k}: {previous} -> {e}"
        );
        previous = e;
    }
    assert!(
        previous < 0.01 * first,
        "damping dissipated too little: {first} -> {previous}"
    );
}

#[test]
fn constant_load_settles_to_equal_static_load_sharing() {
    let torque = 500e3;
    let p = Params {
        k_fluct: 0.0,
        e_sp: 0.0,
        e_rp: 0.0,
        ..steady(torque, 1.5)
    };
    let mut sim =
        Simulation::new(p, SolverSettings::default(), LoadInputs::default(), 0.0).unwrap();
    let d = sim.model().derived().clone();
    sim.advance_to(0.5).unwrap();
    let out = sim.outputs();
    let expected = torque / (2.0 * PLANETS as f64 * d.rb_c);
    for i in 0..PLANETS {
        assert!(
            (out.f_sp[i] / expected - 1.0).abs() < 1e-6,
            "F_sp{i} = {}",
            out.f_sp[i]
        );
        assert!(
            (out.f_rp[i] / expected - 1.0).abs() < 1e-6,
            "F_rp{i} = {}",
            out.f_rp[i]
        );
    }
    assert!((out.t_s - torque / d.ratio).abs() < 1e-9 * torque);
    assert!(
        (out.omega_s / (d.ratio * 1.5) - 1.0).abs() < 1e-6,
        "omega_s = {}",
        out.omega_s
    );
    // Torque balance through the meshes: Ts = rbs Σ Fsp.
    let sun_torque: f64 = out.f_sp.iter().sum::<f64>() * d.rb_s;
    assert!((sun_torque / out.t_s - 1.0).abs() < 1e-6);
}

#[test]
fn starting_state_is_the_quasi_static_equilibrium() {
    let model = GearModel::new(
        Params {
            k_fluct: 0.0,
            e_sp: 0.0,
            e_rp: 0.0,
            ..steady(700e3, 2.0)
        },
        LoadInputs::default(),
    )
    .unwrap();
    let y0 = model.initial_state(0.0);
    let dy = planetary_gear::solver::OdeSystem::derivatives(&model, 0.0, &y0);
    for i in OMEGA_DEV..planetary_gear::model::STATES {
        let scale = model.derived().rated_mesh_force / model.params().j_s;
        assert!(dy[i].abs() < 1e-9 * scale, "acceleration {i} = {}", dy[i]);
    }
}

/// Light load and strong excitation near resonance make the teeth separate; inside
/// the gap the elastic force vanishes and only damping acts.
#[test]
fn light_load_and_strong_excitation_make_the_teeth_separate() {
    let omega_n = 3488.5;
    let p = Params {
        e_sp: 80e-6,
        e_rp: 80e-6,
        k_fluct: 0.5,
        ..steady(20e3, 0.9 * omega_n / 99.0)
    };
    let mut sim = Simulation::new(
        p.clone(),
        SolverSettings::default(),
        LoadInputs::default(),
        0.0,
    )
    .unwrap();
    let c_sp = sim.model().derived().c_sp;
    let (mut inside, mut total) = (0, 0);
    for k in 1..=4000 {
        sim.advance_to(2e-5 * k as f64).unwrap();
        let out = sim.outputs();
        total += 1;
        if out.x_sp[0].abs() <= p.b_sp {
            inside += 1;
            let spring = out.f_sp[0] - c_sp * out.dx_sp[0];
            assert!(
                spring.abs() < 1e-6,
                "spring force {spring} N inside the gap"
            );
        }
    }
    assert!(
        inside > total / 50,
        "teeth never separated ({inside} of {total})"
    );
}

/// RK4 at a small step and DP5 at a tight tolerance on a backlash-active case.
///
/// Over 10 ms (≈ 5 mesh periods, several impacts) the two agree to 1e-5 of the
/// rated mesh force. Fixed-step RK4 loses its fourth order at every crossing of a
/// backlash edge (the force is only Lipschitz there), so the bound is set by RK4,
/// and the test also checks that halving its step brings it closer. Over much
/// longer horizons the impacting motion amplifies any difference.
#[test]
fn rk4_and_dormand_prince_agree_on_a_nonlinear_case() {
    let p = Params {
        e_sp: 80e-6,
        e_rp: 80e-6,
        k_fluct: 0.5,
        ..steady(20e3, 0.9 * 3488.5 / 99.0)
    };
    let run = |settings: SolverSettings| {
        let mut sim = Simulation::new(p.clone(), settings, LoadInputs::default(), 0.0).unwrap();
        (1..=100)
            .map(|k| {
                sim.advance_to(1e-4 * k as f64).unwrap();
                let out = sim.outputs();
                [out.f_sp, out.f_rp]
            })
            .collect::<Vec<_>>()
    };
    let rk4 = |h: f64| SolverSettings {
        kind: SolverKind::Rk4,
        rk4_step: h,
        ..SolverSettings::default()
    };
    let reference = run(SolverSettings {
        rtol: 1e-10,
        ..SolverSettings::default()
    });
    let f_ref = Derived::new(&p).unwrap().rated_mesh_force;
    let difference = |run: &[[[f64; PLANETS]; 2]]| {
        let mut worst: f64 = 0.0;
        for (a, b) in run.iter().zip(&reference) {
            for m in 0..2 {
                for i in 0..PLANETS {
                    worst = worst.max((a[m][i] - b[m][i]).abs() / f_ref);
                }
            }
        }
        worst
    };
    let contacts_lost = reference.iter().any(|f| f[0][0].abs() < 0.2 * f_ref);
    assert!(contacts_lost, "the case is meant to be strongly nonlinear");
    let (coarse, fine) = (difference(&run(rk4(4e-6))), difference(&run(rk4(1e-6))));
    assert!(
        fine < coarse,
        "RK4 does not converge to DP5: {coarse:e} -> {fine:e}"
    );
    assert!(
        fine < 1e-5,
        "max force difference {fine:e} of the rated mesh force"
    );
}

/// The default tolerance keeps mesh forces within 0.1 % of the rated static mesh
/// force of a tight-tolerance reference, under the default Weibull wind.
#[test]
fn default_tolerance_is_accurate_to_a_tenth_of_a_percent() {
    let p = Params::default();
    let tight = SolverSettings {
        rtol: 1e-10,
        ..SolverSettings::default()
    };
    let mut a = Simulation::new(
        p.clone(),
        SolverSettings::default(),
        LoadInputs::default(),
        0.0,
    )
    .unwrap();
    let mut b = Simulation::new(p, tight, LoadInputs::default(), 0.0).unwrap();
    let f_ref = a.model().derived().rated_mesh_force;
    let mut worst: f64 = 0.0;
    for k in 1..=10_000 {
        let t = 1e-3 * k as f64;
        a.advance_to(t).unwrap();
        b.advance_to(t).unwrap();
        let (oa, ob) = (a.outputs(), b.outputs());
        for i in 0..PLANETS {
            worst = worst.max((oa.f_sp[i] - ob.f_sp[i]).abs() / f_ref);
            worst = worst.max((oa.f_rp[i] - ob.f_rp[i]).abs() / f_ref);
        }
    }
    assert!(
        worst < 1e-3,
        "max force difference {worst:e} of the rated mesh force"
    );
}

/// Coupled source: with unbalanced torques the whole stage accelerates as one rigid
/// body, `ω̇c = (T_in − i T_gen) / (Ic + Js i² + N Jp (a/rp)²)`, while the meshes keep
/// the static load sharing of the sun torque.
#[test]
fn coupled_source_accelerates_as_a_rigid_body() {
    let p = Params {
        load_source: LoadSource::Coupled,
        k_fluct: 0.0,
        e_sp: 0.0,
        e_rp: 0.0,
        ..Params::default()
    };
    let d = Derived::new(&p).unwrap();
    let (t_in, t_gen, omega0) = (600e3, 90e3, 2.0);
    let inputs = LoadInputs {
        t_in,
        t_gen,
        omega_in: omega0,
        ..LoadInputs::default()
    };
    let mut sim = Simulation::new(p.clone(), SolverSettings::default(), inputs, 0.0).unwrap();
    let n = PLANETS as f64;
    let inertia = d.i_c + p.j_s * d.ratio * d.ratio + n * p.j_p * (d.a / d.r_p).powi(2);
    let acceleration = (t_in - d.ratio * t_gen) / inertia;
    // Let the start-up transient (the static state of T_in, not of the mix) decay.
    sim.advance_to(1.0).unwrap();
    let w1 = sim.outputs().omega_c;
    sim.advance_to(2.0).unwrap();
    let out = sim.outputs();
    let measured = out.omega_c - w1;
    assert!(
        (measured / acceleration - 1.0).abs() < 1e-4,
        "{measured} vs {acceleration} rad/s²"
    );
    assert!((out.omega_c - (omega0 + 2.0 * acceleration)).abs() < 1e-3 * acceleration);
    assert!((out.omega_s / (d.ratio * out.omega_c) - 1.0).abs() < 1e-6);
    // The sun mesh forces carry the sun torque plus the sun's own inertia load.
    let sun_torque = t_gen + p.j_s * d.ratio * acceleration;
    let f_sun = sun_torque / (n * d.rb_s);
    for f in out.f_sp {
        assert!(
            (f / f_sun - 1.0).abs() < 1e-4,
            "F_sp = {f}, expected {f_sun}"
        );
    }
}

/// Coupled source with balanced torques keeps the reference speed. (With stiffness
/// fluctuation and mesh errors the meshes also exchange power with the rigid-body
/// motion: the vibration they dissipate (measured ≈ 1 W for the defaults) is drawn from
/// it, so there the speed slowly falls.)
#[test]
fn coupled_source_with_balanced_torques_keeps_its_speed() {
    let p = Params {
        load_source: LoadSource::Coupled,
        k_fluct: 0.0,
        e_sp: 0.0,
        e_rp: 0.0,
        ..Params::default()
    };
    let d = Derived::new(&p).unwrap();
    let inputs = LoadInputs {
        t_in: 700e3,
        t_gen: 700e3 / d.ratio,
        omega_in: 2.1428,
        ..LoadInputs::default()
    };
    let mut sim = Simulation::new(p, SolverSettings::default(), inputs, 0.0).unwrap();
    sim.advance_to(5.0).unwrap();
    let out = sim.outputs();
    assert!(
        (out.omega_c / 2.1428 - 1.0).abs() < 1e-9,
        "omega_c = {}",
        out.omega_c
    );
}

#[test]
fn tolerances_tighten_only_where_a_mesh_may_be_near_its_gap() {
    use planetary_gear::model::CONTACT_TOLERANCE_SCALE;
    let p = steady(0.0, 2.0);
    let model = GearModel::new(p.clone(), LoadInputs::default()).unwrap();
    // Without load every mesh sits in its backlash.
    assert_eq!(
        model.tolerance_scale(&model.initial_state(0.0)),
        CONTACT_TOLERANCE_SCALE
    );
    // At the rated torque every mesh is loaded far beyond b + 2|E|.
    let d = Derived::new(&p).unwrap();
    let rated = d.rated_mesh_force * 2.0 * PLANETS as f64 * d.rb_c;
    let loaded = GearModel::new(steady(rated, 2.0), LoadInputs::default()).unwrap();
    assert_eq!(loaded.tolerance_scale(&loaded.initial_state(0.0)), 1.0);

    // Every mesh deflected by `s` (δrpi = −wpi = s/2, δspi = wpi − ws = s/2), then
    // one mesh kind moved to its threshold b + 2|E|, either side, either sign.
    let far = 1.2e-3;
    let apart = || {
        let mut y = State::zeros();
        y[W_S] = -far;
        for i in 0..PLANETS {
            y[W_P + i] = -far / 2.0;
        }
        y
    };
    assert_eq!(model.tolerance_scale(&apart()), 1.0);
    let ring = p.b_rp + 2.0 * p.e_rp.abs();
    let sun = p.b_sp + 2.0 * p.e_sp.abs();
    for sign in [1.0, -1.0] {
        for (factor, expected) in [(1.0 - 1e-6, CONTACT_TOLERANCE_SCALE), (1.0 + 1e-6, 1.0)] {
            let mut y = apart();
            y[W_P] = -sign * ring * factor; // ring–planet 1 only (sun–planet 1 stays far)
            assert_eq!(model.tolerance_scale(&y), expected, "ring {sign} {factor}");
            let mut y = apart();
            y[W_S] = -far / 2.0 - sign * sun * factor; // the three sun–planet meshes
            assert_eq!(model.tolerance_scale(&y), expected, "sun {sign} {factor}");
        }
    }
    // Without backlash there is no kink to tighten for.
    let smooth = GearModel::new(
        Params {
            b_sp: 0.0,
            b_rp: 0.0,
            ..p
        },
        LoadInputs::default(),
    )
    .unwrap();
    assert_eq!(smooth.tolerance_scale(&smooth.initial_state(0.0)), 1.0);
}

#[test]
fn mesh_rates_are_the_time_derivatives_of_the_displacements_with_mesh_errors() {
    // x = δ + p − e(Φ), e = E sin(Φ + 2πγ): its rate must be d/dt of x along the
    // flow, the mesh errors' ė = E cos(·) zr Φ̇ included. Sequentially phased tooth
    // numbers (22/38/98, every planet and mesh at its own phase), errors on both
    // meshes, a carrier turning fast (so that ė is as large as the elastic rates),
    // at a displaced state: a central difference along the flow, x(t ± h, y ± h f),
    // against the reported rates.
    let params = Params {
        z_s: 22,
        z_p: 38,
        z_r: 98,
        e_sp: 2e-5,
        e_rp: 3e-5,
        ..steady(7e5, 60.0)
    };
    let inputs = LoadInputs {
        omega_in: params.omega_const,
        ..LoadInputs::default()
    };
    let model = GearModel::new(params, inputs).unwrap();
    let y = displaced(&model);
    let t = 0.0123;
    let f = model.derivatives(t, &y);
    let h = 1e-8;
    let (ahead, behind) = (
        model.outputs(t + h, &(y + f * h)),
        model.outputs(t - h, &(y - f * h)),
    );
    let now = model.outputs(t, &y);
    let error_rate = model.params().e_sp * 98.0 * 60.0; // E zr ωc, the size of ė
    for i in 0..PLANETS {
        for (x_ahead, x_behind, rate) in [
            (ahead.x_sp[i], behind.x_sp[i], now.dx_sp[i]),
            (ahead.x_rp[i], behind.x_rp[i], now.dx_rp[i]),
        ] {
            let difference = (x_ahead - x_behind) / (2.0 * h);
            assert!(
                (difference - rate).abs() < 1e-6 * (rate.abs() + error_rate),
                "planet {i}: d/dt x = {difference}, rate {rate}"
            );
        }
    }
    // The errors' share is not negligible: without ė the rates would differ.
    assert!(error_rate > 0.05 * now.dx_sp.iter().fold(0.0f64, |a, &b| a.max(b.abs())));
}
