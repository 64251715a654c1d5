//! The simulation hands RK4 and the guarded RK4 the model with the load shared by
//! the stages at one time (`SharingLoad` in `src/simulation.rs`): the same bits as
//! the integrators stepping the bare model, which evaluates the load at every stage,
//! for the Weibull wind, the cyclic load and an input source, over 2 s of 10 ms
//! communication steps.

use planetary_gear::load::LoadInputs;
use planetary_gear::model::{GearModel, LoadSource, Params, State};
use planetary_gear::simulation::{Simulation, SolverKind, SolverSettings};
use planetary_gear::solver::{GuardedRk4, Integrator, Rk4};

fn bits(y: &State) -> Vec<u64> {
    y.iter().map(|x| x.to_bits()).collect()
}

/// The simulation's states after every 10 ms step against those of `bare`, an
/// integrator stepping the model itself.
fn assert_same_bits(
    params: &Params,
    inputs: LoadInputs,
    settings: SolverSettings,
    bare: &mut impl Integrator<11>,
) {
    let model = GearModel::new(params.clone(), inputs).unwrap();
    let mut sim = Simulation::new(params.clone(), settings, inputs, 0.0).unwrap();
    for k in 1..=200 {
        let t = 0.01 * k as f64;
        sim.advance_to(t).unwrap();
        bare.advance_to(&model, t).unwrap();
        assert_eq!(
            bits(sim.state()),
            bits(bare.state()),
            "{:?}, {:?}, t = {t}",
            params.load_source,
            settings.kind
        );
    }
}

#[test]
fn shared_loads_give_the_bits_of_loads_evaluated_at_every_stage() {
    let inputs = LoadInputs {
        t_in: 650e3,
        ..LoadInputs::default()
    };
    for source in [
        LoadSource::WeibullWind,
        LoadSource::Cyclic,
        LoadSource::TorqueInput,
    ] {
        let params = Params {
            load_source: source,
            ..Params::default()
        };
        let model = GearModel::new(params.clone(), inputs).unwrap();
        let y0 = model.initial_state(0.0);
        let rk4 = SolverSettings {
            kind: SolverKind::Rk4,
            rk4_step: 2.5e-4,
            ..SolverSettings::default()
        };
        assert_same_bits(&params, inputs, rk4, &mut Rk4::new(0.0, y0, 2.5e-4));
        // The guarded RK4 with the simulation's tolerances at rtol 1e-4.
        let guarded = SolverSettings {
            kind: SolverKind::Rk4Guarded,
            rtol: 1e-4,
            max_step: 4e-4,
            ..rk4
        };
        let tolerances = Simulation::new(params.clone(), guarded, inputs, 0.0)
            .unwrap()
            .tolerances();
        assert_same_bits(
            &params,
            inputs,
            guarded,
            &mut GuardedRk4::new(0.0, y0, 2.5e-4, tolerances, guarded.max_step),
        );
    }
}
