//! Linearised natural frequencies against Kahraman's (1994) closed form for the
//! purely torsional planetary stage with a fixed ring.
//!
//! Closed form: `n − 1` repeated planet modes `ω² = (k̄sp + k̄rp) rbp² / Jp`, and the
//! axisymmetric modes from the reduced 3-DOF problem in `(θc, θs, θp)` with masses
//! `(Ic, Js, n Jp)`, whose characteristic polynomial is `λ (λ² − T λ + S)` with `T`
//! the trace of `M⁻¹K` and `S` the sum of its principal 2×2 minors.

use nalgebra::{Matrix5, SVector};
use planetary_gear::load::LoadInputs;
use planetary_gear::model::dynamics::index;
use planetary_gear::model::modes::{modes, natural_frequencies};
use planetary_gear::model::{Derived, GearModel, LoadSource, Params, STATES};
use planetary_gear::solver::OdeSystem;
use std::f64::consts::PI;

/// Kahraman's closed form: (rigid, axisymmetric low, planet (n − 1 times), axisymmetric high) in Hz.
fn closed_form(p: &Params, n: usize) -> Vec<f64> {
    let cos_a = p.pressure_angle.cos();
    let (rs, rp) = (p.z_s as f64 * p.module / 2.0, p.z_p as f64 * p.module / 2.0);
    let a = rs + rp;
    let (rbs, rbp, rbc) = (rs * cos_a, rp * cos_a, a * cos_a);
    let (ksp, krp) = (p.k_sp, p.ki * p.k_sp);
    let nf = n as f64;
    let ic = p.j_c + nf * p.m_p * a * a;
    // Reduced stiffness (per unit) and masses.
    let k = [
        [
            nf * (ksp + krp) * rbc * rbc,
            -nf * ksp * rbc * rbs,
            nf * (ksp - krp) * rbc * rbp,
        ],
        [
            -nf * ksp * rbc * rbs,
            nf * ksp * rbs * rbs,
            -nf * ksp * rbs * rbp,
        ],
        [
            nf * (ksp - krp) * rbc * rbp,
            -nf * ksp * rbs * rbp,
            nf * (ksp + krp) * rbp * rbp,
        ],
    ];
    let m = [ic, p.j_s, nf * p.j_p];
    let trace: f64 = (0..3).map(|i| k[i][i] / m[i]).sum();
    let minors: f64 = [(0, 1), (0, 2), (1, 2)]
        .iter()
        .map(|&(i, j)| (k[i][i] * k[j][j] - k[i][j] * k[i][j]) / (m[i] * m[j]))
        .sum();
    let disc = (trace * trace - 4.0 * minors).sqrt();
    let hz = |l: f64| l.sqrt() / (2.0 * PI);
    let mut f = vec![0.0, hz((trace - disc) / 2.0)];
    f.extend(std::iter::repeat_n(
        hz((ksp + krp) * rbp * rbp / p.j_p),
        n - 1,
    ));
    f.push(hz((trace + disc) / 2.0));
    f.sort_by(f64::total_cmp);
    f
}

fn assert_close(actual: &[f64], expected: &[f64], what: &str) {
    assert_eq!(actual.len(), expected.len(), "{what}");
    for (a, e) in actual.iter().zip(expected) {
        assert!(
            (a - e).abs() <= 1e-6 * e.max(1.0),
            "{what}: {actual:?} vs {expected:?}"
        );
    }
}

#[test]
fn defaults_give_the_published_frequencies() {
    for (ki, expected) in [
        (1.5, [447.3, 556.4, 556.4, 855.8]),
        (1.0, [368.0, 497.6, 497.6, 849.2]),
    ] {
        let p = Params {
            ki,
            ..Params::default()
        };
        let f = closed_form(&p, 3);
        for (a, e) in f[1..].iter().zip(expected) {
            assert!((a - e).abs() < 0.06, "ki = {ki}: {f:?}");
        }
    }
}

#[test]
fn eigen_solution_matches_the_closed_form_for_several_sets() {
    let sets = [
        (Params::default(), 3),
        (
            Params {
                ki: 1.0,
                ..Params::default()
            },
            3,
        ),
        (
            Params {
                ki: 0.7,
                j_s: 5.0,
                j_c: 900.0,
                ..Params::default()
            },
            3,
        ),
        (
            Params {
                z_s: 24,
                z_p: 36,
                z_r: 96,
                ..Params::default()
            },
            4,
        ),
        (
            Params {
                z_s: 27,
                z_p: 36,
                z_r: 99,
                k_sp: 2.0e9,
                ..Params::default()
            },
            3,
        ),
        (
            Params {
                z_s: 25,
                z_p: 35,
                z_r: 95,
                m_p: 150.0,
                ..Params::default()
            },
            5,
        ),
        (
            Params {
                z_s: 24,
                z_p: 36,
                z_r: 96,
                ki: 2.0,
                ..Params::default()
            },
            6,
        ),
    ];
    for (p, n) in sets {
        let d = Derived::new(&p).unwrap();
        let numeric = natural_frequencies(&p, &d, n);
        assert!(numeric[0].abs() < 1e-3, "rigid-body mode {numeric:?}");
        assert_close(
            &numeric[1..],
            &closed_form(&p, n)[1..],
            &format!("n = {n}, {p:?}"),
        );
    }
}

/// The right-hand side itself, linearised by central differences, has the same modes.
#[test]
fn right_hand_side_linearisation_has_the_same_modes() {
    for ki in [1.0, 1.5, 2.2] {
        let p = Params {
            ki,
            k_fluct: 0.0,
            zeta: 0.0,
            b_sp: 0.0,
            b_rp: 0.0,
            e_sp: 0.0,
            e_rp: 0.0,
            t_mean: 0.0,
            omega_const: 0.0,
            load_source: LoadSource::Cyclic,
            ..Params::default()
        };
        let model = GearModel::new(p.clone(), LoadInputs::default()).unwrap();
        let y0 = SVector::<f64, STATES>::zeros();
        let positions = index::THETA_DEV;
        let rates = index::OMEGA_DEV;
        let mut jac = Matrix5::zeros();
        for c in 0..5 {
            let h = if c == 0 { 1e-7 } else { 1e-9 };
            let (mut yp, mut ym) = (y0, y0);
            yp[positions + c] += h;
            ym[positions + c] -= h;
            let (fp, fm) = (model.derivatives(0.0, &yp), model.derivatives(0.0, &ym));
            for r in 0..5 {
                jac[(r, c)] = (fp[rates + r] - fm[rates + r]) / (2.0 * h);
            }
        }
        let mut f: Vec<f64> = (-jac)
            .complex_eigenvalues()
            .iter()
            .map(|l| l.re.max(0.0).sqrt() / (2.0 * PI))
            .collect();
        f.sort_by(f64::total_cmp);
        let expected = closed_form(&p, 3);
        assert!(f[0] < 1.0, "{f:?}");
        for (a, e) in f[1..].iter().zip(&expected[1..]) {
            assert!((a - e).abs() < 1e-4 * e, "ki = {ki}: {f:?} vs {expected:?}");
        }
    }
}

/// The strain-energy shares of every elastic mode sum to 1 and equal the
/// logarithmic sensitivity of its eigenvalue to the sun–planet stiffness at a fixed
/// ring–planet stiffness, `k̄sp ∂ ln λ / ∂ k̄sp`, measured here by central
/// differences of the natural frequencies.
#[test]
fn strain_energy_shares_are_eigenvalue_sensitivities() {
    for (ki, heavy_sun) in [(1.0, false), (1.5, false), (3.0, true)] {
        let mut p = Params {
            ki,
            ..Params::default()
        };
        if heavy_sun {
            p.j_s = 7.0; // another mode mix
        }
        let d = Derived::new(&p).unwrap();
        let modes = modes(&p, &d, 3);
        let eps = 1e-5;
        let frequencies = |factor: f64| {
            let q = Params {
                k_sp: p.k_sp * factor,
                ki: p.ki / factor,
                ..p.clone()
            };
            natural_frequencies(&q, &Derived::new(&q).unwrap(), 3)
        };
        let (up, down) = (frequencies(1.0 + eps), frequencies(1.0 - eps));
        assert!(modes[0].shares.iter().all(|s| s.is_nan()), "rigid mode");
        for (j, mode) in modes.iter().enumerate().skip(1) {
            let total: f64 = mode.shares.iter().sum();
            assert!((total - 1.0).abs() < 1e-9, "ki {ki} mode {j}: {total}");
            assert!(mode.shares.iter().all(|&s| s >= -1e-12));
            let sensitivity =
                (up[j].powi(2).ln() - down[j].powi(2).ln()) / ((1.0 + eps).ln() - (1.0 - eps).ln());
            assert!(
                (mode.sun_planet_share() - sensitivity).abs() < 1e-6,
                "ki {ki} mode {j}: share {} against sensitivity {sensitivity}",
                mode.sun_planet_share()
            );
            assert!((mode.frequency - natural_frequencies(&p, &d, 3)[j]).abs() < 1e-9);
        }
    }
}

/// The modes named in the documentation: the highest (849 / 856 Hz) stores 95–97 %
/// of its strain energy in the sun–planet meshes, the lowest (368 / 447 Hz) as much
/// in the ring–planet meshes, and the repeated planet modes (sun and carrier at
/// rest, each planet's two meshes deflected by `rbp θp`) split it as the stiffnesses,
/// `1 : ki`.
#[test]
fn default_mode_energies() {
    for (ki, low, high) in [(1.0, 368.0, 849.2), (1.5, 447.3, 855.8)] {
        let p = Params {
            ki,
            ..Params::default()
        };
        let m = modes(&p, &Derived::new(&p).unwrap(), 3);
        assert!((m[1].frequency - low).abs() < 0.5 && (m[4].frequency - high).abs() < 0.5);
        let high_sp = m[4].sun_planet_share();
        assert!((0.945..0.975).contains(&high_sp), "ki {ki}: {high_sp}");
        assert!(m[1].ring_planet_share() > 0.945, "ki {ki}: {:?}", m[1]);
        for planet_mode in &m[2..4] {
            let sp = planet_mode.sun_planet_share();
            assert!((sp - 1.0 / (1.0 + ki)).abs() < 1e-9, "ki {ki}: {sp}");
        }
    }
}
