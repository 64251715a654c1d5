//! The outputs a simulation hands on after a step (evaluated with the adaptive
//! solver's last stage) are those of a fresh evaluation at the time, state and
//! inputs it is at, bit for bit — also after inputs are set, a snapshot is restored
//! or the fixed-step solver runs.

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
