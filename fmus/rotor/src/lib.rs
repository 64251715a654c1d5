//! Rotor companion model (FMU `Rotor`) of the closed-loop drivetrain co-simulation.
//!
//! The rotor turns the wind into torque on the main shaft; the shaft is a torsional
//! spring-damper between the rotor hub and the gear carrier. See [`model`] for the
//! equations and [`cp`] for the power-coefficient surface.

pub mod cp;
pub mod model;

pub use model::{ParameterError, Rotor, RotorInputs, RotorOutputs, RotorParams, RotorState};
