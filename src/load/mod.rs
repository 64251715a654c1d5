//! External load of the stage: Weibull wind, the turbine curve that maps it to
//! carrier torque and speed, and the seven load sources of the FMU.

mod source;
pub mod turbine;
pub mod weibull;
pub mod wind;

pub use source::{Load, LoadInputs, LoadPoint};
pub use turbine::{Region, TurbineCurve};
pub use wind::WindField;
