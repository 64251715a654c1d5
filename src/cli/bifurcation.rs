//! `bifurcation`: stroboscopic bifurcation diagram over Ω with the largest Lyapunov
//! exponent and an objective motion class per Ω (the paper's Figures 7a, 9a, 11a).
//!
//! Files in `--out`:
//! - `bifurcation.csv`: `Omega, k, X, dX_dtau` (all dimensionless, unit `1`; see
//!   [`super::columns`]), one row per Poincaré point
//!   (`k = 0..sampled−1`, at `t = (transient + k + 1) T`);
//! - `bifurcation_summary.csv`: `Omega, lambda_per_period, lambda_per_second,
//!   class, period` (`class` a [`Motion`] label; `period` its `n` for period-n
//!   motion, 0 otherwise);
//! - `bifurcation.png`: `X` against Ω, coloured by class, with a legend.
//!
//! Rows are written as the sweep proceeds, in Ω order. The chart is drawn at the end
//! from a bounded buffer of at most [`PLOT_BUDGET`] points (per Ω an evenly spaced
//! subset of its Poincaré points when the grid is large).

use std::path::PathBuf;

use clap::Args;

use crate::analysis::classify::Motion;
use crate::analysis::csv::Field;
use crate::analysis::plot::{scatter_chart, Labels, Points};

use super::common::{check_size, CommonArgs, GridArgs, LoadChoice, SweepArgs};
use super::output::OutputFiles;
use super::sweep::{sweep, PointResult};
use super::{io_error, CliError};

/// Largest number of points the chart keeps.
pub const PLOT_BUDGET: usize = 400_000;

/// Class groups of the chart and of the summary windows.
pub const CLASS_NAMES: [&str; 6] = [
    "period-1",
    "period-2",
    "period-n (n ≥ 3)",
    "quasi-periodic",
    "chaotic",
    "random, stable",
];

/// The chart's class group of a motion.
pub fn class_group(m: Motion) -> usize {
    match m {
        Motion::Periodic(1) => 0,
        Motion::Periodic(2) => 1,
        Motion::Periodic(_) => 2,
        Motion::QuasiPeriodic => 3,
        Motion::Chaotic => 4,
        Motion::RandomStable => 5,
    }
}

/// Options of `bifurcation`.
#[derive(Args, Clone, Debug, PartialEq)]
pub struct BifurcationArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    #[command(flatten)]
    pub sweep: SweepArgs,
    #[command(flatten)]
    pub grid: GridArgs,
}

/// A run of consecutive Ω values in one class group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    pub group: usize,
    pub from: f64,
    pub to: f64,
    pub count: usize,
}

/// What `bifurcation` wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct BifurcationReport {
    pub points: usize,
    pub rows: u64,
    /// Consecutive runs of Ω per class group, in Ω order.
    pub windows: Vec<Window>,
    pub files: Vec<PathBuf>,
}

impl BifurcationReport {
    /// Number of Ω values in each class group.
    pub fn counts(&self) -> [usize; CLASS_NAMES.len()] {
        let mut c = [0; CLASS_NAMES.len()];
        for w in &self.windows {
            c[w.group] += w.count;
        }
        c
    }
}

impl std::fmt::Display for BifurcationReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "bifurcation: {} Ω values, {} Poincaré rows; wrote {}",
            self.points,
            self.rows,
            super::file_list(&self.files)
        )?;
        let counts = self.counts();
        for (g, name) in CLASS_NAMES.iter().enumerate() {
            if counts[g] == 0 {
                continue;
            }
            let runs: Vec<String> = self
                .windows
                .iter()
                .filter(|w| w.group == g)
                .map(|w| format!("{:.3}–{:.3}", w.from, w.to))
                .collect();
            let shown = runs.len().min(8);
            let more = if runs.len() > shown {
                format!(" … (+{} more)", runs.len() - shown)
            } else {
                String::new()
            };
            write!(
                f,
                "\n  {name}: {} Ω in {}{more}",
                counts[g],
                runs[..shown].join(", ")
            )?;
        }
        Ok(())
    }
}

/// Title fragment naming the load and stiffness ratio.
pub fn describe(sweep: &SweepArgs, ki: f64) -> String {
    let load = match sweep.load {
        LoadChoice::Cyclic => "cyclic load",
        LoadChoice::Wind => "Weibull wind load",
    };
    format!("{load}, ki = {ki}")
}

/// Runs `bifurcation`.
pub fn run(args: &BifurcationArgs) -> Result<BifurcationReport, CliError> {
    let config = args
        .common
        .config("bifurcation", [], &args.sweep.reserved())?;
    let setup = args.sweep.setup(&config, true)?;
    let grid = args.grid.grid()?;
    let points_header = ["Omega [1]", "k [1]", "X [1]", "dX_dtau [1]"];
    check_size(
        "bifurcation.csv",
        grid.points as f64 * setup.sampled as f64,
        points_header.len(),
        "--points or --sampled",
        args.common.allow_large,
    )?;
    let mut files = OutputFiles::begin(&args.common.out)?;
    let (mut points_csv, points_path) = files.csv("bifurcation.csv", &points_header)?;
    let (mut summary_csv, summary_path) = files.csv(
        "bifurcation_summary.csv",
        &[
            "Omega [1]",
            "lambda_per_period [1]",
            "lambda_per_second [1/s]",
            "class",
            "period [1]",
        ],
    )?;
    let png = files.file("bifurcation.png")?;
    let per_omega = (PLOT_BUDGET / grid.points).clamp(1, setup.sampled);
    let (mut px, mut py, mut pc) = (Vec::new(), Vec::new(), Vec::new());
    let mut windows: Vec<Window> = Vec::new();
    sweep(
        &setup,
        &grid,
        args.sweep.threads,
        |r: PointResult| r,
        |_, r| {
            let motion = r
                .motion
                .expect("the sweep classifies when it estimates the exponent");
            for (k, p) in r.poincare.iter().enumerate() {
                points_csv
                    .write_values(&[r.omega, k as f64, p[0], p[1]])
                    .map_err(io_error(&points_path))?;
            }
            let label = motion.label();
            let period = match motion {
                Motion::Periodic(n) => n as i64,
                _ => 0,
            };
            summary_csv
                .write_row(&[
                    Field::Num(r.omega),
                    Field::Num(r.lyapunov_per_period.unwrap_or(f64::NAN)),
                    Field::Num(r.lyapunov_per_second().unwrap_or(f64::NAN)),
                    Field::Text(&label),
                    Field::Int(period),
                ])
                .map_err(io_error(&summary_path))?;
            let group = class_group(motion);
            let n = r.poincare.len();
            for j in 0..per_omega.min(n) {
                let p = r.poincare[j * n / per_omega.min(n)];
                px.push(r.omega);
                py.push(p[0]);
                pc.push(group);
            }
            match windows.last_mut() {
                Some(w) if w.group == group => {
                    w.to = r.omega;
                    w.count += 1;
                }
                _ => windows.push(Window {
                    group,
                    from: r.omega,
                    to: r.omega,
                    count: 1,
                }),
            }
            Ok(())
        },
    )?;
    let rows = points_csv.rows();
    points_csv.finish().map_err(io_error(&points_path))?;
    summary_csv.finish().map_err(io_error(&summary_path))?;
    let title = format!(
        "Bifurcation diagram, {}",
        describe(&args.sweep, config.params.ki)
    );
    scatter_chart(
        &png.temp,
        (1400, 800),
        Labels {
            title: &title,
            x: "Ω (dimensionless mesh frequency)",
            y: "X = x_sp1 / b_sp at t = kT",
        },
        Points {
            x: &px,
            y: &py,
            class: Some(&pc),
            class_names: &CLASS_NAMES,
            radius: 1,
        },
    )?;
    Ok(BifurcationReport {
        points: grid.points,
        rows,
        windows,
        files: files.commit()?,
    })
}
