//! PlanetaryGear: nonlinear torsional dynamics of a 1.5 MW wind-turbine planetary
//! gear stage under random Weibull wind, as an FMI 2.0 Co-Simulation FMU.
//!
//! Layers, from the bottom up (see `docs/ARCHITECTURE.md`):
//! - [`model`]: parameters, mesh excitation and the equations of motion;
//! - [`load`]: Weibull wind, turbine curve and the load sources;
//! - [`solver`]: Runge–Kutta integrators on a states/derivatives interface;
//! - [`simulation`]: model + load + solver, advanced to communication points;
//! - [`analysis`]: Lyapunov exponents, Poincaré classification, spectra, plots, CSV;
//! - [`cli`]: the analysis command line (simulate, bifurcation, spectrum3d, orbit);
//! - [`fmu`]: the FMU: the model behind the FMI 2.0 interface of the crate
//!   `fmi2_export`, declared once in `modelDescription/`.

pub mod analysis;
pub mod cli;
pub mod fmu;
pub mod load;
pub mod model;
pub mod simulation;
pub mod solver;
