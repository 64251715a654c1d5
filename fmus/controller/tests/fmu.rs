//! The `Controller` FMU through its C functions (the exports of `fmi2-export`, linked
//! in-process): its commands are the model's own `step` results bit for bit over a
//! scripted generator-speed sequence through every region of the torque law; a saved
//! and a serialized FMU state continue identically; parameters outside their
//! declared range, or inconsistent with each other, are refused with the
//! parameter's name.

use companion_controller::fmu::exports::{self, *};
use companion_controller::fmu::{vr, ControllerValues, GUID};
use companion_controller::{Controller, ControllerOutputs, Region};
use fmi2_export::abi::*;

#[path = "../../support/fmu_driver.rs"]
mod fmu_driver;

use fmu_driver::{clear_messages, enter_initialization, now, said, start};

fn instantiate() -> fmi2Component {
    fmu_driver::instantiate(c"controller", "Controller", GUID, fmi2False)
}

/// The four outputs (T_cmd, pitch_cmd, omega_filt, region) as bits.
fn outputs(c: fmi2Component) -> [u64; 4] {
    let refs = [
        vr::real::T_CMD,
        vr::real::PITCH_CMD,
        vr::real::OMEGA_FILT,
        vr::real::REGION,
    ];
    let mut x = [f64::NAN; 4];
    assert_eq!(
        unsafe { fmi2GetReal(c, refs.as_ptr(), 4, x.as_mut_ptr()) },
        fmi2OK
    );
    x.map(f64::to_bits)
}

fn model_outputs(o: ControllerOutputs) -> [u64; 4] {
    [o.torque, o.pitch, o.filtered_speed, o.region.number()].map(f64::to_bits)
}

/// One communication step of `h` with the measured speed `speed`; returns the step
/// the instance took (its times' difference, which the model's `dt` is).
fn step(c: fmi2Component, speed: f64, h: f64) -> f64 {
    let t = now(c);
    unsafe {
        assert_eq!(fmi2SetReal(c, &vr::real::OMEGA_GEN, 1, &speed), fmi2OK);
        assert_eq!(fmi2DoStep(c, t, h, fmi2True), fmi2OK);
    }
    now(c) - t
}

/// The scripted generator speed at `t` \[rad/s\]: from standstill up through every
/// region to 20 % above rated and back down, with a small oscillation on top.
fn speed(t: f64, rated: f64) -> f64 {
    let ramp = if t < 200.0 {
        1.2 * t / 200.0
    } else {
        (1.2 - 0.9 * (t - 200.0) / 150.0).max(0.3)
    };
    rated * ramp + 3.0 * (1.3 * t).sin()
}

const SIZES: [f64; 4] = [0.01, 0.002, 0.05, 0.013];

#[test]
fn the_commands_are_the_model_steps_bit_for_bit() {
    let params = ControllerValues::default().params;
    let rated = params.rated_speed;
    let mut model = Controller::new(params).unwrap();
    let c = instantiate();
    start(c);
    assert_eq!(outputs(c), model_outputs(model.outputs()));
    let mut regions = Vec::new();
    let mut k = 0;
    while now(c) < 400.0 {
        let w = speed(now(c), rated);
        let dt = step(c, w, SIZES[k % SIZES.len()]);
        k += 1;
        let o = model.step(dt, w);
        assert_eq!(outputs(c), model_outputs(o), "t = {}", now(c));
        if !regions.contains(&o.region) {
            regions.push(o.region);
        }
    }
    assert!(k > 20_000);
    for r in [
        Region::One,
        Region::OneHalf,
        Region::Two,
        Region::TwoHalf,
        Region::Three,
    ] {
        assert!(regions.contains(&r), "{r:?} not reached");
    }
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn a_saved_or_serialized_state_continues_identically() {
    let rated = ControllerValues::default().params.rated_speed;
    let c = instantiate();
    start(c);
    let mut k = 0;
    while now(c) < 180.0 {
        step(c, speed(now(c), rated), SIZES[k % SIZES.len()]);
        k += 1;
    }
    // The continuation through region 3 (pitch control active).
    let run = |c: fmi2Component| {
        let mut trace = Vec::new();
        for j in 0..2000 {
            step(c, speed(now(c), rated), SIZES[j % SIZES.len()]);
            trace.push((now(c).to_bits(), outputs(c)));
        }
        trace
    };
    // The other instance starts with other parameters.
    fmu_driver::assert_state_continues_identically(
        c,
        instantiate(),
        |other| {
            enter_initialization(other);
            unsafe {
                assert_eq!(
                    fmi2SetReal(other, &vr::real::PITCH_RATE_MAX, 1, &0.05),
                    fmi2OK
                );
            }
        },
        |_| {},
        run,
    );
}

#[test]
fn parameters_outside_their_ranges_or_inconsistent_are_refused_by_name() {
    let c = instantiate();
    enter_initialization(c);
    unsafe {
        clear_messages();
        // pitch_rate_max declares [0.0001, 1]: refused at once, the value kept.
        assert_eq!(
            fmi2SetReal(c, &vr::real::PITCH_RATE_MAX, 1, &2.0),
            fmi2Error
        );
        assert!(said("pitch_rate_max"));
        let mut kept = f64::NAN;
        assert_eq!(
            fmi2GetReal(c, &vr::real::PITCH_RATE_MAX, 1, &mut kept),
            fmi2OK
        );
        assert_eq!(kept, ControllerValues::default().params.pitch_rate_max);
        // The region-3 switch is 0 or 1.
        assert_eq!(
            fmi2SetInteger(c, &vr::integer::CONSTANT_TORQUE_REGION3, 1, &2),
            fmi2Error
        );
        assert!(said("constant_torque_region3"));
        // In range, but region 2 starting below cut-in: refused when initialisation
        // ends, and corrected.
        clear_messages();
        assert_eq!(fmi2SetReal(c, &vr::real::REGION2_SPEED, 1, &50.0), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Error);
        assert!(said("region2_speed"));
        assert_eq!(fmi2SetReal(c, &vr::real::REGION2_SPEED, 1, &94.0), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.01, fmi2True), fmi2OK);
        fmi2FreeInstance(c);
    }
}
