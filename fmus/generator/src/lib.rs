//! Generator companion model (FMU `Generator`) of the closed-loop drivetrain
//! co-simulation: converter and generator rotor, driven by the high-speed-shaft torque
//! from the gear model (the high-speed shaft's compliance is in the gear model). See
//! [`model`]; [`fmu`] exports it as the FMI 2.0 Co-Simulation FMU `Generator` through
//! `fmi2-export`.

pub mod fmu;
pub mod model;

pub use model::{
    Generator, GeneratorInputs, GeneratorOutputs, GeneratorParams, GeneratorState, ParameterError,
};
