//! Load source 8, `shaft_coupled`: the stage between a rotor that imposes its speed
//! through the compliant main shaft and a generator rotor that sits rigidly on the
//! sun, loaded by its electromagnetic torque. Checked against closed forms with
//! constant mesh stiffness and no mesh errors.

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

/// Inputs with the rotor at `omega_rotor` and the generator torque balancing the
/// initial torque through the ratios, times `share`.
fn inputs(p: &Params, d: &Derived, omega_rotor: f64, share: f64) -> LoadInputs {
    LoadInputs {
        t_in: T0,
        omega_in: OMEGA0,
        omega_rotor,
        t_em: share * T0 / (d.ratio * p.hss_ratio),
        ..LoadInputs::default()
    }
}

fn tight() -> SolverSettings {
    SolverSettings {
        rtol: 1e-10,
        ..SolverSettings::default()
    }
}

/// A rotor at the reference speed and a generator torque that balances the initial
/// torque keep the start, an exact equilibrium: `T_c = T0`, the carrier at the rotor's
/// speed, the generator at `i N2` times it, every mesh at `T0 / (2 N rbc)`. (Tight
/// tolerance: at the default rtol the error control lets the carrier angle err by
/// rtol × 2π/zr, 6e-8 rad, which the main shaft turns into up to 355 N·m.)
#[test]
fn a_balanced_drivetrain_keeps_the_initial_torque() {
    let p = params();
    let d = Derived::new(&p).unwrap();
    let mut sim = Simulation::new(p.clone(), tight(), inputs(&p, &d, OMEGA0, 1.0), 0.0).unwrap();
    for k in 1..=200 {
        sim.advance_to(0.01 * k as f64).unwrap();
    }
    let o = sim.outputs();
    assert!((o.t_c / T0 - 1.0).abs() < 1e-8, "T_c = {}", o.t_c);
    assert!((o.omega_c / OMEGA0 - 1.0).abs() < 1e-9);
    let omega_gen = OMEGA0 * d.ratio * p.hss_ratio;
    assert!(
        (o.omega_gen / omega_gen - 1.0).abs() < 1e-9,
        "{}",
        o.omega_gen
    );
    let force = T0 / (2.0 * PLANETS as f64 * d.rb_c);
    for f in o.f_sp.iter().chain(&o.f_rp) {
        assert!((f / force - 1.0).abs() < 1e-8, "F = {f}, expected {force}");
    }
}

/// The FMU's start values are such a balanced start: `T_em`'s is `T_in`'s through the
/// default ratios.
#[test]
fn the_start_values_balance_the_drivetrain() {
    let p = params();
    let d = Derived::new(&p).unwrap();
    let start = LoadInputs::default();
    assert_eq!(start.omega_rotor, OMEGA0);
    assert_eq!(start.t_in, T0);
    let balance = inputs(&p, &d, OMEGA0, 1.0).t_em;
    assert!(
        (start.t_em / balance - 1.0).abs() < 1e-14,
        "{} against {balance}",
        start.t_em
    );
}

/// A 5 % drop of the generator torque rings the drivetrain mode: the generator rotor
/// on the sun (`i² (Js + N2² J_gen)` at the carrier) and the carrier (`Ic`) on the main
/// shaft and the meshes (carrier side, sun held: `(1/k_sp + 1/k_rp) / (4 N rbc²)`),
/// the rotor end held at its speed. The main-shaft torque oscillates at the lower
/// eigenfrequency of that two-inertia chain, about the new balance `i N2 T_em`.
#[test]
fn a_generator_torque_step_rings_the_drivetrain_mode() {
    let p = params();
    let d = Derived::new(&p).unwrap();
    let u = inputs(&p, &d, OMEGA0, 0.95);
    let mut sim = Simulation::new(
        p.clone(),
        tight(),
        LoadInputs {
            t_em: u.t_em / 0.95,
            ..u
        },
        0.0,
    )
    .unwrap();
    sim.set_inputs(u);
    let mesh_compliance = (1.0 / p.k_sp + 1.0 / d.k_rp) / (4.0 * PLANETS as f64 * d.rb_c * d.rb_c);
    let (k1, k2) = (p.k_lss, 1.0 / mesh_compliance);
    let (j1, j2) = (
        d.i_c,
        d.ratio * d.ratio * (p.j_s + p.hss_ratio * p.hss_ratio * p.j_gen),
    );
    // det([k1 + k2 − w² j1, −k2; −k2, k2 − w² j2]) = 0, the lower root.
    let (a, b, c) = (j1 * j2, -(j1 * k2 + j2 * (k1 + k2)), k1 * k2);
    let expected =
        ((-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a)).sqrt() / (2.0 * std::f64::consts::PI);
    let balance = d.ratio * p.hss_ratio * u.t_em;
    let (h, n) = (1e-4, 20_000);
    let mut crossings = Vec::new();
    let mut previous = sim.outputs().t_c - balance;
    for k in 1..=n {
        let t = h * k as f64;
        sim.advance_to(t).unwrap();
        let x = sim.outputs().t_c - balance;
        if previous < 0.0 && x >= 0.0 {
            crossings.push(t - h * x / (x - previous));
        }
        previous = x;
    }
    assert!(crossings.len() > 10, "{crossings:?}");
    let periods = (crossings.len() - 1) as f64;
    let measured = periods / (crossings.last().unwrap() - crossings[0]);
    assert!(
        (measured / expected - 1.0).abs() < 5e-3,
        "{measured} Hz, expected {expected} Hz"
    );
    assert!(expected > 5.0 && expected < 15.0, "{expected} Hz");
}

/// The main shaft's rotor angle moves on exactly at each communication point: one
/// call to 0.2 s and 200 calls of 1 ms agree within the integrator's tolerance, and a
/// restored snapshot continues bit for bit.
#[test]
fn communication_points_and_snapshots_keep_the_shaft_angle() {
    let p = params();
    let d = Derived::new(&p).unwrap();
    let u = inputs(&p, &d, OMEGA0 * 1.001, 1.0);
    let settings = SolverSettings::default();
    let mut once = Simulation::new(p.clone(), settings, u, 0.0).unwrap();
    once.advance_to(0.2).unwrap();
    let mut stepped = Simulation::new(p.clone(), settings, u, 0.0).unwrap();
    for k in 1..=200 {
        stepped.advance_to(1e-3 * k as f64).unwrap();
    }
    let (a, b) = (once.outputs(), stepped.outputs());
    assert!((a.t_c - b.t_c).abs() < 1e-4 * T0, "{} vs {}", a.t_c, b.t_c);
    // The faster rotor has sped the train up: a lost or doubled angle update would show.
    assert!(a.omega_c > OMEGA0 * 1.0005, "omega_c = {}", a.omega_c);
    assert!((a.omega_c - b.omega_c).abs() < 1e-6 * OMEGA0);

    let snapshot = stepped.snapshot();
    stepped.advance_to(0.3).unwrap();
    let mut restored = Simulation::from_snapshot(p, settings, &snapshot).unwrap();
    restored.advance_to(0.3).unwrap();
    assert_eq!(
        restored.outputs().t_c.to_bits(),
        stepped.outputs().t_c.to_bits()
    );
    assert_eq!(
        restored.outputs().omega_gen.to_bits(),
        stepped.outputs().omega_gen.to_bits()
    );
}
