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
//! The inputs (ω_g, T_cmd) are held constant over a communication step, which is
//! divided into `substeps` classical RK4 steps; the energies are integrated by the
//! same RK4 stages as T_em, with the held speed (they are then exact for the RK4
//! stages of T_em: ∫ T_em(t) ω_held dt as RK4 integrates it). P_elec and P_loss are
//! evaluated at the current speed input (direct feedthrough); T_em and the energies
//! are states.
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
//!   keeps the command lag well above the drivetrain's first torsional mode and the
//!   controller's 0.25 Hz speed filter while smoothing a sampled command.

use parameter_range::check;
pub use parameter_range::ParameterError;

/// Generator parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratorParams {
    /// Converter time constant τ \[s\].
    pub time_constant: f64,
    /// Generator efficiency η \[-\].
    pub efficiency: f64,
    /// RK4 steps per communication step.
    pub substeps: u32,
    /// Initial electromagnetic torque \[N·m\] (and the initial command).
    pub torque_start: f64,
}

impl Default for GeneratorParams {
    fn default() -> Self {
        Self {
            time_constant: 0.02,
            efficiency: 0.95,
            substeps: 10,
            torque_start: 0.0,
        }
    }
}

impl GeneratorParams {
    /// Value of the parameter with the given interface name (Integer parameters as
    /// f64); `None` for an unknown name.
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "tau_conv" => self.time_constant,
            "efficiency" => self.efficiency,
            "substeps" => f64::from(self.substeps),
            "T_start" => self.torque_start,
            _ => return None,
        })
    }

    /// Sets the parameter with the given interface name (Integer parameters as f64);
    /// `false` for an unknown name or a value the parameter's type cannot hold (a
    /// fraction or negative count for an Integer). Call [`Self::validate`] afterwards
    /// for the ranges.
    pub fn set(&mut self, name: &str, value: f64) -> bool {
        match name {
            "tau_conv" => self.time_constant = value,
            "efficiency" => self.efficiency = value,
            "substeps" if value.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&value) => {
                self.substeps = value as u32
            }
            "T_start" => self.torque_start = value,
            _ => return false,
        }
        true
    }
    /// Checks every parameter against its declared range.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check("tau_conv", self.time_constant, 1e-5, 10.0)?;
        check("efficiency", self.efficiency, 0.5, 1.0)?;
        check("substeps", f64::from(self.substeps), 1.0, 10_000.0)?;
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

    /// Time derivative of \[T_em, E_conv, E_elec\] at the held speed.
    fn derivative(&self, y: [f64; 3]) -> [f64; 3] {
        let p = &self.params;
        let torque = y[0];
        let omega = self.inputs.omega;
        [
            (self.inputs.torque_command - torque) / p.time_constant,
            torque * omega,
            p.electrical_power(torque, omega),
        ]
    }

    /// Advances the model by `dt` seconds (dt > 0) with the current inputs.
    pub fn step(&mut self, dt: f64) {
        assert!(
            dt > 0.0 && dt.is_finite(),
            "step size must be positive and finite"
        );
        let n = self.params.substeps;
        let h = dt / f64::from(n);
        let s = self.state;
        let mut y = [s.torque, s.energy_converted, s.energy_electrical];
        for _ in 0..n {
            let k1 = self.derivative(y);
            let k2 = self.derivative(add(y, k1, 0.5 * h));
            let k3 = self.derivative(add(y, k2, 0.5 * h));
            let k4 = self.derivative(add(y, k3, h));
            for i in 0..3 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        self.state = GeneratorState {
            torque: y[0],
            energy_converted: y[1],
            energy_electrical: y[2],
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

fn add(y: [f64; 3], k: [f64; 3], h: f64) -> [f64; 3] {
    let mut r = y;
    for i in 0..3 {
        r[i] += h * k[i];
    }
    r
}
