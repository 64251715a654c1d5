//! The column convention of every CSV file the command line writes.
//!
//! - Every header field is `name [unit]`: the name first, one space, the SI unit in
//!   square brackets (`F_sp1 [N]`, `T_c [N.m]`, `omega_c [rad/s]`); dimensionless
//!   quantities, counts and indices have the unit `1`; text columns (a motion class)
//!   carry no unit.
//! - Where a column is an FMU variable, the name is the FMU's name (which is fmpy's
//!   result name) and the unit the model description's unit, so a column of our CSV
//!   and of an fmpy result are found by the same name.
//! - A file with a time axis starts with `time [s]` (fmpy's `time`).
//! - Values are SI, never scaled (the plots may show kN or rpm; the files do not).
//!
//! [`split`] reads such a field back (and a bare name), for input files.

use crate::fmu::variables::{Causality, VariableInfo, Variables, VARIABLES};
use crate::model::Outputs;

/// The time column.
pub const TIME: &str = "time [s]";

/// `name [unit]`.
pub fn column(name: &str, unit: &str) -> String {
    format!("{name} [{unit}]")
}

/// The column of an FMU variable: its name and its model-description unit (`1` when
/// it declares none).
pub fn fmu_column(v: &VariableInfo) -> String {
    column(v.name, v.unit.unwrap_or("1"))
}

/// The FMU's outputs, in the order of the model description.
pub fn fmu_outputs() -> impl Iterator<Item = &'static VariableInfo> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
}

/// `time [s]` and every FMU output, in the order of the model description: the
/// header of every time history the command line writes.
pub fn output_header() -> Vec<String> {
    std::iter::once(TIME.to_string())
        .chain(fmu_outputs().map(fmu_column))
        .collect()
}

/// The time `t` and the values of every FMU output in `outputs` (the columns of
/// [`output_header`]), as `fmi2GetReal` reads them, into `row`.
pub fn output_row(t: f64, outputs: &Outputs, row: &mut Vec<f64>) {
    let variables = Variables::default();
    row.clear();
    row.push(t);
    row.extend(fmu_outputs().map(|v| {
        variables
            .get_real_with(v.value_reference, Some(outputs), None)
            .expect("every output is mapped")
    }));
}

/// A header field `name [unit]` (or a bare `name`, or either in double quotes) as
/// its name and unit.
pub fn split(field: &str) -> (&str, Option<&str>) {
    let field = field.trim();
    let field = field
        .strip_prefix('"')
        .and_then(|f| f.strip_suffix('"'))
        .unwrap_or(field)
        .trim();
    match field.strip_suffix(']').and_then(|f| f.rsplit_once('[')) {
        Some((name, unit)) => (name.trim(), Some(unit.trim())),
        None => (field, None),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmu_columns_carry_the_model_description_units() {
        let header = output_header();
        assert_eq!(header[0], "time [s]");
        assert!(header.contains(&"F_sp1 [N]".to_string()));
        assert!(header.contains(&"T_c [N.m]".to_string()));
        assert!(header.contains(&"omega_c [rad/s]".to_string()));
        assert!(header.contains(&"x_rp3 [m]".to_string()));
        assert_eq!(header.len(), 1 + fmu_outputs().count());
    }

    #[test]
    fn fields_split_into_name_and_unit() {
        assert_eq!(split("T_in [N.m]"), ("T_in", Some("N.m")));
        assert_eq!(split(" time[s] "), ("time", Some("s")));
        assert_eq!(split("\"v_wind\""), ("v_wind", None));
        assert_eq!(split("\"time [s]\""), ("time", Some("s")));
        assert_eq!(split("omega_in"), ("omega_in", None));
    }
}
