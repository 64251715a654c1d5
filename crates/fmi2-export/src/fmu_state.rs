//! FMU states: fmi2GetFMUstate / fmi2SetFMUstate and the serialized envelope.
//!
//! An [`FmuState`] is a plain-data copy of everything that determines how an instance
//! continues: the values, the model's snapshot ([`Fmi2Model::Snapshot`]), the
//! experiment's time frame, the current and last successful times and the state of
//! the state machine. Restoring it rebuilds the model ([`Fmi2Model::from_snapshot`])
//! and continues bit-identically, in this process or, after serialization, in
//! another one.
//!
//! # Serialized format
//!
//! All numbers little-endian; `f64` as its IEEE-754 bits, `bool` as one byte 0 or 1.
//!
//! | field | type |
//! |---|---|
//! | magic ([`Fmi2Model::STATE_MAGIC`]) | 8 bytes |
//! | format version ([`Fmi2Model::STATE_FORMAT_VERSION`]) | u32 |
//! | GUID length n, GUID (UTF-8) | u32, n bytes |
//! | state-machine state ([`State::code`]) | u32 |
//! | start time | f64 |
//! | stop time defined, stop time (0 if not) | bool, f64 |
//! | time as `hi`, `lo` of its [`Clock`], last successful time | 3 × f64 |
//! | values ([`Fmi2Model::write_values`]) | model |
//! | model present | bool |
//! | if present: the snapshot ([`Fmi2Model::write_snapshot`]) | model |
//! | FNV-1a 64 checksum of all bytes before it | u64 |
//!
//! Deserialization checks the magic, the version, the checksum, the GUID (a state of
//! a different FMU interface is refused), the state-machine state and the exact
//! length, and that the stop time's field is 0 when it is undefined, so that an
//! accepted state serializes back to the same bytes (the model's readers do the same
//! for their fields); any mismatch is an error with a message, never a panic. The
//! checksum only catches accidents (anyone can recompute it), so every field is then
//! validated as strictly as a parameter: every time finite and in order (start ≤ last
//! successful ≤ current ≤ stop, the clock's low part below the high part's
//! precision), every Real value finite, the state machine's state consistent with
//! the model being present, and without a model the time at the start time; the
//! model checks its snapshot ([`Fmi2Model::validate_snapshot`]). fmi2SetFMUstate
//! then rebuilds the model, which checks the values as fmi2ExitInitializationMode
//! does.

use crate::abi::fmi2FMUstate;
use crate::boundary::Refusal;
use crate::bytes::{Reader, Writer};
use crate::compact::Compact;
use crate::instance::{Instance, Running};
use crate::model::{Fmi2Model, SavedTimes};
use crate::state_machine::State;
use crate::time::{same_time, Clock};
use crate::values::ValueStore;

/// A saved FMU state.
pub struct FmuState<M: Fmi2Model> {
    values: M::Values,
    model: Option<M::Snapshot>,
    start_time: f64,
    stop_time: Option<f64>,
    clock: Clock,
    last_successful_time: f64,
    state: State,
}

impl<M: Fmi2Model> Instance<M> {
    /// fmi2GetFMUstate: a copy of everything that determines how the instance
    /// continues.
    pub fn save(&self) -> FmuState<M> {
        FmuState {
            values: self.values.clone(),
            model: self.model.as_ref().map(|r| r.model().snapshot()),
            start_time: self.start_time,
            stop_time: self.stop_time,
            clock: self.clock,
            last_successful_time: self.last_successful_time,
            state: self.state,
        }
    }

    /// fmi2SetFMUstate: continues from the live state `handle` names
    /// ([`StateHandles`](crate::state_handles::StateHandles)).
    pub fn restore(&mut self, handle: fmi2FMUstate) -> Result<(), Refusal> {
        let saved = self.fmu_states.get(handle)?;
        let model = match &saved.model {
            None => None,
            Some(snapshot) => {
                let model = M::from_snapshot(&saved.values, snapshot).map_err(|e| {
                    Refusal::error(format!("the saved parameters are invalid: {e}"))
                })?;
                let running = Running::checked(model).map_err(|bad| {
                    Refusal::error(format!(
                        "the saved state gives the non-finite result `{}` = {}",
                        bad.name,
                        Compact(bad.value)
                    ))
                })?;
                Some(running)
            }
        };
        self.values = saved.values.clone();
        self.model = model;
        self.start_time = saved.start_time;
        self.stop_time = saved.stop_time;
        self.clock = saved.clock;
        self.last_successful_time = saved.last_successful_time;
        self.state = saved.state;
        Ok(())
    }
}

/// FNV-1a, 64 bit.
fn checksum(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The serialized form of `state`.
pub fn serialize<M: Fmi2Model>(state: &FmuState<M>) -> Vec<u8> {
    let mut w = Writer(Vec::with_capacity(1024));
    w.bytes(&M::STATE_MAGIC);
    w.u32(M::STATE_FORMAT_VERSION);
    w.u32(M::GUID.len() as u32);
    w.bytes(M::GUID.as_bytes());
    w.u32(state.state.code());
    w.f64(state.start_time);
    w.bool(state.stop_time.is_some());
    w.f64(state.stop_time.unwrap_or(0.0));
    w.f64(state.clock.hi);
    w.f64(state.clock.lo);
    w.f64(state.last_successful_time);
    M::write_values(&state.values, &mut w);
    w.bool(state.model.is_some());
    if let Some(snapshot) = &state.model {
        M::write_snapshot(snapshot, &mut w);
    }
    let sum = checksum(&w.0);
    w.u64(sum);
    w.0
}

/// The state serialized in `bytes`, checked against the FMU's GUID.
pub fn deserialize<M: Fmi2Model>(bytes: &[u8]) -> Result<FmuState<M>, String> {
    let mut r = Reader::new(bytes);
    if r.take::<8>().ok() != Some(M::STATE_MAGIC) {
        return Err(format!(
            "not a serialized {} FMU state (wrong magic bytes)",
            M::MODEL_NAME
        ));
    }
    let version = r.u32()?;
    if version != M::STATE_FORMAT_VERSION {
        return Err(format!(
            "serialized format version {version}, this FMU reads version {}",
            M::STATE_FORMAT_VERSION
        ));
    }
    let (body, sum) = bytes
        .split_last_chunk::<8>()
        .ok_or("truncated: no checksum")?;
    if checksum(body) != u64::from_le_bytes(*sum) {
        return Err(format!(
            "checksum mismatch: the {} bytes are corrupt or truncated",
            bytes.len()
        ));
    }
    // From here on the fields are read from the checksummed part only.
    r.bytes = body;
    let n = r.u32()? as usize;
    let saved_guid = r.slice(n)?;
    if saved_guid != M::GUID.as_bytes() {
        return Err(format!(
            "saved by an FMU with GUID {}, this FMU has GUID {}",
            String::from_utf8_lossy(saved_guid),
            M::GUID
        ));
    }
    let code = r.u32()?;
    let state = State::from_code(code)
        .filter(|s| !matches!(s, State::StepInProgress | State::Fatal))
        .ok_or_else(|| format!("state-machine state {code} cannot be restored"))?;
    let start_time = r.f64()?;
    let stop_defined = r.bool()?;
    let stop = r.f64()?;
    if !stop_defined && stop.to_bits() != 0 {
        return Err("the stop time is undefined but its field is not 0".into());
    }
    let clock = Clock {
        hi: r.f64()?,
        lo: r.f64()?,
    };
    let last_successful_time = r.f64()?;
    let values = M::read_values(&mut r)?;
    let model = if r.bool()? {
        Some(M::read_snapshot(&mut r)?)
    } else {
        None
    };
    if r.pos != body.len() {
        return Err(format!(
            "{} bytes, the fields end after {}",
            bytes.len(),
            r.pos + 8
        ));
    }
    let needs_model = matches!(
        state,
        State::StepComplete | State::StepFailed | State::StepCanceled | State::Terminated
    );
    let forbids_model = matches!(state, State::Instantiated | State::InitializationMode);
    if (needs_model && model.is_none()) || (forbids_model && model.is_some()) {
        return Err(format!(
            "state {state} inconsistent with the simulation being {}",
            if model.is_some() { "present" } else { "absent" }
        ));
    }
    let saved = FmuState {
        values,
        model,
        start_time,
        stop_time: stop_defined.then_some(stop),
        clock,
        last_successful_time,
        state,
    };
    validate(&saved)?;
    Ok(saved)
}

/// Checks every field of a deserialized state (see the module documentation).
fn validate<M: Fmi2Model>(s: &FmuState<M>) -> Result<(), String> {
    let finite = |name: &str, x: f64| {
        if x.is_finite() {
            Ok(())
        } else {
            Err(format!("{name} = {} is not finite", Compact(x)))
        }
    };
    finite("start time", s.start_time)?;
    finite("time", s.clock.hi)?;
    finite("time (low part)", s.clock.lo)?;
    finite("last successful time", s.last_successful_time)?;
    let (t, lo) = (s.clock.hi, s.clock.lo);
    if lo.abs() > f64::EPSILON * t.abs() {
        return Err(format!(
            "the time's low part {} is not below the precision of its high part {}",
            Compact(lo),
            Compact(t)
        ));
    }
    if !(s.start_time <= s.last_successful_time && s.last_successful_time <= t) {
        return Err(format!(
            "times out of order: start {}, last successful {}, current {}",
            Compact(s.start_time),
            Compact(s.last_successful_time),
            Compact(t)
        ));
    }
    if let Some(stop) = s.stop_time {
        finite("stop time", stop)?;
        if !(t <= stop || same_time(t, stop)) {
            return Err(format!(
                "time {} after the stop time {}",
                Compact(t),
                Compact(stop)
            ));
        }
    }
    if let Some((name, x)) = s.values.first_non_finite() {
        return Err(format!("`{name}` = {} is not finite", Compact(x)));
    }
    let Some(snapshot) = &s.model else {
        // Before initialisation ends the time cannot have left the start time (a
        // later fmi2ExitInitializationMode starts the model there).
        if t.to_bits() != s.start_time.to_bits() || lo != 0.0 || s.last_successful_time != t {
            return Err(format!(
                "without a simulation the time {} must be the start time {}",
                Compact(t),
                Compact(s.start_time)
            ));
        }
        return Ok(());
    };
    let times = SavedTimes {
        start_time: s.start_time,
        time: t,
    };
    M::validate_snapshot(&s.values, snapshot, times)
}
