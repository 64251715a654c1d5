//! Explicit Runge–Kutta integrators for `ẏ = f(t, y)`, `y ∈ ℝᴺ`.
//!
//! The solver knows nothing of gears or of FMI: it reaches the model only through
//! [`OdeSystem::derivatives`]. State vectors are nalgebra static vectors
//! (`SVector<f64, N>`), so a step allocates nothing on the heap.
//!
//! Three integrators share the [`Integrator`] interface:
//! - [`Rk4`]: classical fourth-order Runge–Kutta with a fixed step `h`;
//! - [`DormandPrince`]: the embedded Dormand–Prince 5(4) pair with step-size control
//!   and dense output (the default in the FMU);
//! - [`GuardedRk4`]: RK4's steps where the system is smooth and RK4's own error
//!   estimate is within the tolerances, Dormand–Prince over the other steps.
//!
//! Both advance *exactly* to a requested `t_end` (the last step is shortened, never
//! overshoots), can be snapshotted and restored as plain data, and count steps,
//! rejected steps and right-hand-side calls.
//!
//! Every loop is bounded: steps are counted in integers, and each `advance_to` takes
//! at most the *step budget* of trial steps (accepted plus rejected; unlimited, i.e.
//! `u64::MAX`, unless [`Integrator::set_step_budget`] set it). When the budget is
//! spent before `t_end`, the integrator stays at the last step it completed and
//! returns [`SolverError::BudgetExhausted`] with that time.

pub mod avx;
pub mod controller;
mod dopri5;
mod guarded;
mod rk4;
pub mod tableau;

pub use dopri5::{DormandPrince, Tolerances};
pub use guarded::GuardedRk4;
pub use rk4::Rk4;

use nalgebra::SVector;

use fmi2_export::compact::Compact;

/// A state or derivative vector of dimension `N`.
pub type Vector<const N: usize> = SVector<f64, N>;

/// A first-order ODE system `ẏ = f(t, y)` of dimension `N`.
pub trait OdeSystem<const N: usize> {
    /// The derivative `f(t, y)`.
    fn derivatives(&self, t: f64, y: &Vector<N>) -> Vector<N>;

    /// The derivative at the target of an `advance_to` call, `t` being that target
    /// and `y` the new state of a trial step that lands on it: the adaptive
    /// integrator's last stage (first same as last) of every trial step that ends a
    /// call. By default [`OdeSystem::derivatives`]; a system may keep by-products of
    /// this evaluation (the gear model keeps its outputs, so that reading them after
    /// a step costs no second evaluation).
    fn derivatives_at_target(&self, t: f64, y: &Vector<N>) -> Vector<N> {
        self.derivatives(t, y)
    }

    /// The factor `s ∈ (0, 1]` on the adaptive integrator's tolerances at `y`: a step
    /// from `y` to `y_new` is judged against `min(s(y), s(y_new))` times the
    /// tolerances. By default 1. A system whose right-hand side has kinks asks for
    /// tighter tolerances near them, where a step's error estimate is least
    /// reliable (the gear model near its backlash edges).
    #[inline(always)]
    fn tolerance_scale(&self, _y: &Vector<N>) -> f64 {
        1.0
    }
}

/// Whether every component is finite: `0·x` is `±0` for a finite `x` and NaN
/// otherwise, and a NaN survives the sum (no early exit, no branch per component).
#[inline(always)]
pub(crate) fn all_finite<const N: usize>(v: &Vector<N>) -> bool {
    v.iter().fold(0.0, |sum, x| sum + 0.0 * x) == 0.0
}

/// Work counters of an integrator since its last reset.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SolverStats {
    /// Accepted steps.
    pub steps: u64,
    /// Rejected steps (adaptive solver only).
    pub rejected: u64,
    /// Calls of [`OdeSystem::derivatives`].
    pub rhs_calls: u64,
}

impl SolverStats {
    /// Adds the work an integrator did between its counters `before` and `after`;
    /// returns its trial steps (accepted and rejected).
    pub(crate) fn add_work_since(&mut self, before: &SolverStats, after: &SolverStats) -> u64 {
        let steps = after.steps - before.steps;
        let rejected = after.rejected - before.rejected;
        self.steps = self.steps.saturating_add(steps);
        self.rejected = self.rejected.saturating_add(rejected);
        self.rhs_calls = self
            .rhs_calls
            .saturating_add(after.rhs_calls - before.rhs_calls);
        steps + rejected
    }
}

/// Why an integration could not reach its target time.
#[derive(Clone, Debug, PartialEq)]
pub enum SolverError {
    /// The state or its derivative became NaN or infinite at time `t`.
    NonFinite { t: f64 },
    /// The step-size controller asked for a step smaller than the round-off limit.
    StepTooSmall { t: f64, h: f64 },
    /// `advance_to` was asked to go backwards.
    TargetBehind { t: f64, t_end: f64 },
    /// The step budget of one `advance_to` call was spent at time `t`, before its
    /// target; the integrator stays at `t`.
    BudgetExhausted { t: f64, steps: u64 },
    /// RK4's grid index `t/h` is beyond 2⁵³, where consecutive grid points are no
    /// longer distinct doubles.
    GridTooLong { t: f64, h: f64 },
}

impl std::fmt::Display for SolverError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            SolverError::NonFinite { t } => {
                write!(
                    f,
                    "the state became NaN or infinite at t = {} s",
                    Compact(t)
                )
            }
            SolverError::StepTooSmall { t, h } => {
                write!(f, "step size {h:e} s too small at t = {} s", Compact(t))
            }
            SolverError::TargetBehind { t, t_end } => write!(
                f,
                "cannot integrate backwards from t = {} s to {} s",
                Compact(t),
                Compact(t_end)
            ),
            SolverError::BudgetExhausted { t, steps } => write!(
                f,
                "the budget of {steps} integrator steps per call was spent at t = {} s",
                Compact(t)
            ),
            SolverError::GridTooLong { t, h } => write!(
                f,
                "t = {} s is more than 2^53 RK4 steps of {} s from the start",
                Compact(t),
                Compact(h)
            ),
        }
    }
}

impl std::error::Error for SolverError {}

/// The complete, plain-data state of an integrator: restoring it continues the
/// integration bit-identically.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Snapshot<const N: usize> {
    /// Current time.
    pub t: f64,
    /// Current state.
    pub y: [f64; N],
    /// Step size the integrator will try next (RK4: its fixed step).
    pub h: f64,
    /// Memory of the step-size controller: the scaled error norm of the last accepted
    /// step (adaptive solver; `0` for RK4).
    pub err_prev: f64,
    /// Work counters.
    pub stats: SolverStats,
}

/// The interface both integrators implement.
pub trait Integrator<const N: usize> {
    /// Current time.
    fn time(&self) -> f64;
    /// Current state.
    fn state(&self) -> &Vector<N>;
    /// Start again from `(t0, y0)`, clearing the counters.
    fn reset(&mut self, t0: f64, y0: Vector<N>);
    /// Limits every later `advance_to` to `max_steps` trial steps (see the module
    /// documentation).
    fn set_step_budget(&mut self, max_steps: u64);
    /// Integrate from the current time exactly to `t_end` (no overshoot).
    fn advance_to<S: OdeSystem<N>>(&mut self, system: &S, t_end: f64) -> Result<(), SolverError>;
    /// Work counters since the last reset.
    fn stats(&self) -> SolverStats;
    /// Everything needed to continue later from this point.
    fn snapshot(&self) -> Snapshot<N>;
    /// Continue from a snapshot taken by [`Integrator::snapshot`].
    fn restore(&mut self, snapshot: &Snapshot<N>);
}
