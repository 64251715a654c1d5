//! The FMU's variables, declared once in `modelDescription/modelDescription.xml`.
//!
//! `build.rs` checks that file and generates what is included here: [`GUID`],
//! [`MODEL_IDENTIFIER`], [`MODEL_DESCRIPTION`] (the XML to package), the value
//! references per type in [`vr`] (`vr::real::K_SP`, `vr::integer::Z_S`,
//! `vr::integer::LOAD_SOURCE`, …), the table [`VARIABLES`] (with each parameter's
//! declared `min`/`max` and the named [`Code`]s of the coded Integers `load_source`
//! and `solver`), the enumeration types [`ENUMERATIONS`] (none are declared: some
//! hosts ignore Enumeration variables), the log categories ([`LOG_CATEGORIES`],
//! [`log_category`]) and the [`default_experiment`].
//!
//! Below is the only mapping between value references and the core's structures:
//! [`Variables`] holds the parameters, solver settings and inputs (starting from the
//! XML start values) and reads outputs and calculated parameters from the core's
//! [`Outputs`] and [`Derived`]. Set/get check what FMI 2.0 asks of a single value —
//! known value reference of the right type, settable with its causality and
//! variability in the current [`Phase`], finite Real, inside the declared
//! `[min, max]` — and [`Derived::new`] and [`SolverSettings::check`] judge the
//! complete set (the same declared ranges, plus the relations between parameters)
//! when initialisation ends.
//!
//! Value references are unique across types in this FMU, so a value reference used
//! with the wrong function is reported as a type mismatch.

use std::fmt;

use crate::load::LoadInputs;
use crate::model::{Derived, LoadSource, Outputs, Params};
use crate::simulation::{SolverKind, SolverSettings};

#[path = "../../build/fmi_types.rs"]
mod fmi_types;
pub use fmi_types::{Causality, Initial, Variability, VariableType};

include!(concat!(env!("OUT_DIR"), "/model_description.rs"));

/// The state of an instance, as far as setting variables is concerned (FMI 2.0
/// Co-Simulation state machine).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Phase {
    /// After `fmi2Instantiate`, before `fmi2EnterInitializationMode`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    Initialization,
    /// After `fmi2ExitInitializationMode` (step complete, step failed, …).
    Running,
}

impl Phase {
    fn describe(self) -> &'static str {
        match self {
            Phase::Instantiated => "before initialisation",
            Phase::Initialization => "during initialisation",
            Phase::Running => "after initialisation",
        }
    }
}

/// Why a set or get was refused.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VariableErrorKind {
    /// No variable of the requested type has this value reference.
    UnknownValueReference,
    /// The value reference belongs to a variable of another type.
    WrongType { declared: VariableType },
    /// The variable cannot be set with its causality and variability in this phase.
    NotSettable { phase: Phase },
    /// NaN or an infinite value for a Real.
    NotFinite { value: f64 },
    /// A value outside the variable's declared `[min, max]`.
    OutOfRange { value: f64 },
    /// An output or calculated parameter asked for before the model could compute it.
    NotAvailable,
    /// Declared in the model description but not mapped to the model (a defect of
    /// this crate, kept as an error rather than a panic at the C boundary).
    NotMapped,
}

/// A refused set or get: which value reference (and variable, if it exists) and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VariableError {
    /// The value reference passed.
    pub value_reference: u32,
    /// The type of the function used (Real, Integer, Boolean or String).
    pub access: VariableType,
    /// The variable with this value reference, if there is one.
    pub variable: Option<&'static VariableInfo>,
    pub kind: VariableErrorKind,
}

impl VariableError {
    /// The FMU name of the variable, if the value reference exists.
    pub fn name(&self) -> Option<&'static str> {
        self.variable.map(|v| v.name)
    }
}

impl fmt::Display for VariableError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let access = self.access.name();
        let vr = self.value_reference;
        let Some(v) = self.variable else {
            return write!(f, "no {access} variable has value reference {vr}");
        };
        let name = v.name;
        match self.kind {
            VariableErrorKind::UnknownValueReference => {
                write!(f, "no {access} variable has value reference {vr}")
            }
            VariableErrorKind::WrongType { declared } => write!(
                f,
                "value reference {vr} is the {} variable `{name}`, not a {access} variable",
                declared.name()
            ),
            VariableErrorKind::NotSettable { phase } => write!(
                f,
                "`{name}` (vr {vr}, causality {}, variability {}) cannot be set {}",
                v.causality.name(),
                v.variability.name(),
                phase.describe()
            ),
            VariableErrorKind::NotFinite { value } => {
                write!(f, "`{name}` (vr {vr}) refuses the non-finite value {value}")
            }
            VariableErrorKind::OutOfRange { value } => {
                write!(
                    f,
                    "`{name}` (vr {vr}) refuses {}: allowed {}",
                    crate::compact::Compact(value),
                    allowed(v)
                )
            }
            VariableErrorKind::NotAvailable => write!(
                f,
                "`{name}` (vr {vr}, causality {}) is not available before the model is \
                 initialised",
                v.causality.name()
            ),
            VariableErrorKind::NotMapped => write!(
                f,
                "`{name}` (vr {vr}) is declared but not mapped to the model (internal error)"
            ),
        }
    }
}

impl std::error::Error for VariableError {}

/// The enumeration type called `name`.
pub fn enumeration(name: &str) -> Option<&'static EnumerationType> {
    ENUMERATIONS.iter().find(|e| e.name == name)
}

fn bound(value: Option<Start>) -> Option<f64> {
    match value {
        Some(Start::Real(x)) => Some(x),
        Some(Start::Integer(x)) => Some(f64::from(x)),
        _ => None,
    }
}

/// The declared `[min, max]` of `variable` as numbers (`None` where not declared).
pub fn declared_range(variable: &VariableInfo) -> (Option<f64>, Option<f64>) {
    (bound(variable.min), bound(variable.max))
}

/// What `variable` accepts, in words: its named codes, or its declared range and unit.
pub fn allowed(variable: &VariableInfo) -> String {
    if !variable.codes.is_empty() {
        let codes: Vec<String> = variable
            .codes
            .iter()
            .map(|c| format!("{} ({})", c.value, c.name))
            .collect();
        return format!("one of {}", codes.join(", "));
    }
    let (lo, hi) = declared_range(variable);
    let unit = variable.unit.map_or(String::new(), |u| format!(" {u}"));
    format!(
        "range [{}, {}]{unit}",
        lo.map_or("-inf".to_string(), |x| crate::compact::Compact(x)
            .to_string()),
        hi.map_or("inf".to_string(), |x| crate::compact::Compact(x)
            .to_string())
    )
}

/// The code of `variable` called `name`, if it is a coded Integer with such a code.
pub fn code(variable: &VariableInfo, name: &str) -> Option<i32> {
    variable
        .codes
        .iter()
        .find(|c| c.name == name)
        .map(|c| c.value)
}

/// Refuses a value outside the declared range of `variable`.
fn check_declared_range(variable: &VariableInfo, value: f64) -> Result<(), VariableErrorKind> {
    let (lo, hi) = declared_range(variable);
    if lo.is_some_and(|lo| value < lo) || hi.is_some_and(|hi| value > hi) {
        Err(VariableErrorKind::OutOfRange { value })
    } else {
        Ok(())
    }
}

/// The variable accessed by the `access` functions (Real, Integer, Boolean or String;
/// Integer also reaches Enumerations) with value reference `value_reference`.
pub fn lookup(
    access: VariableType,
    value_reference: u32,
) -> Result<&'static VariableInfo, VariableError> {
    let error = |variable, kind| VariableError {
        value_reference,
        access,
        variable,
        kind,
    };
    let access = access.access();
    let mut other = None;
    for v in VARIABLES
        .iter()
        .filter(|v| v.value_reference == value_reference)
    {
        if v.var_type.access() == access {
            return Ok(v);
        }
        other = Some(v);
    }
    Err(match other {
        Some(v) => error(
            Some(v),
            VariableErrorKind::WrongType {
                declared: v.var_type,
            },
        ),
        None => error(None, VariableErrorKind::UnknownValueReference),
    })
}

/// Whether FMI 2.0 lets `variable` be set in `phase` (Co-Simulation state machine):
/// before initialisation, variables with initial exact or approx; during it, those
/// with initial exact; after it, tunable parameters; inputs always; constants never.
pub fn settable(variable: &VariableInfo, phase: Phase) -> bool {
    if variable.variability == Variability::Constant {
        return false;
    }
    if variable.causality == Causality::Input {
        return true;
    }
    match phase {
        Phase::Instantiated => matches!(variable.initial, Some(Initial::Exact | Initial::Approx)),
        Phase::Initialization => variable.initial == Some(Initial::Exact),
        Phase::Running => {
            variable.causality == Causality::Parameter
                && variable.variability == Variability::Tunable
        }
    }
}

/// Parameters, solver settings and inputs of one instance.
#[derive(Clone, Debug, PartialEq)]
pub struct Variables {
    pub params: Params,
    pub settings: SolverSettings,
    pub inputs: LoadInputs,
}

impl Default for Variables {
    /// The start values of the model description.
    fn default() -> Self {
        let mut variables = Variables {
            params: Params::default(),
            settings: SolverSettings::default(),
            inputs: LoadInputs::default(),
        };
        for v in VARIABLES {
            let stored = match v.start {
                Some(Start::Real(x)) => variables.store_real(v, x),
                Some(Start::Integer(x)) => variables.store_integer(v, x),
                Some(Start::Boolean(_) | Start::String(_)) => Err(VariableErrorKind::NotMapped),
                None => Ok(()),
            };
            // The generator guarantees typed, finite starts that are items; the tests
            // guarantee every start is mapped.
            debug_assert!(stored.is_ok(), "start value of {} not applied", v.name);
        }
        variables
    }
}

/// Maps value references of one type to fields of [`Variables`], once, for both
/// reading and writing.
macro_rules! field_map {
    ($read:ident, $write:ident, $ty:ty, $module:ident {
        $($vr:ident => $($field:ident).+ $([$index:literal])?;)*
    }) => {
        impl Variables {
            fn $read(&self, value_reference: u32) -> Option<$ty> {
                match value_reference {
                    $(vr::$module::$vr => Some(self $(.$field)+ $([$index])?),)*
                    _ => None,
                }
            }

            fn $write(&mut self, value_reference: u32) -> Option<&mut $ty> {
                match value_reference {
                    $(vr::$module::$vr => Some(&mut self $(.$field)+ $([$index])?),)*
                    _ => None,
                }
            }
        }
    };
}

field_map!(real_field, real_field_mut, f64, real {
    MODULE => params.module;
    PRESSURE_ANGLE => params.pressure_angle;
    J_S => params.j_s;
    J_P => params.j_p;
    J_C => params.j_c;
    M_P => params.m_p;
    K_SP => params.k_sp;
    KI => params.ki;
    K_FLUCT => params.k_fluct;
    ZETA => params.zeta;
    B_SP => params.b_sp;
    B_RP => params.b_rp;
    E_SP => params.e_sp;
    E_RP => params.e_rp;
    GAMMA_RS => params.gamma_rs;
    WEIBULL_K => params.weibull_k;
    WEIBULL_C => params.weibull_c;
    WIND_SAMPLE_PERIOD => params.wind_sample_period;
    RHO => params.rho;
    R => params.rotor_radius;
    CP => params.cp;
    P_RATED => params.p_rated;
    OMEGA_RATED => params.omega_rated;
    V_CUT_IN => params.v_cut_in;
    V_CUT_OUT => params.v_cut_out;
    T_MEAN => params.t_mean;
    CYCLIC_AMPLITUDE => params.cyclic_amplitude;
    CYCLIC_FREQUENCY => params.cyclic_frequency;
    OMEGA_CONST => params.omega_const;
    RTOL => settings.rtol;
    MAX_STEP => settings.max_step;
    RK4_STEP => settings.rk4_step;
    T_IN => inputs.t_in;
    OMEGA_IN => inputs.omega_in;
    V_WIND => inputs.v_wind;
    T_GEN => inputs.t_gen;
    E_POS1 => params.e_pos[0];
    E_POS2 => params.e_pos[1];
    E_POS3 => params.e_pos[2];
});

field_map!(integer_field, integer_field_mut, i32, integer {
    Z_S => params.z_s;
    Z_P => params.z_p;
    Z_R => params.z_r;
    HARMONICS => params.harmonics;
    SEED => params.seed;
    MAX_STEPS_PER_CALL => settings.max_steps_per_call;
});

/// An output from the core's [`Outputs`].
fn output(outputs: &Outputs, value_reference: u32) -> Option<f64> {
    use vr::real as r;
    Some(match value_reference {
        r::X_SP1 => outputs.x_sp[0],
        r::X_SP2 => outputs.x_sp[1],
        r::X_SP3 => outputs.x_sp[2],
        r::X_RP1 => outputs.x_rp[0],
        r::X_RP2 => outputs.x_rp[1],
        r::X_RP3 => outputs.x_rp[2],
        r::F_SP1 => outputs.f_sp[0],
        r::F_SP2 => outputs.f_sp[1],
        r::F_SP3 => outputs.f_sp[2],
        r::F_RP1 => outputs.f_rp[0],
        r::F_RP2 => outputs.f_rp[1],
        r::F_RP3 => outputs.f_rp[2],
        r::T_C => outputs.t_c,
        r::T_S => outputs.t_s,
        r::OMEGA_C => outputs.omega_c,
        r::OMEGA_S => outputs.omega_s,
        r::V => outputs.v,
        r::F_MESH => outputs.f_mesh,
        r::K_SP1 => outputs.k_sp1,
        r::K_RP1 => outputs.k_rp1,
        r::K_GAMMA_SP => outputs.k_gamma_sp,
        r::K_GAMMA_RP => outputs.k_gamma_rp,
        _ => return None,
    })
}

/// The first output or calculated parameter (in declaration order) whose value in
/// `outputs` and `derived` is not finite, if any.
pub fn first_non_finite_result(
    outputs: &Outputs,
    derived: &Derived,
) -> Option<(&'static str, f64)> {
    VARIABLES
        .iter()
        .filter_map(|v| {
            let x = match v.causality {
                Causality::Output => output(outputs, v.value_reference),
                Causality::CalculatedParameter => calculated(derived, v.value_reference),
                _ => None,
            }?;
            Some((v.name, x))
        })
        .find(|(_, x)| !x.is_finite())
}

/// A calculated parameter from the core's [`Derived`].
fn calculated(derived: &Derived, value_reference: u32) -> Option<f64> {
    use vr::real as r;
    Some(match value_reference {
        r::EPS_SP => derived.eps_sp,
        r::EPS_RP => derived.eps_rp,
        r::RATIO => derived.ratio,
        r::T_RATED => derived.t_rated,
        r::V_RATED => derived.v_rated,
        r::OMEGA_N => derived.omega_n,
        r::F_MESH_RATED => derived.rated_mesh_force,
        r::C_SP => derived.c_sp,
        r::C_RP => derived.c_rp,
        r::I_C => derived.i_c,
        _ => return None,
    })
}

impl Variables {
    /// The coded Integers, whose core fields are Rust enums.
    fn coded_field(&self, value_reference: u32) -> Option<i32> {
        match value_reference {
            vr::integer::LOAD_SOURCE => Some(self.params.load_source as i32),
            vr::integer::SOLVER => Some(self.settings.kind as i32),
            _ => None,
        }
    }

    /// Stores a coded Integer; `None` if the value reference is not coded, `Some(false)`
    /// if the core's enum has no such value.
    fn store_coded_field(&mut self, value_reference: u32, value: i32) -> Option<bool> {
        match value_reference {
            vr::integer::LOAD_SOURCE => Some(match LoadSource::from_value(value) {
                Some(source) => {
                    self.params.load_source = source;
                    true
                }
                None => false,
            }),
            vr::integer::SOLVER => Some(match SolverKind::from_value(value) {
                Some(kind) => {
                    self.settings.kind = kind;
                    true
                }
                None => false,
            }),
            _ => None,
        }
    }

    fn store_real(&mut self, v: &VariableInfo, value: f64) -> Result<(), VariableErrorKind> {
        if !value.is_finite() {
            return Err(VariableErrorKind::NotFinite { value });
        }
        check_declared_range(v, value)?;
        let field = self
            .real_field_mut(v.value_reference)
            .ok_or(VariableErrorKind::NotMapped)?;
        *field = value;
        Ok(())
    }

    fn store_integer(&mut self, v: &VariableInfo, value: i32) -> Result<(), VariableErrorKind> {
        if v.var_type != VariableType::Integer {
            return Err(VariableErrorKind::NotMapped);
        }
        check_declared_range(v, f64::from(value))?;
        match self.store_coded_field(v.value_reference, value) {
            Some(true) => return Ok(()),
            Some(false) => {
                return Err(VariableErrorKind::OutOfRange {
                    value: value.into(),
                })
            }
            None => {}
        }
        let field = self
            .integer_field_mut(v.value_reference)
            .ok_or(VariableErrorKind::NotMapped)?;
        *field = value;
        Ok(())
    }

    /// The variable for a set in `phase`, if it may be set then.
    fn for_set(
        access: VariableType,
        value_reference: u32,
        phase: Phase,
    ) -> Result<&'static VariableInfo, VariableError> {
        let v = lookup(access, value_reference)?;
        if settable(v, phase) {
            Ok(v)
        } else {
            Err(failure(v, access, VariableErrorKind::NotSettable { phase }))
        }
    }

    /// The first Real parameter or input (in declaration order) whose value is not
    /// finite, if any (only a deserialized state can hold one).
    pub fn first_non_finite(&self) -> Option<(&'static str, f64)> {
        VARIABLES
            .iter()
            .filter(|v| v.var_type == VariableType::Real)
            .filter_map(|v| Some((v.name, self.real_field(v.value_reference)?)))
            .find(|(_, x)| !x.is_finite())
    }

    /// Sets a Real parameter or input.
    pub fn set_real(
        &mut self,
        value_reference: u32,
        value: f64,
        phase: Phase,
    ) -> Result<(), VariableError> {
        let v = match Self::for_set(VariableType::Real, value_reference, phase) {
            Err(e)
                if self.resets_fixed(&e, || {
                    self.real_field(value_reference)
                        .is_some_and(|x| x.to_bits() == value.to_bits())
                }) =>
            {
                return Ok(())
            }
            other => other?,
        };
        self.store_real(v, value)
            .map_err(|kind| failure(v, VariableType::Real, kind))
    }

    /// Whether a refused set is a fixed parameter set again, after initialisation, to
    /// the value it already has: accepted as a no-op, so that hosts that send every
    /// start value before each step (the FMU Compliance Checker with an input file)
    /// can still set parameters before initialisation. Any other value stays refused.
    fn resets_fixed(&self, error: &VariableError, unchanged: impl FnOnce() -> bool) -> bool {
        matches!(
            error.kind,
            VariableErrorKind::NotSettable {
                phase: Phase::Running
            }
        ) && error
            .variable
            .is_some_and(|v| v.causality == Causality::Parameter)
            && unchanged()
    }

    /// Reads a Real: parameters and inputs from `self`, outputs from `outputs`,
    /// calculated parameters from `derived` (`None` while the core cannot provide
    /// them yet, which is reported as [`VariableErrorKind::NotAvailable`]).
    pub fn get_real(
        &self,
        value_reference: u32,
        outputs: Option<&Outputs>,
        derived: Option<&Derived>,
    ) -> Result<f64, VariableError> {
        let v = lookup(VariableType::Real, value_reference)?;
        let fail = |kind| failure(v, VariableType::Real, kind);
        let value = match v.causality {
            Causality::Output => output(
                outputs.ok_or_else(|| fail(VariableErrorKind::NotAvailable))?,
                value_reference,
            ),
            Causality::CalculatedParameter => calculated(
                derived.ok_or_else(|| fail(VariableErrorKind::NotAvailable))?,
                value_reference,
            ),
            _ => self.real_field(value_reference),
        };
        value.ok_or_else(|| fail(VariableErrorKind::NotMapped))
    }

    /// Sets an Integer parameter.
    pub fn set_integer(
        &mut self,
        value_reference: u32,
        value: i32,
        phase: Phase,
    ) -> Result<(), VariableError> {
        let v = match Self::for_set(VariableType::Integer, value_reference, phase) {
            Err(e) if self.resets_fixed(&e, || self.get_integer(value_reference) == Ok(value)) => {
                return Ok(())
            }
            other => other?,
        };
        self.store_integer(v, value)
            .map_err(|kind| failure(v, VariableType::Integer, kind))
    }

    /// Reads an Integer (a coded one as its code).
    pub fn get_integer(&self, value_reference: u32) -> Result<i32, VariableError> {
        let v = lookup(VariableType::Integer, value_reference)?;
        let value = self
            .coded_field(value_reference)
            .or_else(|| self.integer_field(value_reference));
        value.ok_or_else(|| failure(v, VariableType::Integer, VariableErrorKind::NotMapped))
    }

    /// Sets a Boolean (this FMU declares none, so this reports why it cannot).
    pub fn set_boolean(
        &mut self,
        value_reference: u32,
        _value: bool,
        phase: Phase,
    ) -> Result<(), VariableError> {
        let v = Self::for_set(VariableType::Boolean, value_reference, phase)?;
        Err(failure(
            v,
            VariableType::Boolean,
            VariableErrorKind::NotMapped,
        ))
    }

    /// Reads a Boolean (this FMU declares none, so this reports why it cannot).
    pub fn get_boolean(&self, value_reference: u32) -> Result<bool, VariableError> {
        let v = lookup(VariableType::Boolean, value_reference)?;
        Err(failure(
            v,
            VariableType::Boolean,
            VariableErrorKind::NotMapped,
        ))
    }

    /// Sets a String (this FMU declares none, so this reports why it cannot).
    pub fn set_string(
        &mut self,
        value_reference: u32,
        _value: &str,
        phase: Phase,
    ) -> Result<(), VariableError> {
        let v = Self::for_set(VariableType::String, value_reference, phase)?;
        Err(failure(
            v,
            VariableType::String,
            VariableErrorKind::NotMapped,
        ))
    }

    /// Reads a String (this FMU declares none, so this reports why it cannot).
    pub fn get_string(&self, value_reference: u32) -> Result<&str, VariableError> {
        let v = lookup(VariableType::String, value_reference)?;
        Err(failure(
            v,
            VariableType::String,
            VariableErrorKind::NotMapped,
        ))
    }
}

fn failure(
    variable: &'static VariableInfo,
    access: VariableType,
    kind: VariableErrorKind,
) -> VariableError {
    VariableError {
        value_reference: variable.value_reference,
        access,
        variable: Some(variable),
        kind,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The model refuses every value outside a declared range by itself (for users of
    /// the crate who build `Params` without the FMI layer): each field is written
    /// directly, past the set's own check, and the whole-set validation must name it.
    #[test]
    fn the_model_enforces_every_declared_range() {
        let mut checked = 0;
        for v in VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
        {
            let (Some(lo), Some(hi)) = declared_range(v) else {
                panic!("{} declares no range", v.name)
            };
            if !v.codes.is_empty() {
                continue; // a core enum cannot hold a value outside its codes
            }
            let integer = v.var_type == VariableType::Integer;
            let margin = |x: f64| {
                if integer {
                    1.0
                } else {
                    x.abs().max(1.0) * 1e-6
                }
            };
            for bad in [lo - margin(lo), hi + margin(hi)] {
                if integer && bad > f64::from(i32::MAX) {
                    continue; // `seed` spans every non-negative i32
                }
                let mut vars = Variables::default();
                let r = v.value_reference;
                if let Some(field) = vars.real_field_mut(r) {
                    *field = bad;
                } else if let Some(field) = vars.integer_field_mut(r) {
                    *field = bad as i32;
                } else {
                    panic!("{} is not mapped", v.name);
                }
                let refused = vars
                    .settings
                    .check()
                    .and_then(|()| Derived::new(&vars.params).map(|_| ()))
                    .expect_err(v.name);
                assert_eq!(refused.name, v.name, "{refused}");
                assert!(refused.allowed.contains("range ["), "{refused}");
                checked += 1;
            }
        }
        assert_eq!(checked, 2 * 41 - 1);
    }
}
