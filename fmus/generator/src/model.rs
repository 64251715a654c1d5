//! Generator, converter and high-speed shaft.
//!
//! The gear model's sun shaft drives the rest of the gearbox (the parallel stages,
//! treated as a rigid ratio N2 = N / i = 87.965 / 5.714 = 15.39) and, through the
//! compliant high-speed shaft, the generator rotor. Causality for the co-simulation:
//! the sun speed ω_s is an input, the torque on the sun T_gen (the gear model's sun
//! load, positive against the rotation) is the output.
//!
//! States: shaft twist φ = N2 θ_s − θ_g \[rad, high-speed side\], generator speed ω_g
//! \[rad/s\], electromagnetic torque T_em \[N·m\] and four energies.
//!
//! ```text
//! T_hss = k φ + c (N2 ω_s − ω_g)           high-speed-shaft torque
//! T_gen = N2 T_hss                         torque on the sun (output)
//! φ̇     = N2 ω_s − ω_g
//! J_g ω̇_g = T_hss − T_em
//! τ Ṫ_em  = T_cmd − T_em                  converter torque: first-order lag
//! P_elec = η T_em ω_g  (generating; T_em ω_g / η when motoring)
//! P_loss = T_em ω_g − P_elec
//! ```
//!
//! Energies (integrated states):
//! `E_in = ∫ T_gen ω_s dt` (from the sun), `E_damp = ∫ c (N2 ω_s − ω_g)² dt`,
//! `E_conv = ∫ T_em ω_g dt` (converted), `E_elec = ∫ P_elec dt`; with
//! `E_kin = ½ J_g ω_g²` and `E_spring = ½ k φ²` the balance is
//! `E_in = ΔE_kin + ΔE_spring + E_damp + E_conv`, `E_conv = E_elec + E_loss`.
//!
//! Default numbers:
//! * J_g = 53.036 kg·m² (GenIner, WindPACT 1.5 MW baseline, FAST certification test 13
//!   ElastoDyn input; model properties of Malcolm & Hansen, NREL/SR-500-32495);
//! * η = 0.95 (GenEff = 95 % of the same model's ServoDyn input);
//! * N2 = GBRatio / i = 87.965 / 5.714 (GBRatio of the same input; i = 1 + z_r/z_s of
//!   the gear stage);
//! * k = 1.086·10⁶ N·m/rad: a solid steel shaft (G = 80 GPa) of diameter 0.12 m and
//!   length 1.5 m, k = G π d⁴ / (32 L) — a sized, not a published, number (the WindPACT
//!   model lumps all drivetrain compliance into its low-speed shaft); the shear stress at
//!   rated torque 8.38 kN·m is 25 MPa;
//! * c = 300 N·m·s/rad: about 2 % of critical damping of the generator on that shaft,
//!   2 ζ √(k J_g) = 304 for ζ = 0.02 (a choice);
//! * τ = 0.02 s: a choice — a converter's torque (current) loop is much faster; 20 ms
//!   keeps the command lag well above the drivetrain's first torsional mode and the
//!   controller's 0.25 Hz speed filter while smoothing a sampled command.

use parameter_range::check;
pub use parameter_range::ParameterError;

/// Generator parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneratorParams {
    /// Ratio of the gearbox stages after the planetary stage N2 \[-\].
    pub ratio: f64,
    /// Generator rotor inertia J_g \[kg·m²\] (high-speed side).
    pub inertia: f64,
    /// High-speed-shaft stiffness k \[N·m/rad\].
    pub shaft_stiffness: f64,
    /// High-speed-shaft damping c \[N·m·s/rad\].
    pub shaft_damping: f64,
    /// Converter time constant τ \[s\].
    pub time_constant: f64,
    /// Generator efficiency η \[-\].
    pub efficiency: f64,
    /// RK4 steps per communication step.
    pub substeps: u32,
    /// Initial generator speed \[rad/s\].
    pub omega_start: f64,
    /// Initial electromagnetic torque \[N·m\] (and the initial command).
    pub torque_start: f64,
}

impl Default for GeneratorParams {
    fn default() -> Self {
        Self {
            ratio: 87.965 / 5.714,
            inertia: 53.036,
            shaft_stiffness: 1.086e6,
            shaft_damping: 300.0,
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
            "N2" => self.ratio,
            "J_gen" => self.inertia,
            "k_hss" => self.shaft_stiffness,
            "c_hss" => self.shaft_damping,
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
    /// fraction or negative count for an Integer, other than 0/1 for a switch). Call
    /// [`Self::validate`] afterwards for the ranges.
    pub fn set(&mut self, name: &str, value: f64) -> bool {
        match name {
            "N2" => self.ratio = value,
            "J_gen" => self.inertia = value,
            "k_hss" => self.shaft_stiffness = value,
            "c_hss" => self.shaft_damping = value,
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
        check("N2", self.ratio, 0.1, 1000.0)?;
        check("J_gen", self.inertia, 1e-3, 1e6)?;
        check("k_hss", self.shaft_stiffness, 1.0, 1e12)?;
        check("c_hss", self.shaft_damping, 0.0, 1e9)?;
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
    /// Sun speed ω_s \[rad/s\] (gear model output).
    pub omega_sun: f64,
    /// Generator torque command T_cmd \[N·m\] (controller output, high-speed side).
    pub torque_command: f64,
}

/// Integrated states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorState {
    /// High-speed-shaft twist φ = N2 θ_s − θ_g \[rad\].
    pub twist: f64,
    /// Generator speed ω_g \[rad/s\].
    pub omega: f64,
    /// Electromagnetic torque T_em \[N·m\].
    pub torque: f64,
    /// ∫ T_gen ω_s dt \[J\].
    pub energy_in: f64,
    /// ∫ c (N2 ω_s − ω_g)² dt \[J\].
    pub energy_damping: f64,
    /// ∫ T_em ω_g dt \[J\].
    pub energy_converted: f64,
    /// ∫ P_elec dt \[J\].
    pub energy_electrical: f64,
}

/// Outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratorOutputs {
    /// Torque on the sun T_gen \[N·m\] (positive against the sun's rotation).
    pub sun_torque: f64,
    /// High-speed-shaft torque \[N·m\].
    pub shaft_torque: f64,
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
    /// Spring energy of the high-speed shaft \[J\].
    pub energy_spring: f64,
    /// Energy taken from the sun \[J\].
    pub energy_in: f64,
    /// Energy dissipated in the shaft damping \[J\].
    pub energy_damping: f64,
    /// Energy converted by the generator (electrical + losses) \[J\].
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
    /// New generator: twist carrying the initial torque (T_start / k), speed ω_start,
    /// T_em = command = T_start, sun input at ω_start / N2.
    pub fn new(params: GeneratorParams) -> Result<Self, ParameterError> {
        params.validate()?;
        let state = GeneratorState {
            twist: params.torque_start / params.shaft_stiffness,
            omega: params.omega_start,
            torque: params.torque_start,
            energy_in: 0.0,
            energy_damping: 0.0,
            energy_converted: 0.0,
            energy_electrical: 0.0,
        };
        let inputs = GeneratorInputs {
            omega_sun: params.omega_start / params.ratio,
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

    fn shaft_torque(&self, twist: f64, omega: f64) -> f64 {
        let p = &self.params;
        p.shaft_stiffness * twist + p.shaft_damping * (p.ratio * self.inputs.omega_sun - omega)
    }

    fn derivative(&self, y: [f64; 7]) -> [f64; 7] {
        let p = &self.params;
        let (twist, omega, torque) = (y[0], y[1], y[2]);
        let slip = p.ratio * self.inputs.omega_sun - omega;
        let t_hss = self.shaft_torque(twist, omega);
        [
            slip,
            (t_hss - torque) / p.inertia,
            (self.inputs.torque_command - torque) / p.time_constant,
            p.ratio * t_hss * self.inputs.omega_sun,
            p.shaft_damping * slip * slip,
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
            s.twist,
            s.omega,
            s.torque,
            s.energy_in,
            s.energy_damping,
            s.energy_converted,
            s.energy_electrical,
        ];
        for _ in 0..n {
            let k1 = self.derivative(y);
            let k2 = self.derivative(add(y, k1, 0.5 * h));
            let k3 = self.derivative(add(y, k2, 0.5 * h));
            let k4 = self.derivative(add(y, k3, h));
            for i in 0..7 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        self.state = GeneratorState {
            twist: y[0],
            omega: y[1],
            torque: y[2],
            energy_in: y[3],
            energy_damping: y[4],
            energy_converted: y[5],
            energy_electrical: y[6],
        };
        self.time += dt;
    }

    /// Outputs at the current state and inputs.
    pub fn outputs(&self) -> GeneratorOutputs {
        let p = &self.params;
        let s = self.state;
        let t_hss = self.shaft_torque(s.twist, s.omega);
        let p_elec = p.electrical_power(s.torque, s.omega);
        GeneratorOutputs {
            sun_torque: p.ratio * t_hss,
            shaft_torque: t_hss,
            omega: s.omega,
            torque: s.torque,
            electrical_power: p_elec,
            losses: s.torque * s.omega - p_elec,
            energy_kinetic: 0.5 * p.inertia * s.omega * s.omega,
            energy_spring: 0.5 * p.shaft_stiffness * s.twist * s.twist,
            energy_in: s.energy_in,
            energy_damping: s.energy_damping,
            energy_converted: s.energy_converted,
            energy_electrical: s.energy_electrical,
            energy_losses: s.energy_converted - s.energy_electrical,
        }
    }
}

fn add(y: [f64; 7], k: [f64; 7], h: f64) -> [f64; 7] {
    let mut r = y;
    for i in 0..7 {
        r[i] += h * k[i];
    }
    r
}
