//! The bifurcation classification on a 100-point check grid against the committed
//! result of the implementation before the speed work (`tests/golden/
//! bifurcation_check_grid.csv`: cyclic load at T_mean = 50 kN·m, Ω from 0.1 to 4,
//! 300 transient and 200 sampled mesh periods, 128 RK4 steps per period — a grid
//! with period-1, period-2, quasi-periodic and chaotic motion).
//!
//! The faster sin/cos of the mesh phase (and every later rewrite of the
//! right-hand side's arithmetic) changes results by round-off, and a chaotic
//! trajectory amplifies round-off: after a few hundred periods the two
//! implementations follow different (equally valid) trajectories. The class must
//! not change where it is robust. It may change only where it is not:
//! - where the committed exponent is within the Benettin estimate's accuracy of the
//!   decision threshold, `|Λ| ≤ 3 · lyapunov_tol` (0.03 per period,
//!   [`ClassifyParams`]) (at Ω = 0.691, the edge of a chaotic window, the committed
//!   Λ = +0.018 per period; a change of `gamma_rs` by 1e-15 already flips that point
//!   in the old implementation);
//! - or where the current implementation itself shows the committed class under a
//!   round-off-sized change of the start: `gamma_rs` (the ring mesh phase, 0 by
//!   default) set to one of 1e-15 … 1e-14, which moves every ring mesh phase by
//!   less than `1e-13` rad. There two motions coexist and round-off picks one: at
//!   Ω = 0.7697 the committed class is period-1 (Λ = −0.126), the implementation
//!   of commit b48cf2c gives period-1 at `gamma_rs` = 0, 1e-15,
//!   2e-15, 5e-15, 1e-14 but chaotic (Λ = +0.020) at 3e-15, and the current one
//!   chaotic at 0, 1e-15, 2e-15 but period-1 at 3e-15, 5e-15, 1e-14.
//!
//! At most two points of the hundred may change. Below Ω = 0.5 the exponents of both
//! grids are checked against the decay of the slowest elastic mode.

mod cli_common;

use clap::Parser;
use cli_common::{out_dir, read_csv};
use planetary_gear::analysis::classify::ClassifyParams;
use planetary_gear::cli::bifurcation::{self, BifurcationArgs};
use planetary_gear::model::modes::natural_frequencies;
use planetary_gear::model::{Derived, Params, PLANETS};

#[derive(Parser)]
struct Wrap {
    #[command(flatten)]
    args: BifurcationArgs,
}

/// (Ω, class, Λ per period) of the committed grid.
fn committed() -> Vec<(f64, String, f64)> {
    let text = include_str!("golden/bifurcation_check_grid.csv");
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].parse().unwrap(),
                f[1].to_string(),
                f[2].parse().unwrap(),
            )
        })
        .collect()
}

/// The classes at the single Ω `omega` (the check grid's settings) with `gamma_rs`
/// moved by round-off-sized amounts.
fn classes_near_the_start(omega: f64) -> Vec<String> {
    ["1e-15", "2e-15", "3e-15", "5e-15", "1e-14"]
        .iter()
        .map(|gamma| {
            let dir = out_dir(&format!("check_grid_{omega}_{gamma}"));
            let w = omega.to_string();
            let args = Wrap::parse_from([
                "test",
                "--out",
                dir.to_str().unwrap(),
                "--omega-min",
                &w,
                "--omega-max",
                &w,
                "--points",
                "1",
                "--check-periods",
                "0",
                "--set",
                "T_mean=5e4",
                "--set",
                &format!("gamma_rs={gamma}"),
            ])
            .args;
            bifurcation::run(&args).unwrap();
            let (header, rows) = read_csv(&dir.join("bifurcation_summary.csv"));
            let class = header.iter().position(|h| h == "class").unwrap();
            rows[0][class].clone()
        })
        .collect()
}

#[test]
fn classification_on_the_check_grid_is_unchanged_where_it_is_robust() {
    let dir = out_dir("check_grid");
    let args = Wrap::parse_from([
        "test",
        "--out",
        dir.to_str().unwrap(),
        "--points",
        "100",
        "--check-periods",
        "0",
        "--set",
        "T_mean=5e4",
    ])
    .args;
    bifurcation::run(&args).unwrap();
    let (header, rows) = read_csv(&dir.join("bifurcation_summary.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (omega, class, lambda) = (col("Omega [1]"), col("class"), col("lambda_per_period [1]"));
    let reference = committed();
    assert_eq!(rows.len(), reference.len());
    let band = 3.0 * ClassifyParams::default().lyapunov_tol;
    let mut changed = Vec::new();
    for (row, (w, c, l)) in rows.iter().zip(&reference) {
        let w_now: f64 = row[omega].parse().unwrap();
        assert!((w_now - w).abs() <= 1e-12 * w, "grid Ω {w_now} vs {w}");
        if row[class] != *c {
            changed.push((*w, c.clone(), *l, row[class].clone(), row[lambda].clone()));
        }
    }
    for (w, c, l, now, l_now) in &changed {
        if l.abs() <= band {
            continue;
        }
        let perturbed = classes_near_the_start(*w);
        assert!(
            perturbed.contains(c),
            "Ω = {w}: class {c} (Λ = {l}) became {now} (Λ = {l_now}), |Λ| > {band}, and \
             round-off-sized changes of the start give only {perturbed:?}"
        );
    }
    assert!(
        changed.len() <= 2,
        "{} classes changed: {changed:?}",
        changed.len()
    );
    // Independently of any implementation: below Ω = 0.5, far below the first
    // resonance, the meshes stay in contact and a disturbance decays as the slowest
    // elastic mode, λ = −ζ ω₁ (ω₁ of the mean stiffness), so per mesh period
    // T = 2π/(Ω ωn) the exponent is Λ = −2π ζ ω₁/(Ω ωn), for the committed grid and
    // for this one (the stiffness variation and the cyclic load shift it by up to 6 %).
    let p = Params::default();
    let d = Derived::new(&p).unwrap();
    let omega_1 = 2.0 * std::f64::consts::PI * natural_frequencies(&p, &d, PLANETS)[1];
    let decay = |w: f64| -2.0 * std::f64::consts::PI * p.zeta * omega_1 / (w * d.omega_n);
    let mut anchored = 0;
    for (row, (w, _, l)) in rows.iter().zip(&reference) {
        if *w < 0.5 {
            let l_now: f64 = row[lambda].parse().unwrap();
            for (which, x) in [("committed", *l), ("current", l_now)] {
                assert!(
                    (x / decay(*w) - 1.0).abs() < 0.08,
                    "Ω = {w}: {which} Λ = {x}, the slowest mode's decay {}",
                    decay(*w)
                );
            }
            anchored += 1;
        }
    }
    assert!(anchored >= 10, "{anchored} points anchored");
    // The grid holds every kind of motion, so the check is not vacuous.
    for kind in ["period-1", "period-2", "quasi-periodic", "chaotic"] {
        assert!(reference.iter().any(|r| r.1 == kind), "{kind}");
        assert!(rows.iter().any(|r| r[class] == kind), "{kind} now");
    }
}
