//! The `Controller` FMU: the discrete controller of [`crate::model`] behind the FMI
//! 2.0 layer of `fmi2-export`. Everything FMI (state machine, time, atomic set calls,
//! ranges, logging, FMU states) is the crate's; this file is only the mapping between
//! the value references of `modelDescription.xml` and the model.
//!
//! The controller is sampled: a communication step from `from` to `to` is one
//! [`Controller::step`] with `dt = to − from` and the generator speed `omega_gen` held
//! over the step; the outputs are the commands it returned, held until the next step
//! (no direct feedthrough). The FMU state is the controller's [`ControllerState`] and
//! the time.

use fmi2_export::bytes::{Reader, Writer};
use fmi2_export::values::apply_start_values;
use fmi2_export::variables::{parameter_name, VariableErrorKind};
use fmi2_export::{Fmi2Model, SavedTimes, StepResult, ValueStore};

use crate::model::{Controller, ControllerOutputs, ControllerParams, ControllerState, Region};

include!(concat!(env!("OUT_DIR"), "/model_description.rs"));

/// The parameters and the input of one instance, as the FMU's value store.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerValues {
    pub params: ControllerParams,
    /// Measured generator speed \[rad/s\] (input `omega_gen`).
    pub omega_gen: f64,
}

/// Parameters every start value of the model description overwrites.
fn unset_params() -> ControllerParams {
    ControllerParams {
        filter_corner: 0.0,
        rated_speed: 0.0,
        rated_power: 0.0,
        k_opt: 0.0,
        cut_in_speed: 0.0,
        region2_speed: 0.0,
        slip_percent: 0.0,
        constant_torque_region3: false,
        max_torque: 0.0,
        max_torque_rate: 0.0,
        kp: 0.0,
        ki: 0.0,
        theta_k: 0.0,
        pitch_schedule_max: 0.0,
        pitch_min: 0.0,
        pitch_max: 0.0,
        pitch_rate_max: 0.0,
        pitch_start: 0.0,
        speed_start: 0.0,
    }
}

impl Default for ControllerValues {
    fn default() -> Self {
        let mut values = ControllerValues {
            params: unset_params(),
            omega_gen: 0.0,
        };
        apply_start_values(&mut values);
        values
    }
}

impl ValueStore for ControllerValues {
    fn variables() -> &'static [VariableInfo] {
        VARIABLES
    }
    fn real(&self, vr: u32) -> Option<f64> {
        if vr == vr::real::OMEGA_GEN {
            return Some(self.omega_gen);
        }
        self.params
            .get(parameter_name(VARIABLES, vr, VariableType::Real)?)
    }
    fn store_real(&mut self, vr: u32, value: f64) -> Result<(), VariableErrorKind> {
        if vr == vr::real::OMEGA_GEN {
            self.omega_gen = value;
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

/// What a saved FMU state holds besides the values: the controller's state and the
/// time it was taken at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerSnapshot {
    pub time: f64,
    pub state: ControllerState,
}

/// The controller, the generator speed held over the next step and its time.
#[derive(Debug)]
pub struct ControllerFmu {
    controller: Controller,
    omega_gen: f64,
    time: f64,
}

/// The names of the parameters in the order of the FMU state.
const STATE_PARAMETERS: [&str; 19] = [
    "filter_corner",
    "rated_speed",
    "rated_power",
    "k_opt",
    "cut_in_speed",
    "region2_speed",
    "slip_percent",
    "constant_torque_region3",
    "max_torque",
    "max_torque_rate",
    "kp",
    "ki",
    "theta_k",
    "pitch_schedule_max",
    "pitch_min",
    "pitch_max",
    "pitch_rate_max",
    "pitch_start",
    "speed_start",
];

/// The serialized code of a region (its number times two: 2, 3, 4, 5, 6).
fn region_code(r: Region) -> u32 {
    (2.0 * r.number()) as u32
}

fn region_of_code(code: u32) -> Option<Region> {
    Some(match code {
        2 => Region::One,
        3 => Region::OneHalf,
        4 => Region::Two,
        5 => Region::TwoHalf,
        6 => Region::Three,
        _ => return None,
    })
}

impl Fmi2Model for ControllerFmu {
    const GUID: &'static str = GUID;
    const BUILD_ID: &'static str = BUILD_ID;
    const MODEL_NAME: &'static str = MODEL_NAME;
    const STATE_MAGIC: [u8; 8] = *b"CTRLSTAT";
    const STATE_FORMAT_VERSION: u32 = 1;
    type Values = ControllerValues;
    type Results = ControllerOutputs;
    type Snapshot = ControllerSnapshot;

    fn build(values: &ControllerValues, time: f64) -> Result<Self, String> {
        let controller = Controller::new(values.params.clone()).map_err(|e| e.to_string())?;
        Ok(ControllerFmu {
            controller,
            omega_gen: values.omega_gen,
            time,
        })
    }
    fn set_inputs(&mut self, values: &ControllerValues) {
        self.omega_gen = values.omega_gen;
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn results(&self) -> ControllerOutputs {
        self.controller.outputs()
    }
    fn result(&self, o: &ControllerOutputs, vr: u32) -> Option<f64> {
        match vr {
            vr::real::T_CMD => Some(o.torque),
            vr::real::PITCH_CMD => Some(o.pitch),
            vr::real::OMEGA_FILT => Some(o.filtered_speed),
            vr::real::REGION => Some(o.region.number()),
            _ => None,
        }
    }
    fn do_step(&mut self, from: f64, to: f64) -> StepResult {
        let dt = to - from;
        if !(dt > 0.0 && dt.is_finite()) {
            return StepResult::Error(format!("the step size {dt} is not positive and finite"));
        }
        self.controller.step(dt, self.omega_gen);
        self.time = to;
        StepResult::Done
    }
    fn snapshot(&self) -> ControllerSnapshot {
        ControllerSnapshot {
            time: self.time,
            state: self.controller.state(),
        }
    }
    fn rollback(&mut self, s: &ControllerSnapshot) {
        self.controller.set_state(s.state);
        self.time = s.time;
    }
    fn from_snapshot(values: &ControllerValues, s: &ControllerSnapshot) -> Result<Self, String> {
        let mut fmu = ControllerFmu::build(values, s.time)?;
        fmu.rollback(s);
        Ok(fmu)
    }
    fn write_values(values: &ControllerValues, w: &mut Writer) {
        w.named_f64s(&STATE_PARAMETERS, |name| values.params.get(name));
        w.f64(values.omega_gen);
    }
    fn read_values(r: &mut Reader<'_>) -> Result<ControllerValues, String> {
        let mut params = unset_params();
        r.named_f64s(&STATE_PARAMETERS, |name, x| params.set(name, x))?;
        params.validate().map_err(|e| e.to_string())?;
        let omega_gen = r.f64()?;
        Ok(ControllerValues { params, omega_gen })
    }
    fn write_snapshot(s: &ControllerSnapshot, w: &mut Writer) {
        w.f64(s.time);
        w.f64(s.state.filtered_speed);
        w.f64(s.state.integral);
        w.f64(s.state.pitch);
        w.f64(s.state.torque);
        w.u32(region_code(s.state.region));
    }
    fn read_snapshot(r: &mut Reader<'_>) -> Result<ControllerSnapshot, String> {
        let time = r.f64()?;
        let filtered_speed = r.f64()?;
        let integral = r.f64()?;
        let pitch = r.f64()?;
        let torque = r.f64()?;
        let code = r.u32()?;
        let region = region_of_code(code).ok_or_else(|| format!("{code} is not a region code"))?;
        Ok(ControllerSnapshot {
            time,
            state: ControllerState {
                filtered_speed,
                integral,
                pitch,
                torque,
                region,
            },
        })
    }
    fn validate_snapshot(
        values: &ControllerValues,
        s: &ControllerSnapshot,
        times: SavedTimes,
    ) -> Result<(), String> {
        let p = &values.params;
        let st = &s.state;
        times.check_time("controller", s.time)?;
        let finite = [st.filtered_speed, st.integral, st.pitch, st.torque]
            .iter()
            .all(|x| x.is_finite());
        if !finite {
            return Err("the controller's state is not finite".to_string());
        }
        if !(p.pitch_min..=p.pitch_max).contains(&st.pitch) {
            return Err(format!(
                "the pitch command {} is outside [pitch_min, pitch_max] = [{}, {}]",
                st.pitch, p.pitch_min, p.pitch_max
            ));
        }
        if !(0.0..=p.max_torque).contains(&st.torque) {
            return Err(format!(
                "the torque command {} is outside [0, max_torque] = [0, {}]",
                st.torque, p.max_torque
            ));
        }
        Ok(())
    }
}

/// The 34 exported functions (the contract of each is documented in
/// `fmi2_export::calls`).
pub mod exports {
    fmi2_export::export_fmi2!(super::ControllerFmu);
}
