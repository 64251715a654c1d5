//! Export an FMI 2.0 Co-Simulation FMU from a Rust model.
//!
//! A model implements [`Fmi2Model`] (build from the variable values, step, outputs,
//! snapshot and its serialized payload) and keeps its parameters and inputs in a
//! [`ValueStore`]; [`export_fmi2!`] then defines the 34 C functions of FMI 2.0
//! Co-Simulation for it in the model's `cdylib`. The crate owns everything that does
//! not depend on the model:
//!
//! - [`abi`]: the C types of the standard's headers;
//! - [`boundary`]: the one panic boundary and the null/array checks every call goes
//!   through;
//! - [`state_machine`]: the Co-Simulation states and the table of allowed calls;
//! - [`instance`], [`step`], [`instantiate`]: one instance — values, time and stop
//!   time, atomic set calls, communication steps, fmi2Discard with
//!   `fmi2LastSuccessfulTime`; `variable_index`: the variables by type and value
//!   reference, for every fmi2Get and fmi2Set;
//! - [`fmu_state`], [`bytes`]: FMU states and their versioned, checksummed envelope;
//! - [`logger`]: messages to the host (always as `"%s"`), filtered by category;
//! - [`variables`], [`values`]: the generated variable table and the rules for one
//!   value;
//! - [`calls`], [`export_fmi2!`]: the bodies of the 34 functions and their export;
//! - [`params`]: declared parameter ranges and the error naming a refused parameter;
//! - [`compact`], [`time`]: compact numbers in messages; communication-point times;
//! - `build` (feature `build`): the code generator an FMU's `build.rs` runs on its
//!   `modelDescription.xml` (value references, variable table, GUID, declared ranges)
//!   and the build ID of the library's sources;
//! - `package` (feature `package`): the `.fmu` archive, with a `cdylib` that carries
//!   the packaging tool's build ID.
//!
//! There is no global mutable state: everything lives in the instances, so several
//! instances can be used at once, on different threads.

pub mod abi;
pub mod boundary;
#[cfg(feature = "build")]
pub mod build;
pub mod bytes;
pub mod calls;
pub mod compact;
mod export;
pub mod fmu_state;
pub mod instance;
pub mod instantiate;
pub mod logger;
pub mod model;
#[cfg(feature = "package")]
pub mod package;
pub mod params;
pub mod state_handles;
pub mod state_machine;
pub mod step;
pub mod time;
pub mod types;
pub mod values;
mod variable_index;
pub mod variables;

pub use model::{Fmi2Model, SavedTimes, StepResult};
pub use values::ValueStore;

/// The tool name of the vendor annotation that declares the named codes of coded
/// Integer parameters (`<Tool name="planetary-gear.codes">`; see
/// [`variables::Code`]).
pub const CODES_TOOL: &str = "planetary-gear.codes";
