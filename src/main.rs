//! The `planetary-gear` command line: analyses that reproduce the source paper's
//! figures (see `docs/REPRODUCTION.md`), packaging of the FMU (`fmu`) and the native
//! reference run (`reference`). Without a subcommand it packages the FMU and runs its
//! default experiment through the FMU's C interface.

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use planetary_gear::cli::{
    bifurcation, default_experiment, orbit, package, reference, simulate, spectrum3d, BoxError,
};

/// Nonlinear torsional dynamics of a 1.5 MW wind-turbine planetary gear stage.
/// Without a subcommand: package the FMU and run its default experiment through its
/// C interface.
#[derive(Parser, Debug)]
#[command(name = "planetary-gear", version, about)]
struct Cli {
    #[command(subcommand)]
    action: Option<Action>,
}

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
    /// Package the FMU as <target>/fmu/PlanetaryGear.fmu.
    Fmu,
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
        Action::Fmu => package::run()?,
        Action::Reference(a) => reference::run(a)?,
    })
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.action {
        None => default_experiment::run(),
        Some(action) => run(action),
    };
    match result {
        Ok(summary) => {
            println!("{summary}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
