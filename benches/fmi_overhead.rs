//! Per-step FMI overhead: `cargo bench --bench fmi_overhead`.
//!
//! Runs the same 2,000 communication steps of 1 ms (2 s of the default
//! experiment: Weibull wind, seed 1, start values) in this process, 151 times:
//! - natively: `Simulation::advance_to(t_k)`;
//! - through FMI: `fmi2DoStep(t_{k-1}, t_k − t_{k-1})` of the packaged FMU binary
//!   (`binaries/linux64/PlanetaryGear.so`, taken out of the `.fmu` that this
//!   crate's executable packages, loaded with `libloading`), alone, with an
//!   `fmi2GetReal` of all 23 outputs after each step, and also with an
//!   `fmi2SetReal` of all 6 inputs before it (at their start values, which the
//!   default experiment does not use: a host's full communication step); and with
//!   an `fmi2GetReal` of every Real and an `fmi2GetInteger` of every Integer after
//!   each step, as an observer that records all variables reads them (OSP
//!   libcosim's).
//!
//! Prints the overhead in % (target ≤ 2 %, issue 11) as the median over the rounds
//! of each round's ratio of the run through FMI to the native run beside it (the
//! two in alternating order): the machine's slow and fast stretches, seconds apart,
//! then touch both runs of a pair alike. (The ratio of the medians of all native
//! and all FMI runs, printed beside it, moved by ±3 % from one invocation to the
//! next; the paired median by a few tenths on a quiet stretch, by more on a busy
//! one, `docs/DECISIONS.md`, "What the FMI overhead at 1 ms steps is".) Also
//! medians of the time per 1 ms step natively and through FMI, and of the time of
//! one `fmi2GetReal` of all outputs and of one `fmi2SetReal` of all inputs; and the
//! overhead of the same 2 s in 200 steps of 10 ms, the default experiment's step
//! size (the layer's cost is per call, so it weighs a tenth as much there).
//! As a check, the outputs after the last step must be bit-identical.
//!
//! The host is `support/fmu_host.rs` (its assumptions are stated there).

#[path = "support/fmu_host.rs"]
mod fmu_host;

use std::time::Instant;

use fmu_host::{packaged, Instance};
use planetary_gear::fmu::variables::{Causality, VariableType, Variables, VARIABLES};
use planetary_gear::simulation::Simulation;

const STEP: f64 = 1e-3;
/// The default experiment's communication step size (`modelDescription.xml`).
const DEFAULT_STEP: f64 = 1e-2;
// About 3.5 ms per run, 151 rounds: many short pairs, each within one stretch of the
// machine.
const STEPS: usize = 2_000;
const RUNS: usize = 151;

fn point(k: usize, step: f64) -> f64 {
    k as f64 * step
}

/// What the host does at each communication point.
#[derive(Clone, Copy, PartialEq)]
enum Host {
    /// fmi2DoStep only.
    Step,
    /// fmi2DoStep, then fmi2GetReal of every output.
    StepGet,
    /// fmi2SetReal of every input, fmi2DoStep, fmi2GetReal of every output.
    SetStepGet,
    /// fmi2DoStep, then fmi2GetReal of every Real and fmi2GetInteger of every
    /// Integer.
    StepObserve,
}

/// The number of steps of `step` in the 2 s that every run covers.
fn steps_of(step: f64) -> usize {
    (STEPS as f64 * STEP / step).round() as usize
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let fmu = packaged();
    let vrs: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.value_reference)
        .collect();
    let of_type = |t: VariableType| -> Vec<u32> {
        VARIABLES
            .iter()
            .filter(|v| v.var_type == t)
            .map(|v| v.value_reference)
            .collect()
    };
    let (all_reals, all_integers) = (of_type(VariableType::Real), of_type(VariableType::Integer));
    let stop = point(STEPS, STEP);
    let variables = Variables::default();
    // The inputs at their start values, which the default experiment (Weibull wind)
    // does not use: setting them changes nothing but costs what a host's setting
    // does.
    let input_vrs: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .map(|v| v.value_reference)
        .collect();
    let input_values: Vec<f64> = input_vrs
        .iter()
        .map(|&r| variables.get_real_with(r, None, None).unwrap())
        .collect();

    let native_run = |step: f64| {
        let mut sim = Simulation::new(
            variables.params.clone(),
            variables.settings,
            variables.inputs,
            0.0,
        )
        .unwrap();
        let began = Instant::now();
        for k in 1..=steps_of(step) {
            sim.advance_to(point(k, step)).unwrap();
        }
        let seconds = began.elapsed().as_secs_f64();
        let outputs = sim.outputs();
        let derived = sim.model().derived();
        let values: Vec<f64> = vrs
            .iter()
            .map(|&r| {
                variables
                    .get_real_with(r, Some(&outputs), Some(derived))
                    .unwrap()
            })
            .collect();
        (seconds, values)
    };
    let fmi_run = |host: Host, step: f64| {
        let instance = Instance::with_settings(&fmu, stop, &[], &[]);
        let mut values = vec![0.0; vrs.len()];
        let (mut reals, mut integers) = (vec![0.0; all_reals.len()], vec![0; all_integers.len()]);
        let began = Instant::now();
        for k in 0..steps_of(step) {
            let (t, next) = (point(k, step), point(k + 1, step));
            if host == Host::SetStepGet {
                instance.set_real(&input_vrs, &input_values);
            }
            instance.do_step(t, next - t);
            match host {
                Host::Step => {}
                Host::StepGet | Host::SetStepGet => instance.get_real(&vrs, &mut values),
                Host::StepObserve => {
                    instance.get_real(&all_reals, &mut reals);
                    instance.get_integer(&all_integers, &mut integers);
                }
            }
        }
        let seconds = began.elapsed().as_secs_f64();
        instance.get_real(&vrs, &mut values);
        (seconds, values)
    };

    let mut native = Vec::new();
    let mut fmi = Vec::new();
    let mut fmi_get = Vec::new();
    let mut fmi_set_get = Vec::new();
    let mut fmi_observe = Vec::new();
    let (mut native_default, mut fmi_default) = (Vec::new(), Vec::new());
    let mut last = None;
    let identical = |x: &[f64], y: &[f64]| x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits());
    // The native run and the FMI run (fmi2DoStep alone) of a round, side by side in
    // alternating order.
    let side_by_side = |round: usize, step: f64| {
        if round.is_multiple_of(2) {
            let native = native_run(step);
            (native, fmi_run(Host::Step, step))
        } else {
            let fmi = fmi_run(Host::Step, step);
            (native_run(step), fmi)
        }
    };
    // Each round's ratio of the FMI run to the native run beside it, at 1 ms and 10 ms.
    let (mut paired, mut paired_default) = (Vec::new(), Vec::new());
    for round in 0..RUNS {
        // Interleaved, so that drifts of the machine affect all alike.
        let ((native_s, a), (fmi_s, b)) = side_by_side(round, STEP);
        paired.push(fmi_s / native_s);
        native.push(native_s);
        fmi.push(fmi_s);
        let (s, c) = fmi_run(Host::StepGet, STEP);
        fmi_get.push(s);
        let (s, d) = fmi_run(Host::SetStepGet, STEP);
        fmi_set_get.push(s);
        fmi_observe.push(fmi_run(Host::StepObserve, STEP).0);
        assert!(
            identical(&a, &b) && identical(&a, &c) && identical(&a, &d),
            "FMU and core differ"
        );
        let ((native_s, e), (fmi_s, f)) = side_by_side(round, DEFAULT_STEP);
        paired_default.push(fmi_s / native_s);
        native_default.push(native_s);
        fmi_default.push(fmi_s);
        assert!(identical(&e, &f), "FMU and core differ at 10 ms steps");
        last = Some(a);
    }
    let per_step = |v: &[f64]| median(v.to_vec()) / STEPS as f64 * 1e6;
    let native_us = per_step(&native);
    let fmi_us = per_step(&fmi);
    let fmi_get_us = per_step(&fmi_get);
    let fmi_set_get_us = per_step(&fmi_set_get);
    let fmi_observe_us = per_step(&fmi_observe);
    let overhead = 100.0 * (median(paired) - 1.0);
    println!(
        "{STEPS} communication steps of {} ms (default experiment, adaptive solver), \
         {RUNS} rounds, one process:",
        STEP * 1e3
    );
    println!("  native Simulation::advance_to   {native_us:>9.3} µs per step (median)");
    println!("  fmi2DoStep (packaged .so)       {fmi_us:>9.3} µs per step (median)");
    println!(
        "  FMI overhead                    {overhead:>9.2} % (target ≤ 2 %; median of the \
         rounds' paired ratios), {:.3} µs per step; the ratio of the medians {:.2} %",
        overhead / 100.0 * native_us,
        100.0 * (fmi_us - native_us) / native_us
    );
    println!(
        "  fmi2DoStep + fmi2GetReal of {} outputs  {fmi_get_us:>9.3} µs per step ({:.3} µs per \
         fmi2GetReal)",
        vrs.len(),
        fmi_get_us - fmi_us
    );
    println!(
        "  fmi2SetReal of {} inputs + fmi2DoStep + fmi2GetReal  {fmi_set_get_us:>9.3} µs per step \
         ({:.3} µs per fmi2SetReal)",
        input_vrs.len(),
        fmi_set_get_us - fmi_get_us
    );
    println!(
        "  fmi2DoStep + fmi2GetReal of all {} Reals + fmi2GetInteger of all {} Integers  \
         {fmi_observe_us:>9.3} µs per step ({:.3} µs per observation)",
        all_reals.len(),
        all_integers.len(),
        fmi_observe_us - fmi_us
    );
    let per_default_step = |v: &[f64]| median(v.to_vec()) / steps_of(DEFAULT_STEP) as f64 * 1e6;
    let (native_default_us, fmi_default_us) = (
        per_default_step(&native_default),
        per_default_step(&fmi_default),
    );
    println!(
        "the same {} s in {} steps of {} ms (the default experiment's step size):",
        stop,
        steps_of(DEFAULT_STEP),
        DEFAULT_STEP * 1e3
    );
    let overhead_default = 100.0 * (median(paired_default) - 1.0);
    println!(
        "  native {native_default_us:.3} µs, fmi2DoStep {fmi_default_us:.3} µs per step \
         (medians): FMI overhead {overhead_default:.2} % (median of the paired ratios), \
         {:.3} µs per step; the ratio of the medians {:.2} %",
        overhead_default / 100.0 * native_default_us,
        100.0 * (fmi_default_us - native_default_us) / native_default_us
    );
    println!(
        "  outputs after the last step bit-identical natively and through FMI ({} values, \
         at both step sizes)",
        last.map_or(0, |v| v.len())
    );
}
