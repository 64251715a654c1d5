//! Rotor companion model (FMU `Rotor`) of the closed-loop drivetrain co-simulation.
//!
//! The rotor turns the wind into aerodynamic torque on its inertia; the main-shaft
//! torque from the gear model loads it, and its speed goes back to the gear model
//! (the main shaft's compliance is in the gear model). See [`model`] for the equations
//! and [`cp`] for the power-coefficient surface.

pub mod cp;
pub mod model;

pub use model::{ParameterError, Rotor, RotorInputs, RotorOutputs, RotorParams, RotorState};
