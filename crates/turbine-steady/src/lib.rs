//! Static operating point of the whole turbine in a steady wind, solved directly from
//! the algebraic equilibrium (no time simulation), as the reference of the closed-loop
//! co-simulation's steady-wind tests.
//!
//! In a steady state every speed is constant, so the shafts carry the mean torques and
//! the gearbox (loss-free, total ratio N) only scales them:
//!
//! ```text
//! T_aero(V, ω_r, θ) = N T_gen(N ω_r, θ)      torque balance on the low-speed shaft
//! ```
//!
//! with T_gen the controller's torque law (filtered speed = generator speed, the
//! converter lag settled, T_em = command).
//!
//! * Below rated (pitch at θ_min, the integrator held at its anti-windup bound): the
//!   rotor speed is the root of f(ω_r) = T_aero(V, ω_r, θ_min) − N T_gen(N ω_r) on
//!   (0, Ω_rated). The stable root (f falling through zero) closest to rated speed is
//!   taken: f is scanned downwards from Ω_rated on a grid and the bracket refined by
//!   bisection. Regions 1½, 2, 2½.
//! * If f > 0 up to Ω_rated (the rotor would exceed rated speed at θ_min): region 3, the
//!   pitch loop's integral action holds ω_r = Ω_rated exactly, T_gen = P_rated/ω_g,rated,
//!   and the pitch is the root of P_aero(V, Ω_rated, θ) = P_rated on the feathering side
//!   ([`companion_rotor::RotorParams::pitch_for_power`]).
//!
//! Electrical power P = η T_gen ω_g.
//!
//! Start a closed-loop simulation near this point: with Slootweg's surface the rotor
//! has almost no torque at λ < 2 (Cp(1.15, 0) ≈ 1·10⁻⁵), so a rotor braked into deep
//! stall at high wind (e.g. by rated generator torque at 90 % of rated speed at 18 m/s)
//! settles at standstill-like speeds instead of recovering — a second, unwanted
//! equilibrium of the closed loop that this function does not return.

use companion_controller::{ControllerParams, Region, Tuning, TurbineData};

/// The turbine: rotor, drivetrain and controller parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Turbine {
    /// Rotor and drivetrain data.
    pub data: TurbineData,
    /// Controller parameters (torque law).
    pub controller: ControllerParams,
    /// Generator efficiency η.
    pub efficiency: f64,
}

impl Default for Turbine {
    fn default() -> Self {
        let data = TurbineData::default();
        let tuning = Tuning::compute(&data);
        let controller = ControllerParams::from_tuning(&data, &tuning);
        Self {
            data,
            controller,
            efficiency: 0.95,
        }
    }
}

/// A static operating point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Wind speed \[m/s\].
    pub wind: f64,
    /// Rotor (carrier) speed \[rad/s\].
    pub rotor_speed: f64,
    /// Generator speed \[rad/s\].
    pub generator_speed: f64,
    /// Pitch angle \[rad\].
    pub pitch: f64,
    /// Generator torque \[N·m\] (high-speed side).
    pub generator_torque: f64,
    /// Aerodynamic torque \[N·m\] (= N × generator torque).
    pub aero_torque: f64,
    /// Aerodynamic power \[W\].
    pub aero_power: f64,
    /// Electrical power \[W\].
    pub electrical_power: f64,
    /// Tip-speed ratio \[-\].
    pub tip_speed_ratio: f64,
    /// Power coefficient \[-\].
    pub cp: f64,
    /// Region of the torque law.
    pub region: Region,
}

impl Turbine {
    fn point(&self, v: f64, w: f64, pitch: f64, t_gen: f64, region: Region) -> OperatingPoint {
        let r = &self.data.rotor;
        let n = self.data.gearbox_ratio;
        let t_aero = r.aero_torque(v, w, pitch);
        let lambda = w * r.radius / v;
        OperatingPoint {
            wind: v,
            rotor_speed: w,
            generator_speed: n * w,
            pitch,
            generator_torque: t_gen,
            aero_torque: t_aero,
            aero_power: t_aero * w,
            electrical_power: self.efficiency * t_gen * n * w,
            tip_speed_ratio: lambda,
            cp: companion_rotor::cp::cp_used(lambda, pitch.to_degrees()),
            region,
        }
    }

    /// Static operating point at steady wind `v` \[m/s\] (v > 0).
    pub fn operating_point(&self, v: f64) -> OperatingPoint {
        assert!(v > 0.0 && v.is_finite(), "wind speed must be positive");
        let c = &self.controller;
        let n = self.data.gearbox_ratio;
        let r = &self.data.rotor;
        let theta = c.pitch_min;
        let w_rated = c.rated_speed / n;
        let f = |w: f64| r.aero_torque(v, w, theta) - n * c.torque_law(n * w, theta).0;
        // Scan downwards from rated speed for the first fall of f through zero.
        let steps = 4000;
        let mut hi = w_rated * (1.0 - 1e-12);
        if f(hi) < 0.0 {
            for i in (0..steps).rev() {
                let lo = w_rated * f64::from(i) / f64::from(steps);
                let f_lo = f(lo);
                if f_lo >= 0.0 {
                    let (mut a, mut b) = (lo, hi);
                    for _ in 0..200 {
                        let m = 0.5 * (a + b);
                        if f(m) >= 0.0 {
                            a = m;
                        } else {
                            b = m;
                        }
                        if b - a < 1e-15 * w_rated {
                            break;
                        }
                    }
                    let w = 0.5 * (a + b);
                    let (t_gen, region) = c.torque_law(n * w, theta);
                    return self.point(v, w, theta, t_gen, region);
                }
                hi = lo;
            }
        }
        // Region 3.
        let pitch = r
            .pitch_for_power(v, w_rated, c.rated_power)
            .unwrap_or(c.pitch_min);
        let t_gen = c.rated_power / c.rated_speed;
        self.point(v, w_rated, pitch, t_gen, Region::Three)
    }
}
