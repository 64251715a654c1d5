//! Rotor: aerodynamic torque and rotor inertia, loaded by the main-shaft torque.
//!
//! One mechanical state, the rotor speed ω_r \[rad/s\]. The main-shaft torque T_shaft on
//! the rotor (positive when it brakes the rotor) is an input: the gear model computes
//! it from its low-speed-shaft spring-damper and reports it as its carrier torque. The
//! rotor speed is the output the gear model takes in return:
//!
//! ```text
//! λ       = ω_r R / v                           tip-speed ratio
//! T_aero  = ½ ρ π R³ v² Cq(λ, β)                = ½ ρ π R² v³ Cp(λ, β) / ω_r
//! J_r ω̇_r = T_aero − T_shaft
//! ```
//!
//! Energies, integrated as further states by the same RK4 stages as the motion:
//!
//! ```text
//! Ė_aero  = T_aero ω_r           aerodynamic energy taken from the wind
//! Ė_shaft = T_shaft ω_r          energy delivered into the main shaft
//! E_kin   = ½ J_r ω_r²
//! E_aero  = ΔE_kin + E_shaft     (to RK4's truncation and round-off)
//! ```
//!
//! The inputs (v, β, T_shaft) are held constant over a communication step, which is
//! divided into `substeps` classical RK4 steps. With the aerodynamic torque off the
//! right-hand side is constant, and RK4 reproduces ω_r(t) = ω_0 − T_shaft t / J_r exactly.
//!
//! The main shaft itself (stiffness 5.6·10⁹ N·m/rad and damping 1.0·10⁷ N·m·s/rad,
//! DTTorSpr and DTTorDmp of the WindPACT model) is not part of this model: it is a
//! parameter pair (`k_lss`, `c_lss`) of the gear model's shaft-coupled load source. A
//! shaft that stiff, computed here from the carrier speed held over a communication step,
//! makes the zero-order-hold coupling with the light gear carrier (about 600 kg·m²)
//! unstable at millisecond steps; the gear stage takes speeds and returns torques, the
//! heavy rotor takes a torque and returns its speed.
//!
//! Default numbers (WindPACT 1.5 MW baseline, FAST certification test 13 model,
//! properties from Malcolm & Hansen, NREL/SR-500-32495):
//! * rotor inertia J_r = 2 962 443.75 kg·m²: "Rotor Inertia" of the ElastoDyn summary of
//!   that model (three blades of second mass moment 800 799.9 kg·m² about the root at
//!   hub radius 1.75 m, plus HubIner = 34 600 kg·m²);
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
    /// Switch for the aerodynamic torque (false: T_aero = 0, for mechanical checks).
    pub aero_on: bool,
    /// RK4 steps per communication step.
    pub substeps: u32,
    /// Initial rotor speed \[rad/s\].
    pub omega_start: f64,
}

impl Default for RotorParams {
    fn default() -> Self {
        Self {
            rho: 1.225,
            radius: 35.0,
            inertia: 2_962_443.75,
            aero_on: true,
            substeps: 10,
            omega_start: 2.1428,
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
            "aero_on" => f64::from(u8::from(self.aero_on)),
            "substeps" => f64::from(self.substeps),
            "omega_start" => self.omega_start,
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
            "aero_on" if value == 0.0 || value == 1.0 => self.aero_on = value == 1.0,
            "substeps" if value.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&value) => {
                self.substeps = value as u32
            }
            "omega_start" => self.omega_start = value,
            _ => return false,
        }
        true
    }
    /// Checks every parameter against its declared range.
    pub fn validate(&self) -> Result<(), ParameterError> {
        check("rho", self.rho, 0.5, 1.5)?;
        check("R", self.radius, 1.0, 150.0)?;
        check("J_rotor", self.inertia, 1.0, 1e9)?;
        check("substeps", f64::from(self.substeps), 1.0, 10_000.0)?;
        check("omega_start", self.omega_start, 0.0, 10.0)?;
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
    /// Main-shaft torque on the rotor T_shaft \[N·m\], positive when it brakes the rotor
    /// (the gear model's carrier torque).
    pub shaft_torque: f64,
}

/// Integrated states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorState {
    /// Rotor speed ω_r \[rad/s\].
    pub omega: f64,
    /// Cumulative aerodynamic energy ∫ T_aero ω_r dt \[J\].
    pub energy_aero: f64,
    /// Cumulative energy delivered into the main shaft ∫ T_shaft ω_r dt \[J\].
    pub energy_shaft: f64,
}

/// Outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorOutputs {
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
    /// Cumulative aerodynamic energy \[J\].
    pub energy_aero: f64,
    /// Cumulative energy delivered into the main shaft \[J\].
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
    /// New rotor at ω_r = ω_start with zero energies; inputs at their declared start
    /// values v = 12 m/s, β = 0, T_shaft = 0.
    pub fn new(params: RotorParams) -> Result<Self, ParameterError> {
        params.validate()?;
        let state = RotorState {
            omega: params.omega_start,
            energy_aero: 0.0,
            energy_shaft: 0.0,
        };
        let inputs = RotorInputs {
            wind_speed: 12.0,
            pitch: 0.0,
            shaft_torque: 0.0,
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

    /// Time derivative of \[omega, E_aero, E_shaft\].
    fn derivative(&self, y: [f64; 3]) -> [f64; 3] {
        let omega = y[0];
        let t_aero = self.aero(omega);
        let t_shaft = self.inputs.shaft_torque;
        [
            (t_aero - t_shaft) / self.params.inertia,
            t_aero * omega,
            t_shaft * omega,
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
        let mut y = [s.omega, s.energy_aero, s.energy_shaft];
        for _ in 0..n {
            let k1 = self.derivative(y);
            let k2 = self.derivative(add(y, k1, 0.5 * h));
            let k3 = self.derivative(add(y, k2, 0.5 * h));
            let k4 = self.derivative(add(y, k3, h));
            for i in 0..3 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        self.state = RotorState {
            omega: y[0],
            energy_aero: y[1],
            energy_shaft: y[2],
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
            energy_aero: s.energy_aero,
            energy_shaft: s.energy_shaft,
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
