//! The code generator on the toy lag's model description (`tests/lag/`): it is
//! accepted, the generated table matches the hand-written one of
//! `first_order_lag.rs`, and the rules every FMU follows are enforced.

use fmi2_export::build::codegen::generate;

const SOURCE: &str = include_str!("lag/modelDescription.xml");

#[test]
fn the_lag_description_generates_its_interface() {
    let generated = generate(SOURCE).unwrap_or_else(|e| panic!("{e}"));
    let rust = &generated.rust;
    for line in [
        "pub const MODEL_IDENTIFIER: &str = \"Lag\";",
        "pub const TAU: u32 = 0;",
        "pub const U: u32 = 1;",
        "pub const Y: u32 = 2;",
        "pub const HOLD: u32 = 3;",
        "pub const LABEL: u32 = 4;",
        "pub const RATE: u32 = 5;",
        "start: Some(Start::Boolean(false)),",
        "min: Some(Start::Real(0.001)),",
    ] {
        assert!(rust.contains(line), "{line} not in\n{rust}");
    }
    assert!(!generated.xml.contains("@GUID@"));
    assert!(generated
        .ranges
        .contains("pub const TAU: DeclaredRange<f64>"));
}

#[test]
fn a_parameter_without_a_range_is_refused() {
    let source = SOURCE.replace(" min=\"0.001\" max=\"1000\"", "");
    let Err(error) = generate(&source) else {
        panic!("accepted")
    };
    assert!(
        error.contains("`tau`") && error.contains("min and max"),
        "{error}"
    );
}

#[test]
fn an_undeclared_log_category_is_refused() {
    let source = SOURCE.replace(
        "    <Category name=\"logEvents\" description=\"Every communication step\"/>\n",
        "",
    );
    let Err(error) = generate(&source) else {
        panic!("accepted")
    };
    assert!(error.contains("logEvents"), "{error}");
}
