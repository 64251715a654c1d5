//! The `Rotor` FMU through its C functions (the exports of `fmi2-export`, linked
//! in-process): its outputs are the model's own `step` results bit for bit over a
//! scripted sequence of wind, pitch and shaft torque with mixed step sizes (and the
//! aerodynamic outputs follow a set input at once); a saved and a serialized FMU
//! state continue identically; a parameter outside its declared range is refused with
//! its name and the old value kept.

use companion_rotor::fmu::exports::{self, *};
use companion_rotor::fmu::{vr, RotorValues, GUID};
use companion_rotor::{Rotor, RotorInputs, RotorOutputs};
use fmi2_export::abi::*;

#[path = "../../support/fmu_driver.rs"]
mod fmu_driver;

use fmu_driver::{clear_messages, enter_initialization, now, said, start};

fn instantiate() -> fmi2Component {
    fmu_driver::instantiate(c"rotor", "Rotor", GUID, fmi2False)
}

const OUTPUTS: [u32; 8] = [
    vr::real::OMEGA_R,
    vr::real::T_AERO,
    vr::real::P_AERO,
    vr::real::TSR,
    vr::real::CP,
    vr::real::E_KIN,
    vr::real::E_AERO,
    vr::real::E_SHAFT,
];

/// The eight outputs as bits.
fn outputs(c: fmi2Component) -> [u64; 8] {
    let mut x = [f64::NAN; 8];
    assert_eq!(
        unsafe { fmi2GetReal(c, OUTPUTS.as_ptr(), 8, x.as_mut_ptr()) },
        fmi2OK
    );
    x.map(f64::to_bits)
}

fn model_outputs(o: RotorOutputs) -> [u64; 8] {
    [
        o.omega,
        o.aero_torque,
        o.aero_power,
        o.tip_speed_ratio,
        o.cp,
        o.energy_kinetic,
        o.energy_aero,
        o.energy_shaft,
    ]
    .map(f64::to_bits)
}

/// The rotor speed output.
fn omega(c: fmi2Component) -> f64 {
    let mut w = f64::NAN;
    assert_eq!(
        unsafe { fmi2GetReal(c, &vr::real::OMEGA_R, 1, &mut w) },
        fmi2OK
    );
    w
}

fn set_inputs(c: fmi2Component, u: RotorInputs) {
    let refs = [vr::real::V_WIND, vr::real::PITCH, vr::real::T_SHAFT];
    let x = [u.wind_speed, u.pitch, u.shaft_torque];
    assert_eq!(
        unsafe { fmi2SetReal(c, refs.as_ptr(), 3, x.as_ptr()) },
        fmi2OK
    );
}

/// One communication step of `h` with the inputs `u`; returns the step the instance
/// took (its times' difference, which the model's `dt` is).
fn step(c: fmi2Component, u: RotorInputs, h: f64) -> f64 {
    let t = now(c);
    set_inputs(c, u);
    assert_eq!(unsafe { fmi2DoStep(c, t, h, fmi2True) }, fmi2OK);
    now(c) - t
}

/// The scripted inputs at `t` and rotor speed `omega`: gusty wind between about 6 and
/// 14 m/s, the pitch ramping up to 8° and back, and a shaft torque K ω² (the
/// region-2 law of the Cp surface's optimum, K = ½ρπR⁵ Cp_max/λ_opt³) with a ripple.
fn inputs(t: f64, omega: f64) -> RotorInputs {
    let wind_speed = 10.0 + 3.0 * (0.11 * t).sin() + 1.0 * (0.7 * t).sin();
    let pitch = (8.0_f64.to_radians() * (t / 150.0).min(2.0 - t / 150.0)).max(0.0);
    let shaft_torque = 1.19e5 * omega * omega * (1.0 + 0.1 * (1.9 * t).cos());
    RotorInputs {
        wind_speed,
        pitch,
        shaft_torque,
    }
}

const SIZES: [f64; 4] = [0.01, 0.002, 0.05, 0.013];

#[test]
fn the_outputs_are_the_model_steps_bit_for_bit() {
    let mut model = Rotor::new(RotorValues::default().params).unwrap();
    let c = instantiate();
    start(c);
    model.set_inputs(RotorValues::default().inputs);
    assert_eq!(outputs(c), model_outputs(model.outputs()));
    let mut k = 0;
    let (mut w_min, mut w_max) = (f64::INFINITY, f64::NEG_INFINITY);
    while now(c) < 300.0 {
        let u = inputs(now(c), model.outputs().omega);
        // Direct feedthrough: the aerodynamic outputs follow the inputs at once.
        set_inputs(c, u);
        model.set_inputs(u);
        assert_eq!(outputs(c), model_outputs(model.outputs()), "t = {}", now(c));
        let dt = step(c, u, SIZES[k % SIZES.len()]);
        k += 1;
        model.step(dt);
        let o = model.outputs();
        assert_eq!(outputs(c), model_outputs(o), "t = {}", now(c));
        w_min = w_min.min(o.omega);
        w_max = w_max.max(o.omega);
    }
    assert!(k > 15_000);
    // The sequence moves the rotor (and keeps it turning).
    assert!(w_min > 1.0 && w_max - w_min > 0.3, "{w_min} .. {w_max}");
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn a_saved_or_serialized_state_continues_identically() {
    let c = instantiate();
    start(c);
    let mut k = 0;
    while now(c) < 120.0 {
        step(c, inputs(now(c), omega(c)), SIZES[k % SIZES.len()]);
        k += 1;
    }
    let at_save = outputs(c);
    let run = |c: fmi2Component| {
        let mut trace = Vec::new();
        for j in 0..3000 {
            step(c, inputs(now(c), omega(c)), SIZES[j % SIZES.len()]);
            trace.push((now(c).to_bits(), outputs(c)));
        }
        trace
    };
    // The other instance starts with another inertia and wind.
    fmu_driver::assert_state_continues_identically(
        c,
        instantiate(),
        |other| {
            enter_initialization(other);
            unsafe {
                assert_eq!(fmi2SetReal(other, &vr::real::J_ROTOR, 1, &1.0e6), fmi2OK);
                assert_eq!(fmi2SetReal(other, &vr::real::V_WIND, 1, &5.0), fmi2OK);
            }
        },
        |c| assert_eq!(outputs(c), at_save),
        run,
    );
}

#[test]
fn parameters_outside_their_ranges_are_refused_by_name() {
    let c = instantiate();
    let defaults = RotorValues::default().params;
    enter_initialization(c);
    unsafe {
        clear_messages();
        // J_rotor declares [1, 1e9]: refused at once, the value kept.
        assert_eq!(fmi2SetReal(c, &vr::real::J_ROTOR, 1, &0.5), fmi2Error);
        assert!(said("J_rotor"));
        let mut kept = f64::NAN;
        assert_eq!(fmi2GetReal(c, &vr::real::J_ROTOR, 1, &mut kept), fmi2OK);
        assert_eq!(kept, defaults.inertia);
        // The aerodynamic switch is 0 or 1.
        assert_eq!(fmi2SetInteger(c, &vr::integer::AERO_ON, 1, &2), fmi2Error);
        assert!(said("aero_on"));
        let mut aero = -1;
        assert_eq!(
            fmi2GetInteger(c, &vr::integer::AERO_ON, 1, &mut aero),
            fmi2OK
        );
        assert_eq!(aero, 1);
        // substeps declares [1, 10000].
        clear_messages();
        assert_eq!(fmi2SetInteger(c, &vr::integer::SUBSTEPS, 1, &0), fmi2Error);
        assert!(said("substeps"));
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.01, fmi2True), fmi2OK);
        fmi2FreeInstance(c);
    }
}
