//! Wind companion model (FMU `Wind`) of the closed-loop drivetrain co-simulation:
//! hub-height longitudinal wind speed, 10-minute means from a Weibull distribution with
//! IEC 61400-1 Kaimal turbulence on top, deterministic from a seed. See [`model`]; [`fmu`] exports it as the FMI 2.0
//! Co-Simulation FMU `Wind` through `fmi2-export`.

pub mod fmu;
pub mod model;

pub use model::{
    ParameterError, Segment, TurbulenceClass, Wind, WindField, WindMode, WindOutputs, WindParams,
};
