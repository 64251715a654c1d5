//! Classical fourth-order Runge–Kutta with a fixed step.
//!
//! One step from `t` to `t + h` ([`tableau::RK4`](super::tableau::RK4)):
//!
//! ```text
//! k1 = f(t, y)
//! k2 = f(t + h/2, y + h/2 k1)
//! k3 = f(t + h/2, y + h/2 k2)
//! k4 = f(t + h, y + h k3)
//! y_new = y + h/6 (k1 + 2 k2 + 2 k3 + k4)
//! ```
//!
//! # Step grid and landing rule
//!
//! The steps run on the fixed grid `T_n = n·h` (the multiples of `h`, computed as
//! `n·h`, never by accumulating `h`). A time `t` lies *on the grid* if
//! `|t − T_n| ≤ τ(t)` for the nearest `n`, with the landing tolerance
//! `τ(t) = 1e-9·h + 16·ε·|t| + min(2·ε·t₀, 1e-3·h)` (ε the machine epsilon; `t₀ ≥ 0`
//! the magnitude of the time the integrator's times are measured from, see below).
//! `advance_to(t_end)`
//!
//! 1. does nothing but set the time to `t_end` if `t_end − t ≤ τ(t_end)`;
//! 2. otherwise steps from grid point to grid point, starting from the grid point at
//!    `t` (if `t` is on the grid) or from `t` to the next grid point (if not);
//! 3. if `t_end` is on the grid, it stops at that grid point `T_m`; otherwise it takes
//!    a final shortened step from the last grid point before `t_end` to `t_end`;
//! 4. sets the time to `t_end` exactly.
//!
//! Hence every step and every right-hand-side evaluation depends only on the grid
//! index, not on where the communication points fall: for communication points on
//! the grid, any sequence of calls gives bit-identically the result of one long call.
//! An off-grid communication point costs one extra (shortened) step and does not
//! shift the grid. The right-hand side is never evaluated beyond `t_end`, except by
//! at most `τ(t_end)` when `t_end` is identified with a grid point that lies just beyond it.
//! The grid is anchored at `t = 0`, so a start time `t0` that is not a multiple of
//! `h` makes the first step shorter; restoring a snapshot recovers the grid position
//! from the snapshot's time alone. A step allocates nothing on the heap.
//!
//! A simulation runs the integrator in time relative to its start `t₀`
//! ([`crate::simulation`]), and its targets `t_abs − t₀` carry the rounding of the
//! absolute time `t_abs`, up to `ε·|t_abs|/2`, however small the relative time:
//! [`Rk4::set_time_origin`] puts `2·ε·|t₀|` into the tolerance, so that
//! communication points on the grid in absolute time stay on the integrator's (a
//! start at 1e7 s with 10 ms steps fell off it at every call). Where that rounding
//! exceeds a thousandth of a step (`t₀ ≳ 2e8 s` for `h = 0.1 ms`), the times cannot
//! locate the grid better than they are rounded and are taken as they come: the
//! term stops at `1e-3·h`, so the origin never draws a time to a grid point more
//! than a thousandth of a step away.

use super::tableau::{weighted_sum, RK4};
use super::{all_finite, Integrator, OdeSystem, Snapshot, SolverError, SolverStats, Vector};

/// Relative part `τ/h` of the landing tolerance `τ` (see the module documentation).
const LANDING_FRACTION: f64 = 1e-9;
/// Largest part `τ/h` of the landing tolerance that covers the origin's rounding.
const ORIGIN_FRACTION: f64 = 1e-3;
/// Bound of the grid index: 2⁵³, the end of the doubles' contiguous integers.
const MAX_INDEX: f64 = 9_007_199_254_740_992.0;

/// The landing tolerance `τ(t) = 1e-9·h + 16·ε·|t| + min(2·ε·t₀, 1e-3·h)` of the
/// grid of step `h` at `t`, times measured from an origin of magnitude `t₀ = origin`.
fn landing_tolerance(h: f64, t: f64, origin: f64) -> f64 {
    LANDING_FRACTION * h
        + 16.0 * f64::EPSILON * t.abs()
        + (2.0 * f64::EPSILON * origin).min(ORIGIN_FRACTION * h)
}

/// The index `n` of `t` on the grid of step `h` and whether `t` is on the grid
/// (within `τ(t)` of `n·h`); off the grid, `n` is the index of the grid point just
/// before `t`. Indices are integers below 2⁵³ in magnitude, where `n·h` and
/// `(n + 1)·h` are distinct doubles; beyond that the grid is refused.
fn locate(h: f64, t: f64, origin: f64) -> Result<(i64, bool), SolverError> {
    let s = t / h;
    if s.is_nan() || s.abs() >= MAX_INDEX {
        return Err(SolverError::GridTooLong { t, h });
    }
    let nearest = s.round();
    // Exact conversions: |s| < 2⁵³.
    if (t - nearest * h).abs() <= landing_tolerance(h, t, origin) {
        Ok((nearest as i64, true))
    } else {
        Ok((s.floor() as i64, false))
    }
}

/// Where a call from `(t, y)` to `t_end` runs on the grid of step `h`: the grid
/// indices of both ends and whether they are on the grid ([`locate`]), or `None`
/// if `t_end` is within the landing tolerance of `t` (the call only sets the time).
/// Refuses a target behind `t` or not finite, a non-finite `y` and a grid beyond
/// 2⁵³ steps (for [`Rk4`] and [`super::GuardedRk4`], whose calls walk the same grid;
/// `origin`: the magnitude `t₀` of the landing tolerance).
pub(super) fn grid_span<const N: usize>(
    h: f64,
    origin: f64,
    t: f64,
    y: &Vector<N>,
    t_end: f64,
) -> Result<Option<GridSpan>, SolverError> {
    if !(t_end >= t && t_end.is_finite()) {
        return Err(SolverError::TargetBehind { t, t_end });
    }
    if !all_finite(y) {
        return Err(SolverError::NonFinite { t });
    }
    if t_end - t <= landing_tolerance(h, t_end, origin) {
        return Ok(None);
    }
    let (start, start_on_grid) = locate(h, t, origin)?;
    let (end, end_on_grid) = locate(h, t_end, origin)?;
    Ok(Some(GridSpan {
        start,
        start_on_grid,
        end,
        end_on_grid,
    }))
}

/// The grid indices of a call's ends ([`grid_span`]).
pub(super) struct GridSpan {
    pub start: i64,
    pub start_on_grid: bool,
    pub end: i64,
    pub end_on_grid: bool,
}

impl GridSpan {
    /// The steps of the call from `t` to `t_end` on the grid of step `h`, in order,
    /// as `(t_step, t_next, lands)` (the landing rule of the module documentation):
    /// from the grid point at `t` (or from `t` itself, off the grid) from grid point
    /// to grid point, then a shortened step to an off-grid `t_end`; `lands` marks
    /// the step that ends the call at `t_end`. (`t_end` at or before the last grid
    /// point, possible only for negative times within `τ` of it, counts as landed.)
    #[inline(always)]
    pub fn steps(&self, h: f64, t: f64, t_end: f64) -> impl Iterator<Item = (f64, f64, bool)> {
        let (mut n, end, end_on_grid) = (self.start, self.end, self.end_on_grid);
        let mut t = if self.start_on_grid { n as f64 * h } else { t };
        let mut shortened_taken = false;
        std::iter::from_fn(move || {
            if n < end {
                let t_next = (n + 1) as f64 * h;
                let step = (t, t_next, n + 1 == end && end_on_grid);
                n += 1;
                t = t_next;
                Some(step)
            } else if !end_on_grid && !shortened_taken && t_end > t {
                shortened_taken = true;
                Some((t, t_end, true))
            } else {
                None
            }
        })
    }
}

/// Fixed-step classical RK4 on the grid of multiples of `h`.
#[derive(Clone, Debug)]
pub struct Rk4<const N: usize> {
    t: f64,
    y: Vector<N>,
    h: f64,
    /// Magnitude `t₀` of the time origin in the landing tolerance (0 unless set).
    origin: f64,
    /// Steps one `advance_to` may take.
    budget: u64,
    stats: SolverStats,
}

impl<const N: usize> Rk4<N> {
    /// Starts at `(t0, y0)` with step `h > 0`.
    ///
    /// # Panics
    /// If `h` is not positive and finite.
    pub fn new(t0: f64, y0: Vector<N>, h: f64) -> Self {
        assert!(
            h > 0.0 && h.is_finite(),
            "RK4 step must be positive and finite, got {h}"
        );
        Rk4 {
            t: t0,
            y: y0,
            h,
            origin: 0.0,
            budget: u64::MAX,
            stats: SolverStats::default(),
        }
    }

    /// Takes times measured from an origin `t0` (absolute): the landing tolerance
    /// covers their rounding at `|t0|` (see the module documentation).
    pub fn set_time_origin(&mut self, t0: f64) {
        self.origin = t0.abs();
    }

    /// One RK4 step from `(t, self.y)` to `t_next`. On a non-finite result the state
    /// is kept, the time set to `t` and the error returned.
    #[inline(always)]
    fn step<S: OdeSystem<N>>(
        &mut self,
        system: &S,
        t: f64,
        t_next: f64,
    ) -> Result<(), SolverError> {
        let h = t_next - t;
        let mut k = [Vector::<N>::zeros(); 4];
        // The four stages, unrolled so that each row of A is a constant.
        macro_rules! stage {
            ($i:literal) => {
                let y_stage = weighted_sum::<false, _, _>(&self.y, h, &RK4.a[$i], &k);
                // The last node is c = 1: evaluate at the grid time itself.
                let t_stage = if RK4.c[$i] == 1.0 {
                    t_next
                } else {
                    t + RK4.c[$i] * h
                };
                k[$i] = system.derivatives(t_stage, &y_stage);
            };
        }
        stage!(0);
        stage!(1);
        stage!(2);
        stage!(3);
        self.stats.rhs_calls = self.stats.rhs_calls.saturating_add(4);
        let y_new = weighted_sum::<false, _, _>(&self.y, h, &RK4.b, &k);
        if !all_finite(&y_new) {
            self.t = t;
            return Err(SolverError::NonFinite { t });
        }
        self.y = y_new;
        self.stats.steps = self.stats.steps.saturating_add(1);
        Ok(())
    }
}

impl<const N: usize> Rk4<N> {
    /// Counts one more step of this call, or stops at `t` if the budget is spent.
    fn spend(&mut self, taken: &mut u64, t: f64) -> Result<(), SolverError> {
        if *taken >= self.budget {
            if *taken > 0 {
                self.t = t;
            }
            return Err(SolverError::BudgetExhausted {
                t: self.t,
                steps: *taken,
            });
        }
        *taken += 1;
        Ok(())
    }
}

impl<const N: usize> Integrator<N> for Rk4<N> {
    fn time(&self) -> f64 {
        self.t
    }

    fn state(&self) -> &Vector<N> {
        &self.y
    }

    fn reset(&mut self, t0: f64, y0: Vector<N>) {
        self.t = t0;
        self.y = y0;
        self.stats = SolverStats::default();
    }

    /// Integrates to `t_end` by the landing rule of the module documentation.
    ///
    /// Errors: [`SolverError::TargetBehind`] if `t_end < t` or `t_end` is not finite
    /// (nothing changes); [`SolverError::GridTooLong`] if `t/h` or `t_end/h` is not
    /// below 2⁵³ (nothing changes); [`SolverError::NonFinite`] if the state is or
    /// becomes NaN or infinite (the integrator stays at the last finite state, at the
    /// start of the failing step); [`SolverError::BudgetExhausted`] when the step
    /// budget is spent (the integrator stays at the grid point reached).
    #[inline(always)]
    fn advance_to<S: OdeSystem<N>>(&mut self, system: &S, t_end: f64) -> Result<(), SolverError> {
        let Some(span) = grid_span(self.h, self.origin, self.t, &self.y, t_end)? else {
            self.t = t_end;
            return Ok(());
        };
        let mut taken = 0;
        for (t, t_next, _) in span.steps(self.h, self.t, t_end) {
            self.spend(&mut taken, t)?;
            self.step(system, t, t_next)?;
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
        Snapshot {
            t: self.t,
            y: self.y.into(),
            h: self.h,
            err_prev: 0.0,
            stats: self.stats,
        }
    }

    /// Continues from a snapshot of an [`Rk4`]: the grid position follows from `t`.
    fn restore(&mut self, s: &Snapshot<N>) {
        self.t = s.t;
        self.y = Vector::from(s.y);
        self.h = s.h;
        self.stats = s.stats;
    }
}
