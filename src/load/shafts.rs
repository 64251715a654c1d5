//! The compliant shafts of load source 8, `shaft_coupled` (spec §5.2): the stage
//! between a rotor and a generator that are simulated elsewhere and report their
//! speeds.
//!
//! The main shaft joins the rotor (input speed `ω_r`) to the carrier, the high-speed
//! shaft joins the sun, through the rigid stages after this one (speed ratio
//! `N2 = hss_ratio`), to the generator (input speed `ω_g`):
//!
//! ```text
//! φl = θr − θc                 Tc   = k_lss φl + c_lss φ̇l        (drives the carrier)
//! φh = N2 θs − θg              Thss = k_hss φh + c_hss φ̇h        (drives the generator)
//!                              Ts   = N2 Thss                     (loads the sun)
//! ```
//!
//! The stage's rigid-body motion runs at the reference speed `ωref` (the initial
//! carrier speed) plus the elastic deviation of the state, `θc = θnom + θdev` and
//! `rbs θs = ws + 2 rbc θc`. The input angles are kept relative to that nominal
//! motion, `ψr = θr − θnom` and `ψg = θg − N2 i θnom` with `i = 2 rbc/rbs`, so that
//! the twists are differences of small numbers at any time:
//!
//! ```text
//! φl = ψr − θdev                        φ̇l = (ω_r − ωref) − θ̇dev
//! φh = N2 (ws + 2 rbc θdev)/rbs − ψg     φ̇h = N2 (ẇs + 2 rbc θ̇dev)/rbs − (ω_g − N2 i ωref)
//! ```
//!
//! The inputs are held over a communication step, so `ψr` and `ψg` are exactly
//! linear in time within it: [`ShaftAngles`] holds them at the simulation's current
//! time and [`Shafts::advance`] moves them on when a step ends (no integrator state).
//!
//! Initial twists: the shafts carry the initial carrier torque `T0` (the start value
//! of `T_in`) in the stage's quasi-static equilibrium, `φl = T0/k_lss` and
//! `φh = T0/(i N2 k_hss)`.

use crate::model::params::Params;

/// The input angles relative to the nominal motion, `ψr` and `ψg` \[rad\], at the
/// simulation's current time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShaftAngles {
    pub rotor: f64,
    pub generator: f64,
}

/// The stage's elastic coordinates the shafts act on.
#[derive(Clone, Copy, Debug)]
pub struct StageMotion {
    /// Carrier deviation θdev \[rad\] and its rate \[rad/s\].
    pub theta_dev: f64,
    pub omega_dev: f64,
    /// Sun elastic coordinate ws \[m\] and its rate \[m/s\].
    pub w_s: f64,
    pub dw_s: f64,
}

/// The two shafts, with the stage geometry they need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shafts {
    k_lss: f64,
    c_lss: f64,
    k_hss: f64,
    c_hss: f64,
    hss_ratio: f64,
    rb_s: f64,
    rb_c: f64,
    /// `i = 2 rbc / rbs`, the sun-to-carrier speed ratio of the coordinates.
    sun_ratio: f64,
}

/// Torques of the shafts at one instant \[N·m\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShaftTorques {
    /// Main-shaft torque on the carrier.
    pub carrier: f64,
    /// High-speed-shaft torque on the generator.
    pub hss: f64,
}

impl Shafts {
    /// The shafts of `p` on a stage of base radii `rb_s` (sun) and `rb_c` (carrier).
    pub fn new(p: &Params, rb_s: f64, rb_c: f64) -> Shafts {
        Shafts {
            k_lss: p.k_lss,
            c_lss: p.c_lss,
            k_hss: p.k_hss,
            c_hss: p.c_hss,
            hss_ratio: p.hss_ratio,
            rb_s,
            rb_c,
            sun_ratio: 2.0 * rb_c / rb_s,
        }
    }

    /// The input angles that twist the shafts by the initial carrier torque `t0` in
    /// the quasi-static state with sun coordinate `w_s0` (θdev = 0).
    pub fn initial_angles(&self, t0: f64, w_s0: f64) -> ShaftAngles {
        let twist_hss = t0 / (self.sun_ratio * self.hss_ratio * self.k_hss);
        ShaftAngles {
            rotor: t0 / self.k_lss,
            generator: self.hss_ratio * w_s0 / self.rb_s - twist_hss,
        }
    }

    /// The speeds of the input angles relative to the nominal motion, for the rotor
    /// and generator speeds `omega_rotor`, `omega_gen` and the reference speed.
    #[inline(always)]
    fn relative_speeds(&self, omega_rotor: f64, omega_gen: f64, omega_ref: f64) -> (f64, f64) {
        (
            omega_rotor - omega_ref,
            omega_gen - self.hss_ratio * self.sun_ratio * omega_ref,
        )
    }

    /// The angles `dt` after `angles` under constant input speeds.
    pub fn advance(
        &self,
        angles: ShaftAngles,
        dt: f64,
        omega_rotor: f64,
        omega_gen: f64,
        omega_ref: f64,
    ) -> ShaftAngles {
        let (rotor, generator) = self.relative_speeds(omega_rotor, omega_gen, omega_ref);
        ShaftAngles {
            rotor: angles.rotor + rotor * dt,
            generator: angles.generator + generator * dt,
        }
    }

    /// The shaft torques `dt` after the time of `angles` (the inputs held), for the
    /// stage's motion `m`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn torques(
        &self,
        angles: ShaftAngles,
        dt: f64,
        m: &StageMotion,
        omega_rotor: f64,
        omega_gen: f64,
        omega_ref: f64,
    ) -> ShaftTorques {
        let (rotor_rate, generator_rate) = self.relative_speeds(omega_rotor, omega_gen, omega_ref);
        let twist_lss = angles.rotor + rotor_rate * dt - m.theta_dev;
        let twist_lss_rate = rotor_rate - m.omega_dev;
        let n2 = self.hss_ratio;
        let twist_hss = n2 * (m.w_s + 2.0 * self.rb_c * m.theta_dev) / self.rb_s
            - (angles.generator + generator_rate * dt);
        let twist_hss_rate =
            n2 * (m.dw_s + 2.0 * self.rb_c * m.omega_dev) / self.rb_s - generator_rate;
        ShaftTorques {
            carrier: self.k_lss * twist_lss + self.c_lss * twist_lss_rate,
            hss: self.k_hss * twist_hss + self.c_hss * twist_hss_rate,
        }
    }

    /// The speed ratio of the generator to the sun.
    pub fn hss_ratio(&self) -> f64 {
        self.hss_ratio
    }
}
