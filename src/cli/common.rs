//! Options shared by the subcommands and their translation into a validated
//! [`Config`] and, for the Ω sweeps, a [`SweepSetup`].

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::params::Config;
use super::sweep::{Integration, LoadKind, OmegaGrid, SweepSetup};
use super::{io_error, CliError};

/// Output directory and parameters, for every subcommand.
#[derive(Args, Clone, Debug, PartialEq)]
pub struct CommonArgs {
    /// Directory for the CSV and PNG files (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    /// Stiffness ratio ki = k̄rp / k̄sp (default 1.5).
    #[arg(long)]
    pub ki: Option<f64>,
    /// Seed of the Weibull wind (default 1).
    #[arg(long)]
    pub seed: Option<i32>,
    /// Sets any FMU parameter by name, e.g. `--set zeta=0.03` (repeatable; applied
    /// before --ki and --seed).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
}

impl CommonArgs {
    /// The parameters: defaults, then every `--set`, then `--ki` and `--seed`,
    /// validated as a whole. Also creates the output directory.
    pub fn config(&self) -> Result<Config, CliError> {
        let mut c = Config::default();
        for assignment in &self.set {
            c.assign(assignment)?;
        }
        if let Some(ki) = self.ki {
            c.params.ki = ki;
        }
        if let Some(seed) = self.seed {
            c.params.seed = seed;
        }
        c.validate()?;
        std::fs::create_dir_all(&self.out).map_err(io_error(&self.out))?;
        Ok(c)
    }
}

/// The load of an Ω sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LoadChoice {
    /// T_mean (1 + a sin 2πft) at the swept speed.
    Cyclic,
    /// Turbine-curve torque of the Weibull wind at the swept speed.
    Wind,
}

/// The integrator of an Ω sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum SolverChoice {
    /// Classical RK4 with a whole number of steps per mesh period.
    Rk4,
    /// Dormand–Prince 5(4) with the `rtol` and `max_step` parameters.
    Adaptive,
}

/// Options of the commands that integrate at given Ω (bifurcation, spectrum3d, orbit).
#[derive(Args, Clone, Debug, PartialEq)]
pub struct SweepArgs {
    /// Load: cyclic torque or Weibull wind torque, both at the swept carrier speed.
    #[arg(long, value_enum, default_value = "cyclic")]
    pub load: LoadChoice,
    /// Cyclic load: fluctuation frequency as a multiple of the mesh frequency (an
    /// integer makes the section at the mesh period a true Poincaré section; default:
    /// the parameter cyclic_frequency, 1 Hz).
    #[arg(long, value_name = "F/F_MESH")]
    pub fluct_ratio: Option<f64>,
    /// Wind load: Weibull sample period in mesh periods, so that the wind varies
    /// within the run at every Ω (default: `wind_sample_period` in seconds, 1 s).
    #[arg(long, value_name = "PERIODS")]
    pub wind_sample_periods: Option<f64>,
    /// Mesh periods discarded as transient at each Ω.
    #[arg(long, default_value_t = 300)]
    pub transient: usize,
    /// Mesh periods sampled (Poincaré points, Lyapunov window, spectrum) at each Ω.
    #[arg(long, default_value_t = 200)]
    pub sampled: usize,
    /// Integrator.
    #[arg(long, value_enum, default_value = "rk4")]
    pub solver: SolverChoice,
    /// RK4 steps per mesh period (raised if a step would exceed `rk4_step`, and to a
    /// multiple of --samples-per-period).
    #[arg(long, default_value_t = 128)]
    pub steps_per_period: usize,
    /// Samples per mesh period (orbit extent, phase portrait, spectra, response
    /// measures; default 32, for `orbit` 128 so that its phase portrait is smooth).
    #[arg(long)]
    pub samples_per_period: Option<usize>,
    /// Convergence check: mesh periods between the first window and a second one of
    /// --sampled periods, classified again; the later window is reported and points
    /// whose classes differ are marked unconverged (0: no check).
    #[arg(long, default_value_t = 600)]
    pub check_periods: usize,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
}

impl SweepArgs {
    /// The sweep setup for the validated configuration `config`, with
    /// `default_samples` samples per period unless --samples-per-period is given.
    pub fn setup(
        &self,
        config: &Config,
        lyapunov: bool,
        default_samples: usize,
    ) -> Result<SweepSetup, CliError> {
        let samples_per_period = self.samples_per_period.unwrap_or(default_samples);
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(CliError::Usage(format!(
                    "--{name} must be positive, got {v}"
                )))
            }
        };
        let load = match self.load {
            LoadChoice::Cyclic => LoadKind::Cyclic {
                ratio: self
                    .fluct_ratio
                    .map(|r| positive("fluct-ratio", r))
                    .transpose()?,
            },
            LoadChoice::Wind => LoadKind::Wind {
                sample_periods: self
                    .wind_sample_periods
                    .map(|n| positive("wind-sample-periods", n))
                    .transpose()?,
            },
        };
        let integration = match self.solver {
            SolverChoice::Rk4 => Integration::Rk4 {
                steps_per_period: self.steps_per_period,
                max_step: config.solver.rk4_step,
            },
            SolverChoice::Adaptive => Integration::Adaptive {
                rtol: config.solver.rtol,
                max_step: config.solver.max_step,
            },
        };
        for (name, v) in [
            ("steps-per-period", self.steps_per_period),
            ("samples-per-period", samples_per_period),
        ] {
            if v == 0 {
                return Err(CliError::Usage(format!("--{name} must be at least 1")));
            }
        }
        if self.sampled < 4 {
            return Err(CliError::Usage(format!(
                "--sampled must be at least 4, got {}",
                self.sampled
            )));
        }
        Ok(SweepSetup {
            params: config.params.clone(),
            load,
            integration,
            transient: self.transient,
            sampled: self.sampled,
            samples_per_period,
            lyapunov,
            keep_series: false,
            check: if lyapunov { self.check_periods } else { 0 },
        })
    }
}

/// The Ω grid of a sweep (`bifurcation`, `spectrum3d`).
#[derive(Args, Clone, Debug, PartialEq)]
pub struct GridArgs {
    /// Smallest Ω.
    #[arg(long, default_value_t = 0.1)]
    pub omega_min: f64,
    /// Largest Ω.
    #[arg(long, default_value_t = 4.0)]
    pub omega_max: f64,
    /// Number of Ω values (equally spaced).
    #[arg(long, default_value_t = 400)]
    pub points: usize,
}

impl GridArgs {
    /// The validated grid.
    pub fn grid(&self) -> Result<OmegaGrid, CliError> {
        OmegaGrid::new(self.omega_min, self.omega_max, self.points)
    }
}
