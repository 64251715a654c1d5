//! Largest Lyapunov exponent by Benettin's two-trajectory renormalisation.
//!
//! # Method
//!
//! A fiducial trajectory `y(t)` and a perturbed trajectory `ỹ(t)` are integrated side
//! by side from `ỹ(t₀) = y(t₀) + δ₀`, where `δ₀` has size `d₀` in the chosen metric.
//! The distance is measured on a chosen subset `C` of the state components, each
//! divided by its own scale `sᵢ` (so that angles and velocities of very different
//! magnitude weigh alike):
//!
//! ```text
//! d(y, ỹ) = sqrt( Σ_{i ∈ C} ((ỹᵢ − yᵢ) / sᵢ)² )
//! ```
//!
//! Every renormalisation interval `τ_r` the distance `d_k` is measured and the whole
//! difference vector is rescaled back to length `d₀` along its current direction,
//! `ỹ ← y + (d₀ / d_k)(ỹ − y)`, so that the separation always stays in the linear
//! régime and never saturates at the attractor size. After a transient `t_trans`
//! (during which the renormalisation already runs, so that `δ` aligns with the most
//! expanding direction, but nothing is recorded), the estimate over `K` intervals is
//!
//! ```text
//! λ₁ ≈ (1 / (K τ_r)) Σ_{k=1..K} ln(d_k / d₀).
//! ```
//!
//! For maps (e.g. a Poincaré map) the same scheme with one iterate as the interval
//! gives λ per iterate: [`largest_lyapunov_map`]. [`largest_lyapunov_tracked`] tells its
//! step closure which trajectory it advances, so that the fiducial can be recorded
//! in the same pass.
//!
//! # Why two trajectories rather than the variational equations
//!
//! The backlash force of a gear mesh is piecewise linear in the relative
//! displacement: its Jacobian jumps at the edges of the gap. The variational
//! equations `δ̇ = J(t, y) δ` are then not enough: at every contact transition
//! (entering or leaving the gap, or crossing into back-side contact) the perturbation
//! must be corrected by a saltation (jump) matrix that depends on the event surface
//! and on the vector fields on both sides, which in turn requires locating every
//! event accurately. The two-trajectory method needs only the right-hand side `f` that
//! the integrator already uses, and it is robust to the non-smoothness: the two
//! trajectories cross the gap edges at slightly different times and the finite
//! difference captures the jump automatically. The only requirement is that `d₀` be
//! small compared with the attractor (and the gap) so that the separation stays
//! linear over one interval, yet far above the round-off and integration-error level
//! of the state components in the metric; `d₀ ≈ 1e-8` in scaled units, with a relative
//! integrator tolerance well below that, is a sound default. A neutral direction
//! (a phase, a conserved momentum) needs care: the renormalisation rescales the
//! whole difference by `d₀ / d_k`, so where the rest decays (`d_k < d₀`) any
//! difference along it, even round-off, grows by that factor every interval until
//! it dominates and the estimate reads 0. A caller holds such coordinates equal on
//! both trajectories, as [`largest_lyapunov_tracked`]'s closure can (the gear
//! sweeps: the carrier's angle and the rigid-body invariants).
//!
//! The estimate converges like `1/(K τ_r)`; the standard error reported assumes
//! independent intervals and is therefore only indicative.

use crate::solver::{Integrator, OdeSystem, SolverError, Vector};

/// Which state components enter the distance, and with which scale each.
#[derive(Clone, Debug, PartialEq)]
pub struct DistanceMetric {
    /// Indices of the measured components (must be `< N`).
    pub components: Vec<usize>,
    /// Scale of each measured component (same length as `components`, each `> 0`).
    pub scales: Vec<f64>,
}

impl DistanceMetric {
    /// Every component of an `n`-dimensional state with unit scale.
    pub fn all(n: usize) -> Self {
        DistanceMetric {
            components: (0..n).collect(),
            scales: vec![1.0; n],
        }
    }

    /// The chosen components with the given scales.
    ///
    /// # Panics
    /// If the lengths differ, the list is empty, or a scale is not positive and finite.
    pub fn new(components: Vec<usize>, scales: Vec<f64>) -> Self {
        assert_eq!(components.len(), scales.len(), "one scale per component");
        assert!(!components.is_empty(), "at least one component");
        assert!(
            scales.iter().all(|s| s.is_finite() && *s > 0.0),
            "scales must be positive and finite"
        );
        DistanceMetric { components, scales }
    }

    /// Scaled distance between two states.
    pub fn distance<const N: usize>(&self, a: &Vector<N>, b: &Vector<N>) -> f64 {
        self.components
            .iter()
            .zip(&self.scales)
            .map(|(&i, &s)| ((b[i] - a[i]) / s).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// An initial perturbation of scaled length `d0` in a fixed generic direction: the
    /// `k`-th measured component weighted `(−1)ᵏ (1 + k/2)` (times its scale), then
    /// the whole scaled to `d0`. Equal weights would start a system of identical
    /// subsystems (the gear's three planets, with equal equations and equal states)
    /// inside their symmetric subspace, which it never leaves: the estimate would be
    /// that subspace's exponent, blind to a mode that breaks the symmetry. Unequal
    /// weights give the perturbation a part along every such mode.
    pub fn initial_perturbation<const N: usize>(&self, d0: f64) -> Vector<N> {
        let weight = |k: usize| {
            if k.is_multiple_of(2) {
                1.0 + 0.5 * k as f64
            } else {
                -(1.0 + 0.5 * k as f64)
            }
        };
        let norm = (0..self.components.len())
            .map(|k| weight(k).powi(2))
            .sum::<f64>()
            .sqrt();
        let mut delta = Vector::<N>::zeros();
        for (k, (&i, &s)) in self.components.iter().zip(&self.scales).enumerate() {
            delta[i] = d0 * weight(k) / norm * s;
        }
        delta
    }
}

/// Settings of a continuous-time Lyapunov run.
#[derive(Clone, Debug, PartialEq)]
pub struct LyapunovParams {
    /// Scaled initial (and renormalised) separation `d₀`.
    pub d0: f64,
    /// Renormalisation interval `τ_r` (time units of the system).
    pub renorm_interval: f64,
    /// Transient time before the averaging starts (renormalising, not recording).
    pub transient: f64,
    /// Averaging time after the transient (rounded up to whole intervals).
    pub duration: f64,
    /// The distance metric.
    pub metric: DistanceMetric,
}

/// Result of a Lyapunov run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LyapunovEstimate {
    /// The largest Lyapunov exponent (per time unit for flows, per iterate for maps).
    pub exponent: f64,
    /// Standard error of the exponent by batch means: the intervals in
    /// [`BATCHES`] consecutive batches, the spread of the batch means
    /// (`sqrt(Σ (m_j − m̄)² / (B (B − 1)))`), which allows for the correlation of
    /// consecutive intervals that the spread of single intervals does not; with
    /// fewer than `2B` intervals, each interval is a batch.
    pub std_error: f64,
    /// Number of averaged renormalisation intervals.
    pub intervals: usize,
}

/// Why a Lyapunov run failed.
#[derive(Clone, Debug, PartialEq)]
pub enum LyapunovError<E> {
    /// The integrator (or step closure) failed.
    Step(E),
    /// The two trajectories coincided exactly (distance 0) or separated to a
    /// non-finite distance at time `t`; ln(d/d0) is undefined.
    Degenerate { t: f64, distance: f64 },
    /// Invalid settings.
    InvalidParams(&'static str),
}

impl<E: std::fmt::Display> std::fmt::Display for LyapunovError<E> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LyapunovError::Step(e) => write!(f, "integration failed: {e}"),
            LyapunovError::Degenerate { t, distance } => {
                write!(f, "degenerate separation {distance} at t = {t}")
            }
            LyapunovError::InvalidParams(m) => write!(f, "invalid Lyapunov settings: {m}"),
        }
    }
}

impl<E: std::fmt::Debug + std::fmt::Display> std::error::Error for LyapunovError<E> {}

/// Batches of the standard error ([`LyapunovEstimate::std_error`]).
pub const BATCHES: usize = 10;

/// The values ln(d/d0) of the averaged intervals.
#[derive(Default)]
struct Accumulator {
    values: Vec<f64>,
}

impl Accumulator {
    fn push(&mut self, v: f64) {
        self.values.push(v);
    }

    fn finish(&self, unit: f64) -> LyapunovEstimate {
        let n = self.values.len();
        let mean = self.values.iter().sum::<f64>() / n.max(1) as f64;
        let batches = if n >= 2 * BATCHES { BATCHES } else { n };
        // Batch j holds the intervals [j n / B, (j + 1) n / B).
        let batch_means: Vec<f64> = (0..batches)
            .map(|j| {
                let batch = &self.values[j * n / batches..(j + 1) * n / batches];
                batch.iter().sum::<f64>() / batch.len() as f64
            })
            .collect();
        let std_error = if batches > 1 {
            let b = batches as f64;
            let spread: f64 = batch_means.iter().map(|m| (m - mean).powi(2)).sum();
            (spread / (b * (b - 1.0))).sqrt()
        } else {
            0.0
        };
        LyapunovEstimate {
            exponent: mean / unit,
            std_error: std_error / unit,
            intervals: n,
        }
    }
}

fn check_params(p: &LyapunovParams) -> Result<(usize, usize), &'static str> {
    if !(p.d0.is_finite() && p.d0 > 0.0) {
        return Err("d0 must be positive");
    }
    if !(p.renorm_interval.is_finite() && p.renorm_interval > 0.0) {
        return Err("renorm_interval must be positive");
    }
    if !(p.transient.is_finite() && p.transient >= 0.0) {
        return Err("transient must be non-negative");
    }
    if !(p.duration.is_finite() && p.duration > 0.0) {
        return Err("duration must be positive");
    }
    if p.metric.components.is_empty() || p.metric.components.len() != p.metric.scales.len() {
        return Err("metric needs one scale per component");
    }
    let transient = (p.transient / p.renorm_interval).ceil() as usize;
    let recorded = ((p.duration / p.renorm_interval).ceil() as usize).max(1);
    Ok((transient, recorded))
}

/// The shared renormalisation loop. `advance(k)` moves both trajectories to the end
/// of interval `k` and returns them; `set_perturbed` restarts the perturbed one.
fn benettin<const N: usize, E>(
    t0: f64,
    y0: &Vector<N>,
    params: &LyapunovParams,
    mut advance: impl FnMut(f64) -> Result<(Vector<N>, Vector<N>), E>,
    mut set_perturbed: impl FnMut(f64, Vector<N>),
) -> Result<LyapunovEstimate, LyapunovError<E>> {
    let (n_transient, n_recorded) = check_params(params).map_err(LyapunovError::InvalidParams)?;
    if params.metric.components.iter().any(|&i| i >= N) {
        return Err(LyapunovError::InvalidParams(
            "metric component out of range",
        ));
    }
    let metric = &params.metric;
    let d0 = params.d0;
    set_perturbed(t0, y0 + metric.initial_perturbation::<N>(d0));
    let mut acc = Accumulator::default();
    for k in 1..=(n_transient + n_recorded) {
        let t = t0 + k as f64 * params.renorm_interval;
        let (y, y_p) = advance(t).map_err(LyapunovError::Step)?;
        let d = metric.distance(&y, &y_p);
        if !(d.is_finite() && d > 0.0) {
            return Err(LyapunovError::Degenerate { t, distance: d });
        }
        if k > n_transient {
            acc.push((d / d0).ln());
        }
        set_perturbed(t, y + (y_p - y) * (d0 / d));
    }
    Ok(acc.finish(params.renorm_interval))
}

/// Largest Lyapunov exponent of `system` with two integrators of any kind.
///
/// The fiducial trajectory starts from `fiducial`'s current time and state; `perturbed`
/// is reset (via [`Integrator::reset`]) to the fiducial plus `δ₀` and again at every
/// renormalisation. Both should be configured alike (same step or tolerances). On
/// return `fiducial` sits at the end of the run.
pub fn largest_lyapunov<const N: usize, S, I>(
    system: &S,
    fiducial: &mut I,
    perturbed: &mut I,
    params: &LyapunovParams,
) -> Result<LyapunovEstimate, LyapunovError<SolverError>>
where
    S: OdeSystem<N>,
    I: Integrator<N>,
{
    let t0 = fiducial.time();
    let y0 = *fiducial.state();
    let perturbed = std::cell::RefCell::new(perturbed);
    benettin(
        t0,
        &y0,
        params,
        |t| {
            fiducial.advance_to(system, t)?;
            let mut p = perturbed.borrow_mut();
            p.advance_to(system, t)?;
            Ok((*fiducial.state(), *p.state()))
        },
        |t, y| perturbed.borrow_mut().reset(t, y),
    )
}

/// Largest Lyapunov exponent with a stateless step closure
/// `step(&mut y, t_from, t_to)` that advances a state from `t_from` to `t_to`
/// (e.g. a fixed-step scheme or a wrapper around a fresh integrator).
pub fn largest_lyapunov_with<const N: usize, E, F>(
    mut step: F,
    t0: f64,
    y0: Vector<N>,
    params: &LyapunovParams,
) -> Result<LyapunovEstimate, LyapunovError<E>>
where
    F: FnMut(&mut Vector<N>, f64, f64) -> Result<(), E>,
{
    largest_lyapunov_tracked(|y, t_from, t_to, _| step(y, t_from, t_to), t0, y0, params)
}

/// Which of the two trajectories a step closure of [`largest_lyapunov_tracked`] advances.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Trajectory {
    /// The reference trajectory, continuous from `y0`.
    Fiducial,
    /// The perturbed trajectory, restarted at every renormalisation.
    Perturbed,
}

/// [`largest_lyapunov_with`] whose step closure `step(&mut y, t_from, t_to, which)` is
/// also told which trajectory it advances. In every renormalisation interval the
/// fiducial is advanced first, then the perturbed one, both from the same `t_from`;
/// the fiducial states the closure sees form one continuous trajectory, so it can
/// record that trajectory while the exponent is estimated, or treat the perturbed
/// state differently (e.g. project it onto an invariant of the fiducial).
pub fn largest_lyapunov_tracked<const N: usize, E, F>(
    mut step: F,
    t0: f64,
    y0: Vector<N>,
    params: &LyapunovParams,
) -> Result<LyapunovEstimate, LyapunovError<E>>
where
    F: FnMut(&mut Vector<N>, f64, f64, Trajectory) -> Result<(), E>,
{
    let state = std::cell::RefCell::new((t0, y0, y0));
    benettin(
        t0,
        &y0,
        params,
        |t| {
            let mut s = state.borrow_mut();
            let (t_prev, mut y, mut y_p) = *s;
            step(&mut y, t_prev, t, Trajectory::Fiducial)?;
            step(&mut y_p, t_prev, t, Trajectory::Perturbed)?;
            *s = (t, y, y_p);
            Ok((y, y_p))
        },
        |_, y_p| state.borrow_mut().2 = y_p,
    )
}

/// Settings of a discrete-map Lyapunov run (renormalised after every iterate).
#[derive(Clone, Debug, PartialEq)]
pub struct MapLyapunovParams {
    /// Scaled initial (and renormalised) separation `d₀`.
    pub d0: f64,
    /// Iterates discarded before averaging (renormalising, not recording).
    pub transient: usize,
    /// Averaged iterates.
    pub iterations: usize,
    /// The distance metric.
    pub metric: DistanceMetric,
}

/// Largest Lyapunov exponent (per iterate) of the map `y ↦ map(y)` by the same
/// two-trajectory renormalisation, renormalising after every iterate.
pub fn largest_lyapunov_map<const N: usize, F>(
    mut map: F,
    y0: Vector<N>,
    params: &MapLyapunovParams,
) -> Result<LyapunovEstimate, LyapunovError<std::convert::Infallible>>
where
    F: FnMut(&Vector<N>) -> Vector<N>,
{
    if params.iterations == 0 {
        return Err(LyapunovError::InvalidParams("iterations must be positive"));
    }
    let continuous = LyapunovParams {
        d0: params.d0,
        renorm_interval: 1.0,
        transient: params.transient as f64,
        duration: params.iterations as f64,
        metric: params.metric.clone(),
    };
    largest_lyapunov_with(
        |y: &mut Vector<N>, _, _| {
            *y = map(y);
            Ok(())
        },
        0.0,
        y0,
        &continuous,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaled_distance_uses_only_chosen_components() {
        let m = DistanceMetric::new(vec![0, 2], vec![2.0, 0.5]);
        let a = Vector::<3>::new(0.0, 0.0, 0.0);
        let b = Vector::<3>::new(2.0, 100.0, 0.5);
        assert!((m.distance(&a, &b) - 2f64.sqrt()).abs() < 1e-15);
        let d = m.initial_perturbation::<3>(1e-6);
        assert_eq!(d[1], 0.0);
        assert!((m.distance(&a, &d) - 1e-6).abs() < 1e-20);
    }

    #[test]
    fn a_symmetric_start_does_not_hide_an_antisymmetric_mode() {
        // Two identical coupled subsystems, ẋ1 = a x1 + b x2, ẋ2 = b x1 + a x2: the
        // symmetric mode x1 = x2 has the exponent a + b = −3 and keeps x1 = x2 for
        // ever, the antisymmetric one a − b = +1 is the largest. Started on the
        // symmetric subspace (y0 = (1, 1)), the estimate must be +1.
        let (a, b) = (-1.0, -2.0);
        let params = LyapunovParams {
            d0: 1e-6,
            renorm_interval: 0.5,
            transient: 5.0,
            duration: 20.0,
            metric: DistanceMetric::all(2),
        };
        let flow = |y: Vector<2>, t: f64| {
            // The exact flow over t: the modes (1, 1) and (1, −1).
            let (s, d) = (0.5 * (y[0] + y[1]), 0.5 * (y[0] - y[1]));
            let (s, d) = (s * ((a + b) * t).exp(), d * ((a - b) * t).exp());
            Vector::<2>::new(s + d, s - d)
        };
        let start = Vector::<2>::new(1.0, 1.0);
        let (fiducial, perturbed) = (std::cell::Cell::new(start), std::cell::Cell::new(start));
        let now = std::cell::Cell::new(0.0);
        let estimate = benettin(
            0.0,
            &start,
            &params,
            |t| {
                let dt = t - now.replace(t);
                fiducial.set(flow(fiducial.get(), dt));
                perturbed.set(flow(perturbed.get(), dt));
                Ok::<_, ()>((fiducial.get(), perturbed.get()))
            },
            |_, y| perturbed.set(y),
        )
        .unwrap();
        assert!((estimate.exponent - (a - b)).abs() < 1e-9, "{estimate:?}");
    }

    #[test]
    fn pure_exponential_growth_is_exact() {
        // ẏ = 0.7 y: ln(d/d0) = 0.7 τ_r in every interval.
        let params = LyapunovParams {
            d0: 1e-6,
            renorm_interval: 0.5,
            transient: 1.0,
            duration: 3.0,
            metric: DistanceMetric::all(1),
        };
        let est = largest_lyapunov_with(
            |y: &mut Vector<1>, t0, t1| {
                y[0] *= (0.7 * (t1 - t0)).exp();
                Ok::<(), ()>(())
            },
            0.0,
            Vector::<1>::new(1.0),
            &params,
        )
        .unwrap();
        assert!((est.exponent - 0.7).abs() < 1e-6, "{est:?}");
        assert_eq!(est.intervals, 6);
    }

    #[test]
    fn tracked_steps_see_the_continuous_fiducial_first() {
        // ẏ = −y: the fiducial seen by the closure is e^{−t} at every interval end.
        let params = LyapunovParams {
            d0: 1e-6,
            renorm_interval: 0.25,
            transient: 0.5,
            duration: 1.0,
            metric: DistanceMetric::all(1),
        };
        let mut seen = Vec::new();
        let mut last = None;
        let est = largest_lyapunov_tracked(
            |y: &mut Vector<1>, t0, t1, which| {
                if which == Trajectory::Fiducial {
                    seen.push((t1, y[0] * (-(t1 - t0)).exp()));
                } else {
                    assert_eq!(last, Some(Trajectory::Fiducial), "fiducial first");
                }
                last = Some(which);
                y[0] *= (-(t1 - t0)).exp();
                Ok::<(), ()>(())
            },
            0.0,
            Vector::<1>::new(1.0),
            &params,
        )
        .unwrap();
        assert!((est.exponent + 1.0).abs() < 1e-9, "{est:?}");
        assert_eq!(seen.len(), 6);
        for (t, y) in seen {
            assert!((y - (-t).exp()).abs() < 1e-12, "y({t}) = {y}");
        }
    }

    #[test]
    fn coinciding_trajectories_are_degenerate() {
        let params = MapLyapunovParams {
            d0: 1e-9,
            transient: 0,
            iterations: 5,
            metric: DistanceMetric::all(1),
        };
        // A constant map collapses both trajectories onto one point.
        let r = largest_lyapunov_map(
            |_y: &Vector<1>| Vector::<1>::new(0.5),
            Vector::<1>::new(0.1),
            &params,
        );
        assert!(matches!(r, Err(LyapunovError::Degenerate { .. })));
    }
}
