//! Generator companion model (FMU `Generator`) of the closed-loop drivetrain
//! co-simulation: converter, generator rotor and the high-speed side of the gearbox
//! between the gear stage's sun and the generator. See [`model`].

pub mod model;

pub use model::{
    Generator, GeneratorInputs, GeneratorOutputs, GeneratorParams, GeneratorState, ParameterError,
};
