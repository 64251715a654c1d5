//! Planet position errors and load sharing (spec §5.1), and the mesh phasing of the
//! planets: the static load sharing against the small linear static problem solved
//! here independently (physical coordinates, nalgebra), the quasi-static start, a
//! common error as a carrier rotation, and in-phase against sequentially phased
//! tooth numbers.

use nalgebra::{Matrix4, Vector4};
use planetary_gear::load::LoadInputs;
use planetary_gear::model::dynamics::{index::*, load_sharing};
use planetary_gear::model::{modes, Derived, GearModel, LoadSource, Params, PLANETS};
use planetary_gear::simulation::{Simulation, SolverKind, SolverSettings};
use planetary_gear::solver::OdeSystem;

const TORQUE: f64 = 500e3;

/// Constant carrier torque at the constant speed `omega_rated`, mean stiffness
/// (no fluctuation, no mesh errors): the static problem of spec §5.1.
fn mean_stiffness(e_pos: [f64; PLANETS]) -> Params {
    Params {
        load_source: LoadSource::Cyclic,
        t_mean: TORQUE,
        cyclic_amplitude: 0.0,
        k_fluct: 0.0,
        e_sp: 0.0,
        e_rp: 0.0,
        e_pos,
        ..Params::default()
    }
}

/// Mesh forces `[Fsp1..3, Frp1..3]` of the static problem, solved in the physical
/// coordinates `q = [θs, θp1, θp2, θp3]` with θc = 0 and every mesh in drive-side
/// contact, `F = k (δ + e_pos cos α − b)`:
/// planet equilibrium `Frpi = Fspi`, sun equilibrium `rbs Σ Fspi = Tc / i`.
fn static_forces(p: &Params) -> [f64; 6] {
    let d = Derived::new(p).unwrap();
    let (ksp, krp) = (p.k_sp, d.k_rp);
    let offset = p.e_pos.map(|e| e * p.pressure_angle.cos());
    // δspi = rbp θpi − rbs θs,  δrpi = −rbp θpi  (θc = 0); rows: planets, then sun.
    let mut a = Matrix4::zeros();
    let mut rhs = Vector4::zeros();
    for i in 0..PLANETS {
        // Frpi − Fspi = krp(−rbp θpi + oi − brp) − ksp(rbp θpi − rbs θs + oi − bsp) = 0
        a[(i, 1 + i)] = -krp * d.rb_p - ksp * d.rb_p;
        a[(i, 0)] = ksp * d.rb_s;
        rhs[i] = -krp * (offset[i] - p.b_rp) + ksp * (offset[i] - p.b_sp);
        // rbs Σ ksp(rbp θpi − rbs θs + oi − bsp) = Tc / i
        a[(3, 1 + i)] = d.rb_s * ksp * d.rb_p;
        a[(3, 0)] -= d.rb_s * ksp * d.rb_s;
        rhs[3] -= d.rb_s * ksp * (offset[i] - p.b_sp);
    }
    rhs[3] += TORQUE / d.ratio;
    let q = a.lu().solve(&rhs).expect("regular static problem");
    let mut f = [0.0; 6];
    for i in 0..PLANETS {
        f[i] = ksp * (d.rb_p * q[1 + i] - d.rb_s * q[0] + offset[i] - p.b_sp);
        f[3 + i] = krp * (-d.rb_p * q[1 + i] + offset[i] - p.b_rp);
    }
    f
}

fn forces_of(out: &planetary_gear::model::Outputs) -> [f64; 6] {
    [
        out.f_sp[0],
        out.f_sp[1],
        out.f_sp[2],
        out.f_rp[0],
        out.f_rp[1],
        out.f_rp[2],
    ]
}

fn rk4() -> SolverSettings {
    SolverSettings {
        kind: SolverKind::Rk4,
        ..SolverSettings::default()
    }
}

#[test]
fn static_load_sharing_matches_the_linear_static_solution() {
    for e_pos in [
        [30e-6, 0.0, 0.0],
        [25e-6, -10e-6, 40e-6],
        [0.0, 0.0, -35e-6],
    ] {
        let p = mean_stiffness(e_pos);
        let expected = static_forces(&p);
        let mut sim = Simulation::new(p.clone(), rk4(), LoadInputs::default(), 0.0).unwrap();
        // The start is that equilibrium, and it holds: no motion over 0.2 s.
        for t in [0.0, 0.2] {
            sim.advance_to(t).unwrap();
            let out = sim.outputs();
            let got = forces_of(&out);
            for (g, e) in got.iter().zip(expected) {
                assert!(
                    (g - e).abs() < 1e-6 * e.abs(),
                    "{e_pos:?} t {t}: {g} vs {e}"
                );
            }
            let k_sp = 3.0 * expected[..3].iter().copied().fold(f64::MIN, f64::max)
                / expected[..3].iter().sum::<f64>();
            assert!((out.k_gamma_sp - k_sp).abs() < 1e-9, "{}", out.k_gamma_sp);
            assert!((out.k_gamma_rp - k_sp).abs() < 1e-9, "{}", out.k_gamma_rp);
            assert!(out.k_gamma_sp > 1.01, "errors this size share unequally");
        }
        // The quasi-static start is an equilibrium of the full right-hand side.
        let model = sim.model();
        let dy = model.derivatives(0.0, &model.initial_state(0.0));
        let d = model.derived();
        for i in [OMEGA_DEV, DW_S, DW_P, DW_P + 1, DW_P + 2] {
            // Accelerations against the scale F_rated rbp²/Jp of one mesh force.
            let scale = d.rated_mesh_force * d.rb_p * d.rb_p / p.j_p;
            assert!(dy[i].abs() < 1e-9 * scale, "state {i}: {}", dy[i]);
        }
    }
}

#[test]
fn a_positive_error_makes_its_planet_carry_more() {
    let p = mean_stiffness([30e-6, 0.0, 0.0]);
    let sim = Simulation::new(p, rk4(), LoadInputs::default(), 0.0).unwrap();
    let out = sim.outputs();
    assert!(out.f_sp[0] > 1.2 * out.f_sp[1], "{:?}", out.f_sp);
    assert!(out.f_rp[0] > 1.2 * out.f_rp[1], "{:?}", out.f_rp);
    assert!((out.f_sp[1] - out.f_sp[2]).abs() < 1e-9 * out.f_sp[1]);
    // Statically (no gap open) planet 1 carries more by 2 k_eq e_pos1 cos α in each
    // mesh, whatever the load (k_eq: its two meshes in series). Under the full
    // dynamics (fluctuating stiffness, mesh errors, wind) the mean over the run
    // keeps that excess (measured within 0.7 %).
    let p = Params {
        e_pos: [30e-6, 0.0, 0.0],
        ..Params::default()
    };
    let d = Derived::new(&p).unwrap();
    let k_eq = p.k_sp * d.k_rp / (p.k_sp + d.k_rp);
    let excess = 2.0 * k_eq * p.e_pos[0] * p.pressure_angle.cos();
    let mut sim = Simulation::new(p, rk4(), LoadInputs::default(), 0.0).unwrap();
    let steps = 2000;
    let (mut sp, mut rp) = (0.0, 0.0);
    for n in 1..=steps {
        sim.advance_to(n as f64 * 1e-3).unwrap();
        let out = sim.outputs();
        assert!(out.f_sp[0] > out.f_sp[1] && out.f_rp[0] > out.f_rp[1]);
        sp += (out.f_sp[0] - out.f_sp[1]) / steps as f64;
        rp += (out.f_rp[0] - out.f_rp[1]) / steps as f64;
    }
    assert!((sp / excess - 1.0).abs() < 0.02, "{sp} vs {excess}");
    assert!((rp / excess - 1.0).abs() < 0.02, "{rp} vs {excess}");
}

#[test]
fn equal_errors_on_all_planets_share_perfectly_like_a_carrier_rotation() {
    let common = [30e-6; PLANETS];
    let expected = static_forces(&mean_stiffness(common));
    let f = expected[0];
    for e in expected {
        assert!((e - f).abs() < 1e-9 * f, "{expected:?}");
    }
    // Full dynamics: a common error changes nothing but the planet coordinates'
    // offset; forces follow the error-free run and the sharing stays perfect.
    let base = Params {
        load_source: LoadSource::Cyclic,
        ..Params::default()
    };
    let shifted = Params {
        e_pos: common,
        ..base.clone()
    };
    let mut a = Simulation::new(base, rk4(), LoadInputs::default(), 0.0).unwrap();
    let mut b = Simulation::new(shifted, rk4(), LoadInputs::default(), 0.0).unwrap();
    let rated = a.model().derived().rated_mesh_force;
    for n in 1..=500 {
        let t = n as f64 * 1e-3;
        a.advance_to(t).unwrap();
        b.advance_to(t).unwrap();
        let (oa, ob) = (a.outputs(), b.outputs());
        for (fa, fb) in forces_of(&oa).iter().zip(forces_of(&ob)) {
            assert!((fa - fb).abs() < 1e-6 * rated, "t {t}: {fa} vs {fb}");
        }
        assert!((ob.k_gamma_sp - 1.0).abs() < 1e-12, "{}", ob.k_gamma_sp);
        assert!((ob.k_gamma_rp - 1.0).abs() < 1e-12, "{}", ob.k_gamma_rp);
    }
}

#[test]
fn zero_errors_start_exactly_where_the_error_free_model_did() {
    // The documented start for zero errors: every mesh carries Tc/(2N rbc) through
    // the mean stiffness plus the backlash.
    let p = mean_stiffness([0.0; PLANETS]);
    let model = GearModel::new(p.clone(), LoadInputs::default()).unwrap();
    let d = model.derived();
    let force = TORQUE / (2.0 * PLANETS as f64 * d.rb_c);
    let x_sp = force / p.k_sp + p.b_sp;
    let x_rp = force / d.k_rp + p.b_rp;
    let y = model.initial_state(0.0);
    for i in 0..PLANETS {
        assert_eq!(y[W_P + i].to_bits(), (-x_rp).to_bits());
    }
    assert_eq!(y[W_S].to_bits(), (-x_rp - x_sp).to_bits());
}

#[test]
fn load_sharing_factor_is_zero_where_the_stage_carries_no_load() {
    assert_eq!(load_sharing(&[0.0; PLANETS]), 0.0);
    assert_eq!(load_sharing(&[-1.0, -2.0, 0.5]), 0.0);
    assert_eq!(load_sharing(&[1.0, 1.0, 1.0]), 1.0);
    assert_eq!(load_sharing(&[2.0, 1.0, 0.0]), 2.0);
    // Unloaded start with errors: every mesh inside its backlash, no force.
    let p = Params {
        t_mean: 0.0,
        ..mean_stiffness([20e-6, -10e-6, 0.0])
    };
    let sim = Simulation::new(p, rk4(), LoadInputs::default(), 0.0).unwrap();
    let out = sim.outputs();
    assert_eq!(forces_of(&out), [0.0; 6]);
    assert_eq!((out.k_gamma_sp, out.k_gamma_rp), (0.0, 0.0));
}

/// Sequentially phased tooth numbers documented beside the in-phase default.
fn sequential() -> Params {
    Params {
        z_s: 22,
        z_p: 38,
        z_r: 98,
        ..Params::default()
    }
}

#[test]
fn sequentially_phased_example_is_a_valid_stage_with_unequal_mesh_phases() {
    let p = sequential();
    assert_eq!(p.z_r, p.z_s + 2 * p.z_p);
    assert_eq!((p.z_s + p.z_r) % PLANETS as i32, 0);
    assert_ne!(p.z_s % PLANETS as i32, 0, "z_s ψ/2π not an integer");
    let d = Derived::new(&p).unwrap();
    for eps in [d.eps_sp, d.eps_rp] {
        assert!((1.0..2.0).contains(&eps), "{eps}");
    }
    // Same centre distance as the default, so the stage keeps its size.
    let d0 = Derived::new(&Params::default()).unwrap();
    assert!((d.a - d0.a).abs() < 1e-12);
    assert_eq!(
        Params::default().z_s % PLANETS as i32,
        0,
        "default is in phase"
    );
}

/// The numbering's kinematics, from the layout alone (`docs/LOAD_SHARING.md`, "In-phase
/// and sequentially phased planets"). Planet i's pin sits `ψi = 2π(i−1)/N` behind
/// planet 1's, against the carrier's rotation, so it passes a point fixed on the ring
/// once the carrier has turned `ψi` further than when planet 1 passed it, and meets
/// the ring there as planet 1 did:
/// `k_rp,i(θc) = k_rp,1(θc − ψi)`. The sun's teeth move forward relative to the
/// carrier, so planet i meets each of them first; planet 1 meets it once the sun has
/// turned `ψi` further relative to the carrier, i.e. once the carrier has turned
/// `ψi zs/zr` further (`θs − θc = (zr/zs) θc` with the ring fixed):
/// `k_sp,i(θc) = k_sp,1(θc + ψi zs/zr)`. The same for the mesh errors. With the
/// sequentially phased tooth numbers the other numbering (`ψi` along the rotation)
/// would give other values, which the test checks it tells apart.
#[test]
fn planets_are_numbered_in_the_order_they_pass_a_point_on_the_ring() {
    let p = sequential();
    let model = GearModel::new(p.clone(), LoadInputs::default()).unwrap();
    let (z_s, z_r) = (p.z_s as f64, p.z_r as f64);
    let meshes = model.meshes();
    // Stiffness and error of every mesh at carrier angle θc (mesh phase Φ = zr θc).
    let at = |theta_c: f64| meshes.at(z_r * theta_c, 0.0);
    let scale_k = p.k_sp;
    let scale_e = p.e_sp.max(p.e_rp);
    assert!(scale_e > 0.0, "the check needs mesh errors");
    let (mut worst, mut other_numbering) = (0.0f64, 0.0f64);
    for n in 0..2000 {
        let theta_c = 2.0 * std::f64::consts::PI * n as f64 / 2000.0;
        let now = at(theta_c);
        for i in 1..PLANETS {
            let psi = 2.0 * std::f64::consts::PI * i as f64 / PLANETS as f64;
            let ring = at(theta_c - psi);
            let sun = at(theta_c + psi * z_s / z_r);
            let deviations = [
                (now.k_rp[i] - ring.k_rp[0]) / scale_k,
                (now.e_rp[i] - ring.e_rp[0]) / scale_e,
                (now.k_sp[i] - sun.k_sp[0]) / scale_k,
                (now.e_sp[i] - sun.e_sp[0]) / scale_e,
            ];
            worst = deviations.iter().fold(worst, |w, d| w.max(d.abs()));
            // Numbered along the rotation, planet i would be planet 1 at −ψi.
            let ring_other = at(theta_c + psi);
            let sun_other = at(theta_c - psi * z_s / z_r);
            other_numbering = other_numbering.max(
                ((now.k_rp[i] - ring_other.k_rp[0]).abs() / scale_k)
                    .min((now.k_sp[i] - sun_other.k_sp[0]).abs() / scale_k),
            );
        }
    }
    // Round-off of sin/cos at mesh phases of a few hundred radians.
    assert!(worst < 1e-9, "deviation from the kinematics {worst:e}");
    // (Both mesh kinds at once: somewhere the other numbering misses both.)
    assert!(
        other_numbering > 1e-2,
        "the other numbering is not told apart: {other_numbering:e}"
    );
}

/// Planet i's elastic coordinate `wpi` over 1 s of the default wind, every 1 ms.
fn planet_coordinates(p: Params) -> Vec<[f64; PLANETS]> {
    let mut sim = Simulation::new(p, rk4(), LoadInputs::default(), 0.0).unwrap();
    (1..=1000)
        .map(|n| {
            sim.advance_to(n as f64 * 1e-3).unwrap();
            let y = sim.state();
            [y[W_P], y[W_P + 1], y[W_P + 2]]
        })
        .collect()
}

#[test]
fn sequential_phasing_excites_the_planet_modes_in_phase_does_not() {
    // Only the (N−1)-fold planet modes move the planets differently (Kahraman
    // 1994): every other mode of the linearised model has θp1 = θp2 = θp3. So
    // differential planet motion is planet-mode content.
    for p in [Params::default(), sequential()] {
        let d = Derived::new(&p).unwrap();
        let (mass, stiffness) = modes::mass_and_stiffness(&p, &d, PLANETS);
        let scale = mass.map(|m| 1.0 / m.sqrt());
        let k = nalgebra::DMatrix::from_fn(5, 5, |r, c| scale[r] * stiffness[(r, c)] * scale[c]);
        let eig = k.symmetric_eigen();
        for (j, lambda) in eig.eigenvalues.iter().enumerate() {
            let v = eig.eigenvectors.column(j);
            let spread = (v[2] - v[3]).abs().max((v[3] - v[4]).abs());
            let f = lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI);
            let planet_mode = (v[0].abs() + v[1].abs()) < 1e-9;
            assert_eq!(spread > 1e-9, planet_mode, "mode {f} Hz: {v:?}");
        }
    }
    let in_phase = planet_coordinates(Params::default());
    for w in &in_phase {
        assert_eq!(w[0].to_bits(), w[1].to_bits());
        assert_eq!(w[0].to_bits(), w[2].to_bits());
    }
    let phased = planet_coordinates(sequential());
    let rms = |f: &dyn Fn(&[f64; PLANETS]) -> f64| {
        (phased.iter().map(|w| f(w).powi(2)).sum::<f64>() / phased.len() as f64).sqrt()
    };
    let differential = rms(&|w| w[0] - w[1]);
    let common = rms(&|w| w[0]);
    // The differential motion is of the order of the mesh errors (20 µm), not a
    // rounding effect.
    assert!(differential > 1e-6, "{differential}");
    assert!(differential > 1e-3 * common, "{differential} vs {common}");
    let p = sequential();
    let forces = {
        let mut sim = Simulation::new(p, rk4(), LoadInputs::default(), 0.0).unwrap();
        sim.advance_to(0.5).unwrap();
        sim.outputs()
    };
    assert_ne!(forces.f_sp[0], forces.f_sp[1]);
    assert!(forces.k_gamma_sp > 1.0);
}

/// A light load (7 % of the rated torque) and planet 1's error `e_pos1`, the others
/// exact; the force `F = Tc/(2N rbc)` of a mesh pair on average and the series
/// stiffness `k_eq` of a planet's two meshes.
fn unloading(e_pos1: f64) -> (Params, f64, f64) {
    let p = Params {
        t_mean: 50e3,
        ..mean_stiffness([e_pos1, 0.0, 0.0])
    };
    let d = Derived::new(&p).unwrap();
    let force = p.t_mean / (2.0 * PLANETS as f64 * d.rb_c);
    let k_eq = p.k_sp * d.k_rp / (p.k_sp + d.k_rp);
    (p, force, k_eq)
}

/// The start is an equilibrium of the full right-hand side, which RK4 keeps for
/// 0.2 s, with the mesh forces `expected` (`[Fsp1..3, Frp1..3]`).
fn starts_at_rest_with(p: &Params, expected: [f64; 6]) {
    let mut sim = Simulation::new(p.clone(), rk4(), LoadInputs::default(), 0.0).unwrap();
    let model = sim.model();
    let dy = model.derivatives(0.0, &model.initial_state(0.0));
    let d = model.derived();
    let scale = d.rated_mesh_force * d.rb_p * d.rb_p / p.j_p;
    for i in [OMEGA_DEV, DW_S, DW_P, DW_P + 1, DW_P + 2] {
        assert!(dy[i].abs() < 1e-9 * scale, "state {i}: {}", dy[i]);
    }
    for t in [0.0, 0.2] {
        sim.advance_to(t).unwrap();
        let got = forces_of(&sim.outputs());
        for (g, e) in got.iter().zip(expected) {
            assert!(
                (g - e).abs() <= 1e-6 * expected[1],
                "t {t}: {got:?} vs {expected:?}"
            );
        }
    }
}

#[test]
fn a_planet_its_error_unloads_starts_in_its_gap_and_the_others_share_the_load() {
    // In contact, planet 1 would carry F + 2 k_eq (p1 − p̄) = F + (4/3) k_eq p1,
    // negative for p1 < −(3/4) F/k_eq: at p1 = −(9/8) F/k_eq (e_pos1 ≈ −32 µm here)
    // it sits in its gap instead (its deflection sum 2p1 − ws = b − (3/4) F/k_eq
    // stays within ±b, b = bsp + brp), and planets 2 and 3 carry 3F/2 each.
    let (p0, force, k_eq) = unloading(0.0);
    let e_pos1 = -9.0 / 8.0 * force / k_eq / p0.pressure_angle.cos();
    let (p, _, _) = unloading(e_pos1);
    assert!(0.75 * force / k_eq < 2.0 * (p.b_sp + p.b_rp));
    let share = 1.5 * force;
    starts_at_rest_with(&p, [0.0, share, share, 0.0, share, share]);
}

#[test]
fn a_planet_its_error_pushes_through_its_gap_starts_on_its_back_flank() {
    // Planet 1 far behind (e_pos1 = −500 µm): through its gap onto the back flank,
    // where it carries F1 < 0 and the others (3F − F1)/2 each. With ws from the
    // sun's balance on that piece, k_eq[(2p1 − ws + b) + 2(−ws − b)] = 3F:
    // ws = (2p1 − b − 3F/k_eq)/3, F1 = k_eq (2p1 − ws + b).
    let (p, force, k_eq) = unloading(-500e-6);
    let b = p.b_sp + p.b_rp;
    let p1 = p.e_pos[0] * p.pressure_angle.cos();
    let w_s = (2.0 * p1 - b - 3.0 * force / k_eq) / 3.0;
    let f1 = k_eq * (2.0 * p1 - w_s + b);
    assert!(
        f1 < -0.5 * force,
        "the case must be on the back flank: {f1}"
    );
    let share = 0.5 * (3.0 * force - f1);
    starts_at_rest_with(&p, [f1, share, share, f1, share, share]);
}

#[test]
fn unloaded_planets_with_errors_wider_than_the_sun_gap_start_inside_their_gaps() {
    // No load, errors 2|pi − p̄| beyond bsp but within bsp + brp: the old start
    // (every ring mesh centred) would have pressed a sun mesh; now every mesh of
    // every planet sits in its gap, no force anywhere.
    let p = Params {
        t_mean: 0.0,
        ..mean_stiffness([120e-6, 0.0, -60e-6])
    };
    let offset = p.e_pos.map(|e| e * p.pressure_angle.cos());
    let mean = offset.iter().sum::<f64>() / PLANETS as f64;
    assert!(offset.iter().any(|o| 2.0 * (o - mean).abs() > p.b_sp));
    starts_at_rest_with(&p, [0.0; 6]);
}
