//! The one boundary between the C caller and Rust.
//!
//! Every exported function reaches its instance through [`with_instance`], which
//! 1. refuses a null component with fmi2Error (nothing can be logged without an
//!    instance);
//! 2. runs everything else inside `std::panic::catch_unwind`: a panic never unwinds
//!    into the host, it becomes fmi2Fatal with a logged message, and the instance is
//!    marked fatal so that every later call but fmi2FreeInstance is refused;
//! 3. checks the call against the state table ([`Call::is_allowed_in`]); an illegal
//!    call returns fmi2Error and logs "fmi2Xxx: illegal call sequence in state yyy";
//! 4. logs the call with its arguments (category logCalls);
//! 5. logs the reason of a refused call (a [`Refusal`]). A *rejected* call (an
//!    illegal call sequence, a bad argument or value, an invalid parameter set at the
//!    exit from initialisation) returns fmi2Error and changes nothing, so the host
//!    loses nothing and may correct the call. A *failed* call (the integration of a
//!    step failed) puts the instance in the standard's state error, where only
//!    fmi2GetXxx, fmi2SetFMUstate, fmi2Reset and fmi2FreeInstance remain; a step
//!    that spent its budget of integrator steps returns fmi2Discard and puts it in
//!    the state stepFailed at the time reached (fmi2LastSuccessfulTime); one that
//!    returned fmi2Fatal is in the state fatal.
//!
//! Calls without an instance use [`guard`]. Array and pointer arguments are turned
//! into slices and references by [`input`], [`output`] and [`target`], which refuse
//! null (when the length is not zero) and misaligned pointers.
//!
//! The panic boundary is the last line of defence, not a way of refusing input: every
//! value, call sequence and FMU state is validated before it is used, and the fuzzer
//! of each FMU should check that no panic (no fmi2Fatal) is reachable. Should one
//! still happen, it is reported by the process's panic hook too (a backtrace on
//! stderr by default); the FMU installs no hook of its own, as that would be
//! process-global. With `RUST_BACKTRACE=1` the standard library then also keeps its
//! symbolication cache (tens of MB) for the life of the host process.

use std::any::Any;
use std::fmt;
use std::mem::MaybeUninit;
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::abi::{fmi2Component, fmi2Discard, fmi2Error, fmi2Fatal, fmi2OK, fmi2Status};
use crate::instance::Instance;
use crate::logger::Category;
use crate::model::Fmi2Model;
use crate::state_machine::{Call, State};

/// Why a call did not succeed: the status it returns and the reason, which the
/// boundary logs prefixed with the function's name.
#[derive(Clone, Debug, PartialEq)]
pub struct Refusal {
    pub status: fmi2Status,
    pub message: String,
    /// The state the instance enters: `None` for a rejection (nothing changes),
    /// error for a failed step, stepFailed for a step ended early with fmi2Discard.
    pub enters: Option<State>,
}

impl Refusal {
    /// A call rejected with fmi2Error; the instance is left as it was.
    pub fn error(message: impl Into<String>) -> Refusal {
        Refusal {
            status: fmi2Error,
            message: message.into(),
            enters: None,
        }
    }

    /// A call that failed with fmi2Error; the instance enters the state error.
    pub fn failure(message: impl Into<String>) -> Refusal {
        Refusal {
            enters: Some(State::Error),
            ..Refusal::error(message)
        }
    }

    /// A call answered with fmi2Discard (the status information is not available).
    pub fn discard(message: impl Into<String>) -> Refusal {
        Refusal {
            status: fmi2Discard,
            message: message.into(),
            enters: None,
        }
    }

    /// A communication step that ended early with fmi2Discard: the instance keeps
    /// the time it reached and enters the state stepFailed.
    pub fn step_discarded(message: impl Into<String>) -> Refusal {
        Refusal {
            enters: Some(State::StepFailed),
            ..Refusal::discard(message)
        }
    }
}

/// What the body of a call returns: the status of a successful call or the refusal.
pub type Outcome = Result<fmi2Status, Refusal>;

/// Runs `f`, a call without an instance; a panic returns `fallback`.
pub fn guard<R>(fallback: R, f: impl FnOnce() -> R) -> R {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(fallback)
}

/// Runs `body` for the instance `c` as the call `call` with arguments `args` (for the
/// log), following the numbered steps of the module documentation.
///
/// # Safety
/// `c` is null or a pointer returned by `fmi2Instantiate` and not yet passed to
/// `fmi2FreeInstance`, and no other call on the same instance runs at the same time
/// (FMI 2.0 §2.1.5: calls on one instance are serialised by the host).
pub unsafe fn with_instance<M: Fmi2Model>(
    c: fmi2Component,
    call: Call,
    args: fmt::Arguments<'_>,
    body: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Error;
    }
    // SAFETY: by the contract above, `c` is a live instance used by this call only.
    let instance = unsafe { &mut *c.cast::<Instance<M>>() };
    match catch_unwind(AssertUnwindSafe(|| run(instance, call, args, body))) {
        Ok(status) => status,
        Err(payload) => {
            instance.state = State::Fatal;
            let message = format!(
                "{}: internal error, the instance is unusable: {}",
                call.name(),
                panic_message(payload.as_ref())
            );
            // A panicking logger must not escape either.
            let _ = catch_unwind(AssertUnwindSafe(|| {
                instance
                    .logger
                    .log(fmi2Fatal, Category::StatusFatal, &message)
            }));
            fmi2Fatal
        }
    }
}

fn run<M: Fmi2Model>(
    instance: &mut Instance<M>,
    call: Call,
    args: fmt::Arguments<'_>,
    body: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    if instance.logger.is_enabled(Category::Calls) {
        log_call(instance, call, args);
    }
    let outcome = if call.is_allowed_in(instance.state) {
        body(instance)
    } else {
        Err(illegal(instance.state))
    };
    match outcome {
        Ok(status) => status,
        Err(refusal) => refused(instance, call, refusal),
    }
}

// The logging and refusal paths below are out of line (`#[cold]`): the path of an
// accepted call then holds none of their formatting code (`docs/DECISIONS.md`,
// "What the FMI overhead at 1 ms steps is").

/// Logs the call with its arguments (category logCalls).
#[cold]
#[inline(never)]
fn log_call<M: Fmi2Model>(instance: &Instance<M>, call: Call, args: fmt::Arguments<'_>) {
    let message = format!("{}({args})", call.name());
    instance.logger.log(fmi2OK, Category::Calls, &message);
}

/// The refusal of a call the state table does not allow in `state`.
#[cold]
#[inline(never)]
fn illegal(state: State) -> Refusal {
    Refusal::error(format!("illegal call sequence in state {state}"))
}

/// Logs the reason of a refused call, moves the instance to the state the refusal
/// enters, and returns its status.
#[cold]
#[inline(never)]
fn refused<M: Fmi2Model>(instance: &mut Instance<M>, call: Call, refusal: Refusal) -> fmi2Status {
    let category = if refusal.status == fmi2Error {
        Category::StatusError
    } else if refusal.status == fmi2Fatal {
        Category::StatusFatal
    } else if refusal.status == fmi2Discard {
        Category::StatusDiscard
    } else {
        Category::StatusWarning
    };
    let message = format!("{}: {}", call.name(), refusal.message);
    instance.logger.log(refusal.status, category, &message);
    if refusal.status == fmi2Fatal {
        instance.state = State::Fatal;
    } else if let Some(next) = refusal.enters {
        instance.state = next;
    }
    refusal.status
}

/// The text of a caught panic's payload.
pub(crate) fn panic_message(payload: &(dyn Any + Send)) -> &str {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s
    } else {
        "panic with a non-string payload"
    }
}

fn check_pointer<T>(ptr: *const T, len: usize, name: &str) -> Result<(), Refusal> {
    if ptr.is_null() {
        return Err(Refusal::error(format!(
            "argument {name} is a null pointer but its length is {len}"
        )));
    }
    if !ptr.is_aligned() {
        return Err(Refusal::error(format!(
            "argument {name} is not aligned for its type"
        )));
    }
    if len
        .checked_mul(size_of::<T>())
        .is_none_or(|n| n > isize::MAX as usize)
    {
        return Err(Refusal::error(format!(
            "argument {name}: length {len} too large"
        )));
    }
    Ok(())
}

/// The array argument `name` of `len` elements, read-only. Null is accepted for
/// `len = 0`.
///
/// # Safety
/// If `len > 0`, `ptr` points to `len` initialised elements that stay valid and
/// unmodified for `'a`.
pub unsafe fn input<'a, T>(ptr: *const T, len: usize, name: &str) -> Result<&'a [T], Refusal> {
    if len == 0 {
        return Ok(&[]);
    }
    check_pointer(ptr, len, name)?;
    // SAFETY: checked non-null, aligned and of a valid size; the rest is the contract.
    Ok(unsafe { std::slice::from_raw_parts(ptr, len) })
}

/// The array argument `name` of `len` elements the call writes (possibly
/// uninitialised memory of the host). Null is accepted for `len = 0`.
///
/// # Safety
/// If `len > 0`, `ptr` points to `len` writable elements not otherwise accessed
/// during `'a`.
pub unsafe fn output<'a, T>(
    ptr: *mut T,
    len: usize,
    name: &str,
) -> Result<&'a mut [MaybeUninit<T>], Refusal> {
    if len == 0 {
        return Ok(&mut []);
    }
    check_pointer(ptr, len, name)?;
    // SAFETY: checked non-null, aligned and of a valid size; the rest is the contract.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr.cast(), len) })
}

/// The single-value output argument `name`.
///
/// # Safety
/// `ptr` is null or points to a writable `T` not otherwise accessed during `'a`.
pub unsafe fn target<'a, T>(ptr: *mut T, name: &str) -> Result<&'a mut MaybeUninit<T>, Refusal> {
    check_pointer(ptr, 1, name)?;
    // SAFETY: checked non-null and aligned; the rest is the contract.
    Ok(unsafe { &mut *ptr.cast() })
}

/// The in-out argument `name` (read, then written).
///
/// # Safety
/// `ptr` is null or points to an initialised, writable `T` not otherwise accessed
/// during `'a`.
pub unsafe fn in_out<'a, T>(ptr: *mut T, name: &str) -> Result<&'a mut T, Refusal> {
    check_pointer(ptr, 1, name)?;
    // SAFETY: checked non-null and aligned; the rest is the contract.
    Ok(unsafe { &mut *ptr })
}

/// fmi2FreeInstance: releases the instance `c` (null is ignored); a panic while doing
/// so is caught and the rest of the instance leaked.
///
/// # Safety
/// `c` is null or a pointer returned by `fmi2Instantiate` and not yet released, and
/// no other call on it runs at the same time; it must not be used afterwards.
pub unsafe fn release<M: Fmi2Model>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(|| {
        // SAFETY: by the contract, `c` came from `Box::into_raw` in fmi2Instantiate
        // and is released exactly once.
        let instance = unsafe { Box::from_raw(c.cast::<Instance<M>>()) };
        let message = format!("{}()", Call::FreeInstance.name());
        instance.logger.log(fmi2OK, Category::Calls, &message);
        drop(instance);
    });
}
