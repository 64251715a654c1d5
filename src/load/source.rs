//! The eight load sources (spec §2, §5.2): carrier torque `Tc`, nominal carrier speed
//! `ωc` and sun load `Ts` at time `t`.
//!
//! | source | Tc | nominal ωc | Ts |
//! |---|---|---|---|
//! | 1 weibull_wind | curve(v(seed, t)) | curve | Tc / i |
//! | 2 wind_input | curve(v_wind) | curve | Tc / i |
//! | 3 torque_input | T_in | ω_rated √(Tc/T_rated), capped | Tc / i |
//! | 4 speed_input | T_rated (ωc/ω_rated)², capped | omega_in | Tc / i |
//! | 5 torque_speed_input | T_in | omega_in | Tc / i |
//! | 6 cyclic | T_mean (1 + a sin 2πft) | omega_const | Tc / i |
//! | 7 coupled | T_in | the reference speed (initial omega_in) | T_gen |
//! | 8 shaft_coupled | main shaft from omega_rotor | the reference speed (initial omega_in) | hss_ratio × T_em |
//!
//! Source 8's carrier torque depends on the stage's state: [`Load::at`] gives the
//! initial torque `T_in`, which sets the quasi-static start, and the model replaces
//! it by the main shaft's torque ([`super::shafts`]).
//! Inputs are held constant over a communication step (FMI Co-Simulation without
//! input derivatives).

use std::f64::consts::PI;

use super::turbine::TurbineCurve;
use super::wind::WindField;
use crate::model::params::{LoadSource, Params};
use crate::model::sincos::sin_cos;

/// The FMU's continuous inputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadInputs {
    /// Carrier (rotor) torque \[N·m\].
    pub t_in: f64,
    /// Carrier speed \[rad/s\].
    pub omega_in: f64,
    /// Wind speed \[m/s\].
    pub v_wind: f64,
    /// Generator (sun) load torque \[N·m\].
    pub t_gen: f64,
    /// Rotor speed at the rotor end of the main shaft \[rad/s\] (source 8).
    pub omega_rotor: f64,
    /// The generator's electromagnetic torque on the high-speed shaft \[N·m\] (source 8).
    pub t_em: f64,
}

impl LoadInputs {
    /// The inputs in declaration order (the pattern names every field, so a new one
    /// cannot be left out).
    pub fn to_array(&self) -> [f64; 6] {
        let LoadInputs {
            t_in,
            omega_in,
            v_wind,
            t_gen,
            omega_rotor,
            t_em,
        } = *self;
        [t_in, omega_in, v_wind, t_gen, omega_rotor, t_em]
    }
}

impl Default for LoadInputs {
    /// The FMU's start values: rated torque and speed, rated-region wind.
    fn default() -> Self {
        LoadInputs {
            t_in: 700e3,
            omega_in: 2.1428,
            v_wind: 12.0,
            t_gen: 700e3 / (1.0 + 99.0 / 21.0),
            omega_rotor: 2.1428,
            // The generator torque that balances `t_in` through the default ratios
            // (i = 1 + 99/21, hss_ratio): source 8 starts in equilibrium.
            t_em: 700e3 / (1.0 + 99.0 / 21.0) / 15.393875,
        }
    }
}

/// The load at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoadPoint {
    /// Carrier torque Tc \[N·m\].
    pub t_c: f64,
    /// Sun load torque Ts \[N·m\].
    pub t_s: f64,
    /// Nominal carrier speed \[rad/s\].
    pub omega_c: f64,
    /// Wind speed in use \[m/s\] (0 when the source has no wind).
    pub v: f64,
}

/// A load source with everything it needs.
#[derive(Clone, Debug)]
pub struct Load {
    source: LoadSource,
    wind: WindField,
    turbine: TurbineCurve,
    /// `1/i`: the sun load is `Tc/i`.
    inverse_ratio: f64,
    t_mean: f64,
    cyclic_amplitude: f64,
    cyclic_frequency: f64,
    omega_const: f64,
    hss_ratio: f64,
}

impl Load {
    /// The load of a validated parameter set with transmission ratio `ratio`.
    pub fn new(p: &Params, ratio: f64) -> Self {
        Load {
            source: p.load_source,
            wind: WindField::new(
                p.seed as u32 as u64,
                p.weibull_k,
                p.weibull_c,
                p.wind_sample_period,
            ),
            turbine: TurbineCurve::new(p),
            inverse_ratio: 1.0 / ratio,
            t_mean: p.t_mean,
            cyclic_amplitude: p.cyclic_amplitude,
            cyclic_frequency: p.cyclic_frequency,
            omega_const: p.omega_const,
            hss_ratio: p.hss_ratio,
        }
    }

    /// The load source.
    pub fn source(&self) -> LoadSource {
        self.source
    }

    /// The turbine curve.
    pub fn turbine(&self) -> &TurbineCurve {
        &self.turbine
    }

    /// The Weibull wind field.
    pub fn wind(&self) -> &WindField {
        &self.wind
    }

    /// The load at time `t` for inputs `u`; `omega_ref` is the coupled source's
    /// reference speed (ignored by the others).
    #[inline(always)]
    pub fn at(&self, t: f64, u: &LoadInputs, omega_ref: f64) -> LoadPoint {
        let curve = &self.turbine;
        let (t_c, omega_c, v) = match self.source {
            LoadSource::WeibullWind => {
                let v = self.wind.speed(t);
                (curve.torque(v), curve.speed(v), v)
            }
            LoadSource::WindInput => (curve.torque(u.v_wind), curve.speed(u.v_wind), u.v_wind),
            LoadSource::TorqueInput => (u.t_in, curve.speed_from_torque(u.t_in), 0.0),
            LoadSource::SpeedInput => (curve.torque_from_speed(u.omega_in), u.omega_in, 0.0),
            LoadSource::TorqueSpeedInput => (u.t_in, u.omega_in, 0.0),
            LoadSource::Cyclic => {
                let fluctuation = sin_cos(2.0 * PI * self.cyclic_frequency * t).0;
                let torque = self.t_mean * (1.0 + self.cyclic_amplitude * fluctuation);
                (torque, self.omega_const, 0.0)
            }
            LoadSource::Coupled => {
                return LoadPoint {
                    t_c: u.t_in,
                    t_s: u.t_gen,
                    omega_c: omega_ref,
                    v: 0.0,
                }
            }
            LoadSource::ShaftCoupled => {
                return LoadPoint {
                    t_c: u.t_in,
                    t_s: self.hss_ratio * u.t_em,
                    omega_c: omega_ref,
                    v: 0.0,
                }
            }
        };
        LoadPoint {
            t_c,
            t_s: t_c * self.inverse_ratio,
            omega_c,
            v,
        }
    }
}
