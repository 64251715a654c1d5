//! Adaptive Dormand–Prince 5(4) with step-size control and dense output.
//!
//! # Method
//!
//! One trial step of size `h` from `(t, y)` ([`tableau::DOPRI5`](super::tableau::DOPRI5)):
//!
//! ```text
//! k_1 = f(t, y)                                   (reused: first same as last)
//! k_i = f(t + c_i h, y + h Σ_{j<i} a_ij k_j),       i = 2..6
//! y_new = y + h Σ_i b_i k_i                        (order 5, propagated)
//! k_7 = f(t + h, y_new)                            (= k_1 of the next step)
//! err = h Σ_i e_i k_i,   e = b − b̂                 (y5 − y4, b̂ of order 4)
//! ```
//!
//! so an accepted step costs six evaluations of `f`. A trial step that lands on the
//! target of `advance_to` evaluates its `k_7` by
//! [`OdeSystem::derivatives_at_target`](super::OdeSystem::derivatives_at_target). The step is accepted when the
//! scaled RMS error
//!
//! ```text
//! E = sqrt( (1/N) Σ_i ( err_i / (s·(atol_i + rtol·max(|y_i|, |y_new,i|))) )² ) ≤ 1,
//! s = min(s(y), s(y_new))
//! ```
//!
//! with `s(y)` the system's [`OdeSystem::tolerance_scale`](super::OdeSystem::tolerance_scale)
//! (1 unless the system asks for tighter tolerances at `y`; the scale of a step's end
//! is kept as that of the next step's start), but never below `1e-10/rtol`: no scale
//! takes the relative tolerance below `1e-10` (or below `rtol` itself if that is
//! smaller). Tighter, a step across a kink of the right-hand side would have to
//! shrink to the round-off limit (a gear model near its backlash edges at
//! `rtol = 1e-12`), where the integration stops.
//!
//! # Step-size controller
//!
//! Hairer's PI controller ([`super::controller`]): after an accepted step
//! `h_next = h · clamp(s · E^(−α) · E_prev^β, 0.2, g)` (`g = 10`, or 1 after a
//! rejection), after a rejected one `h_next = h · max(s · E^(−α), 0.2)`, always
//! `h_next ≤ h_max`; `E_prev` is the error of the last accepted unshortened step.
//! A trial whose error, new state or `k_7` is NaN or infinite is rejected with
//! `h_next = 0.2 h`. The factor is not evaluated at all where it cannot matter: for
//! `E² ≤ 0.003` it is at least 1.02 whatever `E_prev`
//! ([`SURE_GROWTH`](super::controller::SURE_GROWTH)), so an accepted step of `h_max`
//! is followed by `h_max` and a shortened one by the unshortened proposal.
//!
//! # Landing rule
//!
//! With `h` the controller's proposal and `r = t_end − t` the remaining interval:
//! if `r ≤ h (1 + 1e-9)` the step is `r` and ends exactly at `t_end`; if
//! `h < r < 2h` the step is `r/2` (so no sliver step is ever left over); otherwise
//! the step is `h`. No stage is evaluated beyond `t_end`.
//!
//! A step shorter than the proposal does not feed the controller, whose growth
//! limits would otherwise tie the next proposal to the shortened length: after it,
//! with `q = s · E^(−α) · E_prev^β`, `h_next = h` (the unshortened proposal) if
//! `q ≥ 1`, and `h_next = q · h_used` only if even the shortened step was too long
//! (`q < 1`); `E_prev` is left unchanged. So communication points do not throttle
//! the step size.
//!
//! A remaining interval `r ≤ h_min = max(16 ε max(|t|, |t_end|), 2⁻¹⁰²²)` (ε the
//! machine epsilon; the floor is the smallest normal double) is
//! below the round-off limit: the time is set to `t_end` without a step.
//!
//! # Derivative at the start of a call, initial step
//!
//! Each `advance_to` evaluates `k_1 = f(t, y)` afresh: the system may have changed
//! since the last call (in co-simulation its inputs change at every communication
//! point), and a derivative carried over from before would then be stale. Within a
//! call, `k_7` of an accepted step is reused as the next `k_1`; across calls only
//! when the caller says the system is unchanged
//! ([`DormandPrince::continue_unchanged`]) and the last call's landing step ended
//! where the next call starts (not after `reset` or `restore`): `k_7` is then
//! `f(t, y)` bit for bit. If the proposed step
//! is `0` (a new integrator, unless [`DormandPrince::with_initial_step`] set one) it
//! is chosen by Hairer's starting-step algorithm (one more evaluation of `f`), with
//! `‖·‖` the RMS norm scaled by `atol_i + rtol·|y_i|`:
//!
//! ```text
//! h0 = 0.01 ‖y‖/‖f(t, y)‖  (1e-6 if either norm ≤ 1e-5),  h0 ≤ min(h_max, t_end − t)
//! d2 = ‖f(t + h0, y + h0 f(t, y)) − f(t, y)‖ / h0
//! h  = min(100 h0, (0.01 / max(‖f(t, y)‖, d2))^(1/5), h_max)
//!      (max(1e-6, 1e-3 h0) in place of the root if that max is ≤ 1e-15)
//! ```
//!
//! Hence the right-hand-side count is `6·(steps + rejected)` plus one per call that
//! integrates and evaluates a fresh `k_1` plus one per automatic initial step.
//!
//! # Errors, snapshots, dense output
//!
//! [`SolverError::StepTooSmall`] when the proposal falls below `h_min` (or is NaN)
//! ([`SolverError::NonFinite`] instead if the last trial was non-finite, or at once if
//! the state or `f(t, y)` is); the integrator then stays at its last accepted point.
//! A [`Snapshot`] holds `t`, `y`, the proposal `h`, `E_prev` (`err_prev`) and the
//! counters — all the state a continuation depends on, so restoring it continues
//! bit-identically (no derivative: `k_1` is recomputed at the start of a call).
//! [`DormandPrince::dense`] evaluates the order-4 continuous extension
//! ([`tableau::DOPRI5_DENSE`](super::tableau::DOPRI5_DENSE)) within the step that
//! ended the last `advance_to`, computed on demand from that step's stages (so a
//! step pays nothing for it); it is `None` after a call that did not end with an
//! accepted step, and after `reset` and `restore`. A step allocates nothing on the
//! heap (the stage buffer is allocated once, by `new`).

use super::controller::{after_accepted, rejected_factor, ERR_FLOOR, FAC_MIN};
use super::tableau::{weighted_sum, DOPRI5, DOPRI5_DENSE, DOPRI5_E};
use super::{all_finite, Integrator, OdeSystem, Snapshot, SolverError, SolverStats, Vector};

/// A remaining interval up to `h (1 + LANDING_FRACTION)` is taken in one step.
const LANDING_FRACTION: f64 = 1e-9;
/// Round-off limit of a step, relative to the magnitude of the time.
const ROUND_OFF: f64 = 16.0 * f64::EPSILON;
/// The tightest relative tolerance a system's tolerance scale leads to.
const TIGHTEST_RTOL: f64 = 1e-10;

/// Error tolerances: a step is accepted when the scaled RMS error
/// `sqrt(mean(((y5 − y4)_i / (atol_i + rtol·max(|y_i|, |y_new,i|)))²)) ≤ 1`, both
/// tolerances times the system's tolerance scale where it is below 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances<const N: usize> {
    pub rtol: f64,
    pub atol: [f64; N],
}

/// The last accepted step, from which the continuous extension is evaluated on
/// demand (its stages are the integrator's stage buffer, valid until the next trial).
#[derive(Clone, Copy, Debug)]
struct LastStep<const N: usize> {
    t0: f64,
    t1: f64,
    h: f64,
    y0: Vector<N>,
}

/// Adaptive embedded Dormand–Prince 5(4) with dense output.
#[derive(Clone, Debug)]
pub struct DormandPrince<const N: usize> {
    t: f64,
    y: Vector<N>,
    /// The proposal for the next step (`0`: choose automatically).
    h: f64,
    /// The proposal after `new`/`reset`.
    h_init: f64,
    h_max: f64,
    tol: Tolerances<N>,
    /// The smallest tolerance scale applied, `min(1, 1e-10/rtol)`.
    scale_floor: f64,
    /// Controller memory `E_prev`.
    err_prev: f64,
    /// Trial steps one `advance_to` may take.
    budget: u64,
    stats: SolverStats,
    /// The stages `k_1..k_7` of the current trial (after an accepted step, of that
    /// step). Boxed, like `last` (both allocated once, by `new`), to keep the
    /// integrator small to move.
    k: Box<[Vector<N>; 7]>,
    /// The last accepted step, while its stages are in `k`.
    last: Box<Option<LastStep<N>>>,
    /// Set by [`DormandPrince::continue_unchanged`] for the next `advance_to`.
    unchanged: bool,
}

impl<const N: usize> DormandPrince<N> {
    /// Starts at `(t0, y0)` with tolerances `tol` and largest step `h_max`; the first
    /// step is chosen automatically.
    ///
    /// # Panics
    /// If `h_max` is not positive, `rtol` is negative or not finite, or an `atol_i`
    /// is not positive and finite.
    pub fn new(t0: f64, y0: Vector<N>, tol: Tolerances<N>, h_max: f64) -> Self {
        assert!(h_max > 0.0, "h_max must be positive, got {h_max}");
        assert!(
            tol.rtol >= 0.0 && tol.rtol.is_finite(),
            "rtol must be non-negative and finite, got {}",
            tol.rtol
        );
        assert!(
            tol.atol.iter().all(|a| *a > 0.0 && a.is_finite()),
            "atol must be positive and finite, got {:?}",
            tol.atol
        );
        DormandPrince {
            t: t0,
            y: y0,
            h: 0.0,
            h_init: 0.0,
            h_max,
            tol,
            scale_floor: if tol.rtol > TIGHTEST_RTOL {
                TIGHTEST_RTOL / tol.rtol
            } else {
                1.0
            },
            err_prev: ERR_FLOOR,
            budget: u64::MAX,
            stats: SolverStats::default(),
            k: Box::new([Vector::zeros(); 7]),
            last: Box::new(None),
            unchanged: false,
        }
    }

    /// Tells the next `advance_to` that the system is unchanged since the last one
    /// (the same function of time and state: the same inputs): if that call ended
    /// here, its last stage `k_7 = f(t, y)` is the next call's `k_1`, which is then
    /// not evaluated again (the same bits, one evaluation less).
    pub fn continue_unchanged(&mut self) {
        self.unchanged = true;
    }

    /// Uses `h0` (capped by `h_max`) as the first trial step, now and after every
    /// `reset`, instead of the automatic choice; `h0 = 0` restores the automatic
    /// choice.
    ///
    /// # Panics
    /// If `h0` is negative or not finite.
    pub fn with_initial_step(mut self, h0: f64) -> Self {
        assert!(
            h0 >= 0.0 && h0.is_finite(),
            "initial step must be non-negative and finite, got {h0}"
        );
        self.h_init = h0.min(self.h_max);
        self.h = self.h_init;
        self
    }

    /// The dense output at `t`, if `t` lies within the last accepted step (order-4
    /// continuous extension; exact at both ends of the step up to round-off).
    pub fn dense(&self, t: f64) -> Option<Vector<N>> {
        let d = self.last.as_ref().as_ref()?;
        if !(t >= d.t0 && t <= d.t1) {
            return None;
        }
        let k = &*self.k;
        let ydiff = self.y - d.y0;
        let bspl = k[0] * d.h - ydiff;
        let r4 = ydiff - k[6] * d.h - bspl;
        // Not fused: evaluated outside the integrators' machine-code copies, where a
        // fused multiply-add would be a library call.
        let r5 = weighted_sum::<false, _, _>(&Vector::zeros(), d.h, &DOPRI5_DENSE, k);
        let theta = (t - d.t0) / d.h;
        let theta1 = 1.0 - theta;
        Some(d.y0 + (ydiff + (bspl + (r4 + r5 * theta1) * theta) * theta1) * theta)
    }

    /// The error tolerances.
    pub(super) fn tolerances(&self) -> &Tolerances<N> {
        &self.tol
    }

    /// Moves to `(t, y)`, keeping the proposal, the controller memory and the
    /// counters (for [`super::GuardedRk4`]); the dense output is gone.
    pub(super) fn set_point(&mut self, t: f64, y: Vector<N>) {
        self.t = t;
        self.y = y;
        *self.last = None;
    }

    /// The RMS norm of `v` scaled by `atol_i + rtol·|y_i|`.
    fn start_norm(&self, v: &Vector<N>) -> f64 {
        let mut sum = 0.0;
        for i in 0..N {
            let scale = self.tol.atol[i] + self.tol.rtol * self.y[i].abs();
            sum += (v[i] / scale).powi(2);
        }
        (sum / N.max(1) as f64).sqrt()
    }

    /// Hairer's starting step for a call ending at `t_end`, given `f0 = f(t, y)`.
    fn initial_step<S: OdeSystem<N>>(&mut self, system: &S, f0: &Vector<N>, t_end: f64) -> f64 {
        let d0 = self.start_norm(&self.y);
        let d1 = self.start_norm(f0);
        let h0 = if d0 <= 1e-5 || d1 <= 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let h0 = h0.min(self.h_max).min(t_end - self.t);
        let mut y1 = self.y;
        y1.axpy(h0, f0, 1.0);
        let f1 = system.derivatives((self.t + h0).min(t_end), &y1);
        self.stats.rhs_calls = self.stats.rhs_calls.saturating_add(1);
        let d2 = self.start_norm(&(f1 - f0)) / h0;
        // `f64::max` ignores a NaN `d2`: a non-finite `f1` falls back on `d1`.
        let der12 = d1.max(d2);
        let h1 = if der12 <= 1e-15 {
            (1e-3 * h0).max(1e-6)
        } else {
            (0.01 / der12).powf(0.2)
        };
        (100.0 * h0).min(h1).min(self.h_max)
    }
}

/// The square of the scaled RMS norm of `err` for a step from a finite `y` to
/// `y_new`. (The quotients first, in a loop of their own that the compiler turns
/// into packed divisions, then their squares summed in four interleaved partial
/// sums, and the mean taken as a product by the constant `1/N`, not as a division,
/// whose latency the next step waited for: `docs/DECISIONS.md`, "The error norm's
/// tail". The larger magnitude by a comparison, which for a finite `|y_i|`
/// is `f64::max` (a NaN `y_new_i` gives `|y_i|`) in one instruction instead of
/// three. The scales and the sums by fused multiply-adds, as the stage sums.)
#[inline(always)]
pub(super) fn error_norm_squared<const N: usize>(
    tol: &Tolerances<N>,
    y: &Vector<N>,
    y_new: &Vector<N>,
    err: &Vector<N>,
) -> f64 {
    let (y, y_new, err) = (&y.data.0[0], &y_new.data.0[0], &err.data.0[0]);
    let mut quotient = [0.0; N];
    for i in 0..N {
        let (a, b) = (y[i].abs(), y_new[i].abs());
        let larger = if b > a { b } else { a };
        let scale = tol.rtol.mul_add(larger, tol.atol[i]);
        quotient[i] = err[i] / scale;
    }
    let mut sums = [0.0; 4];
    for (i, q) in quotient.iter().enumerate() {
        sums[i % 4] = q.mul_add(*q, sums[i % 4]);
    }
    ((sums[0] + sums[1]) + (sums[2] + sums[3])) * (1.0 / N.max(1) as f64)
}

impl<const N: usize> Integrator<N> for DormandPrince<N> {
    fn time(&self) -> f64 {
        self.t
    }

    fn state(&self) -> &Vector<N> {
        &self.y
    }

    fn reset(&mut self, t0: f64, y0: Vector<N>) {
        self.t = t0;
        self.y = y0;
        self.h = self.h_init;
        self.err_prev = ERR_FLOOR;
        self.stats = SolverStats::default();
        *self.last = None;
        self.unchanged = false;
    }

    /// Integrates to `t_end` by the landing rule of the module documentation.
    ///
    /// Errors: [`SolverError::TargetBehind`] if `t_end < t` or `t_end` is not finite
    /// (nothing changes); [`SolverError::NonFinite`] and
    /// [`SolverError::StepTooSmall`] as in the module documentation (the integrator
    /// stays at its last accepted point); [`SolverError::BudgetExhausted`] when the
    /// step budget is spent (it stays at its last accepted point).
    #[inline(always)]
    fn advance_to<S: OdeSystem<N>>(&mut self, system: &S, t_end: f64) -> Result<(), SolverError> {
        let unchanged = std::mem::take(&mut self.unchanged);
        if !(t_end >= self.t && t_end.is_finite()) {
            return Err(SolverError::TargetBehind { t: self.t, t_end });
        }
        if !all_finite(&self.y) {
            return Err(SolverError::NonFinite { t: self.t });
        }
        // (At least the smallest normal double, so that a subnormal time cannot make
        // the limit zero.)
        let h_min = (ROUND_OFF * self.t.abs().max(t_end.abs())).max(f64::MIN_POSITIVE);
        if t_end - self.t <= h_min {
            self.t = t_end;
            return Ok(());
        }
        // The last call's landing step ended here, and the system is unchanged since.
        let landed_here = unchanged
            && self
                .last
                .as_ref()
                .as_ref()
                .is_some_and(|last| last.t1.to_bits() == self.t.to_bits());
        *self.last = None;
        let f0 = if landed_here {
            self.k[6]
        } else {
            self.stats.rhs_calls = self.stats.rhs_calls.saturating_add(1);
            system.derivatives(self.t, &self.y)
        };
        if !all_finite(&f0) {
            return Err(SolverError::NonFinite { t: self.t });
        }
        if self.h == 0.0 {
            self.h = self.initial_step(system, &f0, t_end);
        }
        let k = &mut *self.k;
        k[0] = f0;
        let mut scale_here = system.tolerance_scale(&self.y);
        let mut after_rejection = false;
        let mut after_non_finite = false;
        let mut trials: u64 = 0;
        loop {
            if trials >= self.budget {
                return Err(SolverError::BudgetExhausted {
                    t: self.t,
                    steps: trials,
                });
            }
            trials += 1;
            // A NaN proposal (e.g. from a restored snapshot) stops too.
            if self.h.is_nan() || self.h < h_min {
                return Err(if after_non_finite {
                    SolverError::NonFinite { t: self.t }
                } else {
                    SolverError::StepTooSmall {
                        t: self.t,
                        h: self.h,
                    }
                });
            }
            let remaining = t_end - self.t;
            let (h, lands) = if remaining <= self.h * (1.0 + LANDING_FRACTION) {
                (remaining, true)
            } else if remaining < 2.0 * self.h {
                (0.5 * remaining, false)
            } else {
                (self.h, false)
            };
            let t_new = if lands { t_end } else { self.t + h };

            // Stages 2..6, unrolled so that each row of A is a constant.
            macro_rules! stage {
                ($i:literal) => {
                    let y_stage = weighted_sum::<true, _, _>(&self.y, h, &DOPRI5.a[$i], k);
                    // Nodes c = 1 are evaluated at the end time itself.
                    let t_stage = if DOPRI5.c[$i] == 1.0 {
                        t_new
                    } else {
                        self.t + DOPRI5.c[$i] * h
                    };
                    k[$i] = system.derivatives(t_stage, &y_stage);
                };
            }
            stage!(1);
            stage!(2);
            stage!(3);
            stage!(4);
            stage!(5);
            // FSAL: the seventh stage (a_7j = b_j, c_7 = 1) is f at the new point.
            let y_new = weighted_sum::<true, _, _>(&self.y, h, &DOPRI5.b, k);
            k[6] = if lands {
                system.derivatives_at_target(t_new, &y_new)
            } else {
                system.derivatives(t_new, &y_new)
            };
            self.stats.rhs_calls = self.stats.rhs_calls.saturating_add(6);

            let err_vec = weighted_sum::<true, _, _>(&Vector::zeros(), h, &DOPRI5_E, k);
            // The controller works with E² and log₂ E² (no square root and one
            // power on the way to the next step); E itself is kept as E_prev.
            let mut err_squared = error_norm_squared(&self.tol, &self.y, &y_new, &err_vec);
            let scale_new = system.tolerance_scale(&y_new);
            let scale = scale_here.min(scale_new).max(self.scale_floor);
            if scale < 1.0 {
                err_squared /= scale * scale;
            }
            if !(err_squared.is_finite() && all_finite(&y_new) && all_finite(&k[6])) {
                self.stats.rejected = self.stats.rejected.saturating_add(1);
                self.h = h * FAC_MIN;
                after_rejection = true;
                after_non_finite = true;
                continue;
            }
            after_non_finite = false;
            if err_squared > 1.0 {
                self.stats.rejected = self.stats.rejected.saturating_add(1);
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
            if lands {
                // The step that ends the call: its stages stay in `k` for `dense`.
                *self.last = Some(LastStep {
                    t0: self.t,
                    t1: t_new,
                    h,
                    y0: self.y,
                });
            }
            self.t = t_new;
            self.y = y_new;
            self.h = h_next;
            self.stats.steps = self.stats.steps.saturating_add(1);
            after_rejection = false;
            scale_here = scale_new;
            if lands {
                return Ok(());
            }
            k[0] = k[6];
        }
    }

    fn set_step_budget(&mut self, max_steps: u64) {
        self.budget = max_steps;
    }

    fn stats(&self) -> SolverStats {
        self.stats
    }

    fn snapshot(&self) -> Snapshot<N> {
        Snapshot {
            t: self.t,
            y: self.y.into(),
            h: self.h,
            err_prev: self.err_prev,
            stats: self.stats,
        }
    }

    /// Continues from a snapshot of a [`DormandPrince`]. (`err_prev` is floored at
    /// `1e-4`, as the controller keeps it, so an RK4 snapshot's `0` is harmless.)
    fn restore(&mut self, s: &Snapshot<N>) {
        self.t = s.t;
        self.y = Vector::from(s.y);
        self.h = s.h;
        self.err_prev = s.err_prev.max(ERR_FLOOR);
        self.stats = s.stats;
        *self.last = None;
        self.unchanged = false;
    }
}

#[cfg(test)]
mod tests {
    use super::{error_norm_squared, Tolerances};
    use crate::solver::Vector;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The norm as the module documentation states it: `f64::max` of the
    /// magnitudes, the squares summed in order, divided by `N`.
    fn error_norm_squared_by_definition<const N: usize>(
        tol: &Tolerances<N>,
        y: &Vector<N>,
        y_new: &Vector<N>,
        err: &Vector<N>,
    ) -> f64 {
        let mut sum = 0.0;
        for i in 0..N {
            let scale = tol.atol[i] + tol.rtol * y[i].abs().max(y_new[i].abs());
            sum += (err[i] / scale).powi(2);
        }
        sum / N as f64
    }

    #[test]
    fn the_error_norm_is_its_definition() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut worst = 0.0f64;
        for trial in 0..20_000 {
            let mut value = |scale: f64| scale * rng.random_range(-1.0..1.0);
            let tol = Tolerances {
                rtol: 10f64.powf(value(5.0) - 6.0),
                atol: std::array::from_fn(|_| 10f64.powf(value(4.0) - 6.0)),
            };
            let y = Vector::<11>::from_fn(|_, _| value(1e3));
            let mut y_new = Vector::<11>::from_fn(|_, _| value(1e3));
            let err = Vector::<11>::from_fn(|_, _| value(1e-4));
            // A NaN y_new_i: its scale is taken from |y_i| alone (then the step is
            // rejected by the finite check of y_new).
            if trial % 10 == 0 {
                y_new[trial % 11] = f64::NAN;
            }
            let fast = error_norm_squared(&tol, &y, &y_new, &err);
            let exact = error_norm_squared_by_definition(&tol, &y, &y_new, &err);
            assert!(
                fast.is_finite() && exact.is_finite(),
                "{fast} against {exact}"
            );
            worst = worst.max((fast / exact - 1.0).abs());
        }
        // Rounding only: the order of the sums, fused multiply-adds, 1/N as a factor.
        assert!(worst < 1e-14, "worst relative difference {worst:e}");
    }
}
