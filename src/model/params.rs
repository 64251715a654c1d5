//! The parameter set of the gear stage and its load, with the defaults of the
//! model specification (§3) and the validation that refuses impossible sets.
//!
//! Provenance of the defaults: the source paper's parameter tables are not
//! available, and the specification takes its §3 values from published 1.5 MW
//! drivetrain data: the WindPACT 1.5 MW rotor (R = 35 m, rated 20.46 rpm; Malcolm &
//! Hansen 2006) and the tooth numbers 21/39/99 of the planetary stage of NREL's
//! Gearbox Reliability Collaborative gearbox (Link et al. 2011), scaled to 700 kN·m.
//! The inertias, the mesh stiffness, its fluctuation, the damping ratio, the
//! backlashes and the mesh errors are the specification's values as given; they
//! are plausible for that size but not one published geometry (`docs/REFERENCES.md`).
//!
//! Every field is named after its FMU variable (lower-cased: `J_s` → `j_s`,
//! `R` → `rotor_radius`). Validation reports the first offending parameter with its
//! value and the allowed range; the derived quantities are in [`super::derived`].

use std::fmt;

use fmi2_export::compact::Compact;

/// Which load drives the stage (spec §2, FMU Enumeration `load_source`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoadSource {
    /// Carrier torque and speed from the turbine curve of the Weibull wind `v(seed, t)`.
    WeibullWind = 1,
    /// Turbine curve of the input `v_wind`.
    WindInput = 2,
    /// Input torque `T_in`; nominal speed from the turbine curve.
    TorqueInput = 3,
    /// Input speed `omega_in`; torque from the turbine curve.
    SpeedInput = 4,
    /// Input torque `T_in` and input speed `omega_in`.
    TorqueSpeedInput = 5,
    /// `T_mean (1 + a sin 2πft)` at the constant speed `omega_const`.
    Cyclic = 6,
    /// Carrier torque `T_in` and sun torque `T_gen` as inputs; rigid-body motion integrated.
    Coupled = 7,
    /// Rotor speed `omega_rotor` through the compliant main shaft on the carrier and
    /// the generator's torque `T_em` on the sun, which carries the generator rotor;
    /// rigid-body motion integrated (spec §5.2).
    ShaftCoupled = 8,
}

impl LoadSource {
    /// All sources in the order of their FMU values.
    pub const ALL: [LoadSource; 8] = [
        LoadSource::WeibullWind,
        LoadSource::WindInput,
        LoadSource::TorqueInput,
        LoadSource::SpeedInput,
        LoadSource::TorqueSpeedInput,
        LoadSource::Cyclic,
        LoadSource::Coupled,
        LoadSource::ShaftCoupled,
    ];

    /// The source with FMU value `value`, if there is one.
    pub fn from_value(value: i32) -> Option<LoadSource> {
        Self::ALL.into_iter().find(|s| *s as i32 == value)
    }

    /// The FMU enumeration item name.
    pub fn name(self) -> &'static str {
        match self {
            LoadSource::WeibullWind => "weibull_wind",
            LoadSource::WindInput => "wind_input",
            LoadSource::TorqueInput => "torque_input",
            LoadSource::SpeedInput => "speed_input",
            LoadSource::TorqueSpeedInput => "torque_speed_input",
            LoadSource::Cyclic => "cyclic",
            LoadSource::Coupled => "coupled",
            LoadSource::ShaftCoupled => "shaft_coupled",
        }
    }

    /// The source with enumeration item name `name`.
    pub fn from_name(name: &str) -> Option<LoadSource> {
        Self::ALL.into_iter().find(|s| s.name() == name)
    }
}

/// Physical parameters of the stage and its load. SI units, angles in rad.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    /// Sun, planet and ring tooth numbers.
    pub z_s: i32,
    pub z_p: i32,
    pub z_r: i32,
    /// Module m \[m\].
    pub module: f64,
    /// Pressure angle α \[rad\].
    pub pressure_angle: f64,
    /// Moments of inertia of sun, one planet and carrier [kg·m²].
    pub j_s: f64,
    pub j_p: f64,
    pub j_c: f64,
    /// Mass of one planet \[kg\] (its translation adds N m_p a² to the carrier inertia).
    pub m_p: f64,
    /// Mean sun–planet mesh stiffness k̄sp [N/m].
    pub k_sp: f64,
    /// Stiffness ratio ki = k̄rp / k̄sp.
    pub ki: f64,
    /// Relative stiffness fluctuation κ = (kmax − kmin)/k̄.
    pub k_fluct: f64,
    /// Harmonics H of the truncated stiffness series.
    pub harmonics: i32,
    /// Mesh damping ratio ζ.
    pub zeta: f64,
    /// Half backlashes \[m\].
    pub b_sp: f64,
    pub b_rp: f64,
    /// Mesh error amplitudes \[m\].
    pub e_sp: f64,
    pub e_rp: f64,
    /// Ring–sun mesh phase γrs (fraction of a mesh cycle).
    pub gamma_rs: f64,
    /// Weibull shape k and scale c \[m/s\] of the wind.
    pub weibull_k: f64,
    pub weibull_c: f64,
    /// Time between Weibull wind samples \[s\].
    pub wind_sample_period: f64,
    /// Air density \[kg/m³\], rotor radius R \[m\], power coefficient Cp.
    pub rho: f64,
    pub rotor_radius: f64,
    pub cp: f64,
    /// Rated power \[W\] and rated rotor (carrier) speed \[rad/s\].
    pub p_rated: f64,
    pub omega_rated: f64,
    /// Cut-in and cut-out wind speeds \[m/s\].
    pub v_cut_in: f64,
    pub v_cut_out: f64,
    /// Cyclic load: mean torque \[N·m\], relative amplitude, frequency \[Hz\], speed \[rad/s\].
    pub t_mean: f64,
    pub cyclic_amplitude: f64,
    pub cyclic_frequency: f64,
    pub omega_const: f64,
    /// Seed of the Weibull wind.
    pub seed: i32,
    /// The load source.
    pub load_source: LoadSource,
    /// Tangential position errors of the planet pins \[m\], positive in the direction
    /// of carrier rotation (spec §5.1, FMU `e_pos1..3`).
    pub e_pos: [f64; PLANETS],
    /// The drivetrain of the shaft-coupled load source (8): main-shaft torsional
    /// stiffness [N·m/rad] and damping [N·m·s/rad] between rotor and carrier, the
    /// generator rotor's inertia [kg·m²] and the ratio `hss_ratio` of the generator
    /// speed to the sun speed (the stages after this one and the high-speed shaft,
    /// rigid).
    pub k_lss: f64,
    pub c_lss: f64,
    pub j_gen: f64,
    pub hss_ratio: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            z_s: 21,
            z_p: 39,
            z_r: 99,
            module: 0.015,
            pressure_angle: 20f64.to_radians(),
            j_s: 3.64,
            j_p: 18.7,
            j_c: 417.0,
            m_p: 287.0,
            k_sp: 1.21e9,
            ki: 1.5,
            k_fluct: 0.4,
            harmonics: 5,
            zeta: 0.05,
            b_sp: 100e-6,
            b_rp: 100e-6,
            e_sp: 20e-6,
            e_rp: 20e-6,
            gamma_rs: 0.0,
            weibull_k: 4.5065,
            weibull_c: 13.1485,
            wind_sample_period: 1.0,
            rho: 1.225,
            rotor_radius: 35.0,
            cp: 0.55,
            p_rated: 1.5e6,
            omega_rated: 2.1428,
            v_cut_in: 3.0,
            v_cut_out: 25.0,
            t_mean: 700e3,
            cyclic_amplitude: 0.1,
            cyclic_frequency: 1.0,
            omega_const: 2.1428,
            seed: 1,
            load_source: LoadSource::WeibullWind,
            e_pos: [0.0; PLANETS],
            k_lss: 5.6e9,
            c_lss: 1.0e7,
            j_gen: 53.036,
            hss_ratio: 15.393875,
        }
    }
}

pub use fmi2_export::params::ParamError;

fn refuse(name: &'static str, value: impl fmt::Display, allowed: impl Into<String>) -> ParamError {
    ParamError {
        name,
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

/// Number of planets (the model is built for three equally spaced planets).
pub const PLANETS: usize = 3;

/// Highest number of stiffness harmonics accepted (the declared maximum of `harmonics`).
pub const MAX_HARMONICS: i32 = super::ranges::HARMONICS.max;

impl Params {
    /// Checks every parameter against its declared range ([`super::ranges`]) and the
    /// relations that do not need the derived geometry. Geometry checks (contact
    /// ratios) follow in [`super::derived::Derived::new`].
    pub fn check_ranges(&self) -> Result<(), ParamError> {
        use super::ranges as r;
        r::Z_S.check(self.z_s)?;
        r::Z_P.check(self.z_p)?;
        r::Z_R.check(self.z_r)?;
        // The declared ranges keep z_s + 2 z_p and z_s + z_r far inside i32.
        let coaxial = self.z_s + 2 * self.z_p;
        if self.z_r != coaxial {
            return Err(refuse(
                "z_r",
                self.z_r,
                format!("z_r = z_s + 2 z_p = {coaxial} (coaxial sun, planets and ring)"),
            ));
        }
        if (self.z_s + self.z_r) % PLANETS as i32 != 0 {
            return Err(refuse(
                "z_s",
                self.z_s,
                format!(
                    "(z_s + z_r) divisible by the {PLANETS} planets for equal spacing, \
                     but z_s + z_r = {}",
                    self.z_s + self.z_r
                ),
            ));
        }
        for (range, value) in [
            (r::MODULE, self.module),
            (r::PRESSURE_ANGLE, self.pressure_angle),
            (r::J_S, self.j_s),
            (r::J_P, self.j_p),
            (r::J_C, self.j_c),
            (r::M_P, self.m_p),
            (r::K_SP, self.k_sp),
            (r::KI, self.ki),
            (r::K_FLUCT, self.k_fluct),
            (r::ZETA, self.zeta),
            (r::B_SP, self.b_sp),
            (r::B_RP, self.b_rp),
            (r::E_SP, self.e_sp),
            (r::E_RP, self.e_rp),
            (r::GAMMA_RS, self.gamma_rs),
            (r::WEIBULL_K, self.weibull_k),
            (r::WEIBULL_C, self.weibull_c),
            (r::WIND_SAMPLE_PERIOD, self.wind_sample_period),
            (r::RHO, self.rho),
            (r::R, self.rotor_radius),
            (r::CP, self.cp),
            (r::P_RATED, self.p_rated),
            (r::OMEGA_RATED, self.omega_rated),
            (r::V_CUT_IN, self.v_cut_in),
            (r::V_CUT_OUT, self.v_cut_out),
            (r::T_MEAN, self.t_mean),
            (r::CYCLIC_AMPLITUDE, self.cyclic_amplitude),
            (r::CYCLIC_FREQUENCY, self.cyclic_frequency),
            (r::OMEGA_CONST, self.omega_const),
            (r::K_LSS, self.k_lss),
            (r::C_LSS, self.c_lss),
            (r::J_GEN, self.j_gen),
            (r::HSS_RATIO, self.hss_ratio),
        ] {
            range.check(value)?;
        }
        r::HARMONICS.check(self.harmonics)?;
        r::SEED.check(self.seed)?;
        if self.v_cut_in >= self.v_cut_out {
            return Err(refuse(
                "v_cut_in",
                Compact(self.v_cut_in),
                format!("v_cut_in < v_cut_out = {}", Compact(self.v_cut_out)),
            ));
        }
        for (i, range) in [r::E_POS1, r::E_POS2, r::E_POS3].into_iter().enumerate() {
            range.check(self.e_pos[i])?;
        }
        Ok(())
    }
}
