//! The model-description generator (`fmi2_export::build`, run by `build.rs`): the real file is accepted, broken
//! variants are refused with a message naming the problem, and the GUID follows the
//! content.

use fmi2_export::build::{codegen, model_description};
use model_description::{Causality, Initial, Start, VarType, GUID_PLACEHOLDER};

const SOURCE: &str = include_str!("../modelDescription/modelDescription.xml");

/// `source` with `from` replaced by `to` inside the `ScalarVariable` called `name`.
fn edit_variable(source: &str, name: &str, from: &str, to: &str) -> String {
    let start = source
        .find(&format!("<ScalarVariable name=\"{name}\""))
        .unwrap_or_else(|| panic!("no variable {name}"));
    let end = start + source[start..].find("</ScalarVariable>").unwrap();
    let block = &source[start..end];
    assert!(block.contains(from), "`{from}` not in {name}: {block}");
    format!(
        "{}{}{}",
        &source[..start],
        block.replacen(from, to, 1),
        &source[end..]
    )
}

/// `source` with `from` (which must occur) replaced once.
fn edit(source: &str, from: &str, to: &str) -> String {
    assert!(source.contains(from), "`{from}` not in the source");
    source.replacen(from, to, 1)
}

/// The element `<tag>…</tag>` of `source`.
fn block<'a>(source: &'a str, tag: &str) -> &'a str {
    let start = source.find(&format!("<{tag}>")).unwrap();
    let close = format!("</{tag}>");
    let end = start + source[start..].find(&close).unwrap() + close.len();
    &source[start..end]
}

/// `source` with `from` replaced once inside the element `<tag>…</tag>`.
fn edit_in(source: &str, tag: &str, from: &str, to: &str) -> String {
    let element = block(source, tag);
    assert!(element.contains(from), "`{from}` not in <{tag}>");
    edit(source, element, &element.replacen(from, to, 1))
}

fn refused(source: &str) -> String {
    match codegen::generate(source) {
        Ok(_) => panic!("a broken model description was accepted"),
        Err(message) => {
            assert!(message.starts_with("error: "), "{message}");
            message
        }
    }
}

fn assert_refused(source: &str, needles: &[&str]) {
    let message = refused(source);
    for needle in needles {
        assert!(
            message.contains(needle),
            "message does not mention `{needle}`: {message}"
        );
    }
}

#[test]
fn the_real_file_is_accepted() {
    let generated = codegen::generate(SOURCE).unwrap_or_else(|e| panic!("{e}"));
    let md = &generated.description;
    assert_eq!(md.model_identifier, "PlanetaryGear");
    assert_eq!(md.model_name, "PlanetaryGear");
    let count = |c: Causality| md.variables.iter().filter(|v| v.causality == c).count();
    // Spec §3, the solver settings, the planet position errors of §5.1, the step
    // budget and the drivetrain of the shaft-coupled source (§5.2).
    assert_eq!(count(Causality::Parameter), 34 + 5 + 3 + 1 + 4);
    assert_eq!(count(Causality::Input), 4 + 2);
    assert_eq!(count(Causality::Output), 20 + 2 + 1);
    assert_eq!(count(Causality::CalculatedParameter), 10);
    for v in &md.variables {
        match v.causality {
            Causality::Parameter => assert_eq!(v.initial, Some(Initial::Exact), "{}", v.name),
            Causality::Input => assert_eq!(v.initial, None, "{}", v.name),
            _ => {
                assert_eq!(v.initial, Some(Initial::Calculated), "{}", v.name);
                assert_eq!(v.start, None, "{}", v.name);
            }
        }
    }
    let integers: Vec<_> = md
        .variables
        .iter()
        .filter(|v| v.var_type == VarType::Integer)
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(
        integers,
        [
            "z_s",
            "z_p",
            "z_r",
            "harmonics",
            "seed",
            "load_source",
            "solver",
            "max_steps_per_call"
        ]
    );
    let load_source = md
        .variables
        .iter()
        .find(|v| v.name == "load_source")
        .unwrap();
    assert_eq!(load_source.start, Some(Start::Integer(1)));
    assert_eq!(load_source.codes.len(), 8);
    assert_eq!(load_source.codes[5].name, "cyclic");
    assert_eq!(
        (&load_source.min, &load_source.max),
        (&Some(Start::Integer(1)), &Some(Start::Integer(8)))
    );
    assert!(generated.ranges.contains(
        "pub const MODULE: DeclaredRange<f64> = DeclaredRange { name: \"module\", min: 0.0001, \
         max: 0.1, unit: Some(\"m\") };"
    ));
    assert!(generated
        .ranges
        .contains("pub const Z_S: DeclaredRange<i32> = DeclaredRange { name: \"z_s\", min: 8,"));
    let x = md.variables.iter().find(|v| v.name == "x_sp1").unwrap();
    assert_eq!(
        (x.unit.as_deref(), x.display_unit.as_deref()),
        (Some("m"), Some("um"))
    );
    let log: Vec<_> = md.log_categories.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        log,
        [
            "logStatusError",
            "logStatusWarning",
            "logStatusDiscard",
            "logStatusFatal",
            "logCalls",
            "logEvents"
        ]
    );

    assert!(!generated.xml.contains(GUID_PLACEHOLDER));
    assert!(generated.xml.contains(&format!("guid=\"{}\"", md.guid)));
    assert!(generated
        .rust
        .contains(&format!("pub const GUID: &str = \"{}\";", md.guid)));
    assert!(generated.rust.contains("pub const K_SP: u32 = 9;"));
    assert!(generated.rust.contains("pub const LOAD_SOURCE: u32 = 34;"));
    assert!(generated
        .rust
        .contains("pub const LOG_STATUS_ERROR: &str = \"logStatusError\";"));
}

#[test]
fn guid_is_a_braced_uuid_that_follows_the_content() {
    let guid = |source: &str| codegen::generate(source).unwrap().description.guid;
    let g = guid(SOURCE);
    assert_eq!(g.len(), 38, "{g}");
    assert!(g.starts_with('{') && g.ends_with('}'), "{g}");
    let inner = &g[1..37];
    for (i, c) in inner.chars().enumerate() {
        if [8, 13, 18, 23].contains(&i) {
            assert_eq!(c, '-', "{g}");
        } else {
            assert!(c.is_ascii_hexdigit() && !c.is_ascii_uppercase(), "{g}");
        }
    }
    assert_eq!(&inner[14..15], "8", "version nibble of {g}");

    // Stable: same content, other formatting, comments or line endings.
    assert_eq!(guid(SOURCE), g);
    assert_eq!(guid(&SOURCE.replace('\n', "\r\n")), g);
    assert_eq!(guid(&SOURCE.replace("    <", "  <")), g);
    assert_eq!(
        guid(&edit(
            SOURCE,
            "<ModelVariables>",
            "<ModelVariables><!-- note -->"
        )),
        g
    );

    // Changes with any description, value reference, start value or attribute.
    let changed = [
        edit_variable(SOURCE, "k_sp", "Mean sun-planet", "Average sun-planet"),
        edit_variable(
            SOURCE,
            "T_c",
            "valueReference=\"212\"",
            "valueReference=\"299\"",
        ),
        edit_variable(SOURCE, "zeta", "start=\"0.05\"", "start=\"0.06\""),
        edit(SOURCE, "stopTime=\"120\"", "stopTime=\"60\""),
        edit(SOURCE, "PlanetaryGear developers", "Somebody else"),
    ];
    for (i, source) in changed.iter().enumerate() {
        assert_ne!(guid(source), g, "change {i} kept the GUID");
    }
}

#[test]
fn duplicate_names_are_refused() {
    let source = edit_variable(SOURCE, "J_p", "name=\"J_p\"", "name=\"J_s\"");
    assert_refused(&source, &["duplicate variable name `J_s`"]);
}

#[test]
fn duplicate_value_references_are_refused_within_a_type() {
    let source = edit_variable(
        SOURCE,
        "J_p",
        "valueReference=\"6\"",
        "valueReference=\"5\"",
    );
    assert_refused(&source, &["`J_s`", "`J_p`", "Real value reference 5"]);
    // Enumerations share the Integer value references.
    let source = edit_variable(
        SOURCE,
        "load_source",
        "valueReference=\"34\"",
        "valueReference=\"0\"",
    );
    assert_refused(
        &source,
        &["`z_s`", "`load_source`", "Integer value reference 0"],
    );
    // The same number in another type is allowed by FMI 2.0.
    let source = edit_variable(
        SOURCE,
        "z_s",
        "valueReference=\"0\"",
        "valueReference=\"5\"",
    );
    codegen::generate(&source).unwrap();
}

#[test]
fn missing_required_starts_are_refused() {
    let input = edit_variable(SOURCE, "v_wind", " start=\"12\"", "");
    assert_refused(&input, &["`v_wind`", "start value is required", "input"]);
    let parameter = edit_variable(SOURCE, "J_c", " start=\"417\"", "");
    assert_refused(&parameter, &["`J_c`", "start value is required", "exact"]);
    let enumeration = edit_variable(SOURCE, "solver", " start=\"1\"", "");
    assert_refused(&enumeration, &["`solver`", "start value is required"]);
}

#[test]
fn starts_on_calculated_variables_are_refused() {
    let output = edit_variable(
        SOURCE,
        "T_c",
        "declaredType=\"Torque\"",
        "declaredType=\"Torque\" start=\"0\"",
    );
    assert_refused(
        &output,
        &["`T_c`", "start value is forbidden", "calculated"],
    );
    let calculated = edit_variable(SOURCE, "ratio", "<Real", "<Real start=\"5\"");
    assert_refused(&calculated, &["`ratio`", "start value is forbidden"]);
}

#[test]
fn elements_out_of_schema_order_are_refused() {
    let log = block(SOURCE, "LogCategories");
    let without = edit(SOURCE, log, "");
    let source = edit(
        &without,
        "<UnitDefinitions>",
        &format!("{log}\n  <UnitDefinitions>"),
    );
    assert_refused(
        &source,
        &["<UnitDefinitions> is out of order", "LogCategories"],
    );

    let structure = block(SOURCE, "ModelStructure");
    let without = edit(SOURCE, structure, "");
    let source = edit(
        &without,
        "<ModelVariables>",
        &format!("{structure}\n  <ModelVariables>"),
    );
    assert_refused(&source, &["<ModelVariables> is out of order"]);

    let experiment = "<DefaultExperiment startTime=\"0\" stopTime=\"120\" \
                      stepSize=\"0.01\" tolerance=\"1e-6\"/>";
    let without = edit(SOURCE, experiment, "");
    let source = edit(
        &without,
        "</ModelStructure>",
        &format!("</ModelStructure>\n{experiment}"),
    );
    assert_refused(&source, &["<DefaultExperiment> is out of order"]);

    let twice = edit(SOURCE, experiment, &format!("{experiment}{experiment}"));
    assert_refused(&twice, &["<DefaultExperiment> appears twice"]);
}

#[test]
fn bad_model_structure_indices_are_refused() {
    let out_of_range = edit_in(SOURCE, "Outputs", "index=\"44\"", "index=\"999\"");
    assert_refused(
        &out_of_range,
        &["Outputs", "`999`", "not a ScalarVariable index"],
    );

    let not_an_output = edit_in(SOURCE, "Outputs", "index=\"44\"", "index=\"5\"");
    assert_refused(&not_an_output, &["`pressure_angle`", "not an output"]);

    let missing = edit(SOURCE, "<Unknown index=\"62\" dependencies=\"\"/>", "");
    assert_refused(&missing, &["does not list the output `k_sp1`"]);

    let not_an_input = edit(
        SOURCE,
        "<Unknown index=\"60\" dependencies=\"42\"/>",
        "<Unknown index=\"60\" dependencies=\"9 42\"/>",
    );
    assert_refused(&not_an_input, &["`v` cannot depend on `m_p`"]);

    let unsorted_dependencies = edit(
        SOURCE,
        "<Unknown index=\"50\" dependencies=\"40 41 42\"/>",
        "<Unknown index=\"50\" dependencies=\"41 40 42\"/>",
    );
    assert_refused(&unsorted_dependencies, &["`F_sp1`", "strictly increasing"]);

    let unsorted = edit_in(
        &edit_in(SOURCE, "InitialUnknowns", "<Unknown index=\"44\"/>", ""),
        "InitialUnknowns",
        "<Unknown index=\"46\"/>",
        "<Unknown index=\"46\"/><Unknown index=\"44\"/>",
    );
    assert_refused(&unsorted, &["InitialUnknowns must be sorted", "`x_sp1`"]);

    let no_calculated = edit_in(
        SOURCE,
        "InitialUnknowns",
        "<Unknown index=\"66\" dependencies=\"1 3\"/>",
        "",
    );
    assert_refused(&no_calculated, &["InitialUnknowns does not list `ratio`"]);

    let input_listed = edit_in(
        SOURCE,
        "InitialUnknowns",
        "<Unknown index=\"44\"/>",
        "<Unknown index=\"40\"/><Unknown index=\"44\"/>",
    );
    assert_refused(&input_listed, &["`T_in`", "InitialUnknowns"]);

    let on_calculated = edit(
        SOURCE,
        "<Unknown index=\"66\" dependencies=\"1 3\"/>",
        "<Unknown index=\"66\" dependencies=\"1 3 64\"/>",
    );
    assert_refused(&on_calculated, &["`ratio` cannot depend on `eps_sp`"]);
}

/// `source` with an enumeration type `Choice` (items a = 1, b = 2) declared and the
/// coded Integer `solver` turned into an Enumeration of that type with start `start`
/// (its codes removed).
fn with_enumeration(start: &str) -> String {
    let source = edit(
        SOURCE,
        "  </TypeDefinitions>",
        "    <SimpleType name=\"Choice\"><Enumeration><Item name=\"a\" value=\"1\"/>\
         <Item name=\"b\" value=\"2\"/></Enumeration></SimpleType>\n  </TypeDefinitions>",
    );
    // Drop the solver's codes (codes are for Integers).
    let first = source.find("        <Parameter name=\"solver\">").unwrap();
    let last = first + source[first..].find("</Parameter>\n").unwrap() + "</Parameter>\n".len();
    let source = format!("{}{}", &source[..first], &source[last..]);
    let begin = source.find("<ScalarVariable name=\"solver\"").unwrap();
    let first = begin + source[begin..].find("<Integer").unwrap();
    let last = begin + source[begin..].find("</ScalarVariable>").unwrap();
    format!(
        "{}<Enumeration declaredType=\"Choice\" start=\"{start}\"/>\n    {}",
        &source[..first],
        &source[last..]
    )
}

#[test]
fn enumeration_starts_outside_the_items_are_refused() {
    let md = codegen::generate(&with_enumeration("2"))
        .unwrap()
        .description;
    let solver = md.variables.iter().find(|v| v.name == "solver").unwrap();
    assert_eq!(solver.var_type, VarType::Enumeration);
    assert_eq!(md.enumerations[0].items.len(), 2);
    assert_refused(
        &with_enumeration("8"),
        &[
            "`solver`",
            "start=\"8\"",
            "not an item of enumeration `Choice`",
        ],
    );
}

#[test]
fn parameters_without_a_declared_range_are_refused() {
    let source = edit_variable(SOURCE, "module", " min=\"1e-4\"", "");
    assert_refused(&source, &["`module`", "must declare min and max"]);
    let source = edit_variable(SOURCE, "seed", " max=\"2147483647\"", "");
    assert_refused(&source, &["`seed`", "must declare min and max"]);
}

#[test]
fn inconsistent_ranges_are_refused() {
    let source = edit_variable(SOURCE, "module", "max=\"0.1\"", "max=\"1e-5\"");
    assert_refused(&source, &["`module`", "exceeds max"]);
    let source = edit_variable(SOURCE, "k_sp", "start=\"1.21e9\"", "start=\"1e13\"");
    assert_refused(&source, &["`k_sp`", "outside"]);
    let source = edit_variable(SOURCE, "harmonics", "start=\"5\"", "start=\"65\"");
    assert_refused(&source, &["`harmonics`", "outside"]);
}

#[test]
fn inconsistent_codes_are_refused() {
    // A code missing from the description.
    let source = edit_variable(SOURCE, "load_source", "6 = cyclic, ", "");
    assert_refused(&source, &["`load_source`", "`6 = cyclic`"]);
    // Codes that do not cover min..=max.
    let source = edit_variable(SOURCE, "solver", "max=\"3\"", "max=\"4\"");
    assert_refused(&source, &["`solver`", "exactly the values 1..=4"]);
    // A repeated code.
    let source = edit(
        SOURCE,
        "<Code value=\"2\" name=\"rk4\"",
        "<Code value=\"1\" name=\"rk4\"",
    );
    assert_refused(&source, &["`solver`", "repeats"]);
    // Codes for a Real, and for a variable that does not exist.
    for (name, needle) in [("module", "only for Integer"), ("gears", "not a variable")] {
        let source = edit(
            SOURCE,
            "      </Codes>",
            &format!(
                "        <Parameter name=\"{name}\"><Code value=\"1\" name=\"a\"/></Parameter>\n\
                 </Codes>"
            ),
        );
        assert_refused(&source, &[name, needle]);
    }
}

#[test]
fn forbidden_causality_variability_initial_combinations_are_refused() {
    let cases = [
        (
            "zeta",
            "variability=\"fixed\"",
            "variability=\"continuous\"",
            "forbidden by FMI 2.0",
        ),
        (
            "T_in",
            "variability=\"continuous\"",
            "variability=\"tunable\"",
            "forbidden by FMI 2.0",
        ),
        (
            "rho",
            "variability=\"fixed\"",
            "variability=\"constant\"",
            "a constant must have causality output or local",
        ),
        (
            "rho",
            "initial=\"exact\"",
            "initial=\"calculated\"",
            "initial=\"calculated\" is forbidden",
        ),
        (
            "ratio",
            "initial=\"calculated\"",
            "initial=\"exact\"",
            "initial=\"exact\" is forbidden",
        ),
        (
            // A parameter's start is its value: only exact (case A of the table).
            "rho",
            "initial=\"exact\"",
            "initial=\"approx\"",
            "initial=\"approx\" is forbidden",
        ),
        (
            "T_in",
            "causality=\"input\"",
            "causality=\"input\" initial=\"exact\"",
            "initial=\"exact\" is not allowed",
        ),
        (
            "seed",
            "variability=\"fixed\"",
            "variability=\"continuous\"",
            "forbidden by FMI 2.0",
        ),
        (
            "k_sp1",
            "<Real declaredType=\"Stiffness\"/>",
            "<Integer/>",
            "only Real variables can be continuous",
        ),
    ];
    for (name, from, to, why) in cases {
        let source = edit_variable(SOURCE, name, from, to);
        assert_refused(&source, &[&format!("`{name}`"), why]);
    }
}

#[test]
fn other_mistakes_are_refused() {
    let cases = [
        (
            edit_variable(SOURCE, "ki", "description=", "title="),
            vec!["`ki`", "`title`"],
        ),
        (
            edit_variable(
                SOURCE,
                "omega_c",
                "description=\"Carrier speed\"",
                "description=\"\"",
            ),
            vec!["`omega_c` has no description"],
        ),
        (
            edit_variable(SOURCE, "R", "causality=", "causalty="),
            vec!["`R`", "`causalty`"],
        ),
        (
            edit_variable(
                SOURCE,
                "R",
                "declaredType=\"Length\"",
                "declaredType=\"Lenght\"",
            ),
            vec!["`R`", "`Lenght`"],
        ),
        (edit(SOURCE, "unit=\"N.m\"", "unit=\"Nm\""), vec!["`Nm`"]),
        (
            edit(SOURCE, "displayUnit=\"rpm\"", "displayUnit=\"rev/min\""),
            vec!["`rev/min`", "`rad/s`"],
        ),
        (
            edit_variable(SOURCE, "Cp", "start=\"0.55\"", "start=\"NaN\""),
            vec!["`Cp`", "finite"],
        ),
        (
            edit_variable(SOURCE, "z_s", "start=\"21\"", "start=\"21.5\""),
            vec!["`z_s`", "21.5"],
        ),
        (
            edit(
                SOURCE,
                "guid=\"@GUID@\"",
                "guid=\"{12345678-0000-0000-0000-000000000000}\"",
            ),
            vec!["guid", GUID_PLACEHOLDER],
        ),
        (
            edit(
                &with_enumeration("1"),
                "name=\"b\" value=\"2\"",
                "name=\"b\" value=\"1\"",
            ),
            vec!["`Choice`", "`b`"],
        ),
        (
            edit(SOURCE, "</ModelVariables>", "</ModelVariable>"),
            vec!["well-formed"],
        ),
    ];
    for (source, needles) in cases {
        assert_refused(&source, &needles);
    }
}

#[test]
fn capabilities_the_fmi_layer_does_not_provide_are_refused() {
    for flag in [
        "needsExecutionTool",
        "canInterpolateInputs",
        "canRunAsynchronuously",
        "providesDirectionalDerivative",
    ] {
        let source = edit(
            SOURCE,
            &format!("{flag}=\"false\""),
            &format!("{flag}=\"true\""),
        );
        assert_refused(&source, &["CoSimulation", flag, "does not provide it"]);
    }
    let source = edit(
        SOURCE,
        "maxOutputDerivativeOrder=\"0\"",
        "maxOutputDerivativeOrder=\"1\"",
    );
    assert_refused(
        &source,
        &["maxOutputDerivativeOrder", "no output derivatives"],
    );
    // Declaring less than is provided is allowed: a host then does not rely on it.
    for flag in [
        "canHandleVariableCommunicationStepSize",
        "canNotUseMemoryManagementFunctions",
        "canGetAndSetFMUstate",
        "canSerializeFMUstate",
    ] {
        let source = edit(
            SOURCE,
            &format!("{flag}=\"true\""),
            &format!("{flag}=\"false\""),
        );
        codegen::generate(&source).unwrap_or_else(|e| panic!("{flag}: {e}"));
    }
}
