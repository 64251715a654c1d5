//! Natural frequencies of the linearised model: mean mesh stiffness, no backlash,
//! no errors, no damping, for any number of planets `n`.
//!
//! With `δspi = rbc θc + rbp θpi − rbs θs` and `δrpi = rbc θc − rbp θpi` the
//! potential energy is `V = ½ Σi (k̄sp δspi² + k̄rp δrpi²) = ½ qᵀ K q` with
//! `q = [θc, θs, θp1..θpn]` and `M = diag(Ic, Js, Jp, …, Jp)`. The natural
//! frequencies are `√λ / 2π` for the eigenvalues `λ` of `M^{-1/2} K M^{-1/2}`:
//! one rigid-body mode (λ = 0) and `n + 1` elastic modes.

use nalgebra::{DMatrix, DVector};

use super::derived::Derived;
use super::params::Params;

/// The mass and stiffness matrices of the linearised model with `n` planets.
pub fn mass_and_stiffness(p: &Params, d: &Derived, n: usize) -> (DVector<f64>, DMatrix<f64>) {
    let dof = n + 2;
    let mut mass = DVector::from_element(dof, p.j_p);
    mass[0] = p.j_c + n as f64 * p.m_p * d.a * d.a;
    mass[1] = p.j_s;
    let mut stiffness = DMatrix::zeros(dof, dof);
    for i in 0..n {
        // Gradients of the two deflections of planet i with respect to q.
        let mut sp = DVector::zeros(dof);
        sp[0] = d.rb_c;
        sp[1] = -d.rb_s;
        sp[2 + i] = d.rb_p;
        let mut rp = DVector::zeros(dof);
        rp[0] = d.rb_c;
        rp[2 + i] = -d.rb_p;
        stiffness += p.k_sp * &sp * sp.transpose() + d.k_rp * &rp * rp.transpose();
    }
    (mass, stiffness)
}

/// Natural frequencies [Hz] in ascending order, the rigid-body mode (≈ 0) first.
pub fn natural_frequencies(p: &Params, d: &Derived, n: usize) -> Vec<f64> {
    let (mass, stiffness) = mass_and_stiffness(p, d, n);
    let scale = mass.map(|m| 1.0 / m.sqrt());
    let symmetric = DMatrix::from_fn(n + 2, n + 2, |r, c| scale[r] * stiffness[(r, c)] * scale[c]);
    let mut freqs: Vec<f64> = symmetric
        .symmetric_eigenvalues()
        .iter()
        .map(|&l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    freqs.sort_by(f64::total_cmp);
    freqs
}
