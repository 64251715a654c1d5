//! The packaged model description read by an independent FMI 2.0 schema reader (the
//! `fmi` crate), compared with the generated table.

use std::str::FromStr;

use fmi::fmi2::schema::{
    Causality, Fmi2ModelDescription, Initial, ScalarVariableElement, Variability,
};
use planetary_gear::fmu::variables::{self, VariableType, GUID, MODEL_DESCRIPTION, VARIABLES};

fn parsed() -> Fmi2ModelDescription {
    Fmi2ModelDescription::from_str(MODEL_DESCRIPTION).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_fmi_crate_reads_the_description() {
    let md = parsed();
    assert_eq!(md.fmi_version, "2.0");
    assert_eq!(md.model_name, "PlanetaryGear");
    assert_eq!(md.guid, GUID);
    assert_eq!(md.author.as_deref(), Some("PlanetaryGear developers"));
    assert_eq!(md.variable_naming_convention.as_deref(), Some("flat"));
    assert_eq!(md.number_of_event_indicators, Some(0));
    assert!(md.model_exchange.is_none());

    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.model_identifier, "PlanetaryGear");
    assert_eq!(cs.can_handle_variable_communication_step_size, Some(true));
    assert_eq!(cs.can_get_and_set_fmu_state, Some(true));
    assert_eq!(cs.can_serialize_fmu_state, Some(true));
    assert_eq!(cs.can_not_use_memory_management_functions, Some(true));
    assert_eq!(cs.can_interpolate_inputs, Some(false));
    assert_eq!(cs.max_output_derivative_order, Some(0));
    assert_eq!(cs.can_be_instantiated_only_once_per_process, Some(false));
    assert_eq!(cs.needs_execution_tool, Some(false));

    let experiment = md.default_experiment.as_ref().unwrap();
    assert_eq!(experiment.start_time, Some(0.0));
    assert_eq!(experiment.stop_time, Some(120.0));
    assert_eq!(experiment.step_size, Some(0.01));
    assert_eq!(experiment.tolerance, Some(1e-6));
    assert_eq!(
        experiment.start_time,
        Some(variables::default_experiment::START_TIME)
    );
    assert_eq!(
        experiment.stop_time,
        Some(variables::default_experiment::STOP_TIME)
    );

    let units: Vec<_> = md
        .unit_definitions
        .as_ref()
        .unwrap()
        .units
        .iter()
        .map(|u| u.name.as_str())
        .collect();
    for unit in ["m", "N", "N.m", "rad", "rad/s", "m/s", "kg.m2", "N/m", "Hz"] {
        assert!(units.contains(&unit), "unit {unit} missing");
    }
    let categories: Vec<_> = md
        .log_categories
        .as_ref()
        .unwrap()
        .categories
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    let generated: Vec<_> = variables::LOG_CATEGORIES.iter().map(|c| c.name).collect();
    assert_eq!(categories, generated);
}

fn causality(c: variables::Causality) -> Causality {
    match c {
        variables::Causality::Parameter => Causality::Parameter,
        variables::Causality::CalculatedParameter => Causality::CalculatedParameter,
        variables::Causality::Input => Causality::Input,
        variables::Causality::Output => Causality::Output,
        variables::Causality::Local => Causality::Local,
        variables::Causality::Independent => Causality::Independent,
    }
}

fn variability(v: variables::Variability) -> Variability {
    match v {
        variables::Variability::Constant => Variability::Constant,
        variables::Variability::Fixed => Variability::Fixed,
        variables::Variability::Tunable => Variability::Tunable,
        variables::Variability::Discrete => Variability::Discrete,
        variables::Variability::Continuous => Variability::Continuous,
    }
}

#[test]
fn the_variables_agree_with_the_generated_table() {
    let md = parsed();
    let xml = &md.model_variables.variables;
    assert_eq!(xml.len(), VARIABLES.len());
    for (sv, v) in xml.iter().zip(VARIABLES) {
        assert_eq!(sv.name, v.name);
        assert_eq!(sv.value_reference, v.value_reference, "{}", v.name);
        assert_eq!(sv.description.as_deref(), Some(v.description), "{}", v.name);
        assert_eq!(sv.causality, causality(v.causality), "{}", v.name);
        assert_eq!(
            sv.variability,
            Some(variability(v.variability)),
            "{}",
            v.name
        );
        let kind = match &sv.elem {
            ScalarVariableElement::Real(real) => {
                let start = real.start;
                let generated = match v.start {
                    Some(variables::Start::Real(x)) => Some(x),
                    _ => None,
                };
                assert_eq!(start, generated, "{}", v.name);
                VariableType::Real
            }
            ScalarVariableElement::Integer(integer) => {
                let generated = match v.start {
                    Some(variables::Start::Integer(x)) => Some(x),
                    _ => None,
                };
                assert_eq!(integer.start, generated, "{}", v.name);
                VariableType::Integer
            }
            ScalarVariableElement::Enumeration => VariableType::Enumeration,
            ScalarVariableElement::Boolean(_) => VariableType::Boolean,
            ScalarVariableElement::String => VariableType::String,
        };
        assert_eq!(kind, v.var_type, "{}", v.name);
        // Every variable but the inputs states its initial explicitly.
        let initial = sv.initial.as_ref().map(|i| match i {
            Initial::Exact => variables::Initial::Exact,
            Initial::Approx => variables::Initial::Approx,
            Initial::Calculated => variables::Initial::Calculated,
        });
        assert_eq!(initial, v.initial, "{}", v.name);
    }
}

#[test]
fn the_model_structure_lists_outputs_and_initial_unknowns() {
    let md = parsed();
    let index_of = |causalities: &[variables::Causality]| -> Vec<u32> {
        VARIABLES
            .iter()
            .filter(|v| causalities.contains(&v.causality))
            .map(|v| v.index as u32)
            .collect()
    };
    let outputs: Vec<u32> = md
        .model_structure
        .outputs
        .unknowns
        .iter()
        .map(|u| u.index)
        .collect();
    assert_eq!(outputs, index_of(&[variables::Causality::Output]));
    let inputs = index_of(&[variables::Causality::Input]);
    for unknown in &md.model_structure.outputs.unknowns {
        assert!(unknown.dependencies.iter().all(|d| inputs.contains(d)));
    }
    let initial: Vec<u32> = md
        .model_structure
        .initial_unknowns
        .unknowns
        .iter()
        .map(|u| u.index)
        .collect();
    assert_eq!(
        initial,
        index_of(&[
            variables::Causality::Output,
            variables::Causality::CalculatedParameter
        ])
    );
    assert!(md.model_structure.derivatives.unknowns.is_empty());
}
