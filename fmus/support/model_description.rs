//! The check of a companion's `modelDescription.xml` against its model, shared by the
//! model-description tests of the rotor, the controller and the generator (each
//! includes this file with `#[path]`): a small reader for the files' layout and
//! [`check_declaration`]. The wind checks its generated variable table instead
//! (`fmus/wind/tests/model_description.rs`).

/// One ScalarVariable of modelDescription.xml (a small reader for this file's layout).
#[derive(Debug)]
struct Variable {
    name: String,
    value_reference: u32,
    causality: String,
    type_name: String,
    unit: Option<String>,
    start: Option<f64>,
    min: Option<f64>,
    max: Option<f64>,
}

fn attribute(text: &str, key: &str) -> Option<String> {
    let pattern = format!(" {key}=\"");
    let i = text.find(&pattern)? + pattern.len();
    let j = text[i..].find('"')? + i;
    Some(text[i..j].to_string())
}

fn variables(xml: &str) -> Vec<Variable> {
    xml.split("<ScalarVariable ")
        .skip(1)
        .map(|chunk| {
            let head_end = chunk.find('>').expect("ScalarVariable head");
            let head = format!(" {}", &chunk[..head_end]);
            let body = &chunk[head_end + 1..chunk.find("</ScalarVariable>").expect("closing tag")];
            let element = body.trim();
            let type_name = element
                .trim_start_matches('<')
                .split_whitespace()
                .next()
                .expect("type element")
                .to_string();
            for key in [
                "name",
                "valueReference",
                "description",
                "causality",
                "variability",
            ] {
                assert!(attribute(&head, key).is_some(), "{key} missing in {head}");
            }
            let number = |k: &str| attribute(element, k).map(|v| v.parse::<f64>().expect("number"));
            Variable {
                name: attribute(&head, "name").unwrap(),
                value_reference: attribute(&head, "valueReference").unwrap().parse().unwrap(),
                causality: attribute(&head, "causality").unwrap(),
                type_name,
                unit: attribute(element, "unit"),
                start: number("start"),
                min: number("min"),
                max: number("max"),
            }
        })
        .collect()
}

/// Sets one parameter on the defaults: `None` if the setter refuses the value, else the
/// validation's result (the name of the refused parameter).
pub type Outcome<'a> = dyn Fn(&str, f64) -> Option<Result<(), &'static str>> + 'a;

/// Checks the declaration against the code: every parameter's start is the code's
/// default, its declared range is refused just outside by the code's validation (or by
/// the setter, for a value the type cannot hold) and accepted at its ends (except for
/// the parameters in `related`, whose code range also depends on other parameters),
/// units are defined, value references unique, every output in ModelStructure.
pub fn check_declaration(
    xml: &str,
    identifier: &str,
    get: &dyn Fn(&str) -> Option<f64>,
    outcome: &Outcome<'_>,
    related: &[&str],
) {
    // Refused: the setter refuses, or validation names this parameter.
    let refuses = |name: &str, value: f64| match outcome(name, value) {
        None => true,
        Some(r) => r.is_err_and(|n| n == name),
    };
    let accepts = |name: &str, value: f64| outcome(name, value) == Some(Ok(()));
    assert!(xml.contains(&format!("modelIdentifier=\"{identifier}\"")));
    assert!(xml.contains("<CoSimulation"));
    let vars = variables(xml);
    let mut refs: Vec<u32> = vars.iter().map(|v| v.value_reference).collect();
    refs.sort_unstable();
    refs.dedup();
    assert_eq!(refs.len(), vars.len(), "value references must be unique");
    for v in &vars {
        if let Some(unit) = &v.unit {
            assert!(
                xml.contains(&format!("<Unit name=\"{unit}\"")),
                "unit {unit} of {} not defined",
                v.name
            );
        }
        if v.type_name == "Real" {
            assert!(v.unit.is_some(), "{} has no unit", v.name);
        }
        match v.causality.as_str() {
            "parameter" => {
                let start = v.start.unwrap_or_else(|| panic!("{} has no start", v.name));
                let value =
                    get(&v.name).unwrap_or_else(|| panic!("{} unknown to the code", v.name));
                assert!(
                    (value - start).abs() <= 1e-12 * start.abs(),
                    "{}: code {value} vs declared {start}",
                    v.name
                );
                let (min, max) = (v.min.expect("min"), v.max.expect("max"));
                assert!(
                    min <= start && start <= max,
                    "{}: start outside [min, max]",
                    v.name
                );
                let step = |x: f64| {
                    if v.type_name == "Real" {
                        (1e-6 * x.abs()).max(1e-9)
                    } else {
                        1.0
                    }
                };
                assert!(
                    refuses(&v.name, min - step(min)),
                    "{} below its min accepted",
                    v.name
                );
                assert!(
                    refuses(&v.name, max + step(max)),
                    "{} above its max accepted",
                    v.name
                );
                if !related.contains(&v.name.as_str()) {
                    assert!(
                        accepts(&v.name, min),
                        "{} refused at its declared min",
                        v.name
                    );
                    assert!(
                        accepts(&v.name, max),
                        "{} refused at its declared max",
                        v.name
                    );
                }
            }
            "input" => assert!(v.start.is_some(), "input {} has no start", v.name),
            "output" => {
                let index = vars.iter().position(|w| w.name == v.name).unwrap() + 1;
                let outputs = &xml[xml.find("<Outputs>").unwrap()..xml.find("</Outputs>").unwrap()];
                assert!(
                    outputs.contains(&format!("<Unknown index=\"{index}\"")),
                    "output {} not in ModelStructure",
                    v.name
                );
            }
            other => panic!("unexpected causality {other}"),
        }
    }
}
