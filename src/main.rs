//! The `planetary-gear` command line: analyses that reproduce the source paper's
//! figures (see `docs/REPRODUCTION.md`). Without a subcommand it prints its help.

use std::process::ExitCode;

use clap::{CommandFactory, Parser, Subcommand};
use planetary_gear::cli::{bifurcation, orbit, simulate, spectrum3d, CliError};

/// Nonlinear torsional dynamics of a 1.5 MW wind-turbine planetary gear stage.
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
}

/// Runs one action and returns its summary.
fn run(action: &Action) -> Result<String, CliError> {
    Ok(match action {
        Action::Simulate(a) => simulate::run(a)?.to_string(),
        Action::Bifurcation(a) => bifurcation::run(a)?.to_string(),
        Action::Spectrum3d(a) => spectrum3d::run(a)?.to_string(),
        Action::Orbit(a) => orbit::run(a)?.to_string(),
    })
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let Some(action) = cli.action else {
        // Printing the help can only fail if stdout is closed; nothing to report then.
        let _ = Cli::command().print_help();
        return ExitCode::SUCCESS;
    };
    match run(&action) {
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
