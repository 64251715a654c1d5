//! The FMU's variables, declared once in `modelDescription/modelDescription.xml`.
//!
//! The build script (`fmi2_export::build`) checks that file and generates what is
//! included here: [`GUID`], [`BUILD_ID`] (of the sources), [`MODEL_IDENTIFIER`],
//! [`MODEL_DESCRIPTION`] (the XML to package), the value references per type in
//! [`vr`] (`vr::real::K_SP`, `vr::integer::Z_S`, `vr::integer::LOAD_SOURCE`, …), the
//! table [`VARIABLES`] (with each parameter's declared `min`/`max` and the named
//! [`Code`]s of the coded Integers `load_source` and `solver`), the enumeration types
//! [`ENUMERATIONS`] (none are declared: some hosts ignore Enumeration variables), the
//! log categories ([`LOG_CATEGORIES`], [`log_category`]) and the
//! [`default_experiment`].
//!
//! Below is the only mapping between value references and the core's structures:
//! [`Variables`] holds the parameters, solver settings and inputs (starting from the
//! XML start values) as the FMU's [`ValueStore`], and reads outputs and calculated
//! parameters from the core's [`Outputs`] and [`Derived`]. The store's provided
//! methods check what FMI 2.0 asks of a single value — known value reference of the
//! right type, settable with its causality and variability in the current [`Phase`],
//! finite Real, inside the declared `[min, max]` — and [`Derived::new`] and
//! [`SolverSettings::check`] judge the complete set (the same declared ranges, plus
//! the relations between parameters) when initialisation ends.

pub use fmi2_export::variables::{
    allowed, code, declared_range, Phase, VariableError, VariableErrorKind,
};
pub use fmi2_export::ValueStore;

use crate::load::LoadInputs;
use crate::model::finite::all_finite;
use crate::model::{Derived, LoadSource, Outputs, Params};
use crate::simulation::{SolverKind, SolverSettings};

include!(concat!(env!("OUT_DIR"), "/model_description.rs"));

/// Parameters, solver settings and inputs of one instance.
#[derive(Clone, Debug, PartialEq)]
pub struct Variables {
    pub params: Params,
    pub settings: SolverSettings,
    pub inputs: LoadInputs,
    /// Whether the host set `rtol` itself: then fmi2SetupExperiment's tolerance does
    /// not replace it (in whichever order the two calls come).
    pub rtol_given: bool,
}

impl Default for Variables {
    /// The start values of the model description.
    fn default() -> Self {
        let mut variables = Variables {
            params: Params::default(),
            settings: SolverSettings::default(),
            inputs: LoadInputs::default(),
            rtol_given: false,
        };
        fmi2_export::values::apply_start_values(&mut variables);
        // The start values are not the host's.
        variables.rtol_given = false;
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
    K_LSS => params.k_lss;
    C_LSS => params.c_lss;
    J_GEN => params.j_gen;
    HSS_RATIO => params.hss_ratio;
    OMEGA_ROTOR => inputs.omega_rotor;
    T_EM => inputs.t_em;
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
pub(super) fn output(outputs: &Outputs, value_reference: u32) -> Option<f64> {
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
        r::OMEGA_GEN => outputs.omega_gen,
        _ => return None,
    })
}

/// A calculated parameter from the core's [`Derived`].
pub(super) fn calculated(derived: &Derived, value_reference: u32) -> Option<f64> {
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

/// Whether every calculated parameter in `derived` is finite: the fields
/// [`calculated`] reads, read directly.
pub(super) fn calculated_finite(d: &Derived) -> bool {
    all_finite(&[
        d.eps_sp,
        d.eps_rp,
        d.ratio,
        d.t_rated,
        d.v_rated,
        d.omega_n,
        d.rated_mesh_force,
        d.c_sp,
        d.c_rp,
        d.i_c,
    ])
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

    /// Reads a Real as the FMU does: parameters and inputs from `self`, outputs from
    /// `outputs`, calculated parameters from `derived` (`None` while the core cannot
    /// provide them yet, which is reported as [`VariableErrorKind::NotAvailable`]).
    pub fn get_real_with(
        &self,
        value_reference: u32,
        outputs: Option<&Outputs>,
        derived: Option<&Derived>,
    ) -> Result<f64, VariableError> {
        match self.get_real(value_reference) {
            Err(e) if e.kind == VariableErrorKind::NotAvailable => {
                let value = match e.variable.map(|v| v.causality) {
                    Some(Causality::Output) => outputs.map(|o| output(o, value_reference)),
                    _ => derived.map(|d| calculated(d, value_reference)),
                };
                match value {
                    None => Err(e),
                    Some(x) => x.ok_or(VariableError {
                        kind: VariableErrorKind::NotMapped,
                        ..e
                    }),
                }
            }
            other => other,
        }
    }
}

/// The variable of this FMU accessed by the `access` functions with value reference
/// `value_reference` (see `fmi2_export::variables::lookup`).
pub fn lookup(
    access: VariableType,
    value_reference: u32,
) -> Result<&'static VariableInfo, VariableError> {
    fmi2_export::variables::lookup(VARIABLES, access, value_reference)
}

impl ValueStore for Variables {
    fn variables() -> &'static [VariableInfo] {
        VARIABLES
    }

    fn real(&self, vr: u32) -> Option<f64> {
        self.real_field(vr)
    }

    fn store_real(&mut self, vr: u32, value: f64) -> Result<(), VariableErrorKind> {
        let field = self
            .real_field_mut(vr)
            .ok_or(VariableErrorKind::NotMapped)?;
        *field = value;
        self.rtol_given |= vr == vr::real::RTOL;
        Ok(())
    }

    /// The experiment's tolerance is the adaptive solver's `rtol` (and the guarded
    /// RK4's), unless the host set `rtol` itself (then it is not used, without a
    /// message: the host chose its value); one outside `rtol`'s declared range is
    /// replaced by the nearest bound, one that is not a finite positive number
    /// ignored, each with a message.
    fn set_experiment_tolerance(&mut self, tolerance: f64) -> Result<(), String> {
        use fmi2_export::compact::Compact;
        if self.rtol_given {
            return Ok(());
        }
        let Ok(rtol) = lookup(VariableType::Real, vr::real::RTOL) else {
            return Ok(());
        };
        let (low, high) = declared_range(rtol);
        let taken = tolerance.clamp(low.unwrap_or(f64::MIN_POSITIVE), high.unwrap_or(f64::MAX));
        if !(tolerance > 0.0 && tolerance.is_finite()) {
            return Err(format!(
                "tolerance = {} is not a finite positive number (rtol's {}): ignored, \
                 rtol = {} is used",
                Compact(tolerance),
                allowed(rtol),
                Compact(self.settings.rtol)
            ));
        }
        self.settings.rtol = taken;
        if taken == tolerance {
            Ok(())
        } else {
            Err(format!(
                "tolerance = {} is outside rtol's {}: rtol = {} is used",
                Compact(tolerance),
                allowed(rtol),
                Compact(taken)
            ))
        }
    }

    fn integer(&self, vr: u32) -> Option<i32> {
        self.coded_field(vr).or_else(|| self.integer_field(vr))
    }

    fn store_integer(&mut self, vr: u32, value: i32) -> Result<(), VariableErrorKind> {
        match self.store_coded_field(vr, value) {
            Some(true) => Ok(()),
            Some(false) => Err(VariableErrorKind::OutOfRange {
                value: value.into(),
            }),
            None => {
                let field = self
                    .integer_field_mut(vr)
                    .ok_or(VariableErrorKind::NotMapped)?;
                *field = value;
                Ok(())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The output `vr` of `o`, writable (test only: each arm the one of [`output`]).
    fn output_mut(o: &mut Outputs, value_reference: u32) -> Option<&mut f64> {
        use vr::real as r;
        Some(match value_reference {
            r::X_SP1 => &mut o.x_sp[0],
            r::X_SP2 => &mut o.x_sp[1],
            r::X_SP3 => &mut o.x_sp[2],
            r::X_RP1 => &mut o.x_rp[0],
            r::X_RP2 => &mut o.x_rp[1],
            r::X_RP3 => &mut o.x_rp[2],
            r::F_SP1 => &mut o.f_sp[0],
            r::F_SP2 => &mut o.f_sp[1],
            r::F_SP3 => &mut o.f_sp[2],
            r::F_RP1 => &mut o.f_rp[0],
            r::F_RP2 => &mut o.f_rp[1],
            r::F_RP3 => &mut o.f_rp[2],
            r::T_C => &mut o.t_c,
            r::T_S => &mut o.t_s,
            r::OMEGA_C => &mut o.omega_c,
            r::OMEGA_S => &mut o.omega_s,
            r::V => &mut o.v,
            r::F_MESH => &mut o.f_mesh,
            r::K_SP1 => &mut o.k_sp1,
            r::K_RP1 => &mut o.k_rp1,
            r::K_GAMMA_SP => &mut o.k_gamma_sp,
            r::K_GAMMA_RP => &mut o.k_gamma_rp,
            r::OMEGA_GEN => &mut o.omega_gen,
            _ => return None,
        })
    }

    /// The calculated parameter `vr` of `d`, writable (test only).
    fn calculated_mut(d: &mut Derived, value_reference: u32) -> Option<&mut f64> {
        use vr::real as r;
        Some(match value_reference {
            r::EPS_SP => &mut d.eps_sp,
            r::EPS_RP => &mut d.eps_rp,
            r::RATIO => &mut d.ratio,
            r::T_RATED => &mut d.t_rated,
            r::V_RATED => &mut d.v_rated,
            r::OMEGA_N => &mut d.omega_n,
            r::F_MESH_RATED => &mut d.rated_mesh_force,
            r::C_SP => &mut d.c_sp,
            r::C_RP => &mut d.c_rp,
            r::I_C => &mut d.i_c,
            _ => return None,
        })
    }

    /// The fast finite checks (`Outputs::all_finite`, over every field of the
    /// outputs, and `calculated_finite`) cover every output and calculated
    /// parameter, each through the field that `output` / `calculated` read.
    #[test]
    fn the_finite_checks_cover_every_result() {
        let derived = Derived::new(&Variables::default().params).unwrap();
        assert!(Outputs::default().all_finite() && calculated_finite(&derived));
        let (mut outputs, mut calculated_params) = (0, 0);
        for v in VARIABLES {
            let r = v.value_reference;
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                match v.causality {
                    Causality::Output => {
                        let mut o = Outputs::default();
                        *output_mut(&mut o, r).unwrap_or_else(|| panic!("{}", v.name)) = bad;
                        assert_eq!(output(&o, r).map(f64::to_bits), Some(bad.to_bits()));
                        assert!(!o.all_finite(), "{} = {bad}", v.name);
                        outputs += 1;
                    }
                    Causality::CalculatedParameter => {
                        let mut d = derived.clone();
                        *calculated_mut(&mut d, r).unwrap_or_else(|| panic!("{}", v.name)) = bad;
                        assert_eq!(calculated(&d, r).map(f64::to_bits), Some(bad.to_bits()));
                        assert!(!calculated_finite(&d), "{} = {bad}", v.name);
                        calculated_params += 1;
                    }
                    _ => {}
                }
            }
        }
        assert_eq!((outputs, calculated_params), (3 * 23, 3 * 10));
    }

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
        assert_eq!(checked, 2 * 45 - 1);
    }
}
