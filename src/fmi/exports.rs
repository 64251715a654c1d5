//! The exported FMI 2.0 functions: the complete common and Co-Simulation sets (34
//! symbols) and nothing else.
//!
//! Each function is one line into the boundary ([`with_instance`], or [`guard`] for
//! the calls without an instance), which catches panics, checks the component and
//! the call sequence, and logs. Pointer arguments are checked by the boundary's
//! [`input`] / [`output`] / [`target`] / [`in_out`]: null is refused with fmi2Error
//! unless the matching length is zero.
//!
//! Ownership, for all functions: the component `c` is owned by the FMU, from
//! fmi2Instantiate to fmi2FreeInstance, and the host must not call two functions on
//! the same instance at the same time (different instances may be used from
//! different threads at once). Arrays passed in are borrowed for the duration of the
//! call only. Nothing the FMU returns has to be freed by the host except FMU states
//! (with fmi2FreeFMUstate) and the instance (with fmi2FreeInstance).

#![allow(non_snake_case)]

use std::ffi::CStr;
use std::ptr;

use super::abi::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2False,
    fmi2Integer, fmi2OK, fmi2Real, fmi2Status, fmi2StatusKind, fmi2String, fmi2Type,
    fmi2ValueReference,
};
use super::boundary::{guard, in_out, input, output, target, with_instance, Refusal};
use super::fmu_state::{deserialize, serialize, FmuState};
use super::instance::instantiate;
use super::state_machine::Call;
use super::variables::GUID;
use crate::compact::Compact;

/// Returns `"default"`, a static string owned by the FMU (never freed).
///
/// # Safety
/// Always safe to call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const std::os::raw::c_char {
    guard(ptr::null(), || c"default".as_ptr())
}

/// Returns `"2.0"`, a static string owned by the FMU (never freed).
///
/// # Safety
/// Always safe to call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetVersion() -> *const std::os::raw::c_char {
    guard(ptr::null(), || c"2.0".as_ptr())
}

/// Switches the log categories listed in `categories` (all if `nCategories` is 0)
/// on or off. `categories` (borrowed for the call) holds `nCategories`
/// NUL-terminated names; an unknown name is refused with fmi2Error.
///
/// # Safety
/// `c` is a live instance; `categories` is null (only if `nCategories` is 0) or
/// points to `nCategories` valid strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let args = format_args!("loggingOn = {loggingOn}, nCategories = {nCategories}");
    unsafe {
        with_instance(c, Call::SetDebugLogging, args, |i| {
            let names = input(categories, nCategories, "categories")?;
            let mut list = Vec::with_capacity(names.len());
            for &p in names {
                if p.is_null() {
                    return Err(Refusal::error("a category name is a null pointer"));
                }
                list.push(CStr::from_ptr(p));
            }
            i.set_debug_logging(loggingOn != fmi2False, &list)
        })
    }
}

/// Creates an instance. The strings and `functions` are borrowed for the call only,
/// except the logger callback and `componentEnvironment`, which the FMU keeps and
/// calls until fmi2FreeInstance. Returns null, with the reason logged, if
/// `instanceName` is null, `fmuType` is not fmi2CoSimulation or `fmuGUID` is not this
/// FMU's GUID. The returned component is owned by the FMU and released by
/// fmi2FreeInstance. `fmuResourceLocation` and `visible` are not used.
///
/// # Safety
/// The strings are null or NUL-terminated; `functions` is null (no logging) or
/// points to valid callbacks; the logger may be null.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    guard(ptr::null_mut(), || unsafe {
        instantiate(
            instanceName,
            fmuType,
            fmuGUID,
            functions,
            loggingOn != fmi2False,
        )
        .map_or(ptr::null_mut(), |b| Box::into_raw(b).cast())
    })
}

/// Releases the instance and everything it owns (strings returned by fmi2GetString
/// become invalid; FMU states stay valid and must still be freed, by fmi2FreeFMUstate
/// on another instance of this FMU or before this call). Null is ignored.
///
/// # Safety
/// `c` is null or a live instance, not used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    unsafe { super::boundary::release(c) }
}

/// Sets the start time and, if `stopTimeDefined`, the stop time: a step that would
/// end after it is refused. The tolerance is not used (see parameter `rtol`).
///
/// # Safety
/// `c` is a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    toleranceDefined: fmi2Boolean,
    tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    let args = format_args!(
        "toleranceDefined = {toleranceDefined}, tolerance = {}, startTime = {}, \
         stopTimeDefined = {stopTimeDefined}, stopTime = {}",
        Compact(tolerance),
        Compact(startTime),
        Compact(stopTime)
    );
    let stop = (stopTimeDefined != fmi2False).then_some(stopTime);
    unsafe {
        with_instance(c, Call::SetupExperiment, args, |i| {
            i.setup_experiment(startTime, stop)
        })
    }
}

/// Enters initialization mode.
///
/// # Safety
/// `c` is a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance(c, Call::EnterInitializationMode, format_args!(""), |i| {
            i.enter_initialization_mode()
        })
    }
}

/// Leaves initialization mode and starts the simulation; an invalid parameter set is
/// refused with fmi2Error naming the parameter, its value and the allowed range.
///
/// # Safety
/// `c` is a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance(c, Call::ExitInitializationMode, format_args!(""), |i| {
            i.exit_initialization_mode()
        })
    }
}

/// Ends the simulation; values can still be read.
///
/// # Safety
/// `c` is a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    unsafe { with_instance(c, Call::Terminate, format_args!(""), |i| i.terminate()) }
}

/// Returns to the state instantiated with the start values.
///
/// # Safety
/// `c` is a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    unsafe { with_instance(c, Call::Reset, format_args!(""), |i| i.reset()) }
}

/// Writes the values of the `nvr` Real variables `vr` into `value` (both arrays
/// owned by the host, borrowed for the call).
///
/// # Safety
/// `c` is a live instance; `vr` and `value` hold `nvr` elements (may be null if
/// `nvr` is 0).
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::GetReal, format_args!("nvr = {nvr}"), |i| {
            i.get_real(input(vr, nvr, "vr")?, output(value, nvr, "value")?)
        })
    }
}

/// Writes the values of the `nvr` Integer (and Enumeration) variables `vr` into
/// `value` (both owned by the host, borrowed for the call).
///
/// # Safety
/// As for [`fmi2GetReal`].
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::GetInteger, format_args!("nvr = {nvr}"), |i| {
            i.get_integer(input(vr, nvr, "vr")?, output(value, nvr, "value")?)
        })
    }
}

/// Writes the values of the `nvr` Boolean variables `vr` into `value` (both owned by
/// the host, borrowed for the call). The FMU has no Boolean variables: only
/// `nvr = 0` succeeds.
///
/// # Safety
/// As for [`fmi2GetReal`].
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::GetBoolean, format_args!("nvr = {nvr}"), |i| {
            i.get_boolean(input(vr, nvr, "vr")?, output(value, nvr, "value")?)
        })
    }
}

/// Writes pointers to the values of the `nvr` String variables `vr` into `value`.
/// The strings are owned by the instance and stay valid until the next
/// fmi2GetString on it or fmi2FreeInstance, whichever comes first; the host must
/// copy them to keep them. The FMU has no String variables: only `nvr = 0` succeeds.
///
/// # Safety
/// As for [`fmi2GetReal`].
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::GetString, format_args!("nvr = {nvr}"), |i| {
            i.get_string(input(vr, nvr, "vr")?, output(value, nvr, "value")?)
        })
    }
}

/// Sets the `nvr` Real variables `vr` to `value` (both borrowed for the call; the
/// values are copied). NaN and infinite values are refused, as are parameters after
/// initialization (all parameters are fixed). Inputs set after initialization act
/// from the next fmi2DoStep.
///
/// # Safety
/// `c` is a live instance; `vr` and `value` hold `nvr` elements (may be null if
/// `nvr` is 0).
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::SetReal, format_args!("nvr = {nvr}"), |i| {
            i.set_real(input(vr, nvr, "vr")?, input(value, nvr, "value")?)
        })
    }
}

/// Sets the `nvr` Integer (and Enumeration) variables `vr` to `value` (both borrowed
/// for the call).
///
/// # Safety
/// As for [`fmi2SetReal`].
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::SetInteger, format_args!("nvr = {nvr}"), |i| {
            i.set_integer(input(vr, nvr, "vr")?, input(value, nvr, "value")?)
        })
    }
}

/// Sets the `nvr` Boolean variables `vr` to `value` (both borrowed for the call).
///
/// # Safety
/// As for [`fmi2SetReal`].
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::SetBoolean, format_args!("nvr = {nvr}"), |i| {
            i.set_boolean(input(vr, nvr, "vr")?, input(value, nvr, "value")?)
        })
    }
}

/// Sets the `nvr` String variables `vr` to `value`; the strings are borrowed for
/// the call and copied.
///
/// # Safety
/// As for [`fmi2SetReal`]; every element of `value` is a NUL-terminated string.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::SetString, format_args!("nvr = {nvr}"), |i| {
            i.set_string(input(vr, nvr, "vr")?, input(value, nvr, "value")?)
        })
    }
}

/// Saves the instance's state. If `*FMUstate` is null, a new state is allocated and
/// stored there; otherwise `*FMUstate` must be a state from this FMU, which is
/// overwritten. The state is owned by the host until fmi2FreeFMUstate.
///
/// # Safety
/// `c` is a live instance; `FMUstate` points to null or to a live FMU state.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::GetFmuState, format_args!(""), |i| {
            store(in_out(FMUstate, "FMUstate")?, i.save());
            Ok(fmi2OK)
        })
    }
}

/// Stores `state` in the slot `slot`: into the state it points to, or a new one.
///
/// # Safety
/// `*slot` is null or a live FMU state.
unsafe fn store(slot: &mut fmi2FMUstate, state: FmuState) {
    match unsafe { slot.cast::<FmuState>().as_mut() } {
        Some(existing) => *existing = state,
        None => *slot = Box::into_raw(Box::new(state)).cast(),
    }
}

/// Restores the state `FMUstate` (borrowed for the call; still owned by the host).
///
/// # Safety
/// `c` is a live instance; `FMUstate` is a live FMU state of this FMU.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    unsafe {
        with_instance(c, Call::SetFmuState, format_args!(""), |i| {
            let saved = FMUstate
                .cast::<FmuState>()
                .as_ref()
                .ok_or_else(|| Refusal::error("FMUstate is a null pointer"))?;
            i.restore(saved)?;
            Ok(fmi2OK)
        })
    }
}

/// Frees the state `*FMUstate` and sets `*FMUstate` to null; a null `*FMUstate` is
/// ignored.
///
/// # Safety
/// `c` is a live instance; `FMUstate` points to null or to a live FMU state, which
/// must not be used afterwards.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::FreeFmuState, format_args!(""), |_| {
            let slot = in_out(FMUstate, "FMUstate")?;
            if !slot.is_null() {
                drop(Box::from_raw(slot.cast::<FmuState>()));
                *slot = ptr::null_mut();
            }
            Ok(fmi2OK)
        })
    }
}

/// Writes into `*size` the number of bytes fmi2SerializeFMUstate needs for
/// `FMUstate` (borrowed).
///
/// # Safety
/// `c` is a live instance; `FMUstate` is a live FMU state; `size` is writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::SerializedFmuStateSize, format_args!(""), |_| {
            let saved = FMUstate
                .cast::<FmuState>()
                .as_ref()
                .ok_or_else(|| Refusal::error("FMUstate is a null pointer"))?;
            let size = target(size, "size")?;
            size.write(serialize(saved, GUID).len());
            Ok(fmi2OK)
        })
    }
}

/// Serializes `FMUstate` (borrowed) into the host's buffer `serializedState` of
/// `size` bytes, which must be exactly the size from fmi2SerializedFMUstateSize.
///
/// # Safety
/// `c` is a live instance; `FMUstate` is a live FMU state; `serializedState` holds
/// `size` writable bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::SerializeFmuState,
            format_args!("size = {size}"),
            |_| {
                let saved = FMUstate
                    .cast::<FmuState>()
                    .as_ref()
                    .ok_or_else(|| Refusal::error("FMUstate is a null pointer"))?;
                let bytes = serialize(saved, GUID);
                if size != bytes.len() {
                    return Err(Refusal::error(format!(
                        "size = {size}, but the state takes {} bytes (fmi2SerializedFMUstateSize)",
                        bytes.len()
                    )));
                }
                let out = output(serializedState.cast::<u8>(), size, "serializedState")?;
                for (slot, &b) in out.iter_mut().zip(&bytes) {
                    slot.write(b);
                }
                Ok(fmi2OK)
            },
        )
    }
}

/// Reads a state from the `size` bytes `serializedState` (borrowed) into
/// `*FMUstate`: into the state it points to, or a new one if it is null (owned by the
/// host until fmi2FreeFMUstate). Bytes that are not a complete state of this FMU's
/// format version and GUID are refused with fmi2Error.
///
/// # Safety
/// `c` is a live instance; `serializedState` holds `size` bytes; `FMUstate` points
/// to null or to a live FMU state.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::DeSerializeFmuState,
            format_args!("size = {size}"),
            |_| {
                let bytes = input(serializedState.cast::<u8>(), size, "serializedState")?;
                let state = deserialize(bytes, GUID)
                    .map_err(|e| Refusal::error(format!("cannot read the state: {e}")))?;
                store(in_out(FMUstate, "FMUstate")?, state);
                Ok(fmi2OK)
            },
        )
    }
}

/// Not provided (`providesDirectionalDerivative = false`): fmi2Error.
///
/// # Safety
/// `c` is a live instance; the arrays are not accessed.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    let args = format_args!("nUnknown = {nUnknown}, nKnown = {nKnown}");
    unsafe {
        with_instance(c, Call::GetDirectionalDerivative, args, |_| {
            Err(Refusal::error(
                "not provided by this FMU (providesDirectionalDerivative = false)",
            ))
        })
    }
}

/// Not supported (`canInterpolateInputs = false`): fmi2Error.
///
/// # Safety
/// `c` is a live instance; the arrays are not accessed.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::SetRealInputDerivatives,
            format_args!("nvr = {nvr}"),
            |_| {
                Err(Refusal::error(
                    "inputs are held constant over a step (canInterpolateInputs = false)",
                ))
            },
        )
    }
}

/// Not supported (`maxOutputDerivativeOrder = 0`): fmi2Error.
///
/// # Safety
/// `c` is a live instance; the arrays are not accessed.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance(
            c,
            Call::GetRealOutputDerivatives,
            format_args!("nvr = {nvr}"),
            |_| {
                Err(Refusal::error(
                    "output derivatives are not provided (maxOutputDerivativeOrder = 0)",
                ))
            },
        )
    }
}

/// Advances from `currentCommunicationPoint` (which must be the instance's time,
/// within round-off) by `communicationStepSize` (> 0). Synchronous: never returns
/// fmi2Pending. `noSetFMUStatePriorToCurrentPoint` is not used.
///
/// # Safety
/// `c` is a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    let args = format_args!(
        "currentCommunicationPoint = {}, communicationStepSize = {}, \
         noSetFMUStatePriorToCurrentPoint = {noSetFMUStatePriorToCurrentPoint}",
        Compact(currentCommunicationPoint),
        Compact(communicationStepSize)
    );
    unsafe {
        with_instance(c, Call::DoStep, args, |i| {
            i.do_step(currentCommunicationPoint, communicationStepSize)
        })
    }
}

/// There are no asynchronous steps to cancel: refused by the state table (fmi2Error).
///
/// # Safety
/// `c` is a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance(c, Call::CancelStep, format_args!(""), |_| {
            Err(Refusal::error("no asynchronous step is running"))
        })
    }
}

/// No fmi2Status status is available (no asynchronous steps): fmi2Discard, `value`
/// untouched.
///
/// # Safety
/// `c` is a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::GetStatus, format_args!("s = {s}"), |i| {
            i.get_status(s)
        })
    }
}

/// fmi2LastSuccessfulTime: writes the end time of the last successful step (the start
/// time before the first) into `*value`; other kinds: fmi2Discard.
///
/// # Safety
/// `c` is a live instance; `value` is writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::GetRealStatus, format_args!("s = {s}"), |i| {
            i.get_real_status(s, target(value, "value")?)
        })
    }
}

/// No Integer status is defined by FMI 2.0: fmi2Discard, `value` untouched.
///
/// # Safety
/// `c` is a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::GetIntegerStatus, format_args!("s = {s}"), |i| {
            i.get_integer_status(s)
        })
    }
}

/// fmi2Terminated: writes fmi2False (the FMU never asks to end the simulation) into
/// `*value`; other kinds: fmi2Discard.
///
/// # Safety
/// `c` is a live instance; `value` is writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::GetBooleanStatus, format_args!("s = {s}"), |i| {
            i.get_boolean_status(s, target(value, "value")?)
        })
    }
}

/// No String status is available (fmi2PendingStatus needs asynchronous steps):
/// fmi2Discard, `value` untouched.
///
/// # Safety
/// `c` is a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance(c, Call::GetStringStatus, format_args!("s = {s}"), |i| {
            i.get_string_status(s)
        })
    }
}

/// Compile-time check of every export against the bindgen types of `fmi-sys`
/// (generated from the standard's headers); see [`super::abi`] for why the library
/// itself does not link `fmi-sys`.
#[cfg(test)]
mod signatures {
    use super::*;
    use fmi_sys::fmi2 as sys;
    use std::mem::{align_of, offset_of, size_of};

    const _: sys::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
    const _: sys::fmi2GetVersionTYPE = Some(fmi2GetVersion);
    const _: sys::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
    const _: sys::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
    const _: sys::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
    const _: sys::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
    const _: sys::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
    const _: sys::fmi2TerminateTYPE = Some(fmi2Terminate);
    const _: sys::fmi2ResetTYPE = Some(fmi2Reset);
    const _: sys::fmi2GetRealTYPE = Some(fmi2GetReal);
    const _: sys::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
    const _: sys::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
    const _: sys::fmi2GetStringTYPE = Some(fmi2GetString);
    const _: sys::fmi2SetRealTYPE = Some(fmi2SetReal);
    const _: sys::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
    const _: sys::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
    const _: sys::fmi2SetStringTYPE = Some(fmi2SetString);
    const _: sys::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
    const _: sys::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
    const _: sys::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
    const _: sys::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
    const _: sys::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
    const _: sys::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
    const _: sys::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
    const _: sys::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
    const _: sys::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
    const _: sys::fmi2DoStepTYPE = Some(fmi2DoStep);
    const _: sys::fmi2CancelStepTYPE = Some(fmi2CancelStep);
    const _: sys::fmi2GetStatusTYPE = Some(fmi2GetStatus);
    const _: sys::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
    const _: sys::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
    const _: sys::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
    const _: sys::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);

    // fmi2Instantiate differs from `sys::fmi2InstantiateTYPE` only in the nominal type
    // of the callback struct, whose layout is checked field by field below.
    const _: unsafe extern "C" fn(
        sys::fmi2String,
        sys::fmi2Type,
        sys::fmi2String,
        sys::fmi2String,
        *const fmi2CallbackFunctions,
        sys::fmi2Boolean,
        sys::fmi2Boolean,
    ) -> sys::fmi2Component = fmi2Instantiate;
    type Ours = fmi2CallbackFunctions;
    type Theirs = sys::fmi2CallbackFunctions;
    const _: () = assert!(size_of::<Ours>() == size_of::<Theirs>());
    const _: () = assert!(align_of::<Ours>() == align_of::<Theirs>());
    const _: () = assert!(offset_of!(Ours, logger) == offset_of!(Theirs, logger));
    const _: () = assert!(offset_of!(Ours, allocateMemory) == offset_of!(Theirs, allocateMemory));
    const _: () = assert!(offset_of!(Ours, freeMemory) == offset_of!(Theirs, freeMemory));
    const _: () = assert!(offset_of!(Ours, stepFinished) == offset_of!(Theirs, stepFinished));
    const _: () =
        assert!(offset_of!(Ours, componentEnvironment) == offset_of!(Theirs, componentEnvironment));
    // The field types, through the aliases they are declared with.
    const _: fn(
        Ours,
    ) -> (
        sys::fmi2CallbackLogger,
        sys::fmi2CallbackAllocateMemory,
        sys::fmi2CallbackFreeMemory,
        sys::fmi2StepFinished,
        sys::fmi2ComponentEnvironment,
    ) = |f| {
        (
            f.logger,
            f.allocateMemory,
            f.freeMemory,
            f.stepFinished,
            f.componentEnvironment,
        )
    };
    // The enumeration values.
    const _: () = assert!(
        crate::fmi::abi::fmi2OK == sys::fmi2Status_fmi2OK
            && crate::fmi::abi::fmi2Warning == sys::fmi2Status_fmi2Warning
            && crate::fmi::abi::fmi2Discard == sys::fmi2Status_fmi2Discard
            && crate::fmi::abi::fmi2Error == sys::fmi2Status_fmi2Error
            && crate::fmi::abi::fmi2Fatal == sys::fmi2Status_fmi2Fatal
            && crate::fmi::abi::fmi2CoSimulation == sys::fmi2Type_fmi2CoSimulation
            && crate::fmi::abi::fmi2ModelExchange == sys::fmi2Type_fmi2ModelExchange
            && crate::fmi::abi::fmi2DoStepStatus == sys::fmi2StatusKind_fmi2DoStepStatus
            && crate::fmi::abi::fmi2PendingStatus == sys::fmi2StatusKind_fmi2PendingStatus
            && crate::fmi::abi::fmi2LastSuccessfulTime
                == sys::fmi2StatusKind_fmi2LastSuccessfulTime
            && crate::fmi::abi::fmi2Terminated == sys::fmi2StatusKind_fmi2Terminated
    );
}
