//! Load source 8, `shaft_coupled`: the stage between a rotor and a generator that
//! impose their speeds through the compliant main and high-speed shafts. Checked
//! against closed forms with constant mesh stiffness and no mesh errors.

use planetary_gear::load::LoadInputs;
use planetary_gear::model::{Derived, LoadSource, Params, PLANETS};
use planetary_gear::simulation::{Simulation, SolverSettings};

const T0: f64 = 700e3;
const OMEGA0: f64 = 2.1428;

fn params() -> Params {
    Params {
        load_source: LoadSource::ShaftCoupled,
        k_fluct: 0.0,
        e_sp: 0.0,
        e_rp: 0.0,
        ..Params::default()
    }
}

/// Inputs with the rotor at `omega_rotor` and the generator at the rigid ratio of the
/// reference speed.
fn inputs(p: &Params, d: &Derived, omega_rotor: f64) -> LoadInputs {
    LoadInputs {
        t_in: T0,
        omega_in: OMEGA0,
        omega_rotor,
        omega_gen: OMEGA0 * d.ratio * p.hss_ratio,
        ..LoadInputs::default()
    }
}

/// Rotor and generator turning at the rigid ratio keep the initial shaft torque: the
/// start is an exact equilibrium of both shafts and the meshes, `T_c = T0` and
/// `T_hss = T0 / (i N2)`. (Tight tolerance: at the default rtol the error control
/// lets the carrier angle err by rtol × 2π/zr, 6e-8 rad, which the main shaft turns
/// into up to 355 N·m; 2.6 N·m is measured.)
#[test]
fn speeds_at_the_rigid_ratio_transmit_the_initial_torque() {
    let p = params();
    let d = Derived::new(&p).unwrap();
    let settings = SolverSettings {
        rtol: 1e-10,
        ..SolverSettings::default()
    };
    let mut sim = Simulation::new(p.clone(), settings, inputs(&p, &d, OMEGA0), 0.0).unwrap();
    for k in 1..=200 {
        sim.advance_to(if std::env::var("ONE").is_ok() {
            2.0
        } else {
            0.01 * k as f64
        })
        .unwrap();
        if k % 20 == 0 {
            let o = sim.outputs();
            let y = sim.state();
            {
                use planetary_gear::solver::OdeSystem;
                eprintln!("dy {:?}", sim.model().derivatives(sim.time(), y).as_slice());
            }
            eprintln!(
                "{k} {} {} {} y={:?} ratio {} {}",
                o.t_c - T0,
                o.t_hss,
                o.omega_c - OMEGA0,
                y.as_slice(),
                d.ratio,
                2.0 * d.rb_c / d.rb_s
            );
        }
    }
    let o = sim.outputs();
    assert!((o.t_c / T0 - 1.0).abs() < 1e-8, "T_c = {}", o.t_c);
    let t_hss = T0 / (d.ratio * p.hss_ratio);
    assert!((o.t_hss / t_hss - 1.0).abs() < 1e-8, "T_hss = {}", o.t_hss);
    assert!((o.omega_c / OMEGA0 - 1.0).abs() < 1e-9);
    let force = T0 / (2.0 * PLANETS as f64 * d.rb_c);
    for f in o.f_sp.iter().chain(&o.f_rp) {
        assert!((f / force - 1.0).abs() < 1e-8, "F = {f}, expected {force}");
    }
}

/// A rotor faster than the generator's ratio by Δω winds up the drivetrain: once the
/// light stage's transients have died out, the main-shaft torque rises at `K Δω`, with
/// `K` the series stiffness of the main shaft, the meshes (carrier side, sun held:
/// `(1/k_sp + 1/k_rp) / (4 N rbc²)`) and the high-speed shaft referred to the
/// carrier (`k_hss N2² i²`); the stage passes the torque on at its ratio,
/// `T_c = i N2 T_hss`.
#[test]
fn a_speed_difference_winds_up_the_series_stiffness() {
    let p = params();
    let d = Derived::new(&p).unwrap();
    let delta = 1e-3;
    let mut sim = Simulation::new(
        p.clone(),
        SolverSettings::default(),
        inputs(&p, &d, OMEGA0 + delta),
        0.0,
    )
    .unwrap();
    let mesh_compliance = (1.0 / p.k_sp + 1.0 / d.k_rp) / (4.0 * PLANETS as f64 * d.rb_c * d.rb_c);
    let hss_compliance = 1.0 / (p.k_hss * (p.hss_ratio * d.ratio).powi(2));
    let stiffness = 1.0 / (1.0 / p.k_lss + mesh_compliance + hss_compliance);
    let mut samples = Vec::new();
    for k in 1..=150 {
        sim.advance_to(1e-3 * k as f64).unwrap();
        let o = sim.outputs();
        if k >= 50 {
            samples.push((1e-3 * k as f64, o.t_c));
            let ratio = o.t_c / (d.ratio * p.hss_ratio * o.t_hss);
            assert!((ratio - 1.0).abs() < 1e-4, "T_c / (i N2 T_hss) = {ratio}");
        }
    }
    let (t_first, tc_first) = samples[0];
    let (t_last, tc_last) = *samples.last().unwrap();
    let slope = (tc_last - tc_first) / (t_last - t_first);
    assert!(
        (slope / (stiffness * delta) - 1.0).abs() < 2e-3,
        "dT_c/dt = {slope}, K Δω = {}",
        stiffness * delta
    );
}

/// The shafts' input angles move on exactly at each communication point: one call to
/// 0.2 s and 200 calls of 1 ms agree within the integrator's tolerance, and a restored
/// snapshot continues bit for bit.
#[test]
fn communication_points_and_snapshots_keep_the_shaft_angles() {
    let p = params();
    let d = Derived::new(&p).unwrap();
    let u = inputs(&p, &d, OMEGA0 * 1.001);
    let settings = SolverSettings::default();
    let mut once = Simulation::new(p.clone(), settings, u, 0.0).unwrap();
    once.advance_to(0.2).unwrap();
    let mut stepped = Simulation::new(p.clone(), settings, u, 0.0).unwrap();
    for k in 1..=200 {
        stepped.advance_to(1e-3 * k as f64).unwrap();
    }
    let (a, b) = (once.outputs(), stepped.outputs());
    assert!((a.t_c - b.t_c).abs() < 1e-5 * T0, "{} vs {}", a.t_c, b.t_c);
    // A torque that grew by tens of kN·m: a lost or doubled angle update would show.
    assert!(a.t_c - T0 > 5e4, "T_c = {}", a.t_c);

    let snapshot = stepped.snapshot();
    stepped.advance_to(0.3).unwrap();
    let mut restored = Simulation::from_snapshot(p, settings, &snapshot).unwrap();
    restored.advance_to(0.3).unwrap();
    assert_eq!(
        restored.outputs().t_c.to_bits(),
        stepped.outputs().t_c.to_bits()
    );
    assert_eq!(
        restored.outputs().t_hss.to_bits(),
        stepped.outputs().t_hss.to_bits()
    );
}
