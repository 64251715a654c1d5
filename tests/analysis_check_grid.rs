//! The bifurcation classification on a 100-point check grid against the committed
//! result of the implementation before the speed work (`tests/golden/
//! bifurcation_check_grid.csv`: cyclic load at T_mean = 50 kN·m, Ω from 0.1 to 4,
//! 300 transient and 200 sampled mesh periods, 128 RK4 steps per period — a grid
//! with period-1, period-2, quasi-periodic and chaotic motion).
//!
//! The faster sin/cos of the mesh phase changes results by round-off, and a chaotic
//! trajectory amplifies round-off: after a few hundred periods the two
//! implementations follow different (equally valid) trajectories. The class must
//! not change where it is robust. It may change only where the committed
//! exponent is within the Benettin estimate's accuracy of the decision threshold:
//! `|Λ| ≤ 3 · lyapunov_tol` (0.03 per period, [`ClassifyParams`]), at most two
//! points of the hundred. (At Ω = 0.691, the edge of a chaotic window, the committed
//! Λ = +0.018 per period; a change of `gamma_rs` by 1e-15 already flips that point
//! in the old implementation.)

mod cli_common;

use clap::Parser;
use cli_common::{out_dir, read_csv};
use planetary_gear::analysis::classify::ClassifyParams;
use planetary_gear::cli::bifurcation::{self, BifurcationArgs};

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
        assert!(
            l.abs() <= band,
            "Ω = {w}: class {c} (Λ = {l}) became {now} (Λ = {l_now}), but |Λ| > {band}"
        );
    }
    assert!(
        changed.len() <= 2,
        "{} classes changed: {changed:?}",
        changed.len()
    );
    // The grid holds every kind of motion, so the check is not vacuous.
    for kind in ["period-1", "period-2", "quasi-periodic", "chaotic"] {
        assert!(reference.iter().any(|r| r.1 == kind), "{kind}");
        assert!(rows.iter().any(|r| r[class] == kind), "{kind} now");
    }
}
