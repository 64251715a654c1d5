//! The analysis command line: the library side of `planetary-gear`'s subcommands.
//!
//! Each subcommand has an argument struct (clap derive) and a `run` function that
//! validates everything it was given before it creates any file, writes its CSV and
//! PNG files into `--out DIR` and returns a report whose `Display` is
//! the one-line summary the binary prints:
//!
//! - [`simulate`]: time histories of wind, carrier torque and speed, mesh
//!   displacements and forces for any load source, and the turbine curves
//!   (the paper's Figures 2, 4, 5, 6);
//! - [`bifurcation`]: stroboscopic bifurcation diagram over the dimensionless mesh
//!   frequency Ω with the largest Lyapunov exponent and a motion class per Ω
//!   (Figures 7a, 9a, 11a);
//! - [`spectrum3d`]: amplitude spectra of the relative displacement over Ω, in
//!   orders of the mesh frequency (Figures 7b, 9b, 11b);
//! - [`orbit`]: phase portrait, Poincaré map and spectrum at one Ω
//!   (Figures 8, 10, 12);
//! - [`package`]: `fmu`, the `.fmu` archive;
//! - [`default_experiment`]: no subcommand, the FMU's default experiment through its
//!   C interface;
//! - [`reference`](mod@reference): the native core driven as an FMI host drives the FMU.
//!
//! Shared pieces: [`params`] (the one mapping of FMU parameter names to the model's
//! parameters, for `--set name=value`), [`common`] (options shared by subcommands,
//! the rule for parameters given twice, the size limit), [`inputs`] (input tables
//! of `reference`, applied as fmpy applies them), [`output`] (every file is
//! written to a temporary file and renamed on success), [`interrupt`] (an interrupted
//! run removes its partial outputs), [`columns`] (the CSV column
//! convention), [`console`] (lines to standard output and error that never panic),
//! [`progress`] (bar or plain lines on standard error), [`ordered`]
//! (jobs run in parallel, their results handed on in order) and [`sweep`] (the per-Ω
//! integration, Lyapunov exponent and classification, run in parallel and streamed
//! in Ω order). Dimensionless quantities are defined in
//! [`sweep`].

pub mod bifurcation;
pub mod columns;
pub mod common;
pub mod console;
pub mod default_experiment;
pub mod inputs;
pub mod interrupt;
pub mod orbit;
pub mod ordered;
pub mod output;
pub mod package;
pub mod params;
pub mod progress;
pub mod reference;
pub mod simulate;
pub mod spectrum3d;
pub mod sweep;

use std::fmt;
use std::path::{Path, PathBuf};

use crate::analysis::plot::PlotError;
use crate::model::ParamError;

/// Why a subcommand failed.
#[derive(Debug)]
pub enum CliError {
    /// A malformed or unknown option value (e.g. `--set` with an unknown name).
    Usage(String),
    /// A parameter outside its allowed range.
    Param(ParamError),
    /// A file could not be written.
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A chart could not be drawn.
    Plot(PlotError),
    /// The integration failed.
    Solver(String),
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Usage(m) | CliError::Solver(m) => f.write_str(m),
            CliError::Param(e) => write!(f, "{e}"),
            CliError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            CliError::Plot(e) => write!(f, "plot: {e}"),
        }
    }
}

impl std::error::Error for CliError {}

/// A failure of [`package`], [`default_experiment`] or [`reference`](mod@reference), which meet
/// errors of many kinds (zip, dynamic loading, FMI statuses, …): the message shown to
/// the user.
pub type BoxError = Box<dyn std::error::Error>;

impl From<ParamError> for CliError {
    fn from(e: ParamError) -> Self {
        CliError::Param(e)
    }
}

impl From<PlotError> for CliError {
    fn from(e: PlotError) -> Self {
        CliError::Plot(e)
    }
}

/// Attaches `path` to an I/O error.
pub(crate) fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> CliError + '_ {
    move |source| CliError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The paths a command wrote, comma-separated, for its report line.
pub(crate) fn file_list(files: &[std::path::PathBuf]) -> String {
    let names: Vec<String> = files.iter().map(|p| p.display().to_string()).collect();
    names.join(", ")
}
