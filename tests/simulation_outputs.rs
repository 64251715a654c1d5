//! The outputs a simulation hands on after a step (evaluated with the adaptive
//! solver's last stage) are those of a fresh evaluation at the time, state and
//! inputs it is at, bit for bit — also after inputs are set, a snapshot is restored
//! or the fixed-step solver runs. Where nothing has changed since, the adaptive
//! solver starts the next call from that last stage, with the same bits.

use planetary_gear::load::LoadInputs;
use planetary_gear::model::dynamics::index::OMEGA_DEV;
use planetary_gear::model::{GearModel, LoadSource, Outputs, Params};
use planetary_gear::simulation::{Simulation, SolverKind, SolverSettings};

/// Bit-for-bit equality (the shortest round-trip text of every field, so that
/// `-0.0` and `0.0` differ).
fn same(a: &Outputs, b: &Outputs) -> bool {
    format!("{a:?}") == format!("{b:?}")
}

fn fresh(sim: &Simulation) -> Outputs {
    sim.model().outputs_at(sim.time(), 0.0, sim.state())
}

#[test]
fn outputs_after_steps_equal_a_fresh_evaluation() {
    for kind in [SolverKind::Adaptive, SolverKind::Rk4] {
        let settings = SolverSettings {
            kind,
            ..SolverSettings::default()
        };
        let mut sim =
            Simulation::new(Params::default(), settings, LoadInputs::default(), 0.0).unwrap();
        for k in 1..=200 {
            sim.advance_to(0.01 * k as f64).unwrap();
            assert!(same(&sim.outputs(), &fresh(&sim)), "{kind:?}, step {k}");
        }
    }
}

#[test]
fn outputs_follow_inputs_set_after_a_step() {
    let params = Params {
        load_source: LoadSource::TorqueSpeedInput,
        ..Params::default()
    };
    let inputs = LoadInputs::default();
    let mut sim = Simulation::new(params, SolverSettings::default(), inputs, 0.0).unwrap();
    sim.advance_to(0.01).unwrap();
    let before = sim.outputs();
    assert_eq!(before.t_c, inputs.t_in);
    let changed = LoadInputs {
        t_in: 0.5 * inputs.t_in,
        omega_in: 1.1 * inputs.omega_in,
        ..inputs
    };
    sim.set_inputs(changed);
    let after = sim.outputs();
    assert_eq!(
        after.t_c, changed.t_in,
        "the new torque is an output at once"
    );
    assert_eq!(after.omega_c, changed.omega_in + sim.state()[OMEGA_DEV]);
    assert!(same(&after, &fresh(&sim)));
}

#[test]
fn unchanged_inputs_let_the_next_call_start_from_the_last_stage() {
    // The default source (Weibull wind) does not read the carrier torque input:
    // setting another one changes the inputs but not the dynamics, so it only
    // keeps each call from starting from the last call's last stage.
    let inputs = LoadInputs::default();
    let other = LoadInputs {
        t_in: 0.5 * inputs.t_in,
        ..inputs
    };
    let new =
        || Simulation::new(Params::default(), SolverSettings::default(), inputs, 0.0).unwrap();
    let (mut unchanged, mut alternating) = (new(), new());
    let calls = 300;
    for k in 1..=calls {
        unchanged.set_inputs(inputs);
        alternating.set_inputs(if k % 2 == 0 { inputs } else { other });
        let t = 1e-3 * k as f64;
        unchanged.advance_to(t).unwrap();
        alternating.advance_to(t).unwrap();
        let bits = |sim: &Simulation| sim.state().map(f64::to_bits);
        assert_eq!(bits(&unchanged), bits(&alternating), "call {k}");
        let (outputs, alternating_outputs) = (unchanged.outputs(), alternating.outputs());
        assert_eq!(
            outputs.f_sp.map(f64::to_bits),
            alternating_outputs.f_sp.map(f64::to_bits)
        );
        assert!(same(&outputs, &fresh(&unchanged)), "call {k}");
    }
    let (a, b) = (unchanged.stats(), alternating.stats());
    assert_eq!((a.steps, a.rejected), (b.steps, b.rejected));
    // Every call but the first: one evaluation fewer.
    assert_eq!(b.rhs_calls - a.rhs_calls, calls - 1);
}

#[test]
fn outputs_after_a_restore_are_those_of_the_restored_point() {
    let mut sim = Simulation::new(
        Params::default(),
        SolverSettings::default(),
        LoadInputs::default(),
        0.0,
    )
    .unwrap();
    sim.advance_to(0.05).unwrap();
    let snapshot = sim.snapshot();
    let at_snapshot = sim.outputs();
    sim.advance_to(0.10).unwrap();
    assert!(!same(&sim.outputs(), &at_snapshot));
    sim.restore(&snapshot);
    assert!(same(&sim.outputs(), &at_snapshot));
    assert!(same(&sim.outputs(), &fresh(&sim)));
}

#[test]
fn one_evaluation_gives_both_derivatives_and_outputs() {
    let model = GearModel::new(Params::default(), LoadInputs::default()).unwrap();
    let mut y = model.initial_state(0.0);
    for k in 0..50 {
        let t = 0.37 * k as f64;
        y[2 + k % 4] += 1e-6 * ((k as f64).sin());
        y[7 + k % 4] -= 1e-3 * ((k as f64).cos());
        let (dy, outputs) = model.derivatives_and_outputs_at(t, 0.0, &y);
        let dy_alone = model.derivatives_at(t, 0.0, &y);
        assert!(dy
            .iter()
            .zip(dy_alone.iter())
            .all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(same(&outputs, &model.outputs_at(t, 0.0, &y)));
    }
}

/// The outputs are known finite (so that the FMU's check after a step reads nothing)
/// exactly while the outputs kept by the last step hold: after every adaptive step,
/// not after inputs are set or a snapshot is restored.
#[test]
fn outputs_are_known_finite_while_the_kept_ones_hold() {
    for kind in [
        SolverKind::Adaptive,
        SolverKind::Rk4,
        SolverKind::Rk4Guarded,
    ] {
        let settings = SolverSettings {
            kind,
            ..SolverSettings::default()
        };
        let inputs = LoadInputs::default();
        let mut sim = Simulation::new(Params::default(), settings, inputs, 0.0).unwrap();
        assert!(
            !sim.outputs_known_finite(),
            "{kind:?}: nothing evaluated yet"
        );
        for k in 1..=50 {
            sim.advance_to(0.01 * k as f64).unwrap();
            assert!(fresh(&sim).all_finite());
            // Dormand–Prince evaluates its last stage at the end of the step; RK4's
            // steps end without an evaluation there; the guarded RK4 ends on one of
            // either.
            let known = sim.outputs_known_finite();
            match kind {
                SolverKind::Adaptive => assert!(known, "{kind:?}, step {k}"),
                SolverKind::Rk4 => assert!(!known, "{kind:?}, step {k}"),
                SolverKind::Rk4Guarded => {}
            }
        }
        let snapshot = sim.snapshot();
        sim.advance_to(0.6).unwrap();
        sim.restore(&snapshot);
        assert!(!sim.outputs_known_finite(), "{kind:?}: restored");
        sim.advance_to(0.61).unwrap();
        let known = sim.outputs_known_finite();
        sim.set_inputs(inputs);
        assert_eq!(
            sim.outputs_known_finite(),
            known,
            "{kind:?}: the same inputs set again change nothing"
        );
        sim.set_inputs(LoadInputs {
            t_in: 0.5 * inputs.t_in,
            ..inputs
        });
        assert!(!sim.outputs_known_finite(), "{kind:?}: other inputs set");
    }
}

/// A call that ends on a rejected trial of the step to its target (its budget
/// spent) stays where it was: the outputs that trial's last stage evaluated at the
/// target are not kept, and those handed on are a fresh evaluation's.
#[test]
fn outputs_after_a_rejected_landing_trial_are_those_of_the_point_reached() {
    let params = Params::default();
    let settings = SolverSettings::default();
    let mut sim = Simulation::new(params.clone(), settings, LoadInputs::default(), 0.0).unwrap();
    sim.advance_to(0.5).unwrap();
    assert!(sim.outputs_known_finite(), "kept at the end of a call");
    // The same point with a proposal of 10 ms, some fifty times what the accuracy
    // allows here, and a budget of one trial: the one trial lands on the target, and
    // is rejected.
    let mut snapshot = sim.snapshot();
    snapshot.integrator.h = 0.01;
    let one_trial = SolverSettings {
        max_steps_per_call: 1,
        ..settings
    };
    let mut sim = Simulation::from_snapshot(params, one_trial, &snapshot).unwrap();
    let before = sim.stats();
    assert!(
        sim.advance_to(0.51).is_err(),
        "the budget of one trial is spent"
    );
    let after = sim.stats();
    assert_eq!(
        after.rejected,
        before.rejected + 1,
        "the landing trial is rejected"
    );
    assert_eq!(after.steps, before.steps);
    assert_eq!(sim.time().to_bits(), 0.5f64.to_bits(), "stays where it was");
    assert!(!sim.outputs_known_finite(), "nothing kept");
    assert!(same(&sim.outputs(), &fresh(&sim)));
}

/// `Outputs::all_finite` looks at every field.
#[test]
fn all_finite_outputs_cover_every_field() {
    let setters: [fn(&mut Outputs, f64); 17] = [
        |o, x| o.x_sp[2] = x,
        |o, x| o.x_rp[1] = x,
        |o, x| o.dx_sp[0] = x,
        |o, x| o.dx_rp[2] = x,
        |o, x| o.f_sp[1] = x,
        |o, x| o.f_rp[0] = x,
        |o, x| o.t_c = x,
        |o, x| o.t_s = x,
        |o, x| o.omega_gen = x,
        |o, x| o.omega_c = x,
        |o, x| o.omega_s = x,
        |o, x| o.v = x,
        |o, x| o.f_mesh = x,
        |o, x| o.k_sp1 = x,
        |o, x| o.k_rp1 = x,
        |o, x| o.k_gamma_sp = x,
        |o, x| o.k_gamma_rp = x,
    ];
    assert!(Outputs::default().all_finite());
    for (i, set) in setters.iter().enumerate() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut o = Outputs::default();
            set(&mut o, bad);
            assert!(!o.all_finite(), "field {i} = {bad}");
            set(&mut o, f64::MAX);
            assert!(o.all_finite(), "field {i} = MAX");
        }
    }
}
