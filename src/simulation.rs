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
//! The default largest step, 0.25 ms, keeps `h·ω` of the stiffest mode (856 Hz for
//! the defaults) at 1.3, inside Dormand–Prince's stability region (|hλ| ≲ 3.3):
//! with larger steps round-off in a steady state grows until the error control
//! catches it, leaving tolerance-level chatter in the mesh forces.

use std::f64::consts::PI;

use crate::load::LoadInputs;
use crate::model::dynamics::index;
use crate::model::{GearModel, Outputs, ParamError, Params, State, PLANETS, STATES};
use crate::solver::{
    DormandPrince, Integrator, Rk4, Snapshot, SolverError, SolverStats, Tolerances,
};

/// Which integrator advances the model (FMU Enumeration `solver`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolverKind {
    /// Embedded Dormand–Prince 5(4) with step-size control (default).
    Adaptive = 1,
    /// Classical RK4 with the fixed step `rk4_step`.
    Rk4 = 2,
}

impl SolverKind {
    /// The kind with FMU value `value`.
    pub fn from_value(value: i32) -> Option<SolverKind> {
        match value {
            1 => Some(SolverKind::Adaptive),
            2 => Some(SolverKind::Rk4),
            _ => None,
        }
    }
}

/// Integrator settings (FMU parameters `solver`, `rtol`, `max_step`, `rk4_step`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverSettings {
    pub kind: SolverKind,
    /// Relative tolerance of the adaptive solver.
    pub rtol: f64,
    /// Largest step of the adaptive solver [s].
    pub max_step: f64,
    /// Fixed step of RK4 [s].
    pub rk4_step: f64,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            kind: SolverKind::Adaptive,
            rtol: 1e-6,
            max_step: 2.5e-4,
            rk4_step: 1e-4,
        }
    }
}

impl SolverSettings {
    /// Refuses settings outside their declared ranges ([`crate::model::ranges`]).
    pub fn check(&self) -> Result<(), ParamError> {
        use crate::model::ranges as r;
        r::RTOL.check(self.rtol)?;
        r::MAX_STEP.check(self.max_step)?;
        r::RK4_STEP.check(self.rk4_step)
    }
}

#[derive(Clone, Debug)]
enum Stepper {
    Adaptive(DormandPrince<STATES>),
    Rk4(Rk4<STATES>),
}

/// Everything needed to continue a simulation bit-identically.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationSnapshot {
    pub inputs: LoadInputs,
    pub omega_ref: f64,
    pub integrator: Snapshot<STATES>,
}

/// The model, its inputs and its integrator.
#[derive(Clone, Debug)]
pub struct Simulation {
    model: GearModel,
    settings: SolverSettings,
    stepper: Stepper,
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
        let model = GearModel::new(params, inputs)?;
        let y0 = model.initial_state(t0);
        let stepper = match settings.kind {
            SolverKind::Adaptive => Stepper::Adaptive(DormandPrince::new(
                t0,
                y0,
                tolerances(&model, settings.rtol),
                settings.max_step,
            )),
            SolverKind::Rk4 => Stepper::Rk4(Rk4::new(t0, y0, settings.rk4_step)),
        };
        Ok(Simulation {
            model,
            settings,
            stepper,
        })
    }

    pub fn model(&self) -> &GearModel {
        &self.model
    }

    pub fn settings(&self) -> &SolverSettings {
        &self.settings
    }

    /// Current time [s].
    pub fn time(&self) -> f64 {
        match &self.stepper {
            Stepper::Adaptive(s) => s.time(),
            Stepper::Rk4(s) => s.time(),
        }
    }

    /// Current state.
    pub fn state(&self) -> &State {
        match &self.stepper {
            Stepper::Adaptive(s) => s.state(),
            Stepper::Rk4(s) => s.state(),
        }
    }

    /// Sets the inputs held from now to the next communication point.
    pub fn set_inputs(&mut self, inputs: LoadInputs) {
        self.model.set_inputs(inputs);
    }

    /// Integrates exactly to `t_end`.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), SolverError> {
        match &mut self.stepper {
            Stepper::Adaptive(s) => s.advance_to(&self.model, t_end),
            Stepper::Rk4(s) => s.advance_to(&self.model, t_end),
        }
    }

    /// The outputs at the current time.
    pub fn outputs(&self) -> Outputs {
        self.model.outputs(self.time(), self.state())
    }

    /// Integrator work counters.
    pub fn stats(&self) -> SolverStats {
        match &self.stepper {
            Stepper::Adaptive(s) => s.stats(),
            Stepper::Rk4(s) => s.stats(),
        }
    }

    /// Everything needed to continue from here.
    pub fn snapshot(&self) -> SimulationSnapshot {
        SimulationSnapshot {
            inputs: *self.model.inputs(),
            omega_ref: self.model.omega_ref(),
            integrator: match &self.stepper {
                Stepper::Adaptive(s) => s.snapshot(),
                Stepper::Rk4(s) => s.snapshot(),
            },
        }
    }

    /// Continues from a snapshot of a simulation with the same parameters and settings.
    pub fn restore(&mut self, snapshot: &SimulationSnapshot) {
        self.model.set_inputs(snapshot.inputs);
        self.model.set_omega_ref(snapshot.omega_ref);
        match &mut self.stepper {
            Stepper::Adaptive(s) => s.restore(&snapshot.integrator),
            Stepper::Rk4(s) => s.restore(&snapshot.integrator),
        }
    }
}

/// Per-component absolute tolerances from the natural scales of the model.
fn tolerances(model: &GearModel, rtol: f64) -> Tolerances<STATES> {
    let p = model.params();
    let d = model.derived();
    let angle = 2.0 * PI / p.z_r as f64;
    let length = p.b_sp.max(d.rated_mesh_force / p.k_sp);
    let mut atol = [0.0; STATES];
    atol[index::THETA_NOM] = rtol * angle;
    atol[index::THETA_DEV] = rtol * angle;
    atol[index::OMEGA_DEV] = rtol * angle * d.omega_n;
    for i in 0..=PLANETS {
        atol[index::W_S + i] = rtol * length;
        atol[index::DW_S + i] = rtol * length * d.omega_n;
    }
    Tolerances { rtol, atol }
}
