//! The `Wind` FMU: the wind model of [`crate::model`] behind the FMI 2.0 layer of
//! `fmi2-export`. Everything FMI (state machine, time, atomic set calls, ranges,
//! logging, FMU states) is the crate's; this file is only the mapping between the
//! value references of `modelDescription.xml` and the model.
//!
//! The wind is a pure function of the parameters, the seed and the time, so a
//! communication step sets the model's time to the step's end (no integration, no
//! accumulated round-off), and the FMU state is the time alone (the field's cache of
//! synthesised segments is rebuilt on demand).

use fmi2_export::bytes::{Reader, Writer};
use fmi2_export::values::apply_start_values;
use fmi2_export::variables::{parameter_name, VariableErrorKind};
use fmi2_export::{Fmi2Model, SavedTimes, StepResult, ValueStore};

use crate::model::{Wind, WindOutputs, WindParams};

include!(concat!(env!("OUT_DIR"), "/model_description.rs"));

/// The parameters of one instance, as the FMU's value store.
#[derive(Clone, Debug, PartialEq)]
pub struct WindValues {
    pub params: WindParams,
}

impl Default for WindValues {
    fn default() -> Self {
        let mut values = WindValues {
            params: WindParams::default(),
        };
        apply_start_values(&mut values);
        values
    }
}

impl ValueStore for WindValues {
    fn variables() -> &'static [VariableInfo] {
        VARIABLES
    }
    fn real(&self, vr: u32) -> Option<f64> {
        self.params
            .get(parameter_name(VARIABLES, vr, VariableType::Real)?)
    }
    fn store_real(&mut self, vr: u32, value: f64) -> Result<(), VariableErrorKind> {
        match parameter_name(VARIABLES, vr, VariableType::Real) {
            Some(name) if self.params.set(name, value) => Ok(()),
            _ => Err(VariableErrorKind::NotMapped),
        }
    }
    fn integer(&self, vr: u32) -> Option<i32> {
        self.params
            .get(parameter_name(VARIABLES, vr, VariableType::Integer)?)
            .map(|x| x as i32)
    }
    fn store_integer(&mut self, vr: u32, value: i32) -> Result<(), VariableErrorKind> {
        match parameter_name(VARIABLES, vr, VariableType::Integer) {
            Some(name) if self.params.set(name, f64::from(value)) => Ok(()),
            _ => Err(VariableErrorKind::NotMapped),
        }
    }
}

/// The wind model and its outputs at its current time.
#[derive(Debug)]
pub struct WindFmu {
    wind: Wind,
    outputs: WindOutputs,
}

impl WindFmu {
    fn at(mut wind: Wind, t: f64) -> WindFmu {
        wind.set_time(t);
        let outputs = wind.outputs();
        WindFmu { wind, outputs }
    }
}

/// The names of the parameters in the order of the FMU state.
const STATE_PARAMETERS: [&str; 10] = [
    "mode",
    "v_mean",
    "weibull_k",
    "weibull_c",
    "I_ref",
    "Lambda1",
    "seed",
    "segment_length",
    "grid_step",
    "blend_time",
];

impl Fmi2Model for WindFmu {
    const GUID: &'static str = GUID;
    const BUILD_ID: &'static str = BUILD_ID;
    const MODEL_NAME: &'static str = MODEL_NAME;
    const STATE_MAGIC: [u8; 8] = *b"WINDSTAT";
    const STATE_FORMAT_VERSION: u32 = 1;
    type Values = WindValues;
    type Results = WindOutputs;
    type Snapshot = f64;

    fn build(values: &WindValues, time: f64) -> Result<Self, String> {
        let wind = Wind::new(values.params.clone()).map_err(|e| e.to_string())?;
        Ok(WindFmu::at(wind, time))
    }
    fn set_inputs(&mut self, _values: &WindValues) {}
    fn time(&self) -> f64 {
        self.wind.time()
    }
    fn results(&self) -> WindOutputs {
        self.outputs
    }
    fn result(&self, o: &WindOutputs, vr: u32) -> Option<f64> {
        match vr {
            vr::real::V => Some(o.speed),
            vr::real::V_SEGMENT_MEAN => Some(o.mean),
            vr::real::SIGMA => Some(o.sigma),
            vr::real::SEGMENT => Some(o.segment as f64),
            _ => None,
        }
    }
    fn do_step(&mut self, _from: f64, to: f64) -> StepResult {
        self.wind.set_time(to);
        self.outputs = self.wind.outputs();
        StepResult::Done
    }
    fn snapshot(&self) -> f64 {
        self.wind.time()
    }
    fn rollback(&mut self, t: &f64) {
        self.wind.set_time(*t);
        self.outputs = self.wind.outputs();
    }
    fn from_snapshot(values: &WindValues, t: &f64) -> Result<Self, String> {
        WindFmu::build(values, *t)
    }
    fn write_values(values: &WindValues, w: &mut Writer) {
        w.named_f64s(&STATE_PARAMETERS, |name| values.params.get(name));
    }
    fn read_values(r: &mut Reader<'_>) -> Result<WindValues, String> {
        let mut params = WindParams::default();
        r.named_f64s(&STATE_PARAMETERS, |name, x| params.set(name, x))?;
        params.validate().map_err(|e| e.to_string())?;
        Ok(WindValues { params })
    }
    fn write_snapshot(t: &f64, w: &mut Writer) {
        w.f64(*t);
    }
    fn read_snapshot(r: &mut Reader<'_>) -> Result<f64, String> {
        r.f64()
    }
    fn validate_snapshot(_values: &WindValues, t: &f64, times: SavedTimes) -> Result<(), String> {
        times.check_time("wind", *t)
    }
}

/// The 34 exported functions (the contract of each is documented in
/// `fmi2_export::calls`).
pub mod exports {
    fmi2_export::export_fmi2!(super::WindFmu);
}
