//! The turbine curve against the power law it is built from (spec §2) and the
//! derived values of the specification (§3).

use planetary_gear::load::{Region, TurbineCurve};
use planetary_gear::model::params::Params;
use std::f64::consts::PI;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn next_down(x: f64) -> f64 {
    f64::from_bits(x.to_bits() - 1)
}

fn next_up(x: f64) -> f64 {
    f64::from_bits(x.to_bits() + 1)
}

/// Aerodynamic power ½ρACp v³ with A = πR².
fn aero_power(p: &Params, v: f64) -> f64 {
    0.5 * p.rho * PI * p.rotor_radius.powi(2) * p.cp * v.powi(3)
}

#[test]
fn rated_values_of_the_defaults() {
    let p = Params::default();
    let curve = TurbineCurve::new(&p);
    // v_rated ≈ 10.50 m/s, T_rated ≈ 700.0 kN·m, λ_opt ≈ 7.14 (spec §2, §3).
    assert!(
        (curve.v_rated() - 10.50).abs() < 0.005,
        "{}",
        curve.v_rated()
    );
    assert!(
        (curve.t_rated() / 1e3 - 700.0).abs() < 0.05,
        "{}",
        curve.t_rated()
    );
    let lambda = curve.omega_rated() * p.rotor_radius / curve.v_rated();
    assert!((lambda - 7.14).abs() < 0.005, "λ_opt = {lambda}");
    // Rated power is reached exactly at v_rated.
    assert!(rel(aero_power(&p, curve.v_rated()), p.p_rated) < 1e-14);
    assert!(rel(curve.t_rated() * curve.omega_rated(), p.p_rated) < 1e-15);
}

#[test]
fn continuous_at_rated_wind_speed() {
    let curve = TurbineCurve::new(&Params::default());
    let vr = curve.v_rated();
    let (left, right) = (next_down(vr), vr);
    assert_eq!(curve.region(left), Region::PartialLoad);
    assert_eq!(curve.region(right), Region::Rated);
    assert!(rel(curve.torque(left), curve.torque(right)) < 1e-9);
    assert!(rel(curve.speed(left), curve.speed(right)) < 1e-9);
    assert_eq!(curve.torque(right), curve.t_rated());
    assert_eq!(curve.speed(right), curve.omega_rated());
}

#[test]
fn partial_load_follows_the_cubic_power_law() {
    let p = Params::default();
    let curve = TurbineCurve::new(&p);
    for v in [
        3.0,
        3.5,
        4.0,
        5.5,
        7.0,
        8.25,
        9.0,
        10.0,
        10.4,
        next_down(curve.v_rated()),
    ] {
        assert_eq!(curve.region(v), Region::PartialLoad, "v = {v}");
        let power = curve.torque(v) * curve.speed(v);
        assert!(
            rel(power, aero_power(&p, v)) < 1e-12,
            "v = {v}: {power} vs {}",
            aero_power(&p, v)
        );
        // Constant tip-speed ratio in region 2.
        let lambda = curve.speed(v) * p.rotor_radius / v;
        let lambda_opt = curve.omega_rated() * p.rotor_radius / curve.v_rated();
        assert!(rel(lambda, lambda_opt) < 1e-14);
    }
}

#[test]
fn regions_and_their_boundaries() {
    let p = Params::default();
    let curve = TurbineCurve::new(&p);
    let cases = [
        (f64::NEG_INFINITY, Region::BelowCutIn),
        (-5.0, Region::BelowCutIn),
        (0.0, Region::BelowCutIn),
        (next_down(p.v_cut_in), Region::BelowCutIn),
        (p.v_cut_in, Region::PartialLoad),
        (next_down(curve.v_rated()), Region::PartialLoad),
        (curve.v_rated(), Region::Rated),
        (18.0, Region::Rated),
        (p.v_cut_out, Region::Rated),
        (next_up(p.v_cut_out), Region::AboveCutOut),
        (40.0, Region::AboveCutOut),
        (f64::INFINITY, Region::AboveCutOut),
        (f64::NAN, Region::AboveCutOut),
    ];
    for (v, region) in cases {
        assert_eq!(curve.region(v), region, "v = {v}");
        match region {
            Region::BelowCutIn | Region::AboveCutOut => {
                assert_eq!((curve.torque(v), curve.speed(v)), (0.0, 0.0), "v = {v}");
            }
            Region::Rated => {
                assert_eq!(
                    (curve.torque(v), curve.speed(v)),
                    (curve.t_rated(), curve.omega_rated())
                );
            }
            Region::PartialLoad => {
                assert!(curve.torque(v) > 0.0 && curve.torque(v) < curve.t_rated());
                assert!(curve.speed(v) > 0.0 && curve.speed(v) < curve.omega_rated());
            }
        }
    }
    assert_eq!(Region::BelowCutIn as i32, 1);
    assert_eq!(Region::AboveCutOut as i32, 4);
}

#[test]
fn cut_out_below_rated_speed_still_shuts_down() {
    // A turbine that never reaches rated power: v_rated ≈ 10.5 m/s > v_cut_out.
    let p = Params {
        v_cut_out: 8.0,
        ..Params::default()
    };
    let curve = TurbineCurve::new(&p);
    assert!(curve.v_rated() > p.v_cut_out);
    assert_eq!(curve.region(7.0), Region::PartialLoad);
    assert_eq!(curve.region(8.0), Region::PartialLoad);
    for v in [next_up(8.0), 9.0, 10.0, 12.0] {
        assert_eq!(curve.region(v), Region::AboveCutOut, "v = {v}");
        assert_eq!((curve.torque(v), curve.speed(v)), (0.0, 0.0));
    }
}

#[test]
fn torque_and_speed_inputs_invert_the_curve() {
    let curve = TurbineCurve::new(&Params::default());
    for v in [3.0, 4.5, 6.0, 8.0, 9.7, 10.3] {
        let (t, w) = (curve.torque(v), curve.speed(v));
        assert!(rel(curve.speed_from_torque(t), w) < 1e-14, "v = {v}");
        assert!(rel(curve.torque_from_speed(w), t) < 1e-14, "v = {v}");
    }
    let (tr, wr) = (curve.t_rated(), curve.omega_rated());
    assert_eq!(curve.speed_from_torque(tr), wr);
    assert_eq!(curve.torque_from_speed(wr), tr);
    // Capped at rated.
    for f in [1.0 + 1e-12, 1.5, 10.0, f64::INFINITY] {
        assert_eq!(curve.speed_from_torque(f * tr), wr);
        assert_eq!(curve.torque_from_speed(f * wr), tr);
    }
    // Negative inputs map to zero.
    for x in [-0.0, -1.0, -1e6, f64::NEG_INFINITY] {
        assert_eq!(curve.speed_from_torque(x), 0.0);
        assert_eq!(curve.torque_from_speed(x), 0.0);
    }
    assert_eq!(curve.speed_from_torque(0.0), 0.0);
    assert_eq!(curve.torque_from_speed(0.0), 0.0);
    // Quarter torque is half speed.
    assert!(rel(curve.speed_from_torque(0.25 * tr), 0.5 * wr) < 1e-15);
    assert!(rel(curve.torque_from_speed(0.5 * wr), 0.25 * tr) < 1e-15);
}
