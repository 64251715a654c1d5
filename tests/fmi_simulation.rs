//! Simulating through the FMI calls: lifecycle, determinism, communication step
//! sizes, time handling, instances on several threads.

mod fmi_support;

use fmi2_export::abi::*;
use fmi_support::{bits, vr, Fmu};
use planetary_gear::fmu::exports::*;

#[test]
fn lifecycle_of_one_hundred_steps() {
    let fmu = Fmu::new("lifecycle");
    fmu.start(0.0, Some(0.1));
    fmu.steps(0.0, 1e-3, 100);
    assert_eq!(fmu.last_successful_time(), 0.1);
    let y = fmu.reals(&vr::OUTPUTS);
    assert!(y.iter().all(|x| x.is_finite()), "{y:?}");
    let rated = fmu.real(vr::F_MESH_RATED);
    let f_sp1 = fmu.real(vr::F_SP1);
    // Weibull wind around 12 m/s: the mesh force is of the order of the rated one.
    assert!(
        f_sp1 > 0.1 * rated && f_sp1 < 3.0 * rated,
        "{f_sp1} vs {rated}"
    );
    assert_eq!(unsafe { fmi2Terminate(fmu.c) }, fmi2OK);
    // Values can still be read after termination.
    assert_eq!(bits(&fmu.reals(&vr::OUTPUTS)), bits(&y));
}

fn run(seed: i32, h: f64, n: usize) -> Vec<f64> {
    let fmu = Fmu::new("run");
    assert_eq!(fmu.set_integer(vr::SEED, seed), fmi2OK);
    fmu.start(0.0, None);
    fmu.steps(0.0, h, n);
    fmu.reals(&vr::OUTPUTS)
}

#[test]
fn same_seed_gives_bit_identical_outputs() {
    let a = run(7, 1e-3, 200);
    let b = run(7, 1e-3, 200);
    assert_eq!(bits(&a), bits(&b));
    let c = run(8, 1e-3, 200);
    assert_ne!(bits(&a), bits(&c));
}

#[test]
fn communication_step_size_does_not_change_the_result() {
    let fine = Fmu::new("fine");
    let coarse = Fmu::new("coarse");
    fine.start(0.0, None);
    coarse.start(0.0, None);
    // Each run is within 2e-5 of F_mesh_rated of a tight reference at the defaults
    // (`tests/solver_accuracy_reference.rs`), so the two within twice that (measured:
    // 1.3e-6); the 0.1 % asked of the solver would let a communication point that
    // upsets the step control pass.
    let tolerance = 4e-5 * fine.real(vr::F_MESH_RATED);
    let mut worst: f64 = 0.0;
    for k in 0..50 {
        fine.steps(k as f64 * 0.01, 1e-3, 10);
        assert_eq!(coarse.do_step(k as f64 * 0.01, 0.01), fmi2OK);
        assert_eq!(fine.last_successful_time(), coarse.last_successful_time());
        assert_eq!(
            fine.real(vr::V).to_bits(),
            coarse.real(vr::V).to_bits(),
            "v at step {k}"
        );
        for (a, b) in fine
            .reals(&vr::FORCES)
            .iter()
            .zip(coarse.reals(&vr::FORCES))
        {
            worst = worst.max((a - b).abs());
        }
    }
    assert!(
        worst < tolerance,
        "mesh forces differ by {worst} N (tolerance {tolerance} N)"
    );
}

#[test]
fn communication_point_within_round_off_is_accepted() {
    let fmu = Fmu::new("round-off");
    fmu.start(0.0, None);
    assert_eq!(fmu.do_step(0.0, 0.01), fmi2OK);
    assert_eq!(fmu.do_step(0.009999999999999998, 0.01), fmi2OK);
    // The instance continued from its own time: no drift.
    assert_eq!(fmu.last_successful_time(), 0.02);
    assert_eq!(fmu.do_step(0.025, 0.01), fmi2Error);
    assert!(fmu.logged(&["fmi2DoStep", "currentCommunicationPoint = 0.025", "0.02"]));
}

#[test]
fn non_positive_or_non_finite_step_is_refused() {
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let fmu = Fmu::new("step size");
        fmu.start(0.0, None);
        assert_eq!(fmu.do_step(0.0, h), fmi2Error, "h = {h}");
        assert!(fmu.logged(&[
            "fmi2DoStep",
            "communicationStepSize",
            "must be finite and > 0"
        ]));
    }
}

#[test]
fn step_past_the_stop_time_is_refused() {
    let fmu = Fmu::new("stop");
    fmu.start(0.0, Some(0.05));
    fmu.steps(0.0, 0.01, 5);
    assert_eq!(fmu.last_successful_time(), 0.05);
    assert_eq!(fmu.do_step(0.05, 0.01), fmi2Error);
    assert!(fmu.logged(&["fmi2DoStep", "after the stop time 0.05"]));

    // A last step that ends within round-off of the stop time lands on it.
    let fmu = Fmu::new("stop-round-off");
    fmu.start(0.0, Some(0.3));
    fmu.steps(0.0, 0.1, 3);
    assert_eq!(fmu.last_successful_time(), 0.3);
}

#[test]
fn inputs_set_between_steps_feed_through_and_act_over_the_next_step() {
    let fmu = Fmu::new("inputs");
    assert_eq!(fmu.set_integer(vr::LOAD_SOURCE, 3), fmi2OK); // torque_input
    fmu.start(0.0, None);
    fmu.steps(0.0, 1e-3, 10);
    assert_eq!(fmu.real(vr::T_C), 700e3);
    let x_before = fmu.real(vr::X_SP1);
    assert_eq!(fmu.set_real(vr::T_IN, 350e3), fmi2OK);
    // Direct feedthrough of the load; the state is unchanged until the step.
    assert_eq!(fmu.real(vr::T_C), 350e3);
    assert_eq!(fmu.real(vr::X_SP1).to_bits(), x_before.to_bits());
    assert_eq!(fmu.do_step(0.01, 1e-3), fmi2OK);
    assert_eq!(fmu.real(vr::T_C), 350e3);
    assert_ne!(fmu.real(vr::X_SP1), x_before);
}

#[test]
fn fixed_step_rk4_runs() {
    let fmu = Fmu::new("rk4");
    assert_eq!(fmu.set_integer(vr::SOLVER, 2), fmi2OK);
    fmu.start(0.0, None);
    fmu.steps(0.0, 1e-3, 20);
    assert!(fmu.reals(&vr::OUTPUTS).iter().all(|x| x.is_finite()));
}

#[test]
fn step_statistics_are_logged_under_log_events() {
    let fmu = Fmu::new("events");
    let events = [c"logEvents".as_ptr()];
    assert_eq!(
        unsafe { fmi2SetDebugLogging(fmu.c, fmi2True, 1, events.as_ptr()) },
        fmi2OK
    );
    fmu.start(0.0, None);
    fmu.steps(0.0, 1e-3, 2);
    let m = fmu.messages();
    assert_eq!(
        m.iter().filter(|m| m.category == "logEvents").count(),
        2,
        "{m:?}"
    );
    assert!(fmu.logged(&[
        "fmi2DoStep: t = 0.001 -> 0.002",
        "steps",
        "rejected",
        "right-hand-side"
    ]));
}

fn scenario(seed: i32) -> Vec<u64> {
    let fmu = Fmu::new("thread");
    assert_eq!(fmu.set_integer(vr::SEED, seed), fmi2OK);
    fmu.start(0.0, None);
    let mut trace = Vec::new();
    for k in 0..100 {
        assert_eq!(fmu.do_step(k as f64 * 2e-3, 2e-3), fmi2OK);
        trace.extend(bits(&fmu.reals(&vr::OUTPUTS)));
    }
    trace
}

#[test]
fn instances_on_two_threads_match_the_serial_run() {
    let serial = [scenario(3), scenario(4)];
    let threads = [3, 4].map(|seed| std::thread::spawn(move || scenario(seed)));
    let parallel = threads.map(|t| t.join().unwrap());
    assert_eq!(parallel, serial);
    assert_ne!(serial[0], serial[1]);
}

#[test]
fn solver_failure_is_an_error_and_keeps_the_last_state() {
    let fmu = Fmu::new("diverge");
    assert_eq!(fmu.set_integer(vr::LOAD_SOURCE, 7), fmi2OK); // coupled
                                                             // RK4's fixed step overflows at once; the adaptive solver would shrink its step
                                                             // until the step budget is spent (fmi2Discard, see fmi_state.rs).
    assert_eq!(fmu.set_integer(vr::SOLVER, 2), fmi2OK);
    fmu.start(0.0, None);
    fmu.steps(0.0, 1e-3, 2);
    assert_eq!(fmu.set_real(vr::T_IN, 1e308), fmi2OK);
    let before = fmu.reals(&vr::OUTPUTS);
    assert_eq!(fmu.real(vr::T_C), 1e308);
    assert_eq!(fmu.do_step(2e-3, 1.0), fmi2Error);
    assert!(
        fmu.logged(&["fmi2DoStep", "the integration from t = 0.002", "failed"]),
        "{:?}",
        fmu.messages()
    );
    // State error: values can be read, they are those of the last communication point.
    assert_eq!(bits(&fmu.reals(&vr::OUTPUTS)), bits(&before));
    assert_eq!(fmu.do_step(2e-3, 1e-3), fmi2Error);
    assert_eq!(fmu.reset(), fmi2OK);
}
