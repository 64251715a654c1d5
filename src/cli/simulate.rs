//! `simulate`: time histories of any load source, and the turbine curves.
//!
//! Writes `simulate.csv` (one row per output step: `time` and every FMU output in
//! the model description's order, the columns of `reference` and of an fmpy result;
//! see [`super::columns`]) with `simulate.png` (wind speed, carrier torque, carrier
//! speed, first sun– and ring–planet displacement and force), and `turbine.csv` /
//! `turbine.png` (carrier torque, speed and power against the wind speed). With
//! `--duration 600` and `--duration 120` these are the paper's Figures 2, 4 and 6;
//! the turbine curves are Figure 5.
//!
//! Sources with inputs are driven the way a host would drive the FMU, from the same
//! seeded Weibull wind `v(seed, t)` through the turbine curve, the inputs held over
//! each output step: `wind_input` gets `v_wind = v`, `torque_input` / `speed_input`
//! / `torque_speed_input` the curve's torque and/or speed, `coupled` the curve's
//! torque as `T_in` and `T_in / i` as `T_gen` (starting at the curve's speed of
//! `v(0)`), `shaft_coupled` the curve's speed as `omega_rotor` and the curve's torque
//! over `i · hss_ratio` as `T_em` (starting at the curve's speed and torque of
//! `v(0)`). The solver is the FMU's (`--set solver=rk4`, `rtol`, `max_step`,
//! `rk4_step`).
//!
//! The chart is drawn from a bounded buffer: per output step beyond
//! [`PLOT_BUCKETS`] buckets, each bucket keeps its minimum and maximum, so a long
//! run draws its envelope.

use std::fs::File;
use std::path::PathBuf;

use clap::Args;

use crate::analysis::csv::CsvWriter;
use crate::analysis::plot::{save_png, Labels, Panel, Series};
use crate::load::{LoadInputs, TurbineCurve, WindField};
use crate::model::{LoadSource, Outputs};
use crate::simulation::Simulation;
use fmi2_export::compact::Compact;

use super::columns::{column, output_header, output_row};
use super::common::{check_size, check_work, short, Assignment, CommonArgs, WORK_LIMIT_SECONDS};
use super::output::{OutputFile, OutputFiles};
use super::progress::Progress;
use super::{io_error, CliError};

/// Buckets of the plotted envelope (each contributes its minimum and maximum).
pub const PLOT_BUCKETS: usize = 600;

/// Options of `simulate`.
#[derive(Args, Clone, Debug, PartialEq)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub common: CommonArgs,
    /// Load source by its FMU name (weibull_wind, wind_input, torque_input,
    /// speed_input, torque_speed_input, cyclic, coupled, shaft_coupled) or value; the
    /// same as `--set load_source=…` [default: weibull_wind].
    #[arg(long, value_name = "NAME")]
    pub source: Option<String>,
    /// Simulated time in s, a whole number of --dt.
    #[arg(
        long,
        default_value_t = 120.0,
        allow_hyphen_values = true,
        help = "Simulated time [s], a whole number of --dt"
    )]
    pub duration: f64,
    /// Output sampling interval in s, at most --duration.
    #[arg(
        long,
        default_value_t = 0.01,
        allow_hyphen_values = true,
        help = "Output sampling interval [s], at most --duration"
    )]
    pub dt: f64,
}

/// What `simulate` wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulateReport {
    pub source: LoadSource,
    pub rows: u64,
    pub duration: f64,
    pub files: Vec<PathBuf>,
}

impl std::fmt::Display for SimulateReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "simulate: {} s of {} in {} rows; wrote {}",
            self.duration,
            self.source.name(),
            self.rows,
            super::file_list(&self.files)
        )
    }
}

/// The inputs of `source` at time `t`, from the wind through the turbine curve.
fn inputs_at(
    source: LoadSource,
    wind: &WindField,
    curve: &TurbineCurve,
    ratio: f64,
    hss_ratio: f64,
    t: f64,
) -> LoadInputs {
    let v = wind.speed(t);
    let torque = curve.torque(v);
    let defaults = LoadInputs::default();
    match source {
        LoadSource::WindInput => LoadInputs {
            v_wind: v,
            ..defaults
        },
        LoadSource::TorqueInput | LoadSource::SpeedInput | LoadSource::TorqueSpeedInput => {
            LoadInputs {
                t_in: torque,
                omega_in: curve.speed(v),
                ..defaults
            }
        }
        LoadSource::Coupled => LoadInputs {
            t_in: torque,
            t_gen: torque / ratio,
            omega_in: curve.speed(v),
            v_wind: v,
            ..defaults
        },
        LoadSource::ShaftCoupled => LoadInputs {
            t_in: torque,
            omega_in: curve.speed(v),
            omega_rotor: curve.speed(v),
            t_em: torque / (ratio * hss_ratio),
            ..defaults
        },
        LoadSource::WeibullWind | LoadSource::Cyclic => defaults,
    }
}

/// Plotted quantities, in the chart's units.
const PLOTTED: usize = 7;

fn plotted(o: &Outputs) -> [f64; PLOTTED] {
    [
        o.v,
        o.t_c / 1e3,
        o.omega_c * 30.0 / std::f64::consts::PI,
        o.x_sp[0] * 1e6,
        o.x_rp[0] * 1e6,
        o.f_sp[0] / 1e3,
        o.f_rp[0] / 1e3,
    ]
}

/// Min/max envelope of the plotted quantities in fixed buckets of output steps.
struct Envelope {
    per_bucket: usize,
    count: usize,
    t: Vec<f64>,
    values: [Vec<f64>; PLOTTED],
    lo: [f64; PLOTTED],
    hi: [f64; PLOTTED],
}

impl Envelope {
    fn new(total: usize) -> Self {
        Envelope {
            per_bucket: total.div_ceil(PLOT_BUCKETS).max(1),
            count: 0,
            t: Vec::new(),
            values: Default::default(),
            lo: [f64::INFINITY; PLOTTED],
            hi: [f64::NEG_INFINITY; PLOTTED],
        }
    }

    fn push(&mut self, t: f64, v: [f64; PLOTTED]) {
        for ((lo, hi), x) in self.lo.iter_mut().zip(&mut self.hi).zip(v) {
            *lo = lo.min(x);
            *hi = hi.max(x);
        }
        self.count += 1;
        if self.count == self.per_bucket {
            self.flush(t);
        }
    }

    fn flush(&mut self, t: f64) {
        if self.count == 0 {
            return;
        }
        if self.per_bucket == 1 {
            self.t.push(t);
            for c in 0..PLOTTED {
                self.values[c].push(self.lo[c]);
            }
        } else {
            self.t.extend([t, t]);
            for c in 0..PLOTTED {
                self.values[c].extend([self.lo[c], self.hi[c]]);
            }
        }
        self.count = 0;
        self.lo = [f64::INFINITY; PLOTTED];
        self.hi = [f64::NEG_INFINITY; PLOTTED];
    }
}

/// Runs `simulate`.
pub fn run(args: &SimulateArgs) -> Result<SimulateReport, CliError> {
    let source = args
        .source
        .iter()
        .map(|s| Assignment::shorthand("load_source", "--source", s));
    let config = args.common.config("simulate", source, &[])?;
    let source = config.params.load_source;
    let derived = config.validate()?;
    let steps = output_steps(args.duration, args.dt)?;
    let header = output_header();
    check_size(
        "simulate.csv",
        steps + 1.0,
        header.len(),
        "--duration or raise --dt",
        args.common.allow_large,
    )?;
    check_work(
        "simulate",
        args.duration,
        "s of simulated time",
        WORK_LIMIT_SECONDS,
        "the whole --duration",
        "--duration",
        args.common.allow_large,
    )?;
    let steps = steps as usize;

    let probe_wind = WindField::new(
        config.params.seed as u32 as u64,
        config.params.weibull_k,
        config.params.weibull_c,
        config.params.wind_sample_period,
    );
    let curve = TurbineCurve::new(&config.params);
    let inputs = |t: f64| {
        inputs_at(
            source,
            &probe_wind,
            &curve,
            derived.ratio,
            config.params.hss_ratio,
            t,
        )
    };
    let mut sim = Simulation::new(config.params.clone(), config.solver, inputs(0.0), 0.0)?;

    // Every output is registered before the integration, so that a target that
    // cannot be written (a directory of that name) is found before the run.
    let mut files = OutputFiles::begin(&args.common.out)?;
    let (mut csv, csv_path) = files.csv("simulate.csv", &header)?;
    let png = files.file("simulate.png")?;
    let turbine = TurbineFiles {
        csv: files.csv("turbine.csv", &turbine_header())?,
        png: files.file("turbine.png")?,
    };
    let mut envelope = Envelope::new(steps + 1);
    let progress = Progress::new("simulate", "steps", steps as u64);
    let mut row = Vec::with_capacity(header.len());
    for n in 0..=steps {
        // The last row at --duration itself, not at a rounded multiple of --dt.
        let t = if n == steps {
            args.duration
        } else {
            n as f64 * args.dt
        };
        if n > 0 {
            sim.set_inputs(inputs((n - 1) as f64 * args.dt));
            sim.advance_to(t)
                .map_err(|e| CliError::Solver(format!("simulate: {}", sim.failure_message(&e))))?;
            progress.inc(1);
        }
        let o = sim.outputs();
        output_row(t, &o, &mut row);
        csv.write_values(&row).map_err(io_error(&csv_path))?;
        envelope.push(t, plotted(&o));
    }
    progress.finish();
    envelope.flush(args.duration);
    let rows = csv.rows();
    csv.finish().map_err(io_error(&csv_path))?;

    let e = &envelope;
    let series = |c: usize, name: &'static str| Series {
        name,
        x: &e.t,
        y: &e.values[c],
    };
    let (wind, torque, speed) = ([series(0, "")], [series(1, "")], [series(2, "")]);
    let displacement = [series(3, "x_sp1"), series(4, "x_rp1")];
    // Statically F_sp = F_rp: one panel each, so that neither hides the other.
    let (force_sp, force_rp) = ([series(5, "")], [series(6, "")]);
    let title = format!("Wind speed ({} s, source {})", args.duration, source.name());
    let panels = [
        Panel::Lines {
            labels: Labels {
                title: &title,
                x: "t [s]",
                y: "v [m/s]",
            },
            series: &wind,
        },
        Panel::Lines {
            labels: Labels {
                title: "Carrier torque",
                x: "t [s]",
                y: "T_c [kN·m]",
            },
            series: &torque,
        },
        Panel::Lines {
            labels: Labels {
                title: "Carrier speed",
                x: "t [s]",
                y: "ω_c [rpm]",
            },
            series: &speed,
        },
        Panel::Lines {
            labels: Labels {
                title: "Relative mesh displacements",
                x: "t [s]",
                y: "x [µm]",
            },
            series: &displacement,
        },
        Panel::Lines {
            labels: Labels {
                title: "Sun–planet mesh force F_sp1",
                x: "t [s]",
                y: "F_sp1 [kN]",
            },
            series: &force_sp,
        },
        Panel::Lines {
            labels: Labels {
                title: "Ring–planet mesh force F_rp1",
                x: "t [s]",
                y: "F_rp1 [kN]",
            },
            series: &force_rp,
        },
    ];
    save_png(&png.temp, (1000, 900), (3, 2), &panels)?;

    turbine_curves(&curve, turbine)?;
    Ok(SimulateReport {
        source,
        rows,
        duration: args.duration,
        files: files.commit()?,
    })
}

/// The number of output steps of `duration` at `dt` (a whole number, as a real number
/// for the size check): `duration` must be a whole
/// number of `dt` (relative tolerance [`WHOLE_STEPS`]) and `dt` at most `duration`.
pub fn output_steps(duration: f64, dt: f64) -> Result<f64, CliError> {
    for (name, v) in [("duration", duration), ("dt", dt)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(CliError::Usage(format!(
                "--{name} must be a positive number of seconds, got {}",
                Compact(v)
            )));
        }
    }
    let (duration_text, dt_text) = (Compact(duration), Compact(dt));
    if dt > duration {
        return Err(CliError::Usage(format!(
            "--dt {dt_text}: allowed (0, --duration {duration_text}] s (the run would end \
             after its first step, at {dt_text} s)"
        )));
    }
    // Steps beyond 2⁵³ are not whole numbers a double can count (and no run's size).
    if duration / dt > MAX_STEPS {
        return Err(CliError::Usage(format!(
            "--duration {duration_text}: allowed at most {MAX_STEPS:e} steps of --dt \
             {dt_text}, {} s",
            Compact(MAX_STEPS * dt)
        )));
    }
    let steps = (duration / dt).round();
    if (steps * dt - duration).abs() > WHOLE_STEPS * duration {
        let n = duration / dt;
        let (lower, upper) = (n.floor().max(1.0), n.ceil());
        return Err(CliError::Usage(format!(
            "--duration {duration_text} is not a whole number of --dt {dt_text} steps ({} \
             steps); allowed: a multiple of --dt, e.g. {} or {}",
            short(duration / dt),
            short(lower * dt),
            short(upper * dt)
        )));
    }
    Ok(steps)
}

/// The most output steps a run may have: `2⁵³`, up to which a double counts whole
/// numbers exactly.
const MAX_STEPS: f64 = 9_007_199_254_740_992.0;

/// Relative tolerance of `--duration` as a whole number of `--dt`.
pub const WHOLE_STEPS: f64 = 1e-9;

/// The header of `turbine.csv`.
fn turbine_header() -> [String; 5] {
    [
        column("v", "m/s"),
        column("T_c", "N.m"),
        column("omega_c", "rad/s"),
        column("P", "W"),
        column("region", "1"),
    ]
}

/// The registered `turbine.csv` (open) and `turbine.png`.
struct TurbineFiles {
    csv: (CsvWriter<File>, PathBuf),
    png: OutputFile,
}

/// Writes `turbine.csv` (wind speed, carrier torque, speed and power, region from 0
/// to 30 m/s in 0.05 m/s steps) and `turbine.png` (torque and speed against wind
/// speed, the paper's Figure 5, and the power curve `P = Tc ωc` coloured by the four
/// operating regions, its Figure 3).
fn turbine_curves(curve: &TurbineCurve, files: TurbineFiles) -> Result<(), CliError> {
    let (mut csv, csv_path) = files.csv;
    let (mut v, mut torque, mut speed) = (Vec::new(), Vec::new(), Vec::new());
    // Power per region, NaN outside it (so each region is its own curve).
    let mut power = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
    for j in 0..=600 {
        let w = j as f64 * 0.05;
        let (t_c, omega_c) = (curve.torque(w), curve.speed(w));
        csv.write_values(&[
            w,
            t_c,
            omega_c,
            t_c * omega_c,
            curve.region(w) as i32 as f64,
        ])
        .map_err(io_error(&csv_path))?;
        let region = curve.region(w) as usize;
        for (r, p) in power.iter_mut().enumerate() {
            p.push(if r + 1 == region {
                t_c * omega_c / 1e6
            } else {
                f64::NAN
            });
        }
        v.push(w);
        torque.push(t_c / 1e3);
        speed.push(omega_c * 30.0 / std::f64::consts::PI);
    }
    csv.finish().map_err(io_error(&csv_path))?;
    let png = files.png;
    let region_names = [
        "1: v < cut-in, parked",
        "2: P = ½ρACp v³",
        "3: rated power",
        "4: v > cut-out, parked",
    ];
    let region_series: Vec<Series> = power
        .iter()
        .zip(region_names)
        .map(|(p, name)| Series { name, x: &v, y: p })
        .collect();
    let panels = [
        Panel::Lines {
            labels: Labels {
                title: "(a) Input torque and wind speed",
                x: "v [m/s]",
                y: "T_c [kN·m]",
            },
            series: &[Series {
                name: "",
                x: &v,
                y: &torque,
            }],
        },
        Panel::Lines {
            labels: Labels {
                title: "(b) Input speed and wind speed",
                x: "v [m/s]",
                y: "ω_c [rpm]",
            },
            series: &[Series {
                name: "",
                x: &v,
                y: &speed,
            }],
        },
        Panel::Lines {
            labels: Labels {
                title: "(c) Power curve and operating regions (paper Figure 3)",
                x: "v [m/s]",
                y: "P [MW]",
            },
            series: &region_series,
        },
    ];
    save_png(&png.temp, (1500, 500), (1, 3), &panels)?;
    Ok(())
}
