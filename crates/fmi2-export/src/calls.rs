//! The FMI 2.0 functions, generic over the model: the complete common and
//! Co-Simulation sets (34 functions). [`export_fmi2!`](crate::export_fmi2) exports
//! each for a concrete model as the `#[no_mangle]` C symbol of the same name, and
//! nothing else; their documentation is the contract of those symbols.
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
//! call only. Nothing the FMU returns has to be freed by the host except the instance
//! (with fmi2FreeInstance); an FMU state is the instance's, freed by fmi2FreeFMUstate
//! or with the instance, and known by its handle only ([`crate::state_handles`]).

#![allow(non_snake_case)]

use std::ffi::CStr;
use std::ptr;

use crate::abi::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2False,
    fmi2Integer, fmi2OK, fmi2Real, fmi2Status, fmi2StatusKind, fmi2String, fmi2Type,
    fmi2ValueReference,
};
use crate::boundary::{guard, in_out, input, output, release, target, with_instance, Refusal};
use crate::compact::Compact;
use crate::fmu_state::{deserialize, serialize};
use crate::instantiate::instantiate;
use crate::model::Fmi2Model;
use crate::state_machine::Call;

/// Returns `"default"`, a static string owned by the FMU (never freed).
///
/// # Safety
/// Always safe to call.
pub unsafe fn fmi2GetTypesPlatform() -> *const std::os::raw::c_char {
    guard(ptr::null(), || c"default".as_ptr())
}

/// Returns `"2.0"`, a static string owned by the FMU (never freed).
///
/// # Safety
/// Always safe to call.
pub unsafe fn fmi2GetVersion() -> *const std::os::raw::c_char {
    guard(ptr::null(), || c"2.0".as_ptr())
}

/// Switches the log categories listed in `categories` (all if `nCategories` is 0)
/// on or off. `categories` (borrowed for the call) holds `nCategories`
/// NUL-terminated names; an unknown name is refused with fmi2Error.
///
/// # Safety
/// `c` is a live instance; `categories` is null (only if `nCategories` is 0) or
/// points to `nCategories` valid strings.
pub unsafe fn fmi2SetDebugLogging<M: Fmi2Model>(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    let args = format_args!("loggingOn = {loggingOn}, nCategories = {nCategories}");
    unsafe {
        with_instance::<M>(c, Call::SetDebugLogging, args, |i| {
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
/// `instanceName` is null or white space only, `fmuType` is not fmi2CoSimulation or
/// `fmuGUID` is not this FMU's GUID; a panic inside it is logged too. The returned
/// component is owned by the FMU and released by fmi2FreeInstance.
/// `fmuResourceLocation` and `visible` are not used.
///
/// # Safety
/// The strings are null or NUL-terminated; `functions` is null (no logging) or
/// points to valid callbacks; the logger may be null.
pub unsafe fn fmi2Instantiate<M: Fmi2Model>(
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    guard(ptr::null_mut(), || unsafe {
        instantiate::<M>(
            instanceName,
            fmuType,
            fmuGUID,
            functions,
            loggingOn != fmi2False,
        )
        .map_or(ptr::null_mut(), |b| Box::into_raw(b).cast())
    })
}

/// Releases the instance and everything it owns: strings returned by fmi2GetString
/// and the FMU states not yet freed by fmi2FreeFMUstate become invalid. Null is
/// ignored.
///
/// # Safety
/// `c` is null or a live instance, not used afterwards.
pub unsafe fn fmi2FreeInstance<M: Fmi2Model>(c: fmi2Component) {
    unsafe { release::<M>(c) }
}

/// Sets the start time and, if `stopTimeDefined`, the stop time: a step that would
/// end after it is refused. If `toleranceDefined`, the tolerance goes to the model
/// ([`crate::ValueStore::set_experiment_tolerance`]; fmi2Warning with a logged
/// message if the model takes another value).
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2SetupExperiment<M: Fmi2Model>(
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
    let tolerance = (toleranceDefined != fmi2False).then_some(tolerance);
    unsafe {
        with_instance::<M>(c, Call::SetupExperiment, args, |i| {
            i.setup_experiment(startTime, stop, tolerance)
        })
    }
}

/// Enters initialization mode.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2EnterInitializationMode<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::EnterInitializationMode, format_args!(""), |i| {
            i.enter_initialization_mode()
        })
    }
}

/// Leaves initialization mode and starts the simulation; an invalid parameter set is
/// refused with fmi2Error naming the parameter, its value and the allowed range.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2ExitInitializationMode<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::ExitInitializationMode, format_args!(""), |i| {
            i.exit_initialization_mode()
        })
    }
}

/// Ends the simulation; values can still be read.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2Terminate<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    unsafe { with_instance::<M>(c, Call::Terminate, format_args!(""), |i| i.terminate()) }
}

/// Returns to the state instantiated with the start values.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2Reset<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    unsafe { with_instance::<M>(c, Call::Reset, format_args!(""), |i| i.reset()) }
}

/// Writes the values of the `nvr` Real variables `vr` into `value` (both arrays
/// owned by the host, borrowed for the call), all or none: a refused call leaves
/// `value` as it was (so do the other gets).
///
/// # Safety
/// `c` is a live instance; `vr` and `value` hold `nvr` elements (may be null if
/// `nvr` is 0).
pub unsafe fn fmi2GetReal<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetReal, format_args!("nvr = {nvr}"), |i| {
            i.get_real(input(vr, nvr, "vr")?, output(value, nvr, "value")?)
        })
    }
}

/// Writes the values of the `nvr` Integer (and Enumeration) variables `vr` into
/// `value` (both owned by the host, borrowed for the call).
///
/// # Safety
/// As for [`fmi2GetReal`].
pub unsafe fn fmi2GetInteger<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetInteger, format_args!("nvr = {nvr}"), |i| {
            i.get_integer(input(vr, nvr, "vr")?, output(value, nvr, "value")?)
        })
    }
}

/// Writes the values of the `nvr` Boolean variables `vr` into `value` (both owned by
/// the host, borrowed for the call).
///
/// # Safety
/// As for [`fmi2GetReal`].
pub unsafe fn fmi2GetBoolean<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetBoolean, format_args!("nvr = {nvr}"), |i| {
            i.get_boolean(input(vr, nvr, "vr")?, output(value, nvr, "value")?)
        })
    }
}

/// Writes pointers to the values of the `nvr` String variables `vr` into `value`.
/// The strings are owned by the instance and stay valid until the next
/// fmi2GetString on it or fmi2FreeInstance, whichever comes first; the host must
/// copy them to keep them.
///
/// # Safety
/// As for [`fmi2GetReal`].
pub unsafe fn fmi2GetString<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetString, format_args!("nvr = {nvr}"), |i| {
            i.get_string(input(vr, nvr, "vr")?, output(value, nvr, "value")?)
        })
    }
}

/// Sets the `nvr` Real variables `vr` to `value` (both borrowed for the call; the
/// values are copied). NaN and infinite values are refused, as are parameters after
/// initialization unless they are tunable (a fixed parameter set again to its value is
/// a no-op). Inputs set after initialization act at once on outputs with direct
/// feedthrough and are held over the next fmi2DoStep.
///
/// # Safety
/// `c` is a live instance; `vr` and `value` hold `nvr` elements (may be null if
/// `nvr` is 0).
pub unsafe fn fmi2SetReal<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SetReal, format_args!("nvr = {nvr}"), |i| {
            i.set_real(input(vr, nvr, "vr")?, input(value, nvr, "value")?)
        })
    }
}

/// Sets the `nvr` Integer (and Enumeration) variables `vr` to `value` (both borrowed
/// for the call).
///
/// # Safety
/// As for [`fmi2SetReal`].
pub unsafe fn fmi2SetInteger<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SetInteger, format_args!("nvr = {nvr}"), |i| {
            i.set_integer(input(vr, nvr, "vr")?, input(value, nvr, "value")?)
        })
    }
}

/// Sets the `nvr` Boolean variables `vr` to `value` (both borrowed for the call).
///
/// # Safety
/// As for [`fmi2SetReal`].
pub unsafe fn fmi2SetBoolean<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SetBoolean, format_args!("nvr = {nvr}"), |i| {
            i.set_boolean(input(vr, nvr, "vr")?, input(value, nvr, "value")?)
        })
    }
}

/// Sets the `nvr` String variables `vr` to `value`; the strings are borrowed for
/// the call and copied.
///
/// # Safety
/// As for [`fmi2SetReal`]; every element of `value` is a NUL-terminated string.
pub unsafe fn fmi2SetString<M: Fmi2Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SetString, format_args!("nvr = {nvr}"), |i| {
            i.set_string(input(vr, nvr, "vr")?, input(value, nvr, "value")?)
        })
    }
}

/// Saves the instance's state. If `*FMUstate` is null, a new state is allocated and
/// its handle stored there; otherwise `*FMUstate` must be a live state of this
/// instance, which is overwritten. The state is owned by the instance, which frees
/// it at fmi2FreeFMUstate or, at the latest, at fmi2FreeInstance; the handle is
/// only ever compared, never dereferenced (a handle the instance did not hand out
/// is refused, [`crate::state_handles`]).
///
/// # Safety
/// `c` is a live instance; `FMUstate` is writable.
pub unsafe fn fmi2GetFMUstate<M: Fmi2Model>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetFmuState, format_args!(""), |i| {
            let slot = in_out(FMUstate, "FMUstate")?;
            let state = i.save();
            i.fmu_states.store(slot, state)?;
            Ok(fmi2OK)
        })
    }
}

/// Restores the live state `FMUstate` of this instance (which keeps it).
///
/// # Safety
/// `c` is a live instance (`FMUstate` is not dereferenced).
pub unsafe fn fmi2SetFMUstate<M: Fmi2Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SetFmuState, format_args!(""), |i| {
            i.restore(FMUstate)?;
            Ok(fmi2OK)
        })
    }
}

/// Frees the live state `*FMUstate` of this instance and sets `*FMUstate` to null; a
/// null `*FMUstate` is ignored.
///
/// # Safety
/// `c` is a live instance; `FMUstate` is writable.
pub unsafe fn fmi2FreeFMUstate<M: Fmi2Model>(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::FreeFmuState, format_args!(""), |i| {
            i.fmu_states.free(in_out(FMUstate, "FMUstate")?)?;
            Ok(fmi2OK)
        })
    }
}

/// Writes into `*size` the number of bytes fmi2SerializeFMUstate needs for the live
/// state `FMUstate` of this instance.
///
/// # Safety
/// `c` is a live instance; `size` is writable.
pub unsafe fn fmi2SerializedFMUstateSize<M: Fmi2Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::SerializedFmuStateSize, format_args!(""), |i| {
            let saved = i.fmu_states.get(FMUstate)?;
            let size = target(size, "size")?;
            size.write(serialize(saved).len());
            Ok(fmi2OK)
        })
    }
}

/// Serializes the live state `FMUstate` of this instance into the host's buffer
/// `serializedState` of `size` bytes, which must be exactly the size from
/// fmi2SerializedFMUstateSize.
///
/// # Safety
/// `c` is a live instance; `serializedState` holds `size` writable bytes.
pub unsafe fn fmi2SerializeFMUstate<M: Fmi2Model>(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(
            c,
            Call::SerializeFmuState,
            format_args!("size = {size}"),
            |i| {
                let bytes = serialize(i.fmu_states.get(FMUstate)?);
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
/// `*FMUstate`: into the live state of this instance it names, or a new one if it is
/// null (owned by the instance as fmi2GetFMUstate's). Bytes that are not a complete
/// state of this FMU's format version and GUID are refused with fmi2Error.
///
/// # Safety
/// `c` is a live instance; `serializedState` holds `size` bytes; `FMUstate` is
/// writable.
pub unsafe fn fmi2DeSerializeFMUstate<M: Fmi2Model>(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(
            c,
            Call::DeSerializeFmuState,
            format_args!("size = {size}"),
            |i| {
                let bytes = input(serializedState.cast::<u8>(), size, "serializedState")?;
                let slot = in_out(FMUstate, "FMUstate")?;
                let state = deserialize::<M>(bytes)
                    .map_err(|e| Refusal::error(format!("cannot read the state: {e}")))?;
                i.fmu_states.store(slot, state)?;
                Ok(fmi2OK)
            },
        )
    }
}

/// Not provided (`providesDirectionalDerivative = false`): fmi2Error.
///
/// # Safety
/// `c` is a live instance; the arrays are not accessed.
pub unsafe fn fmi2GetDirectionalDerivative<M: Fmi2Model>(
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
        with_instance::<M>(c, Call::GetDirectionalDerivative, args, |_| {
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
pub unsafe fn fmi2SetRealInputDerivatives<M: Fmi2Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(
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
pub unsafe fn fmi2GetRealOutputDerivatives<M: Fmi2Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(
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
pub unsafe fn fmi2DoStep<M: Fmi2Model>(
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
        with_instance::<M>(c, Call::DoStep, args, |i| {
            i.do_step(currentCommunicationPoint, communicationStepSize)
        })
    }
}

/// There are no asynchronous steps to cancel: refused by the state table (fmi2Error).
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2CancelStep<M: Fmi2Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::CancelStep, format_args!(""), |_| {
            Err(Refusal::error("no asynchronous step is running"))
        })
    }
}

/// No fmi2Status status is available (no asynchronous steps): fmi2Discard, `value`
/// untouched.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2GetStatus<M: Fmi2Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetStatus, format_args!("s = {s}"), |i| {
            i.get_status(s)
        })
    }
}

/// fmi2LastSuccessfulTime: writes the end time of the last successful step (the start
/// time before the first) into `*value`; other kinds: fmi2Discard.
///
/// # Safety
/// `c` is a live instance; `value` is writable.
pub unsafe fn fmi2GetRealStatus<M: Fmi2Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetRealStatus, format_args!("s = {s}"), |i| {
            i.get_real_status(s, target(value, "value")?)
        })
    }
}

/// No Integer status is defined by FMI 2.0: fmi2Discard, `value` untouched.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2GetIntegerStatus<M: Fmi2Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetIntegerStatus, format_args!("s = {s}"), |i| {
            i.get_integer_status(s)
        })
    }
}

/// fmi2Terminated: writes fmi2False (the FMU never asks to end the simulation) into
/// `*value`; other kinds: fmi2Discard.
///
/// # Safety
/// `c` is a live instance; `value` is writable.
pub unsafe fn fmi2GetBooleanStatus<M: Fmi2Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetBooleanStatus, format_args!("s = {s}"), |i| {
            i.get_boolean_status(s, target(value, "value")?)
        })
    }
}

/// No String status is available (fmi2PendingStatus needs asynchronous steps):
/// fmi2Discard, `value` untouched.
///
/// # Safety
/// `c` is a live instance.
pub unsafe fn fmi2GetStringStatus<M: Fmi2Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        with_instance::<M>(c, Call::GetStringStatus, format_args!("s = {s}"), |i| {
            i.get_string_status(s)
        })
    }
}
