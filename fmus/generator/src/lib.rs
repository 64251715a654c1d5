//! Generator companion model (FMU `Generator`) of the closed-loop drivetrain
//! co-simulation: converter and generator rotor, driven by the high-speed-shaft torque
//! from the gear model (the high-speed shaft's compliance is in the gear model). See
//! [`model`].

pub mod model;

pub use model::{
    Generator, GeneratorInputs, GeneratorOutputs, GeneratorParams, GeneratorState, ParameterError,
};
