//! The physics of the planetary stage, independent of FMI and of any solver:
//! parameters and derived quantities, mesh excitation, and the equations of motion.

pub mod derived;
pub mod dynamics;
pub mod finite;
pub mod mesh;
pub mod modes;
pub mod params;
pub mod ranges;
pub mod sincos;
pub mod statics;

pub use derived::Derived;
pub use dynamics::{GearModel, Outputs, State, CONTACT_TOLERANCE_SCALE, STATES};
pub use params::{LoadSource, ParamError, Params, PLANETS};
pub use ranges::DeclaredRange;
