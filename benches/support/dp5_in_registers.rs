//! Dormand–Prince on the core benchmark's test system with every vector in AVX
//! registers: the floor of what the library's integrator could take per trial.
//!
//! The same method, controller and landing rule as `solver::DormandPrince`
//! (`src/solver/dopri5.rs`), the same operations in the same order (so the same
//! bits, which `core` checks), written for this one system with AVX intrinsics:
//! each of the eleven components of a vector (five positions, five rates, a clock)
//! in one lane of three 256-bit registers (the twelfth lane is 0 and stays 0), the
//! seven stages held as local values that never pass through a buffer, and the
//! test system's right-hand side `ẋ_i = v_i`, `v̇_i = −ω_i² x_i`, `ż = 1` as a few
//! lane permutations and two products. What the library's trial costs beyond this
//! one is what its generality costs (any system, any `N`, the stages in a buffer
//! for dense output, counters, budget and round-off checks); what this one costs
//! beyond its six evaluations is the method itself, as fast as it can run here.
//! What the floor shows is in `docs/DECISIONS.md`, "Dormand–Prince's floor".

use std::arch::x86_64::*;

use planetary_gear::solver::controller::{after_accepted, rejected_factor, ERR_FLOOR, FAC_MIN};
use planetary_gear::solver::tableau::{DOPRI5, DOPRI5_E};
use planetary_gear::solver::{Snapshot, Tolerances};

/// Eleven components in three registers: lanes 0–3, 4–7, 8–10 (and a zero).
type Lanes = [__m256d; 3];

/// The test system `ẍ_i = −ω_i² x_i`, `ω_i = ω (1 + i/10)`, `ż = 1`.
pub struct TestSystem {
    /// `−ω_i²` in lanes 0–4 (the lanes of the positions), zero elsewhere.
    minus_omega_squared: Lanes,
}

/// The integrator's state between trials.
pub struct Dp5InRegisters {
    t: f64,
    y: Lanes,
    h: f64,
    h_max: f64,
    err_prev: f64,
    rtol: f64,
    /// `atol_i`, and 1 in the unused lane (whose error is 0).
    atol: Lanes,
    pub steps: u64,
    pub rejected: u64,
}

/// Loads eleven values into three registers, the twelfth lane 0.
///
/// # Safety
/// The processor must support AVX.
#[target_feature(enable = "avx")]
unsafe fn load(x: &[f64; 11], pad: f64) -> Lanes {
    let mut padded = [pad; 12];
    padded[..11].copy_from_slice(x);
    let p = padded.as_ptr();
    [
        _mm256_loadu_pd(p),
        _mm256_loadu_pd(p.add(4)),
        _mm256_loadu_pd(p.add(8)),
    ]
}

/// The eleven values of three registers.
///
/// # Safety
/// The processor must support AVX.
#[target_feature(enable = "avx")]
unsafe fn store(r: &Lanes) -> [f64; 11] {
    let mut padded = [0.0; 12];
    let p = padded.as_mut_ptr();
    for (i, lanes) in r.iter().enumerate() {
        _mm256_storeu_pd(p.add(4 * i), *lanes);
    }
    std::array::from_fn(|i| padded[i])
}

impl TestSystem {
    /// # Safety
    /// The processor must support AVX.
    #[target_feature(enable = "avx")]
    pub unsafe fn new(omega: f64) -> Self {
        let mut w = [0.0; 11];
        for (i, wi) in w.iter_mut().take(5).enumerate() {
            let omega_i = omega * (1.0 + 0.1 * i as f64);
            *wi = -(omega_i * omega_i);
        }
        TestSystem {
            minus_omega_squared: load(&w, 0.0),
        }
    }

    /// `f(y)`: the rates `y_5..y_9` into lanes 0–4, `−ω_i² y_i` into lanes 5–9, 1
    /// into lane 10 (the product and the lane moves of the library's version, the
    /// same bits).
    #[inline(always)]
    unsafe fn derivatives(&self, y: &Lanes) -> Lanes {
        // Lanes 0–3: y5 y6 y7 y8.
        let rates = _mm256_permute4x64_pd(y[1], 0b00_11_10_01);
        let y8 = _mm256_permute4x64_pd(y[2], 0b00_00_00_00);
        let first = _mm256_blend_pd(rates, y8, 0b1000);
        // Products −ω_i² y_i in lanes 0–4.
        let p0 = _mm256_mul_pd(self.minus_omega_squared[0], y[0]);
        let p1 = _mm256_mul_pd(self.minus_omega_squared[1], y[1]);
        // Lanes 4–7: y9 p0 p1 p2.
        let y9 = _mm256_permute4x64_pd(y[2], 0b01_01_01_01);
        let p_up = _mm256_permute4x64_pd(p0, 0b10_01_00_11);
        let second = _mm256_blend_pd(p_up, y9, 0b0001);
        // Lanes 8–11: p3 p4 1 0.
        let p3 = _mm256_permute4x64_pd(p0, 0b11_11_11_11);
        let p4 = _mm256_permute4x64_pd(p1, 0b00_00_00_00);
        let clock = _mm256_set_pd(0.0, 1.0, 0.0, 0.0);
        let third = _mm256_blend_pd(_mm256_blend_pd(p3, p4, 0b0010), clock, 0b1100);
        [first, second, third]
    }

    /// ns per call of the right-hand side, each call's argument depending on the last
    /// result (`y + 0·f`, as the core benchmark times the library's test system):
    /// the latency a stage sees.
    ///
    /// # Safety
    /// The processor must support AVX and AVX2.
    #[target_feature(enable = "avx,avx2")]
    pub unsafe fn chained_ns(&self, y0: &[f64; 11], calls: usize) -> f64 {
        let y0 = load(y0, 0.0);
        let zero = _mm256_set1_pd(std::hint::black_box(0.0));
        let mut y = y0;
        let start = std::time::Instant::now();
        for _ in 0..calls {
            let dy = self.derivatives(&y);
            for r in 0..3 {
                y[r] = _mm256_add_pd(y0[r], _mm256_mul_pd(dy[r], zero));
            }
        }
        std::hint::black_box(store(&y));
        start.elapsed().as_nanos() as f64 / calls as f64
    }
}

/// `s + c·x`, lane by lane, one rounding (a fused multiply-add).
#[inline(always)]
unsafe fn fma(c: f64, x: &Lanes, s: Lanes) -> Lanes {
    let c = _mm256_set1_pd(c);
    [
        _mm256_fmadd_pd(c, x[0], s[0]),
        _mm256_fmadd_pd(c, x[1], s[1]),
        _mm256_fmadd_pd(c, x[2], s[2]),
    ]
}

/// Whether every lane is finite (`0·x` is 0 for a finite `x`, NaN otherwise).
#[inline(always)]
unsafe fn all_finite(v: &Lanes) -> bool {
    let zero = _mm256_setzero_pd();
    let sum = _mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(zero, v[0]), _mm256_mul_pd(zero, v[1])),
        _mm256_mul_pd(zero, v[2]),
    );
    _mm256_movemask_pd(_mm256_cmp_pd(sum, sum, _CMP_UNORD_Q)) == 0
}

impl Dp5InRegisters {
    /// Continues from a snapshot of the library's integrator with tolerances `tol`
    /// and largest step `h_max`.
    ///
    /// # Safety
    /// The processor must support AVX.
    #[target_feature(enable = "avx")]
    pub unsafe fn from_snapshot(s: &Snapshot<11>, tol: &Tolerances<11>, h_max: f64) -> Self {
        Dp5InRegisters {
            t: s.t,
            y: load(&s.y, 0.0),
            h: s.h,
            h_max,
            err_prev: s.err_prev.max(ERR_FLOOR),
            rtol: tol.rtol,
            atol: load(&tol.atol, 1.0),
            steps: 0,
            rejected: 0,
        }
    }

    /// The state.
    ///
    /// # Safety
    /// The processor must support AVX.
    #[target_feature(enable = "avx")]
    pub unsafe fn state(&self) -> [f64; 11] {
        store(&self.y)
    }

    /// `E²`: the scaled error's squares summed in four partial sums (one per lane,
    /// each over the three registers in turn) and the mean as a product by `1/11`,
    /// as `error_norm_squared` in `src/solver/dopri5.rs`.
    #[inline(always)]
    unsafe fn error_norm_squared(&self, y_new: &Lanes, err: &Lanes) -> f64 {
        let magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fff_ffff_ffff_ffff));
        let rtol = _mm256_set1_pd(self.rtol);
        let mut sums = _mm256_setzero_pd();
        for r in 0..3 {
            let a = _mm256_and_pd(self.y[r], magnitude);
            let b = _mm256_and_pd(y_new[r], magnitude);
            let larger = _mm256_blendv_pd(a, b, _mm256_cmp_pd(b, a, _CMP_GT_OQ));
            let scale = _mm256_fmadd_pd(rtol, larger, self.atol[r]);
            let q = _mm256_div_pd(err[r], scale);
            sums = _mm256_fmadd_pd(q, q, sums);
        }
        let low = _mm256_castpd256_pd128(sums);
        let high = _mm256_extractf128_pd(sums, 1);
        let s01 = _mm_cvtsd_f64(low) + _mm_cvtsd_f64(_mm_unpackhi_pd(low, low));
        let s23 = _mm_cvtsd_f64(high) + _mm_cvtsd_f64(_mm_unpackhi_pd(high, high));
        (s01 + s23) * (1.0 / 11.0)
    }

    /// Integrates to `t_end` by the arithmetic of `DormandPrince::advance_to` (a
    /// fresh `k_1`, the landing rule, the controller, shortened steps not feeding
    /// it, the step held at `h_max` where the factor is surely at least 1), without
    /// its guards: no budget, no round-off limit (a step that underflows panics) and
    /// no counters beyond steps and rejections.
    ///
    /// # Safety
    /// The processor must support AVX, AVX2 and FMA.
    #[target_feature(enable = "avx,avx2,fma")]
    pub unsafe fn advance_to(&mut self, system: &TestSystem, t_end: f64) {
        let (a, e) = (&DOPRI5.a, &DOPRI5_E);
        let mut k1 = system.derivatives(&self.y);
        let mut after_rejection = false;
        loop {
            assert!(self.h > 1e-300, "the step underflowed at t = {}", self.t);
            let remaining = t_end - self.t;
            let (h, lands) = if remaining <= self.h * (1.0 + 1e-9) {
                (remaining, true)
            } else if remaining < 2.0 * self.h {
                (0.5 * remaining, false)
            } else {
                (self.h, false)
            };
            let y = self.y;
            // The stage sums in the library's order: y, then k_1, k_2, … (a_2j = 0
            // and b_2 = 0 skipped, as there).
            let k2 = system.derivatives(&fma(h * a[1][0], &k1, y));
            let s = fma(h * a[2][1], &k2, fma(h * a[2][0], &k1, y));
            let k3 = system.derivatives(&s);
            let s = fma(h * a[3][0], &k1, y);
            let s = fma(h * a[3][2], &k3, fma(h * a[3][1], &k2, s));
            let k4 = system.derivatives(&s);
            let s = fma(h * a[4][1], &k2, fma(h * a[4][0], &k1, y));
            let s = fma(h * a[4][3], &k4, fma(h * a[4][2], &k3, s));
            let k5 = system.derivatives(&s);
            let s = fma(h * a[5][1], &k2, fma(h * a[5][0], &k1, y));
            let s = fma(h * a[5][3], &k4, fma(h * a[5][2], &k3, s));
            let k6 = system.derivatives(&fma(h * a[5][4], &k5, s));
            let s = fma(h * a[6][2], &k3, fma(h * a[6][0], &k1, y));
            let s = fma(h * a[6][4], &k5, fma(h * a[6][3], &k4, s));
            let y_new = fma(h * a[6][5], &k6, s);
            let k7 = system.derivatives(&y_new);
            let zero = [_mm256_setzero_pd(); 3];
            let err = fma(h * e[2], &k3, fma(h * e[0], &k1, zero));
            let err = fma(h * e[4], &k5, fma(h * e[3], &k4, err));
            let err = fma(h * e[6], &k7, fma(h * e[5], &k6, err));
            let err_squared = self.error_norm_squared(&y_new, &err);
            if !(err_squared.is_finite() && all_finite(&y_new) && all_finite(&k7)) {
                self.rejected += 1;
                self.h = h * FAC_MIN;
                after_rejection = true;
                continue;
            }
            if err_squared > 1.0 {
                self.rejected += 1;
                self.h = h * rejected_factor(err_squared);
                after_rejection = true;
                continue;
            }
            let (h_next, err_prev) = after_accepted(
                h,
                self.h,
                self.h_max,
                err_squared,
                self.err_prev,
                after_rejection,
            );
            self.err_prev = err_prev;
            self.t = if lands { t_end } else { self.t + h };
            self.y = y_new;
            self.h = h_next;
            self.steps += 1;
            after_rejection = false;
            if lands {
                return;
            }
            k1 = k7;
        }
    }
}
