//! Physical checks of the analyses: the quasi-static spectrum sits on the mesh
//! harmonics set by the excitation, and a known periodic case is period-1 with a
//! negative exponent.

mod cli_common;

use cli_common::floquet::floquet_exponents;
use cli_common::single_omega::bifurcation_and_section_at;
use cli_common::{column, out_dir, read_csv};
use planetary_gear::analysis::classify::Motion;
use planetary_gear::cli::common::{CheckArgs, CommonArgs, LoadChoice, SolverChoice, SweepArgs};
use planetary_gear::cli::orbit::{self, OrbitArgs, OrbitReport};
use planetary_gear::model::modes::natural_frequencies;
use planetary_gear::model::{Derived, Params, PLANETS};

fn sweep_args() -> SweepArgs {
    SweepArgs {
        load: LoadChoice::Cyclic,
        // Locked to the mesh frequency: periodic forcing, so that these orbits have
        // the single period whose spectrum and class the tests check.
        fluct_ratio: Some(1.0),
        wind_sample_periods: None,
        transient: 100,
        sampled: 100,
        solver: SolverChoice::Rk4,
        steps_per_period: 128,
        samples_per_period: Some(32),
        symmetric: false,
    }
}

fn orbit_with(name: &str, omega: f64, set: &[&str]) -> (OrbitReport, Vec<f64>, Vec<f64>) {
    let out = out_dir(name);
    let args = OrbitArgs {
        common: CommonArgs {
            out: out.to_path_buf(),
            ki: None,
            seed: None,
            set: set.iter().map(|s| s.to_string()).collect(),
            allow_large: false,
        },
        sweep: sweep_args(),
        check: CheckArgs { check_periods: 0 },
        omega,
        max_order: 5.0,
        log: false,
    };
    let report = orbit::run(&args).unwrap();
    let (_, rows) = read_csv(&out.join("orbit_spectrum.csv"));
    (report, column(&rows, 0), column(&rows, 1))
}

/// Checks that the largest peak is at `order` and that nothing above `fraction` of
/// it lies more than 0.05 orders away from an integer order.
fn assert_on_harmonics(orders: &[f64], amplitudes: &[f64], order: f64, fraction: f64) {
    let (i_max, a_max) = amplitudes
        .iter()
        .enumerate()
        .skip(1)
        .fold((0, 0.0), |b, (i, &a)| if a > b.1 { (i, a) } else { b });
    assert!(
        (orders[i_max] - order).abs() < 1e-9,
        "peak at {}",
        orders[i_max]
    );
    for (o, a) in orders.iter().zip(amplitudes).skip(1) {
        if (o - o.round()).abs() > 0.05 {
            assert!(*a < fraction * a_max, "{a} at order {o} (peak {a_max})");
        }
    }
}

#[test]
fn quasi_static_mesh_error_gives_the_mesh_frequency() {
    // Ω = 0.05, constant stiffness and torque: the mesh error E sin Φ is the only
    // excitation, so the response is at 1× f_mesh.
    let (report, orders, amplitudes) = orbit_with(
        "quasi-static-error",
        0.05,
        &["k_fluct=0", "cyclic_amplitude=0"],
    );
    assert_on_harmonics(&orders, &amplitudes, 1.0, 0.01);
    // Quasi-static: the gears follow the error, so the deflection x = δ − e that the
    // spring carries hardly changes; only inertia makes it respond. Far below the
    // resonances each elastic mode i adds (Ω/Ωᵢ)² of its share of E/b = 0.2
    // (x = δ − e with δ = e/(1 − r²) for one mode), so the amplitude lies between
    // (Ω/Ω_top)² E/b and (Ω/Ω₁)² E/b, Ωᵢ = 2π fᵢ/ωn (measured 3.9e-4 in
    // [2.1e-4, 7.7e-4]).
    let p = Params::default();
    let d = Derived::new(&p).unwrap();
    let modes = natural_frequencies(&p, &d, PLANETS);
    let ratio = |f: f64| 0.05 * d.omega_n / (2.0 * std::f64::consts::PI * f);
    let e_over_b = p.e_sp / p.b_sp;
    let (low, high) = (
        ratio(modes[modes.len() - 1]).powi(2) * e_over_b,
        ratio(modes[1]).powi(2) * e_over_b,
    );
    assert!(
        report.peak_amplitude > low && report.peak_amplitude < high,
        "{} not in [{low}, {high}]: {report}",
        report.peak_amplitude
    );
}

#[test]
fn quasi_static_stiffness_gives_stiffness_harmonics() {
    // Errors zero, κ > 0: the deflection follows F/k(Φ), peaks at integer orders.
    let (_, orders, amplitudes) = orbit_with(
        "quasi-static-stiffness",
        0.05,
        &["E_sp=0", "E_rp=0", "cyclic_amplitude=0"],
    );
    assert_on_harmonics(&orders, &amplitudes, 1.0, 0.01);
    let at = |k: f64| {
        let i = orders.iter().position(|o| (o - k).abs() < 1e-9).unwrap();
        amplitudes[i]
    };
    assert!(at(2.0) > 1e-3 * at(1.0), "stiffness harmonics present");
}

#[test]
fn heavy_load_far_from_resonance_is_period_one_and_stable() {
    // Twice rated torque keeps every mesh in contact; Ω = 2.5 lies above the primary
    // resonances (Ω ≈ 0.81, 1.0, 1.54) and between the parametric ones.
    let (report, _, _) = orbit_with("period-one", 2.5, &["T_mean=1.4e6"]);
    assert_eq!(report.motion, Motion::Periodic(1), "{report}");
    assert!(report.lyapunov_per_period < 0.0, "{report}");
    assert!(report.lyapunov_per_second < 0.0, "{report}");
}

/// The adaptive solver path of the sweeps gives the same orbit as fixed-step RK4:
/// same class, the same spectral peak, and an exponent equal to the largest
/// Floquet exponent of the orbit (the meshes in contact: −142.9 1/s, near the decay
/// rate ζω₁ = 0.05 · 2π · 447.3 Hz = 140.5 1/s of the lowest elastic mode of the
/// mean stiffness), at the default tolerance and at `rtol = 1e-12`. (The adaptive
/// estimate was once 6 % (rtol 1e-9) to 23 % (rtol 1e-12) low, and drifted toward 0
/// over long windows: a difference in the nominal carrier angle between its two
/// trajectories, neutral, grew with every renormalisation; `src/cli/sweep.rs`.)
#[test]
fn adaptive_and_rk4_sweeps_agree_on_a_periodic_orbit() {
    let run = |name: &str, solver: SolverChoice, rtol: Option<&str>| {
        let out = out_dir(name);
        let mut set = vec!["T_mean=1.4e6".to_string()];
        set.extend(rtol.map(|r| format!("rtol={r}")));
        let args = OrbitArgs {
            common: CommonArgs {
                out: out.to_path_buf(),
                ki: None,
                seed: None,
                set,
                allow_large: false,
            },
            // Longer than the other orbits: the exponent's perturbation starts with
            // a part along the planet modes too, whose decay is close to the lowest
            // mode's at this load; 100 periods of alignment and 300 of window keep
            // their trace in the estimate below 1 %.
            sweep: SweepArgs {
                solver,
                transient: 300,
                sampled: 300,
                ..sweep_args()
            },
            check: CheckArgs { check_periods: 0 },
            omega: 2.5,
            max_order: 5.0,
            log: false,
        };
        orbit::run(&args).unwrap()
    };
    let (rk4, adaptive, tight) = (
        run("solver-rk4", SolverChoice::Rk4, None),
        run("solver-adaptive", SolverChoice::Adaptive, None),
        run(
            "solver-adaptive-tight",
            SolverChoice::Adaptive,
            Some("1e-12"),
        ),
    );
    assert_eq!(adaptive.motion, Motion::Periodic(1), "{adaptive}");
    assert_eq!(adaptive.motion, rk4.motion);
    let heavy = Params {
        t_mean: 1.4e6,
        ..Params::default()
    };
    let period = 1.0 / rk4.f_mesh;
    let decay = floquet_exponents(2.5, &heavy).0 / period;
    assert!((decay / (-0.05 * 2.0 * std::f64::consts::PI * 447.3) - 1.0).abs() < 0.03);
    for r in [&rk4, &adaptive, &tight] {
        assert!((r.lyapunov_per_second / decay - 1.0).abs() < 0.01, "{r}");
        // The standard error covers the estimate's error (here about 5 % of |λT|,
        // the error below 2 %: batch means are conservative where the stretch per
        // period repeats, as on a periodic orbit, and its mean converges as 1/n).
        let error = r.lyapunov_per_period - decay / r.f_mesh;
        let se = r.lyapunov_std_error_per_period;
        assert!(
            error.abs() <= 2.0 * se && se < 0.1 * r.lyapunov_per_period.abs(),
            "{r}"
        );
    }
    assert_eq!(adaptive.peak_order, rk4.peak_order);
    let amplitude = adaptive.peak_amplitude / rk4.peak_amplitude;
    assert!((amplitude - 1.0).abs() < 1e-4, "{adaptive} vs {rk4}");
}

/// A cyclic load at a rational fraction of the mesh frequency, `--fluct-ratio p/q`,
/// makes the forcing periodic with `qT`: at Ω = 2.5 (stable) the response has that
/// period, shows `q` points in the section at `T` (the Poincaré rows), and is
/// period-1 of its forcing, not the period-`q` that the section at `T` alone would
/// call it (a period doubling that is none). An integer ratio keeps the section at
/// `T`; a ratio typed with six decimals is the fraction it stands for.
#[test]
fn a_rational_load_ratio_is_not_a_period_doubling() {
    for (ratio, q) in [("0.5", 2), ("0.333333", 3), ("2", 1)] {
        let ((header, row), mut section) =
            bifurcation_and_section_at(&format!("fluct_{ratio}"), 2.5, &["--fluct-ratio", ratio]);
        let at = |name: &str| row[header.iter().position(|h| h == name).unwrap()].clone();
        assert_eq!(at("class"), "period-1", "--fluct-ratio {ratio}");
        // The section's points in clusters: a gap above a hundredth of their spread
        // starts a new one (1/3 typed as 0.333333 drifts by 3.3e-7 of a cycle per
        // period, so its clusters are short arcs).
        section.sort_by(f64::total_cmp);
        let spread = section[section.len() - 1] - section[0];
        let clusters = 1 + section
            .windows(2)
            .filter(|w| w[1] - w[0] > 0.01 * spread + 1e-12)
            .count();
        assert_eq!(clusters, q, "--fluct-ratio {ratio}: {section:?}");
    }
}
