//! One FMU instance: what `fmi2Instantiate` creates and `fmi2FreeInstance` releases.
//!
//! The instance holds the variable values, the model once initialisation has ended,
//! the experiment's time frame, the state of the state machine and the logger. Its
//! methods are the bodies of the FMI calls; they run behind the boundary (which has
//! already checked the call sequence and the pointers) and answer with an
//! [`Outcome`]. The model knows nothing of FMI beyond [`Fmi2Model`].
//!
//! Refusals are atomic: a set call validates every element on a copy of the values
//! and commits only if all are accepted. No output is reported that is not finite:
//! a parameter set whose initial outputs are not finite is refused at
//! fmi2ExitInitializationMode, a step that would end with one fails (and is rolled
//! back), and fmi2GetReal refuses one.
//!
//! Inputs set in the state stepComplete are handed to the model at once (outputs
//! with direct feedthrough reflect them) and held over the next fmi2DoStep. The
//! communication step itself is in [`crate::step`].

use std::ffi::{CStr, CString};
use std::mem::MaybeUninit;

use crate::abi::{
    fmi2Boolean, fmi2False, fmi2Integer, fmi2OK, fmi2Real, fmi2String, fmi2True,
    fmi2ValueReference, fmi2Warning,
};
use crate::boundary::{Outcome, Refusal};
use crate::compact::Compact;
use crate::logger::{Category, Logger};
use crate::model::Fmi2Model;
use crate::state_handles::StateHandles;
use crate::state_machine::State;
use crate::time::Clock;
use crate::values::ValueStore;
use crate::variable_index::VariableIndex;
use crate::variables::{Phase, VariableError, VariableErrorKind, VariableInfo, VariableType};

/// One instance of the FMU of the model `M`.
pub struct Instance<M: Fmi2Model> {
    pub(crate) logger: Logger,
    pub(crate) state: State,
    pub(crate) values: M::Values,
    /// The running model, from fmi2ExitInitializationMode on.
    pub(crate) model: Option<Running<M>>,
    pub(crate) start_time: f64,
    pub(crate) stop_time: Option<f64>,
    /// Current time.
    pub(crate) clock: Clock,
    /// End of the last successful communication step (the start time before one).
    pub(crate) last_successful_time: f64,
    /// The strings handed out by the last fmi2GetString.
    strings: Vec<CString>,
    /// The variables by type family and value reference.
    index: VariableIndex,
    /// The FMU states handed to the host and not yet freed (freed with the instance).
    pub(crate) fmu_states: StateHandles<M>,
}

/// The running model and its results in its current state, once evaluated.
///
/// The results are evaluated when the model is checked for non-finite results
/// (after initialisation, a step or fmi2SetFMUstate), or at their first read after
/// a step whose results the model knows finite
/// ([`Fmi2Model::results_known_finite`]), and kept for fmi2GetReal until the model
/// changes: every mutable access ([`Running::model_mut`]: inputs set, a step, a
/// rollback) drops them, so a value read is always the model's result in its
/// current state, bit for bit the value a fresh evaluation gives.
///
/// It also keeps the model's state at the start of the step in progress (or of
/// the last one), to which a failed step is rolled back. It is kept here rather
/// than on the stack across the model's step: fmi2DoStep then costs measurably
/// less (`docs/DECISIONS.md`, "What the FMI overhead at 1 ms steps is").
pub(crate) struct Running<M: Fmi2Model> {
    model: M,
    results: Option<M::Results>,
    rollback_point: M::Snapshot,
}

impl<M: Fmi2Model> Running<M> {
    /// `model`, refused (with the first non-finite result, in declaration order) if
    /// one of its outputs or calculated parameters is not finite.
    pub(crate) fn checked(model: M) -> Result<Running<M>, NonFinite> {
        let results = model.results();
        match first_non_finite_result(&model, &results) {
            Some(bad) => Err(bad),
            None => Ok(Running {
                rollback_point: model.snapshot(),
                model,
                results: Some(results),
            }),
        }
    }

    pub(crate) fn model(&self) -> &M {
        &self.model
    }

    /// The model, for a change: the kept results are dropped.
    pub(crate) fn model_mut(&mut self) -> &mut M {
        self.results = None;
        &mut self.model
    }

    /// Keeps the model's state as the point a failed step is rolled back to.
    pub(crate) fn keep_rollback_point(&mut self) {
        self.rollback_point = self.model.snapshot();
    }

    /// The state kept by [`Running::keep_rollback_point`].
    pub(crate) fn rollback_point(&self) -> &M::Snapshot {
        &self.rollback_point
    }

    /// Puts the model back to the state kept by [`Running::keep_rollback_point`].
    pub(crate) fn roll_back(&mut self) {
        self.results = None;
        self.model.rollback(&self.rollback_point);
    }

    /// Evaluates the results of the model in its current state and keeps them if they
    /// are all finite; otherwise returns the first non-finite one. (They are
    /// evaluated into the place they are kept in, and dropped again if refused.)
    ///
    /// Where the model knows its results finite ([`Fmi2Model::results_known_finite`])
    /// they are neither evaluated nor read here (they are evaluated at their first
    /// read). Otherwise the model's own [`Fmi2Model::results_finite`] answers first;
    /// only a `false` is looked into, variable by variable.
    pub(crate) fn check(&mut self) -> Result<(), NonFinite> {
        if self.model.results_known_finite() {
            return Ok(());
        }
        let results = self.results.insert(self.model.results());
        if !self.model.results_finite(results) {
            if let Some(bad) = first_non_finite_result(&self.model, results) {
                self.results = None;
                return Err(bad);
            }
        }
        Ok(())
    }

    /// The model and its results in its current state (evaluated now unless kept).
    fn current(&mut self) -> (&M, &M::Results) {
        let results = self.results.get_or_insert_with(|| self.model.results());
        (&self.model, results)
    }
}

/// A non-finite output or calculated parameter: its name and value, and the model's
/// time.
#[derive(Clone, Copy, Debug)]
pub(crate) struct NonFinite {
    pub(crate) name: &'static str,
    pub(crate) value: f64,
    pub(crate) time: f64,
}

impl NonFinite {
    /// Why the outputs and calculated parameters cannot be reported.
    pub(crate) fn why(&self) -> String {
        format!(
            "`{}` evaluates to {} at t = {} s",
            self.name,
            Compact(self.value),
            Compact(self.time)
        )
    }
}

fn refuse_variable(error: VariableError) -> Refusal {
    Refusal::error(error.to_string())
}

/// The first output or calculated parameter (in declaration order) in `results` of
/// `model` that is not finite, if any.
fn first_non_finite_result<M: Fmi2Model>(model: &M, results: &M::Results) -> Option<NonFinite> {
    <M::Values as ValueStore>::variables()
        .iter()
        .filter(|v| v.causality.is_result())
        .filter_map(|v| Some((v.name, model.result(results, v.value_reference)?)))
        .find(|(_, x)| !x.is_finite())
        .map(|(name, value)| NonFinite {
            name,
            value,
            time: model.time(),
        })
}

/// The output or calculated parameter `v` from the running (or provisional) model;
/// a non-finite value is refused.
#[inline]
fn read_result<M: Fmi2Model>(
    v: &'static VariableInfo,
    model: &M,
    results: &M::Results,
) -> Result<f64, Refusal> {
    let vr = v.value_reference;
    match model.result(results, vr) {
        Some(x) if x.is_finite() => Ok(x),
        Some(x) => Err(Refusal::error(format!(
            "value reference {vr} evaluates to {} at t = {} s, which is not a finite value",
            Compact(x),
            Compact(model.time())
        ))),
        None => Err(refuse_variable(VariableError::new(
            v,
            VariableType::Real,
            VariableErrorKind::NotMapped,
        ))),
    }
}

/// Writes `value_of(k)` into every `out[k]` only if all of them succeed: a refused
/// get leaves the host's array as it was. Up to [`GET_ON_STACK`] values are gathered
/// on the stack (a get of the outputs runs at every communication step), more on the
/// heap.
fn write_all<T: Copy>(
    out: &mut [MaybeUninit<T>],
    mut value_of: impl FnMut(usize) -> Result<T, Refusal>,
) -> Outcome {
    let n = out.len();
    if n <= GET_ON_STACK {
        // Not initialised: only the first `n`, each written below, are copied.
        let mut gathered = [const { MaybeUninit::<T>::uninit() }; GET_ON_STACK];
        for (k, x) in gathered[..n].iter_mut().enumerate() {
            x.write(value_of(k)?);
        }
        out.copy_from_slice(&gathered[..n]);
    } else {
        let gathered = (0..n).map(value_of).collect::<Result<Vec<T>, Refusal>>()?;
        for (slot, x) in out.iter_mut().zip(gathered) {
            slot.write(x);
        }
    }
    Ok(fmi2OK)
}

/// Values a get gathers on the stack before writing them (see [`write_all`]).
const GET_ON_STACK: usize = 64;

impl<M: Fmi2Model> Instance<M> {
    /// A new instance in the state instantiated, with the start values.
    pub fn new(logger: Logger) -> Instance<M> {
        Instance {
            logger,
            state: State::Instantiated,
            values: M::Values::default(),
            model: None,
            start_time: 0.0,
            stop_time: None,
            clock: Clock::at(0.0),
            last_successful_time: 0.0,
            strings: Vec::new(),
            index: VariableIndex::new(<M::Values as ValueStore>::variables()),
            fmu_states: StateHandles::default(),
        }
    }

    /// The state of the state machine.
    pub fn state(&self) -> State {
        self.state
    }

    /// The phase that decides which variables may be set now.
    fn phase(&self) -> Phase {
        match self.state {
            State::Instantiated => Phase::Instantiated,
            State::InitializationMode => Phase::Initialization,
            _ => Phase::Running,
        }
    }

    /// A model of the current values at the current time.
    fn build_model(&self) -> Result<M, Refusal> {
        M::build(&self.values, self.clock.now()).map_err(Refusal::error)
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&CStr]) -> Outcome {
        self.logger
            .set_debug_logging(on, categories)
            .map_err(Refusal::error)?;
        Ok(fmi2OK)
    }

    /// fmi2SetupExperiment. The tolerance, if defined, goes to the model's values
    /// ([`ValueStore::set_experiment_tolerance`]) once the times are accepted; if they
    /// took another value, their message is logged and the call returns fmi2Warning.
    pub fn setup_experiment(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
        tolerance: Option<f64>,
    ) -> Outcome {
        if !start_time.is_finite() {
            return Err(Refusal::error(format!(
                "startTime = {} is not finite",
                Compact(start_time)
            )));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return Err(Refusal::error(format!(
                    "stopTime = {} is not a finite time at or after startTime = {}",
                    Compact(stop),
                    Compact(start_time)
                )));
            }
        }
        // −0 is stored as +0, so that every time of the instance has one sign.
        let start_time = start_time + 0.0;
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.clock = Clock::at(start_time);
        self.last_successful_time = start_time;
        match tolerance.map(|t| self.values.set_experiment_tolerance(t)) {
            Some(Err(message)) => {
                self.logger.log(
                    fmi2Warning,
                    Category::StatusWarning,
                    &format!("fmi2SetupExperiment: {message}"),
                );
                Ok(fmi2Warning)
            }
            _ => Ok(fmi2OK),
        }
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.state = State::InitializationMode;
        Ok(fmi2OK)
    }

    /// Builds the model from the values; an invalid parameter set is refused with
    /// the model's message (the name, value and allowed range of the parameter).
    pub fn exit_initialization_mode(&mut self) -> Outcome {
        let model = self
            .build_model()
            .map_err(|r| Refusal::error(format!("cannot start the simulation: {}", r.message)))?;
        let running = Running::checked(model).map_err(|bad| {
            Refusal::error(format!(
                "cannot start the simulation: the parameter set gives a non-finite result: {}",
                bad.why()
            ))
        })?;
        self.model = Some(running);
        self.last_successful_time = self.clock.now();
        self.state = State::StepComplete;
        Ok(fmi2OK)
    }

    pub fn terminate(&mut self) -> Outcome {
        self.state = State::Terminated;
        Ok(fmi2OK)
    }

    /// fmi2Reset: back to the state instantiated with the start values (the logging
    /// settings are kept).
    pub fn reset(&mut self) -> Outcome {
        self.state = State::Instantiated;
        self.values = M::Values::default();
        self.model = None;
        self.start_time = 0.0;
        self.stop_time = None;
        self.clock = Clock::at(0.0);
        self.last_successful_time = 0.0;
        // (`strings` stays: what the last fmi2GetString handed out is valid until the
        // next one.)
        Ok(fmi2OK)
    }

    /// fmi2GetReal. Outputs and calculated parameters come from the model or, in
    /// initialisation mode (initial unknowns), from a provisional model of the
    /// current values, built when the first of them is asked for; if the values
    /// cannot be simulated, reading those variables is refused with the reason
    /// (parameters and inputs can still be read).
    pub fn get_real(
        &mut self,
        vr: &[fmi2ValueReference],
        value: &mut [MaybeUninit<fmi2Real>],
    ) -> Outcome {
        // Outputs are evaluated at most once per call, not once per value reference,
        // and not at all while the model is unchanged since they were last evaluated.
        let Instance {
            values,
            model,
            clock,
            index,
            ..
        } = self;
        let current = model.as_mut().map(Running::current);
        let mut provisional = None;
        write_all(value, |k| {
            let r = vr[k];
            match index.get(VariableType::Real, r) {
                // An output or calculated parameter is the model's, not the store's.
                Some(real) if real.causality.is_result() => match &current {
                    Some((model, results)) => read_result(real, *model, *results),
                    None => match provisional.get_or_insert_with(|| {
                        M::build(values, clock.now())
                            .map_err(Refusal::error)
                            .map(|m| {
                                let results = m.results();
                                (m, results)
                            })
                    }) {
                        Ok((model, results)) => read_result(real, model, results),
                        Err(why) => Err(Refusal::error(format!(
                            "{}: the current values cannot be simulated: {}",
                            VariableError::new(
                                real,
                                VariableType::Real,
                                VariableErrorKind::NotAvailable
                            ),
                            why.message
                        ))),
                    },
                },
                Some(real) => values.get_real_of(real).map_err(refuse_variable),
                // The lookup names what is wrong with `r`.
                None => values.get_real(r).map_err(refuse_variable),
            }
        })
    }

    /// Applies `set` to every (value reference, value) pair on a copy of the values
    /// and commits the copy only if every element was accepted; the inputs then
    /// reach the model at once.
    fn set_all<T: Copy>(
        &mut self,
        vr: &[fmi2ValueReference],
        values: &[T],
        set: impl Fn(
            &mut M::Values,
            &VariableIndex,
            fmi2ValueReference,
            T,
            Phase,
        ) -> Result<(), Refusal>,
    ) -> Outcome {
        let phase = self.phase();
        let mut updated = self.values.clone();
        for (&r, &x) in vr.iter().zip(values) {
            set(&mut updated, &self.index, r, x, phase)?;
        }
        self.values = updated;
        if let Some(running) = self.model.as_mut() {
            running.model_mut().set_inputs(&self.values);
        }
        Ok(fmi2OK)
    }

    /// fmi2SetReal. After initialisation only inputs (and tunable parameters) can be
    /// set; they are handed to the model at once, so that outputs with direct
    /// feedthrough (declared in the ModelStructure) reflect them at the current
    /// communication point, and they are held over the next step.
    pub fn set_real(&mut self, vr: &[fmi2ValueReference], value: &[fmi2Real]) -> Outcome {
        self.set_all(vr, value, |v, index, r, x, phase| {
            match index.get(VariableType::Real, r) {
                Some(real) => v.set_real_of(real, x, phase),
                // The lookup names what is wrong with `r`.
                None => v.set_real(r, x, phase),
            }
            .map_err(refuse_variable)
        })
    }

    pub fn get_integer(
        &mut self,
        vr: &[fmi2ValueReference],
        value: &mut [MaybeUninit<fmi2Integer>],
    ) -> Outcome {
        write_all(value, |k| {
            match self.index.get(VariableType::Integer, vr[k]) {
                Some(integer) => self.values.get_integer_of(integer),
                None => self.values.get_integer(vr[k]),
            }
            .map_err(refuse_variable)
        })
    }

    pub fn set_integer(&mut self, vr: &[fmi2ValueReference], value: &[fmi2Integer]) -> Outcome {
        self.set_all(vr, value, |v, index, r, x, phase| {
            match index.get(VariableType::Integer, r) {
                Some(integer) => v.set_integer_of(integer, x, phase),
                None => v.set_integer(r, x, phase),
            }
            .map_err(refuse_variable)
        })
    }

    pub fn get_boolean(
        &mut self,
        vr: &[fmi2ValueReference],
        value: &mut [MaybeUninit<fmi2Boolean>],
    ) -> Outcome {
        write_all(value, |k| {
            match self.index.get(VariableType::Boolean, vr[k]) {
                Some(boolean) => self.values.get_boolean_of(boolean),
                None => self.values.get_boolean(vr[k]),
            }
            .map(|x| if x { fmi2True } else { fmi2False })
            .map_err(refuse_variable)
        })
    }

    pub fn set_boolean(&mut self, vr: &[fmi2ValueReference], value: &[fmi2Boolean]) -> Outcome {
        self.set_all(vr, value, |v, index, r, x, phase| {
            let x = x != fmi2False;
            match index.get(VariableType::Boolean, r) {
                Some(boolean) => v.set_boolean_of(boolean, x, phase),
                None => v.set_boolean(r, x, phase),
            }
            .map_err(refuse_variable)
        })
    }

    /// fmi2GetString: the strings stay valid until the next fmi2GetString on this
    /// instance, or its release.
    pub fn get_string(
        &mut self,
        vr: &[fmi2ValueReference],
        value: &mut [MaybeUninit<fmi2String>],
    ) -> Outcome {
        let mut strings = Vec::with_capacity(vr.len());
        for &r in vr {
            let s = match self.index.get(VariableType::String, r) {
                Some(string) => self.values.get_string_of(string),
                None => self.values.get_string(r),
            }
            .map_err(refuse_variable)?;
            strings.push(CString::new(s.replace('\0', "")).unwrap_or_default());
        }
        for (slot, s) in value.iter_mut().zip(&strings) {
            slot.write(s.as_ptr());
        }
        self.strings = strings;
        Ok(fmi2OK)
    }

    /// fmi2SetString; `value` holds NUL-terminated strings (null is refused).
    ///
    /// # Safety
    /// Every non-null pointer in `value` points to a NUL-terminated string.
    pub unsafe fn set_string(
        &mut self,
        vr: &[fmi2ValueReference],
        value: &[fmi2String],
    ) -> Outcome {
        self.set_all(vr, value, |v, index, r, p, phase| {
            if p.is_null() {
                return Err(Refusal::error(format!(
                    "value reference {r}: the value is a null pointer"
                )));
            }
            // SAFETY: non-null, NUL-terminated by the contract.
            let s = unsafe { CStr::from_ptr(p) }.to_str().map_err(|_| {
                Refusal::error(format!("value reference {r}: the value is not UTF-8"))
            })?;
            match index.get(VariableType::String, r) {
                Some(string) => v.set_string_of(string, s, phase),
                None => v.set_string(r, s, phase),
            }
            .map_err(refuse_variable)
        })
    }
}
