//! The harness of the companions' C-level FMU tests (`fmus/*/tests/fmu.rs`, each
//! includes this file with `#[path]`): an instance made through the exported
//! `fmi2*` functions with a logger that collects the FMU's messages, the instance's
//! time, the start of an experiment, the saving of a serialized FMU state and the
//! check that a saved or serialized state continues identically.
//!
//! The including test names its crate's exports `exports` (`use
//! companion_wind::fmu::exports;`); all companions export the same `fmi2*` symbols
//! through `fmi2_export::export_fmi2!`, so only that path differs.

#![allow(dead_code)]

use std::cell::RefCell;
use std::ffi::{c_char, CStr, CString};
use std::ptr;

use fmi2_export::abi::*;

use super::exports::*;

thread_local! {
    static MESSAGES: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

/// The logger: each message goes to stderr after the instance's label (the
/// component environment) and to [`MESSAGES`].
unsafe extern "C" fn log(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    _status: fmi2Status,
    _category: fmi2String,
    _format: fmi2String,
    message: *const c_char,
) {
    // SAFETY: `instantiate` passes a leaked `&'static str` as the environment.
    let label: &str = unsafe { *env.cast::<&'static str>() };
    let text = unsafe { CStr::from_ptr(message) }.to_string_lossy();
    eprintln!("{label}: {text}");
    MESSAGES.with(|m| m.borrow_mut().push(text.into_owned()));
}

/// Whether a message since the last [`clear_messages`] contains `name`.
pub fn said(name: &str) -> bool {
    MESSAGES.with(|m| m.borrow().iter().any(|s| s.contains(name)))
}

/// Forgets the messages logged so far (on this thread).
pub fn clear_messages() {
    MESSAGES.with(|m| m.borrow_mut().clear());
}

/// A co-simulation instance named `name` of the FMU with `guid`, its log lines on
/// stderr prefixed with `label`.
pub fn instantiate(
    name: &CStr,
    label: &'static str,
    guid: &str,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    type Plain = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        *const c_char,
    );
    let plain: Plain = log;
    // SAFETY: the FMU logs with the format "%s" and one string argument, for which
    // the non-variadic function is ABI-compatible on x86-64 System V.
    let logger: fmi2CallbackLogger = unsafe { std::mem::transmute(plain) };
    let label: &'static mut &'static str = Box::leak(Box::new(label));
    let callbacks = Box::leak(Box::new(fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::from_mut(label).cast(),
    }));
    let guid = CString::new(guid).unwrap();
    let c = unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            callbacks,
            fmi2False,
            logging_on,
        )
    };
    assert!(!c.is_null());
    c
}

/// The instance's time (fmi2LastSuccessfulTime: the steps summed without rounding,
/// then rounded once).
pub fn now(c: fmi2Component) -> f64 {
    let mut t = f64::NAN;
    assert_eq!(
        unsafe { fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut t) },
        fmi2OK
    );
    t
}

/// Sets up an experiment from 0 without tolerance or stop time and enters
/// initialisation mode.
pub fn enter_initialization(c: fmi2Component) {
    unsafe {
        assert_eq!(
            fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            fmi2OK
        );
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
    }
}

/// [`enter_initialization`] and out again with the start values.
pub fn start(c: fmi2Component) {
    enter_initialization(c);
    assert_eq!(unsafe { fmi2ExitInitializationMode(c) }, fmi2OK);
}

/// The instance's FMU state, saved, and serialized.
pub fn serialize(c: fmi2Component) -> (fmi2FMUstate, Vec<u8>) {
    let mut state: fmi2FMUstate = ptr::null_mut();
    let mut size = 0;
    let mut bytes;
    unsafe {
        assert_eq!(fmi2GetFMUstate(c, &mut state), fmi2OK);
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), fmi2OK);
        bytes = vec![0u8; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr().cast(), size),
            fmi2OK
        );
    }
    (state, bytes)
}

/// fmi2DeSerializeFMUstate of `bytes` into `state`.
pub fn deserialize(c: fmi2Component, bytes: &[u8], state: &mut fmi2FMUstate) -> fmi2Status {
    unsafe { fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), state) }
}

/// Saves the FMU state of `c` and checks that `run` continues from it identically:
/// in `c` after fmi2SetFMUstate, and in the instance `other` (in initialization
/// mode; `prepare` sets it up before fmi2ExitInitializationMode) after
/// deserializing the serialized state; `restored` checks each restored instance
/// before it runs. The serialized state with its last byte changed is refused.
/// Frees both instances.
pub fn assert_state_continues_identically<T: PartialEq + std::fmt::Debug>(
    c: fmi2Component,
    other: fmi2Component,
    prepare: impl FnOnce(fmi2Component),
    restored: impl Fn(fmi2Component),
    run: impl Fn(fmi2Component) -> T,
) {
    let t0 = now(c);
    let (mut state, mut bytes) = serialize(c);
    let size = bytes.len();
    let original = run(c);
    // Back to the saved state in the same instance (inputs included).
    unsafe { assert_eq!(fmi2SetFMUstate(c, state), fmi2OK) };
    assert_eq!(now(c), t0);
    restored(c);
    assert_eq!(run(c), original);
    // The serialized state in the other instance.
    prepare(other);
    unsafe {
        assert_eq!(fmi2ExitInitializationMode(other), fmi2OK);
        let mut copy: fmi2FMUstate = ptr::null_mut();
        assert_eq!(deserialize(other, &bytes, &mut copy), fmi2OK);
        assert_eq!(fmi2SetFMUstate(other, copy), fmi2OK);
        assert_eq!(fmi2FreeFMUstate(other, &mut copy), fmi2OK);
    }
    assert_eq!(now(other), t0);
    restored(other);
    assert_eq!(run(other), original);
    unsafe {
        // A mutated state is refused (checksum).
        bytes[size - 1] ^= 1;
        let mut broken: fmi2FMUstate = ptr::null_mut();
        assert_eq!(deserialize(other, &bytes, &mut broken), fmi2Error);
        assert_eq!(fmi2FreeFMUstate(c, &mut state), fmi2OK);
        fmi2FreeInstance(c);
        fmi2FreeInstance(other);
    }
}
