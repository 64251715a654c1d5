//! `planetary-gear reference`: the native core ([`Simulation`], no FMI) driven exactly
//! as an FMI host drives the FMU, for bit-for-bit comparisons with FMI hosts.
//!
//! What the FMU does, and so what this does:
//! - variables start at the model description's start values; `--source` and `--set`
//!   go through `ValueStore::set_integer` / `ValueStore::set_real` of [`Variables`]
//!   and the generated [`VARIABLES`](crate::fmu::variables::VARIABLES) table (no second table of names), as
//!   `fmi2SetXxx` before initialisation would;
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
//! Inputs file (`--inputs`): see [`super::inputs`]; the values are those fmpy
//! applies from the same table (linear interpolation, steps at repeated times).
//! `--source` is the same as `--set load_source=…`; a parameter given twice is
//! refused (the rule of every subcommand, [`super::common::assignments`]), and so is
//! an input given both by `--set` and as a column of the inputs file.
//!
//! Output: `--out DIR/reference.csv`, `time` and every output of the FMU (in the
//! order of the model description, [`super::columns`]) at every communication
//! point, the start time included, with shortest round-trip numbers (bit-exact when
//! parsed back).

use std::fs;
use std::path::{Path, PathBuf};

use crate::fmu::variables::{Phase, Variables};
use crate::simulation::Simulation;
use fmi2_export::time::{same_time, Clock};

use super::columns::{output_header, output_row};
use super::common::{assignments, check_size, check_work, Assignment, WORK_LIMIT_SECONDS};
use super::console::eprint_line;
use super::inputs::InputSignals;
use super::output::OutputFiles;
use super::params::set_by_name;
use super::progress::Progress;
use super::BoxError;

/// Command-line arguments of `reference`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Load source: an item name of the enumeration LoadSource (weibull_wind,
    /// wind_input, torque_input, speed_input, torque_speed_input, cyclic, coupled,
    /// shaft_coupled) or its value 1..8; the same as `--set load_source=…` [default:
    /// the start value, weibull_wind].
    #[arg(long, value_name = "NAME")]
    pub source: Option<String>,
    /// Stop time in s (the start time is 0).
    #[arg(
        long,
        value_name = "T",
        allow_hyphen_values = true,
        help = "Stop time [s] (the start time is 0)"
    )]
    pub stop: f64,
    /// Communication step size H in s.
    #[arg(
        long,
        value_name = "H",
        allow_hyphen_values = true,
        help = "Communication step size H [s]"
    )]
    pub step: f64,
    /// Set an FMU parameter or input by name before initialisation (repeatable, each
    /// name at most once); enumerations take an item name or value.
    #[arg(long = "set", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// CSV of input signals: columns time and any of T_in, omega_in, v_wind, T_gen,
    /// omega_rotor, T_em (separated by `,` or `;`, units in the header allowed),
    /// interpolated as fmpy does.
    #[arg(long, value_name = "FILE.csv")]
    pub inputs: Option<PathBuf>,
    /// Directory for reference.csv (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    /// Write a CSV file larger than the size limit (about 1 GB).
    #[arg(long)]
    pub allow_large: bool,
}

/// The communication points after `start` of a host that steps by `step` up to
/// `stop`: the FMU's own clock ([`Clock`], the exact sum of the step sizes rounded
/// once, i.e. `start + k·step`), the last point clamped to `stop` when it is within
/// the FMU's time tolerance of `stop` ([`same_time`]) or beyond it, as
/// `fmi2DoStep` ends such a step at the stop time.
pub fn communication_points(start: f64, step: f64, stop: f64) -> impl Iterator<Item = f64> + Clone {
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

/// A validated run: the simulation at the start time, its variables and inputs, and
/// the communication points.
pub struct Run {
    variables: Variables,
    inputs: Option<InputSignals>,
    simulation: Simulation,
}

impl Run {
    /// Checks the step and stop time and builds the simulation from `variables`
    /// (whose parameters it validates) with the inputs at the start time.
    pub fn new(
        mut variables: Variables,
        inputs: Option<InputSignals>,
        stop: f64,
        step: f64,
    ) -> Result<Run, BoxError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(format!("--step must be a positive number of seconds, got {step}").into());
        }
        if !(stop.is_finite() && stop >= 0.0) {
            return Err(format!("--stop must be a number of seconds ≥ 0, got {stop}").into());
        }
        let start = 0.0;
        if let Some(inputs) = &inputs {
            inputs.apply(start, &mut variables, Phase::Initialization)?;
        }
        let simulation = Simulation::new(
            variables.params.clone(),
            variables.settings,
            variables.inputs,
            start,
        )?;
        Ok(Run {
            variables,
            inputs,
            simulation,
        })
    }

    /// Runs to the last of the communication points `points`, calling `record` with
    /// the time and the simulation's outputs at the start and at every point.
    pub fn execute(
        mut self,
        points: impl Iterator<Item = f64>,
        progress: &Progress,
        mut record: impl FnMut(f64, &crate::model::Outputs) -> Result<(), BoxError>,
    ) -> Result<(), BoxError> {
        let mut t = 0.0;
        record(t, &self.simulation.outputs())?;
        for target in points {
            if let Some(inputs) = &self.inputs {
                inputs.apply(t, &mut self.variables, Phase::Running)?;
            }
            self.simulation.set_inputs(self.variables.inputs);
            self.simulation.advance_to(target)?;
            t = target;
            record(t, &self.simulation.outputs())?;
            progress.inc(1);
        }
        Ok(())
    }
}

/// Refuses an output `target` that is the input file `input` (by another name too:
/// both resolved), which the run would replace.
fn refuse_overwriting(input: &Path, target: &Path) -> Result<(), BoxError> {
    match (fs::canonicalize(input), fs::canonicalize(target)) {
        (Ok(a), Ok(b)) if a == b => Err(format!(
            "--inputs {} is the output {}, which the run would replace; give another --out",
            input.display(),
            target.display()
        )
        .into()),
        _ => Ok(()),
    }
}

/// `planetary-gear reference`: runs and returns what it wrote.
pub fn run(args: &Args) -> Result<String, BoxError> {
    let source = args
        .source
        .iter()
        .map(|s| Assignment::shorthand("load_source", "--source", s));
    let assigned = assignments("reference", &args.set, source, &[])?;
    let inputs = match &args.inputs {
        Some(path) => {
            refuse_overwriting(path, &args.out.join("reference.csv"))?;
            let inputs = InputSignals::parse(
                &fs::read_to_string(path)
                    .map_err(|e| format!("cannot read {}: {e}", path.display()))?,
            )?;
            // An input in the table and in --set is a value given twice.
            if let Some(a) = assigned
                .iter()
                .find(|a| inputs.names().any(|n| n == a.name))
            {
                return Err(format!(
                    "{} is given twice ({} and column {} of --inputs {}); give it once",
                    a.name,
                    a.option,
                    a.name,
                    path.display()
                )
                .into());
            }
            Some(inputs)
        }
        None => None,
    };
    let mut variables = Variables::default();
    for a in assigned {
        set_by_name(&mut variables, &a.name, &a.value, Phase::Instantiated).map_err(|e| {
            if a.option.starts_with("--set") {
                e
            } else {
                format!("{}: {e}", a.option).into()
            }
        })?;
    }
    let source = variables.params.load_source;
    let run = Run::new(variables, inputs, args.stop, args.step)?;
    let header = output_header();
    check_size(
        "reference.csv",
        (args.stop / args.step).ceil() + 1.0,
        header.len(),
        "--stop or raise --step",
        args.allow_large,
    )?;
    check_work(
        "reference",
        args.stop,
        "s of simulated time",
        WORK_LIMIT_SECONDS,
        "the whole --stop",
        "--stop",
        args.allow_large,
    )?;
    // Streamed, never collected: with --allow-large a run may have more points than
    // memory holds.
    let points = communication_points(0.0, args.step, args.stop);
    if let Some(inputs) = &run.inputs {
        for warning in inputs.check(source, args.stop, points.clone())? {
            eprint_line(&format!("warning: {warning}"));
        }
    }
    let mut files = OutputFiles::begin(&args.out)?;
    let (mut csv, path) = files.csv("reference.csv", &header)?;
    // (The count for the progress display only, within one of the exact count.)
    let steps = (args.stop / args.step).ceil().min(u64::MAX as f64) as u64;
    let progress = Progress::new("reference", "steps", steps);
    let mut row = Vec::with_capacity(header.len());
    run.execute(points, &progress, |t, outputs| {
        output_row(t, outputs, &mut row);
        csv.write_values(&row)
            .map_err(|e| format!("cannot write {}: {e}", path.display()).into())
    })?;
    progress.finish();
    let rows = csv.rows();
    csv.finish()
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    files.commit()?;
    Ok(format!(
        "wrote {} ({rows} communication points)",
        path.display()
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
}
