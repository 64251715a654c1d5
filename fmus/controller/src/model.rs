//! Discrete baseline controller (Jonkman et al. 2009, NREL/TP-500-38060, §7 and the
//! DISCON source of its Appendix), executed once per communication step `dt`: it
//! samples the measured generator speed at the beginning of the step and holds the
//! commands it computes from it until the next step.
//!
//! Generator-speed filter (§7.1): first-order low-pass, corner f_c = 0.25 Hz, discretised
//! exactly for a sample held over the step (zero-order hold):
//!
//! ```text
//! α = exp(−2π f_c dt),   ω_f ← (1 − α) ω_meas + α ω_f
//! ```
//!
//! Generator torque (§7.2), of the filtered speed ω_f (high-speed side):
//!
//! ```text
//! region 1   ω_f ≤ ω_1            T = 0
//! region 1½  ω_1 < ω_f < ω_2      T = k ω_2² (ω_f − ω_1)/(ω_2 − ω_1)
//! region 2   ω_2 ≤ ω_f < ω_t      T = k ω_f²
//! region 2½  ω_t ≤ ω_f < ω_rated  T = s (ω_f − ω_sync)      s = (P/ω_rated)/(ω_rated − ω_sync)
//! region 3   ω_f ≥ ω_rated or θ ≥ θ_min + 1°:  T = P/ω_f  (constant power; or T = P/ω_rated
//!            with `constant_torque_region3`)
//! ```
//!
//! with ω_sync = ω_rated/(1 + slip/100) and ω_t the intersection of k ω² with the
//! region-2½ line; P is the rated mechanical power. The command is limited to
//! `max_torque` and to the rate `max_torque_rate` (baseline: 10 % above rated torque,
//! 15 kN·m/s scaled by the rated torque). One difference from the baseline's control
//! laws (its breakpoints are re-tuned, `docs/DRIVETRAIN.md`): its
//! torque law's rated speed is 99 % of the pitch controller's set-point
//! (`VS_RtGnSp` = 0.99 `PC_RefSpd`, so ω_sync = 0.99 ω_rated/1.1 and torque region 3
//! starts just below the speed the pitch loop holds); here both are ω_rated, so the
//! torque law reaches its region 3 at the pitch set-point itself.
//!
//! Collective pitch (§7.3): gain-scheduled PI on the filtered speed error
//! e = ω_f − ω_rated, GK = 1/(1 + θ_s/θ_K) with θ the previous pitch command and
//! θ_s = clamp(θ, 0, θ_schedule_max) (the pitch range of the tuning's fit),
//!
//! ```text
//! I ← clamp(I + e dt, θ_min/(GK K_I), θ_max/(GK K_I))          (anti-windup)
//! θ_PI = clamp(GK (K_P e + K_I I), θ_min, θ_max)
//! θ ← clamp(θ + clamp(θ_PI − θ, −r dt, r dt), θ_min, θ_max)     (rate limit r = 8°/s)
//! ```

use crate::tuning::{Tuning, TurbineData};

use parameter_range::check;
pub use parameter_range::ParameterError;

/// Operating region of the torque law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Region {
    /// Below cut-in speed: no torque.
    One,
    /// Linear start-up ramp.
    OneHalf,
    /// Optimal tip-speed ratio, T = k ω².
    Two,
    /// Slip line towards rated torque.
    TwoHalf,
    /// Rated power (pitch control active).
    Three,
}

impl Region {
    /// The region as a number: 1, 1.5, 2, 2.5, 3.
    pub fn number(self) -> f64 {
        match self {
            Region::One => 1.0,
            Region::OneHalf => 1.5,
            Region::Two => 2.0,
            Region::TwoHalf => 2.5,
            Region::Three => 3.0,
        }
    }
}

/// Controller parameters (speeds on the generator side, angles in rad).
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerParams {
    /// Corner frequency of the speed filter \[Hz\] (baseline: 0.25).
    pub filter_corner: f64,
    /// Rated generator speed \[rad/s\] (WindPACT: 1800 rpm).
    pub rated_speed: f64,
    /// Rated mechanical power \[W\] (1.5 MW / 0.95).
    pub rated_power: f64,
    /// Region-2 torque constant k \[N·m/(rad/s)²\].
    pub k_opt: f64,
    /// Cut-in generator speed ω_1 (end of region 1) \[rad/s\].
    pub cut_in_speed: f64,
    /// Start of region 2, ω_2 \[rad/s\].
    pub region2_speed: f64,
    /// Rated slip of the region-2½ line \[%\] (baseline: 10).
    pub slip_percent: f64,
    /// Use constant torque instead of constant power in region 3.
    pub constant_torque_region3: bool,
    /// Maximum torque \[N·m\].
    pub max_torque: f64,
    /// Maximum torque rate \[N·m/s\].
    pub max_torque_rate: f64,
    /// Proportional gain at zero pitch \[rad/(rad/s)\].
    pub kp: f64,
    /// Integral gain at zero pitch \[1/s · rad/(rad/s)\].
    pub ki: f64,
    /// Pitch angle at which the sensitivity doubles θ_K \[rad\].
    pub theta_k: f64,
    /// Upper end of the gain schedule's pitch range θ_s \[rad\] (held above).
    pub pitch_schedule_max: f64,
    /// Minimum pitch θ_min \[rad\] (0).
    pub pitch_min: f64,
    /// Maximum pitch θ_max \[rad\] (90°).
    pub pitch_max: f64,
    /// Maximum pitch rate \[rad/s\] (8°/s).
    pub pitch_rate_max: f64,
    /// Initial pitch \[rad\] (the integrator is initialised to hold it).
    pub pitch_start: f64,
    /// Initial filtered generator speed \[rad/s\].
    pub speed_start: f64,
}

impl ControllerParams {
    /// Value of the parameter with the given interface name (Integer parameters as
    /// f64); `None` for an unknown name.
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "filter_corner" => self.filter_corner,
            "rated_speed" => self.rated_speed,
            "rated_power" => self.rated_power,
            "k_opt" => self.k_opt,
            "cut_in_speed" => self.cut_in_speed,
            "region2_speed" => self.region2_speed,
            "slip_percent" => self.slip_percent,
            "constant_torque_region3" => f64::from(u8::from(self.constant_torque_region3)),
            "max_torque" => self.max_torque,
            "max_torque_rate" => self.max_torque_rate,
            "kp" => self.kp,
            "ki" => self.ki,
            "theta_k" => self.theta_k,
            "pitch_schedule_max" => self.pitch_schedule_max,
            "pitch_min" => self.pitch_min,
            "pitch_max" => self.pitch_max,
            "pitch_rate_max" => self.pitch_rate_max,
            "pitch_start" => self.pitch_start,
            "speed_start" => self.speed_start,
            _ => return None,
        })
    }

    /// Sets the parameter with the given interface name (Integer parameters as f64);
    /// `false` for an unknown name or a value the parameter's type cannot hold (a
    /// fraction or negative count for an Integer, other than 0/1 for a switch). Call
    /// [`Self::validate`] afterwards for the ranges.
    pub fn set(&mut self, name: &str, value: f64) -> bool {
        match name {
            "filter_corner" => self.filter_corner = value,
            "rated_speed" => self.rated_speed = value,
            "rated_power" => self.rated_power = value,
            "k_opt" => self.k_opt = value,
            "cut_in_speed" => self.cut_in_speed = value,
            "region2_speed" => self.region2_speed = value,
            "slip_percent" => self.slip_percent = value,
            "constant_torque_region3" if value == 0.0 || value == 1.0 => {
                self.constant_torque_region3 = value == 1.0
            }
            "max_torque" => self.max_torque = value,
            "max_torque_rate" => self.max_torque_rate = value,
            "kp" => self.kp = value,
            "ki" => self.ki = value,
            "theta_k" => self.theta_k = value,
            "pitch_schedule_max" => self.pitch_schedule_max = value,
            "pitch_min" => self.pitch_min = value,
            "pitch_max" => self.pitch_max = value,
            "pitch_rate_max" => self.pitch_rate_max = value,
            "pitch_start" => self.pitch_start = value,
            "speed_start" => self.speed_start = value,
            _ => return false,
        }
        true
    }
    /// Parameters of the re-tuned 1.5 MW controller (see docs/DRIVETRAIN.md).
    pub fn from_tuning(data: &TurbineData, tuning: &Tuning) -> Self {
        let rated_speed = data.rated_generator_speed;
        let rated_torque = data.rated_mechanical_power / rated_speed;
        Self {
            filter_corner: 0.25,
            rated_speed,
            rated_power: data.rated_mechanical_power,
            k_opt: tuning.k_opt,
            cut_in_speed: 0.4 * rated_speed,
            region2_speed: 0.5 * rated_speed,
            slip_percent: 10.0,
            constant_torque_region3: false,
            max_torque: 1.1 * rated_torque,
            max_torque_rate: 15_000.0 / 43_093.55 * rated_torque,
            kp: tuning.kp,
            ki: tuning.ki,
            theta_k: tuning.theta_k,
            pitch_schedule_max: tuning.theta_max,
            pitch_min: 0.0,
            pitch_max: 90f64.to_radians(),
            pitch_rate_max: 8f64.to_radians(),
            pitch_start: 0.0,
            speed_start: rated_speed,
        }
    }

    /// Checks every parameter against its range and the ordering of the speeds.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check("filter_corner", self.filter_corner, 1e-3, 100.0)?;
        check("rated_speed", self.rated_speed, 1.0, 1000.0)?;
        check("rated_power", self.rated_power, 1.0, 1e8)?;
        check("k_opt", self.k_opt, 0.0, 1e6)?;
        check("cut_in_speed", self.cut_in_speed, 0.0, self.rated_speed)?;
        check(
            "region2_speed",
            self.region2_speed,
            self.cut_in_speed + 1e-6,
            self.rated_speed,
        )?;
        check("slip_percent", self.slip_percent, 0.1, 50.0)?;
        check(
            "max_torque",
            self.max_torque,
            self.rated_power / self.rated_speed,
            1e8,
        )?;
        check("max_torque_rate", self.max_torque_rate, 1e-3, 1e9)?;
        check("kp", self.kp, 0.0, 100.0)?;
        check("ki", self.ki, 0.0, 100.0)?;
        check("theta_k", self.theta_k, -100.0, 100.0)?;
        check("pitch_schedule_max", self.pitch_schedule_max, 0.0, 1.6)?;
        // GK must stay positive and finite over the scheduled range.
        let gk_den = 1.0 + self.pitch_schedule_max / self.theta_k;
        if gk_den.is_nan() || gk_den <= 0.1 || self.theta_k.abs() < 1e-3 {
            return Err(ParameterError {
                name: "theta_k",
                value: self.theta_k,
                min: -100.0,
                max: 100.0,
                rule: Some(
                    "|theta_k| must be at least 0.001 and 1 + pitch_schedule_max / theta_k \
                     above 0.1, so that GK stays positive and finite",
                ),
            });
        }
        // Not below 0: the rotor's Cp surface is defined for β ≥ 0 (it evaluates a
        // negative pitch as 0).
        check("pitch_min", self.pitch_min, 0.0, 0.5)?;
        check("pitch_max", self.pitch_max, self.pitch_min, 1.6)?;
        check("pitch_rate_max", self.pitch_rate_max, 1e-4, 1.0)?;
        check(
            "pitch_start",
            self.pitch_start,
            self.pitch_min,
            self.pitch_max,
        )?;
        check("speed_start", self.speed_start, 0.0, 2.0 * self.rated_speed)?;
        // The region-2 curve k ω² must meet the region-2½ line below rated speed, where
        // the line reaches the rated torque: k ω_rated² ≤ T_rated (which also gives the
        // crossing a real root, k ≤ s/(4 ω_sync), as 4 ω_sync (ω_rated − ω_sync) ≤
        // ω_rated²); and region 2 must begin before that crossing ω_t, or region 1½
        // would run into region 2½ with a jump of torque.
        let (rated_torque, _) = self.slip_line();
        check(
            "k_opt",
            self.k_opt,
            0.0,
            rated_torque / self.rated_speed.powi(2),
        )?;
        check(
            "region2_speed",
            self.region2_speed,
            self.cut_in_speed + 1e-6,
            self.transition_speed(),
        )?;
        Ok(())
    }

    /// Synchronous speed of the region-2½ line \[rad/s\].
    pub fn sync_speed(&self) -> f64 {
        self.rated_speed / (1.0 + 0.01 * self.slip_percent)
    }

    /// (rated torque, slope of the region-2½ line).
    fn slip_line(&self) -> (f64, f64) {
        let rated_torque = self.rated_power / self.rated_speed;
        (
            rated_torque,
            rated_torque / (self.rated_speed - self.sync_speed()),
        )
    }

    /// Transition speed ω_t between regions 2 and 2½ \[rad/s\].
    pub fn transition_speed(&self) -> f64 {
        let (_, s) = self.slip_line();
        let k = self.k_opt;
        if k == 0.0 {
            return self.sync_speed();
        }
        (s - (s * (s - 4.0 * k * self.sync_speed())).sqrt()) / (2.0 * k)
    }

    /// The torque law (without rate and maximum limits) and its region, for filtered
    /// speed `w` \[rad/s\] and previous pitch command `pitch` \[rad\].
    pub fn torque_law(&self, w: f64, pitch: f64) -> (f64, Region) {
        let (rated_torque, s25) = self.slip_line();
        if w >= self.rated_speed || pitch >= self.pitch_min + 1f64.to_radians() {
            let t = if self.constant_torque_region3 {
                rated_torque
            } else {
                self.rated_power / w
            };
            (t, Region::Three)
        } else if w <= self.cut_in_speed {
            (0.0, Region::One)
        } else if w < self.region2_speed {
            let slope =
                self.k_opt * self.region2_speed.powi(2) / (self.region2_speed - self.cut_in_speed);
            (slope * (w - self.cut_in_speed), Region::OneHalf)
        } else if w < self.transition_speed() {
            (self.k_opt * w * w, Region::Two)
        } else {
            (s25 * (w - self.sync_speed()), Region::TwoHalf)
        }
    }

    /// Gain-correction factor GK(θ) = 1/(1 + θ_s/θ_K), θ_s = clamp(θ, 0, θ_schedule_max).
    pub fn gain_correction(&self, pitch: f64) -> f64 {
        1.0 / (1.0 + pitch.clamp(0.0, self.pitch_schedule_max) / self.theta_k)
    }
}

/// Controller outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerOutputs {
    /// Generator torque command \[N·m\] (high-speed side).
    pub torque: f64,
    /// Collective pitch command \[rad\].
    pub pitch: f64,
    /// Filtered generator speed \[rad/s\].
    pub filtered_speed: f64,
    /// Region of the torque law.
    pub region: Region,
}

/// The controller's state: everything a step reads besides the parameters and the
/// input (for FMU-state get/set).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ControllerState {
    /// Filtered generator speed \[rad/s\].
    pub filtered_speed: f64,
    /// Integrated speed error \[rad\].
    pub integral: f64,
    /// Last pitch command \[rad\].
    pub pitch: f64,
    /// Last torque command \[N·m\].
    pub torque: f64,
    /// Last region.
    pub region: Region,
}

/// Controller instance.
#[derive(Debug, Clone)]
pub struct Controller {
    params: ControllerParams,
    filtered_speed: f64,
    integral: f64,
    pitch: f64,
    torque: f64,
    region: Region,
}

impl Controller {
    /// New controller: filter at `speed_start`, pitch at `pitch_start` (held by the
    /// integrator), torque command from the torque law at these values.
    pub fn new(params: ControllerParams) -> Result<Self, ParameterError> {
        params.validate()?;
        let gain = params.gain_correction(params.pitch_start) * params.ki;
        // (A start pitch that needs an integral beyond the doubles, with a `ki` near
        // the smallest double, is not held: the integral starts at 0.)
        let integral = match params.pitch_start / gain {
            held if gain > 0.0 && held.is_finite() => held,
            _ => 0.0,
        };
        let (torque, region) = params.torque_law(params.speed_start, params.pitch_start);
        Ok(Self {
            filtered_speed: params.speed_start,
            integral,
            pitch: params.pitch_start,
            torque: torque.min(params.max_torque),
            region,
            params,
        })
    }

    /// Parameters in use.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// Current state.
    pub fn state(&self) -> ControllerState {
        ControllerState {
            filtered_speed: self.filtered_speed,
            integral: self.integral,
            pitch: self.pitch,
            torque: self.torque,
            region: self.region,
        }
    }

    /// Replaces the state.
    pub fn set_state(&mut self, s: ControllerState) {
        self.filtered_speed = s.filtered_speed;
        self.integral = s.integral;
        self.pitch = s.pitch;
        self.torque = s.torque;
        self.region = s.region;
    }

    /// Integrated speed error \[rad\] (the PI's state).
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// One controller execution over `dt` \[s\] with the measured generator speed
    /// `speed` \[rad/s\]; returns the new commands.
    pub fn step(&mut self, dt: f64, speed: f64) -> ControllerOutputs {
        assert!(
            dt > 0.0 && dt.is_finite(),
            "step size must be positive and finite"
        );
        let p = &self.params;
        let alpha = (-2.0 * std::f64::consts::PI * p.filter_corner * dt).exp();
        self.filtered_speed = (1.0 - alpha) * speed + alpha * self.filtered_speed;
        let w = self.filtered_speed;

        // Torque, with the previous pitch command deciding region 3 (as in DISCON).
        let (law, region) = p.torque_law(w, self.pitch);
        let law = law.clamp(0.0, p.max_torque);
        let max_change = p.max_torque_rate * dt;
        self.torque += (law - self.torque).clamp(-max_change, max_change);
        self.region = region;

        // Pitch.
        let gk = p.gain_correction(self.pitch);
        let error = w - p.rated_speed;
        self.integral += error * dt;
        // Anti-windup. `GK·ki` is tested, not `ki`: for a `ki` near the smallest
        // double the product underflows to 0, and the bounds would be 0/0.
        let gain = gk * p.ki;
        if gain > 0.0 {
            self.integral = self.integral.clamp(p.pitch_min / gain, p.pitch_max / gain);
        }
        let demanded = (gk * (p.kp * error + p.ki * self.integral)).clamp(p.pitch_min, p.pitch_max);
        let max_move = p.pitch_rate_max * dt;
        self.pitch = (self.pitch + (demanded - self.pitch).clamp(-max_move, max_move))
            .clamp(p.pitch_min, p.pitch_max);
        self.outputs()
    }

    /// Current outputs.
    pub fn outputs(&self) -> ControllerOutputs {
        ControllerOutputs {
            torque: self.torque,
            pitch: self.pitch,
            filtered_speed: self.filtered_speed,
            region: self.region,
        }
    }
}
