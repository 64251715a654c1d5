//! Pieces of an FMU's documentation page generated from its variable table.

use std::fmt::Write as _;

use crate::variables::{allowed, declared_range, Causality, Start, VariableInfo};

/// `text` with the HTML special characters escaped.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

/// A plain style sheet for the page.
pub const STYLE: &str = "body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;\
max-width:72rem;margin:2rem auto;padding:0 1rem;color:#222;line-height:1.45}\
h1{font-size:1.7rem;margin-bottom:.2rem}h2{margin-top:2rem;border-bottom:1px solid #ccc}\
.meta{color:#666}table{border-collapse:collapse;margin:.5rem 0 1rem;font-size:.9rem}\
th,td{border:1px solid #ccc;padding:.25rem .5rem;text-align:left;vertical-align:top}\
th{background:#f2f2f2}tr:nth-child(even) td{background:#fafafa}\
code,pre{font-family:ui-monospace,Menlo,Consolas,monospace}\
pre{background:#f6f6f6;padding:.75rem;overflow-x:auto;font-size:.85rem}";

/// The start value as shown in the documentation (codes with their name).
fn start_text(v: &VariableInfo) -> String {
    match v.start {
        None => String::new(),
        Some(Start::Real(x)) => format!("{x}"),
        Some(Start::Integer(x)) => {
            let name = v
                .codes
                .iter()
                .find(|c| c.value == x)
                .map(|c| format!(" ({})", c.name))
                .unwrap_or_default();
            format!("{x}{name}")
        }
        Some(Start::Boolean(x)) => format!("{x}"),
        Some(Start::String(x)) => format!("\"{x}\""),
    }
}

/// The type column: the FMI type, with the declared type if there is one.
fn type_text(v: &VariableInfo) -> String {
    match v.declared_type {
        Some(declared) => format!("{} ({declared})", v.var_type.name()),
        None => v.var_type.name().to_string(),
    }
}

/// The declared range as shown in the documentation (empty where none is declared).
fn range_text(v: &VariableInfo) -> String {
    match declared_range(v) {
        (None, None) => String::new(),
        _ => allowed(v),
    }
}

/// A table of the named codes of the coded Integer parameter `name` of `variables`
/// (nothing if there is no such variable).
pub fn codes_table(html: &mut String, variables: &[VariableInfo], name: &str) {
    let Some(v) = variables.iter().find(|v| v.name == name) else {
        return;
    };
    html.push_str("<table>\n<tr><th>value</th><th>name</th><th>description</th></tr>\n");
    for code in v.codes {
        let _ = writeln!(
            html,
            "<tr><td>{}</td><td><code>{}</code></td><td>{}</td></tr>",
            code.value,
            escape(code.name),
            escape(code.description.unwrap_or(""))
        );
    }
    html.push_str("</table>\n");
}

/// The section "Variables": one table per causality (parameters, inputs, outputs,
/// calculated parameters), in declaration order.
pub fn variable_tables(html: &mut String, variables: &[VariableInfo]) {
    html.push_str("<h2>Variables</h2>\n");
    for (title, causality) in [
        ("Parameters", Causality::Parameter),
        ("Inputs", Causality::Input),
        ("Outputs", Causality::Output),
        ("Calculated parameters", Causality::CalculatedParameter),
    ] {
        let listed: Vec<&VariableInfo> = variables
            .iter()
            .filter(|v| v.causality == causality)
            .collect();
        if listed.is_empty() {
            continue;
        }
        let _ = write!(
            html,
            "<h3>{title}</h3>\n<table>\n<tr><th>name</th><th>causality</th>\
             <th>variability</th><th>type</th><th>start</th><th>allowed</th>\
             <th>unit</th><th>description</th></tr>\n"
        );
        for v in listed {
            let _ = writeln!(
                html,
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>\
                 <td>{}</td><td>{}</td><td>{}</td></tr>",
                escape(v.name),
                v.causality.name(),
                v.variability.name(),
                escape(&type_text(v)),
                escape(&start_text(v)),
                escape(&range_text(v)),
                escape(v.unit.unwrap_or("")),
                escape(v.description)
            );
        }
        html.push_str("</table>\n");
    }
}

#[cfg(test)]
mod tests {
    use super::escape;

    #[test]
    fn escape_escapes_markup() {
        assert_eq!(escape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
    }
}
