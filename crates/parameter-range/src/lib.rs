//! The range check of the companion models' parameters and its error, which names
//! the parameter (as in its `modelDescription.xml`), the value and the allowed range.

use std::fmt;

/// A parameter outside its allowed range.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterError {
    /// Parameter name (as in modelDescription.xml).
    pub name: &'static str,
    /// Offending value.
    pub value: f64,
    /// Allowed closed range.
    pub min: f64,
    /// Allowed closed range.
    pub max: f64,
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "parameter {} = {} is outside its allowed range [{}, {}]",
            self.name, self.value, self.min, self.max
        )
    }
}

impl std::error::Error for ParameterError {}

/// `value` in the closed range `[min, max]` (NaN is refused).
pub fn check(name: &'static str, value: f64, min: f64, max: f64) -> Result<(), ParameterError> {
    if value.is_nan() || value < min || value > max {
        Err(ParameterError {
            name,
            value,
            min,
            max,
        })
    } else {
        Ok(())
    }
}
