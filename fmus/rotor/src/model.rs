//! Rotor and main shaft.
//!
//! Two states describe the mechanics: the shaft twist φ = θ_rotor − θ_carrier \[rad\]
//! and the rotor speed ω_r \[rad/s\]. The carrier speed ω_c is an input (the gear
//! model's output), the shaft torque on the carrier is the output:
//!
//! ```text
//! λ       = ω_r R / v                           tip-speed ratio
//! T_aero  = ½ ρ π R³ v² Cq(λ, β)                = ½ ρ π R² v³ Cp(λ, β) / ω_r
//! T_shaft = k φ + c (ω_r − ω_c)                 torque delivered to the carrier
//! J_r ω̇_r = T_aero − T_shaft
//! φ̇       = ω_r − ω_c
//! ```
//!
//! Energies, integrated as further states by the same RK4 stages, so that the balance
//!
//! ```text
//! E_aero = ΔE_kin + ΔE_spring + E_damp + E_shaft
//! E_kin = ½ J_r ω_r²,  E_spring = ½ k φ²,
//! Ė_aero = T_aero ω_r,  Ė_damp = c (ω_r − ω_c)²,  Ė_shaft = T_shaft ω_c
//! ```
//!
//! holds to the integrator's accuracy: the energies are integrated by the same RK4
//! stages as the motion (with c = 0 and the aerodynamic torque off, the drift is RK4's
//! truncation, (ω h)⁶/72 of the oscillation energy per step).
//!
//! The inputs (v, β, ω_c) are held constant over a communication step, which is
//! divided into `substeps` classical RK4 steps.
//!
//! Default numbers (WindPACT 1.5 MW baseline, FAST certification test 13 model,
//! properties from Malcolm & Hansen, NREL/SR-500-32495):
//! * rotor inertia J_r = 2 962 443.75 kg·m²: "Rotor Inertia" of the ElastoDyn summary of
//!   that model (three blades of second mass moment 800 799.9 kg·m² about the root at
//!   hub radius 1.75 m, plus HubIner = 34 600 kg·m²);
//! * shaft stiffness k = 5.6·10⁹ N·m/rad and damping c = 1.0·10⁷ N·m·s/rad: DTTorSpr and
//!   DTTorDmp of that model's ElastoDyn input;
//! * R = 35 m (TipRad), ρ = 1.225 kg/m³ (the gear model's default).

use crate::cp;

use parameter_range::check;
pub use parameter_range::ParameterError;

/// Rotor parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorParams {
    /// Air density ρ \[kg/m³\].
    pub rho: f64,
    /// Rotor radius R \[m\].
    pub radius: f64,
    /// Rotor inertia about the shaft axis J_r \[kg·m²\] (blades and hub).
    pub inertia: f64,
    /// Main-shaft torsional stiffness k \[N·m/rad\].
    pub shaft_stiffness: f64,
    /// Main-shaft torsional damping c \[N·m·s/rad\].
    pub shaft_damping: f64,
    /// Switch for the aerodynamic torque (false: T_aero = 0, for mechanical checks).
    pub aero_on: bool,
    /// RK4 steps per communication step.
    pub substeps: u32,
    /// Initial rotor speed \[rad/s\].
    pub omega_start: f64,
    /// Initial shaft twist \[rad\].
    pub twist_start: f64,
}

impl Default for RotorParams {
    fn default() -> Self {
        Self {
            rho: 1.225,
            radius: 35.0,
            inertia: 2_962_443.75,
            shaft_stiffness: 5.6e9,
            shaft_damping: 1.0e7,
            aero_on: true,
            substeps: 10,
            omega_start: 2.1428,
            twist_start: 0.0,
        }
    }
}

impl RotorParams {
    /// Value of the parameter with the given interface name (Integer parameters as
    /// f64); `None` for an unknown name.
    pub fn get(&self, name: &str) -> Option<f64> {
        Some(match name {
            "rho" => self.rho,
            "R" => self.radius,
            "J_rotor" => self.inertia,
            "k_shaft" => self.shaft_stiffness,
            "c_shaft" => self.shaft_damping,
            "aero_on" => f64::from(u8::from(self.aero_on)),
            "substeps" => f64::from(self.substeps),
            "omega_start" => self.omega_start,
            "twist_start" => self.twist_start,
            _ => return None,
        })
    }

    /// Sets the parameter with the given interface name (Integer parameters as f64);
    /// `false` for an unknown name or a value the parameter's type cannot hold (a
    /// fraction or negative count for an Integer, other than 0/1 for a switch). Call
    /// [`Self::validate`] afterwards for the ranges.
    pub fn set(&mut self, name: &str, value: f64) -> bool {
        match name {
            "rho" => self.rho = value,
            "R" => self.radius = value,
            "J_rotor" => self.inertia = value,
            "k_shaft" => self.shaft_stiffness = value,
            "c_shaft" => self.shaft_damping = value,
            "aero_on" if value == 0.0 || value == 1.0 => self.aero_on = value == 1.0,
            "substeps" if value.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&value) => {
                self.substeps = value as u32
            }
            "omega_start" => self.omega_start = value,
            "twist_start" => self.twist_start = value,
            _ => return false,
        }
        true
    }
    /// Checks every parameter against its declared range.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check("rho", self.rho, 0.5, 1.5)?;
        check("R", self.radius, 1.0, 150.0)?;
        check("J_rotor", self.inertia, 1.0, 1e9)?;
        check("k_shaft", self.shaft_stiffness, 1.0, 1e12)?;
        check("c_shaft", self.shaft_damping, 0.0, 1e10)?;
        check("substeps", f64::from(self.substeps), 1.0, 10_000.0)?;
        check("omega_start", self.omega_start, 0.0, 10.0)?;
        check("twist_start", self.twist_start, -0.1, 0.1)?;
        Ok(())
    }

    /// Aerodynamic torque \[N·m\] at wind `v` \[m/s\], rotor speed `omega` \[rad/s\] and pitch
    /// `pitch` \[rad\]; zero for v ≤ 0.
    pub fn aero_torque(&self, v: f64, omega: f64, pitch: f64) -> f64 {
        if v <= 0.0 {
            return 0.0;
        }
        let lambda = omega * self.radius / v;
        0.5 * self.rho
            * std::f64::consts::PI
            * self.radius.powi(3)
            * v
            * v
            * cp::cq(lambda, pitch.to_degrees())
    }

    /// Aerodynamic power ½ρπR²v³Cp \[W\] (equal to T_aero ω for λ ≥ LAMBDA_LOW).
    pub fn aero_power(&self, v: f64, omega: f64, pitch: f64) -> f64 {
        self.aero_torque(v, omega, pitch) * omega
    }

    /// Pitch angle β ≥ 0 \[rad\] (towards feather) at which the aerodynamic power at
    /// wind `v` and rotor speed `omega` equals `power`, found by bisection on
    /// \[0, 60°\] (the power falls with β there); `None` if β = 0 gives less power, or if
    /// 60° still gives more.
    pub fn pitch_for_power(&self, v: f64, omega: f64, power: f64) -> Option<f64> {
        let f = |b: f64| self.aero_power(v, omega, b) - power;
        let (mut lo, mut hi) = (0.0_f64, 60.0_f64.to_radians());
        if f(lo) < 0.0 || f(hi) > 0.0 {
            return None;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-14 {
                break;
            }
        }
        Some(0.5 * (lo + hi))
    }

    /// Swept-area power of the wind ½ρπR²v³ \[W\].
    pub fn wind_power(&self, v: f64) -> f64 {
        0.5 * self.rho * std::f64::consts::PI * self.radius.powi(2) * v.max(0.0).powi(3)
    }
}

/// Inputs, held constant over a communication step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorInputs {
    /// Hub-height wind speed v \[m/s\].
    pub wind_speed: f64,
    /// Collective pitch angle β \[rad\].
    pub pitch: f64,
    /// Carrier speed ω_c \[rad/s\].
    pub omega_carrier: f64,
}

/// Integrated states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorState {
    /// Shaft twist φ = θ_r − θ_c \[rad\].
    pub twist: f64,
    /// Rotor speed ω_r \[rad/s\].
    pub omega: f64,
    /// Cumulative aerodynamic energy ∫ T_aero ω_r dt \[J\].
    pub energy_aero: f64,
    /// Cumulative shaft damping dissipation ∫ c (ω_r − ω_c)² dt \[J\].
    pub energy_damping: f64,
    /// Cumulative energy delivered to the carrier ∫ T_shaft ω_c dt \[J\].
    pub energy_shaft: f64,
}

/// Outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorOutputs {
    /// Shaft torque on the carrier T_shaft \[N·m\].
    pub shaft_torque: f64,
    /// Rotor speed ω_r \[rad/s\].
    pub omega: f64,
    /// Aerodynamic torque \[N·m\].
    pub aero_torque: f64,
    /// Aerodynamic power T_aero ω_r \[W\].
    pub aero_power: f64,
    /// Tip-speed ratio λ \[-\].
    pub tip_speed_ratio: f64,
    /// Power coefficient Cp(λ, β) \[-\].
    pub cp: f64,
    /// Kinetic energy ½ J_r ω_r² \[J\].
    pub energy_kinetic: f64,
    /// Shaft spring energy ½ k φ² \[J\].
    pub energy_spring: f64,
    /// Cumulative aerodynamic energy \[J\].
    pub energy_aero: f64,
    /// Cumulative shaft damping dissipation \[J\].
    pub energy_damping: f64,
    /// Cumulative energy delivered to the carrier \[J\].
    pub energy_shaft: f64,
}

/// Rotor model instance.
#[derive(Debug, Clone)]
pub struct Rotor {
    params: RotorParams,
    state: RotorState,
    inputs: RotorInputs,
    time: f64,
}

impl Rotor {
    /// New rotor at the parameters' initial state, inputs (the declared start values)
    /// v = 12 m/s, β = 0, ω_c = ω_start.
    pub fn new(params: RotorParams) -> Result<Self, ParameterError> {
        params.validate()?;
        let state = RotorState {
            twist: params.twist_start,
            omega: params.omega_start,
            energy_aero: 0.0,
            energy_damping: 0.0,
            energy_shaft: 0.0,
        };
        let inputs = RotorInputs {
            wind_speed: 0.0,
            pitch: 0.0,
            omega_carrier: params.omega_start,
        };
        Ok(Self {
            params,
            state,
            inputs,
            time: 0.0,
        })
    }

    /// Parameters in use.
    pub fn params(&self) -> &RotorParams {
        &self.params
    }

    /// Current state.
    pub fn state(&self) -> RotorState {
        self.state
    }

    /// Replaces the state (FMU-state restore, or a chosen initial condition).
    pub fn set_state(&mut self, state: RotorState) {
        self.state = state;
    }

    /// Simulation time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Sets the inputs used by the next step and by [`Rotor::outputs`].
    pub fn set_inputs(&mut self, inputs: RotorInputs) {
        self.inputs = inputs;
    }

    fn aero(&self, omega: f64) -> f64 {
        if self.params.aero_on {
            self.params
                .aero_torque(self.inputs.wind_speed, omega, self.inputs.pitch)
        } else {
            0.0
        }
    }

    fn shaft_torque(&self, twist: f64, omega: f64) -> f64 {
        self.params.shaft_stiffness * twist
            + self.params.shaft_damping * (omega - self.inputs.omega_carrier)
    }

    /// Time derivative of \[twist, omega, E_aero, E_damp, E_shaft\].
    fn derivative(&self, y: [f64; 5]) -> [f64; 5] {
        let (twist, omega) = (y[0], y[1]);
        let wc = self.inputs.omega_carrier;
        let t_aero = self.aero(omega);
        let t_shaft = self.shaft_torque(twist, omega);
        let slip = omega - wc;
        [
            slip,
            (t_aero - t_shaft) / self.params.inertia,
            t_aero * omega,
            self.params.shaft_damping * slip * slip,
            t_shaft * wc,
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
            s.energy_aero,
            s.energy_damping,
            s.energy_shaft,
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
        self.state = RotorState {
            twist: y[0],
            omega: y[1],
            energy_aero: y[2],
            energy_damping: y[3],
            energy_shaft: y[4],
        };
        self.time += dt;
    }

    /// Outputs at the current state and inputs.
    pub fn outputs(&self) -> RotorOutputs {
        let s = self.state;
        let p = &self.params;
        let v = self.inputs.wind_speed;
        let t_aero = self.aero(s.omega);
        let lambda = if v > 0.0 { s.omega * p.radius / v } else { 0.0 };
        RotorOutputs {
            shaft_torque: self.shaft_torque(s.twist, s.omega),
            omega: s.omega,
            aero_torque: t_aero,
            aero_power: t_aero * s.omega,
            tip_speed_ratio: lambda,
            cp: if v > 0.0 {
                cp::cp_used(lambda, self.inputs.pitch.to_degrees())
            } else {
                0.0
            },
            energy_kinetic: 0.5 * p.inertia * s.omega * s.omega,
            energy_spring: 0.5 * p.shaft_stiffness * s.twist * s.twist,
            energy_aero: s.energy_aero,
            energy_damping: s.energy_damping,
            energy_shaft: s.energy_shaft,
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
