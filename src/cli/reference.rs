//! `planetary-gear reference`: the native core ([`Simulation`], no FMI) driven exactly
//! as an FMI host drives the FMU, for bit-for-bit comparisons with FMI hosts.
//!
//! What the FMU does, and so what this does:
//! - variables start at the model description's start values; `--source` and `--set`
//!   go through [`Variables::set_integer`] / [`Variables::set_real`] and the generated
//!   [`VARIABLES`] table (no second table of names), as `fmi2SetXxx` before
//!   initialisation would;
//! - the inputs that apply at the start time are set before the simulation is built
//!   (a host sets them during initialisation mode; `fmi2ExitInitializationMode` builds
//!   the simulation in the quasi-static equilibrium of the initial load);
//! - communication points are those of the FMU's clock ([`communication_points`]):
//!   `t_k = start + k·H` rounded once (the FMU sums the step sizes exactly), the last
//!   one clamped to the stop time as `fmi2DoStep` clamps a step that ends within its
//!   time tolerance of the stop time. A host that steps by a constant `H` gets these
//!   points, and so does one that computes its points as `k·H` and passes
//!   `t_{k+1} − t_k` (fmpy does): for `k ≥ 1` those differences are exact (Sterbenz),
//!   so their sum is `k·H` rounded once;
//! - before each step the inputs that apply at `t_k` are passed to the core, which
//!   then advances to `t_{k+1}`; the outputs are read as `fmi2GetReal` reads them.
//!
//! Inputs file (`--inputs`): CSV with a header `time,<input>,…` naming any of the
//! FMU's inputs (`T_in`, `omega_in`, `v_wind`, `T_gen`). Inputs are piecewise constant:
//! the step starting at `t_k` uses the last row whose time is at or before `t_k` (the
//! row at `t_k` itself when there is one); before the first row the start values hold.
//!
//! Output (`--out`): `time` and every output of the FMU (in the order of the model
//! description) at every communication point, the start time included, with
//! shortest round-trip numbers (bit-exact when parsed back).

use std::fs;
use std::path::PathBuf;

use crate::analysis::csv::CsvWriter;
use crate::fmi::instance::{same_time, Clock};
use crate::fmi::variables::{Causality, Phase, VariableInfo, VariableType, Variables, VARIABLES};
use crate::simulation::Simulation;

use super::params::{set_by_name, variable};
use super::BoxError;

/// Command-line arguments of `reference`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Load source: an item name of the enumeration LoadSource (weibull_wind,
    /// wind_input, torque_input, speed_input, torque_speed_input, cyclic, coupled) or
    /// its value 1..7 [default: the start value, weibull_wind].
    #[arg(long, value_name = "NAME")]
    pub source: Option<String>,
    /// Stop time [s] (the start time is 0).
    #[arg(long, value_name = "T")]
    pub stop: f64,
    /// Communication step size H [s].
    #[arg(long, value_name = "H")]
    pub step: f64,
    /// Set an FMU parameter or input by name before initialisation (repeatable);
    /// enumerations take an item name or value.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// CSV of input signals: columns time and any of T_in, omega_in, v_wind, T_gen.
    #[arg(long, value_name = "FILE.csv")]
    pub inputs: Option<PathBuf>,
    /// Where to write the outputs (CSV).
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
}

/// The communication points after `start` of a host that steps by `step` up to
/// `stop`: the FMU's own clock ([`Clock`], the exact sum of the step sizes rounded
/// once, i.e. `start + k·step`), the last point clamped to `stop` when it is within
/// the FMU's time tolerance of `stop` ([`same_time`]) or beyond it, as
/// `fmi2DoStep` ends such a step at the stop time.
pub fn communication_points(start: f64, step: f64, stop: f64) -> impl Iterator<Item = f64> {
    let mut clock = Clock::at(start);
    std::iter::from_fn(move || {
        let now = clock.now();
        if now >= stop || same_time(now, stop) {
            return None;
        }
        let next = clock.after(step);
        clock = if next.now() > stop || same_time(next.now(), stop) {
            Clock::at(stop)
        } else {
            next
        };
        Some(clock.now())
    })
}

/// Piecewise-constant input signals read from a CSV file.
#[derive(Debug, Default)]
pub struct InputSignals {
    columns: Vec<&'static VariableInfo>,
    /// Rows by increasing time: the time and one value per column.
    rows: Vec<(f64, Vec<f64>)>,
    /// Rows already reached by [`InputSignals::apply`].
    next: usize,
}

impl InputSignals {
    /// Parses `time,<input>,…` CSV text.
    pub fn parse(text: &str) -> Result<InputSignals, BoxError> {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = lines.next().ok_or("the inputs file is empty")?;
        let mut names = header.split(',').map(str::trim);
        if names.next() != Some("time") {
            return Err("the first column of the inputs file must be `time`".into());
        }
        let columns = names
            .map(|name| {
                let v = variable(name)?;
                if v.causality != Causality::Input || v.var_type != VariableType::Real {
                    return Err(format!("`{name}` is not a Real input of the FMU").into());
                }
                Ok(v)
            })
            .collect::<Result<Vec<_>, BoxError>>()?;
        let mut rows: Vec<(f64, Vec<f64>)> = Vec::new();
        for (i, line) in lines.enumerate() {
            let row = i + 2;
            let values = line
                .split(',')
                .map(|f| f.trim().parse::<f64>())
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| format!("inputs file, line {row}: {e}"))?;
            if values.len() != columns.len() + 1 {
                return Err(format!(
                    "inputs file, line {row}: {} fields, the header has {}",
                    values.len(),
                    columns.len() + 1
                )
                .into());
            }
            let time = values[0];
            if !time.is_finite() {
                return Err(format!("inputs file, line {row}: time {time} is not finite").into());
            }
            if rows.last().is_some_and(|(last, _)| time <= *last) {
                return Err(
                    format!("inputs file, line {row}: times must increase ({time})").into(),
                );
            }
            rows.push((time, values[1..].to_vec()));
        }
        Ok(InputSignals {
            columns,
            rows,
            next: 0,
        })
    }

    /// Sets the inputs that apply from `t` on (calls must come with increasing `t`).
    pub fn apply(
        &mut self,
        t: f64,
        variables: &mut Variables,
        phase: Phase,
    ) -> Result<(), BoxError> {
        let mut current = None;
        while let Some((time, values)) = self.rows.get(self.next) {
            if !(*time <= t || same_time(*time, t)) {
                break;
            }
            current = Some(values);
            self.next += 1;
        }
        for (v, &x) in self.columns.iter().zip(current.into_iter().flatten()) {
            variables.set_real(v.value_reference, x, phase)?;
        }
        Ok(())
    }
}

/// The FMU's outputs, in the order of the model description.
pub fn outputs() -> impl Iterator<Item = &'static VariableInfo> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
}

/// Runs the core from 0 to `stop` with communication step `step`, calling `record`
/// with the time and the outputs (in the order of [`outputs`]) at every communication
/// point.
pub fn simulate(
    mut variables: Variables,
    mut inputs: InputSignals,
    stop: f64,
    step: f64,
    mut record: impl FnMut(f64, &[f64]) -> Result<(), BoxError>,
) -> Result<(), BoxError> {
    if !(step.is_finite() && step > 0.0) {
        return Err(format!("the step size must be > 0, not {step}").into());
    }
    if !(stop.is_finite() && stop >= 0.0) {
        return Err(format!("the stop time must be ≥ 0, not {stop}").into());
    }
    let start = 0.0;
    inputs.apply(start, &mut variables, Phase::Initialization)?;
    let mut simulation = Simulation::new(
        variables.params.clone(),
        variables.settings,
        variables.inputs,
        start,
    )?;
    let vrs: Vec<u32> = outputs().map(|v| v.value_reference).collect();
    let mut row = vec![0.0; vrs.len()];
    let read = |variables: &Variables, simulation: &Simulation, row: &mut [f64]| {
        let outputs = simulation.outputs();
        let derived = simulation.model().derived();
        for (slot, &vr) in row.iter_mut().zip(&vrs) {
            *slot = variables.get_real(vr, Some(&outputs), Some(derived))?;
        }
        Ok::<(), BoxError>(())
    };
    read(&variables, &simulation, &mut row)?;
    record(start, &row)?;
    let mut t = start;
    for target in communication_points(start, step, stop) {
        inputs.apply(t, &mut variables, Phase::Running)?;
        simulation.set_inputs(variables.inputs);
        simulation.advance_to(target)?;
        t = target;
        read(&variables, &simulation, &mut row)?;
        record(t, &row)?;
    }
    Ok(())
}

/// `planetary-gear reference`: runs and returns what it wrote.
pub fn run(args: &Args) -> Result<String, BoxError> {
    let mut variables = Variables::default();
    if let Some(source) = &args.source {
        set_by_name(&mut variables, "load_source", source, Phase::Instantiated)?;
    }
    for assignment in &args.set {
        let (name, value) = assignment
            .split_once('=')
            .ok_or_else(|| format!("--set {assignment}: expected NAME=VALUE"))?;
        set_by_name(&mut variables, name.trim(), value, Phase::Instantiated)?;
    }
    let inputs = match &args.inputs {
        Some(path) => InputSignals::parse(
            &fs::read_to_string(path)
                .map_err(|e| format!("cannot read {}: {e}", path.display()))?,
        )?,
        None => InputSignals::default(),
    };
    let mut header = vec!["time"];
    header.extend(outputs().map(|v| v.name));
    let mut csv = CsvWriter::create(&args.out, &header)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let mut values = Vec::with_capacity(header.len());
    simulate(variables, inputs, args.stop, args.step, |t, row| {
        values.clear();
        values.push(t);
        values.extend_from_slice(row);
        Ok(csv.write_values(&values)?)
    })?;
    let rows = csv.rows();
    csv.finish()
        .map_err(|e| format!("cannot write {}: {e}", args.out.display()))?;
    Ok(format!(
        "wrote {} ({rows} communication points)",
        args.out.display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn communication_points_are_multiples_of_the_step_clamped_to_the_stop_time() {
        let points: Vec<f64> = communication_points(0.0, 0.01, 1.0).collect();
        assert_eq!(points.len(), 100);
        assert!(points
            .iter()
            .enumerate()
            .all(|(k, &t)| t == (k + 1) as f64 * 0.01 || k == 99));
        assert_eq!(points[99], 1.0);
        let points: Vec<f64> = communication_points(0.0, 0.3, 1.0).collect();
        assert_eq!(points, [0.3, 2.0 * 0.3, 3.0 * 0.3, 1.0]);
        assert_eq!(communication_points(0.0, 0.1, 0.0).count(), 0);
    }

    #[test]
    fn inputs_are_piecewise_constant_from_their_row_on() {
        let mut signals = InputSignals::parse("time,v_wind,T_in\n0,5,1\n0.02,6,2\n").unwrap();
        let mut v = Variables::default();
        let start = v.inputs;
        signals.apply(0.0, &mut v, Phase::Running).unwrap();
        assert_eq!((v.inputs.v_wind, v.inputs.t_in), (5.0, 1.0));
        assert_eq!(v.inputs.omega_in, start.omega_in);
        signals.apply(0.01, &mut v, Phase::Running).unwrap();
        assert_eq!(v.inputs.v_wind, 5.0);
        signals.apply(0.02, &mut v, Phase::Running).unwrap();
        assert_eq!((v.inputs.v_wind, v.inputs.t_in), (6.0, 2.0));
    }

    #[test]
    fn inputs_file_errors_are_named() {
        assert!(InputSignals::parse("t,v_wind\n").is_err());
        assert!(InputSignals::parse("time,k_sp\n0,1\n").is_err());
        assert!(InputSignals::parse("time,v_wind\n0,1\n0,2\n").is_err());
        assert!(InputSignals::parse("time,v_wind\n0\n").is_err());
    }
}
