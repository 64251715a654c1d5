//! The FMI 2.0 Co-Simulation interface around the core.
//!
//! - [`exports`]: the 32 exported C functions, each one line into the boundary;
//! - [`boundary`]: the one panic boundary and pointer check every call goes through;
//! - [`state_machine`]: the Co-Simulation states and the table of allowed calls;
//! - [`instance`]: one FMU instance, the bodies of the calls;
//! - [`fmu_state`]: saved FMU states and their versioned serialized format;
//! - [`logger`]: messages to the host's logger, filtered by log category;
//! - [`abi`]: the C types of the standard's headers.
//!
//! There is no global mutable state: everything lives in the instances, so several
//! instances can be used at once, on different threads.

pub mod abi;
pub mod boundary;
pub mod exports;
pub mod fmu_state;
pub mod instance;
pub mod interim_variables;
pub mod logger;
pub mod state_machine;
