//! Parameter ranges and the error of a refused parameter.
//!
//! The code generator writes one [`DeclaredRange`] constant per parameter from the
//! `min`/`max` of the model description (`parameter_ranges.rs`), so a range is
//! written in one place: hosts read it from the model description, the set calls
//! refuse a value outside it, and the model, judging a complete parameter set in
//! [`Fmi2Model::build`](crate::Fmi2Model::build), refuses it through
//! [`DeclaredRange::check`] with a [`ParamError`] naming the parameter, its value and
//! the allowed range. A range is inclusive, `min ≤ value ≤ max`; a Real must also be
//! finite.

use std::fmt;

use crate::compact::Compact;

/// A parameter outside its allowed range (or a violated relation between
/// parameters).
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// FMU name of the parameter (or of the first of a violated relation).
    pub name: &'static str,
    /// Its value, formatted.
    pub value: String,
    /// The allowed range or relation, in words.
    pub allowed: String,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid parameter {} = {}: allowed {}",
            self.name, self.value, self.allowed
        )
    }
}

impl std::error::Error for ParamError {}

/// The declared `[min, max]` of the parameter `name`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeclaredRange<T> {
    /// FMU name of the parameter.
    pub name: &'static str,
    pub min: T,
    pub max: T,
    /// Unit of the parameter, if it has one.
    pub unit: Option<&'static str>,
}

/// A value as messages show it.
pub trait Shown: Copy + PartialOrd {
    fn shown(self) -> String;
    fn is_admissible(self) -> bool;
}

impl Shown for f64 {
    fn shown(self) -> String {
        Compact(self).to_string()
    }
    fn is_admissible(self) -> bool {
        self.is_finite()
    }
}

impl Shown for i32 {
    fn shown(self) -> String {
        self.to_string()
    }
    fn is_admissible(self) -> bool {
        true
    }
}

impl<T: Shown> DeclaredRange<T> {
    /// Refuses `value` outside the range, naming the parameter, the value and the range.
    pub fn check(&self, value: T) -> Result<(), ParamError> {
        if value.is_admissible() && value >= self.min && value <= self.max {
            Ok(())
        } else {
            Err(ParamError {
                name: self.name,
                value: value.shown(),
                allowed: self.to_string(),
            })
        }
    }
}

impl<T: Shown> fmt::Display for DeclaredRange<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "range [{}, {}]", self.min.shown(), self.max.shown())?;
        match self.unit {
            Some(unit) => write!(f, " {unit}"),
            None => Ok(()),
        }
    }
}
