//! Generator model against closed forms and its energy balance.

use approx::assert_relative_eq;
use companion_generator::{Generator, GeneratorInputs, GeneratorParams};

/// RK4's amplification factor for y' = λ y over one step, z = λ h.
fn rk4_factor(z: f64) -> f64 {
    1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0
}

#[test]
fn converter_lag_step_response_matches_the_closed_form() {
    // τ Ṫ_em = T_cmd − T_em: T_em(t) = T_cmd + (T_0 − T_cmd) e^(−t/τ).
    let params = GeneratorParams {
        torque_start: 1000.0,
        ..GeneratorParams::default()
    };
    let tau = params.time_constant;
    let mut g = Generator::new(params.clone()).unwrap();
    g.set_inputs(GeneratorInputs {
        shaft_torque: 1000.0,
        torque_command: 8000.0,
    });
    let dt = 0.001;
    for i in 1..=200 {
        g.step(dt);
        let t = f64::from(i) * dt;
        let expected = 8000.0 + (1000.0 - 8000.0) * (-t / tau).exp();
        assert_relative_eq!(g.outputs().torque, expected, max_relative = 1e-9);
    }

    // One RK4 step per communication step of τ/4: the lag is RK4's amplification
    // factor R(−h/τ) per step to round-off, and the closed form within the difference
    // |R(−h/τ)^n − e^(−n h/τ)| that this truncation makes.
    let mut g = Generator::new(GeneratorParams {
        substeps: 1,
        ..params
    })
    .unwrap();
    g.set_inputs(GeneratorInputs {
        shaft_torque: 1000.0,
        torque_command: 8000.0,
    });
    let h = tau / 4.0;
    let r = rk4_factor(-h / tau);
    for i in 1..=40 {
        g.step(h);
        let n = f64::from(i);
        let rk4 = 8000.0 - 7000.0 * r.powi(i);
        let exact = 8000.0 - 7000.0 * (-n * h / tau).exp();
        let torque = g.outputs().torque;
        assert!((torque - rk4).abs() < 1e-11 * 8000.0, "{torque} vs {rk4}");
        let truncation = 7000.0 * (r.powi(i) - (-n * h / tau).exp()).abs();
        assert!((torque - exact).abs() <= truncation + 1e-11 * 8000.0);
        assert!(truncation < 1e-3 * 7000.0);
    }
}

#[test]
fn electrical_power_and_losses_follow_the_efficiency() {
    let params = GeneratorParams::default();
    assert_relative_eq!(
        params.electrical_power(8376.58, 188.4956),
        0.95 * 8376.58 * 188.4956,
        max_relative = 1e-15
    );
    // Motoring: the grid supplies the losses.
    assert_relative_eq!(
        params.electrical_power(-100.0, 100.0),
        -1e4 / 0.95,
        max_relative = 1e-15
    );
    let g = Generator::new(GeneratorParams {
        torque_start: 5000.0,
        ..params
    })
    .unwrap();
    let o = g.outputs();
    assert_relative_eq!(o.losses, 0.05 * 5000.0 * o.omega, max_relative = 1e-12);
    assert_relative_eq!(
        o.electrical_power + o.losses,
        o.torque * o.omega,
        max_relative = 1e-15
    );
}

#[test]
fn rated_point_holds_its_speed_and_gives_1_5_mw() {
    // T_hss = T_em = T_cmd: ω̇_g = 0, Ṫ_em = 0. At WindPACT's rated torque
    // VS_RtTq = 8376.58 N·m and 1800 rpm the generator delivers 1.5 MW.
    let w_rated = 1800.0 * std::f64::consts::PI / 30.0;
    let t_rated = 8376.58;
    let params = GeneratorParams {
        omega_start: w_rated,
        torque_start: t_rated,
        ..GeneratorParams::default()
    };
    let mut g = Generator::new(params.clone()).unwrap();
    g.set_inputs(GeneratorInputs {
        shaft_torque: t_rated,
        torque_command: t_rated,
    });
    let dt = 0.002;
    for _ in 0..5000 {
        g.step(dt);
    }
    let o = g.outputs();
    assert_eq!(o.omega, w_rated);
    assert_eq!(o.torque, t_rated);
    assert_relative_eq!(o.electrical_power, 1.5e6, max_relative = 1e-5);
    assert_relative_eq!(o.losses, 0.05 * t_rated * w_rated, max_relative = 1e-12);
    let t = 5000.0 * dt;
    assert_relative_eq!(o.energy_hss, t_rated * w_rated * t, max_relative = 1e-12);
    assert_relative_eq!(
        o.energy_electrical,
        o.electrical_power * t,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        o.energy_electrical + o.energy_losses,
        o.energy_hss,
        max_relative = 1e-12
    );
}

#[test]
fn speed_under_a_torque_imbalance_matches_the_coupled_closed_form() {
    // T_hss = H and T_cmd = C constant, T_em(0) = T_0:
    //   T_em(t) = C + (T_0 − C) e^(−t/τ)
    //   ω_g(t)  = ω_0 + [(H − C) t − (T_0 − C) τ (1 − e^(−t/τ))] / J_g
    // RK4's truncation at h/τ = 0.005 ((h/τ)⁵/120 = 3·10⁻¹⁴ per step) is below the
    // round-off of the sums, so the tolerance is a round-off one.
    let params = GeneratorParams {
        omega_start: 120.0,
        torque_start: 2000.0,
        ..GeneratorParams::default()
    };
    let (j, tau, w0, t0) = (
        params.inertia,
        params.time_constant,
        params.omega_start,
        params.torque_start,
    );
    for &(hss, cmd) in &[(9000.0, 5000.0), (1000.0, 6000.0), (-500.0, 0.0)] {
        let mut g = Generator::new(params.clone()).unwrap();
        g.set_inputs(GeneratorInputs {
            shaft_torque: hss,
            torque_command: cmd,
        });
        let dt = 0.001;
        for i in 1..=1000 {
            g.step(dt);
            let t = f64::from(i) * dt;
            let decay = (-t / tau).exp();
            let w = w0 + ((hss - cmd) * t - (t0 - cmd) * tau * (1.0 - decay)) / j;
            let o = g.outputs();
            assert!(
                (o.omega - w).abs() < 1e-12 * w0.max(w.abs()) * f64::from(i).max(10.0),
                "H = {hss}, C = {cmd}, t = {t}: {} vs {w}",
                o.omega
            );
            let torque = cmd + (t0 - cmd) * decay;
            assert!(
                (o.torque - torque).abs() < 1e-12 * 10_000.0,
                "{} vs {torque}",
                o.torque
            );
        }
    }
}

#[test]
fn energy_balance_holds_to_integrator_accuracy() {
    let mut g = Generator::new(GeneratorParams {
        torque_start: 4000.0,
        omega_start: 150.0,
        ..GeneratorParams::default()
    })
    .unwrap();
    let o0 = g.outputs();
    for i in 0..20_000 {
        let t = f64::from(i) * 0.0005;
        g.set_inputs(GeneratorInputs {
            shaft_torque: 4000.0 + 3000.0 * (7.0 * t).sin() + 200.0 * (2.0 * t).sin(),
            torque_command: 4000.0 + 3000.0 * (7.0 * t + 0.3).sin(),
        });
        g.step(0.0005);
    }
    let o = g.outputs();
    let rhs = (o.energy_kinetic - o0.energy_kinetic) + o.energy_electrical + o.energy_losses;
    assert!((o.energy_kinetic - o0.energy_kinetic).abs() > 1e3);
    assert!(
        (o.energy_hss - rhs).abs() < 1e-10 * o.energy_hss.abs(),
        "{} vs {}",
        o.energy_hss,
        rhs
    );
    // Generating throughout: the losses are (1 − η)/η of the electrical energy.
    assert_relative_eq!(
        o.energy_losses,
        0.05 / 0.95 * o.energy_electrical,
        max_relative = 1e-9
    );
}

#[test]
fn bad_parameters_are_refused_with_name_value_and_range() {
    let err = Generator::new(GeneratorParams {
        efficiency: 1.2,
        ..GeneratorParams::default()
    })
    .unwrap_err();
    assert_eq!(
        (err.name, err.value, err.min, err.max),
        ("efficiency", 1.2, 0.5, 1.0)
    );
    assert!(err.to_string().contains("efficiency"));
    assert_eq!(
        Generator::new(GeneratorParams {
            time_constant: 0.0,
            ..GeneratorParams::default()
        })
        .unwrap_err()
        .name,
        "tau_conv"
    );
}
