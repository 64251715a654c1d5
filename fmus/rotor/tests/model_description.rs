//! The draft modelDescription.xml against the code.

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
