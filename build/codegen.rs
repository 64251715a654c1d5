//! Rust code generated from a checked model description: the GUID, the model
//! identifier, value-reference constants per type, the variable table, enumeration
//! types, log categories and the default experiment.
//!
//! The generated file is meant for `include!` inside a module of the crate; it refers
//! to the packaged XML as `$OUT_DIR/modelDescription.xml`, which the build script
//! writes next to it.

use std::fmt::Write as _;

use crate::model_description::{
    self, constant_name, ModelDescription, Start, VarType, GUID_PLACEHOLDER,
};

/// File name of the packaged model description in `OUT_DIR`.
pub const XML_FILE: &str = "modelDescription.xml";

/// Everything the build script writes.
pub struct Generated {
    /// The checked description.
    pub description: ModelDescription,
    /// The model description to package: the source with the GUID filled in.
    pub xml: String,
    /// The Rust source for `include!`.
    pub rust: String,
}

/// Checks `source` (a model description with the GUID placeholder) and generates the
/// packaged XML and the Rust source.
pub fn generate(source: &str) -> Result<Generated, String> {
    let description = model_description::parse(source)?;
    let xml = model_description::with_guid(source, &description.guid)?;
    let rust = rust_source(&description);
    Ok(Generated {
        description,
        xml,
        rust,
    })
}

/// Text for a `///` comment: one line, brackets escaped so rustdoc sees no links.
fn doc(text: &str) -> String {
    text.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .replace('[', "\\[")
        .replace(']', "\\]")
}

fn option_str(value: Option<&str>) -> String {
    match value {
        Some(s) => format!("Some({s:?})"),
        None => "None".to_string(),
    }
}

const PRELUDE: &str = r#"
/// Base type of a variable, as declared in the model description. Enumerations are
/// read and written with the Integer functions and share their value references.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VariableType {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

impl VariableType {
    /// The XML element name.
    pub const fn name(self) -> &'static str {
        match self {
            VariableType::Real => "Real",
            VariableType::Integer => "Integer",
            VariableType::Boolean => "Boolean",
            VariableType::String => "String",
            VariableType::Enumeration => "Enumeration",
        }
    }

    /// The fmi2Get/fmi2Set family that accesses this type (Enumeration → Integer).
    pub const fn access(self) -> VariableType {
        match self {
            VariableType::Enumeration => VariableType::Integer,
            other => other,
        }
    }
}

/// FMI 2.0 `causality`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    /// The XML spelling.
    pub const fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// FMI 2.0 `variability`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    /// The XML spelling.
    pub const fn name(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI 2.0 `initial` (with the standard's default filled in).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    /// The XML spelling.
    pub const fn name(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// A start value (an Enumeration start is an Integer).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(&'static str),
}

/// One `ScalarVariable` of the model description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VariableInfo {
    /// The FMU name.
    pub name: &'static str,
    pub var_type: VariableType,
    pub value_reference: u32,
    /// 1-based index in `ModelVariables` (as used by `ModelStructure`).
    pub index: usize,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` for inputs (and an independent variable), which have no `initial`.
    pub initial: Option<Initial>,
    pub start: Option<Start>,
    /// The SimpleType the variable declares (always present for enumerations).
    pub declared_type: Option<&'static str>,
    /// Unit and display unit, from the variable or its declared type.
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub description: &'static str,
}

/// An item of an enumeration type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EnumerationItem {
    pub name: &'static str,
    pub value: i32,
    pub description: Option<&'static str>,
}

/// An enumeration `SimpleType`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EnumerationType {
    pub name: &'static str,
    pub description: Option<&'static str>,
    pub items: &'static [EnumerationItem],
}

impl EnumerationType {
    /// The item with value `value`, if there is one.
    pub fn item(&self, value: i32) -> Option<&'static EnumerationItem> {
        self.items.iter().find(|i| i.value == value)
    }
}

/// A log category of the model description.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogCategory {
    pub name: &'static str,
    pub description: Option<&'static str>,
}
"#;

/// The generated Rust source.
pub fn rust_source(md: &ModelDescription) -> String {
    let mut out = String::new();
    let w = &mut out;
    // `write!` into a String cannot fail.
    let _ = writeln!(
        w,
        "// Generated by build.rs from modelDescription/modelDescription.xml; do not edit."
    );
    let _ = writeln!(
        w,
        "\n/// GUID of this interface (hash of the model description content, placeholder \
         `{GUID_PLACEHOLDER}` in the source).\npub const GUID: &str = {:?};",
        md.guid
    );
    let _ = writeln!(
        w,
        "\n/// `modelIdentifier`: the C symbol prefix and the shared library's name.\n\
         pub const MODEL_IDENTIFIER: &str = {:?};",
        md.model_identifier
    );
    let _ = writeln!(
        w,
        "\n/// `modelName`.\npub const MODEL_NAME: &str = {:?};",
        md.model_name
    );
    if let Some(version) = &md.version {
        let _ = writeln!(
            w,
            "\n/// `version` of the model description.\npub const MODEL_VERSION: &str = {version:?};"
        );
    }
    let _ = writeln!(
        w,
        "\n/// The model description to package in the FMU (GUID filled in).\n\
         pub const MODEL_DESCRIPTION: &str = include_str!(concat!(env!(\"OUT_DIR\"), \"/{XML_FILE}\"));"
    );
    out.push_str(PRELUDE);

    // Value references, grouped by type.
    let w = &mut out;
    let _ = writeln!(
        w,
        "\n/// Value references, one module per type (Enumerations use the Integer functions)."
    );
    let _ = writeln!(w, "pub mod vr {{");
    for (module, var_type) in [
        ("real", VarType::Real),
        ("integer", VarType::Integer),
        ("boolean", VarType::Boolean),
        ("string", VarType::String),
        ("enumeration", VarType::Enumeration),
    ] {
        let _ = writeln!(w, "    /// {} variables.", var_type.name());
        let _ = writeln!(w, "    pub mod {module} {{");
        for v in md.variables.iter().filter(|v| v.var_type == var_type) {
            let unit = v
                .unit
                .as_deref()
                .map_or(String::new(), |u| format!(" (unit {u})"));
            let _ = writeln!(
                w,
                "        /// `{}`, {}: {}{unit}.",
                v.name,
                v.causality.name(),
                doc(&v.description)
            );
            let _ = writeln!(
                w,
                "        pub const {}: u32 = {};",
                constant_name(&v.name),
                v.value_reference
            );
        }
        let _ = writeln!(w, "    }}");
    }
    let _ = writeln!(w, "}}");

    // The variable table.
    let _ = writeln!(
        w,
        "\n/// Every variable, in the order (and with the indices) of `ModelVariables`."
    );
    let _ = writeln!(w, "pub static VARIABLES: &[VariableInfo] = &[");
    for v in &md.variables {
        let start = match &v.start {
            None => "None".to_string(),
            Some(Start::Real(x)) => format!("Some(Start::Real({x:?}))"),
            Some(Start::Integer(x)) => format!("Some(Start::Integer({x}))"),
            Some(Start::Boolean(x)) => format!("Some(Start::Boolean({x}))"),
            Some(Start::String(x)) => format!("Some(Start::String({x:?}))"),
        };
        let initial = v.initial.map_or("None".to_string(), |i| {
            format!("Some(Initial::{})", i.rust())
        });
        let _ = writeln!(w, "    VariableInfo {{");
        let _ = writeln!(w, "        name: {:?},", v.name);
        let _ = writeln!(w, "        var_type: VariableType::{},", v.var_type.name());
        let _ = writeln!(w, "        value_reference: {},", v.value_reference);
        let _ = writeln!(w, "        index: {},", v.index);
        let _ = writeln!(w, "        causality: Causality::{},", v.causality.rust());
        let _ = writeln!(
            w,
            "        variability: Variability::{},",
            v.variability.rust()
        );
        let _ = writeln!(w, "        initial: {initial},");
        let _ = writeln!(w, "        start: {start},");
        let _ = writeln!(
            w,
            "        declared_type: {},",
            option_str(v.declared_type.as_deref())
        );
        let _ = writeln!(w, "        unit: {},", option_str(v.unit.as_deref()));
        let _ = writeln!(
            w,
            "        display_unit: {},",
            option_str(v.display_unit.as_deref())
        );
        let _ = writeln!(w, "        description: {:?},", v.description);
        let _ = writeln!(w, "    }},");
    }
    let _ = writeln!(w, "];");

    // Enumeration types.
    let _ = writeln!(w, "\n/// The enumeration types of `TypeDefinitions`.");
    let _ = writeln!(w, "pub static ENUMERATIONS: &[EnumerationType] = &[");
    for e in &md.enumerations {
        let _ = writeln!(w, "    EnumerationType {{");
        let _ = writeln!(w, "        name: {:?},", e.name);
        let _ = writeln!(
            w,
            "        description: {},",
            option_str(e.description.as_deref())
        );
        let _ = writeln!(w, "        items: &[");
        for item in &e.items {
            let _ = writeln!(
                w,
                "            EnumerationItem {{ name: {:?}, value: {}, description: {} }},",
                item.name,
                item.value,
                option_str(item.description.as_deref())
            );
        }
        let _ = writeln!(w, "        ],");
        let _ = writeln!(w, "    }},");
    }
    let _ = writeln!(w, "];");

    // Log categories.
    let _ = writeln!(
        w,
        "\n/// The log categories of `LogCategories`, in declaration order."
    );
    let _ = writeln!(w, "pub static LOG_CATEGORIES: &[LogCategory] = &[");
    for c in &md.log_categories {
        let _ = writeln!(
            w,
            "    LogCategory {{ name: {:?}, description: {} }},",
            c.name,
            option_str(c.description.as_deref())
        );
    }
    let _ = writeln!(w, "];");
    let _ = writeln!(w, "\n/// Log category names.");
    let _ = writeln!(w, "pub mod log_category {{");
    for c in &md.log_categories {
        let what = c.description.as_deref().map_or(String::new(), doc);
        let _ = writeln!(w, "    /// `{}`: {what}", c.name);
        let _ = writeln!(
            w,
            "    pub const {}: &str = {:?};",
            constant_name(&c.name),
            c.name
        );
    }
    let _ = writeln!(w, "}}");

    // Default experiment.
    if let Some(e) = &md.default_experiment {
        let _ = writeln!(w, "\n/// `DefaultExperiment` (only the attributes given).");
        let _ = writeln!(w, "pub mod default_experiment {{");
        for (name, doc_name, value) in [
            ("START_TIME", "startTime", e.start_time),
            ("STOP_TIME", "stopTime", e.stop_time),
            ("TOLERANCE", "tolerance", e.tolerance),
            ("STEP_SIZE", "stepSize", e.step_size),
        ] {
            if let Some(x) = value {
                let _ = writeln!(w, "    /// `{doc_name}`.");
                let _ = writeln!(w, "    pub const {name}: f64 = {x:?};");
            }
        }
        let _ = writeln!(w, "}}");
    }
    out
}
