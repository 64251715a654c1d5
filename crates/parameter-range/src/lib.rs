//! The range check of the companion models' parameters and its error, which names
//! the parameter (as in its `modelDescription.xml`), the value and the allowed range.

use std::fmt;

/// A parameter outside its allowed range, or inside it but failing a condition that
/// ties it to other parameters (`rule`).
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
    /// The condition the value fails, where it is not the range.
    pub rule: Option<&'static str>,
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (name, value, min, max) = (self.name, self.value, self.min, self.max);
        match self.rule {
            None => write!(
                f,
                "parameter {name} = {value} is outside its allowed range [{min}, {max}]"
            ),
            Some(rule) => write!(
                f,
                "parameter {name} = {value} is refused: {rule} (allowed range [{min}, {max}])"
            ),
        }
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
            rule: None,
        })
    } else {
        Ok(())
    }
}
