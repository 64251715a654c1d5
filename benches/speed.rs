//! Speed and accuracy of 600 s of Weibull wind through `fmi2DoStep`:
//! `bash scripts/bench_speed.sh` (which builds the baseline) or
//! `cargo bench --bench speed`.
//!
//! In one process, for the default wind (seed 1, loaded all the time) and for the
//! wind of seed 8 (whose meshes open at 338 s and 477 s):
//! - a tight reference: the packaged FMU at `rtol = 1e-10`, 60,000 communication
//!   steps of 10 ms, the six mesh forces after every step;
//! - the packaged FMU at its defaults and, if `SPEED_BASELINE_FMU` names a `.fmu`
//!   (the implementation before the speed work, built by the script), that FMU at
//!   its defaults, timed alternately (`SPEED_RUNS` runs each, default 5; medians),
//!   and the three fast settings of the current FMU (`rtol = 1e-4` with
//!   `max_step = 0.4 ms`; RK4 with `rk4_step = 0.25 ms`; the guarded RK4 with both),
//!   also of the baseline if `SPEED_BASELINE_FAST` is set (for a baseline that has
//!   them, as one of this project's later commits: the guarded RK4 is `solver = 3`);
//! - for each: wall time, real-time factor, and the largest difference of any mesh
//!   force from the reference at any communication point, as a fraction of the
//!   rated static mesh force `F_mesh_rated` (target ≤ 0.1 % in ≤ 0.6 s);
//! - the integrator's steps, rejections and right-hand-side calls of the same runs,
//!   from the native core (the FMU runs the same code, bit-identically: see
//!   `benches/fmi_overhead.rs`).

#[path = "support/fmu_host.rs"]
mod fmu_host;

use std::path::PathBuf;
use std::time::Instant;

use fmu_host::{packaged, Fmu, Instance};
use planetary_gear::fmu::variables::{vr, Variables};
use planetary_gear::model::{Derived, Params};
use planetary_gear::simulation::{Simulation, SolverKind};

const STEP: f64 = 0.01;
const STEPS: usize = 60_000;
const FORCES: [u32; 6] = [
    vr::real::F_SP1,
    vr::real::F_SP2,
    vr::real::F_SP3,
    vr::real::F_RP1,
    vr::real::F_RP2,
    vr::real::F_RP3,
];

/// One 600 s run: wall time and the forces after every step.
fn run(fmu: &Fmu, parameters: &[(u32, f64)], integers: &[(u32, i32)]) -> (f64, Vec<[f64; 6]>) {
    let stop = STEPS as f64 * STEP;
    let instance = Instance::with_settings(fmu, stop, parameters, integers);
    let mut forces = vec![[0.0; 6]; STEPS];
    let began = Instant::now();
    for (k, f) in forces.iter_mut().enumerate() {
        let t = k as f64 * STEP;
        instance.do_step(t, (k + 1) as f64 * STEP - t);
        instance.get_real(&FORCES, f);
    }
    (began.elapsed().as_secs_f64(), forces)
}

/// The largest |F − F_ref| over all meshes and communication points, and its time.
fn worst(forces: &[[f64; 6]], reference: &[[f64; 6]]) -> (f64, f64) {
    let mut worst = (0.0, 0.0);
    for (k, (a, b)) in forces.iter().zip(reference).enumerate() {
        for (x, y) in a.iter().zip(b) {
            let d = (x - y).abs();
            if d > worst.0 {
                worst = (d, (k + 1) as f64 * STEP);
            }
        }
    }
    worst
}

/// A timed configuration: an FMU and the Real and Integer parameters set on it.
struct Case<'a> {
    name: &'static str,
    fmu: &'a Fmu,
    parameters: &'a [(u32, f64)],
    integers: &'a [(u32, i32)],
}

impl<'a> Case<'a> {
    fn new(
        name: &'static str,
        fmu: &'a Fmu,
        parameters: &'a [(u32, f64)],
        integers: &'a [(u32, i32)],
    ) -> Self {
        Case {
            name,
            fmu,
            parameters,
            integers,
        }
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The native core's step counts with the FMU's defaults changed by the Real
/// settings `parameters` (`rtol`, `max_step`, `rk4_step`) and the Integers `solver`
/// and `seed`.
fn native_counts(parameters: &[(u32, f64)], integers: &[(u32, i32)]) -> String {
    let variables = Variables::default();
    let mut settings = variables.settings;
    for &(r, x) in parameters {
        match r {
            vr::real::RTOL => settings.rtol = x,
            vr::real::MAX_STEP => settings.max_step = x,
            vr::real::RK4_STEP => settings.rk4_step = x,
            _ => unreachable!("only solver settings are varied"),
        }
    }
    let mut params = variables.params.clone();
    for &(r, x) in integers {
        match r {
            vr::integer::SOLVER => settings.kind = SolverKind::from_value(x).expect("a solver"),
            vr::integer::SEED => params.seed = x,
            _ => unreachable!("only the solver settings and the seed are varied"),
        }
    }
    let mut sim = Simulation::new(params, settings, variables.inputs, 0.0).unwrap();
    for k in 1..=STEPS {
        sim.advance_to(k as f64 * STEP).unwrap();
    }
    let s = sim.stats();
    format!(
        "{} steps, {} rejected, {} right-hand-side calls",
        s.steps, s.rejected, s.rhs_calls
    )
}

fn main() {
    let runs: usize = std::env::var("SPEED_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(5);
    let current = packaged();
    let baseline = std::env::var_os("SPEED_BASELINE_FMU").map(|archive| {
        let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("speed-baseline");
        // SAFETY: an FMU of this project (the same functions and value references).
        unsafe { Fmu::open(&PathBuf::from(archive), &dir) }
    });
    // The default wind, then one whose meshes open (two samples below cut-in, as in
    // tests/solver_accuracy_reference.rs).
    for (seed, wind) in [
        (1, "600 s of default Weibull wind (seed 1)"),
        (
            8,
            "600 s of the Weibull wind of seed 8 (the meshes open at 338 s and 477 s)",
        ),
    ] {
        bench_wind(&current, baseline.as_ref(), runs, seed, wind);
    }
}

/// The reference and the timed cases for the wind of `seed`.
fn bench_wind(current: &Fmu, baseline: Option<&Fmu>, runs: usize, seed: i32, wind: &str) {
    let f_rated = Derived::new(&Params::default())
        .expect("default parameters")
        .rated_mesh_force;
    let wind_seed = (vr::integer::SEED, seed);

    let tight = [(vr::real::RTOL, 1e-10)];
    let began = Instant::now();
    let (_, reference) = run(current, &tight, &[wind_seed]);
    println!(
        "{wind}: reference: current FMU, rtol 1e-10, {STEPS} steps of {STEP} s in {:.1} s ({})",
        began.elapsed().as_secs_f64(),
        native_counts(&tight, &[wind_seed])
    );

    // The three fast settings of the README ("Speed"): Dormand–Prince at rtol 1e-4 (a
    // hundred times the default) with the step just inside its stability limit, RK4
    // at a fixed 0.25 ms, and the guarded RK4 with both.
    let adaptive = [(vr::real::RTOL, 1e-4), (vr::real::MAX_STEP, 4e-4)];
    let rk4 = [(vr::real::RK4_STEP, 2.5e-4)];
    let rk4_solver = [(vr::integer::SOLVER, SolverKind::Rk4 as i32), wind_seed];
    let guarded = [
        (vr::real::RK4_STEP, 2.5e-4),
        (vr::real::RTOL, 1e-4),
        (vr::real::MAX_STEP, 4e-4),
    ];
    let guarded_solver = [
        (vr::integer::SOLVER, SolverKind::Rk4Guarded as i32),
        wind_seed,
    ];
    let seed_only = [wind_seed];
    let mut cases = Vec::new();
    if let Some(b) = baseline {
        cases.push(Case::new("baseline FMU, defaults", b, &[], &seed_only));
        if std::env::var_os("SPEED_BASELINE_FAST").is_some() {
            cases.push(Case::new(
                "baseline FMU, rtol 1e-4, max_step 0.4 ms",
                b,
                &adaptive,
                &seed_only,
            ));
            cases.push(Case::new("baseline FMU, RK4", b, &rk4, &rk4_solver));
            cases.push(Case::new(
                "baseline FMU, guarded RK4",
                b,
                &guarded,
                &guarded_solver,
            ));
        }
    }
    cases.push(Case::new("current FMU, defaults", current, &[], &seed_only));
    cases.push(Case::new(
        "current FMU, rtol 1e-4, max_step 0.4 ms",
        current,
        &adaptive,
        &seed_only,
    ));
    cases.push(Case::new(
        "current FMU, RK4, rk4_step 0.25 ms",
        current,
        &rk4,
        &rk4_solver,
    ));
    cases.push(Case::new(
        "current FMU, guarded RK4, same settings",
        current,
        &guarded,
        &guarded_solver,
    ));
    let mut times = vec![Vec::new(); cases.len()];
    let mut errors = vec![(0.0, 0.0); cases.len()];
    for _ in 0..runs.max(1) {
        // Alternating, so that drifts of the machine affect all alike.
        for (i, case) in cases.iter().enumerate() {
            let (seconds, forces) = run(case.fmu, case.parameters, case.integers);
            times[i].push(seconds);
            errors[i] = worst(&forces, &reference);
        }
    }
    println!(
        "{wind}, {STEP} s communication steps, medians of {runs} runs (target ≤ 0.6 s with \
         every mesh force within 0.1 % of F_mesh_rated = {:.1} kN):",
        f_rated / 1e3
    );
    for (
        i,
        Case {
            name,
            parameters,
            integers,
            ..
        },
    ) in cases.iter().enumerate()
    {
        let t = median(times[i].clone());
        let (err, at) = errors[i];
        println!(
            "  {name:<40} {t:>7.3} s ({:>5.0}x real time), max |F - F_ref| = {:.2e} of \
             F_mesh_rated (at t = {at:.2} s)",
            STEPS as f64 * STEP / t,
            err / f_rated
        );
        if !name.starts_with("baseline") {
            println!("  {:<40} {}", "", native_counts(parameters, integers));
        }
    }
}
