//! The FMI calls that do not integrate: instantiation, call sequences, pointer and
//! value checks, parameters, logging, the panic boundary.

mod fmi_support;

use std::ptr;

use fmi2_export::abi::*;
use fmi2_export::boundary::with_instance;
use fmi2_export::state_machine::Call;
use fmi_support::{vr, Fmu, GUID};
use planetary_gear::fmu::exports::*;
use planetary_gear::fmu::PlanetaryGear;

#[test]
fn version_and_platform() {
    unsafe {
        assert_eq!(std::ffi::CStr::from_ptr(fmi2GetVersion()), c"2.0");
        assert_eq!(std::ffi::CStr::from_ptr(fmi2GetTypesPlatform()), c"default");
    }
}

#[test]
fn instantiate_refuses_wrong_guid_type_and_name() {
    let wrong = Fmu::try_new(Some("a"), fmi2CoSimulation, "{not-this-fmu}", false);
    assert!(wrong.c.is_null());
    assert!(wrong.logged(&["fmi2Instantiate", "{not-this-fmu}", GUID]));
    assert_eq!(wrong.messages()[0].status, fmi2Error);
    assert_eq!(wrong.messages()[0].category, "logStatusError");

    let me = Fmu::try_new(Some("a"), fmi2ModelExchange, GUID, false);
    assert!(me.c.is_null());
    assert!(me.logged(&["fmi2Instantiate", "ModelExchange", "Co-Simulation only"]));

    let unnamed = Fmu::try_new(None, fmi2CoSimulation, GUID, false);
    assert!(unnamed.c.is_null());
    assert!(unnamed.logged(&["instanceName is a null pointer"]));
    // FMI 2.0 §2.1.5: at least one character that is not white space.
    for blank in ["", " \t"] {
        let nameless = Fmu::try_new(Some(blank), fmi2CoSimulation, GUID, false);
        assert!(nameless.c.is_null(), "{blank:?}");
        assert!(nameless.logged(&["fmi2Instantiate", "instanceName", "white space"]));
    }
}

#[test]
fn instantiate_without_callbacks_or_logger() {
    unsafe {
        let c = fmi2Instantiate(
            c"x".as_ptr(),
            fmi2CoSimulation,
            ptr::null(),
            ptr::null(),
            ptr::null(),
            0,
            1,
        );
        assert!(c.is_null(), "null GUID refused, silently (no logger)");
        let callbacks = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        };
        let guid = std::ffi::CString::new(GUID).unwrap();
        let c = fmi2Instantiate(
            c"x".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &callbacks,
            0,
            1,
        );
        assert!(!c.is_null());
        // Errors with no logger to report them to.
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), fmi2Error);
        assert_eq!(fmi2SetDebugLogging(c, 1, 0, ptr::null()), fmi2OK);
        fmi2FreeInstance(c);
    }
}

#[test]
fn null_component_is_refused() {
    let c: fmi2Component = ptr::null_mut();
    let mut x = 0.0;
    let mut state: fmi2FMUstate = ptr::null_mut();
    unsafe {
        assert_eq!(fmi2SetDebugLogging(c, 1, 0, ptr::null()), fmi2Error);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2Error);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2Error);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Error);
        assert_eq!(fmi2DoStep(c, 0.0, 1e-3, 1), fmi2Error);
        assert_eq!(fmi2GetReal(c, &vr::T_C, 1, &mut x), fmi2Error);
        assert_eq!(fmi2GetFMUstate(c, &mut state), fmi2Error);
        assert_eq!(
            fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut x),
            fmi2Error
        );
        assert_eq!(fmi2Terminate(c), fmi2Error);
        assert_eq!(fmi2Reset(c), fmi2Error);
        fmi2FreeInstance(c); // ignored
    }
}

#[test]
fn null_arrays_are_refused_unless_empty() {
    let fmu = Fmu::new("nulls");
    assert_eq!(fmu.setup(0.0, None), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    let mut x = 0.0;
    unsafe {
        assert_eq!(fmi2GetReal(fmu.c, ptr::null(), 0, ptr::null_mut()), fmi2OK);
        assert_eq!(fmi2SetReal(fmu.c, ptr::null(), 0, ptr::null()), fmi2OK);
        assert_eq!(
            fmi2GetBoolean(fmu.c, ptr::null(), 0, ptr::null_mut()),
            fmi2OK
        );
        assert_eq!(
            fmi2GetString(fmu.c, ptr::null(), 0, ptr::null_mut()),
            fmi2OK
        );
        assert_eq!(fmi2GetReal(fmu.c, ptr::null(), 2, &mut x), fmi2Error);
    }
    assert!(fmu.logged(&["fmi2GetReal", "argument vr is a null pointer", "2"]));
    assert_eq!(unsafe { fmi2Reset(fmu.c) }, fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    unsafe {
        assert_eq!(fmi2SetReal(fmu.c, &vr::T_IN, 1, ptr::null()), fmi2Error);
    }
    assert!(fmu.logged(&["fmi2SetReal", "argument value is a null pointer"]));
}

#[test]
fn do_step_before_initialisation_is_an_illegal_call() {
    let fmu = Fmu::new("early");
    assert_eq!(fmu.do_step(0.0, 1e-3), fmi2Error);
    assert!(fmu.logged(&["fmi2DoStep", "illegal call sequence", "instantiated"]));
    // A rejected call changes nothing: the instance is still instantiated.
    assert_eq!(fmu.setup(0.0, None), fmi2OK);
    assert_eq!(unsafe { fmi2ExitInitializationMode(fmu.c) }, fmi2Error);
    assert!(fmu.logged(&[
        "fmi2ExitInitializationMode",
        "illegal call sequence in state instantiated"
    ]));
}

#[test]
fn other_illegal_sequences() {
    let fmu = Fmu::new("seq");
    let mut x = 0.0;
    assert_eq!(
        unsafe { fmi2GetReal(fmu.c, &vr::T_C, 1, &mut x) },
        fmi2Error
    );
    assert!(fmu.logged(&["fmi2GetReal: illegal call sequence in state instantiated"]));
    fmu.reset();
    assert_eq!(unsafe { fmi2CancelStep(fmu.c) }, fmi2Error);
    assert!(fmu.logged(&["fmi2CancelStep: illegal call sequence"]));
    fmu.reset();
    assert_eq!(unsafe { fmi2Terminate(fmu.c) }, fmi2Error);
    assert!(fmu.logged(&["fmi2Terminate: illegal call sequence"]));
}

#[test]
fn fixed_parameter_cannot_be_set_after_initialisation() {
    let fmu = Fmu::new("fixed");
    fmu.start(0.0, None);
    assert_eq!(fmu.set_real(vr::K_SP, 2e9), fmi2Error);
    assert!(fmu.logged(&[
        "fmi2SetReal",
        "`k_sp`",
        "cannot be set after initialisation"
    ]));
    assert_eq!(fmu.set_integer(vr::SEED, 7), fmi2Error);
}

#[test]
fn parameters_set_before_initialisation_are_used() {
    let fmu = Fmu::new("params");
    assert_eq!(fmu.set_real(vr::K_SP, 2.0e9), fmi2OK);
    fmu.start(0.0, None);
    assert_eq!(fmu.real(vr::K_SP), 2.0e9);
}

#[test]
fn nan_and_infinite_values_are_refused() {
    let fmu = Fmu::new("nan");
    assert_eq!(fmu.set_real(vr::T_IN, f64::NAN), fmi2Error);
    assert!(fmu.logged(&[
        "fmi2SetReal",
        "`T_in`",
        "non-finite value NaN: allowed any finite value"
    ]));
    fmu.reset();
    assert_eq!(fmu.set_real(vr::K_SP, f64::INFINITY), fmi2Error);
    assert!(fmu.logged(&[
        "`k_sp`",
        "non-finite value inf: allowed range [1000, 1e12] N/m, finite"
    ]));
}

#[test]
fn invalid_parameter_is_refused_when_initialisation_ends() {
    let fmu = Fmu::new("invalid");
    // A value outside its declared range is refused at once and changes nothing.
    assert_eq!(fmu.set_real(vr::K_SP, -1.0), fmi2Error);
    let m = fmu.messages();
    assert_eq!(m.len(), 1, "{m:?}");
    for part in ["fmi2SetReal", "k_sp", "-1", "range [1000, 1e12] N/m"] {
        assert!(
            m[0].text.contains(part),
            "{part:?} missing in {:?}",
            m[0].text
        );
    }
    fmu.clear_log();
    // A set whose values are each in range but that breaks a relation between them
    // (z_r = z_s + 2 z_p) is judged when initialisation ends.
    assert_eq!(fmu.set_integer(vr::Z_R, 100), fmi2OK);
    assert_eq!(fmu.setup(0.0, None), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    // Parameters can be read; initial unknowns cannot be computed from an invalid set.
    assert_eq!(fmu.real(vr::K_SP), 1.21e9);
    assert_eq!(fmu.exit_init(), fmi2Error);
    let m = fmu.messages();
    assert_eq!(m.len(), 1, "{m:?}");
    assert_eq!(m[0].status, fmi2Error);
    for part in [
        "fmi2ExitInitializationMode",
        "z_r",
        "100",
        "z_s + 2 z_p = 99",
    ] {
        assert!(
            m[0].text.contains(part),
            "{part:?} missing in {:?}",
            m[0].text
        );
    }
    // Nothing is lost: still in initialisation mode, the parameter can be corrected.
    assert_eq!(fmu.set_integer(vr::Z_R, 99), fmi2OK);
    assert_eq!(fmu.exit_init(), fmi2OK);
    assert_eq!(fmu.do_step(0.0, 1e-3), fmi2OK);
}

#[test]
fn unknown_value_references_are_refused() {
    let fmu = Fmu::new("unknown");
    fmu.start(0.0, None);
    let mut b = 0;
    let r = 12345;
    assert_eq!(unsafe { fmi2GetBoolean(fmu.c, &r, 1, &mut b) }, fmi2Error);
    assert!(fmu.logged(&["fmi2GetBoolean", "12345"]));
}

#[test]
fn a_refused_get_writes_nothing() {
    let fmu = Fmu::new("get-nothing");
    fmu.start(0.0, None);
    fmu.steps(0.0, 1e-3, 2);
    let sentinel = -7.25;
    // A parameter, an output, then an unknown reference: refused as a whole.
    let vrs = [vr::K_SP, vr::T_C, 12345];
    let mut out = [sentinel; 3];
    assert_eq!(
        unsafe { fmi2GetReal(fmu.c, vrs.as_ptr(), 3, out.as_mut_ptr()) },
        fmi2Error
    );
    assert!(
        fmu.logged(&["fmi2GetReal", "12345"]),
        "{:?}",
        fmu.messages()
    );
    assert_eq!(out, [sentinel; 3]);
    // The same beyond the values gathered on the stack.
    let mut long: Vec<u32> = std::iter::repeat_n(vr::T_C, 100).collect();
    long.push(12345);
    let mut out = vec![sentinel; long.len()];
    assert_eq!(
        unsafe { fmi2GetReal(fmu.c, long.as_ptr(), long.len(), out.as_mut_ptr()) },
        fmi2Error
    );
    assert!(out.iter().all(|&x| x == sentinel));
    long.pop();
    assert_eq!(fmu.reals(&long), vec![fmu.real(vr::T_C); 100]);
    let (mut i, mut b) = ([-3; 2], [-3; 2]);
    let (ints, bools) = ([vr::LOAD_SOURCE, 12345], [12345, 12346]);
    assert_eq!(
        unsafe { fmi2GetInteger(fmu.c, ints.as_ptr(), 2, i.as_mut_ptr()) },
        fmi2Error
    );
    assert_eq!(
        unsafe { fmi2GetBoolean(fmu.c, bools.as_ptr(), 2, b.as_mut_ptr()) },
        fmi2Error
    );
    assert_eq!((i, b), ([-3; 2], [-3; 2]));
}

#[test]
fn initial_unknowns_in_initialisation_mode() {
    let fmu = Fmu::new("initial");
    assert_eq!(fmu.setup(0.0, None), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    let provisional = fmu.reals(&vr::OUTPUTS);
    let rated = fmu.real(vr::F_MESH_RATED);
    assert!(rated > 2.7e5 && rated < 2.8e5, "{rated}");
    assert_eq!(fmu.exit_init(), fmi2OK);
    assert_eq!(
        fmi_support::bits(&fmu.reals(&vr::OUTPUTS)),
        fmi_support::bits(&provisional)
    );
}

#[test]
fn reset_restores_start_values() {
    let fmu = Fmu::new("reset");
    assert_eq!(fmu.set_real(vr::K_SP, 2.0e9), fmi2OK);
    fmu.start(0.0, None);
    assert_eq!(fmu.reset(), fmi2OK);
    assert_eq!(fmu.enter_init(), fmi2OK);
    assert_eq!(fmu.real(vr::K_SP), 1.21e9);
}

#[test]
fn status_inquiries() {
    let fmu = Fmu::new("status");
    fmu.start(0.5, None);
    let mut s = fmi2OK;
    assert_eq!(
        unsafe { fmi2GetStatus(fmu.c, fmi2DoStepStatus, &mut s) },
        fmi2Discard
    );
    assert_eq!(fmu.last_successful_time(), 0.5);
    let mut b = 1;
    assert_eq!(
        unsafe { fmi2GetBooleanStatus(fmu.c, fmi2Terminated, &mut b) },
        fmi2OK
    );
    assert_eq!(b, fmi2False);
    let mut i = 0;
    assert_eq!(
        unsafe { fmi2GetIntegerStatus(fmu.c, fmi2DoStepStatus, &mut i) },
        fmi2Discard
    );
    let mut text: fmi2String = ptr::null();
    assert_eq!(
        unsafe { fmi2GetStringStatus(fmu.c, fmi2PendingStatus, &mut text) },
        fmi2Discard
    );
    // fmi2Discard does not change the state.
    assert_eq!(unsafe { fmi2Terminate(fmu.c) }, fmi2OK);
    assert_eq!(
        unsafe { fmi2GetStatus(fmu.c, fmi2DoStepStatus, &mut s) },
        fmi2Discard
    );
}

#[test]
fn unsupported_derivatives_are_errors() {
    let fmu = Fmu::new("derivatives");
    fmu.start(0.0, None);
    let (mut dv, known) = (0.0, 1.0);
    let order = 1;
    unsafe {
        let s = fmi2GetDirectionalDerivative(fmu.c, &vr::T_C, 1, &vr::T_IN, 1, &known, &mut dv);
        assert_eq!(s, fmi2Error);
    }
    assert!(fmu.logged(&[
        "fmi2GetDirectionalDerivative",
        "providesDirectionalDerivative"
    ]));
    fmu.reset();
    unsafe {
        assert_eq!(
            fmi2SetRealInputDerivatives(fmu.c, &vr::T_IN, 1, &order, &known),
            fmi2Error
        );
    }
    assert!(fmu.logged(&["fmi2SetRealInputDerivatives", "canInterpolateInputs"]));
    fmu.reset();
    fmu.start(0.0, None);
    unsafe {
        assert_eq!(
            fmi2GetRealOutputDerivatives(fmu.c, &vr::T_C, 1, &order, &mut dv),
            fmi2Error
        );
    }
    assert!(fmu.logged(&["fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder"]));
}

#[test]
fn logging_categories() {
    // Logging on at instantiation: the call is logged with the build ID of the
    // sources (which keeps that ID in the FMU binary for the packaging check).
    let on = Fmu::try_new(Some("on"), fmi2CoSimulation, GUID, true);
    assert!(!on.c.is_null());
    let build = format!("build {}", planetary_gear::fmu::variables::BUILD_ID);
    assert!(on.logged(&["fmi2Instantiate(instanceName = \"on\"", &build]));
    let fmu = Fmu::new("logging");
    // Logging off: calls are not logged, errors are.
    assert_eq!(fmu.setup(0.0, None), fmi2OK);
    assert!(fmu.messages().is_empty());
    let calls = [c"logCalls".as_ptr()];
    assert_eq!(
        unsafe { fmi2SetDebugLogging(fmu.c, fmi2True, 1, calls.as_ptr()) },
        fmi2OK
    );
    assert_eq!(fmu.enter_init(), fmi2OK);
    let m = fmu.messages();
    assert!(
        m.iter()
            .any(|m| m.category == "logCalls" && m.text == "fmi2EnterInitializationMode()"),
        "{m:?}"
    );
    // Switched off again.
    assert_eq!(
        unsafe { fmi2SetDebugLogging(fmu.c, fmi2False, 1, calls.as_ptr()) },
        fmi2OK
    );
    fmu.clear_log();
    assert_eq!(fmu.exit_init(), fmi2OK);
    assert!(fmu.messages().is_empty());
    // Unknown category.
    let bad = [c"logEverything".as_ptr()];
    assert_eq!(
        unsafe { fmi2SetDebugLogging(fmu.c, fmi2True, 1, bad.as_ptr()) },
        fmi2Error
    );
    assert!(fmu.logged(&[
        "fmi2SetDebugLogging",
        "unknown log category \"logEverything\"",
        "logCalls"
    ]));
    // A message with a printf directive is passed through "%s" unchanged.
    fmu.reset();
    assert_eq!(fmu.set_real(12345, 1.0), fmi2Error);
    assert!(fmu
        .messages()
        .iter()
        .all(|m| !m.text.starts_with("unexpected format")));
}

#[test]
fn all_categories_with_empty_list() {
    let fmu = Fmu::try_new(Some("%s%n"), fmi2CoSimulation, GUID, true);
    assert!(!fmu.c.is_null());
    assert_eq!(fmu.setup(0.0, None), fmi2OK);
    assert!(fmu.logged(&["fmi2SetupExperiment(", "startTime = 0"]));
    assert_eq!(
        unsafe { fmi2SetDebugLogging(fmu.c, fmi2False, 0, ptr::null()) },
        fmi2OK
    );
    fmu.clear_log();
    assert_eq!(fmu.enter_init(), fmi2OK);
    assert!(fmu.messages().is_empty());
}

#[test]
fn status_categories_are_on_at_instantiation_and_can_be_switched_off() {
    // Logging off at instantiation: the status categories are on all the same (the
    // reason of a refused call reaches the user), and fmi2SetDebugLogging switches
    // them like any other (FMI 2.0.4 §2.1.5: the logger only for enabled categories).
    let fmu = Fmu::new("status");
    let warning = [c"logStatusWarning".as_ptr()];
    assert_eq!(
        unsafe { fmi2SetDebugLogging(fmu.c, fmi2False, 1, warning.as_ptr()) },
        fmi2OK
    );
    assert_eq!(fmu.setup_with_tolerance(0.0, 0.5), fmi2Warning);
    assert!(fmu.messages().is_empty(), "{:?}", fmu.messages());
    // Errors are still logged.
    assert_eq!(fmu.set_real(12345, 1.0), fmi2Error);
    assert!(fmu.logged(&["fmi2SetReal", "12345"]));
    // Everything off: the refusal is silent, its status unchanged.
    assert_eq!(
        unsafe { fmi2SetDebugLogging(fmu.c, fmi2False, 0, ptr::null()) },
        fmi2OK
    );
    fmu.clear_log();
    assert_eq!(fmu.set_real(12345, 1.0), fmi2Error);
    assert!(fmu.messages().is_empty(), "{:?}", fmu.messages());
    // And on again by name.
    let error = [c"logStatusError".as_ptr()];
    assert_eq!(
        unsafe { fmi2SetDebugLogging(fmu.c, fmi2True, 1, error.as_ptr()) },
        fmi2OK
    );
    assert_eq!(fmu.set_real(12345, 1.0), fmi2Error);
    let m = fmu.messages();
    assert_eq!(m.len(), 1, "{m:?}");
    assert_eq!(
        (m[0].status, m[0].category.as_str()),
        (fmi2Error, "logStatusError")
    );
}

#[test]
fn panic_inside_the_boundary_is_fatal() {
    let fmu = Fmu::new("panic");
    fmu.start(0.0, None);
    let status = unsafe {
        with_instance::<PlanetaryGear>(fmu.c, Call::DoStep, format_args!("test"), |_| {
            panic!("deliberate test panic")
        })
    };
    assert_eq!(status, fmi2Fatal);
    let m = fmu.messages();
    let fatal = m
        .iter()
        .find(|m| m.status == fmi2Fatal)
        .expect("fatal logged");
    assert_eq!(fatal.category, "logStatusFatal");
    assert!(fatal.text.contains("fmi2DoStep") && fatal.text.contains("deliberate test panic"));
    // Every later call is refused; the instance can still be released.
    assert_eq!(fmu.do_step(0.0, 1e-3), fmi2Error);
    assert!(fmu.logged(&["fmi2DoStep: illegal call sequence in state fatal"]));
    assert!(fmu.try_reals(&[vr::T_C]).is_err());
    assert_eq!(fmu.reset(), fmi2Error);
}

#[test]
fn log_categories_are_those_of_the_model_description() {
    use fmi2_export::logger::Category;
    let declared: Vec<&str> = planetary_gear::fmu::variables::LOG_CATEGORIES
        .iter()
        .map(|c| c.name)
        .collect();
    let ours: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
    assert_eq!(ours, declared);
}

#[test]
fn state_table_rows() {
    use fmi2_export::state_machine::State;
    for s in State::ALL {
        assert_eq!(
            Call::DoStep.is_allowed_in(s),
            s == State::StepComplete,
            "{s}"
        );
        assert_eq!(
            Call::CancelStep.is_allowed_in(s),
            s == State::StepInProgress,
            "{s}"
        );
        assert_eq!(
            Call::ExitInitializationMode.is_allowed_in(s),
            s == State::InitializationMode
        );
        assert_eq!(
            Call::SetupExperiment.is_allowed_in(s),
            s == State::Instantiated
        );
        assert_eq!(
            Call::GetReal.is_allowed_in(s),
            !matches!(
                s,
                State::Instantiated | State::StepInProgress | State::Fatal
            ),
            "{s}"
        );
        assert_eq!(
            Call::SetReal.is_allowed_in(s),
            matches!(
                s,
                State::Instantiated | State::InitializationMode | State::StepComplete
            )
        );
        assert_eq!(
            Call::Terminate.is_allowed_in(s),
            matches!(s, State::StepComplete | State::StepFailed)
        );
        assert_eq!(
            Call::SetFmuState.is_allowed_in(s),
            !matches!(s, State::StepInProgress | State::Fatal)
        );
        assert_eq!(State::from_code(s.code()), Some(s));
    }
    assert!(Call::FreeInstance.is_allowed_in(State::Fatal));
    assert!(!Call::Reset.is_allowed_in(State::Fatal));
}

/// The forces after ten 10 ms steps of an instance prepared by `prepare` (after
/// fmi2Instantiate, before initialisation), and the rtol it reads back.
fn forces_after(prepare: impl FnOnce(&Fmu)) -> (Vec<u64>, f64) {
    let fmu = Fmu::new("tolerance");
    prepare(&fmu);
    assert_eq!(fmu.enter_init(), fmi2OK);
    assert_eq!(fmu.exit_init(), fmi2OK, "{:?}", fmu.messages());
    fmu.steps(0.0, 0.01, 10);
    (
        fmi_support::bits(&fmu.reals(&vr::FORCES)),
        fmu.real(vr::RTOL),
    )
}

#[test]
fn the_experiment_tolerance_is_rtol_unless_the_host_sets_rtol() {
    // FMI 2.0 §2.1.6: with toleranceDefined the step size is controlled by the
    // tolerance. It is the adaptive solver's rtol, the same run as rtol set itself.
    let by_tolerance = forces_after(|f| assert_eq!(f.setup_with_tolerance(0.0, 1e-3), fmi2OK));
    let by_rtol = forces_after(|f| {
        assert_eq!(f.set_real(vr::RTOL, 1e-3), fmi2OK);
        assert_eq!(f.setup(0.0, None), fmi2OK);
    });
    let default = forces_after(|f| assert_eq!(f.setup(0.0, None), fmi2OK));
    assert_eq!(by_tolerance, by_rtol);
    assert_eq!(by_tolerance.1, 1e-3);
    assert_ne!(by_tolerance.0, default.0, "the tolerance changed nothing");
    assert_eq!(default.1, 1e-6);
    // The host's rtol wins, set before or after fmi2SetupExperiment.
    let rtol_first = forces_after(|f| {
        assert_eq!(f.set_real(vr::RTOL, 1e-3), fmi2OK);
        assert_eq!(f.setup_with_tolerance(0.0, 1e-8), fmi2OK);
    });
    let rtol_after = forces_after(|f| {
        assert_eq!(f.setup_with_tolerance(0.0, 1e-8), fmi2OK);
        assert_eq!(f.set_real(vr::RTOL, 1e-3), fmi2OK);
    });
    assert_eq!(rtol_first, by_rtol);
    assert_eq!(rtol_after, by_rtol);
}

#[test]
fn a_tolerance_rtol_cannot_take_is_a_warning_naming_what_is_used() {
    for (tolerance, message, used) in [
        (
            0.5,
            "fmi2SetupExperiment: tolerance = 0.5 is outside rtol's range [1e-12, 0.01]: \
             rtol = 0.01 is used",
            0.01,
        ),
        (
            1e-15,
            "fmi2SetupExperiment: tolerance = 1e-15 is outside rtol's range [1e-12, 0.01]: \
             rtol = 1e-12 is used",
            1e-12,
        ),
        (
            0.0,
            "fmi2SetupExperiment: tolerance = 0 is not a finite positive number (rtol's \
             range [1e-12, 0.01]): ignored, rtol = 1e-6 is used",
            1e-6,
        ),
        (
            f64::INFINITY,
            "fmi2SetupExperiment: tolerance = inf is not a finite positive number (rtol's \
             range [1e-12, 0.01]): ignored, rtol = 1e-6 is used",
            1e-6,
        ),
        (
            f64::NAN,
            "fmi2SetupExperiment: tolerance = NaN is not a finite positive number (rtol's \
             range [1e-12, 0.01]): ignored, rtol = 1e-6 is used",
            1e-6,
        ),
    ] {
        let fmu = Fmu::new("tolerance");
        assert_eq!(fmu.setup_with_tolerance(0.0, tolerance), fmi2Warning);
        let logged = fmu.messages();
        assert_eq!(logged.len(), 1, "{logged:?}");
        assert_eq!(logged[0].text, message);
        assert_eq!(logged[0].status, fmi2Warning);
        assert_eq!(logged[0].category, "logStatusWarning");
        // The times are taken all the same: the experiment starts.
        assert_eq!(fmu.enter_init(), fmi2OK);
        assert_eq!(fmu.exit_init(), fmi2OK);
        assert_eq!(fmu.real(vr::RTOL), used);
        assert_eq!(fmu.do_step(0.0, 0.01), fmi2OK);
    }
}
