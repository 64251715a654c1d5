//! FMU states: fmi2GetFMUstate / fmi2SetFMUstate and their serialization.
//!
//! An [`FmuState`] is a plain-data copy of everything that determines how an instance
//! continues: the variable values, the simulation's snapshot (inputs in use,
//! reference speed, integrator), the experiment's time frame, the current and last
//! successful times and the state of the state machine. Restoring it rebuilds the
//! simulation from the parameters and continues bit-identically, in this process or,
//! after serialization, in another one.
//!
//! # Serialized format, version 3
//!
//! All numbers little-endian; `f64` as its IEEE-754 bits, `bool` as one byte 0 or 1.
//!
//! | field | type |
//! |---|---|
//! | magic `"PGEARFMU"` | 8 bytes |
//! | format version (2) | u32 |
//! | GUID length n, GUID (UTF-8) | u32, n bytes |
//! | state-machine state ([`State::code`]) | u32 |
//! | start time | f64 |
//! | stop time defined, stop time (0 if not) | bool, f64 |
//! | time as `hi`, `lo` of its [`Clock`], last successful time | 3 × f64 |
//! | parameters, in the declaration order of `Params` (integers as i32, `load_source` as its FMU value, then `e_pos1..3`) | 39 × i32/f64 |
//! | solver settings: kind (FMU value), rtol, max_step, rk4_step, max_steps_per_call | i32, 3 × f64, i32 |
//! | inputs: T_in, omega_in, v_wind, T_gen | 4 × f64 |
//! | simulation present | bool |
//! | if present: start time of the simulation (origin), inputs in use (as above), omega_ref | 6 × f64 |
//! | integrator (time relative to the origin): state count N, t, y, h | u32, f64, N × f64, f64 |
//! | derivative kept, derivative (zeros if not) | bool, N × f64 |
//! | step-size controller memory `err_prev` | f64 |
//! | counters: steps, rejected, rhs_calls | 3 × u64 |
//! | FNV-1a 64 checksum of all bytes before it | u64 |
//!
//! Deserialization checks the magic, the version, the checksum, the GUID (a state of
//! a different FMU interface is refused), every enumeration value and the exact
//! length, and that the fields of absent values (stop time, derivative) are 0, so
//! that an accepted state serializes back to the same bytes; any mismatch is an
//! error with a message, never a panic. The checksum only
//! catches accidents (anyone can recompute it), so every field is then validated as
//! strictly as a parameter ([`validate`]): every Real finite; the times ordered
//! (start ≤ last successful ≤ current ≤ stop, the clock's low part below the high
//! part's precision); the simulation's origin equal to the start time and its time
//! equal to the instance's; the integrator's step positive, finite and within
//! `max_step` (DP5) or equal to `rk4_step` (RK4), no kept derivative, a finite
//! non-negative controller memory; the state machine's state consistent with the
//! simulation being present. fmi2SetFMUstate then rebuilds the simulation, which
//! checks the parameters and settings as fmi2ExitInitializationMode does.
//! Versions 1 and 2 (without the planet position errors, the origin or
//! `max_steps_per_call`) are no longer read.

use crate::compact::Compact;
use crate::load::LoadInputs;
use crate::model::{LoadSource, Params, STATES};
use crate::simulation::{Simulation, SimulationSnapshot, SolverKind, SolverSettings};
use crate::solver::{Snapshot, SolverStats};

use super::boundary::Refusal;
use super::instance::{same_time, Clock, Instance};
use super::state_machine::State;
use super::variables::{first_non_finite_result, Variables};

/// The first bytes of a serialized state.
pub const MAGIC: [u8; 8] = *b"PGEARFMU";
/// The version of the serialized format written.
pub const FORMAT_VERSION: u32 = 3;

/// A saved FMU state.
#[derive(Clone, Debug, PartialEq)]
pub struct FmuState {
    variables: Variables,
    simulation: Option<SimulationSnapshot>,
    start_time: f64,
    stop_time: Option<f64>,
    clock: Clock,
    last_successful_time: f64,
    state: State,
}

impl Instance {
    /// fmi2GetFMUstate: a copy of everything that determines how the instance
    /// continues.
    pub fn save(&self) -> FmuState {
        FmuState {
            variables: self.variables.clone(),
            simulation: self.simulation.as_ref().map(Simulation::snapshot),
            start_time: self.start_time,
            stop_time: self.stop_time,
            clock: self.clock,
            last_successful_time: self.last_successful_time,
            state: self.state,
        }
    }

    /// fmi2SetFMUstate: continues from `saved`.
    pub fn restore(&mut self, saved: &FmuState) -> Result<(), Refusal> {
        let simulation = match &saved.simulation {
            None => None,
            Some(snapshot) => {
                let v = &saved.variables;
                let sim = Simulation::from_snapshot(v.params.clone(), v.settings, snapshot)
                    .map_err(|e| {
                        Refusal::error(format!("the saved parameters are invalid: {e}"))
                    })?;
                if let Some((name, x)) =
                    first_non_finite_result(&sim.outputs(), sim.model().derived())
                {
                    return Err(Refusal::error(format!(
                        "the saved state gives the non-finite result `{name}` = {}",
                        Compact(x)
                    )));
                }
                Some(sim)
            }
        };
        self.variables = saved.variables.clone();
        self.simulation = simulation;
        self.start_time = saved.start_time;
        self.stop_time = saved.stop_time;
        self.clock = saved.clock;
        self.last_successful_time = saved.last_successful_time;
        self.state = saved.state;
        Ok(())
    }
}

/// FNV-1a, 64 bit.
fn checksum(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

struct Writer(Vec<u8>);

impl Writer {
    fn bytes(&mut self, b: &[u8]) {
        self.0.extend_from_slice(b);
    }
    fn u32(&mut self, x: u32) {
        self.bytes(&x.to_le_bytes());
    }
    fn i32(&mut self, x: i32) {
        self.bytes(&x.to_le_bytes());
    }
    fn u64(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }
    fn f64(&mut self, x: f64) {
        self.bytes(&x.to_le_bytes());
    }
    fn bool(&mut self, x: bool) {
        self.bytes(&[u8::from(x)]);
    }
    fn inputs(&mut self, u: &LoadInputs) {
        let LoadInputs {
            t_in,
            omega_in,
            v_wind,
            t_gen,
        } = *u;
        for x in [t_in, omega_in, v_wind, t_gen] {
            self.f64(x);
        }
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let chunk = self
            .pos
            .checked_add(N)
            .and_then(|end| self.bytes.get(self.pos..end))
            .ok_or_else(|| format!("truncated: {} bytes end inside a field", self.bytes.len()))?;
        self.pos += N;
        let mut out = [0; N];
        out.copy_from_slice(chunk);
        Ok(out)
    }
    fn slice(&mut self, n: usize) -> Result<&'a [u8], String> {
        let chunk = self
            .pos
            .checked_add(n)
            .and_then(|end| self.bytes.get(self.pos..end))
            .ok_or_else(|| format!("truncated: {} bytes end inside a field", self.bytes.len()))?;
        self.pos += n;
        Ok(chunk)
    }
    fn u32(&mut self) -> Result<u32, String> {
        self.take().map(u32::from_le_bytes)
    }
    fn i32(&mut self) -> Result<i32, String> {
        self.take().map(i32::from_le_bytes)
    }
    fn u64(&mut self) -> Result<u64, String> {
        self.take().map(u64::from_le_bytes)
    }
    fn f64(&mut self) -> Result<f64, String> {
        self.take().map(f64::from_le_bytes)
    }
    fn bool(&mut self) -> Result<bool, String> {
        match self.take::<1>()? {
            [0] => Ok(false),
            [1] => Ok(true),
            [b] => Err(format!("byte {} is {b}, not a boolean", self.pos - 1)),
        }
    }
    fn inputs(&mut self) -> Result<LoadInputs, String> {
        Ok(LoadInputs {
            t_in: self.f64()?,
            omega_in: self.f64()?,
            v_wind: self.f64()?,
            t_gen: self.f64()?,
        })
    }
    fn states(&mut self) -> Result<[f64; STATES], String> {
        let mut y = [0.0; STATES];
        for x in &mut y {
            *x = self.f64()?;
        }
        Ok(y)
    }
}

fn write_params(w: &mut Writer, p: &Params) {
    // Destructured so that a new field does not compile until it is serialized.
    let Params {
        z_s,
        z_p,
        z_r,
        module,
        pressure_angle,
        j_s,
        j_p,
        j_c,
        m_p,
        k_sp,
        ki,
        k_fluct,
        harmonics,
        zeta,
        b_sp,
        b_rp,
        e_sp,
        e_rp,
        gamma_rs,
        weibull_k,
        weibull_c,
        wind_sample_period,
        rho,
        rotor_radius,
        cp,
        p_rated,
        omega_rated,
        v_cut_in,
        v_cut_out,
        t_mean,
        cyclic_amplitude,
        cyclic_frequency,
        omega_const,
        seed,
        load_source,
        e_pos,
    } = *p;
    for z in [z_s, z_p, z_r] {
        w.i32(z);
    }
    for x in [
        module,
        pressure_angle,
        j_s,
        j_p,
        j_c,
        m_p,
        k_sp,
        ki,
        k_fluct,
    ] {
        w.f64(x);
    }
    w.i32(harmonics);
    for x in [
        zeta,
        b_sp,
        b_rp,
        e_sp,
        e_rp,
        gamma_rs,
        weibull_k,
        weibull_c,
        wind_sample_period,
        rho,
        rotor_radius,
        cp,
        p_rated,
        omega_rated,
        v_cut_in,
        v_cut_out,
        t_mean,
        cyclic_amplitude,
        cyclic_frequency,
        omega_const,
    ] {
        w.f64(x);
    }
    w.i32(seed);
    w.i32(load_source as i32);
    for x in e_pos {
        w.f64(x);
    }
}

fn read_params(r: &mut Reader<'_>) -> Result<Params, String> {
    // Fields are read in the order written (struct expressions evaluate in order).
    Ok(Params {
        z_s: r.i32()?,
        z_p: r.i32()?,
        z_r: r.i32()?,
        module: r.f64()?,
        pressure_angle: r.f64()?,
        j_s: r.f64()?,
        j_p: r.f64()?,
        j_c: r.f64()?,
        m_p: r.f64()?,
        k_sp: r.f64()?,
        ki: r.f64()?,
        k_fluct: r.f64()?,
        harmonics: r.i32()?,
        zeta: r.f64()?,
        b_sp: r.f64()?,
        b_rp: r.f64()?,
        e_sp: r.f64()?,
        e_rp: r.f64()?,
        gamma_rs: r.f64()?,
        weibull_k: r.f64()?,
        weibull_c: r.f64()?,
        wind_sample_period: r.f64()?,
        rho: r.f64()?,
        rotor_radius: r.f64()?,
        cp: r.f64()?,
        p_rated: r.f64()?,
        omega_rated: r.f64()?,
        v_cut_in: r.f64()?,
        v_cut_out: r.f64()?,
        t_mean: r.f64()?,
        cyclic_amplitude: r.f64()?,
        cyclic_frequency: r.f64()?,
        omega_const: r.f64()?,
        seed: r.i32()?,
        load_source: {
            let value = r.i32()?;
            LoadSource::from_value(value).ok_or_else(|| format!("load_source {value} unknown"))?
        },
        e_pos: [r.f64()?, r.f64()?, r.f64()?],
    })
}

/// The serialized form of `state` for the FMU with `guid`.
pub fn serialize(state: &FmuState, guid: &str) -> Vec<u8> {
    let mut w = Writer(Vec::with_capacity(1024));
    w.bytes(&MAGIC);
    w.u32(FORMAT_VERSION);
    w.u32(guid.len() as u32);
    w.bytes(guid.as_bytes());
    w.u32(state.state.code());
    w.f64(state.start_time);
    w.bool(state.stop_time.is_some());
    w.f64(state.stop_time.unwrap_or(0.0));
    w.f64(state.clock.hi);
    w.f64(state.clock.lo);
    w.f64(state.last_successful_time);
    let v = &state.variables;
    write_params(&mut w, &v.params);
    let SolverSettings {
        kind,
        rtol,
        max_step,
        rk4_step,
        max_steps_per_call,
    } = v.settings;
    w.i32(kind as i32);
    for x in [rtol, max_step, rk4_step] {
        w.f64(x);
    }
    w.i32(max_steps_per_call);
    w.inputs(&v.inputs);
    w.bool(state.simulation.is_some());
    if let Some(s) = &state.simulation {
        w.f64(s.origin);
        w.inputs(&s.inputs);
        w.f64(s.omega_ref);
        let Snapshot {
            t,
            y,
            h,
            dydt,
            err_prev,
            stats,
        } = s.integrator;
        w.u32(STATES as u32);
        w.f64(t);
        y.iter().for_each(|&x| w.f64(x));
        w.f64(h);
        w.bool(dydt.is_some());
        dydt.unwrap_or([0.0; STATES]).iter().for_each(|&x| w.f64(x));
        w.f64(err_prev);
        let SolverStats {
            steps,
            rejected,
            rhs_calls,
        } = stats;
        for n in [steps, rejected, rhs_calls] {
            w.u64(n);
        }
    }
    let sum = checksum(&w.0);
    w.u64(sum);
    w.0
}

/// The state serialized in `bytes`, checked against the FMU's `guid`.
pub fn deserialize(bytes: &[u8], guid: &str) -> Result<FmuState, String> {
    let mut r = Reader { bytes, pos: 0 };
    if r.take::<8>().ok() != Some(MAGIC) {
        return Err("not a serialized PlanetaryGear FMU state (wrong magic bytes)".into());
    }
    let version = r.u32()?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    let (body, sum) = bytes
        .split_last_chunk::<8>()
        .ok_or("truncated: no checksum")?;
    if checksum(body) != u64::from_le_bytes(*sum) {
        return Err(format!(
            "checksum mismatch: the {} bytes are corrupt or truncated",
            bytes.len()
        ));
    }
    // From here on the fields are read from the checksummed part only.
    r.bytes = body;
    let n = r.u32()? as usize;
    let saved_guid = r.slice(n)?;
    if saved_guid != guid.as_bytes() {
        return Err(format!(
            "saved by an FMU with GUID {}, this FMU has GUID {guid}",
            String::from_utf8_lossy(saved_guid)
        ));
    }
    let code = r.u32()?;
    let state = State::from_code(code)
        .filter(|s| !matches!(s, State::StepInProgress | State::Fatal))
        .ok_or_else(|| format!("state-machine state {code} cannot be restored"))?;
    let start_time = r.f64()?;
    let stop_defined = r.bool()?;
    let stop = r.f64()?;
    if !stop_defined && stop.to_bits() != 0 {
        return Err("the stop time is undefined but its field is not 0".into());
    }
    let clock = Clock {
        hi: r.f64()?,
        lo: r.f64()?,
    };
    let last_successful_time = r.f64()?;
    let params = read_params(&mut r)?;
    let kind = r.i32()?;
    let settings = SolverSettings {
        kind: SolverKind::from_value(kind).ok_or_else(|| format!("solver {kind} unknown"))?,
        rtol: r.f64()?,
        max_step: r.f64()?,
        rk4_step: r.f64()?,
        max_steps_per_call: r.i32()?,
    };
    let inputs = r.inputs()?;
    let simulation = if r.bool()? {
        let origin = r.f64()?;
        let sim_inputs = r.inputs()?;
        let omega_ref = r.f64()?;
        let n = r.u32()?;
        if n as usize != STATES {
            return Err(format!("{n} integrator states, this FMU has {STATES}"));
        }
        let t = r.f64()?;
        let y = r.states()?;
        let h = r.f64()?;
        let has_dydt = r.bool()?;
        let dydt = r.states()?;
        if !has_dydt && dydt.iter().any(|x| x.to_bits() != 0) {
            return Err("no derivative is kept, but its fields are not 0".into());
        }
        let err_prev = r.f64()?;
        let stats = SolverStats {
            steps: r.u64()?,
            rejected: r.u64()?,
            rhs_calls: r.u64()?,
        };
        Some(SimulationSnapshot {
            origin,
            inputs: sim_inputs,
            omega_ref,
            integrator: Snapshot {
                t,
                y,
                h,
                dydt: has_dydt.then_some(dydt),
                err_prev,
                stats,
            },
        })
    } else {
        None
    };
    if r.pos != body.len() {
        return Err(format!(
            "{} bytes, the fields end after {}",
            bytes.len(),
            r.pos + 8
        ));
    }
    let needs_simulation = matches!(
        state,
        State::StepComplete | State::StepFailed | State::StepCanceled | State::Terminated
    );
    let forbids_simulation = matches!(state, State::Instantiated | State::InitializationMode);
    if (needs_simulation && simulation.is_none()) || (forbids_simulation && simulation.is_some()) {
        return Err(format!(
            "state {state} inconsistent with the simulation being {}",
            if simulation.is_some() {
                "present"
            } else {
                "absent"
            }
        ));
    }
    let saved = FmuState {
        variables: Variables {
            params,
            settings,
            inputs,
        },
        simulation,
        start_time,
        stop_time: stop_defined.then_some(stop),
        clock,
        last_successful_time,
        state,
    };
    validate(&saved)?;
    Ok(saved)
}

/// Checks every field of a deserialized state (see the module documentation).
fn validate(s: &FmuState) -> Result<(), String> {
    let finite = |name: &str, x: f64| {
        if x.is_finite() {
            Ok(())
        } else {
            Err(format!("{name} = {} is not finite", Compact(x)))
        }
    };
    finite("start time", s.start_time)?;
    finite("time", s.clock.hi)?;
    finite("time (low part)", s.clock.lo)?;
    finite("last successful time", s.last_successful_time)?;
    let (t, lo) = (s.clock.hi, s.clock.lo);
    if lo.abs() > f64::EPSILON * t.abs() {
        return Err(format!(
            "the time's low part {} is not below the precision of its high part {}",
            Compact(lo),
            Compact(t)
        ));
    }
    if !(s.start_time <= s.last_successful_time && s.last_successful_time <= t) {
        return Err(format!(
            "times out of order: start {}, last successful {}, current {}",
            Compact(s.start_time),
            Compact(s.last_successful_time),
            Compact(t)
        ));
    }
    if let Some(stop) = s.stop_time {
        finite("stop time", stop)?;
        if !(t <= stop || same_time(t, stop)) {
            return Err(format!(
                "time {} after the stop time {}",
                Compact(t),
                Compact(stop)
            ));
        }
    }
    if let Some((name, x)) = s.variables.first_non_finite() {
        return Err(format!("`{name}` = {} is not finite", Compact(x)));
    }
    let Some(sim) = &s.simulation else {
        // Before initialisation ends the time cannot have left the start time (a
        // later fmi2ExitInitializationMode starts the simulation there).
        if t.to_bits() != s.start_time.to_bits() || lo != 0.0 || s.last_successful_time != t {
            return Err(format!(
                "without a simulation the time {} must be the start time {}",
                Compact(t),
                Compact(s.start_time)
            ));
        }
        return Ok(());
    };
    if sim.origin.to_bits() != s.start_time.to_bits() {
        return Err(format!(
            "the simulation starts at {}, the experiment at {}",
            Compact(sim.origin),
            Compact(s.start_time)
        ));
    }
    let LoadInputs {
        t_in,
        omega_in,
        v_wind,
        t_gen,
    } = sim.inputs;
    for (name, x) in [
        ("T_in in use", t_in),
        ("omega_in in use", omega_in),
        ("v_wind in use", v_wind),
        ("T_gen in use", t_gen),
        ("omega_ref", sim.omega_ref),
    ] {
        finite(name, x)?;
    }
    let i = &sim.integrator;
    finite("integrator time", i.t)?;
    // The integrator ends a step on the instance's time up to rounding, or (RK4) on a
    // grid point within its landing tolerance 1e-9·h + 16ε|τ| of it; the communication
    // point tolerance would let a mutated state sit far from its time at large t.
    let scale = t.abs().max(sim.origin.abs()).max(i.t.abs());
    let mut tolerance = 16.0 * f64::EPSILON * scale;
    if s.variables.settings.kind == crate::simulation::SolverKind::Rk4 {
        tolerance += 1e-9 * s.variables.settings.rk4_step;
    }
    if !(i.t >= 0.0 && (sim.origin + i.t - t).abs() <= tolerance) {
        return Err(format!(
            "the integrator is at {} s after the start {}, the instance at {}",
            Compact(i.t),
            Compact(sim.origin),
            Compact(t)
        ));
    }
    if let Some(k) = i.y.iter().position(|x| !x.is_finite()) {
        return Err(format!(
            "integrator state component {k} = {} is not finite",
            Compact(i.y[k])
        ));
    }
    let settings = &s.variables.settings;
    let step_ok = match settings.kind {
        SolverKind::Adaptive => i.h.is_finite() && i.h >= 0.0 && i.h <= settings.max_step,
        SolverKind::Rk4 => i.h.to_bits() == settings.rk4_step.to_bits(),
    };
    if !step_ok {
        return Err(format!(
            "integrator step {} is not allowed by the solver settings (adaptive: [0,              max_step = {}]; rk4: rk4_step = {})",
            Compact(i.h),
            Compact(settings.max_step),
            Compact(settings.rk4_step)
        ));
    }
    if i.dydt.is_some() {
        return Err("the integrators of this FMU keep no derivative, but one is saved".into());
    }
    if !(i.err_prev.is_finite() && i.err_prev >= 0.0) {
        return Err(format!(
            "step-size controller memory {} is not a finite number >= 0",
            Compact(i.err_prev)
        ));
    }
    Ok(())
}
