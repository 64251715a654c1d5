//! Options shared by the subcommands and their translation into a validated
//! [`Config`] and, for the Ω sweeps, a [`SweepSetup`].

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::params::Config;
use super::sweep::{Integration, LoadKind, OmegaGrid, SweepSetup};
use super::CliError;
use fmi2_export::compact::Compact;

/// Output directory and parameters, for every subcommand.
#[derive(Args, Clone, Debug, PartialEq)]
pub struct CommonArgs {
    /// Directory for the CSV and PNG files (created if missing).
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub out: PathBuf,
    /// Stiffness ratio ki = k̄rp / k̄sp (default 1.5); the same as `--set ki=…`.
    #[arg(long, allow_hyphen_values = true)]
    pub ki: Option<f64>,
    /// Seed of the Weibull wind (default 1); the same as `--set seed=…`.
    #[arg(long, allow_hyphen_values = true)]
    pub seed: Option<i32>,
    /// Sets any FMU parameter by name, e.g. `--set zeta=0.03` (repeatable; each
    /// parameter at most once, counting --ki, --seed and, where offered, --source).
    #[arg(long = "set", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// Write CSV files larger than the size limit (about 1 GB each) and hold more
    /// samples in memory than the memory limit (about 2 GB).
    #[arg(long)]
    pub allow_large: bool,
}

/// A parameter given on the command line.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignment {
    /// The FMU parameter's name.
    pub name: String,
    /// Its value as text.
    pub value: String,
    /// How it was given (`--set ki=2`, `--ki 2`), for messages.
    pub option: String,
}

impl Assignment {
    /// A parameter given by the option `option` (e.g. `--source`) with `value`.
    pub fn shorthand(name: &str, option: &str, value: impl std::fmt::Display) -> Assignment {
        let value = value.to_string();
        Assignment {
            name: name.to_string(),
            option: format!("{option} {value}"),
            value,
        }
    }
}

/// A parameter a command sets itself, and how (for the message).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reserved {
    pub name: &'static str,
    pub instead: &'static str,
}

/// The `--set NAME=VALUE` assignments and the shorthand options of one command, in
/// that order, under the one rule of the command line: each parameter is given at
/// most once (by `--set` or by its option), and never one the command sets itself.
pub fn assignments(
    command: &str,
    set: &[String],
    shorthands: impl IntoIterator<Item = Assignment>,
    reserved: &[Reserved],
) -> Result<Vec<Assignment>, CliError> {
    let mut all = Vec::new();
    for text in set {
        let (name, value) = text
            .split_once('=')
            .ok_or_else(|| CliError::Usage(format!("--set expects name=value, got '{text}'")))?;
        all.push(Assignment {
            name: name.trim().to_string(),
            value: value.to_string(),
            option: format!("--set {text}"),
        });
    }
    all.extend(shorthands);
    for (i, a) in all.iter().enumerate() {
        if let Some(r) = reserved.iter().find(|r| r.name == a.name) {
            return Err(CliError::Usage(format!(
                "{}: {command} sets {} itself ({})",
                a.option, r.name, r.instead
            )));
        }
        if let Some(first) = all[..i].iter().find(|b| b.name == a.name) {
            return Err(CliError::Usage(format!(
                "{} is given twice ({} and {}); give it once",
                a.name, first.option, a.option
            )));
        }
    }
    Ok(all)
}

impl CommonArgs {
    /// The parameters: defaults, then every `--set`, `--ki`, `--seed` and the
    /// command's own `shorthands` (see [`assignments`]), validated as a whole.
    /// Creates nothing.
    pub fn config(
        &self,
        command: &str,
        shorthands: impl IntoIterator<Item = Assignment>,
        reserved: &[Reserved],
    ) -> Result<Config, CliError> {
        let options = self
            .ki
            .map(|ki| Assignment::shorthand("ki", "--ki", Compact(ki)))
            .into_iter()
            .chain(
                self.seed
                    .map(|s| Assignment::shorthand("seed", "--seed", s)),
            )
            .chain(shorthands);
        let mut c = Config::default();
        for a in assignments(command, &self.set, options, reserved)? {
            c.set(&a.name, &a.value).map_err(|e| match e {
                // Name the option the user typed, not `--set`.
                CliError::Usage(m) if !a.option.starts_with("--set") => {
                    CliError::Usage(format!("{}: {}", a.option, m.trim_start_matches("--set ")))
                }
                e => e,
            })?;
        }
        c.validate()?;
        Ok(c)
    }
}

/// Largest CSV file a command writes unless `--allow-large` is given \[bytes\].
pub const SIZE_LIMIT: f64 = 1e9;

/// Largest memory a command holds for its samples, spectra and charts unless
/// `--allow-large` is given \[bytes\].
pub const MEMORY_LIMIT: f64 = 2e9;

/// How far apart the sweeps start the planets' elastic coordinates, as a fraction
/// of the mesh length scale (planet 1 by `+`, planet 2 by `−`), at every Ω whose
/// start has the planets alike bit for bit (the quasi-static equilibrium, or a
/// continuation whose asymmetry decayed below round-off in a stable stretch): with
/// identical planets the equations and the states of the three are bit-identical,
/// and the motion never leaves the planet-symmetric subspace, also where it is
/// unstable there (a planet mode excited parametrically); a start this far apart
/// leaves an unstable symmetric motion within tens of periods and changes a stable
/// one by round-off (`docs/DECISIONS.md`, "Planet-symmetric motion").
pub const PLANET_ASYMMETRY: f64 = 1e-9;

/// Most mesh periods a sweep (`bifurcation`, `spectrum3d`, `orbit`) integrates over
/// all its Ω unless `--allow-large` is given: at the defaults (128 RK4 steps per
/// period, the Lyapunov twin) a few hours on two cores; the default diagram is
/// 400 Ω of 1900 periods.
pub const WORK_LIMIT_PERIODS: f64 = 1e9;

/// Most simulated seconds `simulate` and `reference` integrate unless
/// `--allow-large` is given: at the default accuracy, about 1000 times faster than
/// real time, some three hours.
pub const WORK_LIMIT_SECONDS: f64 = 1e7;

/// Refuses a run of `command` that would integrate `amount` `unit` (`what` says of
/// what) above `limit` unless `allow_large`; `reduce` names the options that set it.
/// An amount that is not finite is refused whatever `allow_large`.
pub fn check_work(
    command: &str,
    amount: f64,
    unit: &str,
    limit: f64,
    what: &str,
    reduce: &str,
    allow_large: bool,
) -> Result<(), CliError> {
    if !amount.is_finite() || (amount > limit && !allow_large) {
        let allowed = if amount.is_finite() {
            ", or pass --allow-large to run it anyway"
        } else {
            ""
        };
        return Err(CliError::Usage(format!(
            "{command} would integrate {} {unit} ({what}; limit {limit:.0e}, a few hours); \
             reduce {reduce}{allowed}",
            Compact(amount)
        )));
    }
    Ok(())
}

/// Refuses a spectrum up to the mesh order `max_order` (binned by `order_step`, if
/// given: its top bin's centre `round(max_order/step)·step` may lie up to half a step
/// above `max_order`) from `samples_per_period` samples per mesh period above their
/// Nyquist order `samples_per_period / 2`: the orders above it are not in the samples
/// (a spectrum would show them empty), and what the signal has there folds back onto
/// the orders below.
pub fn check_max_order(
    max_order: f64,
    order_step: Option<f64>,
    samples_per_period: usize,
) -> Result<(), CliError> {
    let nyquist = samples_per_period as f64 / 2.0;
    if max_order > nyquist {
        return Err(CliError::Usage(format!(
            "--max-order {}: allowed at most {}, the Nyquist order of --samples-per-period \
             {samples_per_period} (half of it); raise --samples-per-period to at least {} \
             or lower --max-order",
            Compact(max_order),
            Compact(nyquist),
            Compact((2.0 * max_order).ceil())
        )));
    }
    if let Some(step) = order_step {
        let top = (max_order / step).round() * step;
        if top > nyquist {
            return Err(CliError::Usage(format!(
                "--max-order {} with --order-step {}: the top bin, at order {}, lies above \
                 the Nyquist order {} of --samples-per-period {samples_per_period}; lower \
                 --max-order or --order-step, or raise --samples-per-period",
                Compact(max_order),
                Compact(step),
                Compact(top),
                Compact(nyquist),
            )));
        }
    }
    Ok(())
}

/// Bytes per CSV field assumed by the size estimate (a shortest round-trip double
/// such as `-1.2345678901234567e-5` and its separator).
pub const FIELD_BYTES: f64 = 20.0;

/// Refuses a CSV file `name` of `rows` rows and `columns` columns estimated above
/// [`SIZE_LIMIT`], unless `allow_large`; `reduce` names the options that set its size.
pub fn check_size(
    name: &str,
    rows: f64,
    columns: usize,
    reduce: &str,
    allow_large: bool,
) -> Result<(), CliError> {
    check_size_of(name, rows, columns as f64, reduce, allow_large)
}

/// [`check_size`] with the number of columns as a real number (an estimate that may
/// exceed any `usize`).
pub fn check_size_of(
    name: &str,
    rows: f64,
    columns: f64,
    reduce: &str,
    allow_large: bool,
) -> Result<(), CliError> {
    let bytes = rows * columns * FIELD_BYTES;
    if bytes > SIZE_LIMIT && !allow_large {
        return Err(CliError::Usage(format!(
            "{name} would have {} rows of {} columns, about {} GB (limit {:.0} GB); \
             reduce {reduce}, or pass --allow-large to write it anyway",
            amount(rows),
            amount(columns),
            gigabytes(bytes),
            SIZE_LIMIT / 1e9
        )));
    }
    Ok(())
}

/// Refuses a run of `command` estimated to hold `bytes` in memory (`what` says what
/// it holds) above [`MEMORY_LIMIT`] unless `allow_large`, and above what a process
/// can address at all (`isize::MAX` bytes) even with it; `reduce` names the options
/// that set the size.
pub fn check_memory(
    command: &str,
    bytes: f64,
    what: &str,
    reduce: &str,
    allow_large: bool,
) -> Result<(), CliError> {
    // An estimate of NaN (from an infinite product) is refused too.
    if bytes.is_nan() || bytes > isize::MAX as f64 {
        return Err(CliError::Usage(format!(
            "{command} would hold about {} GB in memory ({what}), more than a process can \
             address; reduce {reduce}",
            gigabytes(bytes)
        )));
    }
    if bytes > MEMORY_LIMIT && !allow_large {
        return Err(CliError::Usage(format!(
            "{command} would hold about {} GB in memory ({what}; limit {:.0} GB); reduce \
             {reduce}, or pass --allow-large to run it anyway",
            gigabytes(bytes),
            MEMORY_LIMIT / 1e9
        )));
    }
    Ok(())
}

/// `x` to 12 significant digits, compactly (for a suggested value: `3 × 0.4` reads
/// `1.2`, not `1.2000000000000002`).
pub fn short(x: f64) -> String {
    let rounded = format!("{x:.11e}").parse().unwrap_or(x);
    fmi2_export::compact::Compact(rounded).to_string()
}

/// A whole-number estimate for a message, in exponent form when huge.
pub fn amount(x: f64) -> String {
    if x < 1e15 {
        format!("{x:.0}")
    } else {
        format!("{x:.3e}")
    }
}

/// `bytes` in GB for a message: one decimal, in exponent form when huge.
fn gigabytes(bytes: f64) -> String {
    let gb = bytes / 1e9;
    if gb < 1e6 {
        format!("{gb:.1}")
    } else {
        format!("{gb:.1e}")
    }
}

/// An empty vector with room for `n` values, or an error naming `what` if the memory
/// cannot be had (instead of the abort of `Vec::with_capacity`).
pub fn with_room<T>(n: usize, what: &str) -> Result<Vec<T>, CliError> {
    let mut v = Vec::new();
    v.try_reserve_exact(n)
        .map_err(|e| CliError::Usage(format!("cannot allocate {what} ({n} values): {e}")))?;
    Ok(v)
}

/// A vector of `n` zeros, as [`with_room`] (instead of the abort of `vec!`).
pub fn zeros(n: usize, what: &str) -> Result<Vec<f64>, CliError> {
    let mut v = with_room(n, what)?;
    v.resize(n, 0.0);
    Ok(v)
}

/// Parses a whole number ≥ 0 (counts of steps, periods, points), so that a negative
/// value meets this message rather than clap's "unknown argument".
pub fn count(text: &str) -> Result<usize, String> {
    text.trim()
        .parse::<usize>()
        .map_err(|_| format!("expected a whole number ≥ 0, got '{text}'"))
}

/// Most worker threads `--threads` accepts.
pub const MAX_THREADS: usize = 256;

/// Parses `--threads`: a whole number from 1 to [`MAX_THREADS`].
pub fn thread_count(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=MAX_THREADS).contains(&n) => Ok(n),
        _ => Err(format!(
            "expected a whole number from 1 to {MAX_THREADS}, got '{text}'"
        )),
    }
}

/// Worker threads of the commands that run Ω values in parallel (`bifurcation`,
/// `spectrum3d`).
#[derive(Args, Clone, Debug, PartialEq)]
pub struct ThreadArgs {
    /// Worker threads, 1 to 256 [default: one per core].
    #[arg(long, value_name = "N", value_parser = thread_count, allow_hyphen_values = true)]
    pub threads: Option<usize>,
}

/// The convergence check of the commands that classify (`bifurcation`, `orbit`).
#[derive(Args, Clone, Debug, PartialEq)]
pub struct CheckArgs {
    /// Convergence check: mesh periods between the first window and a second one of
    /// --sampled periods, classified again; the later window is reported and points
    /// whose classes differ are marked unconverged (0: no check).
    #[arg(long, default_value_t = 600, value_parser = count, allow_hyphen_values = true)]
    pub check_periods: usize,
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

/// Options of the commands that integrate at given Ω (bifurcation, spectrum3d, orbit);
/// the convergence check ([`CheckArgs`]) and the thread count ([`ThreadArgs`]) are
/// options only of the commands that use them.
#[derive(Args, Clone, Debug, PartialEq)]
pub struct SweepArgs {
    /// Load: cyclic torque or Weibull wind torque, both at the swept carrier speed.
    #[arg(long, value_enum, default_value = "cyclic")]
    pub load: LoadChoice,
    /// Cyclic load: fluctuation frequency as a multiple of the mesh frequency (an
    /// integer makes the section at the mesh period a true Poincaré section; a
    /// fraction p/q, q ≤ 8, makes the forcing periodic with q mesh periods, which the
    /// class's periods count; default: the parameter cyclic_frequency, 1 Hz).
    #[arg(long, value_name = "F/F_MESH", allow_hyphen_values = true)]
    pub fluct_ratio: Option<f64>,
    /// Wind load: Weibull sample period in mesh periods, so that the wind varies
    /// within the run at every Ω (default: `wind_sample_period` in seconds, 1 s).
    #[arg(long, value_name = "PERIODS", allow_hyphen_values = true)]
    pub wind_sample_periods: Option<f64>,
    /// Mesh periods discarded as transient at each Ω.
    #[arg(long, default_value_t = 300, value_parser = count, allow_hyphen_values = true)]
    pub transient: usize,
    /// Mesh periods sampled (Poincaré points, Lyapunov window, spectrum) at each Ω.
    #[arg(long, default_value_t = 200, value_parser = count, allow_hyphen_values = true)]
    pub sampled: usize,
    /// Start every Ω from the exact quasi-static equilibrium, the planets alike, so
    /// that the motion stays planet-symmetric for ever, also where that motion is
    /// unstable (by default two planets start 1e-9 of the mesh length scale apart,
    /// as a real gear's imperfections would set them).
    #[arg(long)]
    pub symmetric: bool,
    /// Integrator.
    #[arg(long, value_enum, default_value = "rk4")]
    pub solver: SolverChoice,
    /// RK4 steps per mesh period (raised if a step would exceed `rk4_step`, and to a
    /// multiple of --samples-per-period).
    #[arg(long, default_value_t = 128, value_parser = count, allow_hyphen_values = true)]
    pub steps_per_period: usize,
    /// Samples per mesh period (orbit extent, phase portrait, spectra, response
    /// measures; default 32, for `orbit` 128 so that its phase portrait is smooth).
    #[arg(long, value_parser = count, allow_hyphen_values = true)]
    pub samples_per_period: Option<usize>,
}

impl SweepArgs {
    /// The parameters a sweep sets itself (refused in `--set`).
    pub fn reserved(&self) -> Vec<Reserved> {
        let mut r = vec![
            Reserved {
                name: "load_source",
                instead: "choose the load with --load",
            },
            Reserved {
                name: "solver",
                instead: "choose the integrator with --solver",
            },
            Reserved {
                name: "omega_const",
                instead: "the carrier speed follows Ω",
            },
        ];
        if self.load == LoadChoice::Cyclic && self.fluct_ratio.is_some() {
            r.push(Reserved {
                name: "cyclic_frequency",
                instead: "from --fluct-ratio; leave that out to use this value",
            });
        }
        if self.wind_sample_periods.is_some() {
            r.push(Reserved {
                name: "wind_sample_period",
                instead: "from --wind-sample-periods; leave that out to use this value",
            });
        }
        r
    }

    /// The sweep setup for the validated configuration `config`, with
    /// `default_samples` samples per period unless --samples-per-period is given and
    /// a convergence check of `check` periods (0: none; only with `lyapunov`).
    pub fn setup(
        &self,
        config: &Config,
        lyapunov: bool,
        default_samples: usize,
        check: usize,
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
        if config.params.b_sp <= 0.0 {
            return Err(CliError::Usage(format!(
                "b_sp = {}: the sweeps' displacement X = x/b_sp needs b_sp > 0; allowed \
                 (0, {}] m",
                config.params.b_sp,
                crate::model::ranges::B_SP.max
            )));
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
            check: if lyapunov { check } else { 0 },
            asymmetry: if self.symmetric {
                0.0
            } else {
                PLANET_ASYMMETRY
            },
        })
    }
}

/// The Ω grid of a sweep (`bifurcation`, `spectrum3d`).
#[derive(Args, Clone, Debug, PartialEq)]
pub struct GridArgs {
    /// Smallest Ω.
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    pub omega_min: f64,
    /// Largest Ω.
    #[arg(long, default_value_t = 4.0, allow_hyphen_values = true)]
    pub omega_max: f64,
    /// Number of Ω values (equally spaced).
    #[arg(long, default_value_t = 400, value_parser = count, allow_hyphen_values = true)]
    pub points: usize,
}

impl GridArgs {
    /// The validated grid.
    pub fn grid(&self) -> Result<OmegaGrid, CliError> {
        OmegaGrid::new(self.omega_min, self.omega_max, self.points)
    }
}
