//! Floquet exponents of the gear model where its meshes stay in contact: there the
//! model is linear in its state between the backlash edges, with the stiffness
//! periodic in the mesh period `T`, and the exponents are `ln |μ| / T` of the
//! multipliers `μ` of the monodromy matrix (the state map over one period of the
//! homogeneous part). The matrix is built by finite differences of the right-hand
//! side integrated over one period by a plain RK4 written here (not the crate's
//! solvers), started at the quasi-static equilibrium, one column per state
//! component; the two multipliers of the neutral rigid-body rotation (exactly 1)
//! are left out.

use nalgebra::DMatrix;
use planetary_gear::load::LoadInputs;
use planetary_gear::model::{Derived, GearModel, LoadSource, Params, State, STATES};
use planetary_gear::solver::OdeSystem;

/// One period of `model` from `y` by RK4 with `n` steps.
fn one_period(model: &GearModel, y: &State, period: f64, n: usize) -> State {
    let h = period / n as f64;
    let mut y = *y;
    for k in 0..n {
        let t = k as f64 * h;
        let k1 = model.derivatives(t, &y);
        let k2 = model.derivatives(t + h / 2.0, &(y + k1 * (h / 2.0)));
        let k3 = model.derivatives(t + h / 2.0, &(y + k2 * (h / 2.0)));
        let k4 = model.derivatives(t + h, &(y + k3 * h));
        y += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    y
}

/// `ln max |μ|` over the elastic Floquet multipliers at `omega`: of all of them,
/// and of those of the planet-symmetric subspace (the three planets alike).
pub fn floquet_exponents(omega: f64, base: &Params) -> (f64, f64) {
    let mut p = Params {
        load_source: LoadSource::Cyclic,
        ..base.clone()
    };
    let d = Derived::new(&p).unwrap();
    p.omega_const = omega * d.omega_n / p.z_r as f64;
    let period = 2.0 * std::f64::consts::PI / (omega * d.omega_n);
    let inputs = LoadInputs {
        omega_in: p.omega_const,
        ..LoadInputs::default()
    };
    let length = p.b_sp.max(d.rated_mesh_force / p.k_sp);
    let model = GearModel::new(p, inputs).unwrap();
    let y0 = model.initial_state(0.0);
    let steps = 4096;
    let base = one_period(&model, &y0, period, steps);
    // Every component but the clock θnom (index 0), each perturbed by 1e-6 of its
    // scale (angles by 1e-6 rad, lengths by 1e-6 of the mesh length, rates by
    // those times ωn): within the contact, so the difference is linear.
    let n = STATES - 1;
    let scale = |i: usize| {
        let length_like = if i == 1 { 1.0 } else { length };
        if i < 1 + n / 2 {
            length_like
        } else if i == 1 + n / 2 {
            d.omega_n
        } else {
            length * d.omega_n
        }
    };
    let mut m = DMatrix::<f64>::zeros(n, n);
    for j in 0..n {
        let e = 1e-6 * scale(j + 1);
        let mut y = y0;
        y[j + 1] += e;
        let end = one_period(&model, &y, period, steps);
        for i in 0..n {
            m[(i, j)] = (end[i + 1] - base[i + 1]) / e;
        }
    }
    // The planet-symmetric subspace: θdev, ws, the planets alike, and their rates
    // (the columns of `b`); the map keeps it, M b = b M_sym.
    let half = n / 2;
    let mut b = DMatrix::<f64>::zeros(n, 6);
    for (column, rows) in [vec![0], vec![1], vec![2, 3, 4]].into_iter().enumerate() {
        for r in rows {
            b[(r, column)] = 1.0;
            b[(r + half, column + 3)] = 1.0;
        }
    }
    let b_plus = (b.transpose() * &b).try_inverse().unwrap() * b.transpose();
    let symmetric = &b_plus * &m * &b;
    let largest_elastic = |m: &DMatrix<f64>| {
        let mut moduli: Vec<f64> = m
            .clone()
            .schur()
            .complex_eigenvalues()
            .iter()
            .map(|mu| mu.norm())
            .collect();
        // The rigid-body pair (θdev, its rate): the two multipliers nearest 1,
        // which must be 1 (a double one with a single eigenvector, which finite
        // differences split by about the square root of their error).
        moduli.sort_by(|a, b| (a - 1.0).abs().total_cmp(&(b - 1.0).abs()));
        assert!(
            moduli[..2].iter().all(|&mu| (mu - 1.0).abs() < 1e-4),
            "Ω = {omega}: multipliers {moduli:?}"
        );
        moduli[2..].iter().fold(0.0f64, |a, &b| a.max(b)).ln()
    };
    (largest_elastic(&m), largest_elastic(&symmetric))
}
