//! Power-coefficient surface Cp(λ, β) of the rotor.
//!
//! Analytic approximation of a variable-speed pitch-controlled rotor by Slootweg et al.
//! (J. G. Slootweg, S. W. H. de Haan, H. Polinder, W. L. Kling, "General model for
//! representing variable speed wind turbines in power system dynamics simulations",
//! IEEE Trans. Power Systems 18(1), 2003, pp. 144–151, eq. (3) and its table of
//! coefficients), β in degrees:
//!
//! ```text
//! Cp(λ, β) = c1 (c2/λi − c3 β − c4 β^c5 − c6) exp(−c7/λi)
//! 1/λi     = 1/(λ + c8 β) − c9/(1 + β³)
//! c1..c9   = 0.73, 151, 0.58, 0.002, 2.14, 13.2, 18.4, −0.02, −0.003
//! ```
//!
//! Its maximum, computed from these coefficients by [`optimum`] (and checked by a
//! brute-force scan in the tests), is Cp_max = 0.4412 at λ_opt = 7.206, β = 0
//! ([`CP_MAX`], [`LAMBDA_OPT`]). This rotor is close to the turbine curve of the gear
//! model (λ_opt ≈ 7.14 there).
//!
//! This surface was chosen over Heier's (the MATLAB "Wind Turbine" block's
//! 0.5176(116/λi − 0.4β − 5)e^(−21/λi) + 0.0068λ, 1/λi = 1/(λ+0.08β) − 0.035/(β³+1)):
//! Heier's −0.035/(β³+1) term makes Cp fall steeply within the first 2° of pitch, so
//! its region-3 pitch angle jumps from 1.8° to 18.6° between 16 and 17 m/s for this
//! turbine and has three solutions at 16 m/s; Slootweg's gives one pitch angle for
//! every wind speed from rated to cut-out.
//!
//! Near standstill (λ → −c8·β = 0.02 β) the formula is singular; the torque coefficient
//! Cq = Cp/λ is held at its value at λ_low = 1 − c8 β for smaller λ (a start-up
//! approximation; every operating point of the turbine has λ > 2.5).

/// Slootweg's coefficients c1..c9.
pub const SLOOTWEG_C: [f64; 9] = [0.73, 151.0, 0.58, 0.002, 2.14, 13.2, 18.4, -0.02, -0.003];

/// Maximum power coefficient of the surface (computed from the coefficients, β = 0).
pub const CP_MAX: f64 = 0.4412;
/// Optimum tip-speed ratio of the surface (computed from the coefficients, β = 0).
pub const LAMBDA_OPT: f64 = 7.206;

/// Tip-speed ratio below which the torque coefficient is held constant, at pitch β \[deg\].
pub fn lambda_low(beta_deg: f64) -> f64 {
    1.0 - SLOOTWEG_C[7] * beta_deg.max(0.0)
}

/// Power coefficient Cp(λ, β), β in degrees (the bare formula, valid for λ + c8 β > 0).
pub fn cp(lambda: f64, beta_deg: f64) -> f64 {
    let [c1, c2, c3, c4, c5, c6, c7, c8, c9] = SLOOTWEG_C;
    let b = beta_deg.max(0.0);
    let inv_li = 1.0 / (lambda + c8 * b) - c9 / (1.0 + b.powi(3));
    c1 * (c2 * inv_li - c3 * b - c4 * b.powf(c5) - c6) * (-c7 * inv_li).exp()
}

/// Torque coefficient Cq = Cp/λ, held constant below [`lambda_low`].
pub fn cq(lambda: f64, beta_deg: f64) -> f64 {
    let l = lambda.max(lambda_low(beta_deg));
    cp(l, beta_deg) / l
}

/// Power coefficient consistent with the torque: λ·Cq(λ, β) (equal to [`cp`] for
/// λ ≥ [`lambda_low`]).
pub fn cp_used(lambda: f64, beta_deg: f64) -> f64 {
    lambda * cq(lambda, beta_deg)
}

/// Numerical maximum of Cp over λ at fixed β: golden-section search on \[2, 16\].
/// Returns (λ*, Cp(λ*)).
pub fn optimum(beta_deg: f64) -> (f64, f64) {
    let (mut a, mut b) = (2.0_f64, 16.0_f64);
    let g = 0.5 * (5.0_f64.sqrt() - 1.0);
    let mut x1 = b - g * (b - a);
    let mut x2 = a + g * (b - a);
    for _ in 0..200 {
        if cp(x1, beta_deg) > cp(x2, beta_deg) {
            b = x2;
            x2 = x1;
            x1 = b - g * (b - a);
        } else {
            a = x1;
            x1 = x2;
            x2 = a + g * (b - a);
        }
        if b - a < 1e-12 {
            break;
        }
    }
    let l = 0.5 * (a + b);
    (l, cp(l, beta_deg))
}
