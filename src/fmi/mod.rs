//! The FMI 2.0 Co-Simulation layer of the FMU.
//!
//! - [`variables`]: the interface generated from `modelDescription/modelDescription.xml`
//!   (GUID, value references, variable table) and the mapping of value references to
//!   the core's parameters, settings, inputs, outputs and derived quantities;
//! - [`exports`]: the 34 exported C functions (the complete FMI 2.0 common and
//!   Co-Simulation sets), each one line into the boundary;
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
pub mod logger;
pub mod state_machine;
pub mod variables;
