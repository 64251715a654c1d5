//! Integration at given dimensionless mesh frequencies Ω: stroboscopic (Poincaré)
//! samples, largest Lyapunov exponent and motion class, run in parallel over Ω and
//! streamed in Ω order.
//!
//! # Dimensionless quantities
//!
//! Characteristic length `b_c = b_sp`, `ωn = √(k̄sp/me)` ([`Derived::omega_n`]),
//! `τ = ωn t`, `X = x_sp1/b_c`, `dX/dτ = ẋ_sp1/(b_c ωn)` and the mesh frequency
//! `Ω = zr ωc/ωn`. A point Ω runs at the constant carrier speed `ωc = Ω ωn/zr`;
//! the mesh period is `T = 2π/(zr ωc) = 2π/(Ω ωn)`.
//!
//! # Loads
//!
//! - *cyclic*: `Tc = T_mean (1 + a sin 2πft)` (source `cyclic`, `omega_const = ωc`)
//!   with the specification's `f = cyclic_frequency` (1 Hz by default), or
//!   `f = r/T` with `r` the option `--fluct-ratio`. Two forcing frequencies, `f` and
//!   the mesh frequency `1/T`: sampling at `t = kT` is the stroboscopic map of the
//!   mesh forcing, on which a stable response to both is a closed curve (a forced
//!   torus, [`Forcing::TwoFrequency`]); only an integer `f T` makes it a Poincaré
//!   section of a periodically forced system ([`Forcing::Periodic`]). A fraction
//!   `f T = p/q` (`q ≤` [`COMMENSURATE_MAX_Q`], within [`RATIO_TOL`]) makes the
//!   forcing periodic with `qT`: the class is that of the section at `qT`, its
//!   periods count `qT` ([`Forcing::Commensurate`]; the Poincaré rows stay those
//!   at `T`, `q` points per period of the forcing);
//! - *wind*: source `torque_speed_input` with the inputs updated once per mesh
//!   period, `T_in = curve torque of v(seed, kT)` and `omega_in = ωc`. The wind is
//!   piecewise constant per period; as it varies on the scale of its sample period
//!   (1 s by default), the error is `|dv/dt|·T`. The Weibull sample period may be
//!   set in mesh periods instead (`--wind-sample-periods`).
//!
//! # Per Ω
//!
//! From the quasi-static equilibrium at `t = 0` (or, in a continuation, from the end
//! state of the previous Ω, see [`continuation`]), `transient` mesh periods are
//! discarded and `sampled` periods recorded: `(X, dX/dτ)` and `(X_rp, dX_rp/dτ)`
//! (`X_rp = x_rp1/b_c`) exactly at `t = kT` (via `advance_to`), and
//! `samples_per_period` samples per period for the orbit's extent, phase portraits,
//! spectra and the response measures of every mesh ([`MeshStats`]: dynamic factor
//! against `F_static = T̄c/(2N rbc)` with `T̄c` the window's mean carrier torque,
//! transmission error, contact loss, impact regime), taken from the whole
//! trajectory, not the section.
//!
//! # Checks before the run
//!
//! The parameters a point sets (`omega_const = ωc`, the RK4 step, `cyclic_frequency`
//! with `--fluct-ratio`, `wind_sample_period` with `--wind-sample-periods`) are
//! monotonic in Ω, so their declared ranges bound Ω: [`SweepSetup::check_omega`]
//! and [`SweepSetup::check_grid`] refuse an Ω outside them before any file is
//! created, naming the option, its value and its allowed range.
//!
//! # Convergence check
//!
//! With `check > 0`, after the first window the fiducial trajectory runs on for
//! `check` more periods and a second window of `sampled` periods is recorded and
//! classified in the same way. The reported samples, measures and class are those of
//! the second (later) window; the first window's class is kept, and the point counts
//! as converged if both classes agree (for period-n, with the same n). RK4 takes a whole number of steps per period, at
//! least the requested number, no step longer than `rk4_step`, and a multiple of the
//! samples per period, so that every sample lies on the step grid.
//!
//! The largest Lyapunov exponent is estimated by the two-trajectory (Benettin) method
//! over the sampled window, renormalised once per mesh period, after an alignment of
//! [`LYAPUNOV_ALIGN`] periods taken from the end of the transient. The distance is
//! measured on the elastic coordinates `ws, wpi` (scale `ℓ = max(b_sp, F_rated/k̄sp)`)
//! and their rates (scale `ℓ ωn`); the perturbation starts in the generic direction of
//! [`DistanceMetric::initial_perturbation`] with `d₀ =` [`LYAPUNOV_D0`] `= 1e-8` (RK4)
//! or `max(1e-8, 100 rtol)` (the adaptive solver). Both trajectories are advanced
//! through the same communication points (in the sampled window, every sample point),
//! so that the adaptive solver's landings are the same on both; its controller still
//! picks slightly different steps on the two (its tabled powers, an acceptance near `E
//! = 1`, and the step proposal each trajectory takes over from the other at the start
//! of an interval, the simulation being set to the other's state), whose difference
//! is of the order of the local error, which `d₀` must exceed.
//! The nominal carrier angle `θnom` is the same function of time on both trajectories
//! (`θ̇nom` is the load's carrier speed); a difference in it, from round-off where the
//! step sequences differ, is a carrier phase shift, neutral, which the renormalisation
//! would otherwise enlarge by `d₀/d` at every period until it dominated the
//! perturbation and pinned the estimate near 0. The perturbed state therefore takes the
//! fiducial's `θnom` at every renormalisation. The rest of the rigid-body rotation is
//! excluded too: for sources 1–6 (`Ts = Tc/i`) the momentum `P = M θ̇dev + rbc (mp,eq Σ
//! ẇpi + 2 ms,eq ẇs)`, `M = Ic + rbc² (N mp,eq + 4 ms,eq)`, is conserved and its
//! conjugate `C = M θdev + rbc (mp,eq Σ wpi + 2 ms,eq ws)` grows as `C₀ + P t`; a
//! perturbation of either is neutral (a different carrier phase or speed, not an
//! instability) and would pin the estimate at 0. The perturbed state is therefore
//! projected onto the fiducial's `C` and `P` at every renormalisation as well (its
//! `θdev` and `θ̇dev` are set from them). The exponent is reported per mesh period
//! (`λT`) and per second.
//!
//! The motion is classified by [`classify`] from the Poincaré points `(X, dX/dτ)`
//! and `λT`, with the orbit's extent (bounding-box diagonal of all samples in the
//! window) as the reference size and the forcing of the load: periodic for a cyclic
//! load at an integer multiple of the mesh frequency (or without amplitude),
//! commensurate for `r = f T = p/q` (`2 ≤ q ≤` [`COMMENSURATE_MAX_Q`]), two-frequency
//! with `r` otherwise, random for the wind.

use std::f64::consts::PI;

use fmi2_export::compact::Compact;

use super::common::{check_work, with_room, WORK_LIMIT_PERIODS};
use super::ordered::for_each_in_order;

use crate::analysis::classify::{classify, ClassifyParams, Forcing, Motion};
use crate::analysis::lyapunov::{
    largest_lyapunov_tracked, DistanceMetric, LyapunovError, LyapunovEstimate, LyapunovParams,
    Trajectory,
};
use crate::analysis::response::{MeshMeasures, MeshStats};
use crate::load::{Load, LoadInputs};
use crate::model::dynamics::index;
use crate::model::dynamics::Outputs;
use crate::model::{ranges, Derived, LoadSource, Params, State, PLANETS};
use crate::simulation::{Simulation, SolverKind, SolverSettings};

use super::progress::Progress;
use super::CliError;

/// Mesh periods of the Lyapunov alignment, taken from the end of the transient: at
/// Ω = 2.5, 72 ms, in which a planet mode (205 s⁻¹ at the defaults) falls to
/// 1 % of the slowest symmetric one (140 s⁻¹) that the generic start also holds (20
/// periods left 40 % of it, and the estimate 8 % below the slowest decay).
pub const LYAPUNOV_ALIGN: usize = 100;

/// The largest denominator `q` of a load frequency ratio `r = f T = p/q` taken as
/// commensurate ([`Forcing::Commensurate`]): the section at `qT` keeps at least 25
/// points of the default 200 sampled periods.
pub const COMMENSURATE_MAX_Q: usize = 8;

/// How close `r = f T` must be to `p/q`, `|r − p/q| ≤ RATIO_TOL`, to count as that
/// fraction: a ratio typed with six decimals (`--fluct-ratio 0.333333`) is `1/3`;
/// over 1000 periods its phase drifts by at most a thousandth of a cycle.
pub const RATIO_TOL: f64 = 1e-6;

/// Size `d₀` of the Lyapunov perturbation in the scaled metric (module docs).
pub const LYAPUNOV_D0: f64 = 1e-8;

/// How many Ω per worker [`sweep`] may hold ahead of the next result it hands on.
pub const SWEEP_WINDOW: usize = 8;

/// The load of a sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LoadKind {
    /// Cyclic torque at the parameters' `cyclic_frequency`, or at `ratio` times the
    /// mesh frequency.
    Cyclic { ratio: Option<f64> },
    /// Weibull wind torque, updated every mesh period; optionally the wind's sample
    /// period in mesh periods.
    Wind { sample_periods: Option<f64> },
}

/// The integrator of a sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Integration {
    /// RK4 with at least `steps_per_period` steps per mesh period of at most
    /// `max_step` seconds.
    Rk4 {
        steps_per_period: usize,
        max_step: f64,
    },
    /// Dormand–Prince 5(4).
    Adaptive { rtol: f64, max_step: f64 },
}

/// Everything a point Ω needs.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSetup {
    /// Validated base parameters (load source, speed and cyclic frequency are set per Ω).
    pub params: Params,
    pub load: LoadKind,
    pub integration: Integration,
    /// Mesh periods discarded.
    pub transient: usize,
    /// Mesh periods recorded.
    pub sampled: usize,
    /// Samples per mesh period within the recorded window.
    pub samples_per_period: usize,
    /// Whether to estimate the Lyapunov exponent and classify.
    pub lyapunov: bool,
    /// Whether to keep the per-period samples in [`PointResult::series`].
    pub keep_series: bool,
    /// Mesh periods between the first and the second (convergence-check) window; 0:
    /// no check.
    pub check: usize,
    /// How far apart the planets' elastic coordinates start from the equilibrium,
    /// a fraction of the mesh length scale ([`super::common::PLANET_ASYMMETRY`]; 0:
    /// the three alike, `--symmetric`).
    pub asymmetry: f64,
}

/// The result at one Ω.
#[derive(Clone, Debug, PartialEq)]
pub struct PointResult {
    /// Dimensionless mesh frequency.
    pub omega: f64,
    /// Carrier speed \[rad/s\].
    pub omega_c: f64,
    /// Mesh period \[s\].
    pub period: f64,
    /// `(X, dX/dτ)` at `t = kT`, one per sampled period.
    pub poincare: Vec<[f64; 2]>,
    /// `(X, dX/dτ)` at `samples_per_period` instants per sampled period (empty
    /// unless [`SweepSetup::keep_series`]); the first at the window's start + T/m.
    pub series: Vec<[f64; 2]>,
    /// Bounding-box diagonal of all samples of the window in `(X, dX/dτ)`.
    pub extent: f64,
    /// Largest Lyapunov exponent per mesh period, `λT` (if requested).
    pub lyapunov_per_period: Option<f64>,
    /// Its standard error by batch means (if the exponent was requested).
    pub lyapunov_std_error_per_period: Option<f64>,
    /// Motion class (if the exponent was requested).
    pub motion: Option<Motion>,
    /// `(X_rp, dX_rp/dτ)` of the first ring–planet mesh at `t = kT`.
    pub poincare_rp: Vec<[f64; 2]>,
    /// The same as [`PointResult::series`] for the first ring–planet mesh.
    pub series_rp: Vec<[f64; 2]>,
    /// Response measures of the meshes sp1..3, rp1..3 over the window.
    pub measures: [MeshMeasures; 2 * PLANETS],
    /// Class of the first window when the convergence check ran.
    pub first_motion: Option<Motion>,
    /// Time and state at the end of the run (the start of a continuation's next Ω).
    pub end: EndState,
}

impl PointResult {
    /// Largest Lyapunov exponent per second.
    pub fn lyapunov_per_second(&self) -> Option<f64> {
        self.lyapunov_per_period.map(|l| l / self.period)
    }

    /// Whether the check window agreed with the first (None: not checked).
    pub fn converged(&self) -> Option<bool> {
        self.first_motion.zip(self.motion).map(|(a, b)| a == b)
    }
}

/// Time and state at the end of a point's run.
#[derive(Clone, Debug, PartialEq)]
pub struct EndState {
    pub t: f64,
    pub y: State,
}

/// Ω values equally spaced from `min` to `max` (`points ≥ 1`; one point is `min`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OmegaGrid {
    pub min: f64,
    pub max: f64,
    pub points: usize,
}

impl OmegaGrid {
    /// Checks the range (`0 < min ≤ max`, at least one point).
    pub fn new(min: f64, max: f64, points: usize) -> Result<OmegaGrid, CliError> {
        if !(min.is_finite() && max.is_finite() && min > 0.0 && max >= min) {
            return Err(CliError::Usage(format!(
                "need 0 < --omega-min <= --omega-max, got {min} and {max}"
            )));
        }
        if points == 0 {
            return Err(CliError::Usage("--points must be at least 1".into()));
        }
        Ok(OmegaGrid { min, max, points })
    }

    /// The `i`-th value.
    pub fn at(&self, i: usize) -> f64 {
        if self.points == 1 {
            self.min
        } else {
            self.min + (self.max - self.min) * i as f64 / (self.points - 1) as f64
        }
    }
}

/// Scales of the dimensionless displacement.
#[derive(Clone, Copy, Debug)]
struct Scales {
    b_c: f64,
    omega_n: f64,
}

impl Scales {
    fn point(&self, x: f64, dx: f64) -> [f64; 2] {
        [x / self.b_c, dx / (self.b_c * self.omega_n)]
    }
}

/// The rigid-body invariants `C` (position) and `P` (momentum) of the module docs.
#[derive(Clone, Copy, Debug)]
struct RigidBody {
    mass: f64,
    rb_c: f64,
    m_p: f64,
    m_s: f64,
}

impl RigidBody {
    fn new(d: &Derived) -> Self {
        RigidBody {
            mass: d.i_c + d.rb_c * d.rb_c * (PLANETS as f64 * d.m_p_eq + 4.0 * d.m_s_eq),
            rb_c: d.rb_c,
            m_p: d.m_p_eq,
            m_s: d.m_s_eq,
        }
    }

    /// The elastic part of `C` (`at = W_S`) or of `P` (`at = DW_S`).
    fn elastic(&self, y: &State, w_s: usize, w_p: usize) -> f64 {
        let planets: f64 = (0..PLANETS).map(|i| y[w_p + i]).sum();
        self.rb_c * (self.m_p * planets + 2.0 * self.m_s * y[w_s])
    }

    /// `(C, P)` of `y`.
    fn invariants(&self, y: &State) -> (f64, f64) {
        (
            self.mass * y[index::THETA_DEV] + self.elastic(y, index::W_S, index::W_P),
            self.mass * y[index::OMEGA_DEV] + self.elastic(y, index::DW_S, index::DW_P),
        )
    }

    /// Sets the rigid-body coordinates of `y`: `θnom` to `theta_nom`, and `θdev` and
    /// `θ̇dev` so that its invariants are `(c, p)`.
    fn project(&self, y: &mut State, theta_nom: f64, c: f64, p: f64) {
        y[index::THETA_NOM] = theta_nom;
        y[index::THETA_DEV] = (c - self.elastic(y, index::W_S, index::W_P)) / self.mass;
        y[index::OMEGA_DEV] = (p - self.elastic(y, index::DW_S, index::DW_P)) / self.mass;
    }
}

/// How [`Point::advance_period`] advances a period.
enum PeriodRun<'r> {
    /// In one call to its end.
    Whole,
    /// Through its sample points, recording there into the recorder if given. (The
    /// adaptive solver lands on every sample point: its steps are those of a
    /// recorded trajectory only on a trajectory advanced so too.)
    Sampled(Option<&'r mut Recorder>),
}

/// Puts the simulation at `(t, y)` (keeping its step size and inputs).
fn set_state(sim: &mut Simulation, t: f64, y: &State) {
    let mut s = sim.snapshot();
    // The integrator's time is relative to the simulation's start (its origin).
    s.integrator.t = t - s.origin;
    s.integrator.y = (*y).into();
    sim.restore(&s);
}

/// Samples of the recorded window.
struct Recorder {
    poincare: Vec<[f64; 2]>,
    poincare_rp: Vec<[f64; 2]>,
    series: Vec<[f64; 2]>,
    series_rp: Vec<[f64; 2]>,
    keep_series: bool,
    lo: [f64; 2],
    hi: [f64; 2],
    meshes: [MeshStats; 2 * PLANETS],
    torque_sum: f64,
    samples: usize,
}

/// What a window's sample buffers are, for an allocation failure.
const WINDOW_SAMPLES: &str = "the samples of a window";

impl Recorder {
    fn new(setup: &SweepSetup) -> Result<Self, CliError> {
        let (sampled, per_period) = (setup.sampled, setup.samples_per_period);
        let p = &setup.params;
        let series = if setup.keep_series {
            sampled.checked_mul(per_period).ok_or_else(|| {
                CliError::Usage(format!(
                    "--sampled {sampled} × --samples-per-period {per_period} samples are \
                     more than can be counted"
                ))
            })?
        } else {
            0
        };
        Ok(Recorder {
            poincare: with_room(sampled, WINDOW_SAMPLES)?,
            poincare_rp: with_room(sampled, WINDOW_SAMPLES)?,
            series: with_room(series, WINDOW_SAMPLES)?,
            series_rp: with_room(series, WINDOW_SAMPLES)?,
            keep_series: setup.keep_series,
            lo: [f64::INFINITY; 2],
            hi: [f64::NEG_INFINITY; 2],
            meshes: std::array::from_fn(|m| {
                MeshStats::new(if m < PLANETS { p.b_sp } else { p.b_rp })
            }),
            torque_sum: 0.0,
            samples: 0,
        })
    }

    fn sample(&mut self, p: [f64; 2], p_rp: [f64; 2], o: &Outputs) {
        for ((lo, hi), x) in self.lo.iter_mut().zip(&mut self.hi).zip(p) {
            *lo = lo.min(x);
            *hi = hi.max(x);
        }
        if self.keep_series {
            self.series.push(p);
            self.series_rp.push(p_rp);
        }
        for i in 0..PLANETS {
            self.meshes[i].push(o.x_sp[i], o.f_sp[i]);
            self.meshes[PLANETS + i].push(o.x_rp[i], o.f_rp[i]);
        }
        self.torque_sum += o.t_c;
        self.samples += 1;
    }

    fn extent(&self) -> f64 {
        ((self.hi[0] - self.lo[0]).powi(2) + (self.hi[1] - self.lo[1]).powi(2)).sqrt()
    }

    /// The measures of every mesh against the static force of the mean torque.
    fn measures(&self, d: &Derived) -> [MeshMeasures; 2 * PLANETS] {
        let f_static =
            self.torque_sum / self.samples.max(1) as f64 / (2.0 * PLANETS as f64 * d.rb_c);
        std::array::from_fn(|m| {
            self.meshes[m]
                .measures(f_static)
                .expect("a window holds at least one sample")
        })
    }
}

/// One point Ω: the simulation and what it needs per period.
struct Point<'a> {
    setup: &'a SweepSetup,
    sim: Simulation,
    period: f64,
    scales: Scales,
    omega: f64,
    /// Counts every period advanced (`orbit`'s progress).
    progress: Option<&'a Progress>,
}

impl Point<'_> {
    fn time(&self, k: usize) -> f64 {
        k as f64 * self.period
    }

    /// Sets the wind inputs of period `k` (wind load only).
    fn set_period_inputs(&mut self, k: usize) {
        if let LoadKind::Wind { .. } = self.setup.load {
            let load = self.sim.model().load();
            let torque = load.turbine().torque(load.wind().speed(self.time(k)));
            let inputs = LoadInputs {
                t_in: torque,
                ..*self.sim.model().inputs()
            };
            self.sim.set_inputs(inputs);
        }
    }

    fn fail(&self, e: impl std::fmt::Display) -> CliError {
        CliError::Solver(format!("at Ω = {}: {e}", self.omega))
    }

    /// Advances from the start of period `k` (the simulation's current state) to its
    /// end, as `how` says.
    fn advance_period(&mut self, k: usize, how: PeriodRun) -> Result<(), CliError> {
        self.set_period_inputs(k);
        let t0 = self.time(k);
        let (m, mut rec) = match how {
            PeriodRun::Whole => (1, None),
            PeriodRun::Sampled(rec) => (self.setup.samples_per_period, rec),
        };
        for j in 1..=m {
            let t = if j == m {
                self.time(k + 1)
            } else {
                t0 + self.period * j as f64 / m as f64
            };
            self.sim.advance_to(t).map_err(|e| self.fail(e))?;
            if let Some(rec) = rec.as_deref_mut() {
                let o = self.sim.outputs();
                let p = self.scales.point(o.x_sp[0], o.dx_sp[0]);
                let p_rp = self.scales.point(o.x_rp[0], o.dx_rp[0]);
                rec.sample(p, p_rp, &o);
                if j == m {
                    rec.poincare.push(p);
                    rec.poincare_rp.push(p_rp);
                }
            }
        }
        if let Some(progress) = self.progress {
            progress.inc(1);
        }
        Ok(())
    }
}

impl SweepSetup {
    /// The forcing seen by the section at `t = kT` for a cyclic load at `f` Hz and a
    /// random wind load: periodic for an integer `r = f T` (or no amplitude),
    /// commensurate for `r = p/q` with `2 ≤ q ≤` [`COMMENSURATE_MAX_Q`], both within
    /// [`RATIO_TOL`], else two-frequency.
    fn forcing(&self, params: &Params, period: f64) -> Forcing {
        match self.load {
            LoadKind::Wind { .. } => Forcing::Random,
            LoadKind::Cyclic { .. } => {
                let r = params.cyclic_frequency * period;
                if params.cyclic_amplitude == 0.0 {
                    return Forcing::Periodic;
                }
                match (1..=COMMENSURATE_MAX_Q).find(|&q| {
                    (r * q as f64 - (r * q as f64).round()).abs() <= RATIO_TOL * q as f64
                }) {
                    Some(1) => Forcing::Periodic,
                    Some(q) => Forcing::Commensurate { q },
                    None => Forcing::TwoFrequency { ratio: r },
                }
            }
        }
    }

    /// Integrates at `omega` from the quasi-static equilibrium and returns its samples
    /// (and exponent and class).
    pub fn run_point(&self, omega: f64) -> Result<PointResult, CliError> {
        self.run_point_from(omega, None, None)
    }

    /// The periods before a window in which the perturbed trajectory is aligned with
    /// the fiducial one ([`LYAPUNOV_ALIGN`], at most the `before` there are; none
    /// without exponents).
    fn lyapunov_align(&self, before: usize) -> usize {
        if self.lyapunov {
            LYAPUNOV_ALIGN.min(before)
        } else {
            0
        }
    }

    /// Mesh periods [`SweepSetup::run_point`] advances: per window (the first, and
    /// the check window if any) the periods before it, the Lyapunov alignment and the
    /// window, the last two twice (both trajectories). A real number, which cannot
    /// overflow: the work a sweep is checked for before it runs.
    pub fn periods(&self) -> f64 {
        let window = |before: usize| {
            let align = self.lyapunov_align(before);
            let twice = if self.lyapunov { 2.0 } else { 1.0 };
            (before - align) as f64 + twice * (align as f64 + self.sampled as f64)
        };
        window(self.transient)
            + if self.check > 0 {
                window(self.check)
            } else {
                0.0
            }
    }

    /// Refuses a sweep of `runs` runs of one Ω each (`command` names it) that would
    /// integrate more than [`WORK_LIMIT_PERIODS`] mesh periods, unless `allow_large`;
    /// `reduce` names the options that set them.
    pub fn check_work(
        &self,
        command: &str,
        runs: f64,
        reduce: &str,
        allow_large: bool,
    ) -> Result<(), CliError> {
        check_work(
            command,
            runs * self.periods(),
            "mesh periods",
            WORK_LIMIT_PERIODS,
            "the transient and the recorded windows of every Ω, both trajectories of a \
             Lyapunov estimate counted",
            reduce,
            allow_large,
        )
    }

    /// The mesh length scale of the Lyapunov metric and the start's asymmetry:
    /// the sun–planet backlash or the rated static deflection, the larger.
    pub fn length_scale(&self, derived: &Derived) -> f64 {
        self.params
            .b_sp
            .max(derived.rated_mesh_force / self.params.k_sp)
    }

    /// [`SweepSetup::run_point`], counting every period advanced in `progress`.
    pub fn run_point_counted(
        &self,
        omega: f64,
        progress: Option<&Progress>,
    ) -> Result<PointResult, CliError> {
        self.run_point_from(omega, None, progress)
    }

    /// Integrates at `omega`, from `start` (the end of a previous run, continued from
    /// the mesh period nearest to its time) or from the quasi-static equilibrium,
    /// counting every period advanced in `progress`.
    pub fn run_point_from(
        &self,
        omega: f64,
        start: Option<&EndState>,
        progress: Option<&Progress>,
    ) -> Result<PointResult, CliError> {
        if self.params.b_sp <= 0.0 {
            return Err(CliError::Usage(
                "the dimensionless displacement X = x/b_sp needs b_sp > 0".into(),
            ));
        }
        let derived = Derived::new(&self.params)?;
        let PointConfig {
            params,
            settings,
            omega_c,
            period,
        } = self.point_config(&derived, omega);
        let mut inputs = LoadInputs {
            omega_in: omega_c,
            ..LoadInputs::default()
        };
        let first = start.map_or(0, |s| (s.t / period).round() as usize);
        let t_first = first as f64 * period;
        if let LoadKind::Wind { .. } = self.load {
            // The torque of the first period, so that the start is its equilibrium.
            let load = Load::new(&params, derived.ratio);
            inputs.t_in = load.turbine().torque(load.wind().speed(t_first));
        }
        let forcing = self.forcing(&params, period);
        let mut point = Point {
            setup: self,
            sim: Simulation::new(params, settings, inputs, t_first)?,
            period,
            scales: Scales {
                b_c: self.params.b_sp,
                omega_n: derived.omega_n,
            },
            omega,
            progress,
        };
        let mut y = start.map_or(*point.sim.state(), |s| s.y);
        // Planets alike, bit for bit (the quasi-static start, or a continuation whose
        // asymmetry has decayed below round-off in a stable stretch): set apart.
        let set_apart = self.asymmetry != 0.0
            && (1..PLANETS).all(|i| {
                y[index::W_P + i] == y[index::W_P] && y[index::DW_P + i] == y[index::DW_P]
            });
        if set_apart {
            let shift = self.asymmetry * self.length_scale(&derived);
            y[index::W_P] += shift;
            y[index::W_P + 1] -= shift;
        }
        if start.is_some() || set_apart {
            set_state(&mut point.sim, t_first, &y);
        }
        // Exponents per mesh period.
        let per_period = |e: Option<LyapunovEstimate>| e.map(|e| e.exponent * period);
        let (mut rec, mut estimate) = point.window(&derived, first, first + self.transient)?;
        let mut first_motion = None;
        if self.check > 0 {
            first_motion = Some(self.classify(&rec, per_period(estimate), forcing));
            let from = first + self.transient + self.sampled;
            (rec, estimate) = point.window(&derived, from, from + self.check)?;
        }
        let lyapunov_per_period = per_period(estimate);
        let motion = lyapunov_per_period.map(|l| self.classify(&rec, Some(l), forcing));
        let measures = rec.measures(&derived);
        Ok(PointResult {
            omega,
            omega_c,
            period,
            extent: rec.extent(),
            poincare: rec.poincare,
            poincare_rp: rec.poincare_rp,
            series: rec.series,
            series_rp: rec.series_rp,
            lyapunov_per_period,
            lyapunov_std_error_per_period: estimate.map(|e| e.std_error * period),
            motion,
            measures,
            first_motion: first_motion.filter(|_| lyapunov_per_period.is_some()),
            end: EndState {
                t: point.sim.time(),
                y: *point.sim.state(),
            },
        })
    }

    /// Classifies the window `rec` with the exponent `λT` alone (its standard error is
    /// reported beside it, see `docs/DECISIONS.md`, "Limits of the classification").
    fn classify(&self, rec: &Recorder, lyapunov: Option<f64>, forcing: Forcing) -> Motion {
        let cp = ClassifyParams {
            reference_size: rec.extent(),
            forcing,
            ..ClassifyParams::default()
        };
        classify(&rec.poincare, lyapunov, &cp)
    }
}

/// The parameters and solver settings of one point Ω, its carrier speed and mesh
/// period.
struct PointConfig {
    params: Params,
    settings: SolverSettings,
    omega_c: f64,
    period: f64,
}

/// A bound on Ω set by a parameter that a sweep sets per Ω: `Ω ≤ omega` if
/// `upper`, else `Ω ≥ omega`.
#[derive(Clone, Copy, Debug)]
struct OmegaBound {
    omega: f64,
    upper: bool,
    from: Bounded,
}

/// The parameter behind an [`OmegaBound`].
#[derive(Clone, Copy, Debug)]
enum Bounded {
    /// `omega_const = ωc = Ω ωn/zr` within its declared range.
    CarrierSpeed,
    /// The RK4 step `T/steps` (`steps` the requested steps per period, raised to a
    /// multiple of the samples per period) at least `rk4_step`'s minimum.
    Rk4Step { steps: usize },
    /// `T/max_step` RK4 steps per period within what a `usize` counts.
    Rk4Count,
    /// `cyclic_frequency = r/T` within its declared range.
    CyclicFrequency { ratio: f64 },
    /// `wind_sample_period = n T` within its declared range.
    WindSamplePeriod { periods: f64 },
}

/// `x` to four significant digits, rounded down (`up` false) or up, so that the
/// text given as a bound of an allowed range is itself allowed.
pub(crate) fn bound_text(x: f64, up: bool) -> String {
    if x == 0.0 || !x.is_finite() {
        return Compact(x).to_string();
    }
    let exponent = x.abs().log10().floor() as i32 - 3;
    let scale = 10f64.powi(exponent);
    let mut digits = if up {
        (x / scale).ceil()
    } else {
        (x / scale).floor()
    };
    let value = |digits: f64| -> f64 {
        format!("{digits}e{exponent}")
            .parse()
            .unwrap_or(digits * scale)
    };
    // Division and parsing may each round: step inside the range if they did.
    if up && value(digits) < x {
        digits += 1.0;
    } else if !up && value(digits) > x {
        digits -= 1.0;
    }
    Compact(value(digits)).to_string()
}

impl SweepSetup {
    /// RK4 steps per mesh period of `period`: at least the requested number, none
    /// longer than `max_step`, a multiple of the samples per period (None: the
    /// adaptive solver).
    fn rk4_steps(&self, period: f64) -> Option<usize> {
        match self.integration {
            Integration::Rk4 {
                steps_per_period,
                max_step,
            } => {
                let m = self.samples_per_period;
                let steps = steps_per_period.max((period / max_step).ceil() as usize);
                Some(steps.div_ceil(m).saturating_mul(m))
            }
            Integration::Adaptive { .. } => None,
        }
    }

    /// The parameters and solver settings at `omega` (see the module docs).
    fn point_config(&self, derived: &Derived, omega: f64) -> PointConfig {
        let omega_c = omega * derived.omega_n / self.params.z_r as f64;
        let period = 2.0 * PI / (omega * derived.omega_n);
        let mut params = self.params.clone();
        params.omega_const = omega_c;
        match self.load {
            LoadKind::Cyclic { ratio } => {
                params.load_source = LoadSource::Cyclic;
                if let Some(r) = ratio {
                    params.cyclic_frequency = r / period;
                }
            }
            LoadKind::Wind { sample_periods } => {
                params.load_source = LoadSource::TorqueSpeedInput;
                if let Some(n) = sample_periods {
                    params.wind_sample_period = n * period;
                }
            }
        }
        let settings = match self.integration {
            Integration::Rk4 { .. } => SolverSettings {
                kind: SolverKind::Rk4,
                rk4_step: period / self.rk4_steps(period).unwrap_or(1) as f64,
                ..SolverSettings::default()
            },
            Integration::Adaptive { rtol, max_step } => SolverSettings {
                kind: SolverKind::Adaptive,
                rtol,
                max_step,
                ..SolverSettings::default()
            },
        };
        PointConfig {
            params,
            settings,
            omega_c,
            period,
        }
    }

    /// The bounds on Ω of the parameters set per Ω (each monotonic in Ω). Between
    /// them every per-Ω parameter is in range, except the RK4 step when `rk4_step`
    /// is below twice its minimum (see [`SweepSetup::check_grid`]).
    fn omega_bounds(&self, d: &Derived) -> Vec<OmegaBound> {
        // Ω = 2π/(ωn T).
        let per_period = 2.0 * PI / d.omega_n;
        let mut bounds = vec![OmegaBound {
            omega: ranges::OMEGA_CONST.max * self.params.z_r as f64 / d.omega_n,
            upper: true,
            from: Bounded::CarrierSpeed,
        }];
        if let Integration::Rk4 {
            steps_per_period,
            max_step,
        } = self.integration
        {
            let m = self.samples_per_period;
            let steps = steps_per_period.div_ceil(m).saturating_mul(m);
            // Up to this Ω the period needs no more than `steps` steps of `max_step`
            // (max_step ≥ the minimum), so the step is T/steps.
            bounds.push(OmegaBound {
                omega: per_period / (steps as f64 * ranges::RK4_STEP.min),
                upper: true,
                from: Bounded::Rk4Step { steps },
            });
            bounds.push(OmegaBound {
                omega: per_period / (max_step * usize::MAX as f64),
                upper: false,
                from: Bounded::Rk4Count,
            });
        }
        match self.load {
            LoadKind::Cyclic { ratio: Some(r) } => bounds.push(OmegaBound {
                omega: per_period * ranges::CYCLIC_FREQUENCY.max / r,
                upper: true,
                from: Bounded::CyclicFrequency { ratio: r },
            }),
            LoadKind::Wind {
                sample_periods: Some(n),
            } => {
                for (upper, seconds) in [
                    (true, ranges::WIND_SAMPLE_PERIOD.min),
                    (false, ranges::WIND_SAMPLE_PERIOD.max),
                ] {
                    bounds.push(OmegaBound {
                        omega: per_period * n / seconds,
                        upper,
                        from: Bounded::WindSamplePeriod { periods: n },
                    });
                }
            }
            _ => {}
        }
        bounds
    }

    /// Why `omega` violates `bound`, for the message of [`SweepSetup::check_omega`].
    fn violation(&self, d: &Derived, omega: f64, bound: &OmegaBound) -> String {
        let c = self.point_config(d, omega);
        match bound.from {
            Bounded::CarrierSpeed => format!(
                "at Ω = {} the carrier speed ωc = Ω·ωn/z_r = {} rad/s is above \
                 omega_const's maximum {} rad/s",
                Compact(omega),
                bound_text(c.omega_c, false),
                Compact(ranges::OMEGA_CONST.max)
            ),
            Bounded::Rk4Step { steps } => {
                let (requested, m) = match self.integration {
                    Integration::Rk4 {
                        steps_per_period, ..
                    } => (steps_per_period, self.samples_per_period),
                    Integration::Adaptive { .. } => (steps, 1),
                };
                let most = (c.period / ranges::RK4_STEP.min).floor();
                let remedy = if most >= m as f64 {
                    format!(
                        "or at most --steps-per-period {} at this Ω",
                        (most / m as f64).floor() * m as f64
                    )
                } else {
                    format!("or at most --samples-per-period {most} at this Ω")
                };
                format!(
                    "at Ω = {} the RK4 step T/{steps} = {} s is below rk4_step's minimum \
                     {} s ({steps} steps per mesh period: --steps-per-period {requested} \
                     raised to a multiple of --samples-per-period {m}); {remedy}",
                    Compact(omega),
                    bound_text(c.period / steps as f64, false),
                    Compact(ranges::RK4_STEP.min)
                )
            }
            Bounded::Rk4Count => format!(
                "at Ω = {} the mesh period T = {} s needs more RK4 steps of at most \
                 rk4_step than can be counted",
                Compact(omega),
                Compact(c.period)
            ),
            Bounded::CyclicFrequency { ratio } => format!(
                "at Ω = {} the load frequency --fluct-ratio {} × f_mesh = {} Hz is above \
                 cyclic_frequency's maximum {} Hz; or at most --fluct-ratio {} at this Ω",
                Compact(omega),
                Compact(ratio),
                bound_text(c.params.cyclic_frequency, false),
                Compact(ranges::CYCLIC_FREQUENCY.max),
                bound_text(ranges::CYCLIC_FREQUENCY.max * c.period, false)
            ),
            Bounded::WindSamplePeriod { periods } => {
                let r = ranges::WIND_SAMPLE_PERIOD;
                format!(
                    "at Ω = {} the wind sample period --wind-sample-periods {} × T = {} s is \
                     outside wind_sample_period's range [{}, {}] s; or --wind-sample-periods \
                     in [{}, {}] at this Ω",
                    Compact(omega),
                    Compact(periods),
                    Compact(c.params.wind_sample_period),
                    Compact(r.min),
                    Compact(r.max),
                    bound_text(r.min / c.period, true),
                    bound_text(r.max / c.period, false)
                )
            }
        }
    }

    /// Checks the Ω given by `option` (e.g. `--omega-max`) before anything runs: the
    /// parameters the sweep sets at that Ω (carrier speed, RK4 step, cyclic
    /// frequency, wind sample period) must be in their ranges. A refusal names the
    /// option, its value and its allowed range (those of the parameters translated
    /// into Ω), and why.
    pub fn check_omega(&self, omega: f64, option: &str) -> Result<(), CliError> {
        let d = Derived::new(&self.params)?;
        let bounds = self.omega_bounds(&d);
        let violated = bounds.iter().find(|b| {
            if b.upper {
                omega > b.omega || omega.is_nan() || b.omega.is_nan()
            } else {
                omega < b.omega || omega.is_nan() || b.omega.is_nan()
            }
        });
        if let Some(bound) = violated {
            let hi = bounds
                .iter()
                .filter(|b| b.upper)
                .fold(f64::INFINITY, |hi, b| hi.min(b.omega));
            let lo = bounds
                .iter()
                .filter(|b| !b.upper)
                .fold(0.0_f64, |lo, b| lo.max(b.omega));
            let range = if lo > hi {
                "no value with these options".to_string()
            } else if lo > 0.0 {
                format!("[{}, {}]", bound_text(lo, true), bound_text(hi, false))
            } else {
                format!("(0, {}]", bound_text(hi, false))
            };
            return Err(CliError::Usage(format!(
                "{option} {}: allowed {range}; {}",
                Compact(omega),
                self.violation(&d, omega, bound)
            )));
        }
        // The point's parameters as the run will check them.
        let c = self.point_config(&d, omega);
        c.settings
            .check()
            .and_then(|()| Derived::new(&c.params).map(|_| ()))
            .map_err(|e| CliError::Usage(format!("{option} {}: {e}", Compact(omega))))
    }

    /// [`SweepSetup::check_omega`] for both ends of `grid` (`--omega-min`,
    /// `--omega-max`), and the RK4 step at every Ω of it when `rk4_step` is below
    /// twice its minimum (only then can a whole number of steps per period make the
    /// step shorter than the minimum between the ends).
    pub fn check_grid(&self, grid: &OmegaGrid) -> Result<(), CliError> {
        // The values given (the last grid point may differ from --omega-max in its
        // last bit).
        self.check_omega(grid.min, "--omega-min")?;
        if grid.points > 1 {
            self.check_omega(grid.max, "--omega-max")?;
        }
        if let Integration::Rk4 { max_step, .. } = self.integration {
            if max_step < 2.0 * ranges::RK4_STEP.min {
                let d = Derived::new(&self.params)?;
                for i in 0..grid.points {
                    let omega = grid.at(i);
                    let c = self.point_config(&d, omega);
                    if c.settings.rk4_step < ranges::RK4_STEP.min {
                        return Err(CliError::Usage(format!(
                            "at Ω = {} of the grid the RK4 step {} s (the mesh period in \
                             {} steps of at most rk4_step = {} s, a multiple of \
                             --samples-per-period {}) is below rk4_step's minimum {} s; \
                             raise rk4_step (--set rk4_step=…) or lower \
                             --samples-per-period",
                            Compact(omega),
                            Compact(c.settings.rk4_step),
                            self.rk4_steps(c.period).unwrap_or(0),
                            Compact(max_step),
                            self.samples_per_period,
                            Compact(ranges::RK4_STEP.min)
                        )));
                    }
                }
            }
        }
        Ok(())
    }

    /// Bytes of samples one point holds while it runs: the Poincaré points of both
    /// meshes (16 bytes each per sampled period) and, with
    /// [`SweepSetup::keep_series`], the series of both meshes (16 bytes each per
    /// sample).
    pub fn sample_bytes(&self) -> f64 {
        let sampled = self.sampled as f64;
        let series = if self.keep_series {
            sampled * self.samples_per_period as f64
        } else {
            0.0
        };
        32.0 * (sampled + series)
    }
}

/// The worker threads of a sweep on `threads` (all cores if `None`).
pub fn workers(threads: Option<usize>) -> usize {
    threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

impl Point<'_> {
    /// From the start of period `from` (the simulation's state), runs to period
    /// `record` and records `sampled` periods from there, with the Lyapunov exponent
    /// if requested (per second); leaves the simulation on the fiducial trajectory
    /// at the end.
    fn window(
        &mut self,
        derived: &Derived,
        from: usize,
        record: usize,
    ) -> Result<(Recorder, Option<LyapunovEstimate>), CliError> {
        let setup = self.setup;
        let period = self.period;
        let align = setup.lyapunov_align(record - from);
        for k in from..record - align {
            self.advance_period(k, PeriodRun::Whole)?;
        }
        let mut rec = Recorder::new(setup)?;
        if !setup.lyapunov {
            for k in record..record + setup.sampled {
                self.advance_period(k, PeriodRun::Sampled(Some(&mut rec)))?;
            }
            return Ok((rec, None));
        }
        let rigid = RigidBody::new(derived);
        let start = record - align;
        let y0 = *self.sim.state();
        let (c0, p0) = rigid.invariants(&y0);
        let t_start = self.time(start);
        let length = setup.length_scale(derived);
        let mut components = vec![index::W_S];
        components.extend((0..PLANETS).map(|i| index::W_P + i));
        components.push(index::DW_S);
        components.extend((0..PLANETS).map(|i| index::DW_P + i));
        let scales = (0..components.len())
            .map(|c| {
                if c <= PLANETS {
                    length
                } else {
                    length * derived.omega_n
                }
            })
            .collect();
        let lp = LyapunovParams {
            d0: match setup.integration {
                Integration::Rk4 { .. } => LYAPUNOV_D0,
                Integration::Adaptive { rtol, .. } => (100.0 * rtol).max(LYAPUNOV_D0),
            },
            renorm_interval: period,
            // Half a period short of the whole numbers, so that the helper's
            // rounding up gives exactly `align` and `sampled` intervals.
            transient: if align == 0 {
                0.0
            } else {
                (align as f64 - 0.5) * period
            },
            duration: (setup.sampled as f64 - 0.5) * period,
            metric: DistanceMetric::new(components, scales),
        };
        // The fiducial's nominal carrier angle at the start of the interval being
        // advanced (the fiducial goes first), and its state at the end.
        let mut fiducial_theta_nom = y0[index::THETA_NOM];
        let mut fiducial_end = (t_start, y0);
        let omega = self.omega;
        let estimate = largest_lyapunov_tracked(
            |y: &mut State, t_from, _t_to, which| {
                let k = (t_from / period).round() as usize;
                match which {
                    Trajectory::Fiducial => fiducial_theta_nom = y[index::THETA_NOM],
                    Trajectory::Perturbed => {
                        rigid.project(y, fiducial_theta_nom, c0 + p0 * (t_from - t_start), p0)
                    }
                }
                let t = self.time(k);
                set_state(&mut self.sim, t, y);
                let how = match which {
                    _ if k < record => PeriodRun::Whole,
                    Trajectory::Fiducial => PeriodRun::Sampled(Some(&mut rec)),
                    Trajectory::Perturbed => PeriodRun::Sampled(None),
                };
                self.advance_period(k, how)?;
                *y = *self.sim.state();
                if which == Trajectory::Fiducial {
                    fiducial_end = (self.time(k + 1), *y);
                }
                Ok::<(), CliError>(())
            },
            t_start,
            y0,
            &lp,
        )
        .map_err(|e| match e {
            LyapunovError::Step(e) => e,
            e => CliError::Solver(format!("Lyapunov exponent at Ω = {omega}: {e}")),
        })?;
        set_state(&mut self.sim, fiducial_end.0, &fiducial_end.1);
        Ok((rec, Some(estimate)))
    }
}

/// Runs `setup` at every Ω of `grid` on `threads` worker threads (all cores if
/// `None`), each worker taking the next Ω as soon as it is free; every result is
/// `map`ped on its worker (e.g. to a spectrum) and handed to `consume` in Ω order
/// with its index, on the calling thread, then dropped. At most [`SWEEP_WINDOW`]
/// results per worker wait to be handed on, so memory is bounded whatever the grid
/// size ([`super::ordered`]). The first error in Ω order is returned.
pub fn sweep<T: Send>(
    setup: &SweepSetup,
    grid: &OmegaGrid,
    threads: Option<usize>,
    map: impl Fn(PointResult) -> T + Sync,
    consume: impl FnMut(usize, T) -> Result<(), CliError>,
) -> Result<(), CliError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(workers(threads))
        .build()
        .map_err(|e| CliError::Usage(format!("thread pool: {e}")))?;
    let window = SWEEP_WINDOW * pool.current_num_threads();
    let bar = Progress::new("Ω sweep", "Ω", grid.points as u64);
    let outcome = for_each_in_order(
        &pool,
        grid.points,
        window,
        |i| {
            let r = setup.run_point(grid.at(i)).map(&map);
            bar.inc(1);
            r
        },
        consume,
    );
    bar.finish();
    outcome
}

/// The direction of a continuation in Ω.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// Increasing Ω.
    Up,
    /// Decreasing Ω.
    Down,
}

impl Direction {
    /// `up` or `down`.
    pub fn label(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::Down => "down",
        }
    }
}

/// A continuation over `grid` in `direction`: the first Ω starts from the quasi-static
/// equilibrium, every further Ω from the end state of the previous one (continued
/// from the mesh period nearest to its end time, so the load and mesh phase run on),
/// so that coexisting attractors show as jumps and hysteresis between the two
/// directions. Sequential by nature; results in the order run.
pub fn continuation(
    setup: &SweepSetup,
    grid: &OmegaGrid,
    direction: Direction,
) -> Result<Vec<PointResult>, CliError> {
    let order: Vec<usize> = match direction {
        Direction::Up => (0..grid.points).collect(),
        Direction::Down => (0..grid.points).rev().collect(),
    };
    let mut results: Vec<PointResult> = Vec::with_capacity(grid.points);
    let bar = Progress::new(
        &format!("continuation {}", direction.label()),
        "Ω",
        grid.points as u64,
    );
    for i in order {
        let r = setup.run_point_from(grid.at(i), results.last().map(|r| &r.end), None)?;
        bar.inc(1);
        results.push(r);
    }
    bar.finish();
    Ok(results)
}
