//! The `planetary-gear` command line.
//!
//! Without a subcommand it packages the FMU and runs its default experiment through
//! the FMU's C interface (see [`cli::default_experiment`]); the subcommands are
//! listed by `--help`. Each subcommand lives in its own module of [`cli`].

mod cli;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Nonlinear torsional dynamics of a wind-turbine planetary gear stage, as an FMI 2.0
/// Co-Simulation FMU. Without a subcommand: package the FMU and run its default
/// experiment through its C interface.
#[derive(Parser)]
#[command(version)]
struct Command {
    #[command(subcommand)]
    action: Option<Action>,
}

#[derive(Subcommand)]
enum Action {
    /// Package the FMU as target/fmu/PlanetaryGear.fmu.
    Fmu,
    /// Run the native core (no FMI) the way an FMI host drives the FMU, writing every
    /// output at every communication point.
    Reference(cli::reference::Args),
}

fn main() -> ExitCode {
    let command = Command::parse();
    let result = match command.action {
        None => cli::default_experiment::run(),
        Some(Action::Fmu) => cli::package::run(),
        Some(Action::Reference(args)) => cli::reference::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::FAILURE
        }
    }
}
