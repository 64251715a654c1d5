//! PlanetaryGear's payload in a serialized FMU state (the envelope — magic, version,
//! GUID, state-machine state, times, checksum — is `fmi2_export::fmu_state`'s).
//!
//! # Serialized format, version 5
//!
//! All numbers little-endian; `f64` as its IEEE-754 bits, `bool` as one byte 0 or 1.
//! After the envelope's times come:
//!
//! | field | type |
//! |---|---|
//! | parameters, in the declaration order of `Params` (integers as i32, `load_source` as its FMU value, then `e_pos1..3`, then the drivetrain `k_lss`, `c_lss`, `J_gen`, `hss_ratio`) | 43 × i32/f64 |
//! | solver settings: kind (FMU value), rtol, max_step, rk4_step, max_steps_per_call | i32, 3 × f64, i32 |
//! | inputs: T_in, omega_in, v_wind, T_gen, omega_rotor, T_em | 6 × f64 |
//! | whether the host set `rtol` (then fmi2SetupExperiment's tolerance does not replace it) | bool |
//! | simulation present (the envelope's) | bool |
//! | if present: start time of the simulation (origin), inputs in use (as above), omega_ref, the main shaft's rotor angle ψr | 9 × f64 |
//! | integrator (time relative to the origin): state count N, t, y, h | u32, f64, N × f64, f64 |
//! | derivative kept (always false: no integrator keeps one), derivative (zeros) | bool, N × f64 |
//! | step-size controller memory `err_prev` | f64 |
//! | counters: steps, rejected, rhs_calls | 3 × u64 |
//!
//! Version 5 adds whether the host set `rtol` to version 4, which added the
//! drivetrain of load source 8 (parameters, inputs, angle) to version 3. Reading refuses unknown codes (`load_source`, `solver`), a state
//! count other than this model's, a kept derivative and a derivative field that is
//! not 0, so that an accepted state serializes back to the same bytes. Then
//! [`validate_snapshot`] checks the simulation as strictly as a parameter: the
//! simulation's origin equal to the start time and its time equal to the instance's;
//! the inputs in use, the reference speed and the main shaft's angle finite; the integrator's step positive,
//! finite and within `max_step` (DP5, and the guarded RK4's DP5) or equal to
//! `rk4_step` (RK4), a finite non-negative controller memory. fmi2SetFMUstate then rebuilds
//! the simulation, which checks the parameters and settings as
//! fmi2ExitInitializationMode does. Versions 1 and 2 (without the planet position
//! errors, the origin or `max_steps_per_call`), 3 (without the shafts) and 4
//! (without the `rtol` flag) are no longer read.

use fmi2_export::bytes::{Reader, Writer};
use fmi2_export::compact::Compact;
use fmi2_export::SavedTimes;

use super::variables::Variables;
use crate::load::LoadInputs;
use crate::model::{LoadSource, Params, STATES};
use crate::simulation::{SimulationSnapshot, SolverKind, SolverSettings};
use crate::solver::{Snapshot, SolverStats};

/// The first bytes of a serialized state.
pub const MAGIC: [u8; 8] = *b"PGEARFMU";
/// The version of the serialized format written.
pub const FORMAT_VERSION: u32 = 5;

fn write_inputs(w: &mut Writer, u: &LoadInputs) {
    for x in u.to_array() {
        w.f64(x);
    }
}

fn read_inputs(r: &mut Reader<'_>) -> Result<LoadInputs, String> {
    Ok(LoadInputs {
        t_in: r.f64()?,
        omega_in: r.f64()?,
        v_wind: r.f64()?,
        t_gen: r.f64()?,
        omega_rotor: r.f64()?,
        t_em: r.f64()?,
    })
}

fn read_states(r: &mut Reader<'_>) -> Result<[f64; STATES], String> {
    let mut y = [0.0; STATES];
    for x in &mut y {
        *x = r.f64()?;
    }
    Ok(y)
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
        k_lss,
        c_lss,
        j_gen,
        hss_ratio,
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
    for x in [k_lss, c_lss, j_gen, hss_ratio] {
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
        k_lss: r.f64()?,
        c_lss: r.f64()?,
        j_gen: r.f64()?,
        hss_ratio: r.f64()?,
    })
}

/// Writes the parameters, solver settings and inputs.
pub fn write_values(v: &Variables, w: &mut Writer) {
    write_params(w, &v.params);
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
    write_inputs(w, &v.inputs);
    w.bool(v.rtol_given);
}

/// Reads what [`write_values`] wrote.
pub fn read_values(r: &mut Reader<'_>) -> Result<Variables, String> {
    let params = read_params(r)?;
    let kind = r.i32()?;
    let settings = SolverSettings {
        kind: SolverKind::from_value(kind).ok_or_else(|| format!("solver {kind} unknown"))?,
        rtol: r.f64()?,
        max_step: r.f64()?,
        rk4_step: r.f64()?,
        max_steps_per_call: r.i32()?,
    };
    let inputs = read_inputs(r)?;
    Ok(Variables {
        params,
        settings,
        inputs,
        rtol_given: r.bool()?,
    })
}

/// Writes the simulation's snapshot.
pub fn write_snapshot(s: &SimulationSnapshot, w: &mut Writer) {
    w.f64(s.origin);
    write_inputs(w, &s.inputs);
    w.f64(s.omega_ref);
    w.f64(s.shaft_angle);
    let Snapshot {
        t,
        y,
        h,
        err_prev,
        stats,
    } = s.integrator;
    w.u32(STATES as u32);
    w.f64(t);
    y.iter().for_each(|&x| w.f64(x));
    w.f64(h);
    // No derivative is kept (the field of a format that allowed one).
    w.bool(false);
    (0..STATES).for_each(|_| w.f64(0.0));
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

/// Reads what [`write_snapshot`] wrote.
pub fn read_snapshot(r: &mut Reader<'_>) -> Result<SimulationSnapshot, String> {
    let origin = r.f64()?;
    let inputs = read_inputs(r)?;
    let omega_ref = r.f64()?;
    let shaft_angle = r.f64()?;
    let n = r.u32()?;
    if n as usize != STATES {
        return Err(format!("{n} integrator states, this FMU has {STATES}"));
    }
    let t = r.f64()?;
    let y = read_states(r)?;
    let h = r.f64()?;
    if r.bool()? {
        return Err("the integrators of this FMU keep no derivative, but one is saved".into());
    }
    if read_states(r)?.iter().any(|x| x.to_bits() != 0) {
        return Err("no derivative is kept, but its fields are not 0".into());
    }
    let err_prev = r.f64()?;
    let stats = SolverStats {
        steps: r.u64()?,
        rejected: r.u64()?,
        rhs_calls: r.u64()?,
    };
    Ok(SimulationSnapshot {
        origin,
        inputs,
        omega_ref,
        shaft_angle,
        integrator: Snapshot {
            t,
            y,
            h,
            err_prev,
            stats,
        },
    })
}

/// Checks a deserialized snapshot against the values and the instance's times (see
/// the module documentation).
pub fn validate_snapshot(
    v: &Variables,
    sim: &SimulationSnapshot,
    times: SavedTimes,
) -> Result<(), String> {
    let finite = |name: &str, x: f64| {
        if x.is_finite() {
            Ok(())
        } else {
            Err(format!("{name} = {} is not finite", Compact(x)))
        }
    };
    let t = times.time;
    if sim.origin.to_bits() != times.start_time.to_bits() {
        return Err(format!(
            "the simulation starts at {}, the experiment at {}",
            Compact(sim.origin),
            Compact(times.start_time)
        ));
    }
    let [t_in, omega_in, v_wind, t_gen, omega_rotor, t_em] = sim.inputs.to_array();
    for (name, x) in [
        ("T_in in use", t_in),
        ("omega_in in use", omega_in),
        ("v_wind in use", v_wind),
        ("T_gen in use", t_gen),
        ("omega_rotor in use", omega_rotor),
        ("T_em in use", t_em),
        ("omega_ref", sim.omega_ref),
        ("main-shaft rotor angle", sim.shaft_angle),
    ] {
        finite(name, x)?;
    }
    let i = &sim.integrator;
    finite("integrator time", i.t)?;
    // The integrator ends a step on the instance's time up to rounding, or (RK4) on a
    // grid point within its landing tolerance (`solver::rk4`, at most
    // 1e-9·h + 16ε|τ| + 2ε|t0|) of it; the communication point tolerance would let
    // a mutated state sit far from its time at large t.
    let scale = t.abs().max(sim.origin.abs()).max(i.t.abs());
    let mut tolerance = 16.0 * f64::EPSILON * scale + 2.0 * f64::EPSILON * sim.origin.abs();
    if matches!(v.settings.kind, SolverKind::Rk4 | SolverKind::Rk4Guarded) {
        tolerance += 1e-9 * v.settings.rk4_step;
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
    let settings = &v.settings;
    let step_ok = match settings.kind {
        // (The guarded RK4 keeps its Dormand–Prince's proposal.)
        SolverKind::Adaptive | SolverKind::Rk4Guarded => {
            i.h.is_finite() && i.h >= 0.0 && i.h <= settings.max_step
        }
        SolverKind::Rk4 => i.h.to_bits() == settings.rk4_step.to_bits(),
    };
    if !step_ok {
        return Err(format!(
            "integrator step {} is not allowed by the solver settings (adaptive, rk4_guarded: [0, max_step = {}]; rk4: rk4_step = {})",
            Compact(i.h),
            Compact(settings.max_step),
            Compact(settings.rk4_step)
        ));
    }
    if !(i.err_prev.is_finite() && i.err_prev >= 0.0) {
        return Err(format!(
            "step-size controller memory {} is not a finite number >= 0",
            Compact(i.err_prev)
        ));
    }
    Ok(())
}
