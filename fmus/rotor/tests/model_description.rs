//! modelDescription.xml against the code: the declaration (shared check), and the
//! FMU's start values (the generated variable table) against the model's defaults.

#[path = "../../support/model_description.rs"]
mod support;

use support::check_declaration;
#[test]
fn declaration_matches_the_code() {
    let defaults = companion_rotor::RotorParams::default();
    let outcome = |name: &str, value: f64| {
        let mut p = companion_rotor::RotorParams::default();
        p.set(name, value).then(|| p.validate().map_err(|e| e.name))
    };
    check_declaration(
        include_str!("../modelDescription.xml"),
        "Rotor",
        &|n| defaults.get(n),
        &outcome,
        &[],
    );
}

#[test]
fn the_fmu_starts_with_the_model_defaults() {
    use companion_rotor::fmu::RotorValues;
    use companion_rotor::{RotorInputs, RotorParams};
    let fmu = RotorValues::default();
    assert_eq!(fmu.params, RotorParams::default());
    // The inputs' declared starts are those of `Rotor::new`.
    assert_eq!(
        fmu.inputs,
        RotorInputs {
            wind_speed: 12.0,
            pitch: 0.0,
            shaft_torque: 0.0,
        }
    );
}
