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
//! The same is done for `X_rp = x_rp1/b_c`: the ring–planet meshes carry the modes
//! that the sun–planet mesh hardly sees.
//!
//! Files: `spectrum3d.csv`, long (`Omega, order, amplitude, amplitude_rp`) or wide
//! (`Omega`, then one column per bin named `A_<order>`, then `Arp_<order>`), all
//! dimensionless (unit `1`, see [`super::columns`]), and
//! `spectrum3d.png`: heat maps of the amplitude (log colour scale) over Ω and order
//! and over Ω and frequency in Hz (`order · f_mesh(Ω)`, `f_mesh = Ω ωn/2π`), for
//! both meshes, with the natural frequencies `f_j` of the linearised model
//! ([`modes`]) and their sub- and super-harmonics `f_j/2`, `2 f_j` overlaid (as the
//! orders `h f_j/f_mesh(Ω)` on the order maps), each mode labelled with the meshes
//! that store most of its strain energy. The heat maps have at most
//! [`MAX_COLUMNS`] columns; larger grids are merged by taking the maximum over
//! neighbouring Ω, so memory is bounded whatever the grid size.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use std::f64::consts::PI;

use crate::analysis::plot::{save_png, Grid, Labels, Panel, Series};
use crate::analysis::spectrum::amplitude_spectrum;
use crate::model::modes::{modes, Mode};
use crate::model::{Derived, PLANETS};

use super::bifurcation::describe;
use super::columns::column;
use super::common::{
    amount, check_max_order, check_memory, check_size_of, zeros, CommonArgs, GridArgs, SweepArgs,
    ThreadArgs,
};
use super::output::OutputFiles;
use super::sweep::{sweep, workers, PointResult, SWEEP_WINDOW};
use super::{io_error, CliError};
use fmi2_export::compact::Compact;

/// Bytes per sample a spectrum takes while it is computed: the signal (8), the FFT
/// buffer (16), the FFT's plan and scratch (up to 72 for lengths with large prime
/// factors) and the spectrum (16).
pub const SPECTRUM_BYTES: f64 = 112.0;

/// Largest number of Ω columns of the heat map.
pub const MAX_COLUMNS: usize = 1000;

/// The most decades `--decades` may span.
const MAX_DECADES: f64 = 30.0;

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
    pub threads: ThreadArgs,
    #[command(flatten)]
    pub grid: GridArgs,
    /// Highest order of the mesh frequency shown.
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub max_order: f64,
    /// Width of the order bins.
    #[arg(long, default_value_t = 0.02, allow_hyphen_values = true)]
    pub order_step: f64,
    /// CSV layout.
    #[arg(long, value_enum, default_value = "long")]
    pub format: CsvLayout,
    /// Decades of the colour scale below the largest amplitude (at most 30).
    #[arg(long, default_value_t = 4.0, allow_hyphen_values = true)]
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
    let config = args
        .common
        .config("spectrum3d", [], &args.sweep.reserved())?;
    let mut setup = args.sweep.setup(&config, false, 32, 0)?;
    setup.keep_series = true;
    let grid = args.grid.grid()?;
    setup.check_grid(&grid)?;
    setup.check_work(
        "spectrum3d",
        grid.points as f64,
        "--points, --transient or --sampled",
        args.common.allow_large,
    )?;
    let (max_order, step) = (args.max_order, args.order_step);
    if !(step.is_finite() && step > 0.0) {
        return Err(CliError::Usage(format!(
            "--order-step {}: allowed a finite number in (0, --max-order {}]",
            Compact(step),
            Compact(max_order)
        )));
    }
    if !(max_order.is_finite() && max_order >= step) {
        return Err(CliError::Usage(format!(
            "--max-order {}: allowed a finite number ≥ --order-step {}",
            Compact(max_order),
            Compact(step)
        )));
    }
    check_max_order(max_order, Some(step), setup.samples_per_period)?;
    if !(args.decades > 0.0 && args.decades <= MAX_DECADES) {
        return Err(CliError::Usage(format!(
            "--decades {}: allowed a number in (0, {MAX_DECADES}] (below the largest \
             amplitude a double resolves about 16 decades)",
            Compact(args.decades)
        )));
    }
    // Sizes as real numbers first: nothing is counted or allocated before they pass.
    let bins = (max_order / step).round() + 1.0;
    let (rows, columns) = match args.format {
        CsvLayout::Long => (grid.points as f64 * bins, 4.0),
        CsvLayout::Wide => (grid.points as f64, 1.0 + 2.0 * bins),
    };
    check_size_of(
        "spectrum3d.csv",
        rows,
        columns,
        "--points, --max-order or raise --order-step",
        args.common.allow_large,
    )?;
    // Points running at once, and results waiting to be written.
    let points = grid.points as f64;
    let workers = (workers(args.threads.threads) as f64).min(points);
    let waiting = (SWEEP_WINDOW as f64 * workers).min(points);
    let samples = setup.sampled as f64 * setup.samples_per_period as f64;
    let heat_columns = grid.points.min(MAX_COLUMNS) as f64;
    check_memory(
        "spectrum3d",
        // Per worker its samples and, while a spectrum is taken, about 112 bytes per
        // sample more (signal, FFT buffer, plan and scratch, spectrum); the binned spectra
        // of both meshes of every result running or waiting; the four heat maps and
        // the bin centres; the wide layout's header and row.
        workers * (setup.sample_bytes() + SPECTRUM_BYTES * samples)
            + (workers + waiting) * 16.0 * bins
            + 32.0 * heat_columns * bins
            + 16.0 * bins
            + if args.format == CsvLayout::Wide {
                80.0 * bins
            } else {
                0.0
            },
        &format!(
            "--sampled × --samples-per-period samples per Ω on {workers} threads, {} order \
             bins",
            amount(bins)
        ),
        "--sampled, --samples-per-period, --threads or --max-order, or raise --order-step",
        args.common.allow_large,
    )?;
    // Within the address space (check_memory), so these counts fit a usize.
    let bins = bins as usize;
    let mut orders = zeros(bins, "the order bins")?;
    for (j, o) in orders.iter_mut().enumerate() {
        *o = j as f64 * step;
    }
    let header: Vec<String> = match args.format {
        CsvLayout::Long => vec![
            "Omega [1]".into(),
            "order [1]".into(),
            "amplitude [1]".into(),
            "amplitude_rp [1]".into(),
        ],
        CsvLayout::Wide => std::iter::once("Omega [1]".to_string())
            .chain(["A", "Arp"].iter().flat_map(|q| {
                orders
                    .iter()
                    .map(move |o| column(&format!("{q}_{o:.4}"), "1"))
            }))
            .collect(),
    };
    let mut files = OutputFiles::begin(&args.common.out)?;
    let (mut csv, csv_path) = files.csv("spectrum3d.csv", &header)?;
    let png = files.file("spectrum3d.png")?;
    let columns = grid.points.min(MAX_COLUMNS);
    let mut column_omega = vec![f64::NAN; columns];
    let mut heat = [
        zeros(columns * bins, "the heat maps")?,
        zeros(columns * bins, "the heat maps")?,
    ];
    let per_period = setup.samples_per_period;
    sweep(
        &setup,
        &grid,
        args.threads.threads,
        |r: PointResult| {
            let spectrum = |series: &[[f64; 2]]| {
                let x: Vec<f64> = series.iter().map(|p| p[0]).collect();
                binned_spectrum(&x, per_period, step, bins)
            };
            (r.omega, [spectrum(&r.series), spectrum(&r.series_rp)])
        },
        |i, (omega, amplitudes)| {
            match args.format {
                CsvLayout::Long => {
                    for ((o, a), b) in orders.iter().zip(&amplitudes[0]).zip(&amplitudes[1]) {
                        csv.write_values(&[omega, *o, *a, *b])
                            .map_err(io_error(&csv_path))?;
                    }
                }
                CsvLayout::Wide => {
                    let mut row = Vec::with_capacity(2 * bins + 1);
                    row.push(omega);
                    row.extend(&amplitudes[0]);
                    row.extend(&amplitudes[1]);
                    csv.write_values(&row).map_err(io_error(&csv_path))?;
                }
            }
            let c = i * columns / grid.points;
            if column_omega[c].is_nan() {
                column_omega[c] = omega;
            }
            for (h, a) in heat.iter_mut().zip(&amplitudes) {
                for (j, v) in a.iter().enumerate() {
                    let cell = &mut h[j * columns + c];
                    *cell = cell.max(*v);
                }
            }
            Ok(())
        },
    )?;
    let rows = csv.rows();
    csv.finish().map_err(io_error(&csv_path))?;
    let derived = Derived::new(&config.params)?;
    let f_mesh = |omega: f64| omega * derived.omega_n / (2.0 * PI);
    // The same spectra over frequency in Hz, up to 2.5 times the highest natural
    // frequency (so that every overlaid f_j/2, f_j, 2 f_j is inside) or the highest
    // order shown: each cell takes the order bin nearest to `f / f_mesh(Ω)`.
    let f_high = modes(&config.params, &derived, PLANETS)
        .last()
        .map_or(0.0, |m| m.frequency);
    let f_top = (args.max_order * f_mesh(grid.at(grid.points - 1))).min(2.5 * f_high);
    let hz: Vec<f64> = (0..bins)
        .map(|b| f_top * b as f64 / (bins - 1).max(1) as f64)
        .collect();
    let hz_heat: Vec<Vec<f64>> = heat
        .iter()
        .map(|h| {
            let mut out = zeros(columns * bins, "the heat maps")?;
            out.fill(f64::NAN);
            for (c, &omega) in column_omega.iter().enumerate() {
                if omega.is_nan() {
                    continue;
                }
                for (b, f) in hz.iter().enumerate() {
                    let j = (f / f_mesh(omega) / step).round() as usize;
                    if j < bins {
                        out[b * columns + c] = h[j * columns + c];
                    }
                }
            }
            Ok(out)
        })
        .collect::<Result<_, CliError>>()?;
    let overlays = mode_overlays(&config.params, &derived, &grid, &f_mesh);
    let what = describe(&args.common, &args.sweep, &config.params);
    let titles = [
        format!("(a) Amplitude spectrum of X = x_sp1/b_c over Ω: {what}"),
        "(b) The same over frequency; lines f_j/2, f_j, 2 f_j of the linearised modes".to_string(),
        "(c) Amplitude spectrum of X_rp = x_rp1/b_c".to_string(),
        "(d) X_rp over frequency".to_string(),
    ];
    let x_label = "Ω (dimensionless mesh frequency)";
    let order_series: Vec<Series> = overlays
        .iter()
        .map(|o| Series {
            name: &o.name,
            x: &o.omega,
            y: &o.order,
        })
        .collect();
    let hz_series: Vec<Series> = overlays
        .iter()
        .map(|o| Series {
            name: &o.name,
            x: &o.omega_lines,
            y: &o.hz,
        })
        .collect();
    let mut panels = Vec::new();
    for (m, value_label) in ["amplitude of X", "amplitude of X_rp"].iter().enumerate() {
        panels.push(Panel::HeatMap {
            labels: Labels {
                title: &titles[2 * m],
                x: x_label,
                y: "frequency / f_mesh (order)",
            },
            grid: Grid {
                x: &column_omega,
                y: &orders,
                values: &heat[m],
                decades: args.decades,
                value_label,
                overlay: &order_series,
            },
        });
        panels.push(Panel::HeatMap {
            labels: Labels {
                title: &titles[2 * m + 1],
                x: x_label,
                y: "frequency [Hz]",
            },
            grid: Grid {
                x: &column_omega,
                y: &hz,
                values: &hz_heat[m],
                decades: args.decades,
                value_label,
                overlay: &hz_series,
            },
        });
    }
    save_png(&png.temp, (1800, 1300), (2, 2), &panels)?;
    Ok(Spectrum3dReport {
        points: grid.points,
        bins,
        rows,
        files: files.commit()?,
    })
}

/// Curves of one elastic mode (repeated modes once) over the heat maps: its natural
/// frequency `f_j` with the sub- and super-harmonics `f_j/2` and `2 f_j`, as orders
/// `h f_j / f_mesh(Ω)` and as frequencies, the three curves separated by NaN.
struct ModeOverlay {
    name: String,
    omega: Vec<f64>,
    order: Vec<f64>,
    omega_lines: Vec<f64>,
    hz: Vec<f64>,
}

/// Harmonics of the natural frequencies drawn over the spectra.
pub const MODE_HARMONICS: [f64; 3] = [0.5, 1.0, 2.0];

fn mode_overlays(
    params: &crate::model::Params,
    derived: &Derived,
    grid: &super::sweep::OmegaGrid,
    f_mesh: &dyn Fn(f64) -> f64,
) -> Vec<ModeOverlay> {
    let mut distinct: Vec<Mode> = Vec::new();
    for m in modes(params, derived, PLANETS).into_iter().skip(1) {
        if distinct
            .last()
            .is_none_or(|d| (m.frequency - d.frequency).abs() > 1e-6 * m.frequency)
        {
            distinct.push(m);
        }
    }
    let dense = 400;
    let omega_at = |k: usize| grid.min + (grid.max - grid.min) * k as f64 / (dense - 1) as f64;
    distinct
        .iter()
        .map(|m| {
            let (sp, rp) = (m.sun_planet_share(), m.ring_planet_share());
            let home = if sp >= rp {
                format!("sun–planet {:.0} %", 100.0 * sp)
            } else {
                format!("ring–planet {:.0} %", 100.0 * rp)
            };
            let mut o = ModeOverlay {
                name: format!("{:.0} Hz ({home})", m.frequency),
                omega: Vec::new(),
                order: Vec::new(),
                omega_lines: Vec::new(),
                hz: Vec::new(),
            };
            for h in MODE_HARMONICS {
                for k in 0..dense {
                    let omega = omega_at(k);
                    o.omega.push(omega);
                    o.order.push(h * m.frequency / f_mesh(omega));
                }
                o.omega.push(f64::NAN);
                o.order.push(f64::NAN);
                o.omega_lines.extend([grid.min, grid.max, f64::NAN]);
                o.hz.extend([h * m.frequency; 2]);
                o.hz.push(f64::NAN);
            }
            o
        })
        .collect()
}
