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
fn steady_state_when_the_shaft_carries_the_aerodynamic_torque() {
    // T_shaft = T_aero(v, ω_0, β): ω̇_r = 0, the rotor keeps its speed and the shaft
    // takes the whole aerodynamic power.
    let (v, w0, beta): (f64, f64, f64) = (9.0, 1.9, 0.0);
    let params = RotorParams {
        omega_start: w0,
        ..RotorParams::default()
    };
    let t_aero = 0.5
        * params.rho
        * std::f64::consts::PI
        * params.radius.powi(2)
        * v.powi(3)
        * cp::cp(w0 * params.radius / v, 0.0)
        / w0;
    let mut rotor = Rotor::new(params.clone()).unwrap();
    rotor.set_inputs(RotorInputs {
        wind_speed: v,
        pitch: beta,
        shaft_torque: params.aero_torque(v, w0, beta),
    });
    for _ in 0..3000 {
        rotor.step(0.01);
    }
    let out = rotor.outputs();
    assert_eq!(out.omega, w0);
    assert_relative_eq!(out.aero_torque, t_aero, max_relative = 1e-12);
    assert_relative_eq!(out.aero_power, t_aero * w0, max_relative = 1e-12);
    assert_relative_eq!(out.tip_speed_ratio, w0 * 35.0 / 9.0, max_relative = 1e-12);
    assert_relative_eq!(out.energy_aero, out.energy_shaft, max_relative = 1e-12);
    assert_relative_eq!(out.energy_aero, t_aero * w0 * 30.0, max_relative = 1e-9);

    // The equilibrium is stable (λ = 7.39, above the maximum of Cq at λ = 6.05):
    // started 2 % fast with the same shaft torque, the rotor returns to ω_0.
    let mut rotor = Rotor::new(RotorParams {
        omega_start: 1.02 * w0,
        ..params.clone()
    })
    .unwrap();
    rotor.set_inputs(RotorInputs {
        wind_speed: v,
        pitch: beta,
        shaft_torque: params.aero_torque(v, w0, beta),
    });
    for _ in 0..60_000 {
        rotor.step(0.01);
    }
    assert!(
        (rotor.outputs().omega - w0).abs() < 1e-6 * w0,
        "ω_r = {}",
        rotor.outputs().omega
    );
}

#[test]
fn constant_shaft_torque_without_aero_decelerates_linearly() {
    // T_aero = 0, T_shaft constant: ω_r(t) = ω_0 − T t / J_r, which RK4 reproduces
    // exactly (constant right-hand side) up to round-off; E_shaft = T (ω_0 t − T t² / (2 J_r)) is the
    // integral of a linear function, also exact; and E_shaft = −ΔE_kin.
    let params = RotorParams {
        aero_on: false,
        omega_start: 2.0,
        ..RotorParams::default()
    };
    let (w0, j) = (params.omega_start, params.inertia);
    for &(torque, dt) in &[(7.0e5, 0.001), (-3.0e5, 0.0137), (1.2e6, 0.25)] {
        let mut rotor = Rotor::new(params.clone()).unwrap();
        rotor.set_inputs(RotorInputs {
            wind_speed: 11.0,
            pitch: 0.1,
            shaft_torque: torque,
        });
        for i in 1..=400 {
            rotor.step(dt);
            let t = f64::from(i) * dt;
            let o = rotor.outputs();
            let w = w0 - torque * t / j;
            // Exact up to the round-off of one addition per RK4 step.
            let round_off = 4.0 * f64::EPSILON * w0 * f64::from(i * params.substeps);
            assert!(
                (o.omega - w).abs() <= round_off,
                "t = {t}: {} vs {w}",
                o.omega
            );
            let e_shaft = torque * (w0 * t - torque * t * t / (2.0 * j));
            assert_relative_eq!(o.energy_shaft, e_shaft, max_relative = 1e-11);
            assert_relative_eq!(
                o.energy_shaft,
                0.5 * j * w0 * w0 - o.energy_kinetic,
                max_relative = 1e-9
            );
            assert_eq!(o.energy_aero, 0.0);
            assert_eq!(o.aero_torque, 0.0);
        }
    }
}

#[test]
fn energy_balance_with_aero_and_varying_inputs() {
    let params = RotorParams {
        omega_start: 1.5,
        ..RotorParams::default()
    };
    let mut rotor = Rotor::new(params.clone()).unwrap();
    let o0 = rotor.outputs();
    for i in 0..5000 {
        let t = f64::from(i) * 0.004;
        let v = 8.0 + (0.7 * t).sin();
        let pitch = 0.02 + 0.01 * (0.3 * t).sin();
        rotor.set_inputs(RotorInputs {
            wind_speed: v,
            pitch,
            shaft_torque: params.aero_torque(v, 1.5, pitch) * (1.0 + 0.3 * (3.0 * t).sin()),
        });
        rotor.step(0.004);
    }
    let o = rotor.outputs();
    let lhs = o.energy_aero;
    let rhs = (o.energy_kinetic - o0.energy_kinetic) + o.energy_shaft;
    assert!(o.energy_aero > 0.0 && o.energy_shaft > 0.0);
    assert!((o.energy_kinetic - o0.energy_kinetic).abs() > 1e-3 * o.energy_aero);
    assert!(
        (lhs - rhs).abs() < 1e-10 * o.energy_aero.abs().max(o.energy_kinetic),
        "{lhs} vs {rhs}"
    );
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
        inertia: f64::NAN,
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
