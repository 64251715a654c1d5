//! Prints the controller tuning and the static operating points of the turbine (the
//! tables of docs/DRIVETRAIN.md): `cargo run --release -p turbine-steady --example operating_points`.

use companion_controller::Tuning;
use std::f64::consts::PI;
use turbine_steady::Turbine;

fn main() {
    let turbine = Turbine::default();
    let data = &turbine.data;
    let tuning = Tuning::compute(data);
    let c = &turbine.controller;
    println!(
        "rated wind speed {:.4} m/s, drivetrain inertia {:.1} kg m2",
        data.rated_wind_speed(),
        data.drivetrain_inertia()
    );
    println!(
        "k_opt {:.6} N m/(rad/s)^2, dP/dtheta(0) {:.4e} W/rad, theta_K {:.4} rad ({:.2} deg), fit up to {:.4} rad",
        tuning.k_opt,
        tuning.dp_dtheta_0,
        tuning.theta_k,
        tuning.theta_k.to_degrees(),
        tuning.theta_max
    );
    println!("K_P(0) {:.6} s, K_I(0) {:.7}", tuning.kp, tuning.ki);
    println!(
        "region 2 -> 2.5 at {:.3} rad/s ({:.1} rpm)",
        c.transition_speed(),
        c.transition_speed() * 30.0 / PI
    );
    println!("| v [m/s] | region | rotor [rad/s] | generator [rpm] | pitch [deg] | T_gen [N m] | T_aero [kN m] | P_aero [kW] | P_elec [kW] | lambda | Cp |");
    for v in [4.0, 6.0, 9.0, 11.0, 12.0, 18.0, 25.0] {
        let o = turbine.operating_point(v);
        println!(
            "| {v} | {} | {:.4} | {:.1} | {:.3} | {:.1} | {:.1} | {:.1} | {:.1} | {:.3} | {:.4} |",
            o.region.number(),
            o.rotor_speed,
            o.generator_speed * 30.0 / PI,
            o.pitch.to_degrees(),
            o.generator_torque,
            o.aero_torque / 1e3,
            o.aero_power / 1e3,
            o.electrical_power / 1e3,
            o.tip_speed_ratio,
            o.cp
        );
    }
}
