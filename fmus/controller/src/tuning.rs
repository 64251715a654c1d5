//! Tuning of the baseline controller for this turbine.
//!
//! * Optimal-mode torque constant (region 2), generator side:
//!   `k_opt = ½ ρ π R⁵ Cp_max / (λ_opt³ N³)` \[N·m/(rad/s)²\], so that the rotor runs at
//!   λ_opt in steady region-2 operation (gearbox loss-free, as in the WindPACT model:
//!   GBoxEff = 100 %).
//! * Pitch sensitivity: along the region-3 operating points (rotor at rated speed,
//!   aerodynamic power = rated mechanical power, wind from just above rated to 25 m/s)
//!   the pitch angle θ(v) is solved from the Cp surface and ∂P/∂θ is taken there by
//!   central differences; a least-squares line ∂P/∂θ = ∂P/∂θ(0) (1 + θ/θ_K) gives the
//!   sensitivity at zero pitch and the angle θ_K at which it has doubled
//!   (Jonkman et al. 2009, §7.3).
//! * PI gains (Jonkman et al. 2009, §7.3), for the generator-speed error
//!   \[rad/s\] to the pitch angle \[rad\], with the drivetrain inertia on the low-speed side
//!   `I = J_rotor + N² J_gen`:
//!   `K_P(0) = 2 I Ω0 ζ ω_n / (N (−∂P/∂θ(0)))`, `K_I(0) = I Ω0 ω_n² / (N (−∂P/∂θ(0)))`,
//!   scheduled by `GK(θ) = 1/(1 + θ/θ_K)`, with the baseline's ζ = 0.7 and
//!   ω_n = 0.6 rad/s.
//!
//! For this rotor the sensitivity's magnitude *falls* slightly with pitch along region 3
//! (−5.5 MW/rad at 0°, −4.4 MW/rad at 13°), so θ_K comes out negative and GK > 1; the
//! schedule is evaluated at the pitch clamped to the fitted range \[0, θ_max\] (see
//! [`Tuning::theta_max`]) so that it stays finite and positive at any pitch.

use companion_rotor::{cp, RotorParams};

/// Turbine data the tuning needs.
#[derive(Debug, Clone, PartialEq)]
pub struct TurbineData {
    /// Rotor (aerodynamics and inertia).
    pub rotor: RotorParams,
    /// Total gearbox ratio N (WindPACT 1.5 MW: GBRatio = 87.965).
    pub gearbox_ratio: f64,
    /// Generator inertia on the high-speed shaft \[kg·m²\] (WindPACT: GenIner = 53.036).
    pub generator_inertia: f64,
    /// Rated generator speed \[rad/s\] (WindPACT: VS_RtGnSp = 1800 rpm).
    pub rated_generator_speed: f64,
    /// Rated mechanical power at the generator shaft \[W\] (1.5 MW / η).
    pub rated_mechanical_power: f64,
    /// Design damping ratio of the pitch loop (baseline: 0.7).
    pub zeta: f64,
    /// Design natural frequency of the pitch loop \[rad/s\] (baseline: 0.6).
    pub omega_n: f64,
}

impl Default for TurbineData {
    fn default() -> Self {
        Self {
            rotor: RotorParams::default(),
            gearbox_ratio: 87.965,
            generator_inertia: 53.036,
            rated_generator_speed: 1800.0 * std::f64::consts::PI / 30.0,
            rated_mechanical_power: 1.5e6 / 0.95,
            zeta: 0.7,
            omega_n: 0.6,
        }
    }
}

impl TurbineData {
    /// Drivetrain inertia on the low-speed shaft \[kg·m²\].
    pub fn drivetrain_inertia(&self) -> f64 {
        self.rotor.inertia + self.gearbox_ratio.powi(2) * self.generator_inertia
    }

    /// Rated rotor speed Ω0 \[rad/s\].
    pub fn rated_rotor_speed(&self) -> f64 {
        self.rated_generator_speed / self.gearbox_ratio
    }

    /// Lowest wind speed of region 3: rated power at rated speed with zero pitch
    /// (bisection on the wind speed between 5 and 25 m/s).
    pub fn rated_wind_speed(&self) -> f64 {
        let w = self.rated_rotor_speed();
        let f = |v: f64| self.rotor.aero_power(v, w, 0.0) - self.rated_mechanical_power;
        let (mut lo, mut hi) = (5.0, 25.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// Sensitivity ∂P/∂θ \[W/rad\] at wind `v`, rated rotor speed and pitch `theta`.
    pub fn power_sensitivity(&self, v: f64, theta: f64) -> f64 {
        let w = self.rated_rotor_speed();
        let h = 1e-5;
        (self.rotor.aero_power(v, w, theta + h) - self.rotor.aero_power(v, w, theta - h))
            / (2.0 * h)
    }
}

/// Result of the tuning.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuning {
    /// Region-2 torque constant on the generator side \[N·m/(rad/s)²\].
    pub k_opt: f64,
    /// Pitch sensitivity at zero pitch from the fit \[W/rad\] (negative).
    pub dp_dtheta_0: f64,
    /// Pitch angle at which the sensitivity has doubled \[rad\].
    pub theta_k: f64,
    /// Proportional gain at zero pitch \[rad/(rad/s)\] (generator-speed error).
    pub kp: f64,
    /// Integral gain at zero pitch \[rad/rad\] (generator-speed error).
    pub ki: f64,
    /// Largest region-3 pitch angle of the fit \[rad\]: the schedule is held above it.
    pub theta_max: f64,
    /// Region-3 operating points used by the fit: (wind \[m/s\], pitch \[rad\], ∂P/∂θ \[W/rad\]).
    pub points: Vec<(f64, f64, f64)>,
}

impl Tuning {
    /// Computes the tuning from the turbine data.
    pub fn compute(data: &TurbineData) -> Self {
        let r = &data.rotor;
        let n = data.gearbox_ratio;
        let k_opt = 0.5 * r.rho * std::f64::consts::PI * r.radius.powi(5) * cp::CP_MAX
            / (cp::LAMBDA_OPT.powi(3) * n.powi(3));
        let w = data.rated_rotor_speed();
        let v_rated = data.rated_wind_speed();
        let mut points = Vec::new();
        for i in 1..=60 {
            let v = v_rated + 0.5 * f64::from(i);
            if v > 25.0 + 1e-9 {
                break;
            }
            if let Some(theta) = r.pitch_for_power(v, w, data.rated_mechanical_power) {
                points.push((v, theta, data.power_sensitivity(v, theta)));
            }
        }
        // Least squares  dP/dθ = a + b θ.
        let m = points.len() as f64;
        let sx: f64 = points.iter().map(|p| p.1).sum();
        let sy: f64 = points.iter().map(|p| p.2).sum();
        let sxx: f64 = points.iter().map(|p| p.1 * p.1).sum();
        let sxy: f64 = points.iter().map(|p| p.1 * p.2).sum();
        let b = (m * sxy - sx * sy) / (m * sxx - sx * sx);
        let a = (sy - b * sx) / m;
        let theta_k = a / b;
        let i_dt = data.drivetrain_inertia();
        let kp = 2.0 * i_dt * w * data.zeta * data.omega_n / (n * (-a));
        let ki = i_dt * w * data.omega_n.powi(2) / (n * (-a));
        let theta_max = points.iter().map(|p| p.1).fold(0.0, f64::max);
        Self {
            k_opt,
            dp_dtheta_0: a,
            theta_k,
            kp,
            ki,
            theta_max,
            points,
        }
    }
}
