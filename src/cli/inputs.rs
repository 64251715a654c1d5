//! Input signals of `reference --inputs`, applied as fmpy applies an input table.
//!
//! File: CSV with a header `time,<input>,…` naming any of the FMU's Real inputs
//! (`T_in`, `omega_in`, `v_wind`, `T_gen`, `omega_rotor`, `T_em`), separated by `,`
//! or `;` (decimal points in either case); header fields may carry their unit
//! (`time [s]`, `T_in [N.m]`, the convention of [`super::columns`]), which must then
//! be the FMU's unit, and may be quoted (as fmpy's `write_csv` writes them). Times
//! must not decrease; a time given twice is a step (an "event" in fmpy). A UTF-8
//! byte-order mark at the start of the file (as spreadsheet programs write one) is
//! ignored.
//!
//! Values: before each communication step from `t` the inputs are set to the table
//! at `t`, computed exactly as `fmpy.simulation.Input.interpolate(t,
//! after_event=True)` does: the first row's values up to its time, the last row's
//! values from its time on, at a step time the values after the step, and linear
//! interpolation `w0·v0 + w1·v1`, `w0 = (t1 − t)/(t1 − t0)`, `w1 = 1 − w0` in
//! between. Times are compared as fmpy compares them ([`isclose`], relative 1e-9).
//! fmpy adds a communication point at a step that falls between two regular ones;
//! `reference` keeps its regular points, so it refuses such a step
//! ([`InputSignals::check`]).

use crate::fmu::variables::{Causality, Phase, ValueStore, VariableInfo, VariableType, Variables};
use crate::model::LoadSource;

use super::columns::split;
use super::params::variable;
use super::BoxError;

/// `math.isclose(a, b)` with Python's defaults (relative 1e-9, no absolute part),
/// which fmpy uses for times.
pub fn isclose(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// The FMU inputs a load source acts on after the start (`coupled` reads `omega_in`
/// only at the start, as the initial carrier speed, and `shaft_coupled` reads
/// `omega_in` and `T_in` only at the start, as the initial speed and shaft torque;
/// see [`InputSignals::check`]).
pub fn used_inputs(source: LoadSource) -> &'static [&'static str] {
    match source {
        LoadSource::WeibullWind | LoadSource::Cyclic => &[],
        LoadSource::WindInput => &["v_wind"],
        LoadSource::TorqueInput => &["T_in"],
        LoadSource::SpeedInput => &["omega_in"],
        LoadSource::TorqueSpeedInput => &["T_in", "omega_in"],
        LoadSource::Coupled => &["T_in", "T_gen", "omega_in"],
        LoadSource::ShaftCoupled => &["omega_rotor", "T_em"],
    }
}

/// Whether `v` is one of the FMU's Real inputs, the columns an input table may have.
fn is_real_input(v: &VariableInfo) -> bool {
    v.causality == Causality::Input && v.var_type == VariableType::Real
}

/// An input table read from a CSV file.
#[derive(Debug)]
pub struct InputSignals {
    columns: Vec<&'static VariableInfo>,
    /// Row times, not decreasing.
    times: Vec<f64>,
    /// One row of values per time, one value per column.
    rows: Vec<Vec<f64>>,
}

impl InputSignals {
    /// Parses the text of an inputs file.
    pub fn parse(text: &str) -> Result<InputSignals, BoxError> {
        // A byte-order mark (as spreadsheet programs write UTF-8) is no part of the
        // header.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines.next().ok_or("the inputs file is empty")?;
        let separator = if header.contains(',') {
            ','
        } else if header.contains(';') {
            ';'
        } else {
            ','
        };
        let fields: Vec<(&str, Option<&str>)> = header.split(separator).map(split).collect();
        match fields[0] {
            ("time", None | Some("s")) if fields.len() == 1 => {
                return Err(
                    "inputs file: the header has only `time`; it sets no input: add \
                     the input columns, separated by `,` or `;`"
                        .into(),
                )
            }
            ("time", None | Some("s")) => {}
            ("time", Some(unit)) => {
                return Err(
                    format!("inputs file: the time column is in {unit}; give it in s").into(),
                )
            }
            _ if fields.len() == 1 => {
                return Err(format!(
                    "inputs file: the header `{}` is one column; it must be `time` and \
                     input names, separated by `,` or `;`",
                    header.trim()
                )
                .into())
            }
            (name, _) => {
                return Err(
                    format!("inputs file: the first column must be `time`, not `{name}`").into(),
                )
            }
        }
        let mut columns: Vec<&'static VariableInfo> = Vec::new();
        for &(name, unit) in &fields[1..] {
            let v = variable(name).ok().filter(|v| is_real_input(v));
            let Some(v) = v else {
                let inputs: Vec<&str> = <Variables as ValueStore>::variables()
                    .iter()
                    .filter(|v| is_real_input(v))
                    .map(|v| v.name)
                    .collect();
                return Err(format!(
                    "inputs file: `{name}` is not an input of the FMU (inputs: {})",
                    inputs.join(", ")
                )
                .into());
            };
            if let (Some(unit), Some(declared)) = (unit, v.unit) {
                if unit != declared {
                    return Err(format!(
                        "inputs file: column `{name} [{unit}]`: {name} is in {declared}; \
                         give its values in {declared}"
                    )
                    .into());
                }
            }
            if columns.iter().any(|c| c.name == name) {
                return Err(format!("inputs file: column `{name}` appears twice").into());
            }
            columns.push(v);
        }
        let mut times: Vec<f64> = Vec::new();
        let mut rows = Vec::new();
        for (i, line) in lines {
            let line_no = i + 1;
            let texts: Vec<&str> = line.split(separator).map(str::trim).collect();
            if texts.len() != fields.len() {
                return Err(format!(
                    "inputs file, line {line_no}: {} fields, the header has {}",
                    texts.len(),
                    fields.len()
                )
                .into());
            }
            let mut values = Vec::with_capacity(texts.len());
            for (text, (name, _)) in texts.iter().zip(&fields) {
                let x: f64 = text.parse().map_err(|_| {
                    let hint = if text.contains(',') {
                        " (use a decimal point, not a comma)"
                    } else {
                        ""
                    };
                    format!("inputs file, line {line_no}, column {name}: `{text}` is not a number{hint}")
                })?;
                if !x.is_finite() {
                    return Err(format!(
                        "inputs file, line {line_no}, column {name}: {x} is not finite"
                    )
                    .into());
                }
                values.push(x);
            }
            let time = values.remove(0);
            if times.last().is_some_and(|&last| time < last) {
                return Err(format!(
                    "inputs file, line {line_no}: time {time} is before the previous row's"
                )
                .into());
            }
            times.push(time);
            rows.push(values);
        }
        if rows.is_empty() {
            return Err("the inputs file has a header but no rows".into());
        }
        Ok(InputSignals {
            columns,
            times,
            rows,
        })
    }

    /// The column names, in file order.
    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.columns.iter().map(|c| c.name)
    }

    /// The values of the columns at `time` (see the module docs).
    pub fn values_at(&self, time: f64) -> Vec<f64> {
        let t = &self.times;
        let n = t.len();
        let i0 = t.partition_point(|&x| x < time);
        if n < 2 || i0 == 0 {
            return self.rows[0].clone();
        }
        if i0 == n {
            return self.rows[n - 1].clone();
        }
        if isclose(time, t[i0]) && i0 < n - 1 && isclose(t[i0], t[i0 + 1]) {
            let mut i = i0;
            while i < n - 1 && isclose(t[i], t[i + 1]) {
                i += 1;
            }
            return self.rows[i].clone();
        }
        let (t0, t1) = (t[i0 - 1], t[i0]);
        let w0 = (t1 - time) / (t1 - t0);
        let w1 = 1.0 - w0;
        self.rows[i0 - 1]
            .iter()
            .zip(&self.rows[i0])
            .map(|(v0, v1)| w0 * v0 + w1 * v1)
            .collect()
    }

    /// Sets the inputs to their values at `time`.
    pub fn apply(
        &self,
        time: f64,
        variables: &mut Variables,
        phase: Phase,
    ) -> Result<(), BoxError> {
        for (v, x) in self.columns.iter().zip(self.values_at(time)) {
            variables.set_real(v.value_reference, x, phase)?;
        }
        Ok(())
    }

    /// Checks the table against a run of `source` to `stop` at the regular
    /// communication points `points`: refuses a source that takes no input and a step
    /// between two points; returns warnings for columns the source ignores and for
    /// times outside the table.
    pub fn check(
        &self,
        source: LoadSource,
        stop: f64,
        points: impl Iterator<Item = f64> + Clone,
    ) -> Result<Vec<String>, BoxError> {
        let used = used_inputs(source);
        if used.is_empty() {
            return Err(format!(
                "--inputs: load source {} takes no inputs; choose one that does \
                 (--source wind_input, torque_input, speed_input, torque_speed_input, \
                 coupled or shaft_coupled)",
                source.name()
            )
            .into());
        }
        let mut warnings = Vec::new();
        for (c, name) in self.names().enumerate() {
            if !used.contains(&name) {
                warnings.push(format!(
                    "--inputs: column {name} is ignored by load source {} (it reads {})",
                    source.name(),
                    used.join(", ")
                ));
            } else if source == LoadSource::Coupled
                && name == "omega_in"
                && self.rows.iter().any(|r| r[c] != self.rows[0][c])
            {
                warnings.push(
                    "--inputs: load source coupled reads omega_in only at the start (the \
                     initial carrier speed); its later values are ignored"
                        .to_string(),
                );
            }
        }
        for w in self.times.windows(2) {
            let event = w[1];
            if isclose(w[0], event)
                && event > 0.0
                && event < stop
                && !isclose(event, stop)
                && !points
                    .clone()
                    .take_while(|&p| p < event || isclose(p, event))
                    .any(|p| isclose(p, event))
            {
                return Err(format!(
                    "--inputs: the step at t = {event} s is not a communication point \
                     (multiples of --step); fmpy would add one there, reference does not: \
                     put the step on a communication point"
                )
                .into());
            }
        }
        let (first, last) = (self.times[0], self.times[self.times.len() - 1]);
        if first > 0.0 {
            warnings.push(format!(
                "--inputs: the file starts at t = {first} s; its first values are held \
                 before"
            ));
        }
        if last < stop && !isclose(last, stop) {
            warnings.push(format!(
                "--inputs: the file ends at t = {last} s, before the stop time {stop} s; \
                 its last values are held from there on"
            ));
        }
        Ok(warnings)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::LoadInputs;
    use crate::model::Params;
    use crate::simulation::{Simulation, SolverSettings};

    #[test]
    fn values_are_interpolated_linearly_and_held_outside_the_table() {
        let s = InputSignals::parse("time,T_in,v_wind\n1,10,5\n3,30,9\n").unwrap();
        assert_eq!(s.values_at(0.0), [10.0, 5.0]);
        assert_eq!(s.values_at(1.0), [10.0, 5.0]);
        assert_eq!(s.values_at(2.0), [20.0, 7.0]);
        assert_eq!(s.values_at(2.5), [25.0, 8.0]);
        assert_eq!(s.values_at(3.0), [30.0, 9.0]);
        assert_eq!(s.values_at(7.0), [30.0, 9.0]);
    }

    #[test]
    fn a_repeated_time_is_a_step_taken_at_that_time() {
        let s = InputSignals::parse("time,T_in\n0,1\n1,1\n1,5\n2,5\n").unwrap();
        assert_eq!(s.values_at(0.5), [1.0]);
        assert_eq!(s.values_at(1.0), [5.0]);
        assert_eq!(s.values_at(1.5), [5.0]);
    }

    #[test]
    fn units_quotes_and_semicolons_are_read() {
        let s = InputSignals::parse("\"time [s]\";\"T_in [N.m]\"\n0;1.5\n1;2.5\n").unwrap();
        assert_eq!(s.names().collect::<Vec<_>>(), ["T_in"]);
        assert_eq!(s.values_at(0.5), [2.0]);
    }

    #[test]
    fn malformed_files_are_refused_with_the_reason() {
        let message = |text: &str| InputSignals::parse(text).unwrap_err().to_string();
        assert!(message("t,v_wind\n0,1\n").contains("first column must be `time`"));
        assert!(message("time,k_sp\n0,1\n").contains("not an input"));
        assert!(message("time,T_in [kN.m]\n0,1\n").contains("T_in is in N.m"));
        assert!(message("time [ms],T_in\n0,1\n").contains("give it in s"));
        assert!(message("time,v_wind\n1,1\n0,2\n").contains("before the previous"));
        assert!(message("time,v_wind\n0\n").contains("1 fields"));
        assert!(message("time;v_wind\n0;1,5\n").contains("decimal point"));
        assert!(message("time\tv_wind\n0\t1\n").contains("separated by `,` or `;`"));
        assert!(message("time,v_wind\n").contains("no rows"));
        assert!(message("time\n0\n1\n").contains("only `time`; it sets no input"));
    }

    #[test]
    fn checks_against_the_run() {
        let s = InputSignals::parse("time,T_in,v_wind\n0,1,1\n0.5,2,2\n").unwrap();
        let points = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6];
        let e = s
            .check(LoadSource::Cyclic, 0.6, points.iter().copied())
            .unwrap_err();
        assert!(e.to_string().contains("takes no inputs"), "{e}");
        let w = s
            .check(LoadSource::TorqueInput, 0.6, points.iter().copied())
            .unwrap();
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(w[0].contains("v_wind is ignored"), "{w:?}");
        assert!(w[1].contains("ends at t = 0.5 s"), "{w:?}");
        let step = InputSignals::parse("time,T_in\n0,1\n0.25,1\n0.25,2\n1,2\n").unwrap();
        let e = step
            .check(LoadSource::TorqueInput, 0.6, points.iter().copied())
            .unwrap_err();
        assert!(e.to_string().contains("t = 0.25 s"), "{e}");
        let on_grid = InputSignals::parse("time,T_in\n0,1\n0.3,1\n0.3,2\n1,2\n").unwrap();
        assert!(on_grid
            .check(LoadSource::TorqueInput, 0.6, points.iter().copied())
            .unwrap()
            .is_empty());
    }

    /// Outputs after 20 ms of `source` with `inputs` changed after the start.
    fn run(source: LoadSource, change: Option<&str>) -> Vec<f64> {
        let params = Params {
            load_source: source,
            ..Params::default()
        };
        let start = LoadInputs::default();
        let mut sim = Simulation::new(params, SolverSettings::default(), start, 0.0).unwrap();
        let mut inputs = start;
        match change {
            Some("T_in") => inputs.t_in *= 0.8,
            Some("omega_in") => inputs.omega_in *= 0.8,
            Some("v_wind") => inputs.v_wind = 7.0,
            Some("T_gen") => inputs.t_gen *= 0.8,
            Some("omega_rotor") => inputs.omega_rotor *= 1.01,
            Some("T_em") => inputs.t_em *= 0.9,
            _ => {}
        }
        sim.set_inputs(inputs);
        sim.advance_to(0.02).unwrap();
        let o = sim.outputs();
        vec![o.t_c, o.t_s, o.omega_c, o.f_sp[0], o.v]
    }

    #[test]
    fn used_inputs_are_those_that_change_the_motion() {
        for source in LoadSource::ALL {
            let base = run(source, None);
            for name in ["T_in", "omega_in", "v_wind", "T_gen", "omega_rotor", "T_em"] {
                let changed = run(source, Some(name)) != base;
                // coupled reads omega_in only at the start (not changed here).
                let expected = used_inputs(source).contains(&name)
                    && !(source == LoadSource::Coupled && name == "omega_in");
                assert_eq!(changed, expected, "{} {name}", source.name());
            }
        }
    }
}
