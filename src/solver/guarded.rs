//! RK4 where the system is smooth and RK4 accurate, Dormand–Prince elsewhere.
//!
//! A right-hand side with kinks (the gear model at its backlash edges) is smooth
//! almost everywhere, and there a fixed-step RK4 needs less work per unit time than
//! an adaptive method: four evaluations and a few vector sums per step. Near a kink,
//! and where a lightly damped mode rings harder than the fixed step resolves, it is
//! wrong (an error made while a mesh is open stays). [`GuardedRk4`] takes the steps
//! of [`Rk4`] on its grid `T_n = n·h` (the same grid and landing rule) and keeps a
//! step from `(T_n, y_n)` only if
//!
//! ```text
//! s(y) = 1 at y_n, at the stage states y_n + h/2 k1, y_n + h/2 k2, y_n + h k3
//!          and at y_n+1                     (s: OdeSystem::tolerance_scale)
//! ‖h/6 (k4 − k5)‖ ≤ 1,  k5 = f(T_n+1, y_n+1)  (the scaled RMS norm of Dormand–Prince)
//! ```
//!
//! `h/6 (k4 − k5)` is RK4's solution minus that of the embedded order-3 weights
//! `(1/6, 1/3, 1/3, 0, 1/6)` on the stages `k1..k4, k5` (first same as last: `k5` is
//! the next step's `k1`, so the estimate costs no evaluation). A step that fails is
//! discarded (counted as rejected) and `T_n → T_n+1` is integrated by Dormand–Prince
//! from `y_n`, with its tolerances (tightened by `s` as always) and largest step;
//! it keeps its proposal and controller memory from one such interval to the next
//! and costs one evaluation more per interval (its fresh `k_1`). Every interval ends
//! on the grid. The gear model's `s(y) = 1` says every mesh is more than `b + 2|E|`
//! deep in contact; checking the stage states too keeps a mesh that dips towards
//! its gap within the step (by the vibration) from passing unseen: without that
//! check, and without the error estimate, 600 s of wind that open the meshes were
//! off by up to 3.5e-3 of the rated mesh force (`docs/DECISIONS.md`, "Guarded RK4").
//!
//! `f` at the start of a call is evaluated afresh (the system may have changed), the
//! last step's `k5` by [`OdeSystem::derivatives_at_target`]. The step budget counts
//! RK4 steps and Dormand–Prince trials alike. A [`Snapshot`] holds `t`, `y`,
//! Dormand–Prince's proposal `h` and `E_prev` and the counters: restoring it
//! continues bit-identically (RK4's step is a setting).

use std::cell::Cell;

use super::dopri5::error_norm_squared;
use super::rk4;
use super::tableau::{weighted_sum, RK4};
use super::{
    all_finite, DormandPrince, Integrator, OdeSystem, Snapshot, SolverError, SolverStats,
    Tolerances, Vector,
};

/// The system, noting whether it was evaluated at a state where it asks for care.
struct Watched<'a, S> {
    system: &'a S,
    rough: Cell<bool>,
}

impl<const N: usize, S: OdeSystem<N>> OdeSystem<N> for Watched<'_, S> {
    #[inline(always)]
    fn derivatives(&self, t: f64, y: &Vector<N>) -> Vector<N> {
        // (Branch-free: an or, not a jump per stage.)
        self.rough
            .set(self.rough.get() | (self.system.tolerance_scale(y) < 1.0));
        self.system.derivatives(t, y)
    }
}

/// RK4 on its grid where the system is smooth and RK4's error estimate within the
/// tolerances, Dormand–Prince over the grid interval otherwise.
#[derive(Clone, Debug)]
pub struct GuardedRk4<const N: usize> {
    t: f64,
    y: Vector<N>,
    h: f64,
    /// Magnitude of the time origin in the landing tolerance ([`Rk4`]'s).
    origin: f64,
    /// `1/atol_i` (the tolerances themselves are Dormand–Prince's).
    inverse_atol: [f64; N],
    /// Boxed: it runs only over the careful intervals (and keeps the integrator
    /// small to move).
    dp5: Box<DormandPrince<N>>,
    budget: u64,
    stats: SolverStats,
}

impl<const N: usize> GuardedRk4<N> {
    /// Starts at `(t0, y0)` with RK4's step `h` and Dormand–Prince's tolerances
    /// `tol` (also RK4's) and largest step `h_max`.
    ///
    /// # Panics
    /// As [`Rk4::new`](super::Rk4::new) and [`DormandPrince::new`].
    pub fn new(t0: f64, y0: Vector<N>, h: f64, tol: Tolerances<N>, h_max: f64) -> Self {
        assert!(
            h > 0.0 && h.is_finite(),
            "RK4 step must be positive and finite, got {h}"
        );
        GuardedRk4 {
            t: t0,
            y: y0,
            h,
            origin: 0.0,
            inverse_atol: tol.atol.map(|a| 1.0 / a),
            dp5: Box::new(DormandPrince::new(t0, y0, tol, h_max)),
            budget: u64::MAX,
            stats: SolverStats::default(),
        }
    }

    /// As [`Rk4::set_time_origin`](super::Rk4::set_time_origin).
    pub fn set_time_origin(&mut self, t0: f64) {
        self.origin = t0.abs();
    }

    /// One RK4 trial from `(self.t, self.y)`, `k1 = f(self.t, self.y)`, to `t_next`:
    /// the new state and `f` there if the step is kept, else `None`.
    #[inline(always)]
    fn rk4_trial<S: OdeSystem<N>>(
        &mut self,
        system: &S,
        k1: &Vector<N>,
        t_next: f64,
        lands: bool,
    ) -> Option<(Vector<N>, Vector<N>)> {
        let (t, h) = (self.t, t_next - self.t);
        let watched = Watched {
            system,
            rough: Cell::new(false),
        };
        let mut k = [*k1, Vector::zeros(), Vector::zeros(), Vector::zeros()];
        k[1] = watched.derivatives(
            t + 0.5 * h,
            &weighted_sum::<false, _, _>(&self.y, h, &RK4.a[1], &k),
        );
        k[2] = watched.derivatives(
            t + 0.5 * h,
            &weighted_sum::<false, _, _>(&self.y, h, &RK4.a[2], &k),
        );
        k[3] = watched.derivatives(
            t_next,
            &weighted_sum::<false, _, _>(&self.y, h, &RK4.a[3], &k),
        );
        let y_new = weighted_sum::<false, _, _>(&self.y, h, &RK4.b, &k);
        let smooth =
            !watched.rough.get() && all_finite(&y_new) && system.tolerance_scale(&y_new) >= 1.0;
        if !smooth {
            self.stats.rhs_calls = self.stats.rhs_calls.saturating_add(3);
            return None;
        }
        let k5 = if lands {
            system.derivatives_at_target(t_next, &y_new)
        } else {
            system.derivatives(t_next, &y_new)
        };
        self.stats.rhs_calls = self.stats.rhs_calls.saturating_add(4);
        // y4 − y3 = h/6 (k4 − k5). The scales are at least atol: within the
        // tolerances measured by atol alone is within them (no division, and h/6
        // applied to the bound, not to each component); otherwise the exact norm
        // decides.
        let difference = k[3] - k5;
        let mut bound = 0.0;
        for i in 0..N {
            let q = difference[i] * self.inverse_atol[i];
            bound = q.mul_add(q, bound);
        }
        let sixth = h / 6.0;
        let within = bound * (sixth * sixth) <= N as f64
            || error_norm_squared(
                self.dp5.tolerances(),
                &self.y,
                &y_new,
                &(difference * sixth),
            ) <= 1.0;
        (within && all_finite(&k5)).then_some((y_new, k5))
    }

    /// One grid interval from `(self.t, self.y)` to `t_next`, `taken` trials of
    /// this call spent so far; `k1` is `f(self.t, self.y)` if known, and is left as
    /// `f(t_next, y)` after a kept RK4 step.
    #[inline(always)]
    fn interval<S: OdeSystem<N>>(
        &mut self,
        system: &S,
        t_next: f64,
        lands: bool,
        k1: &mut Option<Vector<N>>,
        taken: &mut u64,
    ) -> Result<(), SolverError> {
        if *taken >= self.budget {
            return Err(SolverError::BudgetExhausted {
                t: self.t,
                steps: *taken,
            });
        }
        // (A carried k1 is that of a kept RK4 step's end, which was found smooth.)
        if k1.is_some() || system.tolerance_scale(&self.y) >= 1.0 {
            *taken += 1;
            let f0 = match k1.take() {
                Some(f0) => f0,
                None => {
                    self.stats.rhs_calls = self.stats.rhs_calls.saturating_add(1);
                    system.derivatives(self.t, &self.y)
                }
            };
            if let Some((y_new, f_new)) = self.rk4_trial(system, &f0, t_next, lands) {
                self.t = t_next;
                self.y = y_new;
                *k1 = Some(f_new);
                self.stats.steps = self.stats.steps.saturating_add(1);
                return Ok(());
            }
            self.stats.rejected = self.stats.rejected.saturating_add(1);
        }
        *k1 = None;
        let before = self.dp5.stats();
        self.dp5.set_point(self.t, self.y);
        self.dp5.set_step_budget(self.budget.saturating_sub(*taken));
        let result = self.dp5.advance_to(system, t_next);
        *taken += self.stats.add_work_since(&before, &self.dp5.stats());
        self.t = self.dp5.time();
        self.y = *self.dp5.state();
        result.map_err(|e| match e {
            SolverError::BudgetExhausted { t, .. } => {
                SolverError::BudgetExhausted { t, steps: *taken }
            }
            e => e,
        })
    }
}

impl<const N: usize> Integrator<N> for GuardedRk4<N> {
    fn time(&self) -> f64 {
        self.t
    }

    fn state(&self) -> &Vector<N> {
        &self.y
    }

    fn reset(&mut self, t0: f64, y0: Vector<N>) {
        self.t = t0;
        self.y = y0;
        self.dp5.reset(t0, y0);
        self.stats = SolverStats::default();
    }

    /// Integrates to `t_end` by RK4's grid and landing rule.
    ///
    /// Errors: as [`Rk4`](super::Rk4) and [`DormandPrince`] (the integrator stays at the last
    /// point it reached); an RK4 step that is not finite is taken again by
    /// Dormand–Prince, which reports [`SolverError::NonFinite`] if it cannot
    /// continue either.
    #[inline(always)]
    fn advance_to<S: OdeSystem<N>>(&mut self, system: &S, t_end: f64) -> Result<(), SolverError> {
        let Some(span) = rk4::grid_span(self.h, self.origin, self.t, &self.y, t_end)? else {
            self.t = t_end;
            return Ok(());
        };
        let mut taken = 0;
        // f at the start is evaluated afresh (the inputs may have changed since the
        // last call), then carried from step to step.
        let mut k1 = None;
        for (t, t_next, lands) in span.steps(self.h, self.t, t_end) {
            // (The time each interval leaves, but for the grid point at the start.)
            self.t = t;
            self.interval(system, t_next, lands, &mut k1, &mut taken)?;
        }
        self.t = t_end;
        Ok(())
    }

    fn set_step_budget(&mut self, max_steps: u64) {
        self.budget = max_steps;
    }

    fn stats(&self) -> SolverStats {
        self.stats
    }

    fn snapshot(&self) -> Snapshot<N> {
        let dp5 = self.dp5.snapshot();
        Snapshot {
            t: self.t,
            y: self.y.into(),
            h: dp5.h,
            err_prev: dp5.err_prev,
            stats: self.stats,
        }
    }

    /// Continues from a snapshot of a [`GuardedRk4`] (`h` and `err_prev` are
    /// Dormand–Prince's).
    fn restore(&mut self, s: &Snapshot<N>) {
        self.t = s.t;
        self.y = Vector::from(s.y);
        self.dp5.restore(s);
        self.stats = s.stats;
    }
}
