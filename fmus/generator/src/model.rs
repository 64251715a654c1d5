//! Generator and converter, driven by the high-speed-shaft torque.
//!
//! The high-speed-shaft torque T_hss (the gear model's output: its high-speed-shaft
//! spring-damper, between the sun through the rigid ratio of the parallel stages and
//! the generator) is an input; the generator speed ω_g is the output the gear model and
//! the controller take in return.
//!
//! States: generator speed ω_g \[rad/s\], electromagnetic torque T_em \[N·m\] and three
//! energies.
//!
//! ```text
//! J_g ω̇_g = T_hss − T_em
//! τ Ṫ_em  = T_cmd − T_em                  converter torque: first-order lag
//! P_elec = η T_em ω_g  (generating; T_em ω_g / η when motoring)
//! P_loss = T_em ω_g − P_elec
//! ```
//!
//! Energies (integrated states, by the same RK4 stages as the motion):
//! `E_hss = ∫ T_hss ω_g dt` (in through the shaft), `E_conv = ∫ T_em ω_g dt`
//! (converted), `E_elec = ∫ P_elec dt`, `E_loss = E_conv − E_elec`; with
//! `E_kin = ½ J_g ω_g²` the balance is `E_hss = ΔE_kin + E_elec + E_loss`.
//!
//! The inputs (T_hss, T_cmd) are held constant over a communication step, which is
//! divided into `substeps` classical RK4 steps.
//!
//! The high-speed shaft (stiffness 1.086·10⁶ N·m/rad, damping 300 N·m·s/rad, behind the
//! ratio N2 = 87.965 / 5.714 = 15.395 of the parallel stages) is not part of this model:
//! those are parameters `k_hss`, `c_hss` and `hss_ratio` of the gear model's
//! shaft-coupled load source. Reflected to the sun the shaft has N2² k = 2.6·10⁸ N·m/rad
//! against the sun's 3.64 kg·m²; computed here from the sun speed held over a
//! communication step it makes the zero-order-hold coupling unstable at millisecond
//! steps. The gear stage takes speeds and returns torques, the generator takes a torque
//! and returns its speed.
//!
//! Default numbers:
//! * J_g = 53.036 kg·m² (GenIner, WindPACT 1.5 MW baseline, FAST certification test 13
//!   ElastoDyn input; model properties of Malcolm & Hansen, NREL/SR-500-32495);
//! * η = 0.95 (GenEff = 95 % of the same model's ServoDyn input);
//! * τ = 0.02 s: a choice — a converter's torque (current) loop is much faster; 20 ms
//!   keeps the command lag well above the drivetrain's first torsional mode and the
//!   controller's 0.25 Hz speed filter while smoothing a sampled command.

use parameter_range::check;
pub use parameter_range::ParameterError;

/// Generator parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratorParams {
    /// Generator rotor inertia J_g \[kg·m²\] (high-speed side).
    pub inertia: f64,
    /// Converter time constant τ \[s\].
    pub time_constant: f64,
    /// Generator efficiency η \[-\].
    pub efficiency: f64,
    /// RK4 steps per communication step.
    pub substeps: u32,
    /// Initial generator speed \[rad/s\].
    pub omega_start: f64,
    /// Initial electromagnetic torque \[N·m\] (and the initial command and shaft torque).
    pub torque_start: f64,
}

impl Default for GeneratorParams {
    fn default() -> Self {
        Self {
            inertia: 53.036,
            time_constant: 0.02,
            efficiency: 0.95,
            substeps: 10,
            omega_start: 1800.0 * std::f64::consts::PI / 30.0,
            torque_start: 0.0,
        }
    }
}

impl GeneratorParams {
    /// Value of the parameter with the given interface name (Integer parameters as
    /// f64); `None` for an unknown name.
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "J_gen" => self.inertia,
            "tau_conv" => self.time_constant,
            "efficiency" => self.efficiency,
            "substeps" => f64::from(self.substeps),
            "omega_start" => self.omega_start,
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
            "J_gen" => self.inertia = value,
            "tau_conv" => self.time_constant = value,
            "efficiency" => self.efficiency = value,
            "substeps" if value.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&value) => {
                self.substeps = value as u32
            }
            "omega_start" => self.omega_start = value,
            "T_start" => self.torque_start = value,
            _ => return false,
        }
        true
    }
    /// Checks every parameter against its declared range.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check("J_gen", self.inertia, 1e-3, 1e6)?;
        check("tau_conv", self.time_constant, 1e-5, 10.0)?;
        check("efficiency", self.efficiency, 0.5, 1.0)?;
        check("substeps", f64::from(self.substeps), 1.0, 10_000.0)?;
        check("omega_start", self.omega_start, 0.0, 1000.0)?;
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
    /// High-speed-shaft torque T_hss \[N·m\] driving the generator (gear model output).
    pub shaft_torque: f64,
    /// Generator torque command T_cmd \[N·m\] (controller output, high-speed side).
    pub torque_command: f64,
}

/// Integrated states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorState {
    /// Generator speed ω_g \[rad/s\].
    pub omega: f64,
    /// Electromagnetic torque T_em \[N·m\].
    pub torque: f64,
    /// ∫ T_hss ω_g dt \[J\].
    pub energy_hss: f64,
    /// ∫ T_em ω_g dt \[J\].
    pub energy_converted: f64,
    /// ∫ P_elec dt \[J\].
    pub energy_electrical: f64,
}

/// Outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorOutputs {
    /// Generator speed ω_g \[rad/s\].
    pub omega: f64,
    /// Electromagnetic torque T_em \[N·m\].
    pub torque: f64,
    /// Electrical power \[W\].
    pub electrical_power: f64,
    /// Generator losses \[W\].
    pub losses: f64,
    /// Kinetic energy of the generator rotor \[J\].
    pub energy_kinetic: f64,
    /// Energy in through the high-speed shaft \[J\].
    pub energy_hss: f64,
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
    /// New generator at speed ω_start with T_em = T_start and zero energies; inputs
    /// T_hss = T_cmd = T_start (a steady state).
    pub fn new(params: GeneratorParams) -> Result<Self, ParameterError> {
        params.validate()?;
        let state = GeneratorState {
            omega: params.omega_start,
            torque: params.torque_start,
            energy_hss: 0.0,
            energy_converted: 0.0,
            energy_electrical: 0.0,
        };
        let inputs = GeneratorInputs {
            shaft_torque: params.torque_start,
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

    /// Simulation time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Sets the inputs used by the next step and by [`Generator::outputs`].
    pub fn set_inputs(&mut self, inputs: GeneratorInputs) {
        self.inputs = inputs;
    }

    /// Time derivative of \[omega, T_em, E_hss, E_conv, E_elec\].
    fn derivative(&self, y: [f64; 5]) -> [f64; 5] {
        let p = &self.params;
        let (omega, torque) = (y[0], y[1]);
        let t_hss = self.inputs.shaft_torque;
        [
            (t_hss - torque) / p.inertia,
            (self.inputs.torque_command - torque) / p.time_constant,
            t_hss * omega,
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
        let mut y = [
            s.omega,
            s.torque,
            s.energy_hss,
            s.energy_converted,
            s.energy_electrical,
        ];
        for _ in 0..n {
            let k1 = self.derivative(y);
            let k2 = self.derivative(add(y, k1, 0.5 * h));
            let k3 = self.derivative(add(y, k2, 0.5 * h));
            let k4 = self.derivative(add(y, k3, h));
            for i in 0..5 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        self.state = GeneratorState {
            omega: y[0],
            torque: y[1],
            energy_hss: y[2],
            energy_converted: y[3],
            energy_electrical: y[4],
        };
        self.time += dt;
    }

    /// Outputs at the current state.
    pub fn outputs(&self) -> GeneratorOutputs {
        let p = &self.params;
        let s = self.state;
        let p_elec = p.electrical_power(s.torque, s.omega);
        GeneratorOutputs {
            omega: s.omega,
            torque: s.torque,
            electrical_power: p_elec,
            losses: s.torque * s.omega - p_elec,
            energy_kinetic: 0.5 * p.inertia * s.omega * s.omega,
            energy_hss: s.energy_hss,
            energy_electrical: s.energy_electrical,
            energy_losses: s.energy_converted - s.energy_electrical,
        }
    }
}

fn add(y: [f64; 5], k: [f64; 5], h: f64) -> [f64; 5] {
    let mut r = y;
    for i in 0..5 {
        r[i] += h * k[i];
    }
    r
}
