//! The state machine of an FMI 2.0 Co-Simulation slave and the table of the calls
//! allowed in each state (FMI 2.0.4, section 4.2.4, "State Machine of Calling
//! Sequence from Master to Slave").
//!
//! Each [`State`] is one bit; each [`Call`] has the mask of the states in which the
//! standard allows it. The boundary checks the mask before it runs a call, so no
//! function body has to reason about call sequences. `fmi2Instantiate`,
//! `fmi2GetTypesPlatform` and `fmi2GetVersion` have no instance and are not in the
//! table (the first is allowed only in the state "start/end", the others always).
//!
//! | call | instantiated | initializationMode | stepComplete | stepInProgress | stepFailed | stepCanceled | terminated | error | fatal |
//! |---|---|---|---|---|---|---|---|---|---|
//! | fmi2SetDebugLogging | x | x | x | x | x | x | x | x | |
//! | fmi2FreeInstance | x | x | x | | x | x | x | x | (x) |
//! | fmi2SetupExperiment, fmi2EnterInitializationMode | x | | | | | | | | |
//! | fmi2ExitInitializationMode | | x | | | | | | | |
//! | fmi2Terminate | | | x | | x | | | | |
//! | fmi2Reset | x | x | x | | x | x | x | x | |
//! | fmi2GetReal/Integer/Boolean/String | | x | x | | x | x | x | x | |
//! | fmi2SetReal/Integer/Boolean/String | x | x | x | | | | | | |
//! | fmi2Get/Set/FreeFMUstate, fmi2(De)Serialize…, fmi2SerializedFMUstateSize | x | x | x | | x | x | x | x | |
//! | fmi2GetDirectionalDerivative | | x | x | | x | x | x | x | |
//! | fmi2SetRealInputDerivatives | x | x | x | | | | | | |
//! | fmi2GetRealOutputDerivatives | | | x | | x | x | x | x | |
//! | fmi2DoStep | | | x | | | | | | |
//! | fmi2CancelStep | | | | x | | | | | |
//! | fmi2GetStatus, fmi2Get…Status | | | x | x | x | | x | | |
//!
//! One deliberate extension, marked (x): `fmi2FreeInstance` is accepted in the state
//! fatal too. The standard forbids every call after fmi2Fatal because a C FMU's memory
//! may be corrupt; here fatal means a panic was caught at the boundary, the instance's
//! memory is intact, and releasing it is the only useful thing the host can still do.
//! And a call the boundary *rejects* with fmi2Error (an illegal call sequence, a bad
//! argument or value) leaves the instance in its state, so that the host may correct
//! the call; only a failed step enters the state error ([`crate::boundary`]). After
//! fmi2Error the standard (§2.1.3) has the master continue only through
//! fmi2SetFMUstate, fmi2Reset or fmi2FreeInstance; it does not ask the FMU to refuse
//! other calls.
//!
//! Which variables may be set in which state (the variability rules) is decided by
//! the variable table, not here.

use std::fmt;

/// A state of the Co-Simulation slave. `StepInProgress` and `StepCanceled` belong to
/// asynchronous stepping, which this FMU does not do (`canRunAsynchronuously` is
/// false); they are listed to keep the table complete.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum State {
    Instantiated = 1 << 0,
    InitializationMode = 1 << 1,
    StepComplete = 1 << 2,
    StepInProgress = 1 << 3,
    StepFailed = 1 << 4,
    StepCanceled = 1 << 5,
    Terminated = 1 << 6,
    Error = 1 << 7,
    Fatal = 1 << 8,
}

impl State {
    /// Every state, in the order of their bits.
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepInProgress,
        State::StepFailed,
        State::StepCanceled,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    /// The state's name in the standard.
    pub fn name(self) -> &'static str {
        match self {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::StepComplete => "stepComplete",
            State::StepInProgress => "stepInProgress",
            State::StepFailed => "stepFailed",
            State::StepCanceled => "stepCanceled",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
        }
    }

    /// A stable number for the serialized FMU state (the bit index).
    pub fn code(self) -> u32 {
        (self as u32).trailing_zeros()
    }

    /// The state with [`State::code`] `code`.
    pub fn from_code(code: u32) -> Option<State> {
        State::ALL.into_iter().find(|s| s.code() == code)
    }
}

impl fmt::Display for State {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

const INSTANTIATED: u32 = State::Instantiated as u32;
const INITIALIZATION: u32 = State::InitializationMode as u32;
const STEP_COMPLETE: u32 = State::StepComplete as u32;
const STEP_IN_PROGRESS: u32 = State::StepInProgress as u32;
const STEP_FAILED: u32 = State::StepFailed as u32;
const STEP_CANCELED: u32 = State::StepCanceled as u32;
const TERMINATED: u32 = State::Terminated as u32;
const ERROR: u32 = State::Error as u32;
const FATAL: u32 = State::Fatal as u32;

/// Every state an instance can be released from, reset from, or have its FMU state
/// saved and restored in.
const LIVE: u32 = INSTANTIATED
    | INITIALIZATION
    | STEP_COMPLETE
    | STEP_FAILED
    | STEP_CANCELED
    | TERMINATED
    | ERROR;
/// States in which values can be read.
const READABLE: u32 =
    INITIALIZATION | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR;
/// States in which values can be written.
const WRITABLE: u32 = INSTANTIATED | INITIALIZATION | STEP_COMPLETE;
/// States in which the status of a step can be inquired.
const STATUS: u32 = STEP_COMPLETE | STEP_IN_PROGRESS | STEP_FAILED | TERMINATED;

/// An FMI function called on an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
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
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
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

impl Call {
    /// The C name of the function.
    pub fn name(self) -> &'static str {
        match self {
            Call::SetDebugLogging => "fmi2SetDebugLogging",
            Call::FreeInstance => "fmi2FreeInstance",
            Call::SetupExperiment => "fmi2SetupExperiment",
            Call::EnterInitializationMode => "fmi2EnterInitializationMode",
            Call::ExitInitializationMode => "fmi2ExitInitializationMode",
            Call::Terminate => "fmi2Terminate",
            Call::Reset => "fmi2Reset",
            Call::GetReal => "fmi2GetReal",
            Call::GetInteger => "fmi2GetInteger",
            Call::GetBoolean => "fmi2GetBoolean",
            Call::GetString => "fmi2GetString",
            Call::SetReal => "fmi2SetReal",
            Call::SetInteger => "fmi2SetInteger",
            Call::SetBoolean => "fmi2SetBoolean",
            Call::SetString => "fmi2SetString",
            Call::GetFmuState => "fmi2GetFMUstate",
            Call::SetFmuState => "fmi2SetFMUstate",
            Call::FreeFmuState => "fmi2FreeFMUstate",
            Call::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Call::SerializeFmuState => "fmi2SerializeFMUstate",
            Call::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Call::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            Call::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            Call::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Call::DoStep => "fmi2DoStep",
            Call::CancelStep => "fmi2CancelStep",
            Call::GetStatus => "fmi2GetStatus",
            Call::GetRealStatus => "fmi2GetRealStatus",
            Call::GetIntegerStatus => "fmi2GetIntegerStatus",
            Call::GetBooleanStatus => "fmi2GetBooleanStatus",
            Call::GetStringStatus => "fmi2GetStringStatus",
        }
    }

    /// The states in which the call is allowed, one bit per [`State`].
    pub fn allowed(self) -> u32 {
        match self {
            Call::SetDebugLogging => LIVE | STEP_IN_PROGRESS,
            Call::FreeInstance => LIVE | FATAL,
            Call::SetupExperiment | Call::EnterInitializationMode => INSTANTIATED,
            Call::ExitInitializationMode => INITIALIZATION,
            Call::Terminate => STEP_COMPLETE | STEP_FAILED,
            Call::Reset => LIVE,
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => READABLE,
            Call::SetReal | Call::SetInteger | Call::SetBoolean | Call::SetString => WRITABLE,
            Call::GetFmuState
            | Call::SetFmuState
            | Call::FreeFmuState
            | Call::SerializedFmuStateSize
            | Call::SerializeFmuState
            | Call::DeSerializeFmuState => LIVE,
            Call::GetDirectionalDerivative => READABLE,
            Call::SetRealInputDerivatives => WRITABLE,
            Call::GetRealOutputDerivatives => {
                STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR
            }
            Call::DoStep => STEP_COMPLETE,
            Call::CancelStep => STEP_IN_PROGRESS,
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => STATUS,
        }
    }

    /// Whether the call is allowed in `state`.
    pub fn is_allowed_in(self, state: State) -> bool {
        self.allowed() & state as u32 != 0
    }
}
