//! Generator model against closed forms: the converter lag, the powers, the energies
//! (converted, electrical and lost, each against its own closed form or quadrature).

use approx::assert_relative_eq;
use companion_generator::{Generator, GeneratorInputs, GeneratorParams};

#[test]
fn converter_lag_step_response_matches_the_closed_form() {
    // τ Ṫ_em = T_cmd − T_em: T_em(t) = T_cmd + (T_0 − T_cmd) e^(−t/τ), whatever the
    // speed.
    let params = GeneratorParams {
        torque_start: 1000.0,
        ..GeneratorParams::default()
    };
    let tau = params.time_constant;
    let mut g = Generator::new(params.clone()).unwrap();
    g.set_inputs(GeneratorInputs {
        omega: 150.0,
        torque_command: 8000.0,
    });
    let dt = 0.001;
    for i in 1..=200 {
        g.step(dt);
        let t = f64::from(i) * dt;
        let expected = 8000.0 + (1000.0 - 8000.0) * (-t / tau).exp();
        assert_relative_eq!(g.outputs().torque, expected, max_relative = 1e-12);
    }
}

#[test]
fn a_step_of_any_length_against_tau_follows_the_closed_form() {
    // A communication step far beyond the time constant (a fixed-step RK4 of ten
    // sub-steps diverged above 0.56 s at τ = 20 ms, and at 1 ms for τ = 1e-5 s):
    // the torque and the converted energy stay the closed form's.
    for (tau, dt) in [
        (0.02, 0.6),
        (0.02, 1.0),
        (0.02, 100.0),
        (1e-5, 1e-3),
        (10.0, 0.5),
    ] {
        let mut g = Generator::new(GeneratorParams {
            time_constant: tau,
            torque_start: 1000.0,
            ..GeneratorParams::default()
        })
        .unwrap();
        g.set_inputs(GeneratorInputs {
            omega: 150.0,
            torque_command: 8000.0,
        });
        for i in 1..=5 {
            g.step(dt);
            let t = f64::from(i) * dt;
            let e = (-t / tau).exp();
            let o = g.outputs();
            assert_relative_eq!(o.torque, 8000.0 - 7000.0 * e, max_relative = 1e-12);
            let converted = 150.0 * (8000.0 * t - 7000.0 * tau * (1.0 - e));
            assert_relative_eq!(o.energy_converted, converted, max_relative = 1e-12);
        }
    }
}

#[test]
fn the_electrical_energy_splits_where_the_torque_changes_sign() {
    // From generating (T_em = 5000 N·m) to motoring (command −3000 N·m) within one
    // step: the electrical energy is η ∫ T_em ω dt while T_em > 0 and ∫ T_em ω dt / η
    // after, against a midpoint quadrature of the closed-form torque (10⁶ points).
    let (tau, omega, eta) = (0.02, 150.0, 0.95);
    let mut g = Generator::new(GeneratorParams {
        time_constant: tau,
        efficiency: eta,
        torque_start: 5000.0,
    })
    .unwrap();
    g.set_inputs(GeneratorInputs {
        omega,
        torque_command: -3000.0,
    });
    let dt = 0.05; // T_em crosses zero at τ ln(8/3) = 19.6 ms
    g.step(dt);
    let n = 1_000_000;
    let (mut generated, mut motored) = (0.0, 0.0);
    for i in 0..n {
        let t = (f64::from(i) + 0.5) * dt / f64::from(n);
        let p = (-3000.0 + 8000.0 * (-t / tau).exp()) * omega * dt / f64::from(n);
        if p > 0.0 {
            generated += p;
        } else {
            motored += p;
        }
    }
    let o = g.outputs();
    assert_relative_eq!(o.energy_converted, generated + motored, max_relative = 1e-9);
    assert_relative_eq!(
        o.energy_electrical,
        eta * generated + motored / eta,
        max_relative = 1e-8
    );
    assert!(o.energy_losses > 0.0);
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
    // The outputs at the current speed input (direct feedthrough of omega_gen).
    let mut g = Generator::new(GeneratorParams {
        torque_start: 5000.0,
        ..params.clone()
    })
    .unwrap();
    let o = g.outputs();
    assert_eq!((o.electrical_power, o.losses), (0.0, 0.0));
    g.set_inputs(GeneratorInputs {
        omega: 120.0,
        torque_command: 5000.0,
    });
    let o = g.outputs();
    assert_eq!(o.torque, 5000.0);
    assert_relative_eq!(
        o.electrical_power,
        0.95 * 5000.0 * 120.0,
        max_relative = 1e-15
    );
    assert_relative_eq!(o.losses, 0.05 * 5000.0 * 120.0, max_relative = 1e-12);
    // Motoring (negative torque at a positive speed): P_elec = T_em ω / η, the losses
    // T_em ω (1 − 1/η) are positive.
    let mut g = Generator::new(GeneratorParams {
        torque_start: -2000.0,
        ..params
    })
    .unwrap();
    g.set_inputs(GeneratorInputs {
        omega: 100.0,
        torque_command: -2000.0,
    });
    let o = g.outputs();
    assert_relative_eq!(o.electrical_power, -2e5 / 0.95, max_relative = 1e-15);
    assert_relative_eq!(o.losses, 2e5 / 0.95 - 2e5, max_relative = 1e-12);
    assert!(o.losses > 0.0);
}

#[test]
fn rated_point_holds_its_torque_and_gives_1_5_mw() {
    // T_em = T_cmd: Ṫ_em = 0. At WindPACT's rated torque VS_RtTq = 8376.58 N·m and
    // 1800 rpm the generator delivers 1.5 MW.
    let w_rated = 1800.0 * std::f64::consts::PI / 30.0;
    assert_relative_eq!(w_rated, 188.496, max_relative = 1e-5);
    let t_rated = 8376.58;
    let mut g = Generator::new(GeneratorParams {
        torque_start: t_rated,
        ..GeneratorParams::default()
    })
    .unwrap();
    g.set_inputs(GeneratorInputs {
        omega: w_rated,
        torque_command: t_rated,
    });
    let dt = 0.002;
    for _ in 0..5000 {
        g.step(dt);
    }
    let o = g.outputs();
    assert_eq!(o.torque, t_rated);
    assert_relative_eq!(o.electrical_power, 1.5e6, max_relative = 1e-5);
    assert_relative_eq!(o.losses, 0.05 * t_rated * w_rated, max_relative = 1e-12);
    let t = 5000.0 * dt;
    assert_relative_eq!(
        o.energy_converted,
        t_rated * w_rated * t,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        o.energy_electrical,
        o.electrical_power * t,
        max_relative = 1e-12
    );
    assert_relative_eq!(
        o.energy_losses,
        0.05 * t_rated * w_rated * t,
        max_relative = 1e-10
    );
}

/// Runs `n` steps of `dt` with the speed ramp ω(t) = ω_0 + a t held at each step's
/// midpoint (so that a constant torque integrates the ramp exactly) and T_cmd = C;
/// returns the generator.
fn ramp(t0: f64, c: f64, w0: f64, a: f64, dt: f64, n: u32) -> Generator {
    let mut g = Generator::new(GeneratorParams {
        torque_start: t0,
        ..GeneratorParams::default()
    })
    .unwrap();
    for i in 0..n {
        let t_mid = (f64::from(i) + 0.5) * dt;
        g.set_inputs(GeneratorInputs {
            omega: w0 + a * t_mid,
            torque_command: c,
        });
        g.step(dt);
    }
    g
}

#[test]
fn converted_energy_follows_a_speed_ramp_in_closed_form() {
    let (w0, a, dt, n) = (100.0, 8.0, 0.001, 10_000);
    let t = f64::from(n) * dt;
    // Constant torque T: E_conv = T (ω_0 t + a t²/2), exact for the midpoint-held ramp
    // (to round-off).
    let g = ramp(6000.0, 6000.0, w0, a, dt, n);
    let o = g.outputs();
    let exact = 6000.0 * (w0 * t + 0.5 * a * t * t);
    assert_relative_eq!(o.energy_converted, exact, max_relative = 1e-12);
    assert_relative_eq!(o.energy_electrical, 0.95 * exact, max_relative = 1e-12);
    assert_relative_eq!(o.energy_losses, 0.05 * exact, max_relative = 1e-10);

    // Lagging torque T_em = C + D e^(−t/τ), D = T_0 − C:
    //   E_conv = C (ω_0 t + a t²/2) + D [ω_0 τ (1 − e^(−t/τ)) + a (τ² (1 − e^(−t/τ)) − τ t e^(−t/τ))].
    // Holding the ramp at the midpoints errs by −a ∫ T_em (s − s_mid) ds per step,
    // −a h³ Ṫ_em / 12 to leading order: in all −a h² (T_em(t) − T_0) / 12 =
    // a h² D (1 − e^(−t/τ)) / 12, which the result shows to round-off. RK4's
    // truncation at h/τ = 0.005 is far below it.
    let (t0, c) = (1000.0, 7000.0);
    let tau = GeneratorParams::default().time_constant;
    let d = t0 - c;
    let e = (-t / tau).exp();
    let exact = c * (w0 * t + 0.5 * a * t * t)
        + d * (w0 * tau * (1.0 - e) + a * (tau * tau * (1.0 - e) - tau * t * e));
    let hold = a * dt * dt * d * (1.0 - e) / 12.0;
    let g = ramp(t0, c, w0, a, dt, n);
    let o = g.outputs();
    assert!(hold.abs() < 1e-9 * exact);
    assert!(
        (o.energy_converted - exact - hold).abs() < 1e-12 * exact,
        "{} vs {exact} + {hold}",
        o.energy_converted
    );
    // Generating throughout (T_em > 0): the electrical energy is η of it.
    assert_relative_eq!(
        o.energy_electrical,
        0.95 * (exact + hold),
        max_relative = 1e-12
    );
}

#[test]
fn energy_balance_holds_with_varying_inputs() {
    // P_loss ≥ 0, generating and motoring; the converted energy is the sum over the
    // steps of ω ∫ T_em dt with T_em the lag's closed form from the step's start,
    // C h + (T_0 − C) τ (1 − e^(−h/τ)).
    let mut g = Generator::new(GeneratorParams {
        torque_start: 4000.0,
        ..GeneratorParams::default()
    })
    .unwrap();
    let (h, tau) = (0.0005, GeneratorParams::default().time_constant);
    let mut motoring = false;
    let mut converted = 0.0;
    for i in 0..20_000 {
        let t = f64::from(i) * h;
        let (omega, command) = (
            150.0 + 30.0 * (1.3 * t).sin(),
            1000.0 + 3000.0 * (7.0 * t + 0.3).sin(),
        );
        g.set_inputs(GeneratorInputs {
            omega,
            torque_command: command,
        });
        let o = g.outputs();
        assert!(o.losses >= 0.0, "{o:?}");
        motoring |= o.electrical_power < 0.0;
        converted += omega * (command * h + (o.torque - command) * tau * (1.0 - (-h / tau).exp()));
        g.step(h);
    }
    assert!(motoring);
    let o = g.outputs();
    assert!(o.energy_converted > 1e6);
    assert!(o.energy_losses > 0.0);
    assert_relative_eq!(o.energy_converted, converted, max_relative = 1e-9);

    // Generating throughout: the losses are (1 − η)/η of the electrical energy.
    let mut g = Generator::new(GeneratorParams {
        torque_start: 4000.0,
        ..GeneratorParams::default()
    })
    .unwrap();
    for i in 0..20_000 {
        let t = f64::from(i) * 0.0005;
        g.set_inputs(GeneratorInputs {
            omega: 150.0 + 30.0 * (1.3 * t).sin(),
            torque_command: 4000.0 + 3000.0 * (7.0 * t + 0.3).sin(),
        });
        g.step(0.0005);
    }
    let o = g.outputs();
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
