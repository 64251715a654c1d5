//! fmi2DoStep and the status inquiries of an instance.
//!
//! Time: the instance keeps its own time `t` in a [`Clock`]. fmi2DoStep accepts a
//! `currentCommunicationPoint` within [`TIME_RTOL`](crate::time::TIME_RTOL)·max(|t|,
//! |tc|) + [`TIME_ATOL`] of `t` and then continues from `t` itself, so that host
//! round-off (0.009999999999999998 for 0.01) does not drift the simulation. The step
//! ends at `t + h`, or on the stop time if it ends within rounding of it
//! (`TIME_ATOL + 1e-9·h + 8ε·|t|`, judged by the step, not by |t|). The clock sums the step
//! sizes without intermediate rounding, so ten steps of 0.001 end at the same double
//! as one step of 0.01, and outputs at common communication points of different
//! step sizes are evaluated at bit-identical times.
//!
//! A step whose end `t + h` rounds to `t` (the time would not advance) or overflows
//! the doubles is refused.
//! A model that stops early ([`StepResult::Discard`], e.g. its budget of integrator
//! steps is spent) makes fmi2DoStep return fmi2Discard: the instance stays at the
//! time reached (fmi2LastSuccessfulTime, with its outputs) in the state stepFailed,
//! from which fmi2SetFMUstate, fmi2Reset or fmi2Terminate continue. A failed step
//! ([`StepResult::Error`], or one ending with a non-finite output) is rolled back to
//! the last communication point and puts the instance in the state error.

use std::mem::MaybeUninit;

use crate::abi::{
    fmi2Boolean, fmi2DoStepStatus, fmi2False, fmi2LastSuccessfulTime, fmi2OK, fmi2PendingStatus,
    fmi2Real, fmi2StatusKind, fmi2Terminated,
};
use crate::boundary::{Outcome, Refusal};
use crate::compact::Compact;
use crate::instance::Instance;
use crate::logger::{Category, Logger};
use crate::model::{Fmi2Model, StepResult};
use crate::time::{same_time, Clock, TIME_ATOL};

impl<M: Fmi2Model> Instance<M> {
    /// The end of a step of `h` from the instance's time `now`: snapped to the stop
    /// time within rounding, refused past it or when it does not advance the time.
    fn step_end(&self, now: f64, h: f64) -> Result<Clock, Refusal> {
        let mut next = self.clock.after(h);
        if !next.now().is_finite() {
            return Err(beyond_doubles(now, h));
        }
        if let Some(stop) = self.stop_time {
            // A step ending within rounding (a few ulps, or 1e-9 of the step) of the stop
            // time ends on it; the communication-point tolerance, relative to |t|, would
            // stretch a 10 ms step to a stop time 100 s away at t = 1e12.
            let end = next.now();
            let snap = TIME_ATOL + 1e-9 * h + 8.0 * f64::EPSILON * stop.abs().max(end.abs());
            if (end - stop).abs() <= snap {
                next = Clock::at(stop);
            } else if next.now() > stop {
                return Err(past_stop(now, h, next.now(), stop));
            }
        }
        // Checked after the stop time is applied: a step that ends at the stop time
        // must still end after its start.
        if next.now() <= now {
            return Err(no_advance(now, h, next.now()));
        }
        Ok(next)
    }

    /// fmi2DoStep from `t_c` over `h`.
    pub fn do_step(&mut self, t_c: f64, h: f64) -> Outcome {
        if !(h.is_finite() && h > 0.0) {
            return Err(bad_step_size(h));
        }
        let now = self.clock.now();
        if !same_time(t_c, now) {
            return Err(other_time(t_c, now));
        }
        let next = self.step_end(now, h)?;
        let target = next.now();
        let Some(running) = self.model.as_mut() else {
            return Err(Refusal::error("no simulation (initialization did not end)"));
        };
        running.keep_rollback_point();
        let model = running.model_mut();
        model.set_inputs(&self.values);
        let result = model.do_step(now, target);
        let reached = match &result {
            StepResult::Done => target,
            StepResult::Discard { reached, .. } => *reached,
            StepResult::Error(e) => {
                running.roll_back();
                return Err(integration_failed(now, target, e));
            }
        };
        // The results evaluated here are kept for fmi2GetReal.
        if let Err(bad) = running.check() {
            running.roll_back();
            return Err(non_finite_result(now, target, bad.why()));
        }
        if self.logger.is_enabled(Category::Events) {
            let statistics = running.model().step_statistics(running.rollback_point());
            log_step(&self.logger, now, reached, statistics);
        }
        if let StepResult::Discard { reason, .. } = result {
            if reached > now {
                self.clock = Clock::at(reached);
            }
            // The instance stays at the later of its time and the model's (an
            // integrator may sit on a grid point just before the instance's time).
            // (`now` when they are equal: `max` may pick +0 over the instance's −0.)
            self.last_successful_time = if reached > now { reached } else { now };
            return Err(ended_early(now, target, self.last_successful_time, &reason));
        }
        self.clock = next;
        self.last_successful_time = target;
        Ok(fmi2OK)
    }

    /// fmi2GetXxxStatus for a kind this FMU cannot answer: fmi2Discard.
    fn no_status(&self, kind: fmi2StatusKind) -> Refusal {
        let what = if kind == fmi2DoStepStatus || kind == fmi2PendingStatus {
            "is only available after fmi2DoStep returned fmi2Pending, and this FMU does not \
             run asynchronous steps"
        } else if kind == fmi2LastSuccessfulTime {
            "is a Real status (use fmi2GetRealStatus)"
        } else if kind == fmi2Terminated {
            "is a Boolean status (use fmi2GetBooleanStatus)"
        } else {
            "is not a status kind of FMI 2.0"
        };
        Refusal::discard(format!("status kind {kind} {what}"))
    }

    pub fn get_status(&self, kind: fmi2StatusKind) -> Outcome {
        Err(self.no_status(kind))
    }

    pub fn get_real_status(
        &self,
        kind: fmi2StatusKind,
        value: &mut MaybeUninit<fmi2Real>,
    ) -> Outcome {
        if kind != fmi2LastSuccessfulTime {
            return Err(self.no_status(kind));
        }
        value.write(self.last_successful_time);
        Ok(fmi2OK)
    }

    pub fn get_integer_status(&self, kind: fmi2StatusKind) -> Outcome {
        Err(self.no_status(kind))
    }

    /// fmi2Terminated: the FMU never asks the master to end the simulation.
    pub fn get_boolean_status(
        &self,
        kind: fmi2StatusKind,
        value: &mut MaybeUninit<fmi2Boolean>,
    ) -> Outcome {
        if kind != fmi2Terminated {
            return Err(self.no_status(kind));
        }
        value.write(fmi2False);
        Ok(fmi2OK)
    }

    pub fn get_string_status(&self, kind: fmi2StatusKind) -> Outcome {
        Err(self.no_status(kind))
    }
}

// The messages of refused and failed steps and of the step log are built out of line
// (`#[cold]`): the path of an accepted step then holds none of their formatting code
// (`docs/DECISIONS.md`, "What the FMI overhead at 1 ms steps is").

/// A communication step size that is not finite and positive.
#[cold]
#[inline(never)]
fn bad_step_size(h: f64) -> Refusal {
    Refusal::error(format!(
        "communicationStepSize = {} must be finite and > 0",
        Compact(h)
    ))
}

/// A communication point other than the instance's time `now`.
#[cold]
#[inline(never)]
fn other_time(t_c: f64, now: f64) -> Refusal {
    Refusal::error(format!(
        "currentCommunicationPoint = {} differs from the instance's time {}",
        Compact(t_c),
        Compact(now)
    ))
}

/// A step from `now` by `h` ending at `end`, past the stop time.
#[cold]
#[inline(never)]
fn past_stop(now: f64, h: f64, end: f64, stop: f64) -> Refusal {
    Refusal::error(format!(
        "the step from {} by {} ends at {}, after the stop time {}",
        Compact(now),
        Compact(h),
        Compact(end),
        Compact(stop)
    ))
}

/// A step from `now` by `h` whose end `end` does not advance the time.
#[cold]
#[inline(never)]
fn no_advance(now: f64, h: f64, end: f64) -> Refusal {
    Refusal::error(format!(
        "communicationStepSize = {} does not advance the time t = {} s in double \
         precision (the step would end at {})",
        Compact(h),
        Compact(now),
        Compact(end)
    ))
}

/// A step from `now` by `h` whose end overflows the doubles.
#[cold]
#[inline(never)]
fn beyond_doubles(now: f64, h: f64) -> Refusal {
    Refusal::error(format!(
        "communicationStepSize = {} from t = {} s would end beyond the largest double",
        Compact(h),
        Compact(now)
    ))
}

/// The model's step from `now` to `target` failed with `error` (rolled back).
#[cold]
#[inline(never)]
fn integration_failed(now: f64, target: f64, error: &str) -> Refusal {
    Refusal::failure(format!(
        "the integration from t = {} to {} failed: {error}; the instance keeps the \
         state at t = {}",
        Compact(now),
        Compact(target),
        Compact(now)
    ))
}

/// The step from `now` to `target` gave a non-finite result, as `why` says (rolled
/// back).
#[cold]
#[inline(never)]
fn non_finite_result(now: f64, target: f64, why: String) -> Refusal {
    Refusal::failure(format!(
        "the step from t = {} to {} gives a non-finite result ({why}); the instance \
         keeps the state at t = {}",
        Compact(now),
        Compact(target),
        Compact(now)
    ))
}

/// The step from `now` to `target` ended early at `stays` (the instance's
/// fmi2LastSuccessfulTime) for `reason`.
#[cold]
#[inline(never)]
fn ended_early(now: f64, target: f64, stays: f64, reason: &str) -> Refusal {
    Refusal::step_discarded(format!(
        "the step from t = {} to {} ended early: {reason}; the instance stays at \
         fmi2LastSuccessfulTime = {} s",
        Compact(now),
        Compact(target),
        Compact(stays)
    ))
}

/// Logs a step from `now` that reached `reached`, with the model's statistics of
/// the step if it has any (category logEvents).
#[cold]
#[inline(never)]
fn log_step(logger: &Logger, now: f64, reached: f64, statistics: Option<String>) {
    let statistics = statistics.map_or(String::new(), |s| format!(": {s}"));
    let message = format!(
        "fmi2DoStep: t = {} -> {}{statistics}",
        Compact(now),
        Compact(reached)
    );
    logger.log(fmi2OK, Category::Events, &message);
}
