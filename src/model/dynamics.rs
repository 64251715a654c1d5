//! Right-hand side of the 5-DOF torsional model, its quasi-static initial state and
//! its outputs.
//!
//! Physical coordinates: carrier `θc`, sun `θs`, planets `θpi` (positive opposite to
//! the carrier). The state uses elastic line-of-action coordinates relative to the
//! rigid-body motion, so that mesh deflections are differences of small numbers:
//!
//! ```text
//! wpi = rbp θpi − rbc θc        ws = rbs θs − 2 rbc θc
//! δspi = rbc θc + rbp θpi − rbs θs = wpi − ws        δrpi = rbc θc − rbp θpi = −wpi
//! xspi = δspi + pi − espi(Φ)    xrpi = δrpi + pi − erpi(Φ)     pi = e_pos_i cos α
//! Fspi = kspi(Φ) g(xspi; bsp) + csp ẋspi       Frpi = krpi(Φ) g(xrpi; brp) + crp ẋrpi
//! ```
//!
//! The carrier angle is `θc = θnom + θdev`: `θ̇nom` is the load's nominal speed
//! (sources 1–6) or the constant reference speed (sources 7 and 8), and the mesh phase is
//! `Φ = zr θc`. For source 8, `shaft_coupled`, `Tc` is the main shaft's torque
//! ([`crate::load::shafts`]), a function of the state, and `Js` the sun's inertia
//! with the generator rotor's, `Js + N2² J_gen`. Equations of motion (rigid-body acceleration of the nominal motion
//! neglected, spec §2):
//!
//! ```text
//! Ic θ̈dev = Tc − rbc Σ(Fspi + Frpi)
//! ẅpi = rbp² (Frpi − Fspi)/Jp − rbc θ̈dev
//! ẅs  = rbs (rbs ΣFspi − Ts)/Js − 2 rbc θ̈dev
//! ```
//!
//! `pi` is planet i's pin position error `e_pos_i` (tangential, positive in the
//! direction of carrier rotation) projected onto the lines of action (spec §5.1):
//! an extra carrier rotation seen by that planet only, in both of its meshes.
//! Load-sharing factors (outputs), `N max_i Fi / Σi Fi` where `Σi Fi > 0`, else 0
//! (undefined: the stage carries no load in that direction):
//!
//! ```text
//! Kγ,sp = N max_i Fspi / Σi Fspi        Kγ,rp = N max_i Frpi / Σi Frpi
//! ```
//!
//! Quasi-static initial state (mean stiffness, mesh errors ignored, θc = 0,
//! [`super::statics`]): with every planet in contact, planet i's two meshes in
//! series, `k_eq = k̄sp k̄rp/(k̄sp + k̄rp)`, carry
//!
//! ```text
//! Fi = F + 2 k_eq (pi − p̄),   F = Tc/(2N rbc),   p̄ = Σi pi / N
//! ```
//!
//! (`Σ Fi = N F` balances the carrier and the sun; a common error is a carrier
//! rotation and shares nothing out). With the deflections `x(F) = F/k + b sgn F`:
//! `wpi = pi − xrp(Fi)` and `ws = 2p̄ − xsp(F) − xrp(F)`. Without load every mesh
//! sits in its backlash: `wpi = pi`, `ws = 2p̄` (so `xrpi = 0`, `xspi = 2(pi − p̄)`).
//! An error large enough to unload a planet (`Fi` of the other sign) leaves it in
//! its gap, or on its back flank, and the others share the load.
//!
//! State vector `y = [θnom, θdev, ws, wp1, wp2, wp3, θ̇dev, ẇs, ẇp1, ẇp2, ẇp3]`.
//!
//! Near a backlash edge the right-hand side has a kink, across which an adaptive
//! step's error estimate is unreliable, and an error made while a mesh is open
//! stays: the carrier's phase `θdev` drifts freely in the gap. The model asks the
//! adaptive integrator for tolerances [`CONTACT_TOLERANCE_SCALE`] times its own
//! wherever some mesh may be near its gap ([`OdeSystem::tolerance_scale`]):
//!
//! ```text
//! s(y) = 1/100  if |δ + p| < b + 2|E| for some mesh (b > 0),   else 1
//! ```
//!
//! (`|δ + p| > b + |E|` proves contact whatever the phase, as `|e| ≤ |E|`; the second
//! `|E|` is a margin for the approach within one step). Loaded meshes stay far
//! from it (at the rated torque `|δ + p| ≈ b + F/k`, with `F/k` = 2.3e-4 m for the
//! default sun–planet meshes), so the tighter tolerance costs only where meshes
//! open or nearly open; without backlash (`b = 0`) there is no kink and no
//! tightening. (The integrator takes no tolerance below `rtol = 1e-10` this way.)

use super::derived::Derived;
use super::finite::all_finite;
use super::mesh::{backlash, MeshState, Meshes};
use super::params::{LoadSource, ParamError, Params, PLANETS};
use super::statics::{quasi_static, MeshPair};
use crate::load::shafts::MainShaft;
use crate::load::{Load, LoadInputs, LoadPoint};
use crate::solver::{OdeSystem, Vector};

/// Dimension of the state vector.
pub const STATES: usize = 5 + 2 * PLANETS;

/// The state vector.
pub type State = Vector<STATES>;

/// Indices into the state vector.
pub mod index {
    use super::PLANETS;
    /// Nominal carrier angle θnom \[rad\].
    pub const THETA_NOM: usize = 0;
    /// Carrier angle deviation θdev \[rad\].
    pub const THETA_DEV: usize = 1;
    /// Sun elastic coordinate ws \[m\].
    pub const W_S: usize = 2;
    /// Planet elastic coordinates wpi \[m\] start here.
    pub const W_P: usize = 3;
    /// Rates: θ̇dev \[rad/s\], ẇs, ẇpi \[m/s\].
    pub const OMEGA_DEV: usize = W_P + PLANETS;
    pub const DW_S: usize = OMEGA_DEV + 1;
    pub const DW_P: usize = DW_S + 1;
}

use index::*;

/// Everything the model reports at one instant (spec §4 outputs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Outputs {
    /// Relative mesh displacements (dynamic transmission errors) \[m\].
    pub x_sp: [f64; PLANETS],
    pub x_rp: [f64; PLANETS],
    /// Their rates \[m/s\].
    pub dx_sp: [f64; PLANETS],
    pub dx_rp: [f64; PLANETS],
    /// Dynamic mesh forces \[N\].
    pub f_sp: [f64; PLANETS],
    pub f_rp: [f64; PLANETS],
    /// Carrier and sun torque \[N·m\].
    pub t_c: f64,
    pub t_s: f64,
    /// Generator speed `hss_ratio × ωs` \[rad/s\].
    pub omega_gen: f64,
    /// Carrier and sun speed \[rad/s\].
    pub omega_c: f64,
    pub omega_s: f64,
    /// Wind speed in use \[m/s\].
    pub v: f64,
    /// Mesh frequency zr ωc / 2π \[Hz\].
    pub f_mesh: f64,
    /// Stiffness of the first sun–planet and ring–planet meshes [N/m].
    pub k_sp1: f64,
    pub k_rp1: f64,
    /// Load-sharing factors of the sun–planet and ring–planet meshes (0 where the
    /// summed force is not positive).
    pub k_gamma_sp: f64,
    pub k_gamma_rp: f64,
}

impl Outputs {
    /// Whether every field is finite (one `or` over all of them, [`all_finite`]; the
    /// pattern names every field, so a new one cannot be left out).
    #[inline]
    pub fn all_finite(&self) -> bool {
        let Outputs {
            x_sp,
            x_rp,
            dx_sp,
            dx_rp,
            f_sp,
            f_rp,
            t_c,
            t_s,
            omega_gen,
            omega_c,
            omega_s,
            v,
            f_mesh,
            k_sp1,
            k_rp1,
            k_gamma_sp,
            k_gamma_rp,
        } = *self;
        let per_planet = [x_sp, x_rp, dx_sp, dx_rp, f_sp, f_rp];
        let scalars = [
            t_c, t_s, omega_gen, omega_c, omega_s, v, f_mesh, k_sp1, k_rp1, k_gamma_sp, k_gamma_rp,
        ];
        all_finite(per_planet.iter().flatten().chain(&scalars))
    }
}

/// Load-sharing factor `N max_i Fi / Σi Fi`, or 0 where `Σi Fi ≤ 0`.
pub fn load_sharing(forces: &[f64; PLANETS]) -> f64 {
    let sum: f64 = forces.iter().sum();
    if sum > 0.0 {
        let max = forces.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        PLANETS as f64 * max / sum
    } else {
        0.0
    }
}

/// The factor on the adaptive integrator's tolerances near a backlash edge (module
/// documentation): a hundredth. Chosen on the wind of seeds 2, 7 and 8, whose meshes
/// open: at the fast setting `rtol = 1e-4`, `max_step = 0.4 ms`, a tenth still left
/// 2.4e-3 to 3.6e-3 of the rated mesh force against `rtol = 1e-10`, a hundredth
/// leaves none beyond the start-up transient's 5.8e-4, for 0.2 % more steps.
pub const CONTACT_TOLERANCE_SCALE: f64 = 0.01;

/// Mesh kinematics and forces at one instant.
struct MeshResponse {
    load: LoadPoint,
    mesh: MeshState,
    omega_c: f64,
    x_sp: [f64; PLANETS],
    x_rp: [f64; PLANETS],
    dx_sp: [f64; PLANETS],
    dx_rp: [f64; PLANETS],
    f_sp: [f64; PLANETS],
    f_rp: [f64; PLANETS],
}

/// The gear stage with its load: an ODE system of dimension [`STATES`].
#[derive(Clone, Debug)]
pub struct GearModel {
    params: Params,
    derived: Derived,
    meshes: Meshes,
    load: Load,
    inputs: LoadInputs,
    /// Reference carrier speed of the coupled source (initial `omega_in`).
    omega_ref: f64,
    /// Planet position errors on the lines of action, `e_pos_i cos α` \[m\].
    position_offset: [f64; PLANETS],
    /// The main shaft of the shaft-coupled source (`None` for the other sources).
    shaft: Option<MainShaft>,
    /// The rotor angle relative to the nominal motion at time `shaft_epoch` \[s\].
    shaft_angle: f64,
    shaft_epoch: f64,
    /// Gains of the equations of motion, multiplied instead of divided by in the
    /// right-hand side: `1/Ic`, `rbc/Ic` (the carrier's acceleration on the lines of
    /// action, `rbc θ̈dev`), `rbs/Js` (`Js` with the generator rotor's inertia for the
    /// shaft-coupled source) and `rbp²/Jp`.
    carrier_gain: f64,
    carrier_line_gain: f64,
    sun_gain: f64,
    planet_gain: f64,
    /// `|δ + p|` below which a sun–planet or ring–planet mesh may be near its gap,
    /// `b + 2|E|` (−∞ without backlash: never).
    near_gap_sp: f64,
    near_gap_rp: f64,
}

impl GearModel {
    /// Validates `params` and builds the model with inputs `inputs`.
    pub fn new(params: Params, inputs: LoadInputs) -> Result<GearModel, ParamError> {
        let derived = Derived::new(&params)?;
        let meshes = Meshes::new(&params, derived.d_sp, derived.d_rp, derived.k_rp);
        let load = Load::new(&params, derived.ratio);
        let cos_alpha = params.pressure_angle.cos();
        let shaft_coupled = params.load_source == LoadSource::ShaftCoupled;
        let shaft = shaft_coupled.then(|| MainShaft::new(&params));
        let sun_inertia = if shaft_coupled {
            params.j_s + params.hss_ratio * params.hss_ratio * params.j_gen
        } else {
            params.j_s
        };
        let near_gap = |b: f64, e: f64| {
            if b > 0.0 {
                b + 2.0 * e.abs()
            } else {
                f64::NEG_INFINITY
            }
        };
        let mut model = GearModel {
            near_gap_sp: near_gap(params.b_sp, params.e_sp),
            near_gap_rp: near_gap(params.b_rp, params.e_rp),
            carrier_gain: 1.0 / derived.i_c,
            carrier_line_gain: derived.rb_c / derived.i_c,
            sun_gain: derived.rb_s / sun_inertia,
            planet_gain: derived.rb_p * derived.rb_p / params.j_p,
            omega_ref: inputs.omega_in,
            position_offset: params.e_pos.map(|e| e * cos_alpha),
            params,
            derived,
            meshes,
            load,
            inputs,
            shaft,
            shaft_angle: 0.0,
            shaft_epoch: 0.0,
        };
        if let Some(shaft) = &model.shaft {
            model.shaft_angle = shaft.initial_angle(inputs.t_in);
        }
        Ok(model)
    }

    pub fn params(&self) -> &Params {
        &self.params
    }

    pub fn derived(&self) -> &Derived {
        &self.derived
    }

    pub fn meshes(&self) -> &Meshes {
        &self.meshes
    }

    pub fn load(&self) -> &Load {
        &self.load
    }

    pub fn inputs(&self) -> &LoadInputs {
        &self.inputs
    }

    /// Sets the inputs, held until the next call.
    pub fn set_inputs(&mut self, inputs: LoadInputs) {
        self.inputs = inputs;
    }

    /// The coupled source's reference speed \[rad/s\].
    pub fn omega_ref(&self) -> f64 {
        self.omega_ref
    }

    /// Sets the coupled source's reference speed (taken from `omega_in` when the
    /// simulation starts, restored with an FMU state).
    pub fn set_omega_ref(&mut self, omega_ref: f64) {
        self.omega_ref = omega_ref;
    }

    /// The main shaft's rotor angle (relative to the nominal motion, source 8) and
    /// the time it holds at \[s\].
    pub fn shaft_angle(&self) -> (f64, f64) {
        (self.shaft_angle, self.shaft_epoch)
    }

    /// Sets the main shaft's rotor angle at time `epoch` (restored with an FMU state).
    pub fn set_shaft_angle(&mut self, angle: f64, epoch: f64) {
        self.shaft_angle = angle;
        self.shaft_epoch = epoch;
    }

    /// Moves the main shaft's rotor angle `dt` on under the input held now, to the
    /// time `epoch` (called when a communication step ends; only the time for the
    /// other sources).
    pub fn advance_shaft(&mut self, dt: f64, epoch: f64) {
        if let Some(s) = &self.shaft {
            self.shaft_angle = s.advance(
                self.shaft_angle,
                dt,
                self.inputs.omega_rotor,
                self.omega_ref,
            );
        }
        self.shaft_epoch = epoch;
    }

    /// Quasi-static equilibrium of the load at `t0` under mean stiffness
    /// ([`super::statics`]): the meshes carry `Tc/(2N rbc)` on average, shared out by
    /// the planet position errors, through the mean stiffness plus the backlash (a
    /// planet an error unloads in its gap or on its back flank), mesh errors
    /// ignored, rates zero, θc = 0 and Φ(0) = 0. For the coupled source the carrier
    /// starts at the reference speed.
    pub fn initial_state(&self, t0: f64) -> State {
        let d = &self.derived;
        let p = &self.params;
        let load = self.load.at(t0, &self.inputs, self.omega_ref);
        let force = load.t_c / (2.0 * PLANETS as f64 * d.rb_c);
        let meshes = MeshPair {
            k_sp: p.k_sp,
            k_rp: d.k_rp,
            b_sp: p.b_sp,
            b_rp: p.b_rp,
        };
        let (w_s, w_p) = quasi_static(&meshes, &self.position_offset, force);
        let mut y = State::zeros();
        y[W_S] = w_s;
        for (i, w) in w_p.iter().enumerate() {
            y[W_P + i] = *w;
        }
        y
    }

    /// The load at time `t` with the inputs held now (before the main shaft's
    /// torque, which depends on the state): a function of `t` alone while the inputs
    /// hold, which an integrator's stages at one time may share.
    #[inline(always)]
    pub fn load_at(&self, t: f64) -> LoadPoint {
        self.load.at(t, &self.inputs, self.omega_ref)
    }

    /// Mesh kinematics and forces at `(t, y)`; `shaft_dt` is the time since the
    /// main shaft's angle (`t` − its epoch, passed separately so that a simulation can
    /// compute it in its own relative time).
    #[inline(always)]
    fn respond(&self, t: f64, shaft_dt: f64, y: &State) -> MeshResponse {
        self.respond_to(self.load_at(t), shaft_dt, y)
    }

    /// [`GearModel::respond`] with the load `load` = [`GearModel::load_at`]`(t)`.
    #[inline(always)]
    fn respond_to(&self, mut load: LoadPoint, shaft_dt: f64, y: &State) -> MeshResponse {
        let y = &y.data.0[0];
        let p = &self.params;
        let d = &self.derived;
        if let Some(shaft) = &self.shaft {
            load.t_c = shaft.torque(
                self.shaft_angle,
                shaft_dt,
                y[THETA_DEV],
                y[OMEGA_DEV],
                self.inputs.omega_rotor,
                self.omega_ref,
            );
        }
        let omega_c = load.omega_c + y[OMEGA_DEV];
        let z_r = p.z_r as f64;
        let mesh = self
            .meshes
            .at(z_r.mul_add(y[THETA_NOM], z_r * y[THETA_DEV]), z_r * omega_c);
        let mut r = MeshResponse {
            load,
            mesh,
            omega_c,
            x_sp: [0.0; PLANETS],
            x_rp: [0.0; PLANETS],
            dx_sp: [0.0; PLANETS],
            dx_rp: [0.0; PLANETS],
            f_sp: [0.0; PLANETS],
            f_rp: [0.0; PLANETS],
        };
        for i in 0..PLANETS {
            let (w, dw) = (y[W_P + i], y[DW_P + i]);
            let offset = self.position_offset[i];
            r.x_sp[i] = w - y[W_S] + offset - mesh.e_sp[i];
            r.dx_sp[i] = dw - y[DW_S] - mesh.de_sp[i];
            r.x_rp[i] = -w + offset - mesh.e_rp[i];
            r.dx_rp[i] = -dw - mesh.de_rp[i];
            r.f_sp[i] = mesh.k_sp[i].mul_add(backlash(r.x_sp[i], p.b_sp), d.c_sp * r.dx_sp[i]);
            r.f_rp[i] = mesh.k_rp[i].mul_add(backlash(r.x_rp[i], p.b_rp), d.c_rp * r.dx_rp[i]);
        }
        r
    }

    /// Whether some mesh may be near its backlash edge at `y`: `|δ + p| < b + 2|E|`
    /// (module documentation).
    #[inline(always)]
    fn near_gap(&self, y: &State) -> bool {
        let y = &y.data.0[0];
        let mut near = false;
        for i in 0..PLANETS {
            let offset = self.position_offset[i];
            near |= (y[W_P + i] - y[W_S] + offset).abs() < self.near_gap_sp;
            near |= (offset - y[W_P + i]).abs() < self.near_gap_rp;
        }
        near
    }

    /// The outputs of spec §4 at `(t, y)`.
    pub fn outputs(&self, t: f64, y: &State) -> Outputs {
        self.outputs_at(t, t - self.shaft_epoch, y)
    }

    /// The outputs at `(t, y)`, `shaft_dt` after the main shaft's angle.
    #[inline(always)]
    pub fn outputs_at(&self, t: f64, shaft_dt: f64, y: &State) -> Outputs {
        self.outputs_of(&self.respond(t, shaft_dt, y), y)
    }

    /// The right-hand side and the outputs at `(t, y)` from one evaluation of the
    /// meshes (each bit for bit what [`GearModel::derivatives_at`] and
    /// [`GearModel::outputs_at`] give).
    pub fn derivatives_and_outputs_at(&self, t: f64, shaft_dt: f64, y: &State) -> (State, Outputs) {
        self.derivatives_and_outputs_with(self.load_at(t), shaft_dt, y)
    }

    /// [`GearModel::derivatives_and_outputs_at`] with the load `load` =
    /// [`GearModel::load_at`]`(t)` (the same bits).
    #[inline(always)]
    pub fn derivatives_and_outputs_with(
        &self,
        load: LoadPoint,
        shaft_dt: f64,
        y: &State,
    ) -> (State, Outputs) {
        let r = self.respond_to(load, shaft_dt, y);
        (self.derivatives_of(&r, y), self.outputs_of(&r, y))
    }

    #[inline(always)]
    fn outputs_of(&self, r: &MeshResponse, y: &State) -> Outputs {
        let d = &self.derived;
        let omega_s = (y[DW_S] + 2.0 * d.rb_c * r.omega_c) / d.rb_s;
        Outputs {
            x_sp: r.x_sp,
            x_rp: r.x_rp,
            dx_sp: r.dx_sp,
            dx_rp: r.dx_rp,
            f_sp: r.f_sp,
            f_rp: r.f_rp,
            t_c: r.load.t_c,
            t_s: r.load.t_s,
            omega_gen: self.params.hss_ratio * omega_s,
            omega_c: r.omega_c,
            omega_s,
            v: r.load.v,
            f_mesh: self.params.z_r as f64 * r.omega_c / (2.0 * std::f64::consts::PI),
            k_sp1: r.mesh.k_sp[0],
            k_rp1: r.mesh.k_rp[0],
            k_gamma_sp: load_sharing(&r.f_sp),
            k_gamma_rp: load_sharing(&r.f_rp),
        }
    }
}

impl GearModel {
    /// The right-hand side at `(t, y)`, `shaft_dt` after the main shaft's angle.
    #[inline(always)]
    pub fn derivatives_at(&self, t: f64, shaft_dt: f64, y: &State) -> State {
        self.derivatives_of(&self.respond(t, shaft_dt, y), y)
    }

    /// [`GearModel::derivatives_at`] with the load `load` = [`GearModel::load_at`]`(t)`
    /// (the same bits).
    #[inline(always)]
    pub fn derivatives_with(&self, load: LoadPoint, shaft_dt: f64, y: &State) -> State {
        self.derivatives_of(&self.respond_to(load, shaft_dt, y), y)
    }

    #[inline(always)]
    fn derivatives_of(&self, r: &MeshResponse, y: &State) -> State {
        let d = &self.derived;
        let y = &y.data.0[0];
        // Every acceleration waits for the forces, which wait for the mesh
        // excitation: the operations after the forces are arranged for a short chain
        // of dependent ones. The two kinds of mesh summed separately, then together;
        // `Tc − rbc ΣF` as one fused multiply-add; `rbc θ̈dev` from it directly, beside
        // `θ̈dev`, not as a further product of `θ̈dev`.
        let sum = |f: &[f64; PLANETS]| f[1..].iter().fold(f[0], |s, x| s + x);
        let sum_sp = sum(&r.f_sp);
        let sum_all = sum_sp + sum(&r.f_rp);
        let torque_left = (-d.rb_c).mul_add(sum_all, r.load.t_c);
        let carrier_acc = torque_left * self.carrier_gain;
        let line_acc = torque_left * self.carrier_line_gain;
        let mut dy = [0.0; STATES];
        dy[THETA_NOM] = r.load.omega_c;
        dy[THETA_DEV] = y[OMEGA_DEV];
        dy[W_S] = y[DW_S];
        dy[OMEGA_DEV] = carrier_acc;
        dy[DW_S] = self.sun_gain * (d.rb_s * sum_sp - r.load.t_s) - 2.0 * line_acc;
        for i in 0..PLANETS {
            dy[W_P + i] = y[DW_P + i];
            dy[DW_P + i] = self.planet_gain * (r.f_rp[i] - r.f_sp[i]) - line_acc;
        }
        State::from(dy)
    }
}

impl OdeSystem<STATES> for GearModel {
    #[inline(always)]
    fn derivatives(&self, t: f64, y: &State) -> State {
        self.derivatives_at(t, t - self.shaft_epoch, y)
    }

    /// [`CONTACT_TOLERANCE_SCALE`] where some mesh may be near its gap, else 1.
    #[inline(always)]
    fn tolerance_scale(&self, y: &State) -> f64 {
        if self.near_gap(y) {
            CONTACT_TOLERANCE_SCALE
        } else {
            1.0
        }
    }
}
