//! Rotor model against closed forms and cited numbers.

use approx::assert_relative_eq;
use companion_rotor::cp;
use companion_rotor::{Rotor, RotorInputs, RotorParams};

#[test]
fn cp_surface_maximum_matches_the_cited_values() {
    let (lambda_opt, cp_max) = cp::optimum(0.0);
    // The stated values (documented, used by the controller's tuning).
    assert!((cp_max - cp::CP_MAX).abs() < 5e-5, "Cp_max = {cp_max}");
    assert!(
        (lambda_opt - cp::LAMBDA_OPT).abs() < 5e-4,
        "λ_opt = {lambda_opt}"
    );
    // A brute-force scan over (λ, β) agrees: β = 0 is optimal and no point beats it.
    let mut best = (f64::MIN, 0.0, 0.0);
    for i in 0..=1400 {
        let l = 2.0 + 0.01 * f64::from(i);
        for j in 0..=100 {
            let b = 0.1 * f64::from(j);
            let c = cp::cp(l, b);
            if c > best.0 {
                best = (c, l, b);
            }
        }
    }
    assert!(best.0 <= cp_max + 1e-12);
    assert_eq!(best.2, 0.0);
    assert!((best.1 - lambda_opt).abs() < 0.01);
}

#[test]
fn pitching_reduces_cp_at_the_optimum() {
    let mut last = cp::cp(7.2, 0.0);
    for b in 1..20 {
        let c = cp::cp(7.2, f64::from(b));
        assert!(c < last);
        last = c;
    }
}

#[test]
fn torque_is_power_over_speed() {
    let p = RotorParams::default();
    for &(v, w, b) in &[(6.0, 1.4, 0.0), (12.0, 2.1428, 0.05), (18.0, 2.1428, 0.3)] {
        let lambda: f64 = w * p.radius / v;
        let expected = 0.5
            * p.rho
            * std::f64::consts::PI
            * p.radius.powi(2)
            * v.powi(3)
            * cp::cp(lambda, f64::to_degrees(b))
            / w;
        assert_relative_eq!(p.aero_torque(v, w, b), expected, max_relative = 1e-12);
    }
}

#[test]
fn steady_state_torque_balance_in_closed_form() {
    // With ω_c held constant the rotor settles at ω_r = ω_c and the shaft carries
    // T_aero(ω_c): twist = T_aero / k.
    let params = RotorParams {
        omega_start: 1.9,
        ..RotorParams::default()
    };
    let mut rotor = Rotor::new(params.clone()).unwrap();
    let (v, wc, beta) = (9.0, 1.9, 0.0);
    rotor.set_inputs(RotorInputs {
        wind_speed: v,
        pitch: beta,
        omega_carrier: wc,
    });
    for _ in 0..3000 {
        rotor.step(0.01);
    }
    let out = rotor.outputs();
    let t_aero = 0.5
        * params.rho
        * std::f64::consts::PI
        * params.radius.powi(2)
        * v.powi(3)
        * cp::cp(wc * params.radius / v, 0.0)
        / wc;
    assert_relative_eq!(out.omega, wc, max_relative = 1e-9);
    assert_relative_eq!(out.shaft_torque, t_aero, max_relative = 1e-7);
    assert_relative_eq!(
        rotor.state().twist,
        t_aero / params.shaft_stiffness,
        max_relative = 1e-7
    );
    assert_relative_eq!(out.tip_speed_ratio, wc * 35.0 / 9.0, max_relative = 1e-9);
}

#[test]
fn energy_is_conserved_without_damping_and_aero() {
    let params = RotorParams {
        shaft_damping: 0.0,
        aero_on: false,
        omega_start: 2.3,
        twist_start: 1e-4,
        ..RotorParams::default()
    };
    let mut rotor = Rotor::new(params.clone()).unwrap();
    let wc = 2.0;
    rotor.set_inputs(RotorInputs {
        wind_speed: 10.0,
        pitch: 0.0,
        omega_carrier: wc,
    });
    let o0 = rotor.outputs();
    let e0 = o0.energy_kinetic + o0.energy_spring;
    let mut max_err: f64 = 0.0;
    for _ in 0..2000 {
        rotor.step(0.005);
        let o = rotor.outputs();
        let e = o.energy_kinetic + o.energy_spring + o.energy_shaft;
        max_err = max_err.max((e - e0).abs());
        assert_eq!(o.energy_damping, 0.0);
        assert_eq!(o.energy_aero, 0.0);
    }
    // RK4 on an undamped oscillator loses the fraction (ω h)⁶/72 of the oscillation
    // energy per step: the drift must stay within that truncation bound.
    let wn = (params.shaft_stiffness / params.inertia).sqrt();
    let h = 0.005 / f64::from(params.substeps);
    let e_osc =
        0.5 * params.inertia * (2.3 - wc) * (2.3 - wc) + 0.5 * params.shaft_stiffness * 1e-8;
    let bound = 2000.0 * f64::from(params.substeps) * (wn * h).powi(6) / 72.0 * e_osc;
    assert!(
        max_err < 1.2 * bound,
        "energy drift {max_err} J, RK4 bound {bound} J"
    );
    assert!(max_err / e0 < 1e-9);
    // And the motion is the closed-form oscillation about ω_c.
    let t = rotor.time();
    let dw0 = 2.3 - wc;
    let phi0 = 1e-4;
    let phi = phi0 * (wn * t).cos() + dw0 / wn * (wn * t).sin();
    assert!((rotor.state().twist - phi).abs() < 1e-9 * (phi0.abs() + dw0.abs() / wn) * 1e3);
}

#[test]
fn energy_balance_with_damping_and_aero() {
    let mut rotor = Rotor::new(RotorParams {
        omega_start: 1.5,
        ..RotorParams::default()
    })
    .unwrap();
    let o0 = rotor.outputs();
    for i in 0..5000 {
        let t = f64::from(i) * 0.004;
        rotor.set_inputs(RotorInputs {
            wind_speed: 8.0 + (0.7 * t).sin(),
            pitch: 0.02,
            omega_carrier: 1.5 + 0.05 * (3.0 * t).sin(),
        });
        rotor.step(0.004);
    }
    let o = rotor.outputs();
    let lhs = o.energy_aero;
    let rhs = (o.energy_kinetic - o0.energy_kinetic)
        + (o.energy_spring - o0.energy_spring)
        + o.energy_damping
        + o.energy_shaft;
    assert!(o.energy_damping > 0.0);
    assert!(
        (lhs - rhs).abs() < 1e-8 * o.energy_aero.abs().max(o.energy_kinetic),
        "{lhs} vs {rhs}"
    );
}

/// Couples the rotor with a free carrier inertia J_c (no other load) through the
/// communication step `h` and measures the oscillation period from zero crossings of
/// the shaft torque.
fn free_oscillation_frequency(params: RotorParams, j_c: f64, h: f64, t_end: f64) -> f64 {
    let mut rotor = Rotor::new(params).unwrap();
    let mut wc = rotor.state().omega;
    let mut crossings = Vec::new();
    let mut last = rotor.outputs().shaft_torque;
    let mut t = 0.0;
    while t < t_end {
        rotor.set_inputs(RotorInputs {
            wind_speed: 0.0,
            pitch: 0.0,
            omega_carrier: wc,
        });
        rotor.step(h);
        t += h;
        let torque = rotor.outputs().shaft_torque;
        wc += h * torque / j_c;
        if last < 0.0 && torque >= 0.0 {
            crossings.push(t - h * torque / (torque - last));
        }
        last = torque;
    }
    let n = crossings.len() - 1;
    n as f64 / (crossings[n] - crossings[0]) * 2.0 * std::f64::consts::PI
}

#[test]
fn free_shaft_oscillation_frequency_matches_closed_form() {
    for &(k, j_r, j_c, h) in &[
        (5.6e9, 2_962_443.75, 410_390.0, 1e-4),
        (5.6e9, 2_962_443.75, 417.0, 2e-6),
        (1.0e8, 1.0e5, 3.0e5, 1e-4),
    ] {
        let params = RotorParams {
            shaft_stiffness: k,
            inertia: j_r,
            shaft_damping: 0.0,
            aero_on: false,
            twist_start: 1e-5,
            substeps: 1,
            ..RotorParams::default()
        };
        let expected = (k * (1.0 / j_r + 1.0 / j_c)).sqrt();
        let periods = 20.0;
        let w = free_oscillation_frequency(
            params,
            j_c,
            h,
            periods * 2.0 * std::f64::consts::PI / expected,
        );
        assert_relative_eq!(w, expected, max_relative = 1e-3);
    }
}

#[test]
fn bad_parameters_are_refused_with_name_value_and_range() {
    let err = Rotor::new(RotorParams {
        radius: -3.0,
        ..RotorParams::default()
    })
    .unwrap_err();
    assert_eq!(err.name, "R");
    assert_eq!(err.value, -3.0);
    assert!(err.to_string().contains("[1, 150]"));
    assert!(Rotor::new(RotorParams {
        shaft_stiffness: f64::NAN,
        ..RotorParams::default()
    })
    .is_err());
}

#[test]
fn region_three_pitch_is_unique_and_delivers_the_power() {
    let p = RotorParams::default();
    let power = 1.5e6 / 0.95;
    let omega = 2.1428;
    for v in [12.0, 13.0, 15.0, 18.0, 21.0, 25.0] {
        let beta = p
            .pitch_for_power(v, omega, power)
            .expect("a region-3 pitch angle");
        assert_relative_eq!(p.aero_power(v, omega, beta), power, max_relative = 1e-9);
        // One crossing of the power demand on a fine pitch grid over [0°, 60°].
        let grid: Vec<f64> = (0..=6000)
            .map(|i| (f64::from(i) * 0.01).to_radians())
            .collect();
        let crossings = grid
            .windows(2)
            .filter(|w| {
                (p.aero_power(v, omega, w[0]) - power) * (p.aero_power(v, omega, w[1]) - power)
                    < 0.0
            })
            .count();
        assert_eq!(crossings, 1, "v = {v}");
    }
    // Below rated the rotor cannot deliver rated power at rated speed.
    assert!(p.pitch_for_power(10.0, omega, power).is_none());
}
