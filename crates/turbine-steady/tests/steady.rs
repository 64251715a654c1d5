//! Static operating points against closed forms and against a time simulation.

use approx::assert_relative_eq;
use companion_controller::{Controller, Region};
use companion_rotor::cp;
use turbine_steady::Turbine;

#[test]
fn region_three_delivers_rated_power_at_rated_speed() {
    let turbine = Turbine::default();
    for v in [12.0, 15.0, 18.0, 25.0] {
        let op = turbine.operating_point(v);
        assert_eq!(op.region, Region::Three, "v = {v}");
        assert_relative_eq!(op.electrical_power, 1.5e6, max_relative = 1e-9);
        assert_relative_eq!(
            op.generator_speed,
            1800.0 * std::f64::consts::PI / 30.0,
            max_relative = 1e-12
        );
        assert_relative_eq!(op.aero_power, 1.5e6 / 0.95, max_relative = 1e-9);
        assert_relative_eq!(
            op.aero_torque,
            turbine.data.gearbox_ratio * op.generator_torque,
            max_relative = 1e-9
        );
        assert!(op.pitch > 0.0);
    }
    // More wind, more pitch up to 18 m/s (beyond, this surface's stall side flattens it).
    let pitches: Vec<f64> = [12.0, 14.0, 16.0, 18.0]
        .iter()
        .map(|&v| turbine.operating_point(v).pitch)
        .collect();
    assert!(pitches.windows(2).all(|w| w[1] > w[0]));
}

#[test]
fn region_two_runs_at_the_optimal_tip_speed_ratio() {
    let turbine = Turbine::default();
    for v in [6.0, 7.5, 9.0] {
        let op = turbine.operating_point(v);
        assert_eq!(op.region, Region::Two, "v = {v}");
        assert_eq!(op.pitch, 0.0);
        // k_opt uses the optimum rounded to 4 digits.
        assert_relative_eq!(op.tip_speed_ratio, cp::LAMBDA_OPT, max_relative = 5e-4);
        assert_relative_eq!(op.cp, cp::CP_MAX, max_relative = 1e-4);
        assert_relative_eq!(
            op.aero_torque,
            turbine.data.gearbox_ratio * op.generator_torque,
            max_relative = 1e-9
        );
        let p_wind = 0.5 * 1.225 * std::f64::consts::PI * 35.0f64.powi(2) * v.powi(3);
        assert_relative_eq!(
            op.electrical_power,
            0.95 * cp::CP_MAX * p_wind,
            max_relative = 1e-3
        );
    }
}

#[test]
fn power_curve_is_continuous_and_monotone() {
    let turbine = Turbine::default();
    let mut last = turbine.operating_point(4.0);
    let mut v = 4.0;
    while v < 20.0 {
        v += 0.01;
        let op = turbine.operating_point(v);
        assert!(
            op.electrical_power >= last.electrical_power * (1.0 - 1e-12),
            "v = {v}"
        );
        assert!((op.rotor_speed - last.rotor_speed).abs() < 0.01, "v = {v}");
        assert!(
            (op.electrical_power - last.electrical_power).abs() < 0.01 * 1.5e6,
            "v = {v}"
        );
        last = op;
    }
}

/// Lumped rigid drivetrain, I ω̇ = T_aero − N T_gen, driven by the discrete controller
/// until it settles, from a start 3 % below the operating point's speed and 1° off its
/// pitch: a time-domain check of the algebraic solution (and of its stability).
fn simulate(turbine: &Turbine, v: f64, w0: f64, pitch0: f64, t_end: f64) -> (f64, f64, f64) {
    let d = &turbine.data;
    let n = d.gearbox_ratio;
    let i_dt = d.drivetrain_inertia();
    let params = companion_controller::ControllerParams {
        speed_start: n * w0,
        pitch_start: pitch0,
        ..turbine.controller.clone()
    };
    let mut c = Controller::new(params).unwrap();
    let mut w = w0;
    let dt = 0.01;
    let (mut torque, mut pitch) = (c.outputs().torque, c.outputs().pitch);
    let mut t = 0.0;
    while t < t_end {
        let out = c.step(dt, n * w);
        torque = out.torque;
        pitch = out.pitch;
        for _ in 0..10 {
            w += dt / 10.0 * (d.rotor.aero_torque(v, w, pitch) - n * torque) / i_dt;
        }
        t += dt;
    }
    (w, pitch, torque)
}

#[test]
fn operating_points_agree_with_a_closed_loop_simulation() {
    let turbine = Turbine::default();
    for v in [6.0, 9.0, 12.0, 18.0] {
        let op = turbine.operating_point(v);
        let pitch0 = if op.pitch > 0.0 {
            op.pitch + 1f64.to_radians()
        } else {
            0.0
        };
        let (w, pitch, torque) = simulate(&turbine, v, 0.97 * op.rotor_speed, pitch0, 400.0);
        assert_relative_eq!(w, op.rotor_speed, max_relative = 1e-4);
        assert!(
            (pitch - op.pitch).abs() < 1e-4,
            "v = {v}: pitch {pitch} vs {}",
            op.pitch
        );
        assert_relative_eq!(torque, op.generator_torque, max_relative = 1e-4);
    }
}
