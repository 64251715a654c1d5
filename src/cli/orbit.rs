//! `orbit`: the motion at one Ω — phase portrait, Poincaré map and spectrum, with
//! its class and largest Lyapunov exponent (the paper's Figures 8, 10, 12).
//!
//! Files in `--out`: `orbit_phase.csv` (`time, tau, X, dX_dtau` at every sample of
//! the sampled window, `τ = ωn t`), `orbit_poincare.csv` (`k, X, dX_dtau` at
//! `t = kT`), `orbit_spectrum.csv` (`order, amplitude`: the Hann-windowed amplitude
//! spectrum of `X` up to `--max-order` orders of the mesh frequency; `X_rp`,
//! `amplitude_rp` the same for `X_rp = x_rp1/b_c`) and `orbit.png`: phase portrait,
//! Poincaré map and spectrum of the sun–planet mesh (top row) and of the ring–planet
//! mesh (bottom row). The phase portrait is sampled 128 times per mesh period unless
//! --samples-per-period says otherwise, so that it is a smooth curve; `--log`
//! draws the spectra on a log amplitude scale (log10, 5 decades below the peak).

use std::path::PathBuf;

use clap::Args;

use crate::analysis::classify::Motion;
use crate::analysis::plot::{save_png, Labels, Panel, Points, Series};
use crate::analysis::spectrum::amplitude_spectrum;
use crate::model::Derived;

use super::bifurcation::describe;
use super::columns::TIME;
use super::common::{check_max_order, check_memory, check_size, CheckArgs, CommonArgs, SweepArgs};
use super::output::OutputFiles;
use super::progress::Progress;
use super::spectrum3d::SPECTRUM_BYTES;
use super::{io_error, CliError};

/// Options of `orbit`.
#[derive(Args, Clone, Debug, PartialEq)]
pub struct OrbitArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    #[command(flatten)]
    pub sweep: SweepArgs,
    #[command(flatten)]
    pub check: CheckArgs,
    /// Dimensionless mesh frequency Ω.
    #[arg(long, default_value_t = 1.5, allow_hyphen_values = true)]
    pub omega: f64,
    /// Highest order of the mesh frequency in the spectrum.
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub max_order: f64,
    /// Spectra on a log amplitude scale.
    #[arg(long)]
    pub log: bool,
}

/// Samples per mesh period of the orbit's phase portrait by default.
pub const ORBIT_SAMPLES: usize = 128;

/// Decades below the peak shown by a log-amplitude spectrum.
const LOG_DECADES: f64 = 5.0;

/// The motion at one Ω and the files written.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitReport {
    pub omega: f64,
    /// Carrier speed \[rad/s\] and mesh frequency \[Hz\].
    pub omega_c: f64,
    pub f_mesh: f64,
    pub motion: Motion,
    /// Largest Lyapunov exponent per mesh period and per second, and the standard
    /// error per mesh period (batch means).
    pub lyapunov_per_period: f64,
    pub lyapunov_per_second: f64,
    pub lyapunov_std_error_per_period: f64,
    /// Largest spectral amplitude (order > 0) and its order.
    pub peak_order: f64,
    pub peak_amplitude: f64,
    pub files: Vec<PathBuf>,
}

impl std::fmt::Display for OrbitReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "orbit at Ω = {} (ωc = {:.4} rad/s, f_mesh = {:.2} Hz): {}, λ = {:.4} ± {:.4} \
             per mesh period ({:.2} 1/s), spectral peak {:.3} at {:.3} f_mesh; wrote {}",
            self.omega,
            self.omega_c,
            self.f_mesh,
            self.motion,
            self.lyapunov_per_period,
            self.lyapunov_std_error_per_period,
            self.lyapunov_per_second,
            self.peak_amplitude,
            self.peak_order,
            super::file_list(&self.files)
        )
    }
}

/// Runs `orbit`.
pub fn run(args: &OrbitArgs) -> Result<OrbitReport, CliError> {
    let config = args.common.config("orbit", [], &args.sweep.reserved())?;
    let derived = Derived::new(&config.params)?;
    let mut setup = args
        .sweep
        .setup(&config, true, ORBIT_SAMPLES, args.check.check_periods)?;
    setup.keep_series = true;
    if !(args.omega.is_finite() && args.omega > 0.0) {
        return Err(CliError::Usage(format!(
            "--omega must be positive, got {}",
            args.omega
        )));
    }
    setup.check_omega(args.omega, "--omega")?;
    setup.check_work(
        "orbit",
        1.0,
        "--transient, --sampled or --check-periods",
        args.common.allow_large,
    )?;
    if !(args.max_order.is_finite() && args.max_order > 0.0) {
        return Err(CliError::Usage(format!(
            "--max-order must be positive, got {}",
            args.max_order
        )));
    }
    let m = setup.samples_per_period;
    check_max_order(args.max_order, None, m)?;
    let phase_header = [TIME, "tau [1]", "X [1]", "dX_dtau [1]"];
    let samples = setup.sampled as f64 * m as f64;
    check_size(
        "orbit_phase.csv",
        samples,
        phase_header.len(),
        "--sampled or --samples-per-period",
        args.common.allow_large,
    )?;
    check_memory(
        "orbit",
        // The samples, and per sample the spectrum's working memory and 96 bytes of
        // chart data (phase portraits and maps of both meshes).
        setup.sample_bytes() + (SPECTRUM_BYTES + 96.0) * samples,
        "--sampled × --samples-per-period samples of both meshes and their charts",
        "--sampled or --samples-per-period",
        args.common.allow_large,
    )?;
    // Every output is registered before the run, so that a target that cannot be
    // written (a directory of that name) is found before the integration.
    let mut files = OutputFiles::begin(&args.common.out)?;
    let (mut csv, phase_path) = files.csv("orbit_phase.csv", &phase_header)?;
    let (poincare_csv, poincare_path) =
        files.csv("orbit_poincare.csv", &["k [1]", "X [1]", "dX_dtau [1]"])?;
    let (spectrum_csv, spectrum_path) = files.csv(
        "orbit_spectrum.csv",
        &["order [1]", "amplitude [1]", "amplitude_rp [1]"],
    )?;
    let png = files.file("orbit.png")?;
    let progress = Progress::new("orbit", "mesh periods", setup.periods() as u64);
    let r = setup.run_point_counted(args.omega, Some(&progress))?;
    progress.finish();

    // The recorded window is the run's last `sampled` periods (after the transient,
    // and after the first window and the check window when there is one): it ends
    // where the fiducial trajectory ends.
    let tau_start = (r.end.t - setup.sampled as f64 * r.period) * derived.omega_n;
    let dtau = r.period * derived.omega_n / m as f64;
    for (j, p) in r.series.iter().enumerate() {
        let tau = tau_start + (j + 1) as f64 * dtau;
        csv.write_values(&[tau / derived.omega_n, tau, p[0], p[1]])
            .map_err(io_error(&phase_path))?;
    }
    csv.finish().map_err(io_error(&phase_path))?;

    let mut csv = poincare_csv;
    for (k, p) in r.poincare.iter().enumerate() {
        csv.write_values(&[k as f64, p[0], p[1]])
            .map_err(io_error(&poincare_path))?;
    }
    csv.finish().map_err(io_error(&poincare_path))?;

    let spectrum_of = |series: &[[f64; 2]]| {
        let x: Vec<f64> = series.iter().map(|p| p[0]).collect();
        let mut s = amplitude_spectrum(&x, m as f64);
        let shown = s
            .frequencies
            .iter()
            .take_while(|&&o| o <= args.max_order)
            .count();
        s.frequencies.truncate(shown);
        s.amplitudes.truncate(shown);
        s
    };
    let (spectrum, spectrum_rp) = (spectrum_of(&r.series), spectrum_of(&r.series_rp));
    let (orders, amplitudes) = (&spectrum.frequencies, &spectrum.amplitudes);
    let mut csv = spectrum_csv;
    for ((o, a), b) in orders.iter().zip(amplitudes).zip(&spectrum_rp.amplitudes) {
        csv.write_values(&[*o, *a, *b])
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

    let motion = r
        .motion
        .expect("the sweep classifies when it estimates the exponent");
    let lyapunov = r.lyapunov_per_period.unwrap_or(f64::NAN);
    let std_error = r.lyapunov_std_error_per_period.unwrap_or(f64::NAN);
    let what = describe(&args.common, &args.sweep, &config.params);
    let converged = match r.converged() {
        Some(false) => " (not converged)",
        _ => "",
    };
    let titles = [
        format!("(a) Phase portrait of x_sp1, Ω = {}: {what}", args.omega),
        format!(
            "(b) Poincaré map (t = kT): {motion}{converged}, λT = {lyapunov:.3} ± {std_error:.3}"
        ),
        "(c) FFT spectrum of X".to_string(),
        "(d) Phase portrait of x_rp1".to_string(),
        "(e) Poincaré map of x_rp1".to_string(),
        "(f) FFT spectrum of X_rp".to_string(),
    ];
    let log_amplitudes = |a: &[f64]| -> Vec<f64> {
        let top = a.iter().skip(1).fold(0.0_f64, |m, &v| m.max(v));
        let floor = top * 10f64.powf(-LOG_DECADES);
        a.iter().map(|&v| v.max(floor).log10()).collect()
    };
    let (amp_sp, amp_rp) = if args.log {
        (
            log_amplitudes(amplitudes),
            log_amplitudes(&spectrum_rp.amplitudes),
        )
    } else {
        (amplitudes.clone(), spectrum_rp.amplitudes.clone())
    };
    let amplitude_label = |name: &str| {
        if args.log {
            format!("log10 amplitude of {name}")
        } else {
            format!("amplitude of {name}")
        }
    };
    let (amp_label_sp, amp_label_rp) = (amplitude_label("X"), amplitude_label("X_rp"));
    struct Mesh<'a> {
        phase: (Vec<f64>, Vec<f64>),
        map: (Vec<f64>, Vec<f64>),
        map_class: Vec<usize>,
        spectrum: &'a [f64],
        label: (&'a str, &'a str),
        amplitude: &'a str,
    }
    let mesh = |series: &[[f64; 2]], poincare: &[[f64; 2]], spectrum, label, amplitude| {
        // The Poincaré points drawn over the orbit, so that both share its scale.
        let (map_x, map_y): (Vec<f64>, Vec<f64>) =
            series.iter().chain(poincare).map(|p| (p[0], p[1])).unzip();
        Mesh {
            phase: series.iter().map(|p| (p[0], p[1])).unzip(),
            map_class: (0..map_x.len())
                .map(|i| usize::from(i >= series.len()))
                .collect(),
            map: (map_x, map_y),
            spectrum,
            label,
            amplitude,
        }
    };
    let meshes = [
        mesh(
            &r.series,
            &r.poincare,
            &amp_sp,
            ("X", "dX/dτ"),
            &amp_label_sp,
        ),
        mesh(
            &r.series_rp,
            &r.poincare_rp,
            &amp_rp,
            ("X_rp", "dX_rp/dτ"),
            &amp_label_rp,
        ),
    ];
    let phase_series: Vec<[Series; 1]> = meshes
        .iter()
        .map(|me| {
            [Series {
                name: "",
                x: &me.phase.0,
                y: &me.phase.1,
            }]
        })
        .collect();
    let spectrum_series: Vec<[Series; 1]> = meshes
        .iter()
        .map(|me| {
            [Series {
                name: "",
                x: orders,
                y: me.spectrum,
            }]
        })
        .collect();
    let mut panels = Vec::new();
    for (i, me) in meshes.iter().enumerate() {
        panels.push(Panel::Lines {
            labels: Labels {
                title: &titles[3 * i],
                x: me.label.0,
                y: me.label.1,
            },
            series: &phase_series[i],
        });
        panels.push(Panel::Scatter {
            labels: Labels {
                title: &titles[3 * i + 1],
                x: me.label.0,
                y: me.label.1,
            },
            points: Points {
                x: &me.map.0,
                y: &me.map.1,
                class: Some(&me.map_class),
                class_names: &["orbit", "Poincaré points"],
                radius: 2,
            },
        });
        panels.push(Panel::Lines {
            labels: Labels {
                title: &titles[3 * i + 2],
                x: "frequency / f_mesh",
                y: me.amplitude,
            },
            series: &spectrum_series[i],
        });
    }
    save_png(&png.temp, (1800, 1100), (2, 3), &panels)?;
    Ok(OrbitReport {
        omega: args.omega,
        omega_c: r.omega_c,
        f_mesh: 1.0 / r.period,
        motion,
        lyapunov_per_period: lyapunov,
        lyapunov_std_error_per_period: std_error,
        lyapunov_per_second: r.lyapunov_per_second().unwrap_or(f64::NAN),
        peak_order,
        peak_amplitude,
        files: files.commit()?,
    })
}
