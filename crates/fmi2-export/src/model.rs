//! What a model provides to be exported as an FMU: the [`Fmi2Model`] trait.
//!
//! The instance ([`crate::instance::Instance`]) owns the FMI side — the state
//! machine, the time and the stop time, atomic set calls, the logger, FMU states —
//! and reaches the model only through this trait. The model owns its equations, its
//! integrator and its parameters' meaning.

use std::fmt::Debug;

use crate::bytes::{Reader, Writer};
use crate::values::ValueStore;

/// How a communication step of the model ended.
#[derive(Clone, Debug, PartialEq)]
pub enum StepResult {
    /// The model is at the end of the step.
    Done,
    /// The model stopped early at `reached` (for example its budget of integrator
    /// steps is spent) and keeps that state: fmi2Discard, with
    /// `fmi2LastSuccessfulTime` at the time reached. `reason` ends the message
    /// "the step from t = a to b ended early: …".
    Discard { reached: f64, reason: String },
    /// The step failed ("the integration from t = a to b failed: …"); the instance
    /// rolls the model back to the snapshot taken before the step and enters the
    /// state error.
    Error(String),
}

/// Times of a saved FMU state, for the model's own checks of its snapshot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SavedTimes {
    /// The experiment's start time (where the model was built).
    pub start_time: f64,
    /// The instance's time.
    pub time: f64,
}

impl SavedTimes {
    /// Refuses a model time `t` of `owner` (e.g. "rotor") other than the instance's
    /// time, bit for bit.
    pub fn check_time(&self, owner: &str, t: f64) -> Result<(), String> {
        if t.to_bits() == self.time.to_bits() {
            Ok(())
        } else {
            Err(format!(
                "the {owner}'s time {t} is not the instance's time {}",
                self.time
            ))
        }
    }
}

/// A model exported through the FMI 2.0 Co-Simulation interface by
/// [`export_fmi2!`](crate::export_fmi2).
///
/// Life of a model: the instance keeps the host's values in [`Fmi2Model::Values`]
/// until `fmi2ExitInitializationMode`, which calls [`Fmi2Model::build`]; from then on
/// each `fmi2DoStep` calls [`Fmi2Model::do_step`] and outputs are read with
/// [`Fmi2Model::result`]. Every method is called behind the crate's panic boundary,
/// but none should panic: every refusal is a `Result`.
pub trait Fmi2Model: Sized {
    /// The GUID of the model description (generated).
    const GUID: &'static str;
    /// The build ID of the library's sources (generated, `BUILD_ID`): logged by
    /// fmi2Instantiate, which keeps it in the FMU binary, where the packaging tool
    /// looks for it (`fmi2_export::build::sources`).
    const BUILD_ID: &'static str;
    /// The model's name in messages ("not a serialized NAME FMU state").
    const MODEL_NAME: &'static str;
    /// The first 8 bytes of a serialized FMU state of this model.
    const STATE_MAGIC: [u8; 8];
    /// The version of the serialized FMU-state format (envelope and payload);
    /// another version is refused.
    const STATE_FORMAT_VERSION: u32;

    /// The parameters and inputs, set by value reference.
    type Values: ValueStore;
    /// The outputs and calculated parameters, evaluated at most once per state of
    /// the model (after initialisation, each step and fmi2SetFMUstate, and after
    /// inputs are set; after a step whose results the model knows finite, at their
    /// first read) and kept by the instance for fmi2GetReal until the model changes.
    type Results;
    /// A plain-data copy of everything that determines how the model continues
    /// (besides [`Fmi2Model::Values`]).
    type Snapshot: Clone + Debug;

    /// The model for `values`, starting at `time` (fmi2ExitInitializationMode, or a
    /// provisional model for initial unknowns in initialisation mode). An invalid
    /// parameter set is refused with a message naming the parameter, its value and
    /// what is allowed.
    fn build(values: &Self::Values, time: f64) -> Result<Self, String>;

    /// The inputs of `values` were set: they act at once on outputs with direct
    /// feedthrough and are held over the next step.
    fn set_inputs(&mut self, values: &Self::Values);

    /// The model's time (for messages).
    fn time(&self) -> f64;

    /// Evaluates the outputs and calculated parameters.
    fn results(&self) -> Self::Results;

    /// The Real output or calculated parameter `vr` of `results` (`None` if `vr` is
    /// not one).
    fn result(&self, results: &Self::Results, vr: u32) -> Option<f64>;

    /// Whether every output and calculated parameter in `results` is finite: the
    /// check of every step. The default reads each through [`Fmi2Model::result`]; a
    /// model may answer faster from its own fields, but must check exactly the
    /// variables the default does (a `false` is confirmed with the default, which
    /// names the first non-finite one).
    fn results_finite(&self, results: &Self::Results) -> bool {
        <Self::Values as ValueStore>::variables()
            .iter()
            .filter(|v| v.causality.is_result())
            .all(|v| {
                self.result(results, v.value_reference)
                    .is_none_or(f64::is_finite)
            })
    }

    /// Whether every output and calculated parameter in the model's current state is
    /// already known to be finite without evaluating them (for example, found so as
    /// its last step evaluated them). Then the check after a step neither evaluates
    /// nor reads the results, and they are evaluated at their first read. A `true`
    /// must be certain; `false` (the default) has the instance evaluate and check
    /// them ([`Fmi2Model::results_finite`]).
    fn results_known_finite(&self) -> bool {
        false
    }

    /// Advances the model from `from` to exactly `to` (`to > from`, the instance's
    /// times; the inputs are held). On [`StepResult::Error`] the model may be left
    /// anywhere: the instance rolls it back.
    fn do_step(&mut self, from: f64, to: f64) -> StepResult;

    /// Statistics of the step since `before` for the debug log (category
    /// logEvents), if the model keeps any.
    fn step_statistics(&self, _before: &Self::Snapshot) -> Option<String> {
        None
    }

    /// A copy of the model's state.
    fn snapshot(&self) -> Self::Snapshot;

    /// Puts the model back to `snapshot`, taken from this model.
    fn rollback(&mut self, snapshot: &Self::Snapshot);

    /// The model for `values` continuing from `snapshot` (fmi2SetFMUstate); refuses
    /// invalid values as [`Fmi2Model::build`] does.
    fn from_snapshot(values: &Self::Values, snapshot: &Self::Snapshot) -> Result<Self, String>;

    /// Serializes `values` (every field, little-endian; see [`Writer`]).
    fn write_values(values: &Self::Values, w: &mut Writer);

    /// Reads what [`Fmi2Model::write_values`] wrote, refusing values the model
    /// cannot hold (for example an unknown code).
    fn read_values(r: &mut Reader<'_>) -> Result<Self::Values, String>;

    /// Serializes `snapshot`.
    fn write_snapshot(snapshot: &Self::Snapshot, w: &mut Writer);

    /// Reads what [`Fmi2Model::write_snapshot`] wrote.
    fn read_snapshot(r: &mut Reader<'_>) -> Result<Self::Snapshot, String>;

    /// Checks a deserialized snapshot field by field against `values` and the
    /// instance's `times` (the checksum is no defence: anyone can recompute it).
    /// The envelope has already checked the times themselves and that every Real
    /// value is finite.
    fn validate_snapshot(
        values: &Self::Values,
        snapshot: &Self::Snapshot,
        times: SavedTimes,
    ) -> Result<(), String>;
}
