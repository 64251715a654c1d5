//! Natural frequencies of the linearised model: mean mesh stiffness, no backlash,
//! no errors, no damping, for any number of planets `n`.
//!
//! With `δspi = rbc θc + rbp θpi − rbs θs` and `δrpi = rbc θc − rbp θpi` the
//! potential energy is `V = ½ Σi (k̄sp δspi² + k̄rp δrpi²) = ½ qᵀ K q` with
//! `q = [θc, θs, θp1..θpn]` and `M = diag(Ic, Js, Jp, …, Jp)`. The natural
//! frequencies are `√λ / 2π` for the eigenvalues `λ` of `M^{-1/2} K M^{-1/2}`:
//! one rigid-body mode (λ = 0) and `n + 1` elastic modes.
//!
//! Modal strain energy: for a mode shape `q` (eigenvector `v`, `q = M^{-1/2} v`,
//! `|v| = 1`) the strain energy `½ qᵀ K q = ½ λ` splits over the meshes as
//! `½ k_m (g_mᵀ q)²`, `g_m` the gradient of mesh `m`'s deflection, so the share of
//! mesh `m` is `k_m (g_mᵀ q)² / λ` (the shares sum to 1). It equals the eigenvalue's
//! logarithmic sensitivity `∂ ln λ / ∂ ln k_m`, which tells which meshes a mode lives
//! in: a mode whose energy sits in the sun–planet meshes is barely moved by `ki`,
//! and a resonance of it shows in `x_sp`, not in `x_rp`. For the repeated planet
//! modes the split between planets depends on the basis chosen in the degenerate
//! eigenspace; the sun–planet and ring–planet totals do not.

use nalgebra::{DMatrix, DVector};

use super::derived::Derived;
use super::params::Params;

/// The meshes' mean stiffnesses and deflection gradients `g_m` with respect to
/// `q`: sun–planet meshes 1..n, then ring–planet meshes 1..n.
fn meshes(p: &Params, d: &Derived, n: usize) -> Vec<(f64, DVector<f64>)> {
    let dof = n + 2;
    let sun_planet = (0..n).map(|i| {
        let mut g = DVector::zeros(dof);
        g[0] = d.rb_c;
        g[1] = -d.rb_s;
        g[2 + i] = d.rb_p;
        (p.k_sp, g)
    });
    let ring_planet = (0..n).map(|i| {
        let mut g = DVector::zeros(dof);
        g[0] = d.rb_c;
        g[2 + i] = -d.rb_p;
        (d.k_rp, g)
    });
    sun_planet.chain(ring_planet).collect()
}

/// The mass and stiffness matrices of the linearised model with `n` planets.
pub fn mass_and_stiffness(p: &Params, d: &Derived, n: usize) -> (DVector<f64>, DMatrix<f64>) {
    let dof = n + 2;
    let mut mass = DVector::from_element(dof, p.j_p);
    mass[0] = p.j_c + n as f64 * p.m_p * d.a * d.a;
    mass[1] = p.j_s;
    let mut stiffness = DMatrix::zeros(dof, dof);
    for (k, g) in meshes(p, d, n) {
        stiffness += k * &g * g.transpose();
    }
    (mass, stiffness)
}

/// One mode of the linearised model.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// Natural frequency \[Hz\].
    pub frequency: f64,
    /// Strain-energy share of each mesh, sun–planet 1..n then ring–planet 1..n
    /// (NaN for the rigid-body mode, which stores none).
    pub shares: Vec<f64>,
}

impl Mode {
    /// Share of the strain energy in all sun–planet meshes.
    pub fn sun_planet_share(&self) -> f64 {
        self.shares[..self.shares.len() / 2].iter().sum()
    }

    /// Share of the strain energy in all ring–planet meshes.
    pub fn ring_planet_share(&self) -> f64 {
        self.shares[self.shares.len() / 2..].iter().sum()
    }
}

/// The modes in ascending frequency, the rigid-body mode first, with their
/// strain-energy shares (module docs).
pub fn modes(p: &Params, d: &Derived, n: usize) -> Vec<Mode> {
    let (mass, stiffness) = mass_and_stiffness(p, d, n);
    let scale = mass.map(|m| 1.0 / m.sqrt());
    let symmetric = DMatrix::from_fn(n + 2, n + 2, |r, c| scale[r] * stiffness[(r, c)] * scale[c]);
    let eigen = symmetric.symmetric_eigen();
    let largest = eigen.eigenvalues.iter().fold(0.0_f64, |m, &l| m.max(l));
    let mesh_list = meshes(p, d, n);
    let mut modes: Vec<Mode> = (0..n + 2)
        .map(|j| {
            let lambda = eigen.eigenvalues[j];
            let q = eigen.eigenvectors.column(j).component_mul(&scale);
            let shares = if lambda > 1e-9 * largest {
                mesh_list
                    .iter()
                    .map(|(k, g)| k * g.dot(&q).powi(2) / lambda)
                    .collect()
            } else {
                vec![f64::NAN; 2 * n]
            };
            Mode {
                frequency: lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
                shares,
            }
        })
        .collect();
    modes.sort_by(|a, b| a.frequency.total_cmp(&b.frequency));
    modes
}

/// Natural frequencies \[Hz\] in ascending order, the rigid-body mode (≈ 0) first.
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
