//! Hub-height longitudinal wind speed v(t), a pure function of (parameters, seed, t).
//!
//! Time is cut into segments of `segment_length` T = 600 s (a 10-minute mean each).
//! Segment j (j = ⌊t/T⌋) has the mean V_j and the turbulence u_j(τ), τ = t − jT:
//!
//! * V_j: two-parameter Weibull by inverse CDF, `V = c (−ln(1 − U))^(1/k)`, with the
//!   first uniform U of segment j's random stream (k = 4.5065, c = 13.1485 as in the gear
//!   model's spec, §2); in mode `fixed_mean` V_j = `v_mean` for every j.
//! * u_j: a Gaussian stationary process with the IEC 61400-1 Kaimal (ed. 3, annex B;
//!   ed. 4, annex C)
//!   spectrum of the longitudinal component and the normal turbulence model (NTM),
//!
//!   ```text
//!   S(f) = 4 σ² (L/V) / (1 + 6 f L/V)^(5/3),   L = 8.1 Λ1,  Λ1 = 42 m (hub height ≥ 60 m)
//!   σ    = I_ref (0.75 V + 5.6)                 I_ref = 0.16 / 0.14 / 0.12 (class A / B / C)
//!   ```
//!
//!   synthesised on the grid τ_n = n Δt (Δt = `grid_step`, N = T/Δt points) as a sum of
//!   harmonics f_k = k/T, k = 1 … N/2 − 1, with independent normal cosine and sine
//!   amplitudes a_k, b_k ~ N(0, s_k²), `s_k² = γ S(f_k)/T`, evaluated by one inverse FFT
//!   (`rustfft`). At V = 10 m/s the harmonics' variances Σ_k S(f_k)/T are 88.7 % of
//!   the Kaimal variance (the integral over the band 1/T … 1/(2Δt) is 81.3 %, 17.7 %
//!   lying below 1/T and 1.0 % above 5 Hz); the factor γ = σ² / Σ_k S(f_k)/T restores the
//!   NTM standard deviation σ for the 10-minute record (as TurbSim's IEC scaling of the
//!   hub-point record does). So E\[u²\] = σ² and the one-sided spectrum is γ S(f) on the
//!   grid frequencies.
//! * Between grid points v is interpolated linearly; u_j is periodic with period T.
//!
//! Segment boundaries: over the first `blend_time` T_b seconds of segment j ≥ 1 the
//! wind is a linear cross-fade from the previous segment (continued periodically) to
//! the new one, `v = (1 − w)(V_{j−1} + u_{j−1}(τ)) + w (V_j + u_j(τ))`, w = τ/T_b, so v(t)
//! is continuous everywhere (at t = jT it equals the end of segment j − 1). During the
//! blend the turbulence variance dips to (w² + (1 − w)²)σ² (2/3 on average, over T_b of
//! every T). The wind speed is limited to v ≥ 0.
//!
//! Random numbers: ChaCha20 (`rand_chacha`, the RFC 8439 block function with a 64-bit
//! stream and a 64-bit block counter) keyed with the seed (its 8 little-endian bytes,
//! the other 24 key bytes zero), stream = j (as u64), word position 0. Uniforms are
//! `(x >> 11 + 0.5)·2⁻⁵³` of consecutive 64-bit outputs x; normals are Box–Muller
//! pairs. Draw order in a stream: U for V_j, then (a_k, b_k) for k = 1, 2, …. So a
//! segment is addressed directly by its counter and v(t) does not depend on the
//! communication step, the call pattern or earlier calls.
//!
//! Mode `steady`: v = `v_mean` at all times (turbulence off), for the steady-wind
//! system tests (6, 9, 12, 18 m/s).

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha20Rng;
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;
use std::fmt;

use parameter_range::check;
pub use parameter_range::ParameterError;

/// How the wind is made (Integer parameter `mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WindMode {
    /// 0: constant `v_mean`, no turbulence.
    Steady,
    /// 1: turbulence about the constant mean `v_mean`.
    FixedMean,
    /// 2: turbulence about Weibull 10-minute means (default).
    Weibull,
}

impl WindMode {
    /// The mode from its Integer code 0, 1, 2.
    pub fn from_code(code: i32) -> Result<Self, ParameterError> {
        match code {
            0 => Ok(Self::Steady),
            1 => Ok(Self::FixedMean),
            2 => Ok(Self::Weibull),
            _ => Err(ParameterError {
                name: "mode",
                value: f64::from(code),
                min: 0.0,
                max: 2.0,
                rule: None,
            }),
        }
    }
}

/// IEC 61400-1 turbulence category.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TurbulenceClass {
    /// A: I_ref = 0.16.
    A,
    /// B: I_ref = 0.14.
    B,
    /// C: I_ref = 0.12.
    C,
}

impl TurbulenceClass {
    /// Reference turbulence intensity I_ref (IEC 61400-1 ed. 3, table 1).
    pub fn i_ref(self) -> f64 {
        match self {
            Self::A => 0.16,
            Self::B => 0.14,
            Self::C => 0.12,
        }
    }
}

/// Wind parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct WindParams {
    /// Mode.
    pub mode: WindMode,
    /// Mean (steady and fixed-mean modes) \[m/s\].
    pub v_mean: f64,
    /// Weibull shape k \[-\].
    pub weibull_k: f64,
    /// Weibull scale c \[m/s\].
    pub weibull_c: f64,
    /// Reference turbulence intensity I_ref \[-\].
    pub i_ref: f64,
    /// Longitudinal turbulence scale parameter Λ1 \[m\].
    pub lambda1: f64,
    /// Seed.
    pub seed: u64,
    /// Segment length T \[s\].
    pub segment_length: f64,
    /// Synthesis grid step Δt \[s\] (T/Δt must be an even integer).
    pub grid_step: f64,
    /// Cross-fade time at segment starts T_b \[s\].
    pub blend_time: f64,
}

impl Default for WindParams {
    fn default() -> Self {
        Self {
            mode: WindMode::Weibull,
            v_mean: 12.0,
            weibull_k: 4.5065,
            weibull_c: 13.1485,
            i_ref: TurbulenceClass::B.i_ref(),
            lambda1: 42.0,
            seed: 1,
            segment_length: 600.0,
            grid_step: 0.1,
            blend_time: 10.0,
        }
    }
}

impl WindParams {
    /// Value of the parameter with the given interface name (Integer parameters as
    /// f64); `None` for an unknown name.
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "mode" => match self.mode {
                WindMode::Steady => 0.0,
                WindMode::FixedMean => 1.0,
                WindMode::Weibull => 2.0,
            },
            "v_mean" => self.v_mean,
            "weibull_k" => self.weibull_k,
            "weibull_c" => self.weibull_c,
            "I_ref" => self.i_ref,
            "Lambda1" => self.lambda1,
            "seed" => self.seed as f64,
            "segment_length" => self.segment_length,
            "grid_step" => self.grid_step,
            "blend_time" => self.blend_time,
            _ => return None,
        })
    }

    /// Sets the parameter with the given interface name (Integer parameters as f64);
    /// `false` for an unknown name or a value the parameter's type cannot hold (`mode`
    /// other than 0, 1, 2; `seed` not an integer in \[0, 2³¹ − 1\], the range of an FMI
    /// Integer). Call [`Self::validate`] afterwards for the ranges.
    pub fn set(&mut self, name: &str, value: f64) -> bool {
        match name {
            "mode" if value.fract() == 0.0 && (0.0..=2.0).contains(&value) => {
                self.mode = WindMode::from_code(value as i32).expect("checked code")
            }
            "v_mean" => self.v_mean = value,
            "weibull_k" => self.weibull_k = value,
            "weibull_c" => self.weibull_c = value,
            "I_ref" => self.i_ref = value,
            "Lambda1" => self.lambda1 = value,
            "seed" if value.fract() == 0.0 && (0.0..=2_147_483_647.0).contains(&value) => {
                self.seed = value as u64
            }
            "segment_length" => self.segment_length = value,
            "grid_step" => self.grid_step = value,
            "blend_time" => self.blend_time = value,
            _ => return false,
        }
        true
    }

    /// Checks every parameter against its declared range.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check("v_mean", self.v_mean, 0.0, 60.0)?;
        check("weibull_k", self.weibull_k, 0.5, 20.0)?;
        check("weibull_c", self.weibull_c, 0.1, 60.0)?;
        check("I_ref", self.i_ref, 0.0, 0.5)?;
        check("Lambda1", self.lambda1, 1.0, 1000.0)?;
        check("segment_length", self.segment_length, 10.0, 7200.0)?;
        check("grid_step", self.grid_step, 0.001, 1.0)?;
        check(
            "blend_time",
            self.blend_time,
            0.0,
            0.5 * self.segment_length,
        )?;
        let n = self.segment_length / self.grid_step;
        if (n - n.round()).abs() > 1e-6 * n
            || !(n.round() as u64).is_multiple_of(2)
            || n.round() > 1e7
        {
            return Err(ParameterError {
                name: "grid_step",
                value: self.grid_step,
                min: 0.001,
                max: 1.0,
                rule: Some(
                    "segment_length / grid_step must be an even whole number of grid \
                     points, at most 10,000,000",
                ),
            });
        }
        Ok(())
    }

    /// Grid points per segment N.
    pub fn points(&self) -> usize {
        (self.segment_length / self.grid_step).round() as usize
    }

    /// NTM standard deviation σ(V) = I_ref (0.75 V + 5.6) \[m/s\].
    pub fn sigma(&self, v_mean: f64) -> f64 {
        self.i_ref * (0.75 * v_mean + 5.6)
    }

    /// Kaimal spectrum S(f) \[m²/s² per Hz\] at mean V.
    pub fn kaimal(&self, f: f64, v_mean: f64) -> f64 {
        let l = 8.1 * self.lambda1;
        let s = self.sigma(v_mean);
        4.0 * s * s * (l / v_mean) / (1.0 + 6.0 * f * l / v_mean).powf(5.0 / 3.0)
    }

    /// Scale γ = σ² / Σ_k S(f_k)/T of the synthesised band at mean V.
    pub fn band_scale(&self, v_mean: f64) -> f64 {
        let df = 1.0 / self.segment_length;
        let band: f64 = (1..self.points() / 2)
            .map(|k| self.kaimal(k as f64 * df, v_mean) * df)
            .sum();
        self.sigma(v_mean).powi(2) / band
    }
}

/// Uniform in (0, 1) from a 64-bit word.
fn uniform(rng: &mut ChaCha20Rng) -> f64 {
    ((rng.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// One synthesised segment.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Segment index j.
    pub index: i64,
    /// 10-minute mean V_j \[m/s\].
    pub mean: f64,
    /// NTM standard deviation σ(V_j) \[m/s\].
    pub sigma: f64,
    /// Turbulence u_j on the grid, N values (periodic).
    pub turbulence: Vec<f64>,
}

/// The wind field: segment synthesis with a small cache (the values do not depend on
/// the cache).
pub struct WindField {
    params: WindParams,
    cache: Vec<Segment>,
    planner: FftPlanner<f64>,
}

impl fmt::Debug for WindField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("WindField")
            .field("params", &self.params)
            .finish()
    }
}

impl Clone for WindField {
    fn clone(&self) -> Self {
        Self {
            params: self.params.clone(),
            cache: self.cache.clone(),
            planner: FftPlanner::new(),
        }
    }
}

impl WindField {
    /// New field.
    pub fn new(params: WindParams) -> Result<Self, ParameterError> {
        params.validate()?;
        Ok(Self {
            params,
            cache: Vec::new(),
            planner: FftPlanner::new(),
        })
    }

    /// Parameters in use.
    pub fn params(&self) -> &WindParams {
        &self.params
    }

    fn stream(&self, j: i64) -> ChaCha20Rng {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&self.params.seed.to_le_bytes());
        let mut rng = ChaCha20Rng::from_seed(key);
        rng.set_stream(j as u64);
        rng.set_word_pos(0);
        rng
    }

    /// 10-minute mean of segment j \[m/s\].
    pub fn segment_mean(&self, j: i64) -> f64 {
        let p = &self.params;
        match p.mode {
            WindMode::Steady | WindMode::FixedMean => p.v_mean,
            WindMode::Weibull => {
                let u = uniform(&mut self.stream(j));
                p.weibull_c * (-(1.0 - u).ln()).powf(1.0 / p.weibull_k)
            }
        }
    }

    /// Synthesises segment j (no cache).
    pub fn synthesise(&mut self, j: i64) -> Segment {
        let p = self.params.clone();
        let n = p.points();
        let mut rng = self.stream(j);
        let u0 = uniform(&mut rng);
        let mean = match p.mode {
            WindMode::Weibull => p.weibull_c * (-(1.0 - u0).ln()).powf(1.0 / p.weibull_k),
            _ => p.v_mean,
        };
        let sigma = p.sigma(mean);
        if p.mode == WindMode::Steady || sigma == 0.0 || mean <= 0.0 {
            return Segment {
                index: j,
                mean,
                sigma,
                turbulence: vec![0.0; n],
            };
        }
        let df = 1.0 / p.segment_length;
        let gamma = p.band_scale(mean);
        let mut buf = vec![Complex::new(0.0, 0.0); n];
        for k in 1..n / 2 {
            let s = (gamma * p.kaimal(k as f64 * df, mean) * df).sqrt();
            let (u1, u2) = (uniform(&mut rng), uniform(&mut rng));
            let r = (-2.0 * u1.ln()).sqrt();
            let phase = 2.0 * std::f64::consts::PI * u2;
            let (a, b) = (s * r * phase.cos(), s * r * phase.sin());
            buf[k] = Complex::new(0.5 * a, -0.5 * b);
            buf[n - k] = Complex::new(0.5 * a, 0.5 * b);
        }
        self.planner.plan_fft_inverse(n).process(&mut buf);
        Segment {
            index: j,
            mean,
            sigma,
            turbulence: buf.iter().map(|c| c.re).collect(),
        }
    }

    fn segment(&mut self, j: i64) -> &Segment {
        if let Some(pos) = self.cache.iter().position(|s| s.index == j) {
            return &self.cache[pos];
        }
        let seg = self.synthesise(j);
        if self.cache.len() >= 3 {
            self.cache.remove(0);
        }
        self.cache.push(seg);
        self.cache.last().expect("just pushed")
    }

    /// Mean plus turbulence of segment j at local time τ ∈ [0, T) (linear interpolation,
    /// periodic).
    fn raw(&mut self, j: i64, tau: f64) -> f64 {
        let dt = self.params.grid_step;
        let seg = self.segment(j);
        let n = seg.turbulence.len();
        let x = tau / dt;
        let i = x.floor();
        let frac = x - i;
        let i0 = (i as i64).rem_euclid(n as i64) as usize;
        let i1 = (i0 + 1) % n;
        seg.mean + (1.0 - frac) * seg.turbulence[i0] + frac * seg.turbulence[i1]
    }

    /// Wind speed v(t) \[m/s\].
    pub fn speed(&mut self, t: f64) -> f64 {
        let p = &self.params;
        if p.mode == WindMode::Steady {
            return p.v_mean;
        }
        let (seg_len, blend) = (p.segment_length, p.blend_time);
        let j = (t / seg_len).floor() as i64;
        let tau = t - j as f64 * seg_len;
        let v_new = self.raw(j, tau);
        let v = if j >= 1 && tau < blend {
            let w = tau / blend;
            let v_old = self.raw(j - 1, tau);
            (1.0 - w) * v_old + w * v_new
        } else {
            v_new
        };
        v.max(0.0)
    }
}

/// Outputs of the wind model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindOutputs {
    /// Wind speed v \[m/s\].
    pub speed: f64,
    /// Mean of the current segment \[m/s\].
    pub mean: f64,
    /// NTM standard deviation of the current segment \[m/s\] (0 in steady mode).
    pub sigma: f64,
    /// Current segment index.
    pub segment: i64,
}

/// Wind model instance: time plus the field.
#[derive(Debug, Clone)]
pub struct Wind {
    field: WindField,
    time: f64,
}

impl Wind {
    /// New instance at t = 0.
    pub fn new(params: WindParams) -> Result<Self, ParameterError> {
        Ok(Self {
            field: WindField::new(params)?,
            time: 0.0,
        })
    }

    /// Simulation time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Sets the time (FMU-state restore or a new start time).
    pub fn set_time(&mut self, t: f64) {
        self.time = t;
    }

    /// Advances the time by `dt` > 0.
    pub fn step(&mut self, dt: f64) {
        assert!(
            dt > 0.0 && dt.is_finite(),
            "step size must be positive and finite"
        );
        self.time += dt;
    }

    /// Outputs at the current time.
    pub fn outputs(&mut self) -> WindOutputs {
        let t = self.time;
        let p = self.field.params().clone();
        let j = (t / p.segment_length).floor() as i64;
        let mean = self.field.segment_mean(j);
        let sigma = if p.mode == WindMode::Steady {
            0.0
        } else {
            p.sigma(mean)
        };
        WindOutputs {
            speed: self.field.speed(t),
            mean,
            sigma,
            segment: j,
        }
    }

    /// The field (for direct queries v(t)).
    pub fn field_mut(&mut self) -> &mut WindField {
        &mut self.field
    }
}
