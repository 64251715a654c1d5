//! The sweep's Lyapunov exponent against Floquet theory, at low Ω where the meshes
//! stay in contact: there the model is linear in its state between the backlash
//! edges, with the stiffness periodic in the mesh period `T`, and the exponents
//! are `ln |μ| / T` of the multipliers `μ` of the monodromy matrix (the state
//! map over one period of the homogeneous part). The matrix is built here by finite
//! differences of the right-hand side integrated over one period by a plain RK4
//! written in this file (not the crate's solvers), started at the quasi-static
//! equilibrium, one column per state component; the two multipliers of the
//! neutral rigid-body rotation (exactly 1) are left out. The largest of the others,
//! `Λ = ln max |μ|` per period, is the exponent the sweep must report.
//!
//! The largest multiplier need not be the slowest mode of the mean stiffness: near
//! `n Ω ωn ≈ 2 ω_planet` a harmonic of the stiffness pumps the planet modes, which
//! with the planets alike a symmetric perturbation never reaches. At Ω = 0.494 the
//! planets' multiplier decays at about 78 s⁻¹ against mode 1's 140 s⁻¹.

mod cli_common;

use cli_common::floquet::floquet_exponents;
use cli_common::single_omega::bifurcation_at;
use planetary_gear::model::Params;

/// The sweep's exponent per mesh period at `omega` with the parameters `sets`
/// (cyclic load, 300 transient and 200 sampled periods; 128 RK4 steps per period,
/// or Dormand–Prince at the default tolerance if `adaptive`), and the largest
/// fraction of the time any mesh spent out of contact.
fn sweep_exponent(omega: f64, sets: &[&str], symmetric: bool, adaptive: bool) -> (f64, f64) {
    let mut extra: Vec<&str> = sets.iter().flat_map(|set| ["--set", set]).collect();
    if symmetric {
        extra.push("--symmetric");
    }
    if adaptive {
        extra.extend(["--solver", "adaptive"]);
    }
    let name = format!("floquet_{omega}_{}_{symmetric}_{adaptive}", sets.join("_"));
    let (header, row) = bifurcation_at(&name, omega, &extra);
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let lambda = row[column("lambda_per_period [1]")].parse().unwrap();
    let contact_loss = header
        .iter()
        .enumerate()
        .filter(|(_, h)| h.starts_with("contact_loss_"))
        .map(|(i, _)| row[i].parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    (lambda, contact_loss)
}

#[test]
fn the_exponent_is_the_largest_floquet_exponent_in_contact() {
    // The check grid's light load, below the Ω where the ring meshes first open
    // (from about Ω = 0.41 there): the slowest mode is a symmetric one.
    let light = Params {
        t_mean: 5e4,
        ..Params::default()
    };
    for omega in [0.1, 0.2, 0.3, 0.35] {
        let (floquet, _) = floquet_exponents(omega, &light);
        for symmetric in [false, true] {
            let (sweep, loss) = sweep_exponent(omega, &["T_mean=5e4"], symmetric, false);
            assert_eq!(loss, 0.0, "Ω = {omega}: the meshes must stay in contact");
            assert!(
                (sweep / floquet - 1.0).abs() < 0.01,
                "Ω = {omega} (symmetric start: {symmetric}): sweep Λ = {sweep}, Floquet \
                 {floquet}"
            );
        }
    }
}

#[test]
fn the_exponent_sees_the_planet_modes_that_break_the_symmetry() {
    // A heavy load (the meshes in contact) and light damping: at Ω = 1 a planet mode
    // decays slowest (Λ = −0.073 against −0.105 of the symmetric subspace), and at
    // Ω = 2, the mesh frequency twice the planet modes' 556 Hz, the stiffness's
    // variation excites them parametrically: a multiplier beyond 1 (Λ = +0.014),
    // where the symmetric subspace still decays (−0.052). A perturbation kept
    // planet-symmetric reports the symmetric value at both; the sweep's must report
    // the largest, positive at Ω = 2, from either start.
    let heavy = Params {
        t_mean: 1.4e6,
        zeta: 0.02,
        ..Params::default()
    };
    let sets = ["T_mean=1.4e6", "zeta=0.02"];
    for omega in [1.0, 2.0] {
        let (floquet, symmetric_subspace) = floquet_exponents(omega, &heavy);
        assert!(
            floquet > symmetric_subspace + 0.02,
            "Ω = {omega}: Floquet {floquet}, symmetric subspace {symmetric_subspace}"
        );
        for symmetric in [false, true] {
            let (sweep, loss) = sweep_exponent(omega, &sets, symmetric, false);
            assert_eq!(loss, 0.0, "Ω = {omega}: the meshes must stay in contact");
            assert!(
                (sweep - floquet).abs() < 0.1 * floquet.abs(),
                "Ω = {omega} (symmetric start: {symmetric}): sweep Λ = {sweep}, Floquet \
                 {floquet}, symmetric subspace {symmetric_subspace}"
            );
        }
    }
    assert!(floquet_exponents(2.0, &heavy).0 > 0.0);
}

#[test]
fn the_adaptive_solver_s_exponent_is_the_floquet_exponent_too() {
    // As above, with Dormand–Prince: its two trajectories take slightly different
    // steps, and a difference in the nominal carrier angle, neutral, once grew
    // with every renormalisation until it pinned the estimate near 0 (λT −0.02 for
    // −0.10 at Ω = 2.5); a start with the planets alike kept it at the symmetric
    // subspace's value (−0.103 at Ω = 1 here, −0.052 at Ω = 2).
    let light = Params {
        t_mean: 5e4,
        ..Params::default()
    };
    let (floquet, _) = floquet_exponents(0.3, &light);
    let (sweep, loss) = sweep_exponent(0.3, &["T_mean=5e4"], false, true);
    assert_eq!(loss, 0.0, "the meshes must stay in contact");
    assert!(
        (sweep / floquet - 1.0).abs() < 0.01,
        "light load, Ω = 0.3: sweep Λ = {sweep}, Floquet {floquet}"
    );
    let heavy = Params {
        t_mean: 1.4e6,
        zeta: 0.02,
        ..Params::default()
    };
    for omega in [1.0, 2.0] {
        let (floquet, symmetric_subspace) = floquet_exponents(omega, &heavy);
        let (sweep, loss) = sweep_exponent(omega, &["T_mean=1.4e6", "zeta=0.02"], false, true);
        assert_eq!(loss, 0.0, "Ω = {omega}: the meshes must stay in contact");
        assert!(
            (sweep - floquet).abs() < 0.1 * floquet.abs(),
            "heavy load, Ω = {omega}: sweep Λ = {sweep}, Floquet {floquet}, symmetric \
             subspace {symmetric_subspace}"
        );
    }
}
