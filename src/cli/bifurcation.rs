//! `bifurcation`: stroboscopic bifurcation diagram over Ω with the largest Lyapunov
//! exponent, an objective motion class and the response measures per Ω (the paper's
//! Figures 7a, 9a, 11a), from independent runs or as a continuation up and down.
//!
//! Files in `--out`:
//! - `bifurcation.csv`: `Omega, k, X, dX_dtau, X_rp, dX_rp_dtau, sweep` (the numbers
//!   dimensionless, unit `1`; see [`super::columns`]), one row per Poincaré point (`k = 0..sampled−1` of the reported window; `X_rp = x_rp1/b_c`;
//!   `sweep` = `independent`, `up` or `down`);
//! - `bifurcation_summary.csv`: `Omega, lambda_per_period, lambda_per_second,
//!   lambda_se_per_period, class, period, converged, class_first, sweep`
//!   (`lambda_se_per_period` the exponent's standard error by batch means, for
//!   judging how firm the class is; `class` a [`Motion`] label of the
//!   reported window; `period` its `n` for period-n motion, 0 otherwise, counted in
//!   periods of the forcing: `T`, or `qT` for a load at `p/q` of the mesh frequency,
//!   while the exponent and the Poincaré rows stay per `T`;
//!   `converged` 1/0 whether the convergence-check window agreed with the first,
//!   empty without a check; `class_first` the first window's class), then per mesh
//!   `m` in sp1..3, rp1..3 the response measures of
//!   [`response`](crate::analysis::response): `Kv_m` (dynamic factor),
//!   `dte_rms_m [m]`, `dte_pp_m [m]`, `contact_loss_m`, `back_contact_m` (fractions
//!   of the samples) and `regime_m` (`no-impact`, `single-sided`, `double-sided`);
//! - `bifurcation.png`: `X` and `X_rp` against Ω, coloured by class (points whose
//!   check failed as *not converged*), one row per sweep direction;
//! - `response.png`: dynamic factor, transmission error, contact loss and impact
//!   regime of the first sun– and ring–planet meshes against Ω.
//!
//! Independent runs are written as the sweep proceeds, in Ω order; a continuation
//! (`--continuation`) runs up and down (on two threads), each Ω starting from the
//! previous one's end state, and writes both. The chart is drawn at the end from a
//! bounded buffer of at most [`PLOT_BUDGET`] points (per Ω an evenly spaced subset
//! of its Poincaré points when the grid is large).

use std::path::{Path, PathBuf};

use clap::Args;

use crate::analysis::classify::Motion;
use crate::analysis::csv::{CsvWriter, Field};
use crate::analysis::plot::{save_png, Labels, Panel, Points, Series};
use crate::model::{Params, PLANETS};

use super::common::{
    check_memory, check_size, CheckArgs, CommonArgs, GridArgs, LoadChoice, SweepArgs, ThreadArgs,
};
use super::output::OutputFiles;
use super::sweep::{continuation, sweep, workers, Direction, OmegaGrid, PointResult, SWEEP_WINDOW};
use super::{io_error, CliError};

/// Largest number of points the chart keeps.
pub const PLOT_BUDGET: usize = 400_000;

/// Class groups of the chart and of the summary windows.
pub const CLASS_NAMES: [&str; 8] = [
    "period-1",
    "period-2",
    "period-n (n ≥ 3)",
    "quasi-periodic",
    "chaotic",
    "random, stable",
    "random, neutral",
    "not converged",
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
        Motion::RandomNeutral => 6,
    }
}

/// The group of a result: its class, or *not converged* if its check failed.
fn result_group(r: &PointResult, motion: Motion) -> usize {
    if r.converged() == Some(false) {
        CLASS_NAMES.len() - 1
    } else {
        class_group(motion)
    }
}

/// Mesh names in the order of [`PointResult::measures`].
pub const MESH_NAMES: [&str; 2 * PLANETS] = ["sp1", "sp2", "sp3", "rp1", "rp2", "rp3"];

/// Options of `bifurcation`.
#[derive(Args, Clone, Debug, PartialEq)]
pub struct BifurcationArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    #[command(flatten)]
    pub sweep: SweepArgs,
    #[command(flatten)]
    pub check: CheckArgs,
    #[command(flatten)]
    pub threads: ThreadArgs,
    #[command(flatten)]
    pub grid: GridArgs,
    /// Continuation up and down in Ω (each Ω from the previous end state) instead of
    /// independent runs from equilibrium.
    #[arg(long)]
    pub continuation: bool,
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
    /// Consecutive runs of Ω per class group, in Ω order (independent runs, or the
    /// upward continuation).
    pub windows: Vec<Window>,
    /// The same for the downward continuation (empty without one).
    pub windows_down: Vec<Window>,
    /// Points whose convergence check failed (both directions).
    pub unconverged: usize,
    pub files: Vec<PathBuf>,
}

/// Number of Ω values in each class group of `windows`.
pub fn group_counts(windows: &[Window]) -> [usize; CLASS_NAMES.len()] {
    let mut c = [0; CLASS_NAMES.len()];
    for w in windows {
        c[w.group] += w.count;
    }
    c
}

/// Appends `omega` in `group` to the runs of `windows` (Ω in increasing order).
fn push_window(windows: &mut Vec<Window>, group: usize, omega: f64) {
    match windows.last_mut() {
        Some(w) if w.group == group => {
            w.to = omega;
            w.count += 1;
        }
        _ => windows.push(Window {
            group,
            from: omega,
            to: omega,
            count: 1,
        }),
    }
}

fn write_windows(
    f: &mut std::fmt::Formatter<'_>,
    heading: &str,
    windows: &[Window],
) -> std::fmt::Result {
    if !heading.is_empty() {
        write!(f, "\n {heading}:")?;
    }
    let counts = group_counts(windows);
    for (g, name) in CLASS_NAMES.iter().enumerate() {
        if counts[g] == 0 {
            continue;
        }
        let runs: Vec<String> = windows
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

impl BifurcationReport {
    /// Number of Ω values in each class group (independent runs or upward sweep).
    pub fn counts(&self) -> [usize; CLASS_NAMES.len()] {
        group_counts(&self.windows)
    }
}

impl std::fmt::Display for BifurcationReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "bifurcation: {} Ω values, {} Poincaré rows, {} not converged; wrote {}",
            self.points,
            self.rows,
            self.unconverged,
            super::file_list(&self.files)
        )?;
        if self.windows_down.is_empty() {
            write_windows(f, "", &self.windows)
        } else {
            write_windows(f, "up", &self.windows)?;
            write_windows(f, "down", &self.windows_down)
        }
    }
}

/// Title fragment naming the parameter set: load, stiffness ratio and every
/// `--set` assignment.
pub fn describe(common: &CommonArgs, sweep: &SweepArgs, params: &Params) -> String {
    let load = match sweep.load {
        LoadChoice::Cyclic => match sweep.fluct_ratio {
            Some(r) => format!("cyclic load at {r} f_mesh"),
            None => format!("cyclic load at {} Hz", params.cyclic_frequency),
        },
        LoadChoice::Wind => match sweep.wind_sample_periods {
            Some(n) => format!("Weibull wind load (new sample every {n} T)"),
            None => "Weibull wind load".to_string(),
        },
    };
    let mut text = format!("{load}, ki = {}", params.ki);
    for s in &common.set {
        text.push_str(", ");
        text.push_str(s);
    }
    text
}

/// The CSV writers and the plot buffers of a run.
struct Output {
    points_path: PathBuf,
    summary_path: PathBuf,
    points_csv: CsvWriter<std::fs::File>,
    summary_csv: CsvWriter<std::fs::File>,
    per_omega: usize,
}

/// Plot data of one sweep direction.
#[derive(Default)]
struct Plotted {
    x: Vec<f64>,
    y_sp: Vec<f64>,
    y_rp: Vec<f64>,
    class: Vec<usize>,
    omega: Vec<f64>,
    kv: [Vec<f64>; 2],
    rms: [Vec<f64>; 2],
    pp: [Vec<f64>; 2],
    loss: [Vec<f64>; 2],
    regime: [Vec<f64>; 2],
    windows: Vec<Window>,
    unconverged: usize,
}

fn summary_header() -> Vec<String> {
    let mut h: Vec<String> = [
        "Omega [1]",
        "lambda_per_period [1]",
        "lambda_per_second [1/s]",
        "lambda_se_per_period [1]",
        "class",
        "period [1]",
        "converged [1]",
        "class_first",
        "sweep",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for m in MESH_NAMES {
        h.extend([
            format!("Kv_{m} [1]"),
            format!("dte_rms_{m} [m]"),
            format!("dte_pp_{m} [m]"),
            format!("contact_loss_{m} [1]"),
            format!("back_contact_{m} [1]"),
            format!("regime_{m}"),
        ]);
    }
    h
}

/// The header of `bifurcation.csv`.
const POINTS_HEADER: [&str; 7] = [
    "Omega [1]",
    "k [1]",
    "X [1]",
    "dX_dtau [1]",
    "X_rp [1]",
    "dX_rp_dtau [1]",
    "sweep",
];

impl Output {
    fn create(
        files: &mut OutputFiles,
        grid: &OmegaGrid,
        sampled: usize,
    ) -> Result<Output, CliError> {
        let (points_csv, points_path) = files.csv("bifurcation.csv", &POINTS_HEADER)?;
        let (summary_csv, summary_path) =
            files.csv("bifurcation_summary.csv", &summary_header())?;
        Ok(Output {
            points_path,
            summary_path,
            points_csv,
            summary_csv,
            per_omega: (PLOT_BUDGET / grid.points).clamp(1, sampled),
        })
    }

    /// Writes one result and adds it to the plot data.
    fn write(&mut self, r: &PointResult, sweep: &str, plot: &mut Plotted) -> Result<(), CliError> {
        let motion = r
            .motion
            .expect("the sweep classifies when it estimates the exponent");
        for (k, (p, q)) in r.poincare.iter().zip(&r.poincare_rp).enumerate() {
            self.points_csv
                .write_row(&[
                    Field::Num(r.omega),
                    Field::Int(k as i64),
                    Field::Num(p[0]),
                    Field::Num(p[1]),
                    Field::Num(q[0]),
                    Field::Num(q[1]),
                    Field::Text(sweep),
                ])
                .map_err(io_error(&self.points_path))?;
        }
        let label = motion.label();
        let first = r.first_motion.map(|m| m.label()).unwrap_or_default();
        let period = match motion {
            Motion::Periodic(n) => n as i64,
            _ => 0,
        };
        let converged = match r.converged() {
            Some(c) => Field::Int(i64::from(c)),
            None => Field::Text(""),
        };
        let mut row = vec![
            Field::Num(r.omega),
            Field::Num(r.lyapunov_per_period.unwrap_or(f64::NAN)),
            Field::Num(r.lyapunov_per_second().unwrap_or(f64::NAN)),
            Field::Num(r.lyapunov_std_error_per_period.unwrap_or(f64::NAN)),
            Field::Text(&label),
            Field::Int(period),
            converged,
            Field::Text(&first),
            Field::Text(sweep),
        ];
        for m in &r.measures {
            row.extend([
                Field::Num(m.dynamic_factor),
                Field::Num(m.dte_rms),
                Field::Num(m.dte_peak_to_peak),
                Field::Num(m.contact_loss),
                Field::Num(m.back_contact),
                Field::Text(m.regime.label()),
            ]);
        }
        self.summary_csv
            .write_row(&row)
            .map_err(io_error(&self.summary_path))?;
        let group = result_group(r, motion);
        if group == CLASS_NAMES.len() - 1 {
            plot.unconverged += 1;
        }
        let n = r.poincare.len();
        let shown = self.per_omega.min(n);
        for j in 0..shown {
            plot.x.push(r.omega);
            plot.y_sp.push(r.poincare[j * n / shown][0]);
            plot.y_rp.push(r.poincare_rp[j * n / shown][0]);
            plot.class.push(group);
        }
        plot.omega.push(r.omega);
        for (c, mesh) in [0, PLANETS].into_iter().enumerate() {
            let m = &r.measures[mesh];
            plot.kv[c].push(m.dynamic_factor);
            plot.rms[c].push(m.dte_rms * 1e6);
            plot.pp[c].push(m.dte_peak_to_peak * 1e6);
            plot.loss[c].push(m.contact_loss);
            plot.regime[c].push(m.regime.code() as f64);
        }
        push_window(&mut plot.windows, group, r.omega);
        Ok(())
    }
}

/// Runs `bifurcation`.
pub fn run(args: &BifurcationArgs) -> Result<BifurcationReport, CliError> {
    let config = args
        .common
        .config("bifurcation", [], &args.sweep.reserved())?;
    let setup = args
        .sweep
        .setup(&config, true, 32, args.check.check_periods)?;
    let grid = args.grid.grid()?;
    setup.check_grid(&grid)?;
    let directions = if args.continuation { 2.0 } else { 1.0 };
    setup.check_work(
        "bifurcation",
        directions * grid.points as f64,
        "--points, --transient, --sampled or --check-periods",
        args.common.allow_large,
    )?;
    check_size(
        "bifurcation.csv",
        directions * grid.points as f64 * setup.sampled as f64,
        POINTS_HEADER.len(),
        "--points or --sampled",
        args.common.allow_large,
    )?;
    // Held at once: the samples of the points running, and the results waiting to
    // be written (a continuation keeps every result of both directions); per result
    // its Poincaré points and about 1 kB of measures, per Ω about 200 bytes of plot
    // data, and at most PLOT_BUDGET plotted points of 32 bytes per direction.
    let result = setup.sample_bytes() + 1e3;
    let points = grid.points as f64;
    let (running, waiting) = if args.continuation {
        (2.0, 2.0 * points)
    } else {
        let w = (workers(args.threads.threads) as f64).min(points);
        (w, (SWEEP_WINDOW as f64 * w).min(points))
    };
    check_memory(
        "bifurcation",
        running * setup.sample_bytes()
            + waiting * result
            + directions * (200.0 * points + 32.0 * PLOT_BUDGET as f64),
        "the Poincaré points of every Ω running or waiting to be written",
        "--sampled, --threads or --points",
        args.common.allow_large,
    )?;
    let mut files = OutputFiles::begin(&args.common.out)?;
    let mut output = Output::create(&mut files, &grid, setup.sampled)?;
    let png = files.file("bifurcation.png")?;
    let response_png = files.file("response.png")?;
    let mut plots: Vec<(&str, Plotted)> = Vec::new();
    if args.continuation {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(args.threads.threads.unwrap_or(2).min(2))
            .build()
            .map_err(|e| CliError::Usage(format!("thread pool: {e}")))?;
        let (up, down) = pool.install(|| {
            rayon::join(
                || continuation(&setup, &grid, Direction::Up),
                || continuation(&setup, &grid, Direction::Down),
            )
        });
        for (direction, results) in [(Direction::Up, up?), (Direction::Down, down?)] {
            let mut plot = Plotted::default();
            // Both directions are written (and their windows counted) in Ω order.
            let mut sorted: Vec<&PointResult> = results.iter().collect();
            sorted.sort_by(|a, b| a.omega.total_cmp(&b.omega));
            for r in sorted {
                output.write(r, direction.label(), &mut plot)?;
            }
            plots.push((direction.label(), plot));
        }
    } else {
        let mut plot = Plotted::default();
        sweep(
            &setup,
            &grid,
            args.threads.threads,
            |r: PointResult| r,
            |_, r| output.write(&r, "independent", &mut plot),
        )?;
        plots.push(("independent", plot));
    }
    let rows = output.points_csv.rows();
    output
        .points_csv
        .finish()
        .map_err(io_error(&output.points_path))?;
    output
        .summary_csv
        .finish()
        .map_err(io_error(&output.summary_path))?;
    let what = describe(&args.common, &args.sweep, &config.params);
    draw_bifurcation(&png.temp, &what, &plots, grid.points)?;
    draw_response(&response_png.temp, &what, &plots)?;
    let unconverged = plots.iter().map(|p| p.1.unconverged).sum();
    let mut plots = plots.into_iter();
    let windows = plots.next().map(|p| p.1.windows).unwrap_or_default();
    let windows_down = plots.next().map(|p| p.1.windows).unwrap_or_default();
    Ok(BifurcationReport {
        points: grid.points,
        rows,
        windows,
        windows_down,
        unconverged,
        files: files.commit()?,
    })
}

/// Marker radius of the bifurcation chart for a grid of `points` Ω values.
fn bifurcation_radius(points: usize) -> u32 {
    match points {
        0..=60 => 4,
        61..=400 => 2,
        _ => 1,
    }
}

fn draw_bifurcation(
    path: &Path,
    what: &str,
    plots: &[(&str, Plotted)],
    points: usize,
) -> Result<(), CliError> {
    let titles: Vec<[String; 2]> = plots
        .iter()
        .map(|(sweep, _)| {
            let how = if *sweep == "independent" {
                String::new()
            } else {
                format!(" (continuation {sweep})")
            };
            [
                format!("Bifurcation diagram, sun–planet mesh{how}: {what}"),
                format!("Ring–planet mesh{how}"),
            ]
        })
        .collect();
    let radius = bifurcation_radius(points);
    let mut panels = Vec::new();
    for ((_, p), t) in plots.iter().zip(&titles) {
        for (title, y, label) in [
            (&t[0], &p.y_sp, "X = x_sp1 / b_c at t = kT"),
            (&t[1], &p.y_rp, "X_rp = x_rp1 / b_c at t = kT"),
        ] {
            panels.push(Panel::Scatter {
                labels: Labels {
                    title,
                    x: "Ω (dimensionless mesh frequency)",
                    y: label,
                },
                points: Points {
                    x: &p.x,
                    y,
                    class: Some(&p.class),
                    class_names: &CLASS_NAMES,
                    radius,
                },
            });
        }
    }
    let rows = plots.len();
    save_png(path, (1400, 600 * rows as u32), (rows, 2), &panels)?;
    Ok(())
}

fn draw_response(path: &Path, what: &str, plots: &[(&str, Plotted)]) -> Result<(), CliError> {
    let names: Vec<[String; 2]> = plots
        .iter()
        .map(|(sweep, _)| {
            let suffix = if *sweep == "independent" {
                String::new()
            } else {
                format!(" {sweep}")
            };
            [format!("sp1{suffix}"), format!("rp1{suffix}")]
        })
        .collect();
    let series = |pick: fn(&Plotted) -> &[Vec<f64>; 2]| -> Vec<Series> {
        plots
            .iter()
            .zip(&names)
            .flat_map(|((_, p), n)| {
                (0..2).map(move |c| Series {
                    name: &n[c],
                    x: &p.omega,
                    y: &pick(p)[c],
                })
            })
            .collect()
    };
    let kv = series(|p| &p.kv);
    let rms = series(|p| &p.rms);
    let pp = series(|p| &p.pp);
    let loss = series(|p| &p.loss);
    let regime = series(|p| &p.regime);
    let title = format!("(a) Dynamic factor K_v = F_max / F_static: {what}");
    let x = "Ω (dimensionless mesh frequency)";
    let panels = [
        Panel::Lines {
            labels: Labels {
                title: &title,
                x,
                y: "K_v",
            },
            series: &kv,
        },
        Panel::Lines {
            labels: Labels {
                title: "(b) RMS dynamic transmission error",
                x,
                y: "RMS of x − x̄ [µm]",
            },
            series: &rms,
        },
        Panel::Lines {
            labels: Labels {
                title: "(c) Peak-to-peak dynamic transmission error",
                x,
                y: "max x − min x [µm]",
            },
            series: &pp,
        },
        Panel::Lines {
            labels: Labels {
                title: "(d) Contact loss (time in the backlash gap)",
                x,
                y: "fraction of time with |x| ≤ b",
            },
            series: &loss,
        },
        Panel::Lines {
            labels: Labels {
                title: "(e) Impact regime: 0 none, 1 single-sided, 2 double-sided",
                x,
                y: "regime",
            },
            series: &regime,
        },
    ];
    save_png(path, (1400, 1200), (3, 2), &panels)?;
    Ok(())
}
