//! modelDescription.xml against the code: the declaration (shared check), and the
//! FMU's start values (the generated variable table) against the tuned defaults.

#[path = "../../support/model_description.rs"]
mod support;

use support::check_declaration;
#[test]
fn declaration_matches_the_code() {
    use companion_controller::{ControllerParams, Tuning, TurbineData};
    let data = TurbineData::default();
    let defaults = ControllerParams::from_tuning(&data, &Tuning::compute(&data));
    let outcome = |name: &str, value: f64| {
        let mut p = defaults.clone();
        p.set(name, value).then(|| p.validate().map_err(|e| e.name))
    };
    check_declaration(
        include_str!("../modelDescription.xml"),
        "Controller",
        &|n| defaults.get(n),
        &outcome,
        &[
            "pitch_min",
            "pitch_schedule_max",
            "rated_power",
            "rated_speed",
            "k_opt",
            "cut_in_speed",
            "region2_speed",
            "max_torque",
            "pitch_max",
            "pitch_start",
            "speed_start",
        ],
    );
}

#[test]
fn the_fmu_starts_with_the_tuned_defaults() {
    use companion_controller::fmu::ControllerValues;
    use companion_controller::{ControllerParams, Tuning, TurbineData};
    let data = TurbineData::default();
    let tuned = ControllerParams::from_tuning(&data, &Tuning::compute(&data));
    let fmu = ControllerValues::default();
    assert_eq!(fmu.params, tuned);
    assert_eq!(fmu.omega_gen, tuned.rated_speed);
}
