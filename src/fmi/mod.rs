//! The FMI 2.0 Co-Simulation layer of the FMU.
//!
//! - [`variables`]: the interface generated from `modelDescription/modelDescription.xml`
//!   (GUID, value references, variable table) and the mapping of value references to
//!   the core's parameters, settings, inputs, outputs and derived quantities.

pub mod variables;
