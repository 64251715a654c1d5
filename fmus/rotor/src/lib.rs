//! Rotor companion model (FMU `Rotor`) of the closed-loop drivetrain co-simulation.
//!
//! The rotor turns the wind into aerodynamic torque on its inertia; the main-shaft
//! torque from the gear model loads it, and its speed goes back to the gear model
//! (the main shaft's compliance is in the gear model). See [`model`] for the equations
//! and [`cp`] for the power-coefficient surface; [`fmu`] exports it as the FMI 2.0
//! Co-Simulation FMU `Rotor` through `fmi2-export`. The model and the surface are the
//! crate `companion-rotor-model` (`fmus/rotor/model`), which the controller's tuning
//! links without these exports.

pub use companion_rotor_model::{cp, model};
pub mod fmu;

pub use model::{ParameterError, Rotor, RotorInputs, RotorOutputs, RotorParams, RotorState};
