//! Butcher tableaux of the explicit Runge–Kutta methods used by the integrators.
//!
//! An explicit `s`-stage method advances `ẏ = f(t, y)` by one step `h` as
//!
//! ```text
//! k_i   = f(t + c_i h, y + h Σ_{j<i} a_ij k_j),   i = 1..s
//! y_new = y + h Σ_i b_i k_i
//! ```
//!
//! - [`RK4`]: the classical fourth-order method of Kutta (1901), 4 stages.
//! - [`DOPRI5`]: the Dormand–Prince 5(4) pair (Dormand & Prince 1980, as in
//!   Hairer, Nørsett & Wanner, *Solving ODEs I*, Table II.5.2), 7 stages. Its weights
//!   `b` are of order 5; its last row `a_7j = b_j` makes the last stage the derivative
//!   at the new point ("first same as last", FSAL). [`DOPRI5_B_HAT`] are the embedded
//!   order-4 weights `b̂`, and [`DOPRI5_E`] `= b − b̂` gives the local error estimate
//!   `y5 − y4 = h Σ e_i k_i`.
//! - [`DOPRI5_DENSE`]: the coefficients `d_i` of the order-4 continuous extension of
//!   Hairer's code DOPRI5 (Shampine's dense output). With `θ = (t − t_n)/h`, `θ' = 1 − θ`,
//!
//!   ```text
//!   r1 = y_n,  r2 = y_{n+1} − y_n,  r3 = h k_1 − r2,  r4 = r2 − h k_7 − r3,
//!   r5 = h Σ_i d_i k_i,
//!   u(t_n + θh) = r1 + θ (r2 + θ' (r3 + θ (r4 + θ' r5))).
//!   ```
//!
//! All entries are the exact rational coefficients rounded to `f64`.

use super::Vector;

/// The coefficients `(A, b, c)` of an explicit `S`-stage Runge–Kutta method
/// (`a[i][j] = 0` for `j ≥ i`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ButcherTableau<const S: usize> {
    /// Stage coupling coefficients `a_ij`, strictly lower triangular.
    pub a: [[f64; S]; S],
    /// Weights `b_i` of the solution.
    pub b: [f64; S],
    /// Nodes `c_i`: stage `i` is evaluated at `t + c_i h`.
    pub c: [f64; S],
}

/// Classical fourth-order Runge–Kutta.
pub const RK4: ButcherTableau<4> = ButcherTableau {
    a: [
        [0.0, 0.0, 0.0, 0.0],
        [0.5, 0.0, 0.0, 0.0],
        [0.0, 0.5, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    c: [0.0, 0.5, 0.5, 1.0],
};

/// Dormand–Prince 5(4): the order-5 solution weights `b` (FSAL: `a[6] == b`).
pub const DOPRI5: ButcherTableau<7> = ButcherTableau {
    a: [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
            0.0,
        ],
        [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
            0.0,
        ],
    ],
    b: [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
        0.0,
    ],
    c: [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
};

/// Dormand–Prince 5(4): the embedded order-4 weights `b̂`.
pub const DOPRI5_B_HAT: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// Dormand–Prince 5(4): the error weights `e = b − b̂`, as exact rationals (not the
/// rounded difference of the two rounded weight vectors).
pub const DOPRI5_E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Coefficients `d_i` of the order-4 continuous extension of DOPRI5 (see the module
/// documentation for the interpolation formula).
pub const DOPRI5_DENSE: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// `y + h Σ_j w_j k_j`, skipping zero weights: the argument of a stage (with `w` a row
/// of `A`) or the new state (with `w = b`). Always inlined: called with a constant
/// row, the zero weights and the loop over them vanish at compile time. With `FUSED`
/// each term is one fused multiply-add, `(h w_j) k_j + sum` rounded once (IEEE 754's
/// `fusedMultiplyAdd`: the same bits wherever it runs, [`super::avx`]), else a
/// product and a sum. Dormand–Prince takes the fused form (its step 11–16 % faster);
/// RK4 and the guarded RK4's RK4 steps the other (RK4 measured 2–4 % slower fused).
#[inline(always)]
pub(crate) fn weighted_sum<const FUSED: bool, const S: usize, const N: usize>(
    y: &Vector<N>,
    h: f64,
    w: &[f64; S],
    k: &[Vector<N>; S],
) -> Vector<N> {
    let mut sum = y.data.0[0];
    for (wj, kj) in w.iter().zip(k) {
        if *wj != 0.0 {
            let c = h * wj;
            for (s, x) in sum.iter_mut().zip(&kj.data.0[0]) {
                *s = if FUSED { c.mul_add(*x, *s) } else { *s + c * x };
            }
        }
    }
    Vector::from(sum)
}
