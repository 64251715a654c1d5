//! Interim stand-in for the generated variable table (replaced by `variables.rs`).

use std::fmt;

use crate::load::LoadInputs;
use crate::model::{Derived, LoadSource, Outputs, Params};
use crate::simulation::{SolverKind, SolverSettings};

pub const GUID: &str = "{interim-guid}";

pub mod log_category {
    pub const LOG_STATUS_ERROR: &str = "logStatusError";
    pub const LOG_STATUS_WARNING: &str = "logStatusWarning";
    pub const LOG_STATUS_FATAL: &str = "logStatusFatal";
    pub const LOG_CALLS: &str = "logCalls";
    pub const LOG_EVENTS: &str = "logEvents";
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Instantiated,
    Initialization,
    Running,
}

#[derive(Clone, Debug, PartialEq)]
pub enum VariableError {
    Unknown(u32),
    Fixed(&'static str),
    Invalid(&'static str, String),
}

impl fmt::Display for VariableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VariableError::Unknown(vr) => write!(f, "unknown value reference {vr}"),
            VariableError::Fixed(n) => write!(f, "{n} is a fixed parameter"),
            VariableError::Invalid(n, v) => write!(f, "invalid value {v} for {n}"),
        }
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Variables {
    pub params: Params,
    pub settings: SolverSettings,
    pub inputs: LoadInputs,
}

impl Variables {
    pub fn get_real(
        &self,
        vr: u32,
        outputs: Option<&Outputs>,
        derived: Option<&Derived>,
    ) -> Result<f64, VariableError> {
        let na = || VariableError::Invalid("not available", String::new());
        Ok(match vr {
            9 => self.params.k_sp,
            36 => self.settings.rtol,
            37 => self.settings.max_step,
            38 => self.settings.rk4_step,
            100 => self.inputs.t_in,
            101 => self.inputs.omega_in,
            102 => self.inputs.v_wind,
            103 => self.inputs.t_gen,
            200..=202 => outputs.ok_or_else(na)?.x_sp[(vr - 200) as usize],
            203..=205 => outputs.ok_or_else(na)?.x_rp[(vr - 203) as usize],
            206..=208 => outputs.ok_or_else(na)?.f_sp[(vr - 206) as usize],
            209..=211 => outputs.ok_or_else(na)?.f_rp[(vr - 209) as usize],
            212 => outputs.ok_or_else(na)?.t_c,
            213 => outputs.ok_or_else(na)?.t_s,
            214 => outputs.ok_or_else(na)?.omega_c,
            215 => outputs.ok_or_else(na)?.omega_s,
            216 => outputs.ok_or_else(na)?.v,
            217 => outputs.ok_or_else(na)?.f_mesh,
            218 => outputs.ok_or_else(na)?.k_sp1,
            219 => outputs.ok_or_else(na)?.k_rp1,
            306 => derived.ok_or_else(na)?.rated_mesh_force,
            _ => return Err(VariableError::Unknown(vr)),
        })
    }

    pub fn set_real(&mut self, vr: u32, value: f64, phase: Phase) -> Result<(), VariableError> {
        if value.is_nan() {
            return Err(VariableError::Invalid("real", value.to_string()));
        }
        let fixed = |name| {
            if phase == Phase::Running {
                Err(VariableError::Fixed(name))
            } else {
                Ok(())
            }
        };
        match vr {
            9 => fixed("k_sp").map(|_| self.params.k_sp = value),
            36 => fixed("rtol").map(|_| self.settings.rtol = value),
            37 => fixed("max_step").map(|_| self.settings.max_step = value),
            38 => fixed("rk4_step").map(|_| self.settings.rk4_step = value),
            100 => Ok(self.inputs.t_in = value),
            101 => Ok(self.inputs.omega_in = value),
            102 => Ok(self.inputs.v_wind = value),
            103 => Ok(self.inputs.t_gen = value),
            _ => Err(VariableError::Unknown(vr)),
        }
    }

    pub fn get_integer(&self, vr: u32) -> Result<i32, VariableError> {
        match vr {
            33 => Ok(self.params.seed),
            34 => Ok(self.params.load_source as i32),
            35 => Ok(self.settings.kind as i32),
            _ => Err(VariableError::Unknown(vr)),
        }
    }

    pub fn set_integer(&mut self, vr: u32, value: i32, phase: Phase) -> Result<(), VariableError> {
        if phase == Phase::Running {
            return Err(VariableError::Fixed("integer"));
        }
        match vr {
            33 => self.params.seed = value,
            34 => {
                self.params.load_source = LoadSource::from_value(value)
                    .ok_or(VariableError::Invalid("load_source", value.to_string()))?
            }
            35 => {
                self.settings.kind = SolverKind::from_value(value)
                    .ok_or(VariableError::Invalid("solver", value.to_string()))?
            }
            _ => return Err(VariableError::Unknown(vr)),
        }
        Ok(())
    }

    pub fn get_boolean(&self, vr: u32) -> Result<bool, VariableError> {
        Err(VariableError::Unknown(vr))
    }

    pub fn set_boolean(
        &mut self,
        vr: u32,
        _value: bool,
        _phase: Phase,
    ) -> Result<(), VariableError> {
        Err(VariableError::Unknown(vr))
    }

    pub fn get_string(&self, vr: u32) -> Result<&str, VariableError> {
        Err(VariableError::Unknown(vr))
    }

    pub fn set_string(
        &mut self,
        vr: u32,
        _value: &str,
        _phase: Phase,
    ) -> Result<(), VariableError> {
        Err(VariableError::Unknown(vr))
    }
}
