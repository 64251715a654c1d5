//! The subcommands of the `planetary-gear` command line, one module each.
//!
//! - [`package`]: `fmu`, the `.fmu` archive;
//! - [`default_experiment`]: no subcommand, the default experiment through the FMU's
//!   C interface;
//! - [`reference`]: `reference`, the native core driven like an FMI host drives the FMU.
//!
//! Every subcommand reports failures as a [`CliError`] (a message for the user).

pub mod default_experiment;
pub mod package;
pub mod reference;

/// A failure of a subcommand, as the message shown to the user.
pub type CliError = Box<dyn std::error::Error>;
