//! Generator model against closed forms and its energy balance.

use approx::assert_relative_eq;
use companion_generator::{Generator, GeneratorInputs, GeneratorParams};

#[test]
fn converter_lag_step_response_matches_the_closed_form() {
    let params = GeneratorParams {
        torque_start: 1000.0,
        ..GeneratorParams::default()
    };
    let mut g = Generator::new(params.clone()).unwrap();
    let w_s = params.omega_start / params.ratio;
    g.set_inputs(GeneratorInputs {
        omega_sun: w_s,
        torque_command: 8000.0,
    });
    let dt = 0.001;
    for i in 1..=200 {
        g.step(dt);
        let t = f64::from(i) * dt;
        let expected = 8000.0 + (1000.0 - 8000.0) * (-t / params.time_constant).exp();
        assert_relative_eq!(g.outputs().torque, expected, max_relative = 1e-9);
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
    // Rated: the WindPACT rated torque VS_RtTq = 8376.58 N·m at 1800 rpm gives 1.5 MW.
    assert_relative_eq!(
        params.electrical_power(8376.58, 1800.0 * std::f64::consts::PI / 30.0),
        1.5e6,
        max_relative = 1e-5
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
fn steady_state_in_closed_form() {
    let params = GeneratorParams {
        omega_start: 180.0,
        ..GeneratorParams::default()
    };
    let mut g = Generator::new(params.clone()).unwrap();
    let w_s = 180.0 / params.ratio;
    g.set_inputs(GeneratorInputs {
        omega_sun: w_s,
        torque_command: 7000.0,
    });
    for _ in 0..20_000 {
        g.step(0.001);
    }
    let o = g.outputs();
    assert_relative_eq!(o.omega, params.ratio * w_s, max_relative = 1e-9);
    assert_relative_eq!(o.torque, 7000.0, max_relative = 1e-9);
    assert_relative_eq!(o.sun_torque, params.ratio * 7000.0, max_relative = 1e-7);
    assert_relative_eq!(
        g.state().twist,
        7000.0 / params.shaft_stiffness,
        max_relative = 1e-7
    );
    assert_relative_eq!(
        o.electrical_power,
        0.95 * 7000.0 * params.ratio * w_s,
        max_relative = 1e-7
    );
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
    let n2 = g.params().ratio;
    for i in 0..20_000 {
        let t = f64::from(i) * 0.0005;
        g.set_inputs(GeneratorInputs {
            omega_sun: (150.0 + 10.0 * (2.0 * t).sin()) / n2,
            torque_command: 4000.0 + 3000.0 * (7.0 * t).sin(),
        });
        g.step(0.0005);
    }
    let o = g.outputs();
    let rhs = (o.energy_kinetic - o0.energy_kinetic)
        + (o.energy_spring - o0.energy_spring)
        + o.energy_damping
        + o.energy_converted;
    assert!(o.energy_damping > 0.0);
    assert!(
        (o.energy_in - rhs).abs() < 1e-9 * o.energy_in.abs(),
        "{} vs {}",
        o.energy_in,
        rhs
    );
    assert_relative_eq!(
        o.energy_losses,
        0.05 * o.energy_converted,
        max_relative = 1e-9
    );
}

#[test]
fn undamped_high_speed_shaft_conserves_energy_and_rings_at_sqrt_k_over_j() {
    let params = GeneratorParams {
        shaft_damping: 0.0,
        omega_start: 100.0,
        torque_start: 0.0,
        substeps: 1,
        ..GeneratorParams::default()
    };
    let mut g = Generator::new(params.clone()).unwrap();
    // Sun speed slightly above the generator's: the shaft winds up and rings.
    let w_s = 100.5 / params.ratio;
    g.set_inputs(GeneratorInputs {
        omega_sun: w_s,
        torque_command: 0.0,
    });
    let e0 = g.outputs().energy_kinetic;
    let expected = (params.shaft_stiffness / params.inertia).sqrt();
    let h = 1e-5;
    let mut crossings = Vec::new();
    let mut last = g.outputs().shaft_torque;
    let mut t = 0.0;
    // The torque oscillates about 0 (amplitude √(k J_g)·0.5 rad/s); upward crossings.
    while t < 30.0 * 2.0 * std::f64::consts::PI / expected {
        g.step(h);
        t += h;
        let o = g.outputs();
        let torque = o.shaft_torque;
        if last < 0.0 && torque >= 0.0 {
            crossings.push(t - h * torque / (torque - last));
        }
        last = torque;
        let e = o.energy_kinetic + o.energy_spring - o.energy_in;
        assert!((e - e0).abs() < 1e-9 * e0);
    }
    let n = crossings.len() - 1;
    let w = n as f64 / (crossings[n] - crossings[0]) * 2.0 * std::f64::consts::PI;
    assert_relative_eq!(w, expected, max_relative = 1e-6);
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
}
