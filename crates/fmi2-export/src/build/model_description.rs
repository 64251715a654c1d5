//! Reading and checking an FMU's `modelDescription.xml` (FMI 2.0) at build time.
//!
//! The file is parsed with quick-xml into a small element tree, then checked against
//! the rules of the FMI 2.0 standard that a hand-written declaration can break:
//! element order of the schema, unique names, unique value references per base type
//! (Enumeration shares the Integer functions and so their value references), the
//! causality/variability/initial table (FMI 2.0 §2.2.7), required and forbidden start
//! values, enumeration starts that are items, declared types and units that exist,
//! and a `ModelStructure` that lists exactly the outputs and initial unknowns with
//! dependencies on admissible knowns. The project adds one rule of its own: every
//! variable has a description.
//!
//! Every refusal is an `Err` whose text starts with `error:` and names the offending
//! variable or element. This module depends only on `quick-xml` and `sha2` (the
//! feature `build`).

use std::collections::{HashMap, HashSet};

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;
use sha2::{Digest, Sha256};

/// The value of the root's `guid` attribute in the source file; replaced by the
/// computed GUID in the packaged model description.
pub const GUID_PLACEHOLDER: &str = "@GUID@";

/// Children of `fmiModelDescription` in the order of the FMI 2.0 schema.
const ROOT_ORDER: [&str; 9] = [
    "ModelExchange",
    "CoSimulation",
    "UnitDefinitions",
    "TypeDefinitions",
    "LogCategories",
    "DefaultExperiment",
    "VendorAnnotations",
    "ModelVariables",
    "ModelStructure",
];

/// Children of `ModelStructure` in schema order.
const STRUCTURE_ORDER: [&str; 3] = ["Outputs", "Derivatives", "InitialUnknowns"];

pub use crate::types::{Causality, Initial, Variability, VariableType as VarType};

/// The base type named by an element of `ScalarVariable`.
fn var_type_of(element: &str) -> Option<VarType> {
    VarType::ALL.into_iter().find(|t| t.name() == element)
}

/// A start value, typed (an Enumeration start is an Integer).
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// One checked `ScalarVariable`.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// 1-based position in `ModelVariables` (the index used by `ModelStructure`).
    pub index: usize,
    pub name: String,
    pub value_reference: u32,
    pub description: String,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `initial`, with the standard's default filled in; `None` for inputs and the
    /// independent variable, which have none.
    pub initial: Option<Initial>,
    pub start: Option<Start>,
    pub declared_type: Option<String>,
    /// Unit and display unit, from the variable or else from its declared type.
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    /// `min` and `max` of a Real or Integer, from the variable or else from its
    /// declared type (typed like `start`).
    pub min: Option<Start>,
    pub max: Option<Start>,
    /// The named codes of an Integer, declared in the vendor annotation
    /// [`CODES_TOOL`] (see [`Code`]); empty for other variables.
    pub codes: Vec<Code>,
}

pub use crate::CODES_TOOL;

/// A named value of a coded Integer parameter: an Integer (not an Enumeration, which
/// some hosts ignore) whose admissible values `min..=max` each carry a name, declared in
/// the model description's vendor annotation [`CODES_TOOL`] (see `code_lists`; some
/// importers refuse annotations inside a `ScalarVariable`) and repeated as
/// `value = name` in the variable's description, so that every host shows them.
#[derive(Clone, Debug, PartialEq)]
pub struct Code {
    pub value: i32,
    pub name: String,
    pub description: Option<String>,
}

/// An item of an enumeration type.
#[derive(Clone, Debug, PartialEq)]
pub struct EnumerationItem {
    pub name: String,
    pub value: i32,
    pub description: Option<String>,
}

/// A `SimpleType` with an `Enumeration` element.
#[derive(Clone, Debug, PartialEq)]
pub struct EnumerationType {
    pub name: String,
    pub description: Option<String>,
    pub items: Vec<EnumerationItem>,
}

/// A log category.
#[derive(Clone, Debug, PartialEq)]
pub struct LogCategory {
    pub name: String,
    pub description: Option<String>,
}

/// The attributes of `DefaultExperiment` that are present.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

/// A checked model description.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelDescription {
    pub model_name: String,
    pub version: Option<String>,
    /// `modelIdentifier` of the `CoSimulation` element.
    pub model_identifier: String,
    pub variables: Vec<Variable>,
    pub enumerations: Vec<EnumerationType>,
    pub log_categories: Vec<LogCategory>,
    pub default_experiment: Option<DefaultExperiment>,
    /// `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}` from the SHA-256 of the content.
    pub guid: String,
}

/// An element of the parsed document (FMI model descriptions carry no text content).
struct Element {
    name: String,
    attributes: Vec<(String, String)>,
    children: Vec<Element>,
}

impl Element {
    fn attr(&self, key: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// Refuses attributes outside `allowed` (typos would otherwise pass silently).
    fn only_attributes(&self, what: &str, allowed: &[&str]) -> Result<(), String> {
        match self
            .attributes
            .iter()
            .find(|(k, _)| !allowed.contains(&k.as_str()))
        {
            Some((k, _)) => Err(format!(
                "error: {what}: attribute `{k}` is not allowed on <{}> by FMI 2.0",
                self.name
            )),
            None => Ok(()),
        }
    }

    fn only_children(&self, what: &str, allowed: &[&str]) -> Result<(), String> {
        match self
            .children
            .iter()
            .find(|c| !allowed.contains(&c.name.as_str()))
        {
            Some(c) => Err(format!(
                "error: {what}: element <{}> is not allowed inside <{}> by FMI 2.0",
                c.name, self.name
            )),
            None => Ok(()),
        }
    }

    /// Children must appear in `order`, each at most once.
    fn children_in_order(&self, order: &[&str]) -> Result<(), String> {
        self.only_children(&format!("<{}>", self.name), order)?;
        let mut last: Option<usize> = None;
        for child in &self.children {
            let rank = order.iter().position(|o| *o == child.name).unwrap_or(0);
            if let Some(prev) = last {
                if rank == prev {
                    return Err(format!(
                        "error: <{}> appears twice inside <{}>",
                        child.name, self.name
                    ));
                }
                if rank < prev {
                    return Err(format!(
                        "error: <{}> is out of order inside <{}>: the FMI 2.0 schema requires \
                         the order {}",
                        child.name,
                        self.name,
                        order.join(", ")
                    ));
                }
            }
            last = Some(rank);
        }
        Ok(())
    }
}

/// Feeds one string to the content hash, length-prefixed so that the encoding is
/// unambiguous.
fn hash_str(hasher: &mut Sha256, tag: u8, s: &str) {
    hasher.update([tag]);
    hasher.update((s.len() as u64).to_le_bytes());
    hasher.update(s.as_bytes());
}

fn start_element(e: &BytesStart<'_>, hasher: &mut Sha256) -> Result<Element, String> {
    let name = String::from_utf8(e.name().as_ref().to_vec())
        .map_err(|_| "error: element name is not UTF-8".to_string())?;
    hash_str(hasher, b'<', &name);
    let mut attributes = Vec::new();
    for attribute in e.attributes() {
        let attribute =
            attribute.map_err(|err| format!("error: bad attribute on <{name}>: {err}"))?;
        let key = String::from_utf8(attribute.key.as_ref().to_vec())
            .map_err(|_| format!("error: attribute name on <{name}> is not UTF-8"))?;
        let value = attribute
            .unescape_value()
            .map_err(|err| format!("error: bad value of {key} on <{name}>: {err}"))?
            .into_owned();
        hash_str(hasher, b'@', &key);
        hash_str(hasher, b'=', &value);
        attributes.push((key, value));
    }
    Ok(Element {
        name,
        attributes,
        children: Vec::new(),
    })
}

/// Parses the document into its root element and the SHA-256 of its content: element
/// names, attribute names and values, in document order. Comments, whitespace,
/// attribute quoting and line endings do not enter the hash.
fn parse_tree(xml: &str) -> Result<(Element, [u8; 32]), String> {
    let mut reader = Reader::from_str(xml);
    reader.config_mut().trim_text(true);
    let mut hasher = Sha256::new();
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    loop {
        let event = reader.read_event().map_err(|err| {
            format!(
                "error: modelDescription.xml is not well-formed XML at byte {}: {err}",
                reader.error_position()
            )
        })?;
        let finished = match event {
            Event::Start(e) => {
                stack.push(start_element(&e, &mut hasher)?);
                None
            }
            Event::Empty(e) => {
                let element = start_element(&e, &mut hasher)?;
                hasher.update([b'>']);
                Some(element)
            }
            Event::End(_) => {
                hasher.update([b'>']);
                stack.pop()
            }
            Event::Text(t) => {
                let text = t
                    .unescape()
                    .map_err(|err| format!("error: bad text: {err}"))?;
                if !text.trim().is_empty() {
                    return Err(format!(
                        "error: unexpected text `{}` inside <{}>",
                        text.trim(),
                        stack.last().map_or("document", |e| e.name.as_str())
                    ));
                }
                None
            }
            Event::CData(_) => return Err("error: unexpected CDATA section".to_string()),
            Event::Eof => break,
            Event::Comment(_) | Event::Decl(_) | Event::PI(_) | Event::DocType(_) => None,
        };
        if let Some(element) = finished {
            match stack.last_mut() {
                Some(parent) => parent.children.push(element),
                None if root.is_none() => root = Some(element),
                None => return Err("error: more than one root element".to_string()),
            }
        }
    }
    let root = root.ok_or_else(|| "error: no root element".to_string())?;
    Ok((root, hasher.finalize().into()))
}

/// Formats the first 16 bytes of a digest as a name-based UUID (RFC 9562 version 8,
/// variant 10) in braces, as FMI tools write GUIDs.
pub fn guid_from_digest(digest: &[u8; 32]) -> String {
    let mut b = [0u8; 16];
    b.copy_from_slice(&digest[..16]);
    b[6] = (b[6] & 0x0f) | 0x80;
    b[8] = (b[8] & 0x3f) | 0x80;
    let hex: String = b.iter().map(|x| format!("{x:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The source text with the GUID placeholder replaced: the packaged model description.
pub fn with_guid(xml: &str, guid: &str) -> Result<String, String> {
    let placeholder = format!("\"{GUID_PLACEHOLDER}\"");
    match xml.matches(&placeholder).count() {
        1 => Ok(xml.replacen(&placeholder, &format!("\"{guid}\""), 1)),
        n => Err(format!(
            "error: the text {placeholder} must occur exactly once (as the guid), found {n} times"
        )),
    }
}

fn parse_f64(what: &str, attr: &str, value: &str) -> Result<f64, String> {
    match value.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(format!(
            "error: {what}: {attr}=\"{value}\" is not a finite real number"
        )),
    }
}

fn parse_i32(what: &str, attr: &str, value: &str) -> Result<i32, String> {
    value
        .trim()
        .parse::<i32>()
        .map_err(|_| format!("error: {what}: {attr}=\"{value}\" is not a 32-bit integer"))
}

fn parse_bool(what: &str, attr: &str, value: &str) -> Result<bool, String> {
    match value.trim() {
        "true" | "1" => Ok(true),
        "false" | "0" => Ok(false),
        _ => Err(format!(
            "error: {what}: {attr}=\"{value}\" is not a boolean"
        )),
    }
}

/// Parses an XML enumeration attribute against the spellings of `all`.
fn parse_enum<T: Copy>(
    what: &str,
    attr: &str,
    value: &str,
    all: &[T],
    name: fn(T) -> &'static str,
) -> Result<T, String> {
    all.iter()
        .copied()
        .find(|v| name(*v) == value)
        .ok_or_else(|| {
            let names: Vec<_> = all.iter().map(|v| name(*v)).collect();
            format!(
                "error: {what}: {attr}=\"{value}\" is not one of {}",
                names.join(", ")
            )
        })
}

/// Refuses a repeated `name`.
fn unique<'a>(seen: &mut HashSet<&'a str>, what: &str, name: &'a str) -> Result<(), String> {
    if seen.insert(name) {
        Ok(())
    } else {
        Err(format!("error: duplicate {what} name `{name}`"))
    }
}

/// Units: name → display unit names.
fn units(root: &Element) -> Result<HashMap<String, Vec<String>>, String> {
    let mut units = HashMap::new();
    let Some(defs) = root.child("UnitDefinitions") else {
        return Ok(units);
    };
    defs.only_children("UnitDefinitions", &["Unit"])?;
    for unit in &defs.children {
        let name = unit
            .attr("name")
            .ok_or("error: a <Unit> has no name")?
            .to_string();
        let what = format!("unit `{name}`");
        unit.only_attributes(&what, &["name"])?;
        unit.only_children(&what, &["BaseUnit", "DisplayUnit"])?;
        if unit
            .children
            .iter()
            .enumerate()
            .any(|(i, c)| c.name == "BaseUnit" && i > 0)
        {
            return Err(format!(
                "error: {what}: <BaseUnit> must come once, before the <DisplayUnit>s"
            ));
        }
        let mut displays = Vec::new();
        for child in &unit.children {
            if child.name == "BaseUnit" {
                child.only_attributes(
                    &what,
                    &[
                        "kg", "m", "s", "A", "K", "mol", "cd", "rad", "factor", "offset",
                    ],
                )?;
                for (k, v) in &child.attributes {
                    if k == "factor" || k == "offset" {
                        parse_f64(&what, k, v)?;
                    } else {
                        parse_i32(&what, k, v)?;
                    }
                }
            } else {
                child.only_attributes(&what, &["name", "factor", "offset"])?;
                let display = child
                    .attr("name")
                    .ok_or_else(|| format!("error: {what}: a <DisplayUnit> has no name"))?;
                for attr in ["factor", "offset"] {
                    if let Some(v) = child.attr(attr) {
                        parse_f64(&what, attr, v)?;
                    }
                }
                if displays.iter().any(|d| d == display) {
                    return Err(format!("error: {what}: duplicate display unit `{display}`"));
                }
                displays.push(display.to_string());
            }
        }
        if units.insert(name.clone(), displays).is_some() {
            return Err(format!("error: duplicate unit name `{name}`"));
        }
    }
    Ok(units)
}

/// A `SimpleType`: its base type, unit and display unit (enumeration items are kept
/// in [`EnumerationType`]).
struct SimpleType {
    var_type: VarType,
    unit: Option<String>,
    display_unit: Option<String>,
    /// `min` and `max` as written (typed when a variable uses them).
    min: Option<String>,
    max: Option<String>,
}

fn check_unit(
    what: &str,
    units: &HashMap<String, Vec<String>>,
    unit: Option<&str>,
    display_unit: Option<&str>,
) -> Result<(), String> {
    if let Some(unit) = unit {
        let displays = units
            .get(unit)
            .ok_or_else(|| format!("error: {what}: unit `{unit}` is not in UnitDefinitions"))?;
        if let Some(display) = display_unit {
            if !displays.iter().any(|d| d == display) {
                return Err(format!(
                    "error: {what}: display unit `{display}` is not defined for unit `{unit}`"
                ));
            }
        }
    } else if let Some(display) = display_unit {
        return Err(format!(
            "error: {what}: display unit `{display}` without a unit"
        ));
    }
    Ok(())
}

const REAL_ATTRIBUTES: [&str; 8] = [
    "quantity",
    "unit",
    "displayUnit",
    "relativeQuantity",
    "min",
    "max",
    "nominal",
    "unbounded",
];

fn type_definitions(
    root: &Element,
    units: &HashMap<String, Vec<String>>,
) -> Result<(HashMap<String, SimpleType>, Vec<EnumerationType>), String> {
    let mut types = HashMap::new();
    let mut enumerations = Vec::new();
    let Some(defs) = root.child("TypeDefinitions") else {
        return Ok((types, enumerations));
    };
    defs.only_children("TypeDefinitions", &["SimpleType"])?;
    for simple in &defs.children {
        let name = simple
            .attr("name")
            .ok_or("error: a <SimpleType> has no name")?
            .to_string();
        let what = format!("type `{name}`");
        simple.only_attributes(&what, &["name", "description"])?;
        let [elem] = simple.children.as_slice() else {
            return Err(format!("error: {what}: needs exactly one type element"));
        };
        let var_type = var_type_of(&elem.name)
            .ok_or_else(|| format!("error: {what}: <{}> is not an FMI 2.0 type", elem.name))?;
        let (mut unit, mut display_unit) = (None, None);
        match var_type {
            VarType::Real => {
                elem.only_attributes(&what, &REAL_ATTRIBUTES)?;
                unit = elem.attr("unit").map(str::to_string);
                display_unit = elem.attr("displayUnit").map(str::to_string);
                check_unit(&what, units, unit.as_deref(), display_unit.as_deref())?;
            }
            VarType::Integer => elem.only_attributes(&what, &["quantity", "min", "max"])?,
            VarType::Boolean | VarType::String => elem.only_attributes(&what, &[])?,
            VarType::Enumeration => {
                elem.only_attributes(&what, &["quantity", "min", "max"])?;
                elem.only_children(&what, &["Item"])?;
                let mut items: Vec<EnumerationItem> = Vec::new();
                for item in &elem.children {
                    item.only_attributes(&what, &["name", "value", "description"])?;
                    let item_name = item
                        .attr("name")
                        .ok_or_else(|| format!("error: {what}: an <Item> has no name"))?;
                    let value = parse_i32(
                        &what,
                        "value",
                        item.attr("value").ok_or_else(|| {
                            format!("error: {what}: item `{item_name}` has no value")
                        })?,
                    )?;
                    if let Some(other) = items
                        .iter()
                        .find(|i| i.name == item_name || i.value == value)
                    {
                        return Err(format!(
                            "error: {what}: item `{item_name}` = {value} repeats the name or value \
                             of item `{}` = {}",
                            other.name, other.value
                        ));
                    }
                    items.push(EnumerationItem {
                        name: item_name.to_string(),
                        value,
                        description: item.attr("description").map(str::to_string),
                    });
                }
                if items.is_empty() {
                    return Err(format!(
                        "error: {what}: an enumeration needs at least one item"
                    ));
                }
                enumerations.push(EnumerationType {
                    name: name.clone(),
                    description: simple.attr("description").map(str::to_string),
                    items,
                });
            }
        }
        let simple_type = SimpleType {
            var_type,
            unit,
            display_unit,
            min: elem.attr("min").map(str::to_string),
            max: elem.attr("max").map(str::to_string),
        };
        if types.insert(name.clone(), simple_type).is_some() {
            return Err(format!("error: duplicate type name `{name}`"));
        }
    }
    Ok((types, enumerations))
}

/// Default and allowed values of `initial`; `None` when `initial` must not be given.
type InitialRule = Option<(Initial, &'static [Initial])>;

/// The FMI 2.0 table of §2.2.7: whether the combination is allowed, and its
/// [`InitialRule`].
fn initial_rule(
    causality: Causality,
    variability: Variability,
) -> Result<InitialRule, &'static str> {
    use Causality as C;
    use Initial::*;
    use Variability as V;
    match (causality, variability) {
        (C::Parameter | C::CalculatedParameter | C::Input | C::Independent, V::Constant) => {
            Err("a constant must have causality output or local")
        }
        (C::Parameter | C::CalculatedParameter, V::Discrete | V::Continuous) => {
            Err("a parameter must be fixed or tunable")
        }
        (C::Input | C::Output | C::Independent, V::Fixed | V::Tunable) => {
            Err("fixed and tunable are only for parameters, calculated parameters and locals")
        }
        (C::Independent, V::Discrete) => Err("the independent variable must be continuous"),
        (C::Input | C::Independent, _) => Ok(None),
        (C::Output | C::Local, V::Constant) => Ok(Some((Exact, &[Exact]))),
        (C::Parameter, _) => Ok(Some((Exact, &[Exact]))),
        (C::CalculatedParameter, _) | (C::Local, V::Fixed | V::Tunable) => {
            Ok(Some((Calculated, &[Approx, Calculated])))
        }
        (C::Output | C::Local, _) => Ok(Some((Calculated, &[Exact, Approx, Calculated]))),
    }
}

/// Turns an XML name into an upper-case Rust identifier (`J_s` → `J_S`, `Cp` → `CP`).
pub fn constant_name(name: &str) -> String {
    let mut out = String::new();
    let chars: Vec<char> = name.chars().collect();
    for (i, &c) in chars.iter().enumerate() {
        if c.is_ascii_alphanumeric() {
            // camelCase boundary: lower (or digit) followed by upper.
            if c.is_ascii_uppercase()
                && i > 0
                && (chars[i - 1].is_ascii_lowercase() || chars[i - 1].is_ascii_digit())
                && !name.contains('_')
            {
                out.push('_');
            }
            out.push(c.to_ascii_uppercase());
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    out
}

fn scalar_variable(
    index: usize,
    sv: &Element,
    types: &HashMap<String, SimpleType>,
    enumerations: &[EnumerationType],
    units: &HashMap<String, Vec<String>>,
    code_lists: &HashMap<String, Vec<Code>>,
) -> Result<Variable, String> {
    let name = sv
        .attr("name")
        .ok_or_else(|| format!("error: ScalarVariable number {index} has no name"))?
        .to_string();
    let what = format!("variable `{name}`");
    sv.only_attributes(
        &what,
        &[
            "name",
            "valueReference",
            "description",
            "causality",
            "variability",
            "initial",
            "canHandleMultipleSetPerTimeInstant",
        ],
    )?;
    if name.trim().is_empty() {
        return Err(format!(
            "error: ScalarVariable number {index} has an empty name"
        ));
    }
    let value_reference = sv
        .attr("valueReference")
        .ok_or_else(|| format!("error: {what} has no valueReference"))?;
    let value_reference = value_reference.trim().parse::<u32>().map_err(|_| {
        format!(
            "error: {what}: valueReference=\"{value_reference}\" is not an unsigned 32-bit integer"
        )
    })?;
    let description = match sv.attr("description") {
        Some(d) if !d.trim().is_empty() => d.to_string(),
        _ => return Err(format!("error: {what} has no description")),
    };
    let causality = match sv.attr("causality") {
        Some(v) => parse_enum(&what, "causality", v, &Causality::ALL, Causality::name)?,
        None => Causality::Local,
    };
    let variability = match sv.attr("variability") {
        Some(v) => parse_enum(
            &what,
            "variability",
            v,
            &Variability::ALL,
            Variability::name,
        )?,
        None => Variability::Continuous,
    };
    let given_initial = sv
        .attr("initial")
        .map(|v| parse_enum(&what, "initial", v, &Initial::ALL, Initial::name))
        .transpose()?;

    let rule = initial_rule(causality, variability).map_err(|why| {
        format!(
            "error: {what}: causality=\"{}\" with variability=\"{}\" is forbidden by FMI 2.0 ({why})",
            causality.name(),
            variability.name()
        )
    })?;
    let initial = match (rule, given_initial) {
        (None, Some(given)) => {
            return Err(format!(
                "error: {what}: initial=\"{}\" is not allowed with causality=\"{}\"",
                given.name(),
                causality.name()
            ))
        }
        (None, None) => None,
        (Some((default, _)), None) => Some(default),
        (Some((_, allowed)), Some(given)) if allowed.contains(&given) => Some(given),
        (Some((_, allowed)), Some(given)) => {
            let names: Vec<_> = allowed.iter().map(|i| i.name()).collect();
            return Err(format!(
                "error: {what}: initial=\"{}\" is forbidden with causality=\"{}\" and \
                 variability=\"{}\" (allowed: {})",
                given.name(),
                causality.name(),
                variability.name(),
                names.join(", ")
            ));
        }
    };

    let elements: Vec<&Element> = sv
        .children
        .iter()
        .filter(|c| c.name != "Annotations")
        .collect();
    sv.only_children(
        &what,
        &[
            "Real",
            "Integer",
            "Boolean",
            "String",
            "Enumeration",
            "Annotations",
        ],
    )?;
    let [elem] = elements.as_slice() else {
        return Err(format!("error: {what} needs exactly one type element"));
    };
    let var_type = var_type_of(&elem.name)
        .ok_or_else(|| format!("error: {what}: <{}> is not an FMI 2.0 type", elem.name))?;
    match var_type {
        VarType::Real => {
            let mut allowed = REAL_ATTRIBUTES.to_vec();
            allowed.extend(["declaredType", "start", "derivative", "reinit"]);
            elem.only_attributes(&what, &allowed)?;
        }
        VarType::Integer | VarType::Enumeration => {
            elem.only_attributes(&what, &["declaredType", "quantity", "min", "max", "start"])?
        }
        VarType::Boolean | VarType::String => {
            elem.only_attributes(&what, &["declaredType", "start"])?
        }
    }
    if variability == Variability::Continuous && var_type != VarType::Real {
        return Err(format!(
            "error: {what}: only Real variables can be continuous ({} variables are at most \
             discrete)",
            var_type.name()
        ));
    }
    if causality == Causality::Independent && var_type != VarType::Real {
        return Err(format!(
            "error: {what}: the independent variable must be Real"
        ));
    }

    let declared_type = elem.attr("declaredType").map(str::to_string);
    let simple_type = match &declared_type {
        Some(t) => {
            let simple = types
                .get(t)
                .ok_or_else(|| format!("error: {what}: declaredType `{t}` is not defined"))?;
            if simple.var_type != var_type {
                return Err(format!(
                    "error: {what}: declaredType `{t}` is a {} type, the variable is {}",
                    simple.var_type.name(),
                    var_type.name()
                ));
            }
            Some(simple)
        }
        None if var_type == VarType::Enumeration => {
            return Err(format!(
                "error: {what}: an Enumeration variable needs a declaredType"
            ))
        }
        None => None,
    };
    let unit = elem
        .attr("unit")
        .map(str::to_string)
        .or_else(|| simple_type.and_then(|s| s.unit.clone()));
    let display_unit = elem
        .attr("displayUnit")
        .map(str::to_string)
        .or_else(|| simple_type.and_then(|s| s.display_unit.clone()));
    check_unit(&what, units, unit.as_deref(), display_unit.as_deref())?;

    let start = elem
        .attr("start")
        .map(|s| match var_type {
            VarType::Real => parse_f64(&what, "start", s).map(Start::Real),
            VarType::Integer | VarType::Enumeration => {
                parse_i32(&what, "start", s).map(Start::Integer)
            }
            VarType::Boolean => parse_bool(&what, "start", s).map(Start::Boolean),
            VarType::String => Ok(Start::String(s.to_string())),
        })
        .transpose()?;
    let needs_start =
        causality == Causality::Input || matches!(initial, Some(Initial::Exact | Initial::Approx));
    let forbids_start = causality == Causality::Independent || initial == Some(Initial::Calculated);
    match &start {
        None if needs_start => {
            return Err(format!(
                "error: {what}: a start value is required (causality=\"{}\"{})",
                causality.name(),
                initial.map_or(String::new(), |i| format!(", initial=\"{}\"", i.name()))
            ))
        }
        Some(_) if forbids_start => {
            return Err(format!(
                "error: {what}: a start value is forbidden (causality=\"{}\"{})",
                causality.name(),
                initial.map_or(String::new(), |i| format!(", initial=\"{}\"", i.name()))
            ))
        }
        _ => {}
    }
    if let (VarType::Enumeration, Some(Start::Integer(value)), Some(t)) =
        (var_type, &start, &declared_type)
    {
        let enumeration = enumerations
            .iter()
            .find(|e| &e.name == t)
            .ok_or_else(|| format!("error: {what}: declaredType `{t}` is not an enumeration"))?;
        if !enumeration.items.iter().any(|i| i.value == *value) {
            let items: Vec<_> = enumeration
                .items
                .iter()
                .map(|i| format!("{} = {}", i.name, i.value))
                .collect();
            return Err(format!(
                "error: {what}: start=\"{value}\" is not an item of enumeration `{t}` ({})",
                items.join(", ")
            ));
        }
    }
    let bound = |attr: &str| -> Result<Option<Start>, String> {
        let text = elem.attr(attr).or_else(|| match attr {
            "min" => simple_type.and_then(|s| s.min.as_deref()),
            _ => simple_type.and_then(|s| s.max.as_deref()),
        });
        text.map(|t| match var_type {
            VarType::Real => parse_f64(&what, attr, t).map(Start::Real),
            _ => parse_i32(&what, attr, t).map(Start::Integer),
        })
        .transpose()
    };
    let (min, max) = match var_type {
        VarType::Real | VarType::Integer => (bound("min")?, bound("max")?),
        _ => (None, None),
    };
    check_range(&what, &start, &min, &max)?;
    let codes = code_lists.get(&name).cloned().unwrap_or_default();
    check_codes(&what, &codes, var_type, &description, &start, &min, &max)?;
    Ok(Variable {
        index,
        name,
        value_reference,
        description,
        var_type,
        causality,
        variability,
        initial,
        start,
        declared_type,
        unit,
        display_unit,
        min,
        max,
        codes,
    })
}

/// A start value or bound as a number (Reals and Integers only).
fn numeric(value: &Start) -> Option<f64> {
    match value {
        Start::Real(x) => Some(*x),
        Start::Integer(x) => Some(f64::from(*x)),
        _ => None,
    }
}

/// `min <= max` and the start value inside them.
fn check_range(
    what: &str,
    start: &Option<Start>,
    min: &Option<Start>,
    max: &Option<Start>,
) -> Result<(), String> {
    let lo = min.as_ref().and_then(numeric);
    let hi = max.as_ref().and_then(numeric);
    if let (Some(lo), Some(hi)) = (lo, hi) {
        if lo > hi {
            return Err(format!("error: {what}: min = {lo} exceeds max = {hi}"));
        }
    }
    if let Some(x) = start.as_ref().and_then(numeric) {
        if lo.is_some_and(|lo| x < lo) || hi.is_some_and(|hi| x > hi) {
            return Err(format!(
                "error: {what}: start = {x} lies outside [{}, {}]",
                lo.map_or("-inf".to_string(), |v| v.to_string()),
                hi.map_or("inf".to_string(), |v| v.to_string())
            ));
        }
    }
    Ok(())
}

/// The `<Code>` lists of the vendor annotation [`CODES_TOOL`], by variable name:
/// `<VendorAnnotations><Tool name="planetary-gear.codes"><Codes><Parameter name="..">
/// <Code value=".." name=".." description=".."/>…</Parameter>…</Codes></Tool>`
/// (one element inside the Tool, as the FMI 2.0 schema allows). Each code's name and
/// value are unique within its parameter.
fn code_lists(root: &Element) -> Result<HashMap<String, Vec<Code>>, String> {
    let mut lists = HashMap::new();
    let Some(tool) = root.child("VendorAnnotations").and_then(|a| {
        a.children
            .iter()
            .find(|t| t.name == "Tool" && t.attr("name") == Some(CODES_TOOL))
    }) else {
        return Ok(lists);
    };
    let what = format!("the {CODES_TOOL} annotation");
    let [list] = tool.children.as_slice() else {
        return Err(format!("error: {what} holds exactly one <Codes> element"));
    };
    tool.only_children(&what, &["Codes"])?;
    list.only_children(&what, &["Parameter"])?;
    for parameter in &list.children {
        parameter.only_attributes(&what, &["name"])?;
        parameter.only_children(&what, &["Code"])?;
        let name = parameter
            .attr("name")
            .ok_or_else(|| format!("error: {what}: a <Parameter> has no name"))?;
        let what = format!("variable `{name}`");
        let mut codes: Vec<Code> = Vec::new();
        for code in &parameter.children {
            code.only_attributes(&what, &["value", "name", "description"])?;
            let code_name = code
                .attr("name")
                .ok_or_else(|| format!("error: {what}: a <Code> has no name"))?;
            let value = parse_i32(
                &what,
                "value",
                code.attr("value")
                    .ok_or_else(|| format!("error: {what}: code `{code_name}` has no value"))?,
            )?;
            if codes
                .iter()
                .any(|c| c.name == code_name || c.value == value)
            {
                return Err(format!(
                    "error: {what}: code `{code_name}` = {value} repeats a name or value"
                ));
            }
            codes.push(Code {
                value,
                name: code_name.to_string(),
                description: code.attr("description").map(str::to_string),
            });
        }
        if lists.insert(name.to_string(), codes).is_some() {
            return Err(format!("error: {what}: its codes are declared twice"));
        }
    }
    Ok(lists)
}

/// Checks the codes of a coded Integer (see [`Code`]): exactly the values `min..=max`,
/// the start value among them, and each listed as `value = name` in the description.
fn check_codes(
    what: &str,
    codes: &[Code],
    var_type: VarType,
    description: &str,
    start: &Option<Start>,
    min: &Option<Start>,
    max: &Option<Start>,
) -> Result<(), String> {
    if codes.is_empty() {
        return Ok(());
    }
    if var_type != VarType::Integer {
        return Err(format!(
            "error: {what}: named codes ({CODES_TOOL}) are only for Integer variables"
        ));
    }
    if let Some(c) = codes
        .iter()
        .find(|c| !description.contains(&format!("{} = {}", c.value, c.name)))
    {
        return Err(format!(
            "error: {what}: the description must list the code as `{} = {}`",
            c.value, c.name
        ));
    }
    let (Some(Start::Integer(lo)), Some(Start::Integer(hi))) = (min, max) else {
        return Err(format!("error: {what}: a coded Integer needs min and max"));
    };
    let mut values: Vec<i32> = codes.iter().map(|c| c.value).collect();
    values.sort_unstable();
    if values != (*lo..=*hi).collect::<Vec<_>>() {
        return Err(format!(
            "error: {what}: the codes must be exactly the values {lo}..={hi}, got {values:?}"
        ));
    }
    if let Some(Start::Integer(x)) = start {
        if !values.contains(x) {
            return Err(format!("error: {what}: start = {x} is not a code"));
        }
    }
    Ok(())
}

fn model_variables(
    root: &Element,
    types: &HashMap<String, SimpleType>,
    enumerations: &[EnumerationType],
    units: &HashMap<String, Vec<String>>,
) -> Result<Vec<Variable>, String> {
    let code_lists = code_lists(root)?;
    let list = root
        .child("ModelVariables")
        .ok_or("error: <ModelVariables> is missing")?;
    list.only_attributes("<ModelVariables>", &[])?;
    list.only_children("<ModelVariables>", &["ScalarVariable"])?;
    let variables = list
        .children
        .iter()
        .enumerate()
        .map(|(i, sv)| scalar_variable(i + 1, sv, types, enumerations, units, &code_lists))
        .collect::<Result<Vec<_>, _>>()?;
    if let Some(name) = code_lists
        .keys()
        .find(|name| !variables.iter().any(|v| &v.name == *name))
    {
        return Err(format!(
            "error: the {CODES_TOOL} annotation names `{name}`, which is not a variable"
        ));
    }

    let mut names = HashSet::new();
    let mut references: HashMap<(VarType, u32), &str> = HashMap::new();
    let mut constants: HashMap<(VarType, String), &str> = HashMap::new();
    let mut independent: Option<&str> = None;
    for v in &variables {
        unique(&mut names, "variable", &v.name)?;
        if let Some(other) = references.insert((v.var_type.access(), v.value_reference), &v.name) {
            return Err(format!(
                "error: variables `{other}` and `{}` share the {} value reference {}",
                v.name,
                v.var_type.access().name(),
                v.value_reference
            ));
        }
        if let Some(other) = constants.insert((v.var_type, constant_name(&v.name)), &v.name) {
            return Err(format!(
                "error: variables `{other}` and `{}` map to the same Rust constant {}",
                v.name,
                constant_name(&v.name)
            ));
        }
        if v.causality == Causality::Independent {
            if let Some(other) = independent.replace(&v.name) {
                return Err(format!(
                    "error: variables `{other}` and `{}` are both independent (at most one allowed)",
                    v.name
                ));
            }
        }
    }
    Ok(variables)
}

/// Parses `index` and `dependencies` of an `<Unknown>` and checks them.
fn unknown(
    list: &str,
    element: &Element,
    variables: &[Variable],
    known: &dyn Fn(&Variable) -> bool,
) -> Result<usize, String> {
    let what = format!("ModelStructure/{list}");
    element.only_attributes(&what, &["index", "dependencies", "dependenciesKind"])?;
    if element.name != "Unknown" {
        return Err(format!(
            "error: {what}: <{}> is not allowed, only <Unknown>",
            element.name
        ));
    }
    let in_range = |attr: &str, text: &str| -> Result<usize, String> {
        match text.parse::<usize>() {
            Ok(i) if (1..=variables.len()).contains(&i) => Ok(i),
            _ => Err(format!(
                "error: {what}: {attr} `{text}` is not a ScalarVariable index in 1..={}",
                variables.len()
            )),
        }
    };
    let index = in_range(
        "index",
        element
            .attr("index")
            .ok_or_else(|| format!("error: {what}: an <Unknown> has no index"))?,
    )?;
    let name = &variables[index - 1].name;
    let dependencies = element
        .attr("dependencies")
        .map(|deps| {
            deps.split_whitespace()
                .map(|d| in_range("dependency", d))
                .collect::<Result<Vec<_>, _>>()
        })
        .transpose()?;
    if let Some(deps) = &dependencies {
        if deps.windows(2).any(|w| w[0] >= w[1]) {
            return Err(format!(
                "error: {what}: dependencies of `{name}` must be strictly increasing indices"
            ));
        }
        if let Some(&bad) = deps.iter().find(|&&d| !known(&variables[d - 1])) {
            let v = &variables[bad - 1];
            return Err(format!(
                "error: {what}: `{name}` cannot depend on `{}` (index {bad}, causality=\"{}\"): \
                 it is not a known of this list",
                v.name,
                v.causality.name()
            ));
        }
    }
    if let Some(kinds) = element.attr("dependenciesKind") {
        let kinds: Vec<&str> = kinds.split_whitespace().collect();
        let Some(deps) = &dependencies else {
            return Err(format!(
                "error: {what}: `{name}` has dependenciesKind without dependencies"
            ));
        };
        if kinds.len() != deps.len() {
            return Err(format!(
                "error: {what}: `{name}` has {} dependenciesKind for {} dependencies",
                kinds.len(),
                deps.len()
            ));
        }
        if let Some(bad) = kinds
            .iter()
            .find(|k| !["dependent", "constant", "fixed", "tunable", "discrete"].contains(k))
        {
            return Err(format!(
                "error: {what}: `{name}` has an invalid dependenciesKind `{bad}`"
            ));
        }
    }
    Ok(index)
}

fn model_structure(root: &Element, variables: &[Variable]) -> Result<(), String> {
    let structure = root
        .child("ModelStructure")
        .ok_or("error: <ModelStructure> is missing")?;
    structure.only_attributes("<ModelStructure>", &[])?;
    structure.children_in_order(&STRUCTURE_ORDER)?;
    if structure.child("Derivatives").is_some() {
        return Err(
            "error: ModelStructure/Derivatives: this Co-Simulation FMU exposes no states"
                .to_string(),
        );
    }

    // Outputs: exactly the variables with causality output, depending on inputs (the
    // only exposed knowns at a communication point without exposed states).
    let is_input = |v: &Variable| matches!(v.causality, Causality::Input | Causality::Independent);
    let mut listed = Vec::new();
    if let Some(outputs) = structure.child("Outputs") {
        for element in &outputs.children {
            let index = unknown("Outputs", element, variables, &is_input)?;
            let v = &variables[index - 1];
            if v.causality != Causality::Output {
                return Err(format!(
                    "error: ModelStructure/Outputs: index {index} is `{}` with causality=\"{}\", \
                     not an output",
                    v.name,
                    v.causality.name()
                ));
            }
            if listed.contains(&index) {
                return Err(format!(
                    "error: ModelStructure/Outputs lists `{}` (index {index}) twice",
                    v.name
                ));
            }
            listed.push(index);
        }
    }
    if let Some(v) = variables
        .iter()
        .find(|v| v.causality == Causality::Output && !listed.contains(&v.index))
    {
        return Err(format!(
            "error: ModelStructure/Outputs does not list the output `{}` (index {})",
            v.name, v.index
        ));
    }

    // InitialUnknowns: exactly the outputs with initial approx/calculated and the
    // calculated parameters, by increasing index; knowns are inputs, the independent
    // variable and the variables with initial exact.
    let expected: Vec<usize> = variables
        .iter()
        .filter(|v| {
            v.causality == Causality::CalculatedParameter
                || (v.causality == Causality::Output
                    && matches!(v.initial, Some(Initial::Approx | Initial::Calculated)))
        })
        .map(|v| v.index)
        .collect();
    let initial_known = |v: &Variable| is_input(v) || v.initial == Some(Initial::Exact);
    let mut listed = Vec::new();
    if let Some(initial) = structure.child("InitialUnknowns") {
        for element in &initial.children {
            let index = unknown("InitialUnknowns", element, variables, &initial_known)?;
            let v = &variables[index - 1];
            if !expected.contains(&index) {
                return Err(format!(
                    "error: ModelStructure/InitialUnknowns: `{}` (index {index}) is neither an \
                     output with initial approx/calculated nor a calculated parameter",
                    v.name
                ));
            }
            if listed.last().is_some_and(|&last| last >= index) {
                return Err(format!(
                    "error: ModelStructure/InitialUnknowns must be sorted by index without \
                     repetition, but `{}` (index {index}) follows index {}",
                    v.name,
                    listed.last().copied().unwrap_or_default()
                ));
            }
            listed.push(index);
        }
    }
    if let Some(&missing) = expected.iter().find(|i| !listed.contains(i)) {
        return Err(format!(
            "error: ModelStructure/InitialUnknowns does not list `{}` (index {missing})",
            variables[missing - 1].name
        ));
    }
    Ok(())
}

fn log_categories(root: &Element) -> Result<Vec<LogCategory>, String> {
    let Some(list) = root.child("LogCategories") else {
        return Ok(Vec::new());
    };
    list.only_children("LogCategories", &["Category"])?;
    let mut seen = HashSet::new();
    let mut categories = Vec::new();
    for category in &list.children {
        category.only_attributes("LogCategories", &["name", "description"])?;
        let name = category
            .attr("name")
            .ok_or("error: a log <Category> has no name")?;
        unique(&mut seen, "log category", name)?;
        categories.push(LogCategory {
            name: name.to_string(),
            description: category.attr("description").map(str::to_string),
        });
    }
    Ok(categories)
}

fn default_experiment(root: &Element) -> Result<Option<DefaultExperiment>, String> {
    let Some(e) = root.child("DefaultExperiment") else {
        return Ok(None);
    };
    let what = "DefaultExperiment";
    e.only_attributes(what, &["startTime", "stopTime", "tolerance", "stepSize"])?;
    let get = |attr| e.attr(attr).map(|v| parse_f64(what, attr, v)).transpose();
    let experiment = DefaultExperiment {
        start_time: get("startTime")?,
        stop_time: get("stopTime")?,
        tolerance: get("tolerance")?,
        step_size: get("stepSize")?,
    };
    if let (Some(start), Some(stop)) = (experiment.start_time, experiment.stop_time) {
        if stop <= start {
            return Err(format!(
                "error: DefaultExperiment: stopTime {stop} is not after startTime {start}"
            ));
        }
    }
    Ok(Some(experiment))
}

/// The Co-Simulation capability flags and whether the FMI layer provides what each
/// declares: a description may declare `false` for any (a host then does not rely
/// on it), `true` only where it is provided. `needsExecutionTool` is no capability
/// but a need, which no FMU of this layer has.
const CAPABILITIES: [(&str, bool); 9] = [
    ("needsExecutionTool", false),
    ("canHandleVariableCommunicationStepSize", true),
    ("canInterpolateInputs", false),
    ("canRunAsynchronuously", false),
    ("canBeInstantiatedOnlyOncePerProcess", true),
    ("canNotUseMemoryManagementFunctions", true),
    ("canGetAndSetFMUstate", true),
    ("canSerializeFMUstate", true),
    ("providesDirectionalDerivative", false),
];

/// Parses and checks a model description (with the GUID placeholder).
pub fn parse(xml: &str) -> Result<ModelDescription, String> {
    let (root, digest) = parse_tree(xml)?;
    if root.name != "fmiModelDescription" {
        return Err(format!(
            "error: the root element is <{}>, not <fmiModelDescription>",
            root.name
        ));
    }
    root.only_attributes(
        "<fmiModelDescription>",
        &[
            "fmiVersion",
            "modelName",
            "guid",
            "description",
            "author",
            "version",
            "copyright",
            "license",
            "generationTool",
            "generationDateAndTime",
            "variableNamingConvention",
            "numberOfEventIndicators",
        ],
    )?;
    if root.attr("fmiVersion") != Some("2.0") {
        return Err("error: fmiModelDescription: fmiVersion must be \"2.0\"".to_string());
    }
    if root.attr("guid") != Some(GUID_PLACEHOLDER) {
        return Err(format!(
            "error: fmiModelDescription: guid must be the placeholder \"{GUID_PLACEHOLDER}\" \
             (the build computes it)"
        ));
    }
    if let Some(convention) = root.attr("variableNamingConvention") {
        if !["flat", "structured"].contains(&convention) {
            return Err(format!(
                "error: fmiModelDescription: variableNamingConvention=\"{convention}\" is not \
                 flat or structured"
            ));
        }
    }
    if let Some(n) = root.attr("numberOfEventIndicators") {
        parse_i32("fmiModelDescription", "numberOfEventIndicators", n)?;
    }
    let model_name = root
        .attr("modelName")
        .ok_or("error: fmiModelDescription has no modelName")?
        .to_string();
    root.children_in_order(&ROOT_ORDER)?;
    let co_simulation = root
        .child("CoSimulation")
        .ok_or("error: <CoSimulation> is missing")?;
    let model_identifier = co_simulation
        .attr("modelIdentifier")
        .ok_or("error: CoSimulation has no modelIdentifier")?
        .to_string();
    if model_identifier.is_empty()
        || !model_identifier
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_')
        || model_identifier.starts_with(|c: char| c.is_ascii_digit())
    {
        return Err(format!(
            "error: CoSimulation: modelIdentifier `{model_identifier}` is not a C identifier"
        ));
    }
    for (flag, implemented) in CAPABILITIES {
        if let Some(v) = co_simulation.attr(flag) {
            if parse_bool("CoSimulation", flag, v)? && !implemented {
                return Err(format!(
                    "error: CoSimulation: {flag} = \"{v}\", but the FMI layer (fmi2-export) \
                     does not provide it: declare it false or leave it out"
                ));
            }
        }
    }
    if let Some(v) = co_simulation.attr("maxOutputDerivativeOrder") {
        if parse_i32("CoSimulation", "maxOutputDerivativeOrder", v)? != 0 {
            return Err(format!(
                "error: CoSimulation: maxOutputDerivativeOrder = \"{v}\", but the FMI layer \
                 (fmi2-export) provides no output derivatives (fmi2GetRealOutputDerivatives \
                 returns fmi2Error): declare 0 or leave it out"
            ));
        }
    }

    let units = units(&root)?;
    let (types, enumerations) = type_definitions(&root, &units)?;
    let variables = model_variables(&root, &types, &enumerations, &units)?;
    if let Some(v) = variables.iter().find(|v| types.contains_key(&v.name)) {
        return Err(format!(
            "error: variable `{}` has the name of a SimpleType (forbidden by FMI 2.0)",
            v.name
        ));
    }
    model_structure(&root, &variables)?;
    Ok(ModelDescription {
        model_name,
        version: root.attr("version").map(str::to_string),
        model_identifier,
        variables,
        enumerations,
        log_categories: log_categories(&root)?,
        default_experiment: default_experiment(&root)?,
        guid: guid_from_digest(&digest),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table of FMI 2.0.4 §2.2.7, written out as the standard prints it: per
    /// variability (rows) and causality (columns parameter, calculatedParameter,
    /// input, output, local, independent: the order of `Causality::ALL`) the case of
    /// `initial`, `-` where the
    /// combination is forbidden. A: exact only; B: approx or calculated (default
    /// calculated); C: exact, approx or calculated (default calculated); D and E: no
    /// `initial`.
    const TABLE: [(Variability, [char; 6]); 5] = [
        (Variability::Constant, ['-', '-', '-', 'A', 'A', '-']),
        (Variability::Fixed, ['A', 'B', '-', '-', 'B', '-']),
        (Variability::Tunable, ['A', 'B', '-', '-', 'B', '-']),
        (Variability::Discrete, ['-', '-', 'D', 'C', 'C', '-']),
        (Variability::Continuous, ['-', '-', 'D', 'C', 'C', 'E']),
    ];
    #[test]
    fn initial_rules_are_the_standards_table() {
        use Initial::*;
        for (variability, row) in TABLE {
            for (causality, case) in Causality::ALL.into_iter().zip(row) {
                let rule = initial_rule(causality, variability);
                let expected: Option<InitialRule> = match case {
                    '-' => None,
                    'A' => Some(Some((Exact, &[Exact]))),
                    'B' => Some(Some((Calculated, &[Approx, Calculated]))),
                    'C' => Some(Some((Calculated, &[Exact, Approx, Calculated]))),
                    _ => Some(None),
                };
                let cell = format!("{} × {}", causality.name(), variability.name());
                match expected {
                    None => assert!(rule.is_err(), "{cell}: allowed, {rule:?}"),
                    Some(expected) => {
                        let rule = rule.unwrap_or_else(|e| panic!("{cell}: refused ({e})"));
                        let sorted = |r: InitialRule| {
                            r.map(|(d, allowed)| {
                                let mut a = allowed.to_vec();
                                a.sort_by_key(|i| i.name());
                                (d, a)
                            })
                        };
                        assert_eq!(sorted(rule), sorted(expected), "{cell}");
                    }
                }
            }
        }
    }
}
