//! Controller companion model (FMU `Controller`) of the closed-loop drivetrain
//! co-simulation: generator-torque and collective-pitch control with the structure of
//! the NREL 5 MW baseline controller (Jonkman et al. 2009, NREL/TP-500-38060, §7),
//! re-tuned for the 1.5 MW turbine. [`tuning`] derives the gains, [`model`] runs the
//! discrete controller; [`fmu`] exports it as the FMI 2.0 Co-Simulation FMU
//! `Controller` through `fmi2-export`.

pub mod fmu;
pub mod model;
pub mod tuning;

pub use model::{
    Controller, ControllerOutputs, ControllerParams, ControllerState, ParameterError, Region,
};
pub use tuning::{Tuning, TurbineData};
