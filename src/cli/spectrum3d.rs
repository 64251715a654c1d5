//! `spectrum3d`: amplitude spectra of the relative displacement over Ω, with the
//! frequency in orders of the mesh frequency (the paper's Figures 7b, 9b, 11b).
//!
//! At each Ω, `X = x_sp1/b_sp` is sampled `samples_per_period` times per mesh period
//! over the sampled window (`sampled` periods, so the resolution is `1/sampled`
//! order) and its Hann-windowed amplitude spectrum computed
//! ([`amplitude_spectrum`]); frequencies are orders `f/f_mesh`. The spectrum is
//! reduced to fixed order bins of width `--order-step` centred on `j·step`
//! (`j = 0..=max_order/step`, so every integer order is a bin centre), each keeping
//! the largest amplitude inside it, so the output per Ω has a fixed size.
//!
//! Files: `spectrum3d.csv`, long (`Omega, order, amplitude`) or wide (`Omega`, then
//! one column per bin named `A_<order>`), and `spectrum3d.png`, a heat map of the
//! amplitude (log colour scale) over Ω and order. The heat map has at most
//! [`MAX_COLUMNS`] columns; larger grids are merged by taking the maximum over
//! neighbouring Ω, so memory is bounded whatever the grid size.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use crate::analysis::csv::CsvWriter;
use crate::analysis::plot::{heat_map, Grid, Labels};
use crate::analysis::spectrum::amplitude_spectrum;

use super::bifurcation::describe;
use super::common::{CommonArgs, GridArgs, SweepArgs};
use super::sweep::{sweep, PointResult};
use super::{io_error, CliError};

/// Largest number of Ω columns of the heat map.
pub const MAX_COLUMNS: usize = 1000;

/// Layout of `spectrum3d.csv`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum CsvLayout {
    /// One row per (Ω, order bin).
    Long,
    /// One row per Ω, one column per order bin.
    Wide,
}

/// Options of `spectrum3d`.
#[derive(Args, Clone, Debug, PartialEq)]
pub struct Spectrum3dArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    #[command(flatten)]
    pub sweep: SweepArgs,
    #[command(flatten)]
    pub grid: GridArgs,
    /// Highest order of the mesh frequency shown.
    #[arg(long, default_value_t = 5.0)]
    pub max_order: f64,
    /// Width of the order bins.
    #[arg(long, default_value_t = 0.02)]
    pub order_step: f64,
    /// CSV layout.
    #[arg(long, value_enum, default_value = "long")]
    pub format: CsvLayout,
    /// Decades of the colour scale below the largest amplitude.
    #[arg(long, default_value_t = 4.0)]
    pub decades: f64,
}

/// What `spectrum3d` wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum3dReport {
    pub points: usize,
    pub bins: usize,
    pub rows: u64,
    pub files: Vec<PathBuf>,
}

impl std::fmt::Display for Spectrum3dReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "spectrum3d: {} Ω values × {} order bins, {} rows; wrote {}",
            self.points,
            self.bins,
            self.rows,
            super::file_list(&self.files)
        )
    }
}

/// The largest amplitude in each of `bins` order bins of width `step` centred on
/// `j·step`, of the spectrum of `x` sampled `per_period` times per mesh period.
pub fn binned_spectrum(x: &[f64], per_period: usize, step: f64, bins: usize) -> Vec<f64> {
    let spectrum = amplitude_spectrum(x, per_period as f64);
    let mut out = vec![0.0_f64; bins];
    for (order, a) in spectrum.frequencies.iter().zip(&spectrum.amplitudes) {
        let j = (order / step).round();
        if j >= 0.0 && (j as usize) < bins {
            let b = &mut out[j as usize];
            *b = b.max(*a);
        }
    }
    out
}

/// Runs `spectrum3d`.
pub fn run(args: &Spectrum3dArgs) -> Result<Spectrum3dReport, CliError> {
    let config = args.common.config()?;
    let mut setup = args.sweep.setup(&config, false, 32)?;
    setup.keep_series = true;
    let grid = args.grid.grid()?;
    if !(args.order_step > 0.0 && args.max_order >= args.order_step) {
        return Err(CliError::Usage(format!(
            "need 0 < --order-step <= --max-order, got {} and {}",
            args.order_step, args.max_order
        )));
    }
    let bins = (args.max_order / args.order_step).round() as usize + 1;
    let orders: Vec<f64> = (0..bins).map(|j| j as f64 * args.order_step).collect();
    let csv_path = args.common.out.join("spectrum3d.csv");
    let png_path = args.common.out.join("spectrum3d.png");
    let wide_header: Vec<String> = orders.iter().map(|o| format!("A_{o:.4}")).collect();
    let header: Vec<&str> = match args.format {
        CsvLayout::Long => vec!["Omega", "order", "amplitude"],
        CsvLayout::Wide => std::iter::once("Omega")
            .chain(wide_header.iter().map(String::as_str))
            .collect(),
    };
    let mut csv = CsvWriter::create(&csv_path, &header).map_err(io_error(&csv_path))?;
    let columns = grid.points.min(MAX_COLUMNS);
    let mut column_omega = vec![f64::NAN; columns];
    let mut heat = vec![0.0_f64; columns * bins];
    let per_period = setup.samples_per_period;
    let step = args.order_step;
    sweep(
        &setup,
        &grid,
        args.sweep.threads,
        |r: PointResult| {
            let x: Vec<f64> = r.series.iter().map(|p| p[0]).collect();
            (r.omega, binned_spectrum(&x, per_period, step, bins))
        },
        |i, (omega, amplitudes)| {
            match args.format {
                CsvLayout::Long => {
                    for (o, a) in orders.iter().zip(&amplitudes) {
                        csv.write_values(&[omega, *o, *a])
                            .map_err(io_error(&csv_path))?;
                    }
                }
                CsvLayout::Wide => {
                    let mut row = Vec::with_capacity(bins + 1);
                    row.push(omega);
                    row.extend(&amplitudes);
                    csv.write_values(&row).map_err(io_error(&csv_path))?;
                }
            }
            let c = i * columns / grid.points;
            if column_omega[c].is_nan() {
                column_omega[c] = omega;
            }
            for (j, a) in amplitudes.iter().enumerate() {
                let cell = &mut heat[j * columns + c];
                *cell = cell.max(*a);
            }
            Ok(())
        },
    )?;
    let rows = csv.rows();
    csv.finish().map_err(io_error(&csv_path))?;
    let title = format!(
        "Amplitude spectrum of X over Ω, {}",
        describe(&args.common, &args.sweep, &config.params)
    );
    heat_map(
        &png_path,
        (1400, 800),
        Labels {
            title: &title,
            x: "Ω (dimensionless mesh frequency)",
            y: "frequency / f_mesh",
        },
        Grid {
            x: &column_omega,
            y: &orders,
            values: &heat,
            decades: args.decades,
            value_label: "amplitude of X",
        },
    )?;
    Ok(Spectrum3dReport {
        points: grid.points,
        bins,
        rows,
        files: vec![csv_path, png_path],
    })
}
