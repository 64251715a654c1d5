//! Model-independent analysis primitives: largest Lyapunov exponent, Poincaré-section
//! measures and motion classification, amplitude spectra, PNG charts and streaming
//! CSV output. Nothing here knows about gears; the model is reached only through the
//! [`solver`](crate::solver) interface or through plain slices of samples.
//!
//! - [`lyapunov`]: Benettin two-trajectory estimate for flows and maps;
//! - [`poincare`]: attractor size, period detection, neighbour stretching;
//! - [`classify`](mod@classify): [`Motion`] (period-n, quasi-periodic, chaotic) from Poincaré points;
//! - [`response`]: per-mesh dynamic factor, transmission error, contact loss, impact regime;
//! - [`spectrum`]: Hann-windowed one-sided amplitude spectrum and peaks;
//! - [`plot`]: line, scatter and heat-map PNGs, several panels per figure;
//! - [`csv`]: streaming CSV writer.

pub mod classify;
pub mod csv;
pub mod lyapunov;
pub mod plot;
pub mod poincare;
pub mod response;
pub mod spectrum;

pub use classify::{classify, classify_scalar, ClassifyParams, Motion};
