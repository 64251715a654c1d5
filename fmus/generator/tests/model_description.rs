//! modelDescription.xml against the code: the declaration (shared check), and the
//! FMU's start values (the generated variable table) against the model's defaults.

#[path = "../../support/model_description.rs"]
mod support;

use support::check_declaration;
#[test]
fn declaration_matches_the_code() {
    let defaults = companion_generator::GeneratorParams::default();
    let outcome = |name: &str, value: f64| {
        let mut p = companion_generator::GeneratorParams::default();
        p.set(name, value).then(|| p.validate().map_err(|e| e.name))
    };
    check_declaration(
        include_str!("../modelDescription.xml"),
        "Generator",
        &|n| defaults.get(n),
        &outcome,
        &[],
    );
}

#[test]
fn the_fmu_starts_with_the_model_defaults() {
    use companion_generator::fmu::GeneratorValues;
    use companion_generator::{Generator, GeneratorParams};
    let fmu = GeneratorValues::default();
    assert_eq!(fmu.params, GeneratorParams::default());
    // The inputs' declared starts are those of `Generator::new` with the defaults.
    let model = Generator::new(GeneratorParams::default()).unwrap();
    assert_eq!(fmu.inputs, model.inputs());
}
