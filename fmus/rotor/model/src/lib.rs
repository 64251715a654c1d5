//! The rotor companion's model without its FMI layer: [`model`] (the equations and the
//! integrator) and [`cp`] (the power-coefficient surface).
//!
//! The FMU crate `companion-rotor` (`fmus/rotor`) re-exports both and adds the FMI
//! exports. The crates that only need the rotor's aerodynamics (the controller's
//! tuning, the steady operating point) depend on this one: a binary that linked two
//! FMU crates would hold two definitions of every `fmi2…` symbol.

pub mod cp;
pub mod model;

pub use model::{ParameterError, Rotor, RotorInputs, RotorOutputs, RotorParams, RotorState};
