//! Shared host code of the libFuzzer targets: instances driven through the FMU's
//! exported C functions (linked from the crate, the same code as the packaged
//! binary), and the checks every target makes after every call.
//!
//! The invariants, checked with `assert!` so that libFuzzer reports a violation as a
//! crash: no call returns fmi2Fatal (no panic is reachable), every fmi2GetReal that
//! returns fmi2OK gives finite values, a state that fmi2DeSerializeFMUstate accepts
//! serializes back to the same bytes. libFuzzer's `-timeout` reports a call that does
//! not return. The targets keep the integrator's step budget at or below
//! [`MAX_BUDGET`] before they step, so that a slow input means unbounded work, not a
//! large budget.

use std::ptr;

use fmi2_export::abi::*;
use planetary_gear::fmu::exports::*;
use planetary_gear::fmu::variables::{vr, Causality, VariableType, GUID, VARIABLES};

/// Largest step budget (`max_steps_per_call`) a target steps with.
pub const MAX_BUDGET: i32 = 100_000;

/// FNV-1a 64, the checksum of the serialized format (written here independently).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// One instance without a logger; freed on drop.
pub struct Instance(pub fmi2Component);

/// Asserts that a call did not return fmi2Fatal and passes its status on.
pub fn checked(status: fmi2Status) -> fmi2Status {
    assert_ne!(status, fmi2Fatal, "a call returned fmi2Fatal");
    status
}

impl Instance {
    pub fn new() -> Instance {
        let guid = std::ffi::CString::new(GUID).unwrap();
        let c = unsafe {
            fmi2Instantiate(
                c"fuzz".as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                ptr::null(),
                fmi2False,
                fmi2False,
            )
        };
        assert!(!c.is_null());
        Instance(c)
    }

    pub fn setup(&self, start: f64) -> fmi2Status {
        checked(unsafe { fmi2SetupExperiment(self.0, fmi2False, 0.0, start, fmi2False, 0.0) })
    }

    pub fn enter(&self) -> fmi2Status {
        checked(unsafe { fmi2EnterInitializationMode(self.0) })
    }

    pub fn exit(&self) -> fmi2Status {
        checked(unsafe { fmi2ExitInitializationMode(self.0) })
    }

    pub fn set_real(&self, r: u32, x: f64) -> fmi2Status {
        checked(unsafe { fmi2SetReal(self.0, &r, 1, &x) })
    }

    pub fn set_integer(&self, r: u32, x: i32) -> fmi2Status {
        checked(unsafe { fmi2SetInteger(self.0, &r, 1, &x) })
    }

    pub fn integer(&self, r: u32) -> Option<i32> {
        let mut x = 0;
        (checked(unsafe { fmi2GetInteger(self.0, &r, 1, &mut x) }) == fmi2OK).then_some(x)
    }

    /// Reads every Real; asserts that an accepted read is finite.
    pub fn check_reals(&self) {
        let refs: Vec<u32> = VARIABLES
            .iter()
            .filter(|v| v.var_type == VariableType::Real)
            .map(|v| v.value_reference)
            .collect();
        let mut values = vec![0.0; refs.len()];
        let s = checked(unsafe { fmi2GetReal(self.0, refs.as_ptr(), refs.len(), values.as_mut_ptr()) });
        if s == fmi2OK {
            assert!(values.iter().all(|x| x.is_finite()), "fmi2GetReal gave {values:?} with fmi2OK");
        }
    }

    pub fn last_successful_time(&self) -> Option<f64> {
        let mut t = 0.0;
        (checked(unsafe { fmi2GetRealStatus(self.0, fmi2LastSuccessfulTime, &mut t) }) == fmi2OK)
            .then_some(t)
    }

    /// `n` steps of `h` from the last successful time while the budget is at most
    /// [`MAX_BUDGET`], reading every Real after each.
    pub fn steps(&self, h: f64, n: usize) {
        if !self
            .integer(vr::integer::MAX_STEPS_PER_CALL)
            .is_some_and(|b| b <= MAX_BUDGET)
        {
            return;
        }
        for _ in 0..n {
            let Some(t) = self.last_successful_time() else {
                return;
            };
            let s = checked(unsafe { fmi2DoStep(self.0, t, h, fmi2True) });
            self.check_reals();
            if s != fmi2OK {
                return;
            }
        }
    }

    /// The serialized form of the instance's current FMU state.
    pub fn serialized(&self) -> Option<Vec<u8>> {
        let mut state: fmi2FMUstate = ptr::null_mut();
        if checked(unsafe { fmi2GetFMUstate(self.0, &mut state) }) != fmi2OK {
            return None;
        }
        let bytes = self.serialize(state);
        checked(unsafe { fmi2FreeFMUstate(self.0, &mut state) });
        bytes
    }

    pub fn serialize(&self, state: fmi2FMUstate) -> Option<Vec<u8>> {
        let mut size = 0;
        if checked(unsafe { fmi2SerializedFMUstateSize(self.0, state, &mut size) }) != fmi2OK {
            return None;
        }
        let mut bytes = vec![0u8; size];
        let s = checked(unsafe {
            fmi2SerializeFMUstate(self.0, state, bytes.as_mut_ptr().cast(), size)
        });
        (s == fmi2OK).then_some(bytes)
    }
}

impl Default for Instance {
    fn default() -> Self {
        Instance::new()
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.0) }
    }
}

/// The parameters a host may set before initialisation: (value reference, is Real).
pub fn parameters() -> Vec<(u32, bool)> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter || v.causality == Causality::Input)
        .map(|v| (v.value_reference, v.var_type == VariableType::Real))
        .collect()
}
