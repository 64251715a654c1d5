//! Generator companion model (FMU `Generator`) of the closed-loop drivetrain
//! co-simulation: the converter and the generator's electrical side, driven by the
//! generator speed from the gear model (the generator rotor's inertia is in the gear
//! model) and the controller's torque command. See [`model`]; [`fmu`] exports it as
//! the FMI 2.0 Co-Simulation FMU `Generator` through `fmi2-export`.

pub mod fmu;
pub mod model;

pub use model::{
    Generator, GeneratorInputs, GeneratorOutputs, GeneratorParams, GeneratorState, ParameterError,
};
