//! The `Wind` FMU through its C functions (the exports of `fmi2-export`, linked
//! in-process): its output `v` is the model's pure function v(seed, t) at every
//! communication point, bit for bit, whatever the step pattern, and after a
//! serialized FMU state is restored; parameters outside their declared range, or
//! inconsistent with each other, are refused with the parameter's name.

use std::ptr;

use companion_wind::fmu::exports::{self, *};
use companion_wind::fmu::{vr, GUID};
use companion_wind::{WindField, WindParams};
use fmi2_export::abi::*;

#[path = "../../support/fmu_driver.rs"]
mod fmu_driver;

use fmu_driver::{clear_messages, deserialize, enter_initialization, now, said, serialize};

fn instantiate() -> fmi2Component {
    fmu_driver::instantiate(c"wind", "Wind", GUID, fmi2True)
}

fn v(c: fmi2Component) -> f64 {
    let mut x = f64::NAN;
    assert_eq!(unsafe { fmi2GetReal(c, &vr::real::V, 1, &mut x) }, fmi2OK);
    x
}

fn start(c: fmi2Component, seed: i32) {
    enter_initialization(c);
    unsafe {
        assert_eq!(fmi2SetInteger(c, &vr::integer::SEED, 1, &seed), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
    }
}

#[test]
fn the_output_is_the_pure_wind_field_for_any_step_pattern_and_after_a_restore() {
    let params = WindParams {
        seed: 7,
        ..WindParams::default()
    };
    let mut field = WindField::new(params).unwrap();
    // 10 ms steps, and a mixed pattern of 1 ms to 0.37 s steps, to 700 s (two
    // segments of the Weibull means, with the blend between them).
    let fine = instantiate();
    let mixed = instantiate();
    start(fine, 7);
    start(mixed, 7);
    assert_eq!(v(fine).to_bits(), field.speed(0.0).to_bits());
    let (mut t_fine, mut t_mixed, mut k) = (0.0f64, 0.0f64, 0u32);
    let sizes = [0.001, 0.37, 0.05, 0.013];
    let mut compared = 0;
    while t_mixed < 700.0 {
        let h = sizes[k as usize % sizes.len()];
        assert_eq!(unsafe { fmi2DoStep(mixed, t_mixed, h, fmi2True) }, fmi2OK);
        k += 1;
        while t_fine + 0.005 < t_mixed {
            assert_eq!(unsafe { fmi2DoStep(fine, t_fine, 0.01, fmi2True) }, fmi2OK);
            t_fine = now(fine);
            assert_eq!(
                v(fine).to_bits(),
                field.speed(t_fine).to_bits(),
                "t = {t_fine}"
            );
        }
        t_mixed = now(mixed);
        assert_eq!(
            v(mixed).to_bits(),
            field.speed(t_mixed).to_bits(),
            "t = {t_mixed}"
        );
        compared += 1;
    }
    assert!(compared > 3000);
    // A serialized state restored in a new instance continues identically.
    let (_, mut bytes) = serialize(fine);
    let size = bytes.len();
    let other = instantiate();
    start(other, 1);
    unsafe {
        let mut copy: fmi2FMUstate = ptr::null_mut();
        assert_eq!(deserialize(other, &bytes, &mut copy), fmi2OK);
        assert_eq!(fmi2SetFMUstate(other, copy), fmi2OK);
        for _ in 0..100 {
            assert_eq!(fmi2DoStep(fine, t_fine, 0.01, fmi2True), fmi2OK);
            assert_eq!(fmi2DoStep(other, t_fine, 0.01, fmi2True), fmi2OK);
            t_fine = now(fine);
            assert_eq!(v(fine).to_bits(), v(other).to_bits());
        }
        // A mutated state is refused (checksum).
        bytes[size - 1] ^= 1;
        let mut broken: fmi2FMUstate = ptr::null_mut();
        assert_eq!(deserialize(other, &bytes, &mut broken), fmi2Error);
        for c in [fine, mixed, other] {
            fmi2FreeInstance(c);
        }
    }
}

#[test]
fn parameters_outside_their_ranges_or_inconsistent_are_refused_by_name() {
    let c = instantiate();
    enter_initialization(c);
    unsafe {
        clear_messages();
        // I_ref declares [0, 0.5]: refused at once.
        assert_eq!(fmi2SetReal(c, &vr::real::I_REF, 1, &0.9), fmi2Error);
        assert!(said("I_ref"));
        // A mode code outside [0, 2].
        assert_eq!(fmi2SetInteger(c, &vr::integer::MODE, 1, &3), fmi2Error);
        // In range, but not an even number of grid points per segment: refused when
        // initialisation ends, and corrected.
        assert_eq!(fmi2SetReal(c, &vr::real::GRID_STEP, 1, &0.7), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Error);
        assert!(said(
            "grid_step = 0.7 is refused: segment_length / grid_step must be an even whole number"
        ));
        assert_eq!(fmi2SetReal(c, &vr::real::GRID_STEP, 1, &0.1), fmi2OK);
        // Steady mode: the output is the mean, σ = 0.
        assert_eq!(fmi2SetInteger(c, &vr::integer::MODE, 1, &0), fmi2OK);
        assert_eq!(fmi2SetReal(c, &vr::real::V_MEAN, 1, &9.0), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        assert_eq!(fmi2DoStep(c, 0.0, 1.0, fmi2True), fmi2OK);
        assert_eq!(v(c), 9.0);
        let mut sigma = f64::NAN;
        assert_eq!(fmi2GetReal(c, &vr::real::SIGMA, 1, &mut sigma), fmi2OK);
        assert_eq!(sigma, 0.0);
        fmi2FreeInstance(c);
    }
}
