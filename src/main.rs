//! The `planetary-gear` command line: analyses that reproduce the source paper's
//! figures (see `docs/REPRODUCTION.md`), packaging of the FMU (`fmu`) and the native
//! reference run (`reference`). Without a subcommand it packages the FMU and runs its
//! default experiment through the FMU's C interface (which `--help` says).

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use planetary_gear::cli::console::{eprint_line, print_line};
use planetary_gear::cli::interrupt;
use planetary_gear::cli::{
    bifurcation, default_experiment, orbit, package, reference, simulate, spectrum3d, BoxError,
};

/// Nonlinear torsional dynamics of a 1.5 MW wind-turbine planetary gear stage: the
/// FMU, its native reference and the source paper's analyses.
#[derive(Parser, Debug)]
#[command(name = "planetary-gear", version, after_help = AFTER_HELP)]
struct Cli {
    #[command(subcommand)]
    action: Option<Action>,
}

/// The end of `--help`: what runs without a command, and what every command shares.
const AFTER_HELP: &str = "Without a command, planetary-gear packages the FMU and runs its \
default experiment (0-120 s, Weibull wind, seed 1) through the FMU's C interface, writing \
out/default_experiment.csv and out/default_experiment.png; none of the commands above \
runs it.

Every command takes --out DIR. Each validates all its options before it writes \
anything, writes to temporary files and renames them on success (a failed or interrupted \
run leaves existing files as they were), and refuses CSV files above about 1 GB unless given \
--allow-large. CSV columns are `name [unit]` in SI units, FMU variables under their \
FMU names.";

#[derive(Subcommand, Debug)]
enum Action {
    /// Time histories of wind, torque, speed, mesh displacements and forces; turbine curves.
    Simulate(simulate::SimulateArgs),
    /// Bifurcation diagram over Ω with Lyapunov exponent and motion class.
    Bifurcation(bifurcation::BifurcationArgs),
    /// Amplitude spectra over Ω in orders of the mesh frequency.
    Spectrum3d(spectrum3d::Spectrum3dArgs),
    /// Phase portrait, Poincaré map and spectrum at one Ω.
    Orbit(orbit::OrbitArgs),
    /// Package the FMU as <target>/fmu/PlanetaryGear.fmu (or DIR/PlanetaryGear.fmu).
    Fmu(package::Args),
    /// Run the native core (no FMI) as an FMI host drives the FMU; all outputs at every
    /// communication point.
    Reference(reference::Args),
}

/// Runs one action and returns its summary.
fn run(action: &Action) -> Result<String, BoxError> {
    Ok(match action {
        Action::Simulate(a) => simulate::run(a)?.to_string(),
        Action::Bifurcation(a) => bifurcation::run(a)?.to_string(),
        Action::Spectrum3d(a) => spectrum3d::run(a)?.to_string(),
        Action::Orbit(a) => orbit::run(a)?.to_string(),
        Action::Fmu(a) => package::run(a)?,
        Action::Reference(a) => reference::run(a)?,
    })
}

fn main() -> ExitCode {
    // First, before any other thread: an interrupt then removes the partial outputs.
    if let Err(e) = interrupt::watch() {
        eprint_line(&format!(
            "warning: an interrupt will not remove partial outputs ({e})"
        ));
    }
    let cli = Cli::parse();
    let result = match &cli.action {
        None => default_experiment::run(),
        Some(action) => run(action),
    };
    match result {
        Ok(summary) => match print_line(&summary) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprint_line(&format!(
                    "error: the outputs are written, but the summary cannot be: {e}"
                ));
                ExitCode::FAILURE
            }
        },
        Err(e) => {
            eprint_line(&format!("error: {e}"));
            ExitCode::FAILURE
        }
    }
}
