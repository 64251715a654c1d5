//! The one mapping of FMU parameter names to the model's parameters and solver
//! settings, for `--set name=value`.
//!
//! Names are the FMU variable names of the model specification (§3, §4):
//! `z_s`, `J_s`, `E_sp`, `R`, `Cp`, `T_mean`, `load_source`, `solver`, … Reals take
//! any `f64` literal (`1.2e9`), Integers a whole number, Enumerations their item name
//! or value (`load_source=cyclic` or `load_source=6`, `solver=rk4` or `solver=2`).
//! Angles are in rad and all values in the FMU's SI units. After all assignments the
//! whole set is validated by [`Derived::new`] and [`SolverSettings::check`], whose
//! error names the parameter, its value and the allowed range.

use crate::model::{Derived, LoadSource, Params};
use crate::simulation::{SolverKind, SolverSettings};

use super::CliError;

/// Model parameters and solver settings, as the FMU's parameters.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Config {
    pub params: Params,
    pub solver: SolverSettings,
}

/// All FMU parameter names accepted by [`Config::set`].
pub const PARAMETER_NAMES: [&str; 39] = [
    "z_s",
    "z_p",
    "z_r",
    "module",
    "pressure_angle",
    "J_s",
    "J_p",
    "J_c",
    "m_p",
    "k_sp",
    "ki",
    "k_fluct",
    "harmonics",
    "zeta",
    "b_sp",
    "b_rp",
    "E_sp",
    "E_rp",
    "gamma_rs",
    "weibull_k",
    "weibull_c",
    "wind_sample_period",
    "rho",
    "R",
    "Cp",
    "P_rated",
    "omega_rated",
    "v_cut_in",
    "v_cut_out",
    "T_mean",
    "cyclic_amplitude",
    "cyclic_frequency",
    "omega_const",
    "seed",
    "load_source",
    "solver",
    "rtol",
    "max_step",
    "rk4_step",
];

fn bad_value(name: &str, value: &str, expected: &str) -> CliError {
    CliError::Usage(format!(
        "invalid value '{value}' for parameter {name}: expected {expected}"
    ))
}

fn real(name: &str, value: &str) -> Result<f64, CliError> {
    value
        .trim()
        .parse::<f64>()
        .map_err(|_| bad_value(name, value, "a real number"))
}

fn integer(name: &str, value: &str) -> Result<i32, CliError> {
    value
        .trim()
        .parse::<i32>()
        .map_err(|_| bad_value(name, value, "an integer"))
}

fn load_source(value: &str) -> Result<LoadSource, CliError> {
    let v = value.trim();
    LoadSource::from_name(v)
        .or_else(|| v.parse().ok().and_then(LoadSource::from_value))
        .ok_or_else(|| {
            let names: Vec<String> = LoadSource::ALL
                .iter()
                .map(|s| format!("{} ({})", s.name(), *s as i32))
                .collect();
            bad_value(
                "load_source",
                value,
                &format!("one of {}", names.join(", ")),
            )
        })
}

fn solver_kind(value: &str) -> Result<SolverKind, CliError> {
    match value.trim() {
        "adaptive" => Ok(SolverKind::Adaptive),
        "rk4" => Ok(SolverKind::Rk4),
        v => v
            .parse()
            .ok()
            .and_then(SolverKind::from_value)
            .ok_or_else(|| bad_value("solver", value, "adaptive (1) or rk4 (2)")),
    }
}

impl Config {
    /// Sets the parameter of FMU name `name` from its text `value` (not yet validated
    /// as a whole: see [`Config::validate`]).
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), CliError> {
        let p = &mut self.params;
        let s = &mut self.solver;
        let n = name;
        match name {
            "z_s" => p.z_s = integer(n, value)?,
            "z_p" => p.z_p = integer(n, value)?,
            "z_r" => p.z_r = integer(n, value)?,
            "module" => p.module = real(n, value)?,
            "pressure_angle" => p.pressure_angle = real(n, value)?,
            "J_s" => p.j_s = real(n, value)?,
            "J_p" => p.j_p = real(n, value)?,
            "J_c" => p.j_c = real(n, value)?,
            "m_p" => p.m_p = real(n, value)?,
            "k_sp" => p.k_sp = real(n, value)?,
            "ki" => p.ki = real(n, value)?,
            "k_fluct" => p.k_fluct = real(n, value)?,
            "harmonics" => p.harmonics = integer(n, value)?,
            "zeta" => p.zeta = real(n, value)?,
            "b_sp" => p.b_sp = real(n, value)?,
            "b_rp" => p.b_rp = real(n, value)?,
            "E_sp" => p.e_sp = real(n, value)?,
            "E_rp" => p.e_rp = real(n, value)?,
            "gamma_rs" => p.gamma_rs = real(n, value)?,
            "weibull_k" => p.weibull_k = real(n, value)?,
            "weibull_c" => p.weibull_c = real(n, value)?,
            "wind_sample_period" => p.wind_sample_period = real(n, value)?,
            "rho" => p.rho = real(n, value)?,
            "R" => p.rotor_radius = real(n, value)?,
            "Cp" => p.cp = real(n, value)?,
            "P_rated" => p.p_rated = real(n, value)?,
            "omega_rated" => p.omega_rated = real(n, value)?,
            "v_cut_in" => p.v_cut_in = real(n, value)?,
            "v_cut_out" => p.v_cut_out = real(n, value)?,
            "T_mean" => p.t_mean = real(n, value)?,
            "cyclic_amplitude" => p.cyclic_amplitude = real(n, value)?,
            "cyclic_frequency" => p.cyclic_frequency = real(n, value)?,
            "omega_const" => p.omega_const = real(n, value)?,
            "seed" => p.seed = integer(n, value)?,
            "load_source" => p.load_source = load_source(value)?,
            "solver" => s.kind = solver_kind(value)?,
            "rtol" => s.rtol = real(n, value)?,
            "max_step" => s.max_step = real(n, value)?,
            "rk4_step" => s.rk4_step = real(n, value)?,
            _ => {
                return Err(CliError::Usage(format!(
                    "unknown parameter '{name}'; parameters are: {}",
                    PARAMETER_NAMES.join(", ")
                )))
            }
        }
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

    #[test]
    fn every_listed_name_is_accepted() {
        let mut c = Config::default();
        for name in PARAMETER_NAMES {
            let value = match name {
                "load_source" => "cyclic",
                "solver" => "rk4",
                "z_s" => "21",
                "z_p" => "39",
                "z_r" => "99",
                "harmonics" | "seed" => "5",
                _ => "0.5",
            };
            c.set(name, value).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        assert_eq!(c.params.load_source, LoadSource::Cyclic);
        assert_eq!(c.solver.kind, SolverKind::Rk4);
        assert_eq!(c.params.rotor_radius, 0.5);
    }

    #[test]
    fn enumerations_by_name_or_value() {
        let mut c = Config::default();
        c.assign("load_source=7").unwrap();
        assert_eq!(c.params.load_source, LoadSource::Coupled);
        c.assign("solver=1").unwrap();
        assert_eq!(c.solver.kind, SolverKind::Adaptive);
        assert!(c.assign("load_source=gusty").is_err());
    }
}
