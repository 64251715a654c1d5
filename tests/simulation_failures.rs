//! A fixed RK4 step beyond the method's stability limit: parameters inside their
//! declared ranges can make the stage stiffer than a fixed step integrates (a light
//! planet, `J_p = 1e-6 kg·m²`). The failure names the step, its value and the limit
//! against the stiffest mode, which for so light a planet is the planet's own mode
//! with `ω² = (k_sp + k_rp) r_bp² / J_p` (the rest of the stage barely moves); the
//! adaptive solver integrates the same parameters.

use planetary_gear::load::LoadInputs;
use planetary_gear::model::{Derived, Params};
use planetary_gear::simulation::{Simulation, SolverKind, SolverSettings};
use planetary_gear::solver::SolverError;

fn light_planet() -> Params {
    Params {
        j_p: 1e-6,
        ..Params::default()
    }
}

/// The number after `label` in `message`.
fn number_after(message: &str, label: &str) -> f64 {
    let rest = &message[message.find(label).expect(label) + label.len()..];
    let end = rest.find(' ').unwrap_or(rest.len());
    rest[..end].parse().expect("a number")
}

#[test]
fn a_fixed_step_beyond_rk4_stability_names_rk4_step_and_the_limit() {
    let settings = SolverSettings {
        kind: SolverKind::Rk4,
        rk4_step: 1e-4,
        ..SolverSettings::default()
    };
    let mut sim = Simulation::new(light_planet(), settings, LoadInputs::default(), 0.0).unwrap();
    let error = sim.advance_to(0.01).unwrap_err();
    assert!(matches!(error, SolverError::NonFinite { .. }), "{error}");
    let message = sim.failure_message(&error);
    assert!(message.starts_with(&error.to_string()), "{message}");
    assert!(message.contains("rk4_step = 0.0001 s"), "{message}");
    let d = Derived::new(&light_planet()).unwrap();
    let p = light_planet();
    let omega = ((p.k_sp + d.k_rp) * d.rb_p * d.rb_p / p.j_p).sqrt();
    let reported = number_after(&message, "h·ω = ");
    assert!(
        (reported / (1e-4 * omega) - 1.0).abs() < 0.01,
        "{message}: expected h·ω ≈ {}",
        1e-4 * omega
    );
    assert!(reported > 2.83, "{message}");
}

#[test]
fn the_adaptive_solver_integrates_the_same_parameters_and_other_errors_say_only_theirs() {
    let mut sim = Simulation::new(
        light_planet(),
        SolverSettings::default(),
        LoadInputs::default(),
        0.0,
    )
    .unwrap();
    sim.advance_to(0.01).unwrap();
    // Where RK4 diverged, the adaptive solver integrates: its mesh forces are those of
    // a tight run (rtol 1e-10) to its tolerance.
    let mut tight = Simulation::new(
        light_planet(),
        SolverSettings {
            rtol: 1e-10,
            ..SolverSettings::default()
        },
        LoadInputs::default(),
        0.0,
    )
    .unwrap();
    tight.advance_to(0.01).unwrap();
    let (got, want) = (sim.outputs(), tight.outputs());
    let forces = |o: &planetary_gear::model::Outputs| [o.f_sp, o.f_rp].concat();
    let scale = forces(&want).iter().fold(0.0f64, |m, f| m.max(f.abs()));
    let worst = forces(&got)
        .iter()
        .zip(forces(&want))
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        scale > 1e4 && worst < 1e-5 * scale,
        "{worst} N of {scale} N"
    );
    let behind = sim.advance_to(0.005).unwrap_err();
    assert_eq!(sim.failure_message(&behind), behind.to_string());
}
