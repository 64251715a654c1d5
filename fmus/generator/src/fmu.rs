//! The `Generator` FMU: the generator of [`crate::model`] behind the FMI 2.0 layer of
//! `fmi2-export`. Everything FMI (state machine, time, atomic set calls, ranges,
//! logging, FMU states) is the crate's; this file is only the mapping between the
//! value references of `modelDescription.xml` and the model.
//!
//! Inputs set are handed to the model at once and held over the next communication
//! step from `from` to `to`, which is one [`Generator::step`] with `dt = to − from`.
//! The torque `T_em` and the energies are states (no direct feedthrough: the gear
//! model's input `T_em` does not depend on the speed it returns); `P_elec` and `P_loss`
//! depend on the speed input `omega_gen` at once (direct feedthrough). The FMU state
//! is the generator's [`GeneratorState`] and the time (the inputs are in the values).

use fmi2_export::bytes::{Reader, Writer};
use fmi2_export::values::apply_start_values;
use fmi2_export::variables::{parameter_name, VariableErrorKind};
use fmi2_export::{Fmi2Model, SavedTimes, StepResult, ValueStore};

use crate::model::{Generator, GeneratorInputs, GeneratorOutputs, GeneratorParams, GeneratorState};

include!(concat!(env!("OUT_DIR"), "/model_description.rs"));

/// The parameters and the inputs of one instance, as the FMU's value store.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneratorValues {
    pub params: GeneratorParams,
    /// The inputs `omega_gen` \[rad/s\] and `T_cmd` \[N·m\].
    pub inputs: GeneratorInputs,
}

impl Default for GeneratorValues {
    fn default() -> Self {
        let mut values = GeneratorValues {
            params: GeneratorParams::default(),
            inputs: GeneratorInputs {
                omega: 0.0,
                torque_command: 0.0,
            },
        };
        apply_start_values(&mut values);
        values
    }
}

impl ValueStore for GeneratorValues {
    fn variables() -> &'static [VariableInfo] {
        VARIABLES
    }
    fn real(&self, vr: u32) -> Option<f64> {
        match vr {
            vr::real::OMEGA_GEN => Some(self.inputs.omega),
            vr::real::T_CMD => Some(self.inputs.torque_command),
            _ => self
                .params
                .get(parameter_name(VARIABLES, vr, VariableType::Real)?),
        }
    }
    fn store_real(&mut self, vr: u32, value: f64) -> Result<(), VariableErrorKind> {
        match vr {
            vr::real::OMEGA_GEN => self.inputs.omega = value,
            vr::real::T_CMD => self.inputs.torque_command = value,
            _ => {
                return match parameter_name(VARIABLES, vr, VariableType::Real) {
                    Some(name) if self.params.set(name, value) => Ok(()),
                    _ => Err(VariableErrorKind::NotMapped),
                }
            }
        }
        Ok(())
    }
    // The generator has no Integer variables.
    fn integer(&self, _vr: u32) -> Option<i32> {
        None
    }
    fn store_integer(&mut self, _vr: u32, _value: i32) -> Result<(), VariableErrorKind> {
        Err(VariableErrorKind::NotMapped)
    }
}

/// What a saved FMU state holds besides the values: the generator's state and the
/// time it was taken at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeneratorSnapshot {
    pub time: f64,
    pub state: GeneratorState,
}

/// The generator (with the inputs of the value store) and its time.
#[derive(Debug)]
pub struct GeneratorFmu {
    generator: Generator,
    time: f64,
}

/// The names of the parameters in the order of the FMU state.
const STATE_PARAMETERS: [&str; 3] = ["tau_conv", "efficiency", "T_start"];

impl Fmi2Model for GeneratorFmu {
    const GUID: &'static str = GUID;
    const BUILD_ID: &'static str = BUILD_ID;
    const MODEL_NAME: &'static str = MODEL_NAME;
    const STATE_MAGIC: [u8; 8] = *b"GENRSTAT";
    const STATE_FORMAT_VERSION: u32 = 3;
    type Values = GeneratorValues;
    type Results = GeneratorOutputs;
    type Snapshot = GeneratorSnapshot;

    fn build(values: &GeneratorValues, time: f64) -> Result<Self, String> {
        let mut generator = Generator::new(values.params.clone()).map_err(|e| e.to_string())?;
        generator.set_inputs(values.inputs);
        Ok(GeneratorFmu { generator, time })
    }
    fn set_inputs(&mut self, values: &GeneratorValues) {
        self.generator.set_inputs(values.inputs);
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn results(&self) -> GeneratorOutputs {
        self.generator.outputs()
    }
    fn result(&self, o: &GeneratorOutputs, vr: u32) -> Option<f64> {
        match vr {
            vr::real::T_EM => Some(o.torque),
            vr::real::P_ELEC => Some(o.electrical_power),
            vr::real::P_LOSS => Some(o.losses),
            vr::real::E_CONV => Some(o.energy_converted),
            vr::real::E_ELEC => Some(o.energy_electrical),
            vr::real::E_LOSS => Some(o.energy_losses),
            _ => None,
        }
    }
    fn do_step(&mut self, from: f64, to: f64) -> StepResult {
        let dt = to - from;
        if !(dt > 0.0 && dt.is_finite()) {
            return StepResult::Error(format!("the step size {dt} is not positive and finite"));
        }
        self.generator.step(dt);
        let s = self.generator.state();
        let finite = [s.torque, s.energy_converted, s.energy_electrical]
            .iter()
            .all(|x| x.is_finite());
        if !finite {
            return StepResult::Error(format!("the generator's state is not finite: {s:?}"));
        }
        self.time = to;
        StepResult::Done
    }
    fn snapshot(&self) -> GeneratorSnapshot {
        GeneratorSnapshot {
            time: self.time,
            state: self.generator.state(),
        }
    }
    fn rollback(&mut self, s: &GeneratorSnapshot) {
        self.generator.set_state(s.state);
        self.time = s.time;
    }
    fn from_snapshot(values: &GeneratorValues, s: &GeneratorSnapshot) -> Result<Self, String> {
        let mut fmu = GeneratorFmu::build(values, s.time)?;
        fmu.rollback(s);
        Ok(fmu)
    }
    fn write_values(values: &GeneratorValues, w: &mut Writer) {
        w.named_f64s(&STATE_PARAMETERS, |name| values.params.get(name));
        w.f64(values.inputs.omega);
        w.f64(values.inputs.torque_command);
    }
    fn read_values(r: &mut Reader<'_>) -> Result<GeneratorValues, String> {
        let mut params = GeneratorParams::default();
        r.named_f64s(&STATE_PARAMETERS, |name, x| params.set(name, x))?;
        params.validate().map_err(|e| e.to_string())?;
        let inputs = GeneratorInputs {
            omega: r.f64()?,
            torque_command: r.f64()?,
        };
        Ok(GeneratorValues { params, inputs })
    }
    fn write_snapshot(s: &GeneratorSnapshot, w: &mut Writer) {
        w.f64(s.time);
        w.f64(s.state.torque);
        w.f64(s.state.energy_converted);
        w.f64(s.state.energy_electrical);
    }
    fn read_snapshot(r: &mut Reader<'_>) -> Result<GeneratorSnapshot, String> {
        Ok(GeneratorSnapshot {
            time: r.f64()?,
            state: GeneratorState {
                torque: r.f64()?,
                energy_converted: r.f64()?,
                energy_electrical: r.f64()?,
            },
        })
    }
    fn validate_snapshot(
        _values: &GeneratorValues,
        s: &GeneratorSnapshot,
        times: SavedTimes,
    ) -> Result<(), String> {
        times.check_time("generator", s.time)?;
        let st = &s.state;
        let finite = [st.torque, st.energy_converted, st.energy_electrical]
            .iter()
            .all(|x| x.is_finite());
        if !finite {
            return Err("the generator's state is not finite".to_string());
        }
        Ok(())
    }
}

/// The 34 exported functions (the contract of each is documented in
/// `fmi2_export::calls`).
pub mod exports {
    fmi2_export::export_fmi2!(super::GeneratorFmu);
}
