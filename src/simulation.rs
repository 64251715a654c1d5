//! A simulation run: the gear model with its load, integrated by the chosen
//! Runge–Kutta method from one communication point to the next.
//!
//! This is the core's single entry point for the FMI layer, the command line and
//! the analyses. It knows nothing of FMI.
//!
//! Error control of the adaptive solver (Dormand–Prince 5(4)): a step is accepted
//! when `‖(y5 − y4)_i / (atol_i + rtol·|y_i|)‖_rms ≤ 1` with `atol_i = rtol·s_i`,
//! where `s_i` is the natural scale of component `i`: a mesh cycle `2π/zr` for the
//! carrier angles, `ℓ = max(b_sp, F_rated/k̄sp)` for the elastic line-of-action
//! coordinates, and those times `ωn` for the rates.
//!
//! The integrator runs in time relative to the start, `τ = t − t0` (the model sees
//! `t0 + τ`): its round-off limits and RK4's step grid then depend on how long the
//! simulation has run, not on the calendar, so a start time of 1e12 s (or epoch
//! seconds, 1.7e9) integrates as well as 0. RK4's grid is anchored at `t0`.
//!
//! Work per call is bounded: each [`Simulation::advance_to`] takes at most
//! `max_steps_per_call` trial steps ([`SolverSettings::max_steps_per_call`], default
//! 200,000: 50 s at the default `max_step`, 20 s at the default `rk4_step`, well
//! under a second of work),
//! then stops at the last completed step with [`SolverError::BudgetExhausted`].
//!
//! A parameter set is refused (with the parameter named) unless the absolute
//! tolerances `atol_i = rtol·s_i`, the scales `s_i` and the initial state are finite
//! and the tolerances are positive normal doubles.
//!
//! Outputs after a step cost no evaluation of their own with the adaptive solver
//! and the guarded RK4: their last stage is the derivative at the new point (first
//! same as last), and the step that lands on the target evaluates the outputs with it
//! ([`crate::solver::OdeSystem::derivatives_at_target`]). [`Simulation::outputs`]
//! returns them while the time and state are bit for bit those they were evaluated
//! at and no input has been set since (not for source 8, whose main-shaft angle
//! moves on at the communication point); otherwise it evaluates afresh. Whether
//! they are all finite is judged as they are kept, from the values in registers
//! ([`Simulation::outputs_known_finite`]), so that the FMU's check after a step
//! neither copies nor reads them (`docs/DECISIONS.md`, "What the FMI overhead at
//! 1 ms steps is").
//!
//! RK4 and the guarded RK4 see the model through `SharingLoad`: the load, a
//! function of time alone while the inputs hold, is evaluated once per time and
//! shared by the stages at that time (the same bits; `docs/DECISIONS.md`).
//!
//! The default largest step, 0.25 ms, keeps `h·ω` of the stiffest mode (856 Hz for
//! the defaults) at 1.3, inside Dormand–Prince's stability region (|hλ| ≲ 3.3):
//! with larger steps round-off in a steady state grows until the error control
//! catches it, leaving tolerance-level chatter in the mesh forces.

use std::cell::Cell;
use std::f64::consts::PI;

use crate::load::{LoadInputs, LoadPoint};
use crate::model::dynamics::index;
use crate::model::modes;
use crate::model::{GearModel, LoadSource, Outputs, ParamError, Params, State, PLANETS, STATES};
use crate::solver::{
    avx, DormandPrince, GuardedRk4, Integrator, OdeSystem, Rk4, Snapshot, SolverError, SolverStats,
    Tolerances, Vector,
};
use fmi2_export::compact::Compact;

/// Which integrator advances the model (FMU Enumeration `solver`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolverKind {
    /// Embedded Dormand–Prince 5(4) with step-size control (default).
    Adaptive = 1,
    /// Classical RK4 with the fixed step `rk4_step`.
    Rk4 = 2,
    /// RK4 with the fixed step `rk4_step` where every mesh is firmly in contact,
    /// Dormand–Prince (`rtol`, `max_step`) over the steps where a mesh may be near
    /// its backlash edges ([`GuardedRk4`]).
    Rk4Guarded = 3,
}

impl SolverKind {
    /// The kind with FMU value `value`.
    pub fn from_value(value: i32) -> Option<SolverKind> {
        match value {
            1 => Some(SolverKind::Adaptive),
            2 => Some(SolverKind::Rk4),
            3 => Some(SolverKind::Rk4Guarded),
            _ => None,
        }
    }
}

/// Integrator settings (FMU parameters `solver`, `rtol`, `max_step`, `rk4_step`,
/// `max_steps_per_call`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverSettings {
    pub kind: SolverKind,
    /// Relative tolerance of the adaptive solver.
    pub rtol: f64,
    /// Largest step of the adaptive solver \[s\].
    pub max_step: f64,
    /// Fixed step of RK4 \[s\].
    pub rk4_step: f64,
    /// Budget of trial steps (accepted and rejected) of one `advance_to`, ≥ 1.
    pub max_steps_per_call: i32,
}

/// Default of [`SolverSettings::max_steps_per_call`].
pub const DEFAULT_MAX_STEPS_PER_CALL: i32 = 200_000;

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            kind: SolverKind::Adaptive,
            rtol: 1e-6,
            max_step: 2.5e-4,
            rk4_step: 1e-4,
            max_steps_per_call: DEFAULT_MAX_STEPS_PER_CALL,
        }
    }
}

impl SolverSettings {
    /// Refuses settings outside their declared ranges ([`crate::model::ranges`]).
    pub fn check(&self) -> Result<(), ParamError> {
        use crate::model::ranges as r;
        r::RTOL.check(self.rtol)?;
        r::MAX_STEP.check(self.max_step)?;
        r::RK4_STEP.check(self.rk4_step)?;
        r::MAX_STEPS_PER_CALL.check(self.max_steps_per_call)
    }
}

#[derive(Clone, Debug)]
enum Stepper {
    Adaptive(DormandPrince<STATES>),
    Rk4(Rk4<STATES>),
    Guarded(GuardedRk4<STATES>),
}

/// Everything needed to continue a simulation bit-identically.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationSnapshot {
    /// Start time `t0` of the simulation (the integrator's time is relative to it).
    pub origin: f64,
    pub inputs: LoadInputs,
    pub omega_ref: f64,
    /// The main shaft's rotor angle at the snapshot's time (source 8; 0 otherwise).
    pub shaft_angle: f64,
    /// The integrator, in time relative to `origin`.
    pub integrator: Snapshot<STATES>,
}

/// The model, its inputs and its integrator.
#[derive(Clone, Debug)]
pub struct Simulation {
    model: GearModel,
    settings: SolverSettings,
    /// Start time `t0`.
    origin: f64,
    stepper: Stepper,
    /// The outputs evaluated with the last stage of the last step, while the
    /// simulation is still at that point with the same inputs: `advance_to` keeps
    /// them only if its last landing evaluation was at the point it ended at (time
    /// and state bit for bit), and every other change of the state or the inputs
    /// drops them.
    kept: Option<KeptOutputs>,
    /// Whether the integrator runs in its AVX copy where the processor has AVX
    /// ([`crate::solver::avx`]; the same bits either way).
    avx: bool,
}

/// Outputs at the relative time `tau` and state `y`.
#[derive(Clone, Copy, Debug)]
struct KeptOutputs {
    tau: f64,
    y: State,
    outputs: Outputs,
    /// Whether every field of `outputs` is finite, judged as they were evaluated.
    finite: bool,
}

/// The model seen by the integrator, in time relative to `origin`; the main shaft's
/// angle holds at the relative time `shaft_epoch` (the start of the step). Keeps
/// the outputs of the last evaluation at the target of the call in `at_target`
/// (the simulation's own `kept`, written in place).
struct FromOrigin<'a> {
    model: &'a GearModel,
    origin: f64,
    shaft_epoch: f64,
    at_target: &'a Cell<Option<KeptOutputs>>,
}

impl OdeSystem<STATES> for FromOrigin<'_> {
    #[inline(always)]
    fn derivatives(&self, tau: f64, y: &Vector<STATES>) -> Vector<STATES> {
        self.model
            .derivatives_at(self.origin + tau, tau - self.shaft_epoch, y)
    }

    #[inline(always)]
    fn tolerance_scale(&self, y: &Vector<STATES>) -> f64 {
        self.model.tolerance_scale(y)
    }

    #[inline(always)]
    fn derivatives_at_target(&self, tau: f64, y: &Vector<STATES>) -> Vector<STATES> {
        self.keep_outputs(tau, y, self.model.load_at(self.origin + tau))
    }
}

impl FromOrigin<'_> {
    /// The derivative at the target, keeping the outputs of the same evaluation.
    /// (Always inlined, as the whole evaluation down to the mesh excitation: inside
    /// the integrators' AVX copy, so that its fused multiply-adds are instructions.)
    #[inline(always)]
    fn keep_outputs(&self, tau: f64, y: &Vector<STATES>, load: LoadPoint) -> Vector<STATES> {
        let (dy, outputs) =
            self.model
                .derivatives_and_outputs_with(load, tau - self.shaft_epoch, y);
        self.at_target.set(Some(KeptOutputs {
            tau,
            y: *y,
            finite: outputs.all_finite(),
            outputs,
        }));
        dy
    }
}

/// [`FromOrigin`] with the load shared by the evaluations at one time (RK4's two
/// midpoint stages, a step's last stage and the next step's first): the load is a
/// function of the time alone while the inputs hold, which they do for one
/// `advance_to`, so it gives the same bits as evaluating it again. For RK4 and the
/// guarded RK4, half of whose evaluations find it: the cyclic load's sine was 15 %
/// of the time of a bifurcation sweep. (Not for Dormand–Prince, where one evaluation
/// in six would: its integration measured 4 % slower with it.)
struct SharingLoad<'a, 'b> {
    system: &'b FromOrigin<'a>,
    /// The last load evaluated, with its relative time's bits.
    last: Cell<Option<(u64, LoadPoint)>>,
}

impl<'a, 'b> SharingLoad<'a, 'b> {
    fn new(system: &'b FromOrigin<'a>) -> Self {
        SharingLoad {
            system,
            last: Cell::new(None),
        }
    }

    #[inline(always)]
    fn load_at(&self, tau: f64) -> LoadPoint {
        if let Some((key, load)) = self.last.get() {
            if key == tau.to_bits() {
                return load;
            }
        }
        let load = self.system.model.load_at(self.system.origin + tau);
        self.last.set(Some((tau.to_bits(), load)));
        load
    }
}

impl OdeSystem<STATES> for SharingLoad<'_, '_> {
    #[inline(always)]
    fn derivatives(&self, tau: f64, y: &Vector<STATES>) -> Vector<STATES> {
        let system = self.system;
        system
            .model
            .derivatives_with(self.load_at(tau), tau - system.shaft_epoch, y)
    }

    #[inline(always)]
    fn tolerance_scale(&self, y: &Vector<STATES>) -> f64 {
        self.system.tolerance_scale(y)
    }

    #[inline(always)]
    fn derivatives_at_target(&self, tau: f64, y: &Vector<STATES>) -> Vector<STATES> {
        self.system.keep_outputs(tau, y, self.load_at(tau))
    }
}

impl Simulation {
    /// Validates parameters and settings and starts in the quasi-static equilibrium
    /// of the initial load at `t0`.
    pub fn new(
        params: Params,
        settings: SolverSettings,
        inputs: LoadInputs,
        t0: f64,
    ) -> Result<Simulation, ParamError> {
        settings.check()?;
        if !t0.is_finite() {
            return Err(ParamError {
                name: "startTime",
                value: Compact(t0).to_string(),
                allowed: "a finite time".into(),
            });
        }
        let mut model = GearModel::new(params, inputs)?;
        let (angle, _) = model.shaft_angle();
        model.set_shaft_angle(angle, t0);
        let y0 = model.initial_state(t0);
        if let Some(i) = y0.iter().position(|x| !x.is_finite()) {
            return Err(ParamError {
                name: "k_sp",
                value: Compact(model.params().k_sp).to_string(),
                allowed: format!(
                    "a parameter set whose quasi-static initial state is finite (component {i} is {})",
                    Compact(y0[i])
                ),
            });
        }
        let budget = settings.max_steps_per_call as u64;
        let mut stepper = match settings.kind {
            SolverKind::Adaptive => Stepper::Adaptive(DormandPrince::new(
                0.0,
                y0,
                tolerances(&model, settings.rtol)?,
                settings.max_step,
            )),
            SolverKind::Rk4 => Stepper::Rk4(Rk4::new(0.0, y0, settings.rk4_step)),
            SolverKind::Rk4Guarded => Stepper::Guarded(GuardedRk4::new(
                0.0,
                y0,
                settings.rk4_step,
                tolerances(&model, settings.rtol)?,
                settings.max_step,
            )),
        };
        match &mut stepper {
            Stepper::Adaptive(s) => s.set_step_budget(budget),
            Stepper::Rk4(s) => s.set_step_budget(budget),
            Stepper::Guarded(s) => s.set_step_budget(budget),
        }
        let mut sim = Simulation {
            model,
            settings,
            origin: t0,
            stepper,
            kept: None,
            avx: true,
        };
        sim.set_origin(t0);
        Ok(sim)
    }

    /// A simulation of `params` and `settings` continuing from `snapshot`.
    pub fn from_snapshot(
        params: Params,
        settings: SolverSettings,
        snapshot: &SimulationSnapshot,
    ) -> Result<Simulation, ParamError> {
        let mut sim = Simulation::new(params, settings, snapshot.inputs, snapshot.origin)?;
        sim.restore(snapshot);
        Ok(sim)
    }

    /// Runs the integrator in its AVX copy (`true`, the default) where the processor has AVX,
    /// or always in the baseline x86-64 copy (`false`): the results are the same
    /// bits; for tests and benchmarks that compare the two.
    pub fn set_avx(&mut self, enabled: bool) {
        self.avx = enabled;
    }

    pub fn model(&self) -> &GearModel {
        &self.model
    }

    pub fn settings(&self) -> &SolverSettings {
        &self.settings
    }

    /// The error tolerances of the adaptive solver and of the guarded RK4: `rtol`
    /// and the absolute tolerances from the model's natural scales (module docs).
    pub fn tolerances(&self) -> Tolerances<STATES> {
        tolerances(&self.model, self.settings.rtol)
            .expect("the tolerances were checked when the simulation was built")
    }

    /// Start time `t0` \[s\].
    pub fn origin(&self) -> f64 {
        self.origin
    }

    /// Current time \[s\].
    pub fn time(&self) -> f64 {
        self.origin + self.relative_time()
    }

    /// Current state.
    pub fn state(&self) -> &State {
        match &self.stepper {
            Stepper::Adaptive(s) => s.state(),
            Stepper::Rk4(s) => s.state(),
            Stepper::Guarded(s) => s.state(),
        }
    }

    /// Sets the inputs held from now to the next communication point. (The same
    /// inputs again, bit for bit, change nothing: the outputs kept at this point
    /// stay.)
    pub fn set_inputs(&mut self, inputs: LoadInputs) {
        if !same_bits(&inputs.to_array(), &self.model.inputs().to_array()) {
            self.model.set_inputs(inputs);
            self.kept = None;
        }
    }

    /// Integrates exactly to `t_end` (at most `max_steps_per_call` trial steps).
    /// Times in the error are absolute.
    /// The main shaft's angle moves on to the time reached (also when the call fails).
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), SolverError> {
        let shaft_epoch = self.relative_time();
        // The outputs kept by the last call's landing evaluation are those of this
        // very point with the same inputs (nothing has changed since, and not source
        // 8): Dormand–Prince may start from that evaluation's derivative.
        if self.kept.is_some() {
            if let Stepper::Adaptive(s) = &mut self.stepper {
                s.continue_unchanged();
            }
        }
        let kept = Cell::from_mut(&mut self.kept);
        kept.set(None);
        let system = FromOrigin {
            model: &self.model,
            origin: self.origin,
            shaft_epoch,
            at_target: kept,
        };
        let tau_end = t_end - self.origin;
        // Each integrator in its AVX copy where the processor has one (`solver::avx`);
        // the guarded RK4's Dormand–Prince intervals are inlined into its copy.
        let result = match &mut self.stepper {
            Stepper::Adaptive(s) => avx::advance(s, &system, tau_end, self.avx),
            Stepper::Rk4(s) => avx::advance(s, &SharingLoad::new(&system), tau_end, self.avx),
            Stepper::Guarded(s) => avx::advance(s, &SharingLoad::new(&system), tau_end, self.avx),
        };
        let reached = self.relative_time();
        // Kept only where the landing evaluation was at the point reached (not after
        // a rejected landing trial, a failed call or a call without a step). Moving
        // the main shaft's angle on changes how the outputs are computed (its time
        // is measured from there): nothing is kept for source 8.
        if !self.kept_at_current_point()
            || self.model.params().load_source == LoadSource::ShaftCoupled
        {
            self.kept = None;
        }
        if reached != shaft_epoch {
            let now = self.time();
            self.model.advance_shaft(reached - shaft_epoch, now);
        }
        result.map_err(|e| self.absolute(e))
    }

    /// Measures the integrator's time from `t0`; the RK4 grid's landing tolerance
    /// covers the rounding of the absolute times at `|t0|` ([`crate::solver::rk4`]).
    fn set_origin(&mut self, t0: f64) {
        self.origin = t0;
        match &mut self.stepper {
            Stepper::Adaptive(_) => {}
            Stepper::Rk4(s) => s.set_time_origin(t0),
            Stepper::Guarded(s) => s.set_time_origin(t0),
        }
    }

    /// The integrator's time, relative to the start \[s\].
    fn relative_time(&self) -> f64 {
        match &self.stepper {
            Stepper::Adaptive(s) => s.time(),
            Stepper::Rk4(s) => s.time(),
            Stepper::Guarded(s) => s.time(),
        }
    }

    /// `e` with its times made absolute.
    fn absolute(&self, e: SolverError) -> SolverError {
        let t0 = self.origin;
        match e {
            SolverError::NonFinite { t } => SolverError::NonFinite { t: t0 + t },
            SolverError::StepTooSmall { t, h } => SolverError::StepTooSmall { t: t0 + t, h },
            SolverError::TargetBehind { t, t_end } => SolverError::TargetBehind {
                t: t0 + t,
                t_end: t0 + t_end,
            },
            SolverError::BudgetExhausted { t, steps } => {
                SolverError::BudgetExhausted { t: t0 + t, steps }
            }
            SolverError::GridTooLong { t, h } => SolverError::GridTooLong { t: t0 + t, h },
        }
    }

    /// The outputs at the current time.
    pub fn outputs(&self) -> Outputs {
        // The kept outputs are those of this very point (`kept`), bit for bit what a
        // new evaluation gives.
        match &self.kept {
            Some(kept) => kept.outputs,
            None => {
                // In the integrators' machine-code copy where there is one: outside
                // it the model's fused multiply-adds are library calls.
                #[cfg(target_arch = "x86_64")]
                if self.avx && avx::available() {
                    // SAFETY: the processor supports AVX, AVX2 and FMA (checked just
                    // above).
                    return unsafe { self.evaluate_outputs_with_avx() };
                }
                self.evaluate_outputs()
            }
        }
    }

    /// The outputs evaluated at the current time (the main shaft's angle always
    /// holds there).
    #[inline(always)]
    fn evaluate_outputs(&self) -> Outputs {
        self.model.outputs_at(self.time(), 0.0, self.state())
    }

    /// [`Simulation::evaluate_outputs`] compiled as the integrators' AVX copy is.
    ///
    /// # Safety
    /// The processor must support AVX, AVX2 and FMA.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx,avx2,fma")]
    unsafe fn evaluate_outputs_with_avx(&self) -> Outputs {
        self.evaluate_outputs()
    }

    /// Whether the outputs at the current time are known to be finite without
    /// evaluating or reading them: those the last step evaluated here were found
    /// finite, every field, as they were evaluated. `false` where that is not known.
    pub fn outputs_known_finite(&self) -> bool {
        self.kept.as_ref().is_some_and(|kept| kept.finite)
    }

    /// Whether the kept outputs, if any, were evaluated at the integrator's time and
    /// state, bit for bit. (Judged once per `advance_to`, at its end, where the
    /// outputs are kept or dropped.)
    fn kept_at_current_point(&self) -> bool {
        let (tau, y) = (self.relative_time(), self.state());
        self.kept
            .as_ref()
            .is_none_or(|kept| kept.tau.to_bits() == tau.to_bits() && same_bits(&kept.y, y))
    }

    /// What a failed [`Simulation::advance_to`] says: the solver's error and, where
    /// the state of fixed-step RK4 became non-finite, the step against RK4's
    /// stability limit `|h λ| ≤ 2√2` on the imaginary axis for the stiffest mode of
    /// the linearised stage ([`crate::model::modes`]: mean mesh stiffness, no
    /// damping; the stiffness's peaks, the damping and a stiff main shaft lower
    /// the limit), so that the parameter to change is named with its value.
    pub fn failure_message(&self, e: &SolverError) -> String {
        let (SolverError::NonFinite { .. }, SolverKind::Rk4) = (e, self.settings.kind) else {
            return e.to_string();
        };
        let model = &self.model;
        let frequencies = modes::natural_frequencies(model.params(), model.derived(), PLANETS);
        let omega = 2.0 * PI * frequencies.last().copied().unwrap_or(0.0);
        let h = self.settings.rk4_step;
        format!(
            "{e}: the fixed step rk4_step = {} s may be beyond RK4's stability limit \
             (the stiffest undamped mode of these parameters, at the mean mesh stiffness, \
             is {} rad/s: h·ω = {} against RK4's 2.83, which the stiffness's peaks, the \
             damping and a stiff main shaft lower); choose a smaller rk4_step or solver \
             = 1 (adaptive) or 3 (rk4_guarded)",
            Compact(h),
            Compact(omega),
            Compact(h * omega)
        )
    }

    /// Integrator work counters.
    pub fn stats(&self) -> SolverStats {
        match &self.stepper {
            Stepper::Adaptive(s) => s.stats(),
            Stepper::Rk4(s) => s.stats(),
            Stepper::Guarded(s) => s.stats(),
        }
    }

    /// Everything needed to continue from here.
    pub fn snapshot(&self) -> SimulationSnapshot {
        SimulationSnapshot {
            origin: self.origin,
            inputs: *self.model.inputs(),
            omega_ref: self.model.omega_ref(),
            shaft_angle: self.model.shaft_angle().0,
            integrator: match &self.stepper {
                Stepper::Adaptive(s) => s.snapshot(),
                Stepper::Rk4(s) => s.snapshot(),
                Stepper::Guarded(s) => s.snapshot(),
            },
        }
    }

    /// Continues from a snapshot of a simulation with the same parameters and settings.
    pub fn restore(&mut self, snapshot: &SimulationSnapshot) {
        self.kept = None;
        self.set_origin(snapshot.origin);
        self.model.set_inputs(snapshot.inputs);
        self.model.set_omega_ref(snapshot.omega_ref);
        match &mut self.stepper {
            Stepper::Adaptive(s) => s.restore(&snapshot.integrator),
            Stepper::Rk4(s) => s.restore(&snapshot.integrator),
            Stepper::Guarded(s) => s.restore(&snapshot.integrator),
        }
        let now = self.time();
        self.model.set_shaft_angle(snapshot.shaft_angle, now);
    }
}

/// Whether `a` and `b` (two states, or two sets of inputs as arrays) are the same
/// bit for bit (an `or` of the differing bits of all components, without a branch
/// per component: it runs at every communication step).
fn same_bits<'a, V: ?Sized>(a: &'a V, b: &'a V) -> bool
where
    &'a V: IntoIterator<Item = &'a f64>,
{
    a.into_iter()
        .zip(b)
        .fold(0, |differ, (x, y)| differ | (x.to_bits() ^ y.to_bits()))
        == 0
}

/// Per-component absolute tolerances from the natural scales of the model, refused
/// (naming the parameter that sets the scale) unless they are positive normal doubles.
fn tolerances(model: &GearModel, rtol: f64) -> Result<Tolerances<STATES>, ParamError> {
    let p = model.params();
    let d = model.derived();
    let angle = 2.0 * PI / p.z_r as f64;
    let static_deflection = d.rated_mesh_force / p.k_sp;
    let length = p.b_sp.max(static_deflection);
    // The parameter that sets the length scale, for the message.
    let (length_name, length_value) = if p.b_sp >= static_deflection {
        ("b_sp", p.b_sp)
    } else {
        ("k_sp", p.k_sp)
    };
    let mut atol = [0.0; STATES];
    atol[index::THETA_NOM] = rtol * angle;
    atol[index::THETA_DEV] = rtol * angle;
    atol[index::OMEGA_DEV] = rtol * angle * d.omega_n;
    for i in 0..=PLANETS {
        atol[index::W_S + i] = rtol * length;
        atol[index::DW_S + i] = rtol * length * d.omega_n;
    }
    let usable = |x: f64| x.is_finite() && x >= f64::MIN_POSITIVE;
    if let Some(bad) = atol.iter().copied().find(|&a| !usable(a)) {
        let (name, value) = if !usable(rtol * length) || !usable(rtol * length * d.omega_n) {
            (length_name, length_value)
        } else {
            ("rtol", rtol)
        };
        return Err(ParamError {
            name,
            value: Compact(value).to_string(),
            allowed: format!(
                "a parameter set whose absolute tolerances rtol·scale are positive finite doubles (scales: mesh cycle {} rad, length max(b_sp, F_rated/k_sp) = {} m, omega_n = {} rad/s; got {})",
                Compact(angle),
                Compact(length),
                Compact(d.omega_n),
                Compact(bad)
            ),
        });
    }
    Ok(Tolerances { rtol, atol })
}

#[cfg(test)]
mod tests {
    use super::{same_bits, State};

    /// Bit-for-bit equality: signed zeros differ, a NaN equals its own bits, and a
    /// difference in any one component (its lowest bit) is found.
    #[test]
    fn same_bits_compares_every_component_bit_for_bit() {
        let a = State::from_fn(|i, _| 1.0 + i as f64);
        assert!(same_bits(&a, &a));
        for i in 0..a.len() {
            let mut b = a;
            b[i] = f64::from_bits(a[i].to_bits() ^ 1);
            assert!(!same_bits(&a, &b), "component {i}");
        }
        let (mut z, mut nz) = (a, a);
        z[3] = 0.0;
        nz[3] = -0.0;
        assert!(!same_bits(&z, &nz));
        let mut nan = a;
        nan[5] = f64::NAN;
        assert!(same_bits(&nan, &nan));
    }
}
