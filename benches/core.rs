//! Benchmark of the physics core: `cargo bench --bench core`.
//!
//! Prints medians (and the spread) of several repetitions, all in this process:
//! - ns per right-hand-side call of the gear model (target ≤ 30 ns, issue 11), as
//!   the integrators run it: in their AVX, AVX2 and FMA copy (`solver::avx`) where
//!   the processor has all three (outside it the model's fused multiply-adds are
//!   library calls);
//! - the mesh excitation (in that copy too) against a baseline that calls sin/cos
//!   for every harmonic of every mesh (what evaluating the stiffness as polynomials
//!   in cos Φ avoids);
//! - the RK4 step in the baseline x86-64 copy and in the AVX copy;
//! - ns per RK4 step, per guarded RK4 step (its error estimate and checks; 20 s of
//!   the default wind, in which every step is RK4's) and per Dormand–Prince step,
//!   and what a step costs beyond its 4 or 6 right-hand-side calls (target: less
//!   than one call; each in its AVX copy against the AVX right-hand side);
//! - the integrators alone, on an 11-state test system whose right-hand side costs
//!   a few ns (five oscillators and a clock; Dormand–Prince's step chosen by its
//!   error control, as in the gear runs): each integrator's own work per step, which
//!   the difference above overstates, as the isolated call runs at its throughput
//!   (consecutive calls overlap) and an integrator's stages, each waiting for the
//!   last, at its latency (the right-hand side chained so is measured too); and
//!   Dormand–Prince once more with its step held, which tells what its controller,
//!   for whose result the next step waits, costs;
//! - Dormand–Prince's floor: the same two Dormand–Prince runs by a version written
//!   for the test system alone with every vector in AVX registers
//!   (`support/dp5_in_registers.rs`), checked to give the library's bits and trials,
//!   and its own work likewise;
//! - wall time of 600 s of the default Weibull wind at the default accuracy
//!   (the accuracy-checked fast settings are in `benches/speed.rs`).

use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Instant;

use planetary_gear::load::LoadInputs;
use planetary_gear::model::{GearModel, Params, State, PLANETS};
use planetary_gear::simulation::{Simulation, SolverKind, SolverSettings};
use planetary_gear::solver::{
    avx, DormandPrince, GuardedRk4, Integrator, OdeSystem, Rk4, SolverStats, Tolerances, Vector,
};

#[path = "shared/rhs_loops.rs"]
mod rhs_loops;

#[cfg(target_arch = "x86_64")]
#[path = "support/dp5_in_registers.rs"]
mod dp5_in_registers;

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

/// ns per evaluation of the mesh excitation, `calls` evaluations.
#[inline(always)]
fn mesh_loop(model: &GearModel, calls: usize) -> f64 {
    let start = Instant::now();
    let mut acc = 0.0;
    for k in 0..calls {
        let s = model.meshes().at(black_box(1e-3 * k as f64), 200.0);
        acc += s.k_sp.iter().sum::<f64>() + s.k_rp.iter().sum::<f64>();
    }
    black_box(acc);
    start.elapsed().as_nanos() as f64 / calls as f64
}

/// [`mesh_loop`] compiled as the integrators' AVX copy is.
///
/// # Safety
/// The processor must support AVX, AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx,avx2,fma")]
unsafe fn mesh_loop_with_fma(model: &GearModel, calls: usize) -> f64 {
    mesh_loop(model, calls)
}

/// Never called: the AVX copy exists on x86-64 only.
#[cfg(not(target_arch = "x86_64"))]
unsafe fn mesh_loop_with_fma(_: &GearModel, _: usize) -> f64 {
    unreachable!("no AVX copy on this architecture")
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

/// The integrators' test system: five undamped oscillators `ẍ = −ωi² x`,
/// `ωi = ω (1 + i/10)`, and a clock `ż = 1` (11 states, like the gear model, whose
/// first state is an angle growing at a nearly constant rate).
struct TestSystem {
    omega: f64,
}

impl OdeSystem<11> for TestSystem {
    #[inline(always)]
    fn derivatives(&self, _t: f64, y: &Vector<11>) -> Vector<11> {
        let mut dy = Vector::<11>::zeros();
        for i in 0..5 {
            let w = self.omega * (1.0 + 0.1 * i as f64);
            dy[i] = y[i + 5];
            dy[i + 5] = -(w * w) * y[i];
        }
        dy[10] = 1.0;
        dy
    }
}

/// ns per call of `system`'s right-hand side, each call's state depending on the
/// last result (`y + 0·f`, which the compiler cannot drop): the latency that an
/// integrator's stages, each waiting for the last, see.
fn chained_ns<S: OdeSystem<11>>(system: &S, y0: &Vector<11>, calls: usize) -> f64 {
    let zero = black_box(0.0);
    let mut y = *y0;
    let start = Instant::now();
    for k in 0..calls {
        let dy = system.derivatives(1e-5 * k as f64, &y);
        y = y0 + dy * zero;
    }
    black_box(y);
    start.elapsed().as_nanos() as f64 / calls as f64
}

/// Reports ns per step (or trial) of `run`, which returns that figure and the
/// integrator's counters, and returns what remains after `calls_per_step` calls of
/// `rhs_ns` each.
fn own_work(
    name: &str,
    calls_per_step: f64,
    rhs_ns: f64,
    run: &mut dyn FnMut() -> (f64, SolverStats),
) -> f64 {
    let mut stats = SolverStats::default();
    let (median, lo, hi) = measure(|| {
        let (ns, s) = run();
        stats = s;
        ns
    });
    println!(
        "{name:<46} median {median:>10.3} ns   (min {lo:.3}, max {hi:.3}; {} steps, {} rejected)",
        stats.steps, stats.rejected
    );
    median - calls_per_step * rhs_ns
}

/// Checks that the register kernel of [`dp5_in_registers`] gives the bits and
/// trials of the library's Dormand–Prince with tolerances `tol` and largest step
/// `h_max` (a finite one also its first: the step held) over 10 s of `system` from
/// the library's state at 1 ms, then returns the kernel's ns per trial over that
/// stretch less six chained calls of its own right-hand side (`kernel_rhs` ns).
///
/// # Safety
/// The processor must support AVX, AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
unsafe fn dp5_in_registers_own_work(
    system: &TestSystem,
    y0: &Vector<11>,
    tol: &Tolerances<11>,
    h_max: f64,
    kernel_rhs: f64,
) -> f64 {
    use dp5_in_registers::{Dp5InRegisters, TestSystem as InRegisters};
    let held = h_max.is_finite();
    let mut library = DormandPrince::new(0.0, *y0, *tol, h_max);
    if held {
        library = library.with_initial_step(h_max);
    }
    avx::advance(&mut library, system, 1e-3, true).expect("DP5 start");
    let start = library.snapshot();
    avx::advance(&mut library, system, 10.0, true).expect("DP5 run");
    let (before, after) = (start.stats, library.stats());
    let kernel_system = InRegisters::new(system.omega);
    let run = || {
        let mut kernel = Dp5InRegisters::from_snapshot(&start, tol, h_max);
        let begin = Instant::now();
        kernel.advance_to(black_box(&kernel_system), 10.0);
        let ns = begin.elapsed().as_nanos() as f64;
        (kernel, ns)
    };
    let (kernel, _) = run();
    let state = kernel.state();
    assert!(
        state
            .iter()
            .zip(library.state().iter())
            .all(|(a, b)| a.to_bits() == b.to_bits())
            && kernel.steps == after.steps - before.steps
            && kernel.rejected == after.rejected - before.rejected,
        "the register kernel is not the library's Dormand-Prince: {state:?} in {} + {} \
         trials against {:?}",
        kernel.steps,
        kernel.rejected,
        library.state()
    );
    let name = if held {
        "in registers: Dormand-Prince, step held"
    } else {
        "in registers: Dormand-Prince (same bits)"
    };
    own_work(name, 6.0, kernel_rhs, &mut || {
        let (kernel, ns) = run();
        let stats = SolverStats {
            steps: kernel.steps,
            rejected: kernel.rejected,
            ..SolverStats::default()
        };
        (ns / (kernel.steps + kernel.rejected) as f64, stats)
    })
}

fn main() {
    let params = Params::default();
    let model = GearModel::new(params.clone(), LoadInputs::default()).expect("default parameters");
    let y0: State = model.initial_state(0.0);
    let d = model.derived().clone();

    let calls = 2_000_000;
    // As the integrators run it: in their AVX, AVX2 and FMA copy where there is one.
    let rhs = report(
        "right-hand side (default wind, 11 states)",
        "ns",
        measure(|| rhs_loops::bench_rhs(calls as u64)),
    );
    report(
        "mesh excitation (polynomials in cos Φ)",
        "ns",
        measure(|| {
            if avx::available() {
                // SAFETY: the processor has AVX, AVX2 and FMA (checked just above).
                unsafe { mesh_loop_with_fma(&model, calls) }
            } else {
                mesh_loop(&model, calls)
            }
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
        rk4 - 4.0 * rhs,
        guarded - 4.0 * rhs,
        dp5 - 6.0 * rhs
    );

    // The integrators alone, as the simulation runs them (the AVX copy where there
    // is one).
    // ω = 100 rad/s: RK4's error estimate within the tolerances, every step RK4's.
    let test = TestSystem { omega: 100.0 };
    let y_test = Vector::<11>::from_fn(|i, _| 1.0 + 0.1 * i as f64);
    let test_rhs = report(
        "test system's right-hand side, chained",
        "ns",
        measure(|| chained_ns(&test, &y_test, calls)),
    );
    let gear_chained = report(
        "gear right-hand side, chained (an integrator's view)",
        "ns",
        measure(|| rhs_loops::bench_rhs_chained(calls as u64)),
    );
    let tolerances = Tolerances {
        rtol: 1e-6,
        atol: [1e-6; 11],
    };
    // What remains of a step after `calls_per_step` test-system calls at their
    // chained cost.
    let own_work =
        |name: &str, calls_per_step: f64, run: &mut dyn FnMut() -> (f64, SolverStats)| {
            own_work(name, calls_per_step, test_rhs, run)
        };
    let rk4_alone = own_work("RK4 alone, per step (h = 1e-4 s)", 4.0, &mut || {
        let mut rk4 = Rk4::new(0.0, y_test, 1e-4);
        let start = Instant::now();
        avx::advance(&mut rk4, &test, 100.0, true).expect("RK4 run");
        let s = rk4.stats();
        (start.elapsed().as_nanos() as f64 / s.steps as f64, s)
    });
    let guarded_alone = own_work("guarded RK4 alone, per step (rtol 1e-6)", 4.0, &mut || {
        let mut guarded = GuardedRk4::new(0.0, y_test, 1e-4, tolerances, 1e-4);
        let start = Instant::now();
        avx::advance(&mut guarded, &test, 100.0, true).expect("guarded RK4 run");
        let s = guarded.stats();
        (start.elapsed().as_nanos() as f64 / s.steps as f64, s)
    });
    // ω = 1e4 rad/s and no largest step: the error control holds the step near
    // 17 µs, with a few per cent rejected and the controller's powers evaluated at
    // every step, as in the gear runs.
    let fast = TestSystem { omega: 1.0e4 };
    // ns per trial of 10 s of the fast test system.
    let dp5_trials = |mut dp5: DormandPrince<11>| {
        let start = Instant::now();
        avx::advance(&mut dp5, &fast, 10.0, true).expect("DP5 run");
        let s = dp5.stats();
        (
            start.elapsed().as_nanos() as f64 / (s.steps + s.rejected) as f64,
            s,
        )
    };
    let dp5_alone = own_work(
        "Dormand-Prince alone, per trial (rtol 1e-6)",
        6.0,
        &mut || dp5_trials(DormandPrince::new(0.0, y_test, tolerances, f64::INFINITY)),
    );
    // The same system with the step held at that length (the largest step, loose
    // tolerances): every error is far below the bound beyond which the controller's
    // powers are evaluated, so the next step waits for no error norm. The
    // difference to the run above is what the controller on the path costs.
    let loose = Tolerances {
        rtol: 1.0,
        atol: [1.0; 11],
    };
    let dp5_held = own_work("Dormand-Prince, step held at 17 µs", 6.0, &mut || {
        dp5_trials(DormandPrince::new(0.0, y_test, loose, 1.7e-5).with_initial_step(1.7e-5))
    });
    println!(
        "  (each integrator's own work, its test-system calls deducted: RK4 {rk4_alone:.0} \
         ns, guarded RK4 {guarded_alone:.0} ns, Dormand-Prince {dp5_alone:.0} ns per trial, \
         {dp5_held:.0} ns with the step held, so {:.0} ns for the controller on the path; \
         target: below one gear right-hand-side call, {rhs:.0} ns isolated, \
         {gear_chained:.0} ns chained)",
        dp5_alone - dp5_held
    );
    // The same two runs with every vector in registers: what the method itself
    // costs, with and without its controller on the path.
    #[cfg(target_arch = "x86_64")]
    if avx::available() {
        // SAFETY: the processor has AVX, AVX2 and FMA (checked just above).
        let kernel_rhs = report(
            "in registers: test system's RHS, chained",
            "ns",
            measure(|| unsafe {
                let system = dp5_in_registers::TestSystem::new(fast.omega);
                let y: [f64; 11] = y_test.into();
                system.chained_ns(&y, calls)
            }),
        );
        // SAFETY: as above.
        let (floor, floor_held) = unsafe {
            (
                dp5_in_registers_own_work(&fast, &y_test, &tolerances, f64::INFINITY, kernel_rhs),
                dp5_in_registers_own_work(&fast, &y_test, &loose, 1.7e-5, kernel_rhs),
            )
        };
        println!(
            "  (Dormand-Prince's floor, its vectors in registers \
             (benches/support/dp5_in_registers.rs): {floor:.0} ns own work per trial, \
             {floor_held:.0} ns with the step held)"
        );
    }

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
