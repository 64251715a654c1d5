//! Classification of a steady motion from its stroboscopic Poincaré samples.
//!
//! Inputs: the Poincaré points `p_k ∈ ℝᴰ` taken once per forcing period `T` after the
//! transient, and optionally the largest Lyapunov exponent expressed **per forcing
//! period**, `Λ = λ₁ T` (a continuous-time `λ₁` from
//! [`largest_lyapunov`](super::lyapunov::largest_lyapunov) must be multiplied by `T`).
//!
//! Decision rule, in order (all thresholds in [`ClassifyParams`]):
//!
//! 1. **Periodic.** If the points repeat with period `n ≤ n_max` to a relative
//!    tolerance `period_tol` of the attractor size ([`detect_period`]; the size is
//!    at least `reference_size`, which should be the extent of the whole trajectory so
//!    that a period-1 orbit, whose Poincaré set has almost no extent, is judged against
//!    the orbit), the motion is `Periodic(n)` with the smallest such `n`.
//! 2. **Chaotic** if `Λ > lyapunov_tol`.
//! 3. If `|Λ| ≤ lyapunov_tol` (a zero exponent, as on a torus), the point set decides:
//!    the neighbour stretching `σ` ([`neighbour_stretching`]) is ≈ 0 on the closed
//!    invariant curve of a quasi-periodic orbit and clearly positive on a chaotic
//!    cloud. `σ ≤ stretching_tol` ⇒ `QuasiPeriodic`, else `Chaotic`. Not under
//!    *random* forcing: there neighbouring section points lie at different times,
//!    see different forcing and separate by it, so `σ` tests nothing, and the motion
//!    is `RandomNeutral` (a random response whose exponent is zero within the
//!    tolerance: neither contraction nor chaos shown).
//! 4. If `Λ < −lyapunov_tol`, the attractor is stable and the [`Forcing`] decides
//!    what a motion whose points do not repeat is:
//!    - *periodic* forcing (one period `T`): a stable attractor of a periodically
//!      forced system is a periodic orbit (a torus would have a zero exponent), here
//!      one with a period above `n_max` or not settled to `period_tol`:
//!      `Periodic(n)` with the smallest `n ≤ n_max` whose residual
//!      ([`period_residual`]) is within a factor 3 of the smallest residual (multiples
//!      of the true period have similar residuals), a best guess;
//!    - *two-frequency* forcing (a second forcing of `r` cycles per section period,
//!      `r` not an integer, e.g. a cyclic load at 1 Hz beside the mesh frequency):
//!      the stable response is a forced torus, `x(t) = u(t/T, r t/T)`, whose
//!      section points at `t = kT` are a continuous function of the second phase
//!      `ψ_k = frac(r k)`: a closed curve (or, over a window shorter than the slow
//!      period, an arc of it). `QuasiPeriodic` if the points ordered by `ψ` have no
//!      jump above `phase_jump_tol` of their size ([`phase_jump`]), else the
//!      periodic best guess above (a motion that has not settled);
//!    - *random* forcing: a contracting motion whose points do not repeat is the
//!      stable response to that forcing (the trajectories synchronise with the
//!      noise): `RandomStable`.
//! 5. Without `Λ`, the point set alone decides as in 3.
//!
//! Under *commensurate* forcing (a second forcing of `p/q` cycles per section period,
//! `q ≥ 2`) the forcing is periodic with `qT`, and a response of that period shows
//! `q` points in the section at `T`: it would read as period-`q`, a period doubling
//! that is none. So every `q`-th point (the section at `qT`) is classified as under
//! periodic forcing: a period counts `qT`. The exponent and `lyapunov_tol` stay per
//! `T` (the estimate's accuracy is per `T`; a threshold per `qT` would be `q` times
//! stricter).
//!
//! Default thresholds: `n_max = 16`, `period_tol = 1e-3`, `reference_size = 0`
//! (only the Poincaré set's own extent), `lyapunov_tol = 0.01` per
//! forcing period (about the accuracy of a Benettin estimate over a few hundred
//! periods), `phase_jump_tol = 0.2`, `stretching_tol = 0.1` per iterate (quasi-periodic curves give
//! `|σ| ≲ 0.02`; chaotic sets of interest `σ ≳ 0.2`), `max_points = 2000`.
//!
//! Scalar samples should go through [`classify_scalar`], which delay-embeds them
//! (period detection is unaffected by the embedding; the stretching needs it).

use super::poincare::{
    delay_embed, detect_period, neighbour_stretching, period_residual, phase_jump,
};

/// The kind of steady motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Motion {
    /// Period-`n` motion: the Poincaré map has `n` points.
    Periodic(usize),
    /// Quasi-periodic motion: the Poincaré points fill a closed curve.
    QuasiPeriodic,
    /// Chaotic motion: positive largest Lyapunov exponent, fractal point cloud.
    Chaotic,
    /// Stable response to a random forcing: negative exponent, Poincaré points that
    /// follow the forcing instead of repeating.
    RandomStable,
    /// Response to a random forcing whose exponent is zero within the tolerance:
    /// neither contraction nor chaos shown.
    RandomNeutral,
}

impl Motion {
    /// Stable text label for CSV files: `period-1`, `period-3`, `quasi-periodic`,
    /// `chaotic`, `random-stable`, `random-neutral`.
    pub fn label(&self) -> String {
        match self {
            Motion::Periodic(n) => format!("period-{n}"),
            Motion::QuasiPeriodic => "quasi-periodic".to_string(),
            Motion::Chaotic => "chaotic".to_string(),
            Motion::RandomStable => "random-stable".to_string(),
            Motion::RandomNeutral => "random-neutral".to_string(),
        }
    }

    /// Parses a label written by [`Motion::label`].
    pub fn from_label(label: &str) -> Option<Motion> {
        match label {
            "quasi-periodic" => Some(Motion::QuasiPeriodic),
            "chaotic" => Some(Motion::Chaotic),
            "random-stable" => Some(Motion::RandomStable),
            "random-neutral" => Some(Motion::RandomNeutral),
            _ => label
                .strip_prefix("period-")
                .and_then(|n| n.parse().ok())
                .filter(|&n: &usize| n > 0)
                .map(Motion::Periodic),
        }
    }
}

impl std::fmt::Display for Motion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.label())
    }
}

/// The forcing of the system whose section is classified.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Forcing {
    /// Periodic with the section period `T` (or autonomous).
    #[default]
    Periodic,
    /// Two frequencies: the section's `1/T` and a second one of `ratio` cycles per
    /// section period (not an integer).
    TwoFrequency { ratio: f64 },
    /// Two commensurate frequencies: the section's `1/T` and a second one of `p/q`
    /// cycles per section period (`q ≥ 2`, the fraction in lowest terms), so that the
    /// forcing is periodic with the period `qT`.
    Commensurate { q: usize },
    /// Random (not periodic in any period).
    Random,
}

/// Thresholds of [`classify`] (see the module documentation for their meaning).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClassifyParams {
    /// Largest period searched.
    pub n_max: usize,
    /// Relative repeat tolerance (fraction of the attractor size).
    pub period_tol: f64,
    /// Lower bound of the attractor size used by the repeat test, e.g. the extent of
    /// the whole trajectory in the same coordinates (0: none).
    pub reference_size: f64,
    /// `|Λ|` below this (per forcing period) counts as zero; above it, chaos.
    pub lyapunov_tol: f64,
    /// Largest phase-ordered step (relative to the set's size) of a forced torus.
    pub phase_jump_tol: f64,
    /// Neighbour stretching per iterate above which a zero-exponent set is chaotic.
    pub stretching_tol: f64,
    /// Points used by the `O(M²)` stretching measure (the last ones).
    pub max_points: usize,
    /// The kind of forcing (decides what a stable, non-repeating motion is).
    pub forcing: Forcing,
}

impl Default for ClassifyParams {
    fn default() -> Self {
        ClassifyParams {
            n_max: 16,
            period_tol: 1e-3,
            reference_size: 0.0,
            lyapunov_tol: 0.01,
            phase_jump_tol: 0.2,
            stretching_tol: 0.1,
            max_points: 2000,
            forcing: Forcing::Periodic,
        }
    }
}

/// Classifies the motion from Poincaré points and, optionally, the largest Lyapunov
/// exponent per forcing period `lyapunov = λ₁ T`.
pub fn classify<const D: usize>(
    points: &[[f64; D]],
    lyapunov: Option<f64>,
    params: &ClassifyParams,
) -> Motion {
    if let Forcing::Commensurate { q } = params.forcing {
        // The section of the forcing's own period qT: every q-th point. (The exponent
        // and its tolerance stay per T, the period over which it was estimated.)
        let section: Vec<[f64; D]> = points.iter().step_by(q.max(1)).copied().collect();
        let periodic = ClassifyParams {
            forcing: Forcing::Periodic,
            ..*params
        };
        return classify(&section, lyapunov, &periodic);
    }
    if let Some(n) = detect_period(
        points,
        params.n_max,
        params.period_tol,
        params.reference_size,
    ) {
        return Motion::Periodic(n);
    }
    let by_point_set = || match neighbour_stretching(points, params.max_points) {
        Some(s) if s <= params.stretching_tol => Motion::QuasiPeriodic,
        Some(_) => Motion::Chaotic,
        // All pairs degenerate: the points coincide, i.e. a (settling) fixed point.
        None => Motion::Periodic(1),
    };
    match lyapunov {
        Some(l) if l > params.lyapunov_tol => Motion::Chaotic,
        Some(l) if l < -params.lyapunov_tol => match params.forcing {
            Forcing::Random => Motion::RandomStable,
            Forcing::TwoFrequency { ratio } => match phase_jump(points, ratio) {
                Some(j) if j <= params.phase_jump_tol => Motion::QuasiPeriodic,
                _ => best_period(points, params),
            },
            // (Commensurate forcing arrives here as periodic, see above.)
            Forcing::Periodic | Forcing::Commensurate { .. } => best_period(points, params),
        },
        Some(_) if params.forcing == Forcing::Random => Motion::RandomNeutral,
        _ => by_point_set(),
    }
}

/// The smallest `n ≤ n_max` whose repeat residual is within a factor 3 of the
/// smallest one (rule 4).
fn best_period<const D: usize>(points: &[[f64; D]], params: &ClassifyParams) -> Motion {
    let residuals: Vec<(usize, f64)> = (1..=params.n_max)
        .filter_map(|n| period_residual(points, n, params.reference_size).map(|r| (n, r)))
        .collect();
    let r_min = residuals.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    let best = residuals
        .iter()
        .find(|r| r.1 <= 3.0 * r_min)
        .map_or(1, |r| r.0);
    Motion::Periodic(best)
}

/// [`classify`] for scalar samples (delay-embedded as `(x_k, x_{k+1})`).
pub fn classify_scalar(samples: &[f64], lyapunov: Option<f64>, params: &ClassifyParams) -> Motion {
    classify(&delay_embed(samples), lyapunov, params)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn label_round_trip() {
        assert_eq!(Motion::Periodic(3).label(), "period-3");
        assert_eq!(Motion::from_label("period-3"), Some(Motion::Periodic(3)));
        assert_eq!(Motion::from_label("chaotic"), Some(Motion::Chaotic));
        assert_eq!(
            Motion::from_label("quasi-periodic"),
            Some(Motion::QuasiPeriodic)
        );
        assert_eq!(
            Motion::from_label("random-stable"),
            Some(Motion::RandomStable)
        );
        assert_eq!(Motion::from_label("period-x"), None);
    }

    #[test]
    fn a_response_of_the_commensurate_forcing_s_period_is_period_1() {
        // Under a second forcing of 1/3 cycle per section period the forcing's period
        // is 3T: a response of that period cycles through three points at T, and one
        // of twice that period through six.
        let of_period = |n: usize| -> Vec<[f64; 2]> {
            (0..240)
                .map(|k| {
                    let phase = (k % n) as f64 / n as f64 * std::f64::consts::TAU;
                    [phase.cos(), phase.sin()]
                })
                .collect()
        };
        let third = ClassifyParams {
            forcing: Forcing::Commensurate { q: 3 },
            ..ClassifyParams::default()
        };
        assert_eq!(
            classify(&of_period(3), Some(-0.3), &third),
            Motion::Periodic(1)
        );
        assert_eq!(
            classify(&of_period(6), Some(-0.3), &third),
            Motion::Periodic(2)
        );
        let plain = ClassifyParams::default();
        assert_eq!(
            classify(&of_period(3), Some(-0.3), &plain),
            Motion::Periodic(3)
        );
        // A stable response of period 3T not yet settled to the repeat tolerance:
        // the best guess counts 3T too.
        let unsettled: Vec<[f64; 2]> = of_period(3)
            .iter()
            .enumerate()
            .map(|(k, p)| [p[0] + 0.05 * (-(k as f64) / 60.0).exp(), p[1]])
            .collect();
        assert_eq!(
            classify(&unsettled, Some(-0.3), &third),
            Motion::Periodic(1)
        );
        assert_eq!(
            classify(&unsettled, Some(-0.3), &plain),
            Motion::Periodic(3)
        );
    }

    #[test]
    fn contracting_response_to_random_forcing_is_not_called_periodic() {
        // A stable linear map driven by noise: x_{k+1} = 0.5 x_k + ξ_k.
        let mut x = 0.0;
        let pts: Vec<[f64; 1]> = (0..200u64)
            .map(|k| {
                x = 0.5 * x + ((k * 2_654_435_761) % 1000) as f64 / 1000.0;
                [x]
            })
            .collect();
        let random = ClassifyParams {
            forcing: Forcing::Random,
            ..ClassifyParams::default()
        };
        assert_eq!(classify(&pts, Some(-0.69), &random), Motion::RandomStable);
        assert!(matches!(
            classify(&pts, Some(-0.69), &ClassifyParams::default()),
            Motion::Periodic(_)
        ));
        // A forced motion that does repeat is still periodic.
        let fixed = vec![[1.0]; 50];
        assert_eq!(classify(&fixed, Some(-0.69), &random), Motion::Periodic(1));
    }

    #[test]
    fn positive_exponent_wins_over_point_set() {
        let pts: Vec<[f64; 1]> = (0..100).map(|k| [(k as f64 * 0.618_034).fract()]).collect();
        assert_eq!(
            classify(&pts, Some(0.5), &ClassifyParams::default()),
            Motion::Chaotic
        );
    }
}
