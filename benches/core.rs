//! Benchmark of the physics core: `cargo bench --bench core`.
//!
//! Prints medians (and the spread) of several repetitions, all in this process:
//! - ns per right-hand-side call of the gear model (target ≤ 30 ns, issue 11);
//! - the mesh excitation against a baseline that calls sin/cos for every harmonic
//!   of every mesh (what evaluating the stiffness as polynomials in cos Φ avoids);
//! - the right-hand side and the RK4 step also in their AVX copy (`solver::avx`,
//!   what RK4 runs where the processor has AVX);
//! - ns per RK4 step, per guarded RK4 step (its error estimate and checks; 20 s of
//!   the default wind, in which every step is RK4's) and per Dormand–Prince step,
//!   and what a step costs beyond its 4 or 6 right-hand-side calls (target: less
//!   than one call; RK4's and the guarded RK4's in their AVX copy against the AVX
//!   right-hand side);
//! - wall time of 600 s of the default Weibull wind at the default accuracy
//!   (the accuracy-checked fast settings are in `benches/speed.rs`).

use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Instant;

use planetary_gear::load::LoadInputs;
use planetary_gear::model::{GearModel, Params, State, PLANETS};
use planetary_gear::simulation::{Simulation, SolverKind, SolverSettings};
use planetary_gear::solver::{avx, Integrator, OdeSystem, Rk4};

const REPEATS: usize = 7;

/// Median, minimum and maximum of `REPEATS` runs of `f`, each returning one figure.
fn measure(mut f: impl FnMut() -> f64) -> (f64, f64, f64) {
    let mut v: Vec<f64> = (0..REPEATS).map(|_| f()).collect();
    v.sort_by(f64::total_cmp);
    (v[REPEATS / 2], v[0], v[REPEATS - 1])
}

/// Prints a measurement and returns its median.
fn report(name: &str, unit: &str, (median, lo, hi): (f64, f64, f64)) -> f64 {
    println!(
        "{name:<46} median {median:>10.3} {unit:<4} (min {lo:.3}, max {hi:.3}, {REPEATS} runs)"
    );
    median
}

/// Mesh stiffness of all 2N meshes with one sin/cos per harmonic and mesh.
fn baseline_stiffness(p: &Params, d_sp: f64, d_rp: f64, phi: f64) -> f64 {
    let mut sum = 0.0;
    for i in 0..PLANETS {
        let turns = i as f64 / PLANETS as f64;
        for (mean, d, gamma) in [
            (p.k_sp, d_sp, (p.z_s as f64 * turns).fract()),
            (
                p.ki * p.k_sp,
                d_rp,
                (-(p.z_r as f64) * turns + p.gamma_rs).rem_euclid(1.0),
            ),
        ] {
            let phase = phi + 2.0 * PI * gamma;
            let mut k = mean;
            for n in 1..=p.harmonics as usize {
                let nf = n as f64;
                k += mean
                    * p.k_fluct
                    * ((2.0 * PI * nf * d).sin() * (nf * phase).cos()
                        + (1.0 - (2.0 * PI * nf * d).cos()) * (nf * phase).sin())
                    / (nf * PI);
            }
            sum += k;
        }
    }
    sum
}

/// ns per right-hand-side call of `calls` calls, compiled for AVX.
///
/// # Safety
/// The processor must support AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn rhs_loop_avx(model: &GearModel, y0: &State, calls: usize) -> f64 {
    let start = Instant::now();
    let mut acc = 0.0;
    for k in 0..calls {
        let t = black_box(1e-5 * k as f64);
        acc += model.derivatives(t, black_box(y0))[7];
    }
    black_box(acc);
    start.elapsed().as_nanos() as f64 / calls as f64
}

/// Never called: the AVX copy exists on x86-64 only.
#[cfg(not(target_arch = "x86_64"))]
unsafe fn rhs_loop_avx(_: &GearModel, _: &State, _: usize) -> f64 {
    unreachable!("no AVX copy on this architecture")
}

fn main() {
    let params = Params::default();
    let model = GearModel::new(params.clone(), LoadInputs::default()).expect("default parameters");
    let y0: State = model.initial_state(0.0);
    let d = model.derived().clone();

    let calls = 2_000_000;
    let rhs = report(
        "right-hand side (default wind, 11 states)",
        "ns",
        measure(|| {
            let start = Instant::now();
            let mut acc = 0.0;
            for k in 0..calls {
                let t = black_box(1e-5 * k as f64);
                acc += model.derivatives(t, black_box(&y0))[7];
            }
            black_box(acc);
            start.elapsed().as_nanos() as f64 / calls as f64
        }),
    );
    report(
        "mesh excitation (polynomials in cos Φ)",
        "ns",
        measure(|| {
            let start = Instant::now();
            let mut acc = 0.0;
            for k in 0..calls {
                let s = model.meshes().at(black_box(1e-3 * k as f64), 200.0);
                acc += s.k_sp.iter().sum::<f64>() + s.k_rp.iter().sum::<f64>();
            }
            black_box(acc);
            start.elapsed().as_nanos() as f64 / calls as f64
        }),
    );
    report(
        "mesh excitation, baseline: sin/cos per harmonic",
        "ns",
        measure(|| {
            let start = Instant::now();
            let mut acc = 0.0;
            for k in 0..calls {
                acc += baseline_stiffness(&params, d.d_sp, d.d_rp, black_box(1e-3 * k as f64));
            }
            black_box(acc);
            start.elapsed().as_nanos() as f64 / calls as f64
        }),
    );

    let rhs_avx = if avx::available() {
        report(
            "right-hand side, AVX copy (as RK4 runs it)",
            "ns",
            measure(|| {
                // SAFETY: the processor has AVX (checked above).
                unsafe { rhs_loop_avx(&model, &y0, calls) }
            }),
        )
    } else {
        rhs
    };

    let steps = 200_000;
    let rk4_run = |use_avx: bool| {
        let mut rk4 = Rk4::new(0.0, y0, 1e-4);
        let start = Instant::now();
        avx::advance(&mut rk4, &model, steps as f64 * 1e-4, use_avx).expect("RK4 run");
        black_box(rk4.state());
        start.elapsed().as_nanos() as f64 / rk4.stats().steps as f64
    };
    let rk4_baseline = report(
        "RK4 step (h = 1e-4 s), baseline x86-64 copy",
        "ns",
        measure(|| rk4_run(false)),
    );
    let rk4 = if avx::available() {
        report(
            "RK4 step (h = 1e-4 s), AVX copy (the default)",
            "ns",
            measure(|| rk4_run(true)),
        )
    } else {
        rk4_baseline
    };
    // The guarded RK4 of the speed benchmark's fast setting, loaded all the time (the
    // default wind's first 20 s): RK4 steps with their error estimate and checks.
    let guarded = report(
        "guarded RK4 step (h = 2.5e-4 s, rtol 1e-4)",
        "ns",
        measure(|| {
            let settings = SolverSettings {
                kind: SolverKind::Rk4Guarded,
                rk4_step: 2.5e-4,
                rtol: 1e-4,
                max_step: 4e-4,
                ..SolverSettings::default()
            };
            let mut sim = Simulation::new(params.clone(), settings, LoadInputs::default(), 0.0)
                .expect("guarded simulation");
            let start = Instant::now();
            sim.advance_to(20.0).expect("guarded RK4 run");
            start.elapsed().as_nanos() as f64 / sim.stats().steps as f64
        }),
    );
    let dp5 = report(
        "Dormand-Prince step (default tolerances)",
        "ns",
        measure(|| {
            let mut sim = Simulation::new(
                params.clone(),
                SolverSettings::default(),
                LoadInputs::default(),
                0.0,
            )
            .expect("default simulation");
            let start = Instant::now();
            sim.advance_to(20.0).expect("DP5 run");
            start.elapsed().as_nanos() as f64 / sim.stats().steps as f64
        }),
    );

    // What a step costs beyond its right-hand-side calls (4 for RK4, 6 for an
    // accepted Dormand–Prince step), the calls priced at the isolated figure above.
    println!(
        "  (beyond the right-hand-side calls: RK4 {:.0} ns per step, guarded RK4 {:.0} ns per \
         step, Dormand-Prince {:.0} ns per step; target: below one call)",
        rk4 - 4.0 * rhs_avx,
        guarded - 4.0 * rhs_avx,
        dp5 - 6.0 * rhs
    );

    let mut stats = None;
    report(
        "600 s of default Weibull wind, default accuracy",
        "s",
        measure(|| {
            let mut sim = Simulation::new(
                params.clone(),
                SolverSettings::default(),
                LoadInputs::default(),
                0.0,
            )
            .expect("default simulation");
            let start = Instant::now();
            for k in 1..=60_000 {
                sim.advance_to(0.01 * k as f64).expect("wind run");
                black_box(sim.outputs());
            }
            stats = Some(sim.stats());
            start.elapsed().as_secs_f64()
        }),
    );
    if let Some(s) = stats {
        println!(
            "  (600 s run: {} steps, {} rejected, {} RHS calls; 10 ms communication step)",
            s.steps, s.rejected, s.rhs_calls
        );
    }
}
