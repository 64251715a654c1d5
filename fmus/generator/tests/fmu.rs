//! The `Generator` FMU through its C functions (the exports of `fmi2-export`, linked
//! in-process): its outputs are the model's own `step` results bit for bit over a
//! scripted sequence of generator speed and torque command with mixed step sizes (a
//! set input acts at once on P_elec and P_loss, direct feedthrough of the speed, and
//! on neither T_em nor the energies, which are states); a saved and a serialized FMU
//! state continue identically; a parameter outside its declared range is refused with
//! its name and the old value kept.

use companion_generator::fmu::exports::{self, *};
use companion_generator::fmu::{vr, GeneratorValues, GUID};
use companion_generator::{Generator, GeneratorInputs, GeneratorOutputs};
use fmi2_export::abi::*;

#[path = "../../support/fmu_driver.rs"]
mod fmu_driver;

use fmu_driver::{clear_messages, enter_initialization, now, said, start};

fn instantiate() -> fmi2Component {
    fmu_driver::instantiate(c"generator", "Generator", GUID, fmi2False)
}

const OUTPUTS: [u32; 6] = [
    vr::real::T_EM,
    vr::real::P_ELEC,
    vr::real::P_LOSS,
    vr::real::E_CONV,
    vr::real::E_ELEC,
    vr::real::E_LOSS,
];

/// The six outputs as bits (T_em, P_elec, P_loss, E_conv, E_elec, E_loss).
fn outputs(c: fmi2Component) -> [u64; 6] {
    let mut x = [f64::NAN; 6];
    assert_eq!(
        unsafe { fmi2GetReal(c, OUTPUTS.as_ptr(), 6, x.as_mut_ptr()) },
        fmi2OK
    );
    x.map(f64::to_bits)
}

fn model_outputs(o: GeneratorOutputs) -> [u64; 6] {
    [
        o.torque,
        o.electrical_power,
        o.losses,
        o.energy_converted,
        o.energy_electrical,
        o.energy_losses,
    ]
    .map(f64::to_bits)
}

fn set_inputs(c: fmi2Component, u: GeneratorInputs) {
    let refs = [vr::real::OMEGA_GEN, vr::real::T_CMD];
    let x = [u.omega, u.torque_command];
    assert_eq!(
        unsafe { fmi2SetReal(c, refs.as_ptr(), 2, x.as_ptr()) },
        fmi2OK
    );
}

/// One communication step of `h` with the inputs `u`; returns the step the instance
/// took (its times' difference, which the model's `dt` is).
fn step(c: fmi2Component, u: GeneratorInputs, h: f64) -> f64 {
    let t = now(c);
    set_inputs(c, u);
    assert_eq!(unsafe { fmi2DoStep(c, t, h, fmi2True) }, fmi2OK);
    now(c) - t
}

/// The scripted inputs at `t`: a torque command that steps between 2 and 8 kN·m every
/// 20 s with a slow swing on top, and a generator speed swinging about 150 rad/s with
/// an 8.7 Hz ripple.
fn inputs(t: f64) -> GeneratorInputs {
    let level = if ((t / 20.0) as u64).is_multiple_of(2) {
        8000.0
    } else {
        2000.0
    };
    let torque_command = level + 800.0 * (0.3 * t).sin();
    let omega = 150.0 + 30.0 * (0.05 * t).sin() + 2.0 * (54.7 * t).sin();
    GeneratorInputs {
        omega,
        torque_command,
    }
}

const SIZES: [f64; 4] = [0.01, 0.002, 0.05, 0.013];

#[test]
fn the_outputs_are_the_model_steps_bit_for_bit() {
    let mut model = Generator::new(GeneratorValues::default().params).unwrap();
    let c = instantiate();
    start(c);
    model.set_inputs(GeneratorValues::default().inputs);
    assert_eq!(outputs(c), model_outputs(model.outputs()));
    let mut k = 0;
    let (mut t_min, mut t_max) = (f64::INFINITY, f64::NEG_INFINITY);
    while now(c) < 200.0 {
        let u = inputs(now(c));
        // Setting the inputs changes P_elec and P_loss at once (the speed), not T_em
        // and the energies.
        let before = outputs(c);
        set_inputs(c, u);
        model.set_inputs(u);
        let after = outputs(c);
        assert_eq!(after, model_outputs(model.outputs()), "t = {}", now(c));
        for i in [0, 3, 4, 5] {
            assert_eq!(after[i], before[i], "t = {}", now(c));
        }
        let dt = step(c, u, SIZES[k % SIZES.len()]);
        k += 1;
        model.step(dt);
        let o = model.outputs();
        assert_eq!(outputs(c), model_outputs(o), "t = {}", now(c));
        t_min = t_min.min(o.torque);
        t_max = t_max.max(o.torque);
    }
    assert!(k > 10_000);
    // The sequence moves the torque through both command levels.
    assert!(t_min < 2500.0 && t_max > 7500.0, "{t_min} .. {t_max}");
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn a_saved_or_serialized_state_continues_identically() {
    let c = instantiate();
    start(c);
    let mut k = 0;
    while now(c) < 50.0 {
        step(c, inputs(now(c)), SIZES[k % SIZES.len()]);
        k += 1;
    }
    let at_save = outputs(c);
    let run = |c: fmi2Component| {
        let mut trace = Vec::new();
        for j in 0..3000 {
            step(c, inputs(now(c)), SIZES[j % SIZES.len()]);
            trace.push((now(c).to_bits(), outputs(c)));
        }
        trace
    };
    // The other instance starts with another time constant and torque command.
    fmu_driver::assert_state_continues_identically(
        c,
        instantiate(),
        |other| {
            enter_initialization(other);
            unsafe {
                assert_eq!(fmi2SetReal(other, &vr::real::TAU_CONV, 1, &0.5), fmi2OK);
                assert_eq!(fmi2SetReal(other, &vr::real::T_CMD, 1, &100.0), fmi2OK);
            }
        },
        |c| assert_eq!(outputs(c), at_save),
        run,
    );
}

#[test]
fn parameters_outside_their_ranges_are_refused_by_name() {
    let c = instantiate();
    let defaults = GeneratorValues::default().params;
    enter_initialization(c);
    unsafe {
        clear_messages();
        // tau_conv declares [1e-5, 10]: refused at once, the value kept.
        assert_eq!(fmi2SetReal(c, &vr::real::TAU_CONV, 1, &20.0), fmi2Error);
        assert!(said("tau_conv"));
        let mut kept = f64::NAN;
        assert_eq!(fmi2GetReal(c, &vr::real::TAU_CONV, 1, &mut kept), fmi2OK);
        assert_eq!(kept, defaults.time_constant);
        // efficiency declares [0.5, 1].
        clear_messages();
        assert_eq!(fmi2SetReal(c, &vr::real::EFFICIENCY, 1, &1.2), fmi2Error);
        assert!(said("efficiency"));
        assert_eq!(fmi2GetReal(c, &vr::real::EFFICIENCY, 1, &mut kept), fmi2OK);
        assert_eq!(kept, defaults.efficiency);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.01, fmi2True), fmi2OK);
        fmi2FreeInstance(c);
    }
}
