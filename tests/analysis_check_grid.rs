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
//! At most two points of the hundred may change so. Beyond them a point may change
//! where the committed motion is planet-symmetric and unstable: the committed
//! implementation started the Lyapunov perturbation with equal weights, which kept
//! it inside the subspace where the three identical planets move alike, and it
//! started every Ω with the planets alike, so its motion never left that subspace.
//! Its exponent was that subspace's, blind to a planet mode that breaks the
//! symmetry. The current one perturbs in a generic direction and starts the
//! planets 1e-9 of the length scale apart; with `--symmetric` (the planets alike,
//! the committed trajectory up to round-off) its exponent tells where the symmetric
//! motion is unstable, `Λ_sym > lyapunov_tol`, and there the class may change, in
//! both grids (measured: 11 points from Ω = 1.40 to 1.83, where the real motion,
//! the symmetry broken, is chaotic or period-2 with up to twice the dynamic factor).
//!
//! Below Ω = 0.5 the exponents of the grids are checked against the decay of the
//! slowest elastic mode.

mod cli_common;

use clap::Parser;
use cli_common::single_omega::bifurcation_at;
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
            let gamma_rs = format!("gamma_rs={gamma}");
            let (header, row) = bifurcation_at(
                &format!("check_grid_{omega}_{gamma}"),
                omega,
                &["--set", "T_mean=5e4", "--set", &gamma_rs],
            );
            let class = header.iter().position(|h| h == "class").unwrap();
            row[class].clone()
        })
        .collect()
}

/// The check grid's summary (header, rows), the planets started alike if
/// `symmetric`.
fn check_grid(symmetric: bool) -> (Vec<String>, Vec<Vec<String>>) {
    let dir = out_dir(if symmetric {
        "check_grid_symmetric"
    } else {
        "check_grid"
    });
    let mut argv = vec![
        "test",
        "--out",
        dir.to_str().unwrap(),
        "--points",
        "100",
        "--check-periods",
        "0",
        "--set",
        "T_mean=5e4",
    ];
    if symmetric {
        argv.push("--symmetric");
    }
    let args = Wrap::parse_from(argv).args;
    bifurcation::run(&args).unwrap();
    read_csv(&dir.join("bifurcation_summary.csv"))
}

#[test]
fn classification_on_the_check_grid_is_unchanged_where_it_is_robust() {
    let (header, rows) = check_grid(false);
    let (_, symmetric) = check_grid(true);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (omega, class, lambda) = (col("Omega [1]"), col("class"), col("lambda_per_period [1]"));
    let reference = committed();
    assert_eq!(rows.len(), reference.len());
    assert_eq!(symmetric.len(), reference.len());
    let tol = ClassifyParams::default().lyapunov_tol;
    let band = 3.0 * tol;
    let kv = |r: &Vec<String>, planet: usize| -> f64 {
        r[col(&format!("Kv_sp{planet} [1]"))].parse().unwrap()
    };
    let mut changed = Vec::new();
    let mut unstable_symmetric = Vec::new();
    for ((row, sym), (w, c, l)) in rows.iter().zip(&symmetric).zip(&reference) {
        let w_now: f64 = row[omega].parse().unwrap();
        assert!((w_now - w).abs() <= 1e-12 * w, "grid Ω {w_now} vs {w}");
        let l_sym: f64 = sym[lambda].parse().unwrap();
        // Started alike, the planets move alike, bit for bit.
        assert_eq!(kv(sym, 1), kv(sym, 2), "Ω = {w}: symmetric start");
        for (grid, now) in [("current", row), ("symmetric", sym)] {
            if now[class] == *c {
                continue;
            }
            if l_sym > tol {
                if grid == "current" && l_sym > 0.1 {
                    // The instability is the planets': the broken symmetry grows until
                    // their motions differ.
                    let planets = [kv(row, 1), kv(row, 2), kv(row, 3)];
                    let (lo, hi) = planets
                        .iter()
                        .fold((f64::INFINITY, 0.0f64), |(lo, hi), &k| {
                            (lo.min(k), hi.max(k))
                        });
                    assert!(
                        hi - lo > 1e-3 * hi,
                        "Ω = {w}: K_v of the planets {planets:?}"
                    );
                }
                if unstable_symmetric.last() != Some(w) {
                    unstable_symmetric.push(*w);
                }
            } else {
                changed.push((
                    grid,
                    *w,
                    c.clone(),
                    *l,
                    now[class].clone(),
                    now[lambda].clone(),
                ));
            }
        }
    }
    assert!(
        (8..=20).contains(&unstable_symmetric.len()),
        "changes at unstable symmetric motions: {unstable_symmetric:?}"
    );
    for (grid, w, c, l, now, l_now) in &changed {
        if l.abs() <= band {
            continue;
        }
        let perturbed = classes_near_the_start(*w);
        assert!(
            perturbed.contains(c),
            "Ω = {w} ({grid}): class {c} (Λ = {l}) became {now} (Λ = {l_now}), |Λ| > \
             {band}, and round-off-sized changes of the start give only {perturbed:?}"
        );
    }
    for grid in ["current", "symmetric"] {
        let n = changed.iter().filter(|c| c.0 == grid).count();
        assert!(
            n <= 2,
            "{n} classes of the {grid} grid changed: {changed:?}"
        );
    }
    // Independently of any implementation: far below the first resonance a
    // disturbance of a planet-symmetric motion decays as the slowest symmetric mode,
    // λ = −ζ ω₁ (ω₁ of the mean stiffness), so per mesh period T = 2π/(Ω ωn) the
    // exponent is Λ = −2π ζ ω₁/(Ω ωn) (the stiffness variation and the cyclic load
    // shift it by up to 6 %): the committed grid's, below Ω = 0.5. The current
    // exponent sees the planet modes too; where the meshes stay in contact, below
    // Ω = 0.4 (the ring meshes open from Ω = 0.41), those decay faster and it is the
    // same (tests/analysis_floquet.rs checks it against the Floquet multipliers).
    let p = Params::default();
    let d = Derived::new(&p).unwrap();
    let omega_1 = 2.0 * std::f64::consts::PI * natural_frequencies(&p, &d, PLANETS)[1];
    let decay = |w: f64| -2.0 * std::f64::consts::PI * p.zeta * omega_1 / (w * d.omega_n);
    let loss_columns: Vec<usize> = (0..header.len())
        .filter(|&i| header[i].starts_with("contact_loss_"))
        .collect();
    let mut anchored = 0;
    for (row, (w, _, l)) in rows.iter().zip(&reference) {
        if *w >= 0.5 {
            continue;
        }
        let l_now: f64 = row[lambda].parse().unwrap();
        let mut checked = vec![("committed", *l)];
        if *w < 0.4 {
            assert!(
                loss_columns.iter().all(|&i| row[i] == "0"),
                "Ω = {w}: a mesh lost contact"
            );
            checked.push(("current", l_now));
        }
        for (which, x) in checked {
            assert!(
                (x / decay(*w) - 1.0).abs() < 0.08,
                "Ω = {w}: {which} Λ = {x}, the slowest symmetric mode's decay {}",
                decay(*w)
            );
        }
        anchored += 1;
    }
    assert!(anchored >= 10, "{anchored} points anchored");
    // The grid holds every kind of motion, so the check is not vacuous.
    for kind in ["period-1", "period-2", "quasi-periodic", "chaotic"] {
        assert!(reference.iter().any(|r| r.1 == kind), "{kind}");
        assert!(rows.iter().any(|r| r[class] == kind), "{kind} now");
    }
}
