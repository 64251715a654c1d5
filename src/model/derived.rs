//! Quantities derived from [`Params`]: gear geometry, contact ratios, equivalent
//! masses, damping, rated turbine values and the dimensionless scales.
//!
//! Pitch radii `r = z m / 2`, centre distance `a = rs + rp`, base radii
//! `rb = r cos α`, carrier "base radius" `rbc = a cos α`; ratio `i = 1 + zr/zs`.
//!
//! Contact ratios with standard addendum `1·m` (ring addendum radius `rr − m`),
//! base pitch `pb = π m cos α`:
//!
//! ```text
//! εsp = [√(ras² − rbs²) + √(rap² − rbp²) − a sin α] / pb
//! εrp = [√(rap² − rbp²) − √(rar² − rbr²) + a sin α] / pb
//! ```
//!
//! Equivalent masses `ms,eq = Js/rbs²`, `mp,eq = Jp/rbp²`,
//! `me = ms,eq mp,eq/(ms,eq + mp,eq)`; damping `csp = 2ζ√(k̄sp me)`,
//! `crp = 2ζ√(k̄rp mp,eq)`; carrier inertia `Ic = Jc + N mp a²`;
//! `ωn = √(k̄sp/me)`. Turbine: `T_rated = P_rated/ω_rated`,
//! `v_rated = (2 P_rated/(ρ π R² Cp))^(1/3)`; static mesh force at rated torque
//! `T_rated/(2 N rbc)`.
//!
//! Every derived quantity must be representable: finite, and those the dynamics
//! divide by or scale with positive normal doubles (`Derived::new` refuses the set
//! otherwise, naming the parameter).

use super::params::{ParamError, Params, PLANETS};
use fmi2_export::compact::Compact;

/// Derived quantities of a validated parameter set.
#[derive(Clone, Debug, PartialEq)]
pub struct Derived {
    pub r_s: f64,
    pub r_p: f64,
    pub r_r: f64,
    /// Centre distance a = rs + rp \[m\].
    pub a: f64,
    pub rb_s: f64,
    pub rb_p: f64,
    pub rb_c: f64,
    /// Transmission ratio i = 1 + zr/zs (carrier to sun).
    pub ratio: f64,
    /// Contact ratios and double-contact fractions d = ε − 1.
    pub eps_sp: f64,
    pub eps_rp: f64,
    pub d_sp: f64,
    pub d_rp: f64,
    /// Mean ring–planet stiffness k̄rp = ki k̄sp [N/m].
    pub k_rp: f64,
    pub m_s_eq: f64,
    pub m_p_eq: f64,
    pub m_e: f64,
    /// Mesh damping coefficients [N·s/m].
    pub c_sp: f64,
    pub c_rp: f64,
    /// Carrier inertia including the planets' translation [kg·m²].
    pub i_c: f64,
    /// Reference natural frequency ωn = √(k̄sp/me) \[rad/s\].
    pub omega_n: f64,
    pub t_rated: f64,
    pub v_rated: f64,
    /// Static mesh force at rated torque, per mesh \[N\].
    pub rated_mesh_force: f64,
}

fn involute_length(r_tip: f64, r_base: f64) -> f64 {
    (r_tip * r_tip - r_base * r_base).sqrt()
}

impl Derived {
    /// Validates `params` and computes the derived quantities.
    pub fn new(params: &Params) -> Result<Derived, ParamError> {
        params.check_ranges()?;
        let p = params;
        let m = p.module;
        let (cos_a, sin_a) = (p.pressure_angle.cos(), p.pressure_angle.sin());
        let r_s = p.z_s as f64 * m / 2.0;
        let r_p = p.z_p as f64 * m / 2.0;
        let r_r = p.z_r as f64 * m / 2.0;
        let a = r_s + r_p;
        let (rb_s, rb_p, rb_r, rb_c) = (r_s * cos_a, r_p * cos_a, r_r * cos_a, a * cos_a);
        let base_pitch = std::f64::consts::PI * m * cos_a;
        let path_sp = involute_length(r_s + m, rb_s) + involute_length(r_p + m, rb_p) - a * sin_a;
        let path_rp = involute_length(r_p + m, rb_p) - involute_length(r_r - m, rb_r) + a * sin_a;
        let eps_sp = path_sp / base_pitch;
        let eps_rp = path_rp / base_pitch;
        for (name, eps) in [("sun-planet", eps_sp), ("ring-planet", eps_rp)] {
            if !(1.0..2.0).contains(&eps) {
                return Err(ParamError {
                    name: "z_s",
                    value: format!("{} (with z_p = {}, z_r = {})", p.z_s, p.z_p, p.z_r),
                    allowed: format!(
                        "tooth numbers giving a {name} contact ratio in [1, 2), got {eps:.4}"
                    ),
                });
            }
        }
        let (d_sp, d_rp) = (eps_sp - 1.0, eps_rp - 1.0);
        let d_max = d_sp.max(d_rp);
        if d_max > 0.0 && p.k_fluct * d_max >= 1.0 {
            return Err(ParamError {
                name: "k_fluct",
                value: Compact(p.k_fluct).to_string(),
                allowed: format!(
                    "range [0, {:.4}) so that the single-contact stiffness k̄(1 − κ d) stays positive",
                    1.0 / d_max
                ),
            });
        }
        let k_rp = p.ki * p.k_sp;
        let m_s_eq = p.j_s / (rb_s * rb_s);
        let m_p_eq = p.j_p / (rb_p * rb_p);
        let m_e = m_s_eq * m_p_eq / (m_s_eq + m_p_eq);
        let t_rated = p.p_rated / p.omega_rated;
        let area = std::f64::consts::PI * p.rotor_radius * p.rotor_radius;
        let v_rated = (2.0 * p.p_rated / (p.rho * area * p.cp)).cbrt();
        if !(p.v_cut_in < v_rated && v_rated < p.v_cut_out) {
            return Err(ParamError {
                name: "P_rated",
                value: Compact(p.p_rated).to_string(),
                allowed: format!(
                    "a rated wind speed (2 P_rated/(rho pi R^2 Cp))^(1/3) = {v_rated:.3} m/s \
                     between v_cut_in = {} and v_cut_out = {} m/s",
                    p.v_cut_in, p.v_cut_out
                ),
            });
        }
        let derived = Derived {
            r_s,
            r_p,
            r_r,
            a,
            rb_s,
            rb_p,
            rb_c,
            ratio: 1.0 + p.z_r as f64 / p.z_s as f64,
            eps_sp,
            eps_rp,
            d_sp,
            d_rp,
            k_rp,
            m_s_eq,
            m_p_eq,
            m_e,
            c_sp: 2.0 * p.zeta * (p.k_sp * m_e).sqrt(),
            c_rp: 2.0 * p.zeta * (k_rp * m_p_eq).sqrt(),
            i_c: p.j_c + PLANETS as f64 * p.m_p * a * a,
            omega_n: (p.k_sp / m_e).sqrt(),
            t_rated,
            v_rated,
            rated_mesh_force: t_rated / (2.0 * PLANETS as f64 * rb_c),
        };
        derived.check(p)?;
        Ok(derived)
    }

    /// Refuses a set whose derived quantities are not representable: every one must
    /// be finite, and the ones the dynamics divide by or scale with positive normal
    /// doubles (e.g. `k_sp = 5e-324` passes `k_sp > 0` but gives `ωn = 0`). The
    /// parameter named is the one the quantity is computed from first.
    fn check(&self, p: &Params) -> Result<(), ParamError> {
        let positive = [
            (
                "base radii",
                self.rb_s.min(self.rb_p).min(self.rb_c),
                "module",
                p.module,
            ),
            ("m_s,eq = J_s/rbs^2", self.m_s_eq, "J_s", p.j_s),
            ("m_p,eq = J_p/rbp^2", self.m_p_eq, "J_p", p.j_p),
            ("m_e", self.m_e, "J_s", p.j_s),
            ("omega_n = sqrt(k_sp/m_e)", self.omega_n, "k_sp", p.k_sp),
            ("k_rp = ki k_sp", self.k_rp, "ki", p.ki),
            ("I_c = J_c + N m_p a^2", self.i_c, "J_c", p.j_c),
            (
                "T_rated = P_rated/omega_rated",
                self.t_rated,
                "omega_rated",
                p.omega_rated,
            ),
            ("v_rated", self.v_rated, "P_rated", p.p_rated),
            ("F_mesh_rated", self.rated_mesh_force, "P_rated", p.p_rated),
        ];
        let non_negative = [
            ("c_sp = 2 zeta sqrt(k_sp m_e)", self.c_sp, "zeta", p.zeta),
            ("c_rp = 2 zeta sqrt(k_rp m_p,eq)", self.c_rp, "zeta", p.zeta),
        ];
        let bad = positive
            .into_iter()
            .find(|(_, x, _, _)| !(x.is_finite() && *x >= f64::MIN_POSITIVE))
            .map(|q| (q, "a positive normal double"))
            .or_else(|| {
                non_negative
                    .into_iter()
                    .find(|(_, x, _, _)| !(x.is_finite() && *x >= 0.0))
                    .map(|q| (q, "a finite number >= 0"))
            });
        match bad {
            None => Ok(()),
            Some(((quantity, x, name, value), wanted)) => Err(ParamError {
                name,
                value: Compact(value).to_string(),
                allowed: format!(
                    "a value for which the derived {quantity} is {wanted}, got {}",
                    Compact(x)
                ),
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_match_the_specification() {
        let d = Derived::new(&Params::default()).unwrap();
        assert!((d.eps_sp - 1.639).abs() < 5e-4, "eps_sp = {}", d.eps_sp);
        assert!((d.eps_rp - 1.937).abs() < 5e-4, "eps_rp = {}", d.eps_rp);
        assert!((d.ratio - 5.714).abs() < 5e-4);
        assert!((d.t_rated - 700.0e3).abs() < 100.0);
        assert!((d.v_rated - 10.50).abs() < 5e-3);
        assert!((d.omega_n - 3488.5).abs() < 0.5, "omega_n = {}", d.omega_n);
        assert!((d.rated_mesh_force - 275.9e3).abs() < 100.0);
    }

    #[test]
    fn impossible_sets_are_refused_by_name() {
        type Spoil = fn(&mut Params);
        let cases: Vec<(Spoil, &str)> = vec![
            (|p| p.j_s = 0.0, "J_s"),
            (|p| p.k_sp = -1.0, "k_sp"),
            (|p| p.module = 0.0, "module"),
            (|p| p.z_r = 100, "z_r"),
            (
                |p| {
                    p.z_s = 22;
                    p.z_r = 100;
                },
                "z_s",
            ),
            (|p| p.b_sp = -1e-6, "b_sp"),
            (|p| p.e_rp = -1e-6, "E_rp"),
            (|p| p.zeta = -0.1, "zeta"),
            (|p| p.weibull_k = 0.0, "weibull_k"),
            (|p| p.weibull_c = -1.0, "weibull_c"),
            (|p| p.v_cut_in = 30.0, "v_cut_in"),
            (|p| p.k_fluct = 2.0, "k_fluct"),
            (|p| p.j_p = f64::NAN, "J_p"),
        ];
        for (spoil, name) in cases {
            let mut p = Params::default();
            spoil(&mut p);
            let err = Derived::new(&p).expect_err(name);
            assert_eq!(err.name, name, "{err}");
            assert!(err.to_string().contains("allowed"), "{err}");
        }
    }

    #[test]
    fn contact_ratio_outside_single_double_alternation_is_refused() {
        // A 14.5° pressure angle gives the ring mesh ε ≈ 2.64: more than two pairs in
        // contact, which the rectangular stiffness wave cannot describe.
        let p = Params {
            pressure_angle: 14.5f64.to_radians(),
            ..Params::default()
        };
        let err = Derived::new(&p).unwrap_err();
        assert!(
            err.allowed.contains("ring-planet contact ratio in [1, 2)"),
            "{err}"
        );
        assert!(err.allowed.contains("2.64"), "{err}");
    }
}
