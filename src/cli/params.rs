//! `--set name=value`: FMU variables by name, through the generated variable table
//! of the model description (`fmu::variables`), the same mapping `fmi2SetXxx` uses;
//! there is no second table of names.
//!
//! Reals take any `f64` literal (`1.2e9`), Integers a whole number, coded Integers
//! their code's name or value (`load_source=cyclic` or `load_source=6`, `solver=rk4`
//! or `solver=2`). A refusal names the parameter, the text given and what the
//! parameter accepts (its type and declared range, or its codes). Angles are in rad and all values in the FMU's SI units. After all
//! assignments the whole set is validated by [`Derived::new`] and
//! [`SolverSettings::check`], whose error names the parameter, its value and the
//! allowed range.

use crate::fmu::variables::{
    allowed, code, Causality, Phase, ValueStore, VariableInfo, VariableType, Variables, VARIABLES,
};
use crate::model::{Derived, Params};
use crate::simulation::SolverSettings;

use super::{BoxError, CliError};

/// Model parameters and solver settings, as the FMU's parameters.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Config {
    pub params: Params,
    pub solver: SolverSettings,
}

/// The variable called `name`; for an unknown name, the message suggests the names
/// closest to it, if they are within one edit (two for names of six characters or
/// more; a letter's case counts as no edit).
pub(super) fn variable(name: &str) -> Result<&'static VariableInfo, BoxError> {
    if let Some(v) = VARIABLES.iter().find(|v| v.name == name) {
        return Ok(v);
    }
    let distance = |v: &VariableInfo| edits(&v.name.to_lowercase(), &name.to_lowercase());
    let nearest = VARIABLES.iter().map(distance).min().unwrap_or(usize::MAX);
    let within = if name.chars().count() >= 6 { 2 } else { 1 };
    let close: Vec<String> = VARIABLES
        .iter()
        .filter(|v| nearest <= within && distance(v) == nearest)
        .map(|v| format!("`{}`", v.name))
        .collect();
    Err(if close.is_empty() {
        format!("the FMU has no variable `{name}`")
    } else {
        format!(
            "the FMU has no variable `{name}` (did you mean {}?)",
            close.join(" or ")
        )
    }
    .into())
}

/// The Levenshtein distance of `a` and `b` (insertions, deletions, substitutions of
/// characters).
fn edits(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (diagonal + usize::from(ca != *cb))
                .min(row[j] + 1)
                .min(row[j + 1] + 1);
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

/// Sets the variable called `name` from its text, as an FMI host would in `phase`.
pub fn set_by_name(
    variables: &mut Variables,
    name: &str,
    text: &str,
    phase: Phase,
) -> Result<(), BoxError> {
    let v = variable(name)?;
    let text = text.trim();
    let bad = |e: &dyn std::fmt::Display| format!("`{name}={text}`: {e}");
    let not_a = |what: &str| bad(&format!("`{text}` is not {what}; allowed {}", allowed(v)));
    match v.var_type {
        VariableType::Real => {
            let x: f64 = text.parse().map_err(|_| not_a("a real number"))?;
            variables
                .set_real(v.value_reference, x, phase)
                .map_err(|e| bad(&e))?;
        }
        VariableType::Integer => {
            let x = match code(v, text) {
                Some(x) => x,
                None if v.codes.is_empty() => text.parse().map_err(|_| {
                    if is_whole_number(text) {
                        bad(&format!("`{text}` is out of range; allowed {}", allowed(v)))
                    } else {
                        not_a("a whole number")
                    }
                })?,
                None => text.parse().map_err(|_| not_a("a code name or value"))?,
            };
            variables
                .set_integer(v.value_reference, x, phase)
                .map_err(|e| bad(&e))?;
        }
        VariableType::Enumeration | VariableType::Boolean | VariableType::String => {
            return Err(bad(&"only Real and Integer variables can be set").into())
        }
    }
    Ok(())
}

/// Whether `text` is a whole number in decimal digits (with an optional sign),
/// however large.
fn is_whole_number(text: &str) -> bool {
    let digits = text.strip_prefix(['-', '+']).unwrap_or(text);
    !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit())
}

/// The names of the FMU's parameters, in the model description's order.
pub fn parameter_names() -> impl Iterator<Item = &'static str> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(|v| v.name)
}

impl Config {
    /// Sets the parameter called `name` from its text `value` (not yet validated as
    /// a whole: see [`Config::validate`]).
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), CliError> {
        let is_parameter = VARIABLES
            .iter()
            .any(|v| v.name == name && v.causality == Causality::Parameter);
        if !is_parameter {
            let names: Vec<&str> = parameter_names().collect();
            return Err(CliError::Usage(format!(
                "unknown parameter '{name}'; parameters are: {}",
                names.join(", ")
            )));
        }
        let mut variables = Variables {
            params: self.params.clone(),
            settings: self.solver,
            ..Variables::default()
        };
        set_by_name(&mut variables, name, value, Phase::Instantiated)
            .map_err(|e| CliError::Usage(format!("--set {e}")))?;
        self.params = variables.params;
        self.solver = variables.settings;
        Ok(())
    }

    /// Applies one `name=value` assignment.
    pub fn assign(&mut self, assignment: &str) -> Result<(), CliError> {
        let (name, value) = assignment.split_once('=').ok_or_else(|| {
            CliError::Usage(format!("--set expects name=value, got '{assignment}'"))
        })?;
        self.set(name.trim(), value)
    }

    /// Validates the whole set (ranges, relations, geometry, solver settings).
    pub fn validate(&self) -> Result<Derived, CliError> {
        self.solver.check()?;
        Ok(Derived::new(&self.params)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu::variables::Start;
    use crate::model::LoadSource;
    use crate::simulation::SolverKind;

    #[test]
    fn an_unknown_name_is_answered_with_the_close_ones() {
        assert_eq!(edits("kitten", "sitting"), 3);
        assert_eq!(edits("", "abc"), 3);
        assert_eq!(edits("k_sp", "k_sp"), 0);
        let message = |name: &str| variable(name).unwrap_err().to_string();
        assert_eq!(
            message("K_SP"),
            "the FMU has no variable `K_SP` (did you mean `k_sp`?)"
        );
        assert!(
            message("omega_i").contains("`omega_in`"),
            "{}",
            message("omega_i")
        );
        assert_eq!(
            message("no_such_thing"),
            "the FMU has no variable `no_such_thing`"
        );
    }

    #[test]
    fn every_parameter_of_the_model_description_is_accepted() {
        let mut c = Config::default();
        for name in parameter_names() {
            let v = variable(name).unwrap();
            let value = match name {
                "load_source" => "cyclic".to_string(),
                "solver" => "rk4".to_string(),
                "z_s" | "z_p" | "z_r" => return_start(v),
                // Any other parameter takes its declared maximum.
                _ => match v.max {
                    Some(Start::Real(x)) => x.to_string(),
                    Some(Start::Integer(x)) => x.to_string(),
                    other => panic!("{name}: {other:?}"),
                },
            };
            c.set(name, &value)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        assert_eq!(c.params.load_source, LoadSource::Cyclic);
        assert_eq!(c.solver.kind, SolverKind::Rk4);
        assert_eq!(c.params.rotor_radius, 500.0);
        assert_eq!(parameter_names().count(), 47);
    }

    fn return_start(v: &VariableInfo) -> String {
        match v.start {
            Some(Start::Integer(x)) => x.to_string(),
            other => panic!("{}: {other:?}", v.name),
        }
    }

    #[test]
    fn refusals_name_the_parameter_the_value_and_what_is_accepted() {
        let mut c = Config::default();
        for (assignment, needles) in [
            (
                "load_source=banana",
                &["load_source", "banana", "1 (weibull_wind)", "7 (coupled)"][..],
            ),
            (
                "harmonics=1.5",
                &["harmonics", "1.5", "whole number", "range [0, 64]"],
            ),
            ("k_sp=fast", &["k_sp", "fast", "real number", "N/m"]),
            (
                "module=15000",
                &["module", "15000", "range [0.0001, 0.1] m"],
            ),
            ("b_sp=1e308", &["b_sp", "1e308", "range [0, 0.01] m"]),
            ("solver=4", &["solver", "4", "3 (rk4_guarded)"]),
        ] {
            let message = c.assign(assignment).unwrap_err().to_string();
            for needle in needles {
                assert!(message.contains(needle), "{assignment}: {message}");
            }
        }
        assert_eq!(c, Config::default());
    }

    #[test]
    fn enumerations_by_name_or_value() {
        let mut c = Config::default();
        c.assign("load_source=7").unwrap();
        assert_eq!(c.params.load_source, LoadSource::Coupled);
        c.assign("solver=1").unwrap();
        assert_eq!(c.solver.kind, SolverKind::Adaptive);
        assert!(c.assign("load_source=gusty").is_err());
        // Inputs and outputs are not parameters.
        assert!(c.assign("T_in=1").is_err());
        assert!(c.assign("F_sp1=1").is_err());
    }

    #[test]
    fn set_by_name_takes_enumeration_items_and_numbers() {
        let mut v = Variables::default();
        set_by_name(&mut v, "load_source", "cyclic", Phase::Instantiated).unwrap();
        assert_eq!(v.params.load_source, LoadSource::Cyclic);
        set_by_name(&mut v, "seed", "7", Phase::Instantiated).unwrap();
        assert_eq!(v.params.seed, 7);
        set_by_name(&mut v, "k_sp", "2e9", Phase::Instantiated).unwrap();
        assert_eq!(v.params.k_sp, 2e9);
        assert!(set_by_name(&mut v, "no_such", "1", Phase::Instantiated).is_err());
        assert!(set_by_name(&mut v, "load_source", "9", Phase::Instantiated).is_err());
    }
}
