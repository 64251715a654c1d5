//! Generator and converter: the electrical side of the generator, driven by its speed.
//!
//! The generator speed ω_g (the gear model's output: the generator rotor's inertia
//! J_g sits rigidly on the gear's sun, through the rigid high-speed shaft and the ratio
//! of the parallel stages) and the torque command T_cmd (the controller's output) are
//! the inputs; the electromagnetic torque T_em, the generator's load on the high-speed
//! shaft, is the output the gear model takes in return.
//!
//! States: electromagnetic torque T_em \[N·m\] and two energies.
//!
//! ```text
//! τ Ṫ_em  = T_cmd − T_em                  converter torque: first-order lag
//! P_elec = η T_em ω_g  (generating; T_em ω_g / η when motoring)
//! P_loss = T_em ω_g − P_elec
//! Ė_conv = T_em ω_g,  Ė_elec = P_elec,  E_loss = E_conv − E_elec
//! ```
//!
//! `E_conv = ∫ T_em ω_g dt` is the mechanical energy converted (taken from the shaft),
//! `E_elec` the electrical energy delivered and `E_loss` the generator's losses, so
//! `E_conv = E_elec + E_loss` holds by construction.
//!
//! The inputs (ω_g, T_cmd = c) are held constant over a communication step of length
//! h, over which the lag and the energies have closed forms (so any step is exact
//! and stable, however long against τ; a fixed-step RK4 diverged beyond h = 2.79 τ
//! per sub-step):
//!
//! ```text
//! T_em(t)      = c + (T_0 − c) e^(−t/τ)
//! ∫₀ʰ T_em dt  = c h + (T_0 − c) τ (1 − e^(−h/τ))          (by expm1, no cancellation)
//! ΔE_conv      = ω_g ∫₀ʰ T_em dt
//! ΔE_elec      = P_elec's factor (η or 1/η) times ΔE_conv, split at the zero of T_em
//!                t* = τ ln((T_0 − c)/(−c)) where T_em changes sign within the step
//! ```
//!
//! P_elec and P_loss are evaluated at the current speed input (direct feedthrough);
//! T_em and the energies are states.
//!
//! The generator rotor's inertia is not part of this model: it is the parameter
//! `J_gen` of the gear model's shaft-coupled load source. Split from the gear stage
//! across FMUs (the generator integrating its inertia from a held shaft torque), the
//! Jacobi coupling leaves the 8.7 Hz drivetrain mode (damping ratio 0.011) unstable at
//! 0.5–2 ms communication steps (spectral radius 1.00007–1.0047 per step); with the
//! rotor's inertia rigidly on the sun (the high-speed shaft rigid, as in the WindPACT
//! FAST model, which lumps all drivetrain compliance into its low-speed shaft) the
//! loop is stable up to 20 ms.
//!
//! Default numbers:
//! * η = 0.95 (GenEff = 95 %, WindPACT 1.5 MW baseline, FAST certification test 13
//!   ServoDyn input; model properties of Malcolm & Hansen, NREL/SR-500-32495);
//! * τ = 0.02 s: a choice — a converter's torque (current) loop is much faster; 20 ms
//!   smooths a sampled command and keeps the lag far above the controller's 0.25 Hz
//!   speed filter; its corner 1/(2πτ) = 8.0 Hz is near the drivetrain's first
//!   torsional mode (9.3 Hz), which the command does not carry (the torque law reads
//!   the filtered speed).

use parameter_range::check;
pub use parameter_range::ParameterError;

/// Generator parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratorParams {
    /// Converter time constant τ \[s\].
    pub time_constant: f64,
    /// Generator efficiency η \[-\].
    pub efficiency: f64,
    /// Initial electromagnetic torque \[N·m\] (and the initial command).
    pub torque_start: f64,
}

impl Default for GeneratorParams {
    fn default() -> Self {
        Self {
            time_constant: 0.02,
            efficiency: 0.95,
            torque_start: 0.0,
        }
    }
}

impl GeneratorParams {
    /// Value of the parameter with the given interface name; `None` for an unknown
    /// name.
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "tau_conv" => self.time_constant,
            "efficiency" => self.efficiency,
            "T_start" => self.torque_start,
            _ => return None,
        })
    }

    /// Sets the parameter with the given interface name; `false` for an unknown name.
    /// Call [`Self::validate`] afterwards for the ranges.
    pub fn set(&mut self, name: &str, value: f64) -> bool {
        match name {
            "tau_conv" => self.time_constant = value,
            "efficiency" => self.efficiency = value,
            "T_start" => self.torque_start = value,
            _ => return false,
        }
        true
    }
    /// Checks every parameter against its declared range.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check("tau_conv", self.time_constant, 1e-5, 10.0)?;
        check("efficiency", self.efficiency, 0.5, 1.0)?;
        check("T_start", self.torque_start, -1e6, 1e6)?;
        Ok(())
    }

    /// Electrical power \[W\] for electromagnetic torque `torque` at speed `omega`.
    pub fn electrical_power(&self, torque: f64, omega: f64) -> f64 {
        let p = torque * omega;
        if p >= 0.0 {
            self.efficiency * p
        } else {
            p / self.efficiency
        }
    }
}

/// Inputs, held constant over a communication step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorInputs {
    /// Generator speed ω_g \[rad/s\] (gear model output).
    pub omega: f64,
    /// Generator torque command T_cmd \[N·m\] (controller output, high-speed side).
    pub torque_command: f64,
}

/// Integrated states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorState {
    /// Electromagnetic torque T_em \[N·m\].
    pub torque: f64,
    /// ∫ T_em ω_g dt \[J\].
    pub energy_converted: f64,
    /// ∫ P_elec dt \[J\].
    pub energy_electrical: f64,
}

/// Outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorOutputs {
    /// Electromagnetic torque T_em \[N·m\].
    pub torque: f64,
    /// Electrical power at the current speed input \[W\].
    pub electrical_power: f64,
    /// Generator losses at the current speed input \[W\].
    pub losses: f64,
    /// Mechanical energy converted, ∫ T_em ω_g dt \[J\].
    pub energy_converted: f64,
    /// Electrical energy \[J\].
    pub energy_electrical: f64,
    /// Generator losses, cumulative \[J\].
    pub energy_losses: f64,
}

/// Generator model instance.
#[derive(Debug, Clone)]
pub struct Generator {
    params: GeneratorParams,
    state: GeneratorState,
    inputs: GeneratorInputs,
    time: f64,
}

impl Generator {
    /// New generator with T_em = T_start and zero energies; inputs ω_g = 0 and
    /// T_cmd = T_start (a steady state).
    pub fn new(params: GeneratorParams) -> Result<Self, ParameterError> {
        params.validate()?;
        let state = GeneratorState {
            torque: params.torque_start,
            energy_converted: 0.0,
            energy_electrical: 0.0,
        };
        let inputs = GeneratorInputs {
            omega: 0.0,
            torque_command: params.torque_start,
        };
        Ok(Self {
            params,
            state,
            inputs,
            time: 0.0,
        })
    }

    /// Parameters in use.
    pub fn params(&self) -> &GeneratorParams {
        &self.params
    }

    /// Current state.
    pub fn state(&self) -> GeneratorState {
        self.state
    }

    /// Replaces the state.
    pub fn set_state(&mut self, state: GeneratorState) {
        self.state = state;
    }

    /// Current inputs.
    pub fn inputs(&self) -> GeneratorInputs {
        self.inputs
    }

    /// Simulation time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Sets the inputs used by the next step and by [`Generator::outputs`].
    pub fn set_inputs(&mut self, inputs: GeneratorInputs) {
        self.inputs = inputs;
    }

    /// Advances the model by `dt` seconds (dt > 0) with the current inputs, by the
    /// closed forms of the module documentation.
    pub fn step(&mut self, dt: f64) {
        assert!(
            dt > 0.0 && dt.is_finite(),
            "step size must be positive and finite"
        );
        let (p, s) = (&self.params, self.state);
        let (omega, command, tau) = (
            self.inputs.omega,
            self.inputs.torque_command,
            p.time_constant,
        );
        let offset = s.torque - command;
        // ∫ T_em over [0, t] and T_em(t), for t within the step.
        let integral = |t: f64| command * t - offset * tau * (-t / tau).exp_m1();
        let torque = command + offset * (-dt / tau).exp();
        // A sign change of T_em (monotone in t) splits P_elec's factor.
        let crossing = if s.torque * torque < 0.0 {
            tau * (offset / -command).ln()
        } else {
            dt
        };
        let (first, whole) = (integral(crossing.clamp(0.0, dt)), integral(dt));
        self.state = GeneratorState {
            torque,
            energy_converted: s.energy_converted + omega * whole,
            energy_electrical: s.energy_electrical
                + p.electrical_power(first, omega)
                + p.electrical_power(whole - first, omega),
        };
        self.time += dt;
    }

    /// Outputs at the current state and speed input.
    pub fn outputs(&self) -> GeneratorOutputs {
        let p = &self.params;
        let s = self.state;
        let omega = self.inputs.omega;
        let p_elec = p.electrical_power(s.torque, omega);
        GeneratorOutputs {
            torque: s.torque,
            electrical_power: p_elec,
            losses: s.torque * omega - p_elec,
            energy_converted: s.energy_converted,
            energy_electrical: s.energy_electrical,
            energy_losses: s.energy_converted - s.energy_electrical,
        }
    }
}
