//! External load of the stage: Weibull wind, the turbine curve that maps it to
//! carrier torque and speed, and the eight load sources of the FMU (the
//! eighth with the compliant main shaft and the generator rotor of a drivetrain
//! co-simulation).

pub mod shafts;
mod source;
pub mod turbine;
pub mod weibull;
pub mod wind;

pub use source::{Load, LoadInputs, LoadPoint};
pub use turbine::{Region, TurbineCurve};
pub use wind::WindField;
