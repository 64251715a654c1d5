//! The drivetrain around the stage in load source 8, `shaft_coupled` (spec §5.2): a
//! rotor simulated elsewhere drives the carrier through the compliant main shaft, and
//! the generator rotor sits on the sun through the rigid stages after this one.
//!
//! The main shaft joins the rotor (input speed `ω_r`) to the carrier; the generator
//! (speed `ω_g = N2 ωs`, `N2 = hss_ratio`, inertia `J_gen`) loads the sun with its
//! electromagnetic torque `T_em` (an input) through a rigid high-speed shaft:
//!
//! ```text
//! φl = θr − θc          Tc = k_lss φl + c_lss φ̇l        (drives the carrier, brakes the rotor)
//! Ts = N2 T_em          Js,eff = Js + N2² J_gen          (the sun with the generator rotor)
//! ```
//!
//! The stage's rigid-body motion runs at the reference speed `ωref` (the initial
//! carrier speed) plus the elastic deviation of the state, `θc = θnom + θdev`. The
//! rotor angle is kept relative to that nominal motion, `ψr = θr − θnom`, so that the
//! twist is a difference of small numbers at any time:
//!
//! ```text
//! φl = ψr − θdev        φ̇l = (ω_r − ωref) − θ̇dev
//! ```
//!
//! The input is held over a communication step, so `ψr` is exactly linear in time
//! within it: the model holds it at the simulation's current time and
//! [`MainShaft::advance`] moves it on when a step ends (no integrator state).
//!
//! Initial twist: the shaft carries the initial carrier torque `T0` (the start value
//! of `T_in`) in the stage's quasi-static equilibrium, `φl = T0/k_lss` (θdev = 0).
//!
//! Why the generator inertia is here and not in the generator's FMU: the stage is the
//! light, stiff element between two heavy inertias, and a compliant or rigid joint
//! split across a coupling with a one-step delay leaves the drivetrain mode unstable
//! (docs/DECISIONS.md, "Shaft-coupled source").

use crate::model::params::Params;

/// The main shaft.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MainShaft {
    stiffness: f64,
    damping: f64,
}

impl MainShaft {
    /// The main shaft of `p`.
    pub fn new(p: &Params) -> MainShaft {
        MainShaft {
            stiffness: p.k_lss,
            damping: p.c_lss,
        }
    }

    /// The rotor angle relative to the nominal motion, `ψr`, that twists the shaft by
    /// the initial carrier torque `t0` (θdev = 0).
    pub fn initial_angle(&self, t0: f64) -> f64 {
        t0 / self.stiffness
    }

    /// The angle `ψr` `dt` after `angle` at rotor speed `omega_rotor` and reference
    /// speed `omega_ref`.
    pub fn advance(&self, angle: f64, dt: f64, omega_rotor: f64, omega_ref: f64) -> f64 {
        angle + (omega_rotor - omega_ref) * dt
    }

    /// The shaft torque `dt` after the time of `angle` (the input held), for the
    /// carrier deviation `theta_dev` and its rate `omega_dev`.
    #[inline(always)]
    pub fn torque(
        &self,
        angle: f64,
        dt: f64,
        theta_dev: f64,
        omega_dev: f64,
        omega_rotor: f64,
        omega_ref: f64,
    ) -> f64 {
        let rate = omega_rotor - omega_ref;
        let twist = angle + rate * dt - theta_dev;
        self.stiffness * twist + self.damping * (rate - omega_dev)
    }
}
