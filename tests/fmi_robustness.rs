//! Regression tests of the defects the call-sequence fuzzer (`tests/fmi_fuzz/`)
//! found, one or more per defect class: non-atomic refusals, panics reachable from
//! accepted values, loops that did not end, unbounded work per step, time that did
//! not advance, non-finite outputs reported as OK, the behaviour after fmi2Error,
//! integer overflow and unreadable numbers in messages.

mod fmi_support;

use fmi2_export::abi::*;
use fmi_support::{bits, vr, Fmu};
use planetary_gear::fmu::exports::*;
use planetary_gear::fmu::variables::vr::integer::{MAX_STEPS_PER_CALL, Z_P};
use planetary_gear::model::{GearModel, Params};
use planetary_gear::solver::{Integrator, Rk4, SolverError};

fn set_reals(fmu: &Fmu, refs: &[u32], values: &[f64]) -> fmi2Status {
    unsafe { fmi2SetReal(fmu.c, refs.as_ptr(), refs.len(), values.as_ptr()) }
}

/// Applies `set` and, if every value is accepted, initialises: the values must be
/// refused somewhere (by their declared range when set, or as a set when
/// initialisation ends), with every one of `needles` in a message and no fmi2Fatal.
fn refused(name: &str, set: &[(u32, f64)], needles: &[&str]) {
    let fmu = Fmu::new(name);
    let accepted = set.iter().all(|&(r, x)| fmu.set_real(r, x) == fmi2OK);
    if accepted {
        assert_eq!(fmu.setup(0.0, None), fmi2OK);
        assert_eq!(fmu.enter_init(), fmi2OK);
        assert_eq!(fmu.try_reals(&[vr::F_SP1]), Err(fmi2Error), "{name}");
        assert_eq!(fmu.exit_init(), fmi2Error, "{name}");
    }
    assert!(fmu.logged(needles), "{name}: {:?}", fmu.messages());
    assert!(
        fmu.messages().iter().all(|m| m.status != fmi2Fatal),
        "{name}"
    );
}

// 1. Refusals are atomic.

#[test]
fn a_refused_set_changes_no_element() {
    let fmu = Fmu::new("atomic");
    assert_eq!(fmu.setup(0.0, None), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    let before = fmu.real(vr::T_IN);
    // F_rp2 is an output: the whole call is refused, T_in included.
    assert_eq!(
        set_reals(&fmu, &[vr::T_IN, vr::F_RP2], &[1.0, 2.0]),
        fmi2Error
    );
    assert_eq!(fmu.real(vr::T_IN), before);
    assert_eq!(
        set_reals(&fmu, &[vr::K_SP, vr::ZETA], &[2e9, f64::NAN]),
        fmi2Error
    );
    assert_eq!(fmu.real(vr::K_SP), 1.21e9);
    let refs = [vr::SEED, 9999];
    let values = [5, 1];
    assert_eq!(
        unsafe { fmi2SetInteger(fmu.c, refs.as_ptr(), 2, values.as_ptr()) },
        fmi2Error
    );
    let mut seed = 0;
    assert_eq!(fmu.exit_init(), fmi2OK);
    assert_eq!(
        unsafe { fmi2GetInteger(fmu.c, &vr::SEED, 1, &mut seed) },
        fmi2OK
    );
    assert_eq!(seed, 1);
    // After initialisation a refused input set does not reach the outputs either.
    let forces = fmu.reals(&vr::FORCES);
    assert_eq!(
        set_reals(&fmu, &[vr::T_IN, vr::ZETA], &[1.0, 0.1]),
        fmi2Error
    );
    assert_eq!(bits(&fmu.reals(&vr::FORCES)), bits(&forces));
}

// 2. No panic is reachable from an accepted value.

#[test]
fn unrepresentable_derived_quantities_are_refused_by_name() {
    // Each was accepted by `> 0` and panicked at fmi2ExitInitializationMode; the
    // declared ranges now refuse them when set, and the derived-quantity and
    // tolerance checks behind them stay for users of the crate (unit tests).
    for (r, name) in [
        (vr::K_SP, "k_sp"),
        (vr::J_S, "J_s"),
        (vr::J_P, "J_p"),
        (vr::OMEGA_RATED, "omega_rated"),
    ] {
        refused(name, &[(r, 5e-324)], &[name, "5e-324"]);
    }
    refused(
        "b_sp",
        &[(vr::B_SP, 1e308), (vr::RTOL, 1e-2)],
        &["b_sp", "1e308"],
    );
}

// 3. Every loop ends.

#[test]
fn rk4_refuses_a_grid_beyond_2_pow_53_steps() {
    let model = GearModel::new(Params::default(), Default::default()).unwrap();
    let y0 = model.initial_state(0.0);
    let mut rk4 = Rk4::new(1e12, y0, 1e-4);
    assert!(matches!(
        rk4.advance_to(&model, 1e12 + 1.0),
        Err(SolverError::GridTooLong { .. })
    ));
    assert_eq!(rk4.time(), 1e12);
}

/// `bytes` with the last occurrence of the double `x` replaced by `y` and the
/// checksum recomputed.
fn patch_last(bytes: &[u8], x: f64, y: f64) -> Vec<u8> {
    let pattern = x.to_le_bytes();
    let at = bytes
        .windows(8)
        .rposition(|w| w == pattern)
        .expect("the value is in the state");
    let mut b = bytes.to_vec();
    b[at..at + 8].copy_from_slice(&y.to_le_bytes());
    let n = b.len() - 8;
    let sum = b[..n].iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &v| {
        (h ^ u64::from(v)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    b[n..].copy_from_slice(&sum.to_le_bytes());
    b
}

#[test]
fn a_re_checksummed_state_with_a_nan_step_is_refused() {
    let fmu = Fmu::new("nan-step");
    // A distinctive RK4 step, found again as the integrator's step in the bytes.
    let h = 1.25e-4;
    assert_eq!(fmu.set_integer(vr::SOLVER, 2), fmi2OK);
    assert_eq!(fmu.set_real(vr::RK4_STEP, h), fmi2OK);
    fmu.start(0.0, None);
    fmu.steps(0.0, 1e-2, 2);
    let saved = fmu.get_state();
    let bytes = fmu.serialize(saved);
    assert!(fmu.deserialize(&bytes).is_ok());
    for bad in [f64::NAN, 0.0, 2.5e-4] {
        let spoiled = patch_last(&bytes, h, bad);
        assert_eq!(fmu.deserialize(&spoiled), Err(fmi2Error), "h = {bad}");
        assert!(
            fmu.logged(&["integrator step", "not allowed"]),
            "{:?}",
            fmu.messages()
        );
    }
    // A current time far past the start and the last successful time.
    let spoiled = patch_last(&bytes, 0.02, 1e300);
    assert_eq!(fmu.deserialize(&spoiled), Err(fmi2Error));
    // An undefined stop time whose field is not 0 would not serialize back to the
    // same bytes (found by the libFuzzer target): refused. Its field follows the
    // magic, version, GUID, state code, start time and the stop-time flag.
    let at = 16 + fmi_support::GUID.len() + 4 + 8 + 1;
    let mut spoiled = bytes.clone();
    spoiled[at..at + 8].copy_from_slice(&1.0f64.to_le_bytes());
    let n = spoiled.len() - 8;
    let sum = spoiled[..n].iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &v| {
        (h ^ u64::from(v)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    spoiled[n..].copy_from_slice(&sum.to_le_bytes());
    assert_eq!(fmu.deserialize(&spoiled), Err(fmi2Error));
    assert!(fmu.logged(&["stop time is undefined but its field is not 0"]));
    fmu.free_state(saved);
}

// 4. The work of one step is bounded, and a spent budget is reported as the
// standard's fmi2Discard.

#[test]
fn a_huge_step_ends_early_with_discard_at_the_last_successful_time() {
    let fmu = Fmu::new("budget");
    assert_eq!(fmu.set_integer(MAX_STEPS_PER_CALL, 1000), fmi2OK);
    fmu.start(0.0, None);
    let saved = fmu.get_state();
    assert_eq!(fmu.do_step(0.0, 1e4), fmi2Discard);
    assert!(fmu.logged(&[
        "fmi2DoStep",
        "budget of 1000 integrator steps",
        "max_steps_per_call"
    ]));
    // Under the category FMI 2.0 §2.2.4 recommends for it.
    let discarded = fmu.messages().into_iter().find(|m| m.status == fmi2Discard);
    assert_eq!(
        discarded.map(|m| m.category).as_deref(),
        Some("logStatusDiscard")
    );
    // 1000 steps of at most max_step = 0.25 ms.
    let reached = fmu.last_successful_time();
    assert!(
        reached > 0.0 && reached <= 1000.0 * 2.5e-4 * (1.0 + 1e-12),
        "{reached}"
    );
    // stepFailed: the outputs at the reached time can be read, no further step.
    assert!(fmu.reals(&vr::OUTPUTS).iter().all(|x| x.is_finite()));
    assert_eq!(fmu.do_step(reached, 0.01), fmi2Error);
    assert_eq!(fmu.set_state(saved), fmi2OK);
    assert_eq!(fmu.do_step(0.0, 0.01), fmi2OK);
    fmu.free_state(saved);
    // The budget is a parameter with a declared range.
    let fmu = Fmu::new("budget-range");
    assert_eq!(fmu.set_integer(MAX_STEPS_PER_CALL, 0), fmi2Error);
    assert!(
        fmu.logged(&["max_steps_per_call", "[1, 100000000]"]),
        "{:?}",
        fmu.messages()
    );
}

#[test]
fn a_discarded_step_from_a_negative_zero_start_reports_the_instance_time() {
    // Fuzzer sequence 60754: startTime = −0, a budget of one step; the reported
    // fmi2LastSuccessfulTime was +0 while the instance stayed at −0.
    let fmu = Fmu::new("negative-zero");
    assert_eq!(fmu.set_integer(MAX_STEPS_PER_CALL, 1), fmi2OK);
    fmu.start(-0.0, None);
    let saved = fmu.get_state();
    assert_eq!(fmu.do_step(-0.0, 1e-3), fmi2Discard);
    let reached = fmu.last_successful_time();
    // The instance's own time, from its serialized state (format of
    // `fmi::fmu_state`: magic, version, GUID length and GUID, state code, start
    // time, stop-time flag and value, then the clock's high part).
    let failed = fmu.get_state();
    let bytes = fmu.serialize(failed);
    fmu.free_state(failed);
    let guid_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let at = 16 + guid_len + 4 + 8 + 9;
    let now = f64::from_le_bytes(bytes[at..at + 8].try_into().unwrap());
    assert_eq!(reached.to_bits(), now.to_bits(), "{reached} vs {now}");
    assert_eq!(now.to_bits(), 0.0f64.to_bits(), "−0 is kept as +0");
    assert_eq!(fmu.set_state(saved), fmi2OK);
    assert_eq!(
        fmu.set_integer(MAX_STEPS_PER_CALL, 1000),
        fmi2Error,
        "fixed"
    );
    assert_eq!(fmu.do_step(0.0, 1e-4), fmi2OK);
    fmu.free_state(saved);
}

#[test]
fn the_default_budget_bounds_extreme_systems_and_rk4() {
    for (name, set, solver) in [
        ("heavy planets", vec![(vr::J_P, 1e20)], 1),
        ("huge module", vec![(vr::MODULE, 15000.0)], 1),
        ("tiny max_step", vec![(vr::MAX_STEP, 1e-8)], 1),
        ("tiny rk4_step", vec![(vr::RK4_STEP, 1e-8)], 2),
        ("tiny rk4_step, guarded", vec![(vr::RK4_STEP, 1e-8)], 3),
    ] {
        let fmu = Fmu::new(name);
        assert_eq!(fmu.set_integer(vr::SOLVER, solver), fmi2OK);
        if set.iter().any(|&(r, x)| fmu.set_real(r, x) != fmi2OK) {
            continue; // outside its declared range: refused when set
        }
        assert_eq!(fmu.setup(0.0, None), fmi2OK);
        assert_eq!(fmu.enter_init(), fmi2OK);
        if fmu.exit_init() != fmi2OK {
            // Refused with a reason is bounded too.
            assert!(
                fmu.logged(&["invalid parameter"]),
                "{name}: {:?}",
                fmu.messages()
            );
            continue;
        }
        // The step returns: ended early by the budget, or failed with the cause.
        match fmu.do_step(0.0, 1e5) {
            s if s == fmi2Discard => {
                assert!(fmu.logged(&["budget of 200000 integrator steps"]), "{name}")
            }
            s => {
                assert_eq!(s, fmi2Error, "{name}");
                assert!(
                    fmu.logged(&["fmi2DoStep", "failed"]),
                    "{name}: {:?}",
                    fmu.messages()
                );
            }
        }
    }
    // Below the smallest step, refused.
    refused(
        "max_step",
        &[(vr::MAX_STEP, 1e-300)],
        &["max_step", "1e-300"],
    );
}

// 5. Time advances, and large start times work.

#[test]
fn a_step_that_does_not_advance_the_time_is_refused() {
    let fmu = Fmu::new("no-advance");
    fmu.start(1e300, None);
    assert_eq!(fmu.do_step(1e300, 0.01), fmi2Error);
    assert!(
        fmu.logged(&["does not advance the time t = 1e300"]),
        "{:?}",
        fmu.messages()
    );
    // Nor one whose end overflows: refused, not handed to the model to fail.
    let fmu = Fmu::new("overflow");
    fmu.start(1e308, None);
    assert_eq!(fmu.do_step(1e308, 1e308), fmi2Error);
    assert!(
        fmu.logged(&["from t = 1e308 s would end beyond the largest double"]),
        "{:?}",
        fmu.messages()
    );
    assert_eq!(fmu.last_successful_time(), 1e308);
    // Only rejected: the instance is not in the state error, where fmi2Terminate is
    // illegal.
    assert_eq!(unsafe { fmi2Terminate(fmu.c) }, fmi2OK);
    let fmu = Fmu::new("tiny-step");
    fmu.start(1.0, None);
    assert_eq!(fmu.do_step(1.0, 1e-300), fmi2Error);
    assert_eq!(fmu.last_successful_time(), 1.0);
    assert_eq!(fmu.do_step(1.0, 0.01), fmi2OK);
    // A stop time equal to the start: the step is refused, not snapped back to the stop
    // time (the snap tolerance follows the step and rounding, not 1e-9 of |t|, which is
    // 1000 s at t = 1e12; found by the fuzzer) ...
    let fmu = Fmu::new("stop-at-start");
    fmu.start(1e12, Some(1e12));
    assert_eq!(fmu.do_step(1e12, 0.01), fmi2Error);
    assert!(
        fmu.logged(&["ends at 1.00000000000001e12, after the stop time 1e12"]),
        "{:?}",
        fmu.messages()
    );
    // ... and a step within rounding of a stop time equal to the start would end at
    // its start: it does not advance.
    let fmu = Fmu::new("stop-at-start-tiny");
    fmu.start(1e12, Some(1e12));
    assert_eq!(fmu.do_step(1e12, 1e-5), fmi2Error);
    assert!(
        fmu.logged(&["does not advance the time t = 1e12 s"]),
        "{:?}",
        fmu.messages()
    );
}

#[test]
fn a_start_time_of_1e12_integrates_exactly_as_zero() {
    // A time-independent load (torque input) and a step that is a multiple of the
    // spacing of doubles at 1e12 (2^-13 s): the integration in time relative to the
    // start is then the same, bit for bit.
    let h = 2f64.powi(-7);
    let run = |start: f64| {
        let fmu = Fmu::new("start");
        assert_eq!(fmu.set_integer(vr::LOAD_SOURCE, 3), fmi2OK);
        fmu.start(start, None);
        let mut out = Vec::new();
        for k in 0..20 {
            assert_eq!(
                fmu.do_step(start + k as f64 * h, h),
                fmi2OK,
                "{:?}",
                fmu.messages()
            );
            out.extend(bits(&fmu.reals(&vr::FORCES)));
        }
        out
    };
    assert_eq!(run(1e12), run(0.0));
    assert_eq!(run(1.7e9), run(0.0));
}

// 6. No non-finite output with fmi2OK.

#[test]
fn extreme_backlash_gives_finite_outputs_or_a_refusal() {
    for b in [1e308, 1e300, 1e200, 1e-2] {
        let fmu = Fmu::new("backlash");
        if fmu.set_real(vr::B_RP, b) != fmi2OK || fmu.set_real(vr::B_SP, b) != fmi2OK {
            assert!(fmu.logged(&["b_"]), "{:?}", fmu.messages());
            continue;
        }
        assert_eq!(fmu.setup(0.0, None), fmi2OK);
        assert_eq!(fmu.enter_init(), fmi2OK);
        match fmu.exit_init() {
            s if s == fmi2OK => {
                fmu.steps(0.0, 0.01, 3);
                assert!(
                    fmu.reals(&vr::OUTPUTS).iter().all(|x| x.is_finite()),
                    "b = {b}"
                );
            }
            s => {
                assert_eq!(s, fmi2Error);
                assert!(
                    fmu.logged(&["cannot start the simulation"]),
                    "{:?}",
                    fmu.messages()
                );
            }
        }
    }
}

// 7. After fmi2Error the instance is as before, and initialisation without
// fmi2SetupExperiment is accepted (both documented).

#[test]
fn after_a_refusal_the_instance_goes_on_and_setup_is_optional() {
    let fmu = Fmu::new("after-error");
    assert_eq!(fmu.enter_init(), fmi2OK); // no fmi2SetupExperiment: start time 0
                                          // 14.5°: the ring contact ratio 2.64 is refused when initialisation ends.
    assert_eq!(
        fmu.set_real(vr::PRESSURE_ANGLE, 14.5f64.to_radians()),
        fmi2OK
    );
    assert_eq!(fmu.exit_init(), fmi2Error);
    assert_eq!(fmu.set_real(vr::PRESSURE_ANGLE, 20f64.to_radians()), fmi2OK);
    assert_eq!(fmu.exit_init(), fmi2OK);
    assert_eq!(fmu.do_step(0.0, 0.01), fmi2OK);
    assert_eq!(fmu.last_successful_time(), 0.01);
}

// 8. Checked integer arithmetic and compact numbers.

#[test]
fn tooth_numbers_near_the_integer_limit_are_refused() {
    // z_s + 2 z_p would wrap: the declared range of z_p refuses it when set.
    let fmu = Fmu::new("overflow");
    assert_eq!(fmu.set_integer(Z_P, i32::MAX / 2 + 1), fmi2Error);
    assert!(fmu.logged(&["z_p", "range ["]), "{:?}", fmu.messages());
}

#[test]
fn messages_print_extreme_numbers_compactly() {
    let fmu = Fmu::new("compact");
    assert_eq!(fmu.setup(1e300, Some(1.0)), fmi2Error);
    assert_eq!(fmu.set_real(vr::J_C, -1e300), fmi2Error);
    let messages = fmu.messages();
    assert!(
        fmu.logged(&["stopTime = 1", "startTime = 1e300"]),
        "{messages:?}"
    );
    assert!(fmu.logged(&["J_c", "-1e300"]), "{messages:?}");
    assert!(
        messages.iter().all(|m| !m.text.contains("0000000000")),
        "{messages:?}"
    );
}
