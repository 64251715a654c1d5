//! `orbit`: the motion at one Ω — phase portrait, Poincaré map and spectrum, with
//! its class and largest Lyapunov exponent (the paper's Figures 8, 10, 12).
//!
//! Files in `--out`: `orbit_phase.csv` (`tau, X, dX_dtau` at every sample of the
//! sampled window, `τ = ωn t`), `orbit_poincare.csv` (`k, X, dX_dtau` at
//! `t = kT`), `orbit_spectrum.csv` (`order, amplitude`: the Hann-windowed amplitude
//! spectrum of `X` up to `--max-order` orders of the mesh frequency) and `orbit.png`
//! with the three panels side by side.

use std::path::PathBuf;

use clap::Args;

use crate::analysis::classify::Motion;
use crate::analysis::csv::CsvWriter;
use crate::analysis::plot::{save_png, Labels, Panel, Points, Series};
use crate::analysis::spectrum::amplitude_spectrum;
use crate::model::Derived;

use super::bifurcation::describe;
use super::common::{CommonArgs, SweepArgs};
use super::{io_error, CliError};

/// Options of `orbit`.
#[derive(Args, Clone, Debug, PartialEq)]
pub struct OrbitArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    #[command(flatten)]
    pub sweep: SweepArgs,
    /// Dimensionless mesh frequency Ω.
    #[arg(long, default_value_t = 1.5)]
    pub omega: f64,
    /// Highest order of the mesh frequency in the spectrum.
    #[arg(long, default_value_t = 5.0)]
    pub max_order: f64,
}

/// The motion at one Ω and the files written.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitReport {
    pub omega: f64,
    /// Carrier speed [rad/s] and mesh frequency [Hz].
    pub omega_c: f64,
    pub f_mesh: f64,
    pub motion: Motion,
    /// Largest Lyapunov exponent per mesh period and per second.
    pub lyapunov_per_period: f64,
    pub lyapunov_per_second: f64,
    /// Largest spectral amplitude (order > 0) and its order.
    pub peak_order: f64,
    pub peak_amplitude: f64,
    pub files: Vec<PathBuf>,
}

impl std::fmt::Display for OrbitReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "orbit at Ω = {} (ωc = {:.4} rad/s, f_mesh = {:.2} Hz): {}, λ = {:.4} per mesh \
             period ({:.2} 1/s), spectral peak {:.3} at {:.3} f_mesh; wrote {}",
            self.omega,
            self.omega_c,
            self.f_mesh,
            self.motion,
            self.lyapunov_per_period,
            self.lyapunov_per_second,
            self.peak_amplitude,
            self.peak_order,
            super::file_list(&self.files)
        )
    }
}

/// Runs `orbit`.
pub fn run(args: &OrbitArgs) -> Result<OrbitReport, CliError> {
    let config = args.common.config()?;
    let derived = Derived::new(&config.params)?;
    let mut setup = args.sweep.setup(&config, true)?;
    setup.keep_series = true;
    if !(args.omega.is_finite() && args.omega > 0.0) {
        return Err(CliError::Usage(format!(
            "--omega must be positive, got {}",
            args.omega
        )));
    }
    let r = setup.run_point(args.omega)?;
    let m = setup.samples_per_period;
    let out = &args.common.out;

    let phase_path = out.join("orbit_phase.csv");
    let mut csv =
        CsvWriter::create(&phase_path, &["tau", "X", "dX_dtau"]).map_err(io_error(&phase_path))?;
    let tau_start = setup.transient as f64 * r.period * derived.omega_n;
    let dtau = r.period * derived.omega_n / m as f64;
    for (j, p) in r.series.iter().enumerate() {
        csv.write_values(&[tau_start + (j + 1) as f64 * dtau, p[0], p[1]])
            .map_err(io_error(&phase_path))?;
    }
    csv.finish().map_err(io_error(&phase_path))?;

    let poincare_path = out.join("orbit_poincare.csv");
    let mut csv = CsvWriter::create(&poincare_path, &["k", "X", "dX_dtau"])
        .map_err(io_error(&poincare_path))?;
    for (k, p) in r.poincare.iter().enumerate() {
        csv.write_values(&[k as f64, p[0], p[1]])
            .map_err(io_error(&poincare_path))?;
    }
    csv.finish().map_err(io_error(&poincare_path))?;

    let x: Vec<f64> = r.series.iter().map(|p| p[0]).collect();
    let spectrum = amplitude_spectrum(&x, m as f64);
    let shown = spectrum
        .frequencies
        .iter()
        .take_while(|&&o| o <= args.max_order)
        .count();
    let (orders, amplitudes) = (
        &spectrum.frequencies[..shown],
        &spectrum.amplitudes[..shown],
    );
    let spectrum_path = out.join("orbit_spectrum.csv");
    let mut csv = CsvWriter::create(&spectrum_path, &["order", "amplitude"])
        .map_err(io_error(&spectrum_path))?;
    for (o, a) in orders.iter().zip(amplitudes) {
        csv.write_values(&[*o, *a])
            .map_err(io_error(&spectrum_path))?;
    }
    csv.finish().map_err(io_error(&spectrum_path))?;
    let (peak_order, peak_amplitude) =
        orders
            .iter()
            .zip(amplitudes)
            .skip(1)
            .fold(
                (0.0, 0.0),
                |best, (&o, &a)| if a > best.1 { (o, a) } else { best },
            );

    let (phase_x, phase_y): (Vec<f64>, Vec<f64>) = r.series.iter().map(|p| (p[0], p[1])).unzip();
    // The Poincaré points drawn over the orbit, so that both share its scale.
    let (map_x, map_y): (Vec<f64>, Vec<f64>) = r
        .series
        .iter()
        .chain(&r.poincare)
        .map(|p| (p[0], p[1]))
        .unzip();
    let map_class: Vec<usize> = (0..map_x.len())
        .map(|i| usize::from(i >= r.series.len()))
        .collect();
    let motion = r
        .motion
        .expect("the sweep classifies when it estimates the exponent");
    let lyapunov = r.lyapunov_per_period.unwrap_or(f64::NAN);
    let phase_title = format!(
        "(a) Phase portrait, Ω = {}, {}",
        args.omega,
        describe(&args.common, &args.sweep, &config.params)
    );
    let map_title = format!("(b) Poincaré map (t = kT): {motion}, λT = {lyapunov:.3}");
    let png_path = out.join("orbit.png");
    save_png(
        &png_path,
        (1800, 600),
        (1, 3),
        &[
            Panel::Lines {
                labels: Labels {
                    title: &phase_title,
                    x: "X",
                    y: "dX/dτ",
                },
                series: &[Series {
                    name: "",
                    x: &phase_x,
                    y: &phase_y,
                }],
            },
            Panel::Scatter {
                labels: Labels {
                    title: &map_title,
                    x: "X",
                    y: "dX/dτ",
                },
                points: Points {
                    x: &map_x,
                    y: &map_y,
                    class: Some(&map_class),
                    class_names: &["orbit", "Poincaré points"],
                    radius: 2,
                },
            },
            Panel::Lines {
                labels: Labels {
                    title: "(c) FFT spectrum of X",
                    x: "frequency / f_mesh",
                    y: "amplitude of X",
                },
                series: &[Series {
                    name: "",
                    x: orders,
                    y: amplitudes,
                }],
            },
        ],
    )?;
    Ok(OrbitReport {
        omega: args.omega,
        omega_c: r.omega_c,
        f_mesh: 1.0 / r.period,
        motion,
        lyapunov_per_period: lyapunov,
        lyapunov_per_second: r.lyapunov_per_second().unwrap_or(f64::NAN),
        peak_order,
        peak_amplitude,
        files: vec![phase_path, poincare_path, spectrum_path, png_path],
    })
}
