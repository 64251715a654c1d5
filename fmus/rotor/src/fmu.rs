//! The `Rotor` FMU: the rotor of [`crate::model`] behind the FMI 2.0 layer of
//! `fmi2-export`. Everything FMI (state machine, time, atomic set calls, ranges,
//! logging, FMU states) is the crate's; this file is only the mapping between the
//! value references of `modelDescription.xml` and the model.
//!
//! A communication step from `from` to `to` sets the model's inputs (wind speed,
//! pitch, main-shaft torque) from the value store, holds them over the step, and is one
//! [`Rotor::step`] with `dt = to − from`. The aerodynamic outputs depend on the wind
//! and the pitch at once (direct feedthrough); the speed and the energies are states.
//! The FMU state is the rotor's [`RotorState`] and the time.

use fmi2_export::bytes::{Reader, Writer};
use fmi2_export::values::apply_start_values;
use fmi2_export::variables::{parameter_name, VariableErrorKind};
use fmi2_export::{Fmi2Model, SavedTimes, StepResult, ValueStore};

use crate::model::{Rotor, RotorInputs, RotorOutputs, RotorParams, RotorState};

include!(concat!(env!("OUT_DIR"), "/model_description.rs"));

/// The parameters and the inputs of one instance, as the FMU's value store.
#[derive(Clone, Debug, PartialEq)]
pub struct RotorValues {
    pub params: RotorParams,
    /// The inputs `v_wind` \[m/s\], `pitch` \[rad\] and `T_shaft` \[N·m\].
    pub inputs: RotorInputs,
}

impl Default for RotorValues {
    fn default() -> Self {
        let mut values = RotorValues {
            params: RotorParams::default(),
            inputs: RotorInputs {
                wind_speed: 0.0,
                pitch: 0.0,
                shaft_torque: 0.0,
            },
        };
        apply_start_values(&mut values);
        values
    }
}

impl RotorValues {
    fn input_mut(&mut self, vr: u32) -> Option<&mut f64> {
        match vr {
            vr::real::V_WIND => Some(&mut self.inputs.wind_speed),
            vr::real::PITCH => Some(&mut self.inputs.pitch),
            vr::real::T_SHAFT => Some(&mut self.inputs.shaft_torque),
            _ => None,
        }
    }
}

impl ValueStore for RotorValues {
    fn variables() -> &'static [VariableInfo] {
        VARIABLES
    }
    fn real(&self, vr: u32) -> Option<f64> {
        match vr {
            vr::real::V_WIND => Some(self.inputs.wind_speed),
            vr::real::PITCH => Some(self.inputs.pitch),
            vr::real::T_SHAFT => Some(self.inputs.shaft_torque),
            _ => self
                .params
                .get(parameter_name(VARIABLES, vr, VariableType::Real)?),
        }
    }
    fn store_real(&mut self, vr: u32, value: f64) -> Result<(), VariableErrorKind> {
        if let Some(input) = self.input_mut(vr) {
            *input = value;
            return Ok(());
        }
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

/// What a saved FMU state holds besides the values: the rotor's state and the time it
/// was taken at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotorSnapshot {
    pub time: f64,
    pub state: RotorState,
}

/// The rotor (with the inputs of the value store) and its time.
#[derive(Debug)]
pub struct RotorFmu {
    rotor: Rotor,
    time: f64,
}

/// The names of the parameters in the order of the FMU state.
const STATE_PARAMETERS: [&str; 6] = ["rho", "R", "J_rotor", "aero_on", "substeps", "omega_start"];

impl Fmi2Model for RotorFmu {
    const GUID: &'static str = GUID;
    const BUILD_ID: &'static str = BUILD_ID;
    const MODEL_NAME: &'static str = MODEL_NAME;
    const STATE_MAGIC: [u8; 8] = *b"ROTRSTAT";
    const STATE_FORMAT_VERSION: u32 = 1;
    type Values = RotorValues;
    type Results = RotorOutputs;
    type Snapshot = RotorSnapshot;

    fn build(values: &RotorValues, time: f64) -> Result<Self, String> {
        let mut rotor = Rotor::new(values.params.clone()).map_err(|e| e.to_string())?;
        rotor.set_inputs(values.inputs);
        Ok(RotorFmu { rotor, time })
    }
    fn set_inputs(&mut self, values: &RotorValues) {
        self.rotor.set_inputs(values.inputs);
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn results(&self) -> RotorOutputs {
        self.rotor.outputs()
    }
    fn result(&self, o: &RotorOutputs, vr: u32) -> Option<f64> {
        match vr {
            vr::real::OMEGA_R => Some(o.omega),
            vr::real::T_AERO => Some(o.aero_torque),
            vr::real::P_AERO => Some(o.aero_power),
            vr::real::TSR => Some(o.tip_speed_ratio),
            vr::real::CP => Some(o.cp),
            vr::real::E_KIN => Some(o.energy_kinetic),
            vr::real::E_AERO => Some(o.energy_aero),
            vr::real::E_SHAFT => Some(o.energy_shaft),
            _ => None,
        }
    }
    fn do_step(&mut self, from: f64, to: f64) -> StepResult {
        let dt = to - from;
        if !(dt > 0.0 && dt.is_finite()) {
            return StepResult::Error(format!("the step size {dt} is not positive and finite"));
        }
        self.rotor.step(dt);
        let s = self.rotor.state();
        if !(s.omega.is_finite() && s.energy_aero.is_finite() && s.energy_shaft.is_finite()) {
            return StepResult::Error(format!("the rotor's state is not finite: {s:?}"));
        }
        self.time = to;
        StepResult::Done
    }
    fn snapshot(&self) -> RotorSnapshot {
        RotorSnapshot {
            time: self.time,
            state: self.rotor.state(),
        }
    }
    fn rollback(&mut self, s: &RotorSnapshot) {
        self.rotor.set_state(s.state);
        self.time = s.time;
    }
    fn from_snapshot(values: &RotorValues, s: &RotorSnapshot) -> Result<Self, String> {
        let mut fmu = RotorFmu::build(values, s.time)?;
        fmu.rollback(s);
        Ok(fmu)
    }
    fn write_values(values: &RotorValues, w: &mut Writer) {
        w.named_f64s(&STATE_PARAMETERS, |name| values.params.get(name));
        w.f64(values.inputs.wind_speed);
        w.f64(values.inputs.pitch);
        w.f64(values.inputs.shaft_torque);
    }
    fn read_values(r: &mut Reader<'_>) -> Result<RotorValues, String> {
        let mut params = RotorParams::default();
        r.named_f64s(&STATE_PARAMETERS, |name, x| params.set(name, x))?;
        params.validate().map_err(|e| e.to_string())?;
        let inputs = RotorInputs {
            wind_speed: r.f64()?,
            pitch: r.f64()?,
            shaft_torque: r.f64()?,
        };
        Ok(RotorValues { params, inputs })
    }
    fn write_snapshot(s: &RotorSnapshot, w: &mut Writer) {
        w.f64(s.time);
        w.f64(s.state.omega);
        w.f64(s.state.energy_aero);
        w.f64(s.state.energy_shaft);
    }
    fn read_snapshot(r: &mut Reader<'_>) -> Result<RotorSnapshot, String> {
        Ok(RotorSnapshot {
            time: r.f64()?,
            state: RotorState {
                omega: r.f64()?,
                energy_aero: r.f64()?,
                energy_shaft: r.f64()?,
            },
        })
    }
    fn validate_snapshot(
        _values: &RotorValues,
        s: &RotorSnapshot,
        times: SavedTimes,
    ) -> Result<(), String> {
        times.check_time("rotor", s.time)?;
        let st = &s.state;
        if ![st.omega, st.energy_aero, st.energy_shaft]
            .iter()
            .all(|x| x.is_finite())
        {
            return Err("the rotor's state is not finite".to_string());
        }
        Ok(())
    }
}

/// The 34 exported functions (the contract of each is documented in
/// `fmi2_export::calls`).
pub mod exports {
    fmi2_export::export_fmi2!(super::RotorFmu);
}
