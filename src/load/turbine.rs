//! Variable-speed, pitch-regulated turbine curve (spec §2): carrier (rotor) torque
//! and speed as functions of the wind speed `v`.
//!
//! ```text
//! region 1  v < v_cut_in               Tc = 0                       ωc = 0
//! region 2  v_cut_in ≤ v < v_rated     Tc = T_rated (v/v_rated)²    ωc = ω_rated v/v_rated
//! region 3  v_rated ≤ v ≤ v_cut_out    Tc = T_rated                 ωc = ω_rated
//! region 4  v > v_cut_out              Tc = 0                       ωc = 0
//! ```
//!
//! with `T_rated = P_rated/ω_rated` and `v_rated = (2 P_rated/(ρ A Cp))^(1/3)`,
//! `A = πR²`, so region 2 delivers `P = Tc ωc = ½ ρ A Cp v³` and the curve is
//! continuous at `v_rated`. Torque-only input: `ωc = ω_rated √(Tc/T_rated)` capped at
//! `ω_rated`; speed-only input: `Tc = T_rated (ωc/ω_rated)²` capped at `T_rated`
//! (negative inputs map to zero).

use crate::model::params::Params;

/// Operating region of the turbine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Region {
    BelowCutIn = 1,
    PartialLoad = 2,
    Rated = 3,
    AboveCutOut = 4,
}

/// The turbine's torque and speed curves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurbineCurve {
    v_cut_in: f64,
    v_rated: f64,
    v_cut_out: f64,
    t_rated: f64,
    omega_rated: f64,
    /// `1/v_rated` and `ω_rated/v_rated`, multiplied by in region 2.
    inverse_v_rated: f64,
    speed_slope: f64,
}

impl TurbineCurve {
    /// The curve of a validated parameter set.
    pub fn new(p: &Params) -> Self {
        let area = std::f64::consts::PI * p.rotor_radius * p.rotor_radius;
        let v_rated = (2.0 * p.p_rated / (p.rho * area * p.cp)).cbrt();
        TurbineCurve {
            v_cut_in: p.v_cut_in,
            v_rated,
            v_cut_out: p.v_cut_out,
            t_rated: p.p_rated / p.omega_rated,
            omega_rated: p.omega_rated,
            inverse_v_rated: 1.0 / v_rated,
            speed_slope: p.omega_rated / v_rated,
        }
    }

    pub fn v_rated(&self) -> f64 {
        self.v_rated
    }

    pub fn t_rated(&self) -> f64 {
        self.t_rated
    }

    pub fn omega_rated(&self) -> f64 {
        self.omega_rated
    }

    /// The operating region at wind speed `v`. The cut-out is tested before the
    /// rated speed (a curve with `v_rated > v_cut_out` would still shut down above
    /// the cut-out speed, though `Derived::new` refuses such parameter sets). A NaN
    /// wind speed counts as above cut-out (no load).
    #[inline]
    pub fn region(&self, v: f64) -> Region {
        if v < self.v_cut_in {
            Region::BelowCutIn
        } else if v > self.v_cut_out || v.is_nan() {
            Region::AboveCutOut
        } else if v < self.v_rated {
            Region::PartialLoad
        } else {
            Region::Rated
        }
    }

    /// Carrier torque at wind speed `v` \[N·m\].
    #[inline]
    pub fn torque(&self, v: f64) -> f64 {
        match self.region(v) {
            Region::PartialLoad => {
                let r = v * self.inverse_v_rated;
                self.t_rated * r * r
            }
            Region::Rated => self.t_rated,
            Region::BelowCutIn | Region::AboveCutOut => 0.0,
        }
    }

    /// Carrier speed at wind speed `v` \[rad/s\].
    #[inline]
    pub fn speed(&self, v: f64) -> f64 {
        match self.region(v) {
            Region::PartialLoad => self.speed_slope * v,
            Region::Rated => self.omega_rated,
            Region::BelowCutIn | Region::AboveCutOut => 0.0,
        }
    }

    /// Speed on the curve for a given torque (torque-only input).
    #[inline]
    pub fn speed_from_torque(&self, torque: f64) -> f64 {
        self.omega_rated * (torque.max(0.0) / self.t_rated).sqrt().min(1.0)
    }

    /// Torque on the curve for a given speed (speed-only input).
    #[inline]
    pub fn torque_from_speed(&self, omega: f64) -> f64 {
        let r = (omega.max(0.0) / self.omega_rated).min(1.0);
        self.t_rated * r * r
    }
}
