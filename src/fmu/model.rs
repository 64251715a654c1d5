//! [`PlanetaryGear`]: the core's [`Simulation`] as an [`Fmi2Model`].
//!
//! Built from the [`Variables`] at fmi2ExitInitializationMode (the parameters and
//! solver settings judged as a whole by the core), it advances to each communication
//! point with at most `max_steps_per_call` integrator steps: a spent budget ends the
//! step early (fmi2Discard at the time reached). The outputs are the core's
//! [`Outputs`] and the calculated parameters its `Derived` quantities; they are
//! known finite after a step when the simulation found the outputs it kept finite
//! and the calculated parameters are finite (judged once, when the simulation is
//! built: they are fixed for its life).

use fmi2_export::bytes::{Reader, Writer};
use fmi2_export::{Fmi2Model, SavedTimes, StepResult};

use super::payload;
use super::variables::{
    calculated, calculated_finite, output, Variables, BUILD_ID, GUID, MODEL_NAME,
};
use crate::model::Outputs;
use crate::simulation::{Simulation, SimulationSnapshot};
use crate::solver::SolverError;

/// The FMU's model: one running simulation.
#[derive(Clone, Debug)]
pub struct PlanetaryGear {
    simulation: Simulation,
    /// Whether every calculated parameter is finite: they are fixed for the
    /// simulation's life, so this is judged once, not after every step.
    calculated_finite: bool,
}

impl PlanetaryGear {
    fn new(simulation: Simulation) -> PlanetaryGear {
        let calculated_finite = calculated_finite(simulation.model().derived());
        PlanetaryGear {
            simulation,
            calculated_finite,
        }
    }
}

impl Fmi2Model for PlanetaryGear {
    const GUID: &'static str = GUID;
    const BUILD_ID: &'static str = BUILD_ID;
    const MODEL_NAME: &'static str = MODEL_NAME;
    const STATE_MAGIC: [u8; 8] = payload::MAGIC;
    const STATE_FORMAT_VERSION: u32 = payload::FORMAT_VERSION;

    type Values = Variables;
    type Results = Outputs;
    type Snapshot = SimulationSnapshot;

    fn build(v: &Variables, time: f64) -> Result<Self, String> {
        Simulation::new(v.params.clone(), v.settings, v.inputs, time)
            .map(PlanetaryGear::new)
            .map_err(|e| e.to_string())
    }

    fn set_inputs(&mut self, values: &Variables) {
        self.simulation.set_inputs(values.inputs);
    }

    fn time(&self) -> f64 {
        self.simulation.time()
    }

    fn results(&self) -> Outputs {
        self.simulation.outputs()
    }

    fn result(&self, outputs: &Outputs, vr: u32) -> Option<f64> {
        output(outputs, vr).or_else(|| calculated(self.simulation.model().derived(), vr))
    }

    /// Every field of the outputs (the FMU's outputs and the mesh rates they are
    /// computed from) and every calculated parameter: a `false` is confirmed
    /// variable by variable by the layer.
    fn results_finite(&self, outputs: &Outputs) -> bool {
        outputs.all_finite() && self.calculated_finite
    }

    fn results_known_finite(&self) -> bool {
        self.calculated_finite && self.simulation.outputs_known_finite()
    }

    fn do_step(&mut self, _from: f64, to: f64) -> StepResult {
        match self.simulation.advance_to(to) {
            Ok(()) => StepResult::Done,
            Err(e @ SolverError::BudgetExhausted { t, .. }) => StepResult::Discard {
                reached: t,
                reason: format!("{e} (parameter max_steps_per_call)"),
            },
            Err(e) => StepResult::Error(self.simulation.failure_message(&e)),
        }
    }

    fn step_statistics(&self, before: &SimulationSnapshot) -> Option<String> {
        let (stats, before) = (self.simulation.stats(), before.integrator.stats);
        Some(format!(
            "{} steps, {} rejected, {} right-hand-side calls (total {} / {} / {})",
            stats.steps.saturating_sub(before.steps),
            stats.rejected.saturating_sub(before.rejected),
            stats.rhs_calls.saturating_sub(before.rhs_calls),
            stats.steps,
            stats.rejected,
            stats.rhs_calls
        ))
    }

    fn snapshot(&self) -> SimulationSnapshot {
        self.simulation.snapshot()
    }

    fn rollback(&mut self, snapshot: &SimulationSnapshot) {
        self.simulation.restore(snapshot);
    }

    fn from_snapshot(v: &Variables, snapshot: &SimulationSnapshot) -> Result<Self, String> {
        Simulation::from_snapshot(v.params.clone(), v.settings, snapshot)
            .map(PlanetaryGear::new)
            .map_err(|e| e.to_string())
    }

    fn write_values(values: &Variables, w: &mut Writer) {
        payload::write_values(values, w);
    }

    fn read_values(r: &mut Reader<'_>) -> Result<Variables, String> {
        payload::read_values(r)
    }

    fn write_snapshot(snapshot: &SimulationSnapshot, w: &mut Writer) {
        payload::write_snapshot(snapshot, w);
    }

    fn read_snapshot(r: &mut Reader<'_>) -> Result<SimulationSnapshot, String> {
        payload::read_snapshot(r)
    }

    fn validate_snapshot(
        values: &Variables,
        snapshot: &SimulationSnapshot,
        times: SavedTimes,
    ) -> Result<(), String> {
        payload::validate_snapshot(values, snapshot, times)
    }
}
