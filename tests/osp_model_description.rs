//! The OSP Interface Specification metadata (`modelDescription/
//! PlanetaryGear_OspModelDescription.xml`) against the model description: every
//! variable it names exists, with the unit it states, and each mechanical port has
//! the causality of its load source: `carrier` and `sun` (source 7) take their torque
//! as an input and give their angular velocity as an output, as does
//! `generator_shaft` (source 8), while `rotor_shaft` (source 8) takes the rotor's
//! speed and gives the main shaft's torque.

use planetary_gear::cli::package::OSP_MODEL_DESCRIPTION;
use planetary_gear::fmu::variables::{Causality, VARIABLES};
use quick_xml::events::Event;
use quick_xml::Reader;

/// (port, quantity element, variable, unit) for every `Variable` in a port.
fn port_variables() -> Vec<(String, String, String, String)> {
    let mut reader = Reader::from_str(OSP_MODEL_DESCRIPTION);
    let mut stack: Vec<(String, Option<String>)> = Vec::new();
    let mut found = Vec::new();
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) => {
                let name = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                let attr = e
                    .try_get_attribute("name")
                    .unwrap()
                    .map(|a| a.unescape_value().unwrap().into_owned());
                stack.push((name, attr));
            }
            Event::End(_) => {
                stack.pop();
            }
            Event::Empty(e) if e.name().as_ref() == b"Variable" => {
                let get = |key: &str| {
                    e.try_get_attribute(key)
                        .unwrap()
                        .map(|a| a.unescape_value().unwrap().into_owned())
                        .unwrap_or_default()
                };
                let port = stack
                    .iter()
                    .find(|(n, _)| n == "AngularMechanicalPort")
                    .and_then(|(_, a)| a.clone())
                    .expect("a Variable outside a port");
                let quantity = stack.last().unwrap().0.clone();
                found.push((port, quantity, get("ref"), get("unit")));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    found
}

#[test]
fn ports_name_existing_variables_with_their_units_and_causalities() {
    let found = port_variables();
    let expected = [
        ("carrier", "Torque", "T_in", "N.m", Causality::Input),
        (
            "carrier",
            "AngularVelocity",
            "omega_c",
            "rad/s",
            Causality::Output,
        ),
        ("sun", "Torque", "T_gen", "N.m", Causality::Input),
        (
            "sun",
            "AngularVelocity",
            "omega_s",
            "rad/s",
            Causality::Output,
        ),
        ("rotor_shaft", "Torque", "T_c", "N.m", Causality::Output),
        (
            "rotor_shaft",
            "AngularVelocity",
            "omega_rotor",
            "rad/s",
            Causality::Input,
        ),
        ("generator_shaft", "Torque", "T_em", "N.m", Causality::Input),
        (
            "generator_shaft",
            "AngularVelocity",
            "omega_gen",
            "rad/s",
            Causality::Output,
        ),
    ];
    assert_eq!(found.len(), expected.len(), "{found:?}");
    for ((port, quantity, name, unit), (p, q, n, u, causality)) in found.iter().zip(expected) {
        assert_eq!((port.as_str(), quantity.as_str(), name.as_str()), (p, q, n));
        let v = VARIABLES
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("{name} is not a variable of the FMU"));
        assert_eq!(v.unit, Some(unit.as_str()), "{name}");
        assert_eq!(unit, u);
        assert_eq!(v.causality, causality, "{name}");
    }
}
