//! libFuzzer target: fmi2DeSerializeFMUstate of arbitrary bytes.
//!
//! Input: one control byte, then the state's bytes. Control bit 0 set: the bytes are
//! a state without its checksum, which the target appends (so that the fuzzer gets
//! past the checksum, as anyone can); bits 1–2 choose the instance's state when it
//! deserializes (instantiated, initialization mode, stepComplete, after a step).
//! An accepted state must serialize back to the same bytes; it is then set with
//! fmi2SetFMUstate, every Real read and, if that was accepted, three steps of 10 ms
//! taken — with the checks of the crate documentation after every call.

#![no_main]

use libfuzzer_sys::fuzz_target;
use fmi2_export::abi::*;
use planetary_gear::fmu::exports::*;
use planetary_gear_fuzz::{checked, fnv1a, Instance};

fuzz_target!(|data: &[u8]| {
    let Some((&control, body)) = data.split_first() else {
        return;
    };
    let mut bytes = body.to_vec();
    if control & 1 == 1 {
        bytes.extend_from_slice(&fnv1a(body).to_le_bytes());
    }
    let fmu = Instance::new();
    let stage = (control >> 1) & 3;
    if stage >= 1 {
        fmu.setup(0.0);
        fmu.enter();
    }
    if stage >= 2 {
        fmu.exit();
    }
    if stage == 3 {
        fmu.steps(0.01, 1);
    }
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    let s = checked(unsafe {
        fmi2DeSerializeFMUstate(fmu.0, bytes.as_ptr().cast(), bytes.len(), &mut state)
    });
    if s != fmi2OK {
        assert!(state.is_null(), "a refused state was allocated");
        return;
    }
    assert_eq!(
        fmu.serialize(state).as_deref(),
        Some(&bytes[..]),
        "an accepted state does not serialize back to its bytes"
    );
    if checked(unsafe { fmi2SetFMUstate(fmu.0, state) }) == fmi2OK {
        fmu.check_reals();
        fmu.steps(0.01, 3);
    }
    checked(unsafe { fmi2FreeFMUstate(fmu.0, &mut state) });
});
