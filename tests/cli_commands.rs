//! Small-grid runs of every subcommand through the library: well-formed CSV
//! (header, column counts, numbers, row counts), the column convention
//! (`name [unit]`, `time [s]` first in time histories, FMU names and units) on every
//! file, and valid PNG files.

mod cli_common;

use std::f64::consts::PI;

use clap::Parser;
use cli_common::{assert_convention, check_png, column, out_dir, read_csv};
use planetary_gear::analysis::classify::Motion;
use planetary_gear::cli::{bifurcation, orbit, simulate, spectrum3d};
use planetary_gear::fmu::variables::{Causality, VARIABLES};

/// Parses subcommand arguments as the binary would.
#[derive(Parser)]
struct Wrap<T: clap::Args> {
    #[command(flatten)]
    args: T,
}

fn parse<T: clap::Args>(args: &[&str]) -> T {
    Wrap::<T>::try_parse_from(std::iter::once("test").chain(args.iter().copied()))
        .unwrap_or_else(|e| panic!("{e}"))
        .args
}

/// `time [s]` and every FMU output as `name [unit]`, in the model description's
/// order, built from the model description independently of the writer.
fn fmu_history_header() -> Vec<String> {
    let mut h = vec!["time [s]".to_string()];
    h.extend(
        VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Output)
            // Dimensionless outputs (the load-sharing factors) declare no unit: `[1]`.
            .map(|v| format!("{} [{}]", v.name, v.unit.unwrap_or("1"))),
    );
    h
}

#[test]
fn simulate_writes_histories_and_turbine_curves() {
    let dir = out_dir("simulate");
    let out = dir.to_str().unwrap();
    for source in ["weibull_wind", "torque_speed_input", "cyclic", "coupled"] {
        let args: simulate::SimulateArgs = parse(&[
            "--out",
            out,
            "--source",
            source,
            "--duration",
            "2",
            "--dt",
            "0.01",
        ]);
        let report = simulate::run(&args).unwrap();
        assert_eq!(report.rows, 201, "{source}");
        let (header, rows) = read_csv(&dir.join("simulate.csv"));
        assert_eq!(header, fmu_history_header());
        for field in [
            "F_sp1 [N]",
            "T_c [N.m]",
            "omega_s [rad/s]",
            "x_rp2 [m]",
            "v [m/s]",
        ] {
            assert!(header.iter().any(|h| h == field), "{field} in {header:?}");
        }
        assert_convention(&dir.join("simulate.csv"), &[]);
        assert_eq!(rows.len(), 201);
        for (c, name) in header.iter().enumerate() {
            assert!(
                column(&rows, c).iter().all(|v| v.is_finite()),
                "{source} {name}"
            );
        }
        let t = column(&rows, 0);
        assert!((t[200] - 2.0).abs() < 1e-12);
        check_png(&dir.join("simulate.png"), (1000, 800));
    }
    let (header, rows) = read_csv(&dir.join("turbine.csv"));
    assert_eq!(
        header,
        [
            "v [m/s]",
            "T_c [N.m]",
            "omega_c [rad/s]",
            "P [W]",
            "region [1]"
        ]
    );
    assert_eq!(rows.len(), 601);
    let torque = column(&rows, 1);
    assert!(
        (torque[300] - 700e3).abs() < 200.0,
        "rated torque at 15 m/s"
    );
    check_png(&dir.join("turbine.png"), (1000, 400));
}

#[test]
fn bifurcation_small_grid() {
    let dir = out_dir("bifurcation");
    let args: bifurcation::BifurcationArgs = parse(&[
        "--out",
        dir.to_str().unwrap(),
        "--omega-min",
        "0.5",
        "--omega-max",
        "2.5",
        "--points",
        "5",
        "--transient",
        "60",
        "--sampled",
        "40",
        "--threads",
        "1",
    ]);
    let report = bifurcation::run(&args).unwrap();
    assert_eq!(report.points, 5);
    assert_eq!(report.rows, 200);
    assert_eq!(report.counts().iter().sum::<usize>(), 5);
    let (header, rows) = read_csv(&dir.join("bifurcation.csv"));
    assert_eq!(
        header,
        [
            "Omega [1]",
            "k [1]",
            "X [1]",
            "dX_dtau [1]",
            "X_rp [1]",
            "dX_rp_dtau [1]",
            "sweep"
        ]
    );
    assert_convention(&dir.join("bifurcation.csv"), &["sweep"]);
    assert_eq!(rows.len(), 200);
    assert!(rows.iter().all(|r| r[6] == "independent"));
    let omega = column(&rows, 0);
    assert!(omega.windows(2).all(|w| w[0] <= w[1]), "rows in Ω order");
    assert_eq!((omega[0], omega[199]), (0.5, 2.5));
    for c in 1..6 {
        assert!(column(&rows, c).iter().all(|v| v.is_finite()));
    }
    let (header, rows) = read_csv(&dir.join("bifurcation_summary.csv"));
    assert_eq!(
        header[..9],
        [
            "Omega [1]",
            "lambda_per_period [1]",
            "lambda_per_second [1/s]",
            "lambda_se_per_period [1]",
            "class",
            "period [1]",
            "converged [1]",
            "class_first",
            "sweep"
        ]
    );
    assert_eq!(header.len(), 9 + 6 * 6);
    assert_eq!(
        header[9..15],
        [
            "Kv_sp1 [1]",
            "dte_rms_sp1 [m]",
            "dte_pp_sp1 [m]",
            "contact_loss_sp1 [1]",
            "back_contact_sp1 [1]",
            "regime_sp1"
        ]
    );
    assert_eq!(header[44], "regime_rp3");
    let regimes: Vec<String> = ["sp1", "sp2", "sp3", "rp1", "rp2", "rp3"]
        .iter()
        .map(|m| format!("regime_{m}"))
        .collect();
    let mut text: Vec<&str> = vec!["class", "class_first", "sweep"];
    text.extend(regimes.iter().map(String::as_str));
    assert_convention(&dir.join("bifurcation_summary.csv"), &text);
    assert_eq!(rows.len(), 5);
    for r in &rows {
        assert!(Motion::from_label(&r[4]).is_some(), "{r:?}");
        assert!(Motion::from_label(&r[7]).is_some(), "{r:?}");
        assert!(r[6] == "0" || r[6] == "1", "{r:?}");
        let (per_period, per_second): (f64, f64) = (r[1].parse().unwrap(), r[2].parse().unwrap());
        assert!(per_period.is_finite() && per_second.is_finite());
        let std_error: f64 = r[3].parse().unwrap();
        assert!(std_error > 0.0 && std_error < 0.1, "{r:?}");
        // Rated torque, every mesh loaded: K_v > 1 and the gap never entered.
        for m in 0..6 {
            let kv: f64 = r[9 + 6 * m].parse().unwrap();
            assert!(kv > 1.0 && kv < 5.0, "{r:?}");
        }
    }
    check_png(&dir.join("bifurcation.png"), (1000, 600));
    check_png(&dir.join("response.png"), (1000, 600));
}

#[test]
fn bifurcation_under_wind_load() {
    let dir = out_dir("bifurcation-wind");
    let args: bifurcation::BifurcationArgs = parse(&[
        "--out",
        dir.to_str().unwrap(),
        "--load",
        "wind",
        "--wind-sample-periods",
        "10",
        "--omega-min",
        "1",
        "--omega-max",
        "2",
        "--points",
        "2",
        "--transient",
        "30",
        "--sampled",
        "30",
        "--threads",
        "1",
    ]);
    let report = bifurcation::run(&args).unwrap();
    assert_eq!(report.rows, 60);
    let (_, rows) = read_csv(&dir.join("bifurcation_summary.csv"));
    assert_eq!(rows.len(), 2);
}

#[test]
fn spectrum3d_long_and_wide() {
    let dir = out_dir("spectrum3d");
    let out = dir.to_str().unwrap();
    let common = [
        "--out",
        out,
        "--omega-min",
        "0.5",
        "--omega-max",
        "1.5",
        "--points",
        "3",
        "--transient",
        "40",
        "--sampled",
        "50",
        "--threads",
        "1",
    ];
    let args: spectrum3d::Spectrum3dArgs = parse(&common);
    let report = spectrum3d::run(&args).unwrap();
    assert_eq!(report.bins, 251);
    assert_eq!(report.rows, 3 * 251);
    let (header, rows) = read_csv(&dir.join("spectrum3d.csv"));
    assert_eq!(
        header,
        [
            "Omega [1]",
            "order [1]",
            "amplitude [1]",
            "amplitude_rp [1]"
        ]
    );
    assert_convention(&dir.join("spectrum3d.csv"), &[]);
    assert_eq!(rows.len(), 3 * 251);
    for c in [2, 3] {
        assert!(column(&rows, c).iter().all(|a| a.is_finite() && *a >= 0.0));
    }
    check_png(&dir.join("spectrum3d.png"), (1000, 600));

    let mut wide: Vec<&str> = common.to_vec();
    wide.extend([
        "--format",
        "wide",
        "--max-order",
        "3",
        "--order-step",
        "0.05",
    ]);
    let args: spectrum3d::Spectrum3dArgs = parse(&wide);
    let report = spectrum3d::run(&args).unwrap();
    assert_eq!(report.bins, 61);
    let (header, rows) = read_csv(&dir.join("spectrum3d.csv"));
    assert_eq!(header.len(), 1 + 2 * 61);
    assert_eq!(
        (&*header[0], &*header[1], &*header[62]),
        ("Omega [1]", "A_0.0000 [1]", "Arp_0.0000 [1]")
    );
    assert_convention(&dir.join("spectrum3d.csv"), &[]);
    assert_eq!(rows.len(), 3);
    for c in 0..123 {
        assert!(column(&rows, c).iter().all(|v| v.is_finite()));
    }
}

#[test]
fn orbit_files() {
    let dir = out_dir("orbit");
    let args: orbit::OrbitArgs = parse(&[
        "--out",
        dir.to_str().unwrap(),
        "--omega",
        "1.5",
        "--transient",
        "100",
        "--sampled",
        "64",
    ]);
    let report = orbit::run(&args).unwrap();
    let (header, rows) = read_csv(&dir.join("orbit_phase.csv"));
    assert_eq!(header, ["time [s]", "tau [1]", "X [1]", "dX_dtau [1]"]);
    assert_eq!(rows.len(), 64 * orbit::ORBIT_SAMPLES, "smooth by default");
    let (time, tau) = (column(&rows, 0), column(&rows, 1));
    assert!(tau.windows(2).all(|w| w[1] > w[0]));
    // τ = ωn t: one ratio for every row.
    let omega_n = tau[0] / time[0];
    assert!((omega_n - 3488.5).abs() < 1.0, "ωn = {omega_n}");
    for (t, tau) in time.iter().zip(&tau) {
        assert!((tau / t - omega_n).abs() <= 1e-9 * omega_n);
    }
    // The window recorded is the last: after 100 transient, 64 sampled and the 600
    // periods of the default check window (τ per mesh period 2π/Ω).
    let first = (100.0 + 64.0 + 600.0 + 1.0 / orbit::ORBIT_SAMPLES as f64) * 2.0 * PI / 1.5;
    assert!(
        (tau[0] / first - 1.0).abs() < 1e-12,
        "τ0 = {}, expected {first}",
        tau[0]
    );
    let (header, rows) = read_csv(&dir.join("orbit_poincare.csv"));
    assert_eq!(header, ["k [1]", "X [1]", "dX_dtau [1]"]);
    assert_eq!(rows.len(), 64);
    let (header, rows) = read_csv(&dir.join("orbit_spectrum.csv"));
    assert_eq!(header, ["order [1]", "amplitude [1]", "amplitude_rp [1]"]);
    for name in [
        "orbit_phase.csv",
        "orbit_poincare.csv",
        "orbit_spectrum.csv",
    ] {
        assert_convention(&dir.join(name), &[]);
    }
    let order = column(&rows, 0);
    assert!(*order.last().unwrap() <= 5.0 && order.len() > 300);
    check_png(&dir.join("orbit.png"), (1500, 500));
    assert!(report.lyapunov_per_period.is_finite());
}
