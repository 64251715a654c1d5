//! The fuzzer's independent model of the FMI 2.0 Co-Simulation state machine
//! (FMI 2.0.4, section 4.2.4) and of what each call may return.
//!
//! Written from the standard, not from the FMU's own table: a call outside the
//! states below must be refused with fmi2Error. Inside them, every call returns
//! fmi2OK or fmi2Error, except that fmi2DoStep may also return fmi2Discard (the step
//! ended early: the slave is then in stepFailed) and the status inquiries
//! fmi2Discard (the information is not available), and fmi2SetupExperiment
//! fmi2Warning where its tolerance is outside `rtol`'s range [1e-12, 0.01] or not a
//! number (the call is accepted, the tolerance replaced or ignored, and the reason
//! logged; `tests/fmi_fuzz/sequence.rs`). Any other fmi2Warning, fmi2Pending (this
//! FMU steps synchronously) and fmi2Fatal are never allowed.
//!
//! The actual state is read from the instance's serialized FMU state (the fuzzer's
//! digest): byte offsets of the format documented in `crates/fmi2-export/src/fmu_state.rs`
//! (the envelope) and `src/fmu/payload.rs` (the model's part, format version 5).

/// A state of the slave (stepInProgress and stepCanceled belong to asynchronous
/// steps, which this FMU does not run).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum S {
    Instantiated,
    Initialization,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
    Fatal,
}

/// The functions the fuzzer calls on an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum F {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedSize,
    Serialize,
    DeSerialize,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

use S::*;

impl F {
    /// Whether the standard allows the call in state `s`.
    pub fn allowed_in(self, s: S) -> bool {
        let live = !matches!(s, Fatal);
        match self {
            F::SetDebugLogging | F::Reset => live,
            F::SetupExperiment | F::EnterInitializationMode => s == Instantiated,
            F::ExitInitializationMode => s == Initialization,
            F::Terminate => matches!(s, StepComplete | StepFailed),
            F::GetReal | F::GetInteger | F::GetBoolean | F::GetString => {
                matches!(
                    s,
                    Initialization | StepComplete | StepFailed | Terminated | Error
                )
            }
            F::SetReal | F::SetInteger | F::SetBoolean | F::SetString => {
                matches!(s, Instantiated | Initialization | StepComplete)
            }
            F::GetFmuState
            | F::SetFmuState
            | F::FreeFmuState
            | F::SerializedSize
            | F::Serialize
            | F::DeSerialize => live,
            F::GetDirectionalDerivative => {
                matches!(
                    s,
                    Initialization | StepComplete | StepFailed | Terminated | Error
                )
            }
            F::SetRealInputDerivatives => matches!(s, Instantiated | Initialization | StepComplete),
            F::GetRealOutputDerivatives => {
                matches!(s, StepComplete | StepFailed | Terminated | Error)
            }
            F::DoStep => s == StepComplete,
            F::CancelStep => false,
            F::GetStatus
            | F::GetRealStatus
            | F::GetIntegerStatus
            | F::GetBooleanStatus
            | F::GetStringStatus => matches!(s, StepComplete | StepFailed | Terminated),
        }
    }

    /// Whether the call only reads (an accepted call must leave the digest as it was).
    pub fn reads_only(self) -> bool {
        matches!(
            self,
            F::GetReal
                | F::GetInteger
                | F::GetBoolean
                | F::GetString
                | F::GetFmuState
                | F::FreeFmuState
                | F::SerializedSize
                | F::Serialize
                | F::DeSerialize
                | F::GetDirectionalDerivative
                | F::GetRealOutputDerivatives
                | F::GetStatus
                | F::GetRealStatus
                | F::GetIntegerStatus
                | F::GetBooleanStatus
                | F::GetStringStatus
                | F::SetDebugLogging
        )
    }

    /// The status inquiries, which may answer fmi2Discard.
    pub fn is_status_inquiry(self) -> bool {
        matches!(
            self,
            F::GetStatus
                | F::GetRealStatus
                | F::GetIntegerStatus
                | F::GetBooleanStatus
                | F::GetStringStatus
        )
    }
}

/// Offset of the state-machine state in a serialized FMU state: magic (8), version
/// (4), GUID length (4), GUID.
fn state_offset(bytes: &[u8]) -> Option<usize> {
    let n = u32::from_le_bytes(bytes.get(12..16)?.try_into().ok()?) as usize;
    Some(16 + n)
}

/// The state recorded in a serialized FMU state (codes are the bit indices of the
/// FMU's state enumeration, as documented with the format).
pub fn state_of(bytes: &[u8]) -> Option<S> {
    let at = state_offset(bytes)?;
    let code = u32::from_le_bytes(bytes.get(at..at + 4)?.try_into().ok()?);
    Some(match code {
        0 => Instantiated,
        1 => Initialization,
        2 => StepComplete,
        4 => StepFailed,
        6 => Terminated,
        7 => Error,
        _ => return None,
    })
}

/// The instance's current and last successful time in a serialized FMU state: after
/// the state code come the start time, the stop-time flag and value, the clock's
/// high and low parts, then the last successful time.
pub fn times_of(bytes: &[u8]) -> Option<(f64, f64)> {
    let at = state_offset(bytes)? + 4 + 8 + 1 + 8;
    let read = |i: usize| Some(f64::from_le_bytes(bytes.get(i..i + 8)?.try_into().ok()?));
    Some((read(at)?, read(at + 16)?))
}

/// Offset of `max_steps_per_call` after the state code: state code (4), start time
/// (8), stop-time flag and value (9), clock and last successful time (24), the
/// parameters (6 × i32 and 36 × f64 = 312), solver kind (4), rtol, max_step and
/// rk4_step (24). The fuzzer checks it against every budget it sets.
const BUDGET_AFTER_STATE: usize = 4 + 8 + 9 + 24 + 312 + 4 + 24;

/// The step budget `max_steps_per_call` recorded in a serialized FMU state.
pub fn budget_of(bytes: &[u8]) -> Option<i32> {
    let at = state_offset(bytes)? + BUDGET_AFTER_STATE;
    Some(i32::from_le_bytes(bytes.get(at..at + 4)?.try_into().ok()?))
}

/// Replaces the step budget recorded in `bytes` (the checksum is not resealed).
pub fn set_budget(bytes: &mut [u8], budget: i32) {
    if let Some(at) = state_offset(bytes).map(|o| o + BUDGET_AFTER_STATE) {
        if let Some(field) = bytes.get_mut(at..at + 4) {
            field.copy_from_slice(&budget.to_le_bytes());
        }
    }
}

/// `bytes` with the state code replaced by `s`'s and the checksum recomputed (what a
/// failed step may change of the digest).
pub fn with_state(bytes: &[u8], code: u32) -> Vec<u8> {
    let mut b = bytes.to_vec();
    if let Some(at) = state_offset(bytes) {
        if at + 4 <= b.len() {
            b[at..at + 4].copy_from_slice(&code.to_le_bytes());
        }
    }
    reseal(&mut b);
    b
}

/// Recomputes the FNV-1a 64 checksum in the last 8 bytes (anyone can).
pub fn reseal(b: &mut [u8]) {
    if b.len() < 8 {
        return;
    }
    let n = b.len() - 8;
    let sum = b[..n].iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &x| {
        (h ^ u64::from(x)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    b[n..].copy_from_slice(&sum.to_le_bytes());
}
