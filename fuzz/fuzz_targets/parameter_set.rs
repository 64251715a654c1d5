//! libFuzzer target: arbitrary parameter and input sets, then initialisation and
//! three communication steps.
//!
//! Input: a start time (8 bytes, an `f64`), then records of 9 bytes: a selector and
//! 8 value bytes. The selector picks the variable (modulo the number of parameters
//! and inputs); its top bit replaces the value by one of the extreme values below,
//! chosen by the value's first byte. Reals take the 8 bytes as an `f64`, Integers
//! their first 4 as an `i32`. After the sets the step budget is set to at most
//! `MAX_BUDGET`, initialisation is entered and left, every Real is read and three
//! steps of a step size from the input are taken, with the checks of the crate
//! documentation after every call.

#![no_main]

use libfuzzer_sys::fuzz_target;
use planetary_gear::fmu::variables::vr;
use planetary_gear_fuzz::{parameters, Instance, MAX_BUDGET};

const EXTREMES: [f64; 16] = [
    0.0,
    -0.0,
    f64::MIN_POSITIVE,
    5e-324,
    1e-300,
    1e-12,
    1.0,
    -1.0,
    1e12,
    1e20,
    1e300,
    f64::MAX,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    -1e300,
];

fuzz_target!(|data: &[u8]| {
    let Some((start, records)) = data.split_first_chunk::<8>() else {
        return;
    };
    let params = parameters();
    let fmu = Instance::new();
    let mut step = 0.01;
    for record in records.chunks_exact(9) {
        let selector = record[0];
        let bytes: [u8; 8] = record[1..].try_into().unwrap();
        let value = if selector & 0x80 != 0 {
            EXTREMES[usize::from(bytes[0]) % EXTREMES.len()]
        } else {
            f64::from_le_bytes(bytes)
        };
        let (r, is_real) = params[usize::from(selector & 0x7f) % params.len()];
        if r == vr::integer::MAX_STEPS_PER_CALL {
            continue;
        }
        if is_real {
            fmu.set_real(r, value);
        } else {
            let x = if selector & 0x80 != 0 {
                value as i32
            } else {
                i32::from_le_bytes(bytes[..4].try_into().unwrap())
            };
            fmu.set_integer(r, x);
        }
        step = if value.is_finite() && value > 0.0 { value.min(10.0) } else { step };
    }
    fmu.set_integer(vr::integer::MAX_STEPS_PER_CALL, MAX_BUDGET);
    fmu.setup(f64::from_le_bytes(*start));
    fmu.enter();
    fmu.check_reals();
    fmu.exit();
    fmu.check_reals();
    fmu.steps(step, 3);
});
