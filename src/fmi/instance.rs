//! One FMU instance: what `fmi2Instantiate` creates and `fmi2FreeInstance` releases.
//!
//! The instance holds the variable values, the simulation once initialisation has
//! ended, the experiment's time frame, the state of the state machine and the
//! logger. Its methods are the bodies of the FMI calls; they run behind the boundary
//! (which has already checked the call sequence and the pointers) and answer with an
//! [`Outcome`]. The core (`Simulation`) knows nothing of FMI.
//!
//! Time: the instance keeps its own time `t` in a [`Clock`]. fmi2DoStep accepts a
//! `currentCommunicationPoint` within [`TIME_RTOL`]·max(|t|, |tc|) + [`TIME_ATOL`] of
//! `t` and then continues from `t` itself, so that host round-off
//! (0.009999999999999998 for 0.01) does not drift the simulation; the step ends at
//! `t + h`, or at the stop time if that is within the same tolerance. The clock sums
//! the step sizes without intermediate rounding, so ten steps of 0.001 end at the
//! same double as one step of 0.01, and outputs at common communication points of
//! different step sizes are evaluated at bit-identical times.
//!
//! A step whose end `t + h` rounds to `t` is refused (the time would not advance).
//! The integrator's work per step is bounded by the parameter `max_steps_per_call`:
//! when it is spent, fmi2DoStep returns fmi2Discard, the instance stays at the time
//! reached (fmi2LastSuccessfulTime, with its outputs) in the state stepFailed, from
//! which fmi2SetFMUstate, fmi2Reset or fmi2Terminate continue.
//!
//! Refusals are atomic: a set call validates every element on a copy of the
//! variables and commits only if all are accepted. No output is reported that is not
//! finite: a parameter set whose initial outputs are not finite is refused at
//! fmi2ExitInitializationMode, a step that would end with one fails (and is rolled
//! back), and fmi2GetReal refuses one.
//!
//! Inputs set in the state stepComplete are held over the next fmi2DoStep; outputs
//! with direct feedthrough (the load terms) reflect them at once, the state-dependent
//! part of the outputs changes with the step.

use std::ffi::{CStr, CString};
use std::mem::MaybeUninit;

use super::abi::{
    fmi2Boolean, fmi2CallbackFunctions, fmi2CoSimulation, fmi2DoStepStatus, fmi2Error, fmi2False,
    fmi2Integer, fmi2LastSuccessfulTime, fmi2ModelExchange, fmi2OK, fmi2PendingStatus, fmi2Real,
    fmi2StatusKind, fmi2String, fmi2Terminated, fmi2True, fmi2Type, fmi2ValueReference,
};
use super::boundary::{Outcome, Refusal};
use super::logger::{Category, Logger};
use super::state_machine::State;
use super::variables::{
    first_non_finite_result, Phase, VariableError, VariableErrorKind, Variables, GUID,
};
use crate::compact::Compact;
use crate::model::Outputs;
use crate::simulation::Simulation;
use crate::solver::SolverError;

/// Relative tolerance when comparing communication points.
pub const TIME_RTOL: f64 = 1e-9;
/// Absolute tolerance when comparing communication points [s].
pub const TIME_ATOL: f64 = 1e-12;

/// Whether two instants are the same communication point.
pub fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_ATOL + TIME_RTOL * a.abs().max(b.abs())
}

/// A time as the unevaluated sum `hi + lo` of two doubles: steps added to it are
/// summed exactly (to about 2⁻¹⁰⁶ relative) and [`Clock::now`] is that sum rounded
/// once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clock {
    pub hi: f64,
    pub lo: f64,
}

impl Clock {
    /// The clock at `t`.
    pub fn at(t: f64) -> Clock {
        Clock { hi: t, lo: 0.0 }
    }

    /// The time, rounded to a double.
    pub fn now(self) -> f64 {
        self.hi
    }

    /// The clock `h` later (Knuth's two-sum, then renormalised).
    pub fn after(self, h: f64) -> Clock {
        let s = self.hi + h;
        let v = s - self.hi;
        let error = (self.hi - (s - v)) + (h - v);
        let lo = self.lo + error;
        let hi = s + lo;
        Clock {
            hi,
            lo: lo - (hi - s),
        }
    }
}

/// One instance of the FMU.
#[derive(Debug)]
pub struct Instance {
    pub(super) logger: Logger,
    pub(super) state: State,
    pub(super) variables: Variables,
    /// The running simulation, from fmi2ExitInitializationMode on.
    pub(super) simulation: Option<Simulation>,
    pub(super) start_time: f64,
    pub(super) stop_time: Option<f64>,
    /// Current time.
    pub(super) clock: Clock,
    /// End of the last successful communication step (the start time before one).
    pub(super) last_successful_time: f64,
    /// The strings handed out by the last fmi2GetString.
    strings: Vec<CString>,
}

fn refuse_variable(error: VariableError) -> Refusal {
    Refusal::error(error.to_string())
}

/// Why the outputs and calculated parameters of `sim` cannot be reported, if one of
/// them is not finite.
fn non_finite_result(sim: &Simulation) -> Option<String> {
    first_non_finite_result(&sim.outputs(), sim.model().derived()).map(|(name, x)| {
        format!(
            "`{name}` evaluates to {} at t = {} s",
            Compact(x),
            Compact(sim.time())
        )
    })
}

impl Instance {
    /// A new instance in the state instantiated, with the start values.
    pub fn new(logger: Logger) -> Instance {
        Instance {
            logger,
            state: State::Instantiated,
            variables: Variables::default(),
            simulation: None,
            start_time: 0.0,
            stop_time: None,
            clock: Clock::at(0.0),
            last_successful_time: 0.0,
            strings: Vec::new(),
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

    /// A simulation of the current variable values at the current time.
    fn build_simulation(&self) -> Result<Simulation, Refusal> {
        let v = &self.variables;
        Simulation::new(v.params.clone(), v.settings, v.inputs, self.clock.now())
            .map_err(|e| Refusal::error(e.to_string()))
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&CStr]) -> Outcome {
        self.logger
            .set_debug_logging(on, categories)
            .map_err(Refusal::error)?;
        Ok(fmi2OK)
    }

    /// fmi2SetupExperiment. The tolerance is not used: the integrator's accuracy is
    /// the parameter `rtol`.
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> Outcome {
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
        Ok(fmi2OK)
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.state = State::InitializationMode;
        Ok(fmi2OK)
    }

    /// Builds the simulation from the variables; an invalid parameter set is refused
    /// with the name, value and allowed range of the offending parameter.
    pub fn exit_initialization_mode(&mut self) -> Outcome {
        let simulation = self
            .build_simulation()
            .map_err(|r| Refusal::error(format!("cannot start the simulation: {}", r.message)))?;
        if let Some(why) = non_finite_result(&simulation) {
            return Err(Refusal::error(format!(
                "cannot start the simulation: the parameter set gives a non-finite result: {why}"
            )));
        }
        self.simulation = Some(simulation);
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
        self.variables = Variables::default();
        self.simulation = None;
        self.start_time = 0.0;
        self.stop_time = None;
        self.clock = Clock::at(0.0);
        self.last_successful_time = 0.0;
        self.strings.clear();
        Ok(fmi2OK)
    }

    /// fmi2GetReal. Outputs and calculated parameters come from the simulation or, in
    /// initialisation mode (initial unknowns), from a provisional simulation of the
    /// current values, built when the first of them is asked for; if the values
    /// cannot be simulated, reading those variables is refused with the reason
    /// (parameters and inputs can still be read).
    pub fn get_real(
        &mut self,
        vr: &[fmi2ValueReference],
        value: &mut [MaybeUninit<fmi2Real>],
    ) -> Outcome {
        // Outputs are evaluated once per call, not once per value reference.
        let current = self.simulation.as_ref().map(|sim| (sim, sim.outputs()));
        let mut provisional = None;
        for (&r, slot) in vr.iter().zip(value.iter_mut()) {
            let x = match &current {
                Some((sim, outputs)) => self.read_real(r, sim, outputs),
                None => match self.variables.get_real(r, None, None) {
                    Err(e) if e.kind == VariableErrorKind::NotAvailable => {
                        match provisional.get_or_insert_with(|| {
                            self.build_simulation().map(|sim| {
                                let outputs = sim.outputs();
                                (sim, outputs)
                            })
                        }) {
                            Ok((sim, outputs)) => self.read_real(r, sim, outputs),
                            Err(why) => Err(Refusal::error(format!(
                                "{e}: the current values cannot be simulated: {}",
                                why.message
                            ))),
                        }
                    }
                    other => other.map_err(refuse_variable),
                },
            }?;
            slot.write(x);
        }
        Ok(fmi2OK)
    }

    /// A Real of the running (or provisional) simulation; a non-finite value is
    /// refused.
    fn read_real(
        &self,
        vr: fmi2ValueReference,
        sim: &Simulation,
        outputs: &Outputs,
    ) -> Result<f64, Refusal> {
        let x = self
            .variables
            .get_real(vr, Some(outputs), Some(sim.model().derived()))
            .map_err(refuse_variable)?;
        if x.is_finite() {
            Ok(x)
        } else {
            Err(Refusal::error(format!(
                "value reference {vr} evaluates to {} at t = {} s, which is not a finite                  value",
                Compact(x),
                Compact(sim.time())
            )))
        }
    }

    /// Applies `set` to every (value reference, value) pair on a copy of the
    /// variables and commits the copy only if every element was accepted; the inputs
    /// then reach the simulation at once.
    fn set_all<T: Copy>(
        &mut self,
        vr: &[fmi2ValueReference],
        values: &[T],
        set: impl Fn(&mut Variables, fmi2ValueReference, T, Phase) -> Result<(), Refusal>,
    ) -> Outcome {
        let phase = self.phase();
        let mut updated = self.variables.clone();
        for (&r, &x) in vr.iter().zip(values) {
            set(&mut updated, r, x, phase)?;
        }
        self.variables = updated;
        if let Some(sim) = self.simulation.as_mut() {
            sim.set_inputs(self.variables.inputs);
        }
        Ok(fmi2OK)
    }

    /// fmi2SetReal. After initialisation only inputs can be set; they are handed to
    /// the simulation at once, so that outputs with direct feedthrough (declared in
    /// the ModelStructure) reflect them at the current communication point, and they
    /// are held over the next step.
    pub fn set_real(&mut self, vr: &[fmi2ValueReference], value: &[fmi2Real]) -> Outcome {
        self.set_all(vr, value, |v, r, x, phase| {
            v.set_real(r, x, phase).map_err(refuse_variable)
        })
    }

    pub fn get_integer(
        &mut self,
        vr: &[fmi2ValueReference],
        value: &mut [MaybeUninit<fmi2Integer>],
    ) -> Outcome {
        for (&r, slot) in vr.iter().zip(value.iter_mut()) {
            let x = self.variables.get_integer(r).map_err(refuse_variable)?;
            slot.write(x);
        }
        Ok(fmi2OK)
    }

    pub fn set_integer(&mut self, vr: &[fmi2ValueReference], value: &[fmi2Integer]) -> Outcome {
        self.set_all(vr, value, |v, r, x, phase| {
            v.set_integer(r, x, phase).map_err(refuse_variable)
        })
    }

    pub fn get_boolean(
        &mut self,
        vr: &[fmi2ValueReference],
        value: &mut [MaybeUninit<fmi2Boolean>],
    ) -> Outcome {
        for (&r, slot) in vr.iter().zip(value.iter_mut()) {
            let x = self.variables.get_boolean(r).map_err(refuse_variable)?;
            slot.write(if x { fmi2True } else { fmi2False });
        }
        Ok(fmi2OK)
    }

    pub fn set_boolean(&mut self, vr: &[fmi2ValueReference], value: &[fmi2Boolean]) -> Outcome {
        self.set_all(vr, value, |v, r, x, phase| {
            v.set_boolean(r, x != fmi2False, phase)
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
            let s = self.variables.get_string(r).map_err(refuse_variable)?;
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
        self.set_all(vr, value, |v, r, p, phase| {
            if p.is_null() {
                return Err(Refusal::error(format!(
                    "value reference {r}: the value is a null pointer"
                )));
            }
            // SAFETY: non-null, NUL-terminated by the contract.
            let s = unsafe { CStr::from_ptr(p) }.to_str().map_err(|_| {
                Refusal::error(format!("value reference {r}: the value is not UTF-8"))
            })?;
            v.set_string(r, s, phase).map_err(refuse_variable)
        })
    }

    /// fmi2DoStep from `t_c` over `h`.
    pub fn do_step(&mut self, t_c: f64, h: f64) -> Outcome {
        if !(h.is_finite() && h > 0.0) {
            return Err(Refusal::error(format!(
                "communicationStepSize = {} must be finite and > 0",
                Compact(h)
            )));
        }
        let now = self.clock.now();
        if !same_time(t_c, now) {
            return Err(Refusal::error(format!(
                "currentCommunicationPoint = {} differs from the instance's time {}",
                Compact(t_c),
                Compact(now)
            )));
        }
        let mut next = self.clock.after(h);
        if let Some(stop) = self.stop_time {
            // A step ending within rounding (a few ulps, or 1e-9 of the step) of the stop
            // time ends on it; the communication-point tolerance, relative to |t|, would
            // stretch a 10 ms step to a stop time 100 s away at t = 1e12.
            let end = next.now();
            let snap = TIME_ATOL + 1e-9 * h + 8.0 * f64::EPSILON * stop.abs().max(end.abs());
            if (end - stop).abs() <= snap {
                next = Clock::at(stop);
            } else if next.now() > stop {
                return Err(Refusal::error(format!(
                    "the step from {} by {} ends at {}, after the stop time {}",
                    Compact(now),
                    Compact(h),
                    Compact(next.now()),
                    Compact(stop)
                )));
            }
        }
        // Checked after the stop time is applied: a step that ends at the stop time
        // must still end after its start.
        if next.now() <= now {
            return Err(Refusal::error(format!(
                "communicationStepSize = {} does not advance the time t = {} s in double \
                 precision (the step would end at {})",
                Compact(h),
                Compact(now),
                Compact(next.now())
            )));
        }
        let target = next.now();
        let inputs = self.variables.inputs;
        let Some(sim) = self.simulation.as_mut() else {
            return Err(Refusal::error("no simulation (initialization did not end)"));
        };
        let before = sim.snapshot();
        let stats_before = sim.stats();
        sim.set_inputs(inputs);
        let result = sim.advance_to(target);
        let reached = match result {
            Ok(()) => target,
            Err(SolverError::BudgetExhausted { t, .. }) => t,
            Err(e) => {
                sim.restore(&before);
                return Err(Refusal::failure(format!(
                    "the integration from t = {} to {} failed: {e}; the instance keeps the \
                     state at t = {}",
                    Compact(now),
                    Compact(target),
                    Compact(now)
                )));
            }
        };
        if let Some(why) = non_finite_result(sim) {
            sim.restore(&before);
            return Err(Refusal::failure(format!(
                "the step from t = {} to {} gives a non-finite result ({why}); the instance \
                 keeps the state at t = {}",
                Compact(now),
                Compact(target),
                Compact(now)
            )));
        }
        let stats = sim.stats();
        if self.logger.is_enabled(Category::Events) {
            let message = format!(
                "fmi2DoStep: t = {} -> {}: {} steps, {} rejected, {} right-hand-side calls \
                 (total {} / {} / {})",
                Compact(now),
                Compact(reached),
                stats.steps.saturating_sub(stats_before.steps),
                stats.rejected.saturating_sub(stats_before.rejected),
                stats.rhs_calls.saturating_sub(stats_before.rhs_calls),
                stats.steps,
                stats.rejected,
                stats.rhs_calls
            );
            self.logger.log(fmi2OK, Category::Events, &message);
        }
        if let Err(e) = result {
            if reached > now {
                self.clock = Clock::at(reached);
            }
            // The instance stays at the later of its time and the integrator's (the
            // integrator may sit on an RK4 grid point just before the instance's time).
            // (`now` when they are equal: `max` may pick +0 over the instance's −0.)
            self.last_successful_time = if reached > now { reached } else { now };
            return Err(Refusal::step_discarded(format!(
                "the step from t = {} to {} ended early: {e} (parameter max_steps_per_call); \
                 the instance stays at fmi2LastSuccessfulTime = {} s",
                Compact(now),
                Compact(target),
                Compact(self.last_successful_time)
            )));
        }
        self.clock = next;
        self.last_successful_time = target;
        Ok(fmi2OK)
    }

    /// fmi2GetXxxStatus for a kind this FMU cannot answer: fmi2Discard.
    fn no_status(&self, kind: fmi2StatusKind) -> Refusal {
        let what = if kind == fmi2DoStepStatus || kind == fmi2PendingStatus {
            "is only available after fmi2DoStep returned fmi2Pending, and this FMU does not \
             run asynchronous steps"
        } else if kind == fmi2LastSuccessfulTime {
            "is a Real status (use fmi2GetRealStatus)"
        } else if kind == fmi2Terminated {
            "is a Boolean status (use fmi2GetBooleanStatus)"
        } else {
            "is not a status kind of FMI 2.0"
        };
        Refusal::discard(format!("status kind {kind} {what}"))
    }

    pub fn get_status(&self, kind: fmi2StatusKind) -> Outcome {
        Err(self.no_status(kind))
    }

    pub fn get_real_status(
        &self,
        kind: fmi2StatusKind,
        value: &mut MaybeUninit<fmi2Real>,
    ) -> Outcome {
        if kind != fmi2LastSuccessfulTime {
            return Err(self.no_status(kind));
        }
        value.write(self.last_successful_time);
        Ok(fmi2OK)
    }

    pub fn get_integer_status(&self, kind: fmi2StatusKind) -> Outcome {
        Err(self.no_status(kind))
    }

    /// fmi2Terminated: the FMU never asks the master to end the simulation.
    pub fn get_boolean_status(
        &self,
        kind: fmi2StatusKind,
        value: &mut MaybeUninit<fmi2Boolean>,
    ) -> Outcome {
        if kind != fmi2Terminated {
            return Err(self.no_status(kind));
        }
        value.write(fmi2False);
        Ok(fmi2OK)
    }

    pub fn get_string_status(&self, kind: fmi2StatusKind) -> Outcome {
        Err(self.no_status(kind))
    }
}

/// fmi2Instantiate: a new instance, or null (with the reason logged if the host gave
/// a logger) when the arguments are not for this FMU.
///
/// # Safety
/// `instance_name` and `guid` are null or NUL-terminated strings; `functions` is null
/// or points to valid callbacks, whose logger and environment stay valid for the
/// instance's lifetime.
pub unsafe fn instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    functions: *const fmi2CallbackFunctions,
    logging_on: bool,
) -> Option<Box<Instance>> {
    // SAFETY: null or valid by the contract.
    let callbacks = unsafe { functions.as_ref() };
    let (callback, environment) = callbacks.map_or((None, std::ptr::null_mut()), |f| {
        (f.logger, f.componentEnvironment)
    });
    // SAFETY: null or NUL-terminated by the contract.
    let name = (!instance_name.is_null()).then(|| unsafe { CStr::from_ptr(instance_name) });
    let logger = Logger::new(
        callback,
        environment,
        name.map(CStr::to_owned).unwrap_or_default(),
        logging_on,
    );
    let refuse = |message: String| {
        logger.log(
            fmi2Error,
            Category::StatusError,
            &format!("fmi2Instantiate: {message}"),
        );
        None
    };
    if name.is_none() {
        return refuse("instanceName is a null pointer".into());
    }
    if fmu_type != fmi2CoSimulation {
        return refuse(format!(
            "fmuType = {fmu_type}{}, but this FMU implements Co-Simulation only (fmuType = {fmi2CoSimulation})",
            if fmu_type == fmi2ModelExchange { " (ModelExchange)" } else { "" }
        ));
    }
    // SAFETY: null or NUL-terminated by the contract.
    let given = (!guid.is_null()).then(|| unsafe { CStr::from_ptr(guid) });
    if given.map(CStr::to_bytes) != Some(GUID.as_bytes()) {
        return refuse(format!(
            "fmuGUID = {} does not match this FMU's GUID {GUID}",
            given.map_or("(null)".into(), CStr::to_string_lossy)
        ));
    }
    if logger.is_enabled(Category::Calls) {
        let message = format!(
            "fmi2Instantiate(instanceName = \"{}\", fmuType = {fmu_type}, fmuGUID = {GUID}, loggingOn = {logging_on})",
            logger.instance_name().to_string_lossy()
        );
        logger.log(fmi2OK, Category::Calls, &message);
    }
    Some(Box::new(Instance::new(logger)))
}
