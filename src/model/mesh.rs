//! Mesh excitation: per-mesh phases, time-varying stiffness, mesh errors and the
//! backlash function.
//!
//! With the mesh phase `Φ = zr θc` each mesh `j` has its own phase
//! `φj = Φ + 2π γj` (Parker & Lin 2004), `ψi = 2π(i−1)/N` the angle of planet i's
//! pin from planet 1's, measured against the carrier's rotation: the planets are
//! numbered in the order in which they pass a point fixed on the ring
//! (`docs/LOAD_SHARING.md`, "In-phase and sequentially phased planets"):
//!
//! ```text
//! γsi = frac(zs ψi / 2π)            γri = frac(−zr ψi / 2π + γrs)
//! k(φ) = k̄ [1 + κ Σn=1..H ( sin(2πnd) cos nφ + (1 − cos 2πnd) sin nφ ) / (nπ)]
//! e(φ) = E sin φ,   ė = E cos φ · Φ̇
//! g(x; b) = x − b (x > b),  0 (|x| ≤ b),  x + b (x < −b)
//! ```
//!
//! The series is the rectangular wave that is `k̄(1 + κ(1 − d))` for the
//! double-contact fraction `d` of each cycle (starting at φ = 0) and `k̄(1 − κd)`
//! otherwise. Hot path: one `sin_cos(Φ)` per evaluation ([`super::sincos`]); each
//! mesh's phase offset is folded into its coefficients once, at construction
//! (`cos n(Φ + g) = cos nΦ cos ng − sin nΦ sin ng`), so there is no trigonometric
//! call per harmonic or per mesh. For up to [`MONOMIAL_HARMONICS`] harmonics each
//! wave is then a polynomial in `cos Φ`,
//!
//! ```text
//! k = P(cos Φ) + sin Φ Q(cos Φ),   cos nΦ = Tn(cos Φ),  sin nΦ = sin Φ Un−1(cos Φ)
//! ```
//!
//! (Chebyshev polynomials of the first and second kind, converted to monomials once
//! and evaluated by Estrin's scheme in fused multiply-adds, over degree 5 for up to
//! 5 harmonics and over degree 8 above); with more harmonics they follow from the
//! rotation recurrence
//! `e^{i(n+1)Φ} = e^{inΦ} e^{iΦ}`. With the planets in phase (all sun–planet
//! meshes alike, all ring–planet meshes alike: the default tooth numbers) one mesh
//! of each kind is evaluated and its values copied to the others.

use std::f64::consts::PI;

use super::params::{Params, MAX_HARMONICS, PLANETS};
use super::sincos::sin_cos;

/// Fourier coefficients of one truncated stiffness wave `k(φ) = k̄ + Σn (αn cos nφ +
/// βn sin nφ)`; for the rectangular wave `αn = k̄ κ sin(2πnd)/(nπ)` and
/// `βn = k̄ κ (1 − cos 2πnd)/(nπ)`, n = 1..H.
#[derive(Clone, Debug, PartialEq)]
pub struct StiffnessSeries {
    mean: f64,
    cos_coeff: [f64; MAX_HARMONICS as usize],
    sin_coeff: [f64; MAX_HARMONICS as usize],
    harmonics: usize,
}

impl StiffnessSeries {
    /// The series of mean `mean`, fluctuation `kappa` and double-contact fraction `d`.
    pub fn new(mean: f64, kappa: f64, d: f64, harmonics: usize) -> Self {
        let mut cos_coeff = [0.0; MAX_HARMONICS as usize];
        let mut sin_coeff = [0.0; MAX_HARMONICS as usize];
        for n in 1..=harmonics {
            let nf = n as f64;
            let (s, c) = (2.0 * PI * nf * d).sin_cos();
            cos_coeff[n - 1] = mean * kappa * s / (nf * PI);
            sin_coeff[n - 1] = mean * kappa * (1.0 - c) / (nf * PI);
        }
        StiffnessSeries {
            mean,
            cos_coeff,
            sin_coeff,
            harmonics,
        }
    }

    /// The same wave as a series in `Φ` when its argument is `φ = Φ + 2π·turns`:
    /// `cos n(Φ + g) = cos nΦ cos ng − sin nΦ sin ng`, likewise for the sine.
    pub fn shifted(&self, turns: f64) -> Self {
        let mut shifted = self.clone();
        for n in 1..=self.harmonics {
            let (s, c) = (2.0 * PI * n as f64 * turns).sin_cos();
            let (a, b) = (self.cos_coeff[n - 1], self.sin_coeff[n - 1]);
            shifted.cos_coeff[n - 1] = a * c + b * s;
            shifted.sin_coeff[n - 1] = b * c - a * s;
        }
        shifted
    }

    /// The mean stiffness k̄.
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// k(φ) for an angle (for analysis and tests; the model goes through [`Meshes`]).
    pub fn at_angle(&self, phi: f64) -> f64 {
        let (s1, c1) = phi.sin_cos();
        let (mut c, mut s) = (c1, s1);
        let mut k = self.mean;
        for n in 0..self.harmonics {
            k += self.cos_coeff[n] * c + self.sin_coeff[n] * s;
            (c, s) = (c * c1 - s * s1, s * c1 + c * s1);
        }
        k
    }
}

/// The backlash function g(x; b), as `x − clamp(x, −b, b)`: the same values
/// (`x − b`, exactly `0`, `x + b`), but selects instead of branches, which the
/// processor would mispredict whenever a mesh enters or leaves its gap (every mesh
/// period in an impacting regime). A NaN `x` gives NaN.
#[inline(always)]
pub fn backlash(x: f64, b: f64) -> f64 {
    let upper = if x > b { b } else { x };
    let inside = if upper < -b { -b } else { upper };
    x - inside
}

/// Excitation of all 2N meshes at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeshState {
    /// Stiffness of sun–planet i and ring–planet i [N/m].
    pub k_sp: [f64; PLANETS],
    pub k_rp: [f64; PLANETS],
    /// Mesh errors \[m\] and their rates \[m/s\].
    pub e_sp: [f64; PLANETS],
    pub e_rp: [f64; PLANETS],
    pub de_sp: [f64; PLANETS],
    pub de_rp: [f64; PLANETS],
}

/// Number of meshes: sun–planet 1..N, then ring–planet 1..N.
const MESHES: usize = 2 * PLANETS;

/// The 2N meshes, each with its stiffness written as a series in the common phase
/// Φ (its offset folded into the coefficients) and its error
/// `E sin(Φ + 2πγ) = (E cos 2πγ) sin Φ + (E sin 2πγ) cos Φ`.
///
/// Meshes whose series are identical (planets in phase: `zs ψi/2π` and `zr ψi/2π`
/// whole numbers, as for the default tooth numbers) share one wave, which is
/// evaluated once: the default stage evaluates two waves instead of six.
#[derive(Clone, Debug, PartialEq)]
pub struct Meshes {
    /// Number of distinct waves.
    waves: usize,
    /// The wave of each mesh.
    wave_of: [usize; MESHES],
    /// Mean stiffness of each wave.
    mean: [f64; MESHES],
    /// Per harmonic n = 1..H: the coefficients of cos nΦ and of sin nΦ of each wave.
    coefficients: Vec<[[f64; MESHES]; 2]>,
    /// For up to [`MONOMIAL_HARMONICS`] harmonics, per degree j = 0..8: the
    /// coefficients `pj` and `qj` of each wave as `k = P(cos Φ) + sin Φ Q(cos Φ)`
    /// (zero above H, and all zero for more harmonics).
    monomials: Box<Monomials>,
    error_sin: [f64; MESHES],
    error_cos: [f64; MESHES],
    /// Planets in phase: the sun–planet meshes share wave 0 and one error, the
    /// ring–planet meshes wave 1 and one error (the default tooth numbers), so that
    /// one sun and one ring mesh are evaluated and copied to the others. (Found once,
    /// at construction: deciding it per evaluation would cost what it saves.)
    in_phase: bool,
}

/// Most harmonics evaluated as polynomials in `cos Φ` (`monomials`): the monomial
/// coefficients of `Tn` and `Un−1` grow like `2ⁿ⁻¹`, so that for `H ≤ 8` round-off
/// stays within `2⁷` units of the fluctuation's last place.
pub const MONOMIAL_HARMONICS: usize = 8;

/// Most harmonics whose polynomials are evaluated over degree 5 only (the default
/// number of harmonics); up to [`MONOMIAL_HARMONICS`] over degree 8.
const LOW_DEGREE: usize = 5;

/// Per degree j = 0..[`MONOMIAL_HARMONICS`], `[pj, qj]` of each wave.
type Monomials = [[[f64; MESHES]; 2]; MONOMIAL_HARMONICS + 1];

/// The waves `k = k̄ + Σn (an cos nΦ + bn sin nΦ)` (means `mean`, coefficients
/// `coefficients[n−1] = [an, bn]`) as `k = P(cos Φ) + sin Φ Q(cos Φ)`, with
/// `cos nΦ = Tn(cos Φ)` and `sin nΦ = sin Φ Un−1(cos Φ)` (Chebyshev polynomials of
/// the first and second kind, `T0 = 1`, `T1 = x`, `U0 = 1`, `U1 = 2x`,
/// `Xn+1 = 2x Xn − Xn−1`): per degree j = 0..H, `[pj, qj]` of each wave (H at most
/// [`MONOMIAL_HARMONICS`]).
fn monomials(mean: &[f64; MESHES], coefficients: &[[[f64; MESHES]; 2]]) -> Box<Monomials> {
    let h = coefficients.len();
    // Integer coefficients of Tn and Un by degree, n = 0..H (exact in f64).
    let next = |a: &[f64], b: &[f64]| -> Vec<f64> {
        (0..=h)
            .map(|j| if j > 0 { 2.0 * a[j - 1] } else { 0.0 } - b[j])
            .collect()
    };
    let mut t = vec![vec![0.0; h + 1]; h + 1];
    let mut u = vec![vec![0.0; h + 1]; h + 1];
    t[0][0] = 1.0;
    u[0][0] = 1.0;
    if h >= 1 {
        t[1][1] = 1.0;
        u[1][1] = 2.0;
    }
    for n in 1..h {
        t[n + 1] = next(&t[n], &t[n - 1]);
        u[n + 1] = next(&u[n], &u[n - 1]);
    }
    let mut out = Box::new([[[0.0; MESHES]; 2]; MONOMIAL_HARMONICS + 1]);
    for w in 0..MESHES {
        out[0][0][w] = mean[w];
        for (n, [a, b]) in coefficients.iter().enumerate() {
            let n = n + 1;
            for j in 0..=h {
                out[j][0][w] += a[w] * t[n][j];
                out[j][1][w] += b[w] * u[n - 1][j];
            }
        }
    }
    out
}

/// frac(x) in [0, 1).
fn frac(x: f64) -> f64 {
    x - x.floor()
}

impl Meshes {
    /// Meshes of a parameter set with contact fractions `d_sp`, `d_rp` and ring
    /// stiffness `k_rp`.
    pub fn new(p: &Params, d_sp: f64, d_rp: f64, k_rp: f64) -> Self {
        let h = p.harmonics as usize;
        let sun_wave = StiffnessSeries::new(p.k_sp, p.k_fluct, d_sp, h);
        let ring_wave = StiffnessSeries::new(k_rp, p.k_fluct, d_rp, h);
        let mut meshes = Meshes {
            waves: 0,
            wave_of: [0; MESHES],
            mean: [0.0; MESHES],
            coefficients: vec![[[0.0; MESHES]; 2]; h],
            monomials: Box::new([[[0.0; MESHES]; 2]; MONOMIAL_HARMONICS + 1]),
            error_sin: [0.0; MESHES],
            error_cos: [0.0; MESHES],
            in_phase: false,
        };
        let mut distinct: Vec<StiffnessSeries> = Vec::with_capacity(MESHES);
        for m in 0..MESHES {
            let (i, wave, amplitude) = if m < PLANETS {
                (m, &sun_wave, p.e_sp)
            } else {
                (m - PLANETS, &ring_wave, p.e_rp)
            };
            let turns = i as f64 / PLANETS as f64;
            let gamma = if m < PLANETS {
                frac(p.z_s as f64 * turns)
            } else {
                frac(-(p.z_r as f64) * turns + p.gamma_rs)
            };
            let series = wave.shifted(gamma);
            meshes.wave_of[m] = match distinct.iter().position(|d| *d == series) {
                Some(w) => w,
                None => {
                    distinct.push(series);
                    distinct.len() - 1
                }
            };
            let (s, c) = (2.0 * PI * gamma).sin_cos();
            meshes.error_sin[m] = amplitude * c;
            meshes.error_cos[m] = amplitude * s;
        }
        meshes.waves = distinct.len();
        for (w, series) in distinct.iter().enumerate() {
            meshes.mean[w] = series.mean;
            for (n, c) in meshes.coefficients.iter_mut().enumerate() {
                c[0][w] = series.cos_coeff[n];
                c[1][w] = series.sin_coeff[n];
            }
        }
        if meshes.polynomial() {
            meshes.monomials = monomials(&meshes.mean, &meshes.coefficients);
        }
        let shared = |m: usize, first: usize| {
            meshes.error_sin[m] == meshes.error_sin[first]
                && meshes.error_cos[m] == meshes.error_cos[first]
        };
        meshes.in_phase = meshes.wave_of == [0, 0, 0, 1, 1, 1]
            && (0..PLANETS).all(|i| shared(i, 0) && shared(PLANETS + i, PLANETS));
        meshes
    }

    /// Whether the stiffness is evaluated as polynomials in `cos Φ` (at most
    /// [`MONOMIAL_HARMONICS`] harmonics).
    fn polynomial(&self) -> bool {
        self.coefficients.len() <= MONOMIAL_HARMONICS
    }

    /// Number of distinct stiffness waves (1..2N).
    pub fn waves(&self) -> usize {
        self.waves
    }

    /// The stiffness of the first `W` waves (`W ≥ waves`; the others keep their
    /// mean) at the phase of sine `s1` and cosine `c1`: a loop of constant length,
    /// which the compiler turns into packed arithmetic.
    #[inline(always)]
    fn stiffness<const W: usize>(&self, s1: f64, c1: f64) -> [f64; MESHES] {
        let mut k = self.mean;
        let (mut c, mut s) = (c1, s1);
        for [cos_coeff, sin_coeff] in &self.coefficients {
            for w in 0..W {
                k[w] += cos_coeff[w] * c + sin_coeff[w] * s;
            }
            (c, s) = (c * c1 - s * s1, s * c1 + c * s1);
        }
        k
    }

    /// [`Meshes::stiffness`] as `P(cos Φ) + sin Φ Q(cos Φ)` by Horner's scheme (for
    /// up to [`MONOMIAL_HARMONICS`] harmonics): four packed operations per degree
    /// instead of the recurrence's rotation and two products per harmonic.
    #[inline(always)]
    fn stiffness_by_polynomial<const W: usize, const FULL: bool>(
        &self,
        s1: f64,
        c1: f64,
    ) -> [f64; MESHES] {
        let m = &self.monomials;
        let (c2, c4) = (c1 * c1, (c1 * c1) * (c1 * c1));
        let mut k = self.mean;
        for w in 0..W {
            let pair = |j: usize, x: usize| m[j + 1][x][w].mul_add(c1, m[j][x][w]);
            // Estrin's scheme over degree 8 (`FULL`) or 5: the same value where the
            // degrees above 5 are zero (a product with zero and its sum are exact).
            let estrin = |x: usize| {
                let low = c2.mul_add(pair(2, x), pair(0, x));
                if FULL {
                    let c8 = c4 * c4;
                    let high = c2.mul_add(pair(6, x), pair(4, x));
                    c8.mul_add(m[8][x][w], c4.mul_add(high, low))
                } else {
                    c4.mul_add(pair(4, x), low)
                }
            };
            k[w] = s1.mul_add(estrin(1), estrin(0));
        }
        k
    }

    /// The stiffness of the first `W` waves by the evaluation that fits the number of
    /// harmonics.
    #[inline(always)]
    fn waves_at<const W: usize>(&self, s1: f64, c1: f64) -> [f64; MESHES] {
        match (self.polynomial(), self.coefficients.len() <= LOW_DEGREE) {
            (true, true) => self.stiffness_by_polynomial::<W, false>(s1, c1),
            (true, false) => self.stiffness_by_polynomial::<W, true>(s1, c1),
            (false, _) => self.stiffness::<W>(s1, c1),
        }
    }

    /// The error of mesh `m` and its rate.
    #[inline(always)]
    fn error(&self, m: usize, s1: f64, c1: f64, phi_dot: f64) -> (f64, f64) {
        let (a, b) = (self.error_sin[m], self.error_cos[m]);
        (a.mul_add(s1, b * c1), a.mul_add(c1, -(b * s1)) * phi_dot)
    }

    /// Stiffness and errors of every mesh at mesh phase `phi` with rate `phi_dot`.
    #[inline(always)]
    pub fn at(&self, phi: f64, phi_dot: f64) -> MeshState {
        let (s1, c1) = sin_cos(phi);
        if self.in_phase {
            // The same values as below, computed once per mesh kind.
            let k = self.waves_at::<2>(s1, c1);
            let (e_s, de_s) = self.error(0, s1, c1, phi_dot);
            let (e_r, de_r) = self.error(PLANETS, s1, c1, phi_dot);
            return MeshState {
                k_sp: [k[0]; PLANETS],
                k_rp: [k[1]; PLANETS],
                e_sp: [e_s; PLANETS],
                e_rp: [e_r; PLANETS],
                de_sp: [de_s; PLANETS],
                de_rp: [de_r; PLANETS],
            };
        }
        let k = if self.waves <= 2 {
            self.waves_at::<2>(s1, c1)
        } else {
            self.waves_at::<MESHES>(s1, c1)
        };
        let mut out = MeshState::default();
        for i in 0..PLANETS {
            let r = PLANETS + i;
            out.k_sp[i] = k[self.wave_of[i] % MESHES];
            out.k_rp[i] = k[self.wave_of[r] % MESHES];
            (out.e_sp[i], out.de_sp[i]) = self.error(i, s1, c1, phi_dot);
            (out.e_rp[i], out.de_rp[i]) = self.error(r, s1, c1, phi_dot);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rectangular(phi: f64, mean: f64, kappa: f64, d: f64) -> f64 {
        let cycle = frac(phi / (2.0 * PI));
        if cycle < d {
            mean * (1.0 + kappa * (1.0 - d))
        } else {
            mean * (1.0 - kappa * d)
        }
    }

    #[test]
    fn series_mean_is_the_mean_stiffness() {
        let s = StiffnessSeries::new(1.21e9, 0.4, 0.639, 5);
        let n = 4096;
        let mean: f64 = (0..n)
            .map(|j| s.at_angle(2.0 * PI * j as f64 / n as f64))
            .sum::<f64>()
            / n as f64;
        assert!((mean / 1.21e9 - 1.0).abs() < 1e-12, "mean = {mean}");
    }

    #[test]
    fn series_approaches_the_rectangular_wave() {
        let (mean, kappa, d) = (1.0, 0.4, 0.639);
        let n = 20_000;
        let l2_error = |h: usize| {
            let s = StiffnessSeries::new(mean, kappa, d, h);
            let sum: f64 = (0..n)
                .map(|j| {
                    let phi = 2.0 * PI * (j as f64 + 0.5) / n as f64;
                    (s.at_angle(phi) - rectangular(phi, mean, kappa, d)).powi(2)
                })
                .sum();
            (sum / n as f64).sqrt()
        };
        // Parseval: the squared L2 error of the truncated series is the energy of the
        // dropped harmonics, Σn>H (an² + bn²)/2 with an, bn the wave's coefficients.
        let parseval = |h: usize| {
            let tail: f64 = (h + 1..200_000)
                .map(|n| {
                    let nf = n as f64;
                    let (s, c) = (2.0 * PI * nf * d).sin_cos();
                    (s * s + (1.0 - c) * (1.0 - c)) / (nf * PI).powi(2)
                })
                .sum();
            mean * kappa * (tail / 2.0).sqrt()
        };
        let mut previous = f64::INFINITY;
        for h in [1, 5, 20, 60] {
            let (numeric, exact) = (l2_error(h), parseval(h));
            assert!(numeric < previous, "L2 error does not fall with H = {h}");
            assert!(
                (numeric / exact - 1.0).abs() < 0.05,
                "H = {h}: {numeric} vs {exact}"
            );
            previous = numeric;
        }
        // Away from the jumps the pointwise error is small too.
        let s = StiffnessSeries::new(mean, kappa, d, 64);
        for phi in [0.3 * 2.0 * PI * d, 2.0 * PI * (d + 0.5 * (1.0 - d))] {
            let diff = (s.at_angle(phi) - rectangular(phi, mean, kappa, d)).abs();
            assert!(diff < 0.01 * kappa, "phi = {phi}: {diff}");
        }
    }

    #[test]
    fn recurrence_equals_direct_harmonics() {
        let (mean, kappa, d, h) = (2.0, 0.3, 0.9, 12);
        let s = StiffnessSeries::new(mean, kappa, d, h);
        for phi in [-7.0, 0.0, 1.1, 250.3, 1.0e5] {
            let direct: f64 = mean
                + (1..=h)
                    .map(|n| {
                        let nf = n as f64;
                        mean * kappa
                            * ((2.0 * PI * nf * d).sin() * (nf * phi).cos()
                                + (1.0 - (2.0 * PI * nf * d).cos()) * (nf * phi).sin())
                            / (nf * PI)
                    })
                    .sum::<f64>();
            assert!(
                (s.at_angle(phi) - direct).abs() < 1e-12 * mean,
                "phi = {phi}"
            );
        }
    }

    #[test]
    fn in_phase_planets_share_one_wave_per_mesh_kind() {
        let p = Params::default();
        let meshes = Meshes::new(&p, 0.639, 0.937, 1.5 * p.k_sp);
        assert_eq!(meshes.waves(), 2);
        let state = meshes.at(1.234, 5.0);
        let sun = StiffnessSeries::new(p.k_sp, p.k_fluct, 0.639, p.harmonics as usize);
        for i in 0..PLANETS {
            assert_eq!(state.k_sp[i], state.k_sp[0]);
            assert_eq!(state.k_rp[i], state.k_rp[0]);
        }
        assert!((state.k_sp[0] / sun.at_angle(1.234) - 1.0).abs() < 1e-13);
    }

    #[test]
    fn in_phase_meshes_are_evaluated_once_per_kind_with_the_same_bits() {
        let default = Params::default();
        let sequential = sequential(default.harmonics);
        // Without fluctuation every stiffness wave is the same, but the errors of
        // sequentially phased planets are not.
        let flat_sequential = Params {
            k_fluct: 0.0,
            ..sequential.clone()
        };
        for (p, in_phase) in [
            (default.clone(), true),
            (
                Params {
                    harmonics: 8,
                    ..default.clone()
                },
                true,
            ),
            (
                Params {
                    harmonics: 12,
                    ..default
                },
                true,
            ),
            (sequential, false),
            (flat_sequential, false),
        ] {
            let meshes = Meshes::new(&p, 0.639, 0.937, 1.5 * p.k_sp);
            assert_eq!(meshes.in_phase, in_phase, "{p:?}");
            let general = Meshes {
                in_phase: false,
                ..meshes.clone()
            };
            for k in 0..1000 {
                let phi = -300.0 + 0.6137 * k as f64;
                assert_eq!(meshes.at(phi, 7.5), general.at(phi, 7.5), "phi = {phi}");
            }
        }
    }

    /// Sequentially phased planets (z_s = 22, z_r = 98: six waves) with `harmonics`.
    fn sequential(harmonics: i32) -> Params {
        Params {
            z_s: 22,
            z_p: 38,
            z_r: 98,
            harmonics,
            ..Params::default()
        }
    }

    #[test]
    fn the_degree_5_evaluation_gives_the_bits_of_the_degree_8_one() {
        for harmonics in 1..=LOW_DEGREE as i32 {
            let p = sequential(harmonics);
            let meshes = Meshes::new(&p, 0.6, 0.9, 1.4 * p.k_sp);
            for k in 0..1000 {
                let (s1, c1) = sin_cos(-30.0 + 0.0613 * k as f64);
                assert_eq!(
                    meshes.stiffness_by_polynomial::<MESHES, false>(s1, c1),
                    meshes.stiffness_by_polynomial::<MESHES, true>(s1, c1),
                    "H = {harmonics}"
                );
            }
        }
    }

    #[test]
    fn polynomial_and_recurrence_evaluations_agree_with_the_series() {
        // Sequentially phased planets (six waves), harmonics on both sides of
        // MONOMIAL_HARMONICS.
        for harmonics in 1..=12 {
            let p = Params {
                gamma_rs: 0.3,
                ..sequential(harmonics)
            };
            let meshes = Meshes::new(&p, 0.6, 0.9, 1.4 * p.k_sp);
            assert_eq!(
                meshes.polynomial(),
                harmonics as usize <= MONOMIAL_HARMONICS
            );
            let sun = StiffnessSeries::new(p.k_sp, p.k_fluct, 0.6, harmonics as usize);
            for k in 0..2000 {
                let phi = -50.0 + 0.0613 * k as f64;
                let state = meshes.at(phi, 0.0);
                let gamma = frac(22.0 / 3.0);
                let exact = sun.at_angle(phi + 2.0 * PI * gamma);
                let error = (state.k_sp[1] / exact - 1.0).abs();
                assert!(error < 1e-13, "H = {harmonics}, phi = {phi}: {error:e}");
            }
        }
    }

    #[test]
    fn backlash_is_zero_inside_the_gap() {
        assert_eq!(backlash(0.5e-4, 1e-4), 0.0);
        assert_eq!(backlash(-1e-4, 1e-4), 0.0);
        assert!((backlash(3e-4, 1e-4) - 2e-4).abs() < 1e-18);
        assert!((backlash(-3e-4, 1e-4) + 2e-4).abs() < 1e-18);
        assert_eq!(backlash(1e-6, 0.0), 1e-6);
    }

    #[test]
    fn mesh_phases_follow_the_planet_positions() {
        // z_s = 22, z_r = 98 (N = 3: (22+98)/3 = 40) gives non-trivial phases.
        let p = Params {
            z_s: 22,
            z_p: 38,
            z_r: 98,
            e_sp: 1.0,
            e_rp: 1.0,
            gamma_rs: 0.25,
            ..Params::default()
        };
        let meshes = Meshes::new(&p, 0.6, 0.9, 1.0);
        assert_eq!(
            meshes.waves(),
            6,
            "sequentially phased planets share no wave"
        );
        let phi = 0.7;
        let state = meshes.at(phi, 0.0);
        let sun = StiffnessSeries::new(p.k_sp, p.k_fluct, 0.6, p.harmonics as usize);
        let ring = StiffnessSeries::new(1.0, p.k_fluct, 0.9, p.harmonics as usize);
        for i in 0..PLANETS {
            let gs = frac(22.0 * i as f64 / 3.0);
            let gr = frac(-98.0 * i as f64 / 3.0 + 0.25);
            assert!((state.e_sp[i] - (phi + 2.0 * PI * gs).sin()).abs() < 1e-14);
            assert!((state.e_rp[i] - (phi + 2.0 * PI * gr).sin()).abs() < 1e-14);
            let k_sp = sun.at_angle(phi + 2.0 * PI * gs);
            assert!((state.k_sp[i] / k_sp - 1.0).abs() < 1e-13, "k_sp{i}");
            let k_rp = ring.at_angle(phi + 2.0 * PI * gr);
            assert!((state.k_rp[i] / k_rp - 1.0).abs() < 1e-13, "k_rp{i}");
        }
    }
}
