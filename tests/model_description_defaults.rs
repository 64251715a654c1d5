//! The generated variable table against the core: XML start values equal the Rust
//! defaults, every variable is mapped exactly once, and set/get refuse what FMI 2.0
//! forbids.

use planetary_gear::fmu::variables::{
    allowed, declared_range, lookup, vr, Causality, Phase, Start, ValueStore, VariableErrorKind,
    VariableInfo, VariableType, Variables, ENUMERATIONS, GUID, LOG_CATEGORIES, MODEL_DESCRIPTION,
    MODEL_IDENTIFIER, VARIABLES,
};
use planetary_gear::load::LoadInputs;
use planetary_gear::model::{Derived, GearModel, LoadSource, Outputs, Params};
use planetary_gear::simulation::{SolverKind, SolverSettings};

const PHASES: [Phase; 3] = [Phase::Instantiated, Phase::Initialization, Phase::Running];

fn rust_defaults() -> Variables {
    Variables {
        params: Params::default(),
        settings: SolverSettings::default(),
        inputs: LoadInputs::default(),
        rtol_given: false,
    }
}

fn by_name(name: &str) -> &'static VariableInfo {
    VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
}

/// Every variable's value as `f64` (Integers widened), outputs and derived given.
fn snapshot(vars: &Variables, outputs: &Outputs, derived: &Derived) -> Vec<f64> {
    VARIABLES
        .iter()
        .map(|v| match v.var_type {
            VariableType::Real => vars
                .get_real_with(v.value_reference, Some(outputs), Some(derived))
                .unwrap_or_else(|e| panic!("{e}")),
            VariableType::Integer | VariableType::Enumeration => {
                vars.get_integer(v.value_reference)
                    .unwrap_or_else(|e| panic!("{e}")) as f64
            }
            other => panic!("unexpected {other:?} variable {}", v.name),
        })
        .collect()
}

#[test]
fn every_start_value_equals_the_rust_default() {
    let defaults = rust_defaults();
    let mut checked = 0;
    for v in VARIABLES {
        let Some(start) = v.start else {
            assert!(
                matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter
                ),
                "{} has no start value",
                v.name
            );
            continue;
        };
        match start {
            Start::Real(x) => {
                let rust = defaults
                    .get_real_with(v.value_reference, None, None)
                    .unwrap_or_else(|e| panic!("{e}"));
                assert_eq!(rust, x, "start of {} differs from the Rust default", v.name);
            }
            Start::Integer(x) => {
                let rust = defaults
                    .get_integer(v.value_reference)
                    .unwrap_or_else(|e| panic!("{e}"));
                assert_eq!(rust, x, "start of {} differs from the Rust default", v.name);
            }
            other => panic!("unexpected start {other:?} of {}", v.name),
        }
        checked += 1;
    }
    assert_eq!(checked, 47 + 6, "every parameter and input has a start");
    assert_eq!(Variables::default(), defaults);
}

#[test]
fn codes_match_the_core_enums() {
    let load = by_name("load_source");
    let codes: Vec<_> = load.codes.iter().map(|c| (c.name, c.value)).collect();
    let rust: Vec<_> = LoadSource::ALL
        .iter()
        .map(|s| (s.name(), *s as i32))
        .collect();
    assert_eq!(codes, rust);
    for code in load.codes {
        assert!(code.description.is_some(), "{}", code.name);
        assert!(
            load.description
                .contains(&format!("{} = {}", code.value, code.name)),
            "{}",
            code.name
        );
    }
    let solver = by_name("solver");
    for code in solver.codes {
        let kind = SolverKind::from_value(code.value).unwrap();
        assert_eq!(kind as i32, code.value);
    }
    assert_eq!(solver.codes.len(), 3);
    // Coded parameters are plain Integers with their codes as the declared range:
    // hosts that ignore Enumerations (OSP libcosim) can set them.
    for v in [load, solver] {
        assert_eq!(v.var_type, VariableType::Integer);
        assert_eq!(v.min, Some(Start::Integer(1)));
        assert_eq!(v.max, Some(Start::Integer(v.codes.len() as i32)));
    }
    assert!(ENUMERATIONS.is_empty());
    assert!(VARIABLES
        .iter()
        .all(|v| v.var_type != VariableType::Enumeration));
}

#[test]
fn every_parameter_declares_a_range_that_holds_its_start() {
    let mut ranged = 0;
    for v in VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let (Some(lo), Some(hi)) = declared_range(v) else {
            panic!("{} declares no range", v.name);
        };
        let start = match v.start {
            Some(Start::Real(x)) => x,
            Some(Start::Integer(x)) => f64::from(x),
            other => panic!("{}: start {other:?}", v.name),
        };
        assert!(
            lo <= start && start <= hi,
            "{}: {start} outside [{lo}, {hi}]",
            v.name
        );
        ranged += 1;
    }
    assert_eq!(ranged, 47);
}

/// A value just outside each declared bound is refused at once by the set, with
/// the parameter's name, the value and the range, and leaves the variables as they
/// were; the bounds themselves are accepted.
#[test]
fn values_outside_the_declared_range_are_refused_when_set() {
    for v in VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let (Some(lo), Some(hi)) = declared_range(v) else {
            unreachable!()
        };
        let r = v.value_reference;
        let mut vars = Variables::default();
        let before = vars.clone();
        match v.var_type {
            VariableType::Real => {
                let step = |x: f64| x.abs().max(1e-300) * 1e-9;
                for bad in [lo - step(lo), hi + step(hi)] {
                    let err = vars.set_real(r, bad, Phase::Instantiated).unwrap_err();
                    assert_eq!(err.kind, VariableErrorKind::OutOfRange { value: bad });
                    let message = err.to_string();
                    assert!(
                        message.contains(v.name) && message.contains("range ["),
                        "{message}"
                    );
                    assert_eq!(vars, before, "{}", v.name);
                }
                for good in [lo, hi] {
                    vars.set_real(r, good, Phase::Instantiated).unwrap();
                }
            }
            VariableType::Integer => {
                // Checked: a bound at the end of i32 (`seed`) has no value beyond it.
                let beyond = [(lo as i32).checked_sub(1), (hi as i32).checked_add(1)];
                for bad in beyond.into_iter().flatten() {
                    if f64::from(bad) < lo || f64::from(bad) > hi {
                        let err = vars.set_integer(r, bad, Phase::Instantiated).unwrap_err();
                        assert!(
                            matches!(err.kind, VariableErrorKind::OutOfRange { .. }),
                            "{}",
                            v.name
                        );
                        assert!(err.to_string().contains(v.name), "{err}");
                        assert_eq!(vars, before, "{}", v.name);
                    }
                }
                for good in [lo as i32, hi as i32] {
                    vars.set_integer(r, good, Phase::Instantiated).unwrap();
                }
            }
            other => panic!("{}: {other:?}", v.name),
        }
    }
    let message = allowed(VARIABLES.iter().find(|v| v.name == "load_source").unwrap());
    assert!(message.contains("6 (cyclic)"), "{message}");
}

#[test]
fn value_references_are_unique_across_types_and_named_after_the_xml() {
    for (i, a) in VARIABLES.iter().enumerate() {
        assert_eq!(a.index, i + 1);
        for b in &VARIABLES[..i] {
            assert_ne!(
                a.value_reference, b.value_reference,
                "{} {}",
                a.name, b.name
            );
        }
    }
    assert_eq!(by_name("k_sp").value_reference, vr::real::K_SP);
    assert_eq!(by_name("J_s").value_reference, vr::real::J_S);
    assert_eq!(by_name("R").value_reference, vr::real::R);
    assert_eq!(by_name("Cp").value_reference, vr::real::CP);
    assert_eq!(by_name("z_r").value_reference, vr::integer::Z_R);
    assert_eq!(by_name("seed").value_reference, vr::integer::SEED);
    assert_eq!(
        by_name("load_source").value_reference,
        vr::integer::LOAD_SOURCE
    );
    assert_eq!(by_name("F_sp2").value_reference, vr::real::F_SP2);
    assert_eq!(by_name("I_c").value_reference, vr::real::I_C);
}

/// Every settable variable round-trips and changes nothing else: the mapping sends
/// each value reference to its own field.
#[test]
fn every_parameter_and_input_round_trips_alone() {
    let outputs = Outputs::default();
    let derived = Derived::new(&Params::default()).unwrap();
    let mut settable = 0;
    for v in VARIABLES {
        if !matches!(v.causality, Causality::Parameter | Causality::Input) {
            continue;
        }
        settable += 1;
        let mut vars = Variables::default();
        let before = snapshot(&vars, &outputs, &derived);
        let r = v.value_reference;
        let (lo, hi) = declared_range(v);
        let (lo, hi) = (lo.unwrap_or(f64::MIN), hi.unwrap_or(f64::MAX));
        let changed = match v.var_type {
            VariableType::Real => {
                let old = vars.get_real_with(r, None, None).unwrap();
                // Another value inside the declared range.
                let new = if old < hi {
                    old + (hi.min(old.abs() * 2.0 + 1.0) - old) / 2.0
                } else {
                    (old + lo) / 2.0
                };
                assert!(new != old && (lo..=hi).contains(&new), "{}", v.name);
                vars.set_real(r, new, Phase::Initialization).unwrap();
                assert_eq!(
                    vars.get_real_with(r, None, None).unwrap(),
                    new,
                    "{}",
                    v.name
                );
                new
            }
            VariableType::Integer => {
                let old = vars.get_integer(r).unwrap();
                let new = if f64::from(old) < hi {
                    old + 1
                } else {
                    old - 1
                };
                vars.set_integer(r, new, Phase::Instantiated).unwrap();
                assert_eq!(vars.get_integer(r).unwrap(), new, "{}", v.name);
                new as f64
            }
            other => panic!("unexpected {other:?}"),
        };
        let after = snapshot(&vars, &outputs, &derived);
        for (k, w) in VARIABLES.iter().enumerate() {
            if w.value_reference == r {
                assert_eq!(after[k], changed, "{}", w.name);
            } else {
                assert_eq!(after[k], before[k], "setting {} changed {}", v.name, w.name);
            }
        }
    }
    assert_eq!(settable, 53);
}

/// The Rust fields the test expects for each output and calculated parameter,
/// written independently of the mapping under test.
#[test]
fn outputs_and_calculated_parameters_read_their_own_fields() {
    let mut o = Outputs::default();
    let mut next = 1.0;
    let mut fill = |x: &mut f64| {
        *x = next;
        next += 1.0;
    };
    o.x_sp.iter_mut().for_each(&mut fill);
    o.x_rp.iter_mut().for_each(&mut fill);
    o.f_sp.iter_mut().for_each(&mut fill);
    o.f_rp.iter_mut().for_each(&mut fill);
    for x in [
        &mut o.t_c,
        &mut o.t_s,
        &mut o.omega_c,
        &mut o.omega_s,
        &mut o.v,
        &mut o.f_mesh,
        &mut o.k_sp1,
        &mut o.k_rp1,
        &mut o.k_gamma_sp,
        &mut o.k_gamma_rp,
    ] {
        fill(x);
    }
    let d = Derived::new(&Params::default()).unwrap();
    let expected: Vec<(&str, f64)> = vec![
        ("x_sp1", o.x_sp[0]),
        ("x_sp2", o.x_sp[1]),
        ("x_sp3", o.x_sp[2]),
        ("x_rp1", o.x_rp[0]),
        ("x_rp2", o.x_rp[1]),
        ("x_rp3", o.x_rp[2]),
        ("F_sp1", o.f_sp[0]),
        ("F_sp2", o.f_sp[1]),
        ("F_sp3", o.f_sp[2]),
        ("F_rp1", o.f_rp[0]),
        ("F_rp2", o.f_rp[1]),
        ("F_rp3", o.f_rp[2]),
        ("T_c", o.t_c),
        ("T_s", o.t_s),
        ("omega_c", o.omega_c),
        ("omega_s", o.omega_s),
        ("v", o.v),
        ("f_mesh", o.f_mesh),
        ("k_sp1", o.k_sp1),
        ("k_rp1", o.k_rp1),
        ("K_gamma_sp", o.k_gamma_sp),
        ("K_gamma_rp", o.k_gamma_rp),
        ("omega_gen", o.omega_gen),
        ("eps_sp", d.eps_sp),
        ("eps_rp", d.eps_rp),
        ("ratio", d.ratio),
        ("T_rated", d.t_rated),
        ("v_rated", d.v_rated),
        ("omega_n", d.omega_n),
        ("F_mesh_rated", d.rated_mesh_force),
        ("c_sp", d.c_sp),
        ("c_rp", d.c_rp),
        ("I_c", d.i_c),
    ];
    let computed = VARIABLES
        .iter()
        .filter(|v| {
            matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            )
        })
        .count();
    assert_eq!(computed, expected.len());
    let vars = Variables::default();
    for (name, value) in expected {
        let v = by_name(name);
        let got = vars
            .get_real_with(v.value_reference, Some(&o), Some(&d))
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(got, value, "{name}");
    }
    // The spec's derived values arrive under their FMU names.
    let get = |name: &str| {
        vars.get_real_with(by_name(name).value_reference, None, Some(&d))
            .unwrap()
    };
    assert!((get("eps_sp") - 1.639).abs() < 5e-4);
    assert!((get("ratio") - 5.714).abs() < 5e-4);
    assert!((get("F_mesh_rated") - 275.9e3).abs() < 100.0);
}

#[test]
fn outputs_come_from_the_model() {
    let vars = Variables::default();
    let model = GearModel::new(vars.params.clone(), vars.inputs).unwrap();
    let outputs = model.outputs(0.0, &model.initial_state(0.0));
    let derived = model.derived();
    let get = |r| {
        vars.get_real_with(r, Some(&outputs), Some(derived))
            .unwrap()
    };
    assert_eq!(get(vr::real::T_C), outputs.t_c);
    assert_eq!(get(vr::real::F_SP1), outputs.f_sp[0]);
    assert_eq!(get(vr::real::RATIO), derived.ratio);
    assert_eq!(get(vr::real::V), outputs.v);
}

#[test]
fn outputs_and_calculated_parameters_are_never_settable() {
    let mut vars = Variables::default();
    for v in VARIABLES.iter().filter(|v| {
        matches!(
            v.causality,
            Causality::Output | Causality::CalculatedParameter
        )
    }) {
        for phase in PHASES {
            let err = vars.set_real(v.value_reference, 1.0, phase).unwrap_err();
            assert_eq!(err.kind, VariableErrorKind::NotSettable { phase });
            assert_eq!(err.name(), Some(v.name));
            assert!(err.to_string().contains(v.name), "{err}");
        }
    }
    assert_eq!(vars, Variables::default());
}

#[test]
fn non_finite_reals_are_refused() {
    let mut vars = Variables::default();
    for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for r in [vr::real::K_SP, vr::real::T_IN] {
            let err = vars.set_real(r, value, Phase::Initialization).unwrap_err();
            assert!(
                matches!(err.kind, VariableErrorKind::NotFinite { .. }),
                "{err}"
            );
            assert!(err.to_string().contains("non-finite"), "{err}");
        }
    }
    assert_eq!(vars, Variables::default());
}

#[test]
fn fixed_parameters_are_refused_while_running_but_inputs_are_not() {
    let mut vars = Variables::default();
    for phase in [Phase::Instantiated, Phase::Initialization] {
        vars.set_real(vr::real::ZETA, 0.04, phase).unwrap();
        vars.set_integer(vr::integer::SEED, 7, phase).unwrap();
        vars.set_integer(vr::integer::LOAD_SOURCE, 6, phase)
            .unwrap();
    }
    let err = vars
        .set_real(vr::real::ZETA, 0.03, Phase::Running)
        .unwrap_err();
    assert_eq!(
        err.kind,
        VariableErrorKind::NotSettable {
            phase: Phase::Running
        }
    );
    let message = err.to_string();
    assert!(
        message.contains("zeta") && message.contains("fixed"),
        "{message}"
    );
    assert!(vars
        .set_integer(vr::integer::SEED, 8, Phase::Running)
        .is_err());
    // Setting a fixed parameter again to the value it has is a no-op, not an error
    // (hosts such as the FMU Compliance Checker resend start values before each step).
    let before = vars.clone();
    vars.set_integer(vr::integer::SEED, 7, Phase::Running)
        .unwrap();
    vars.set_real(vr::real::ZETA, 0.04, Phase::Running).unwrap();
    vars.set_integer(vr::integer::LOAD_SOURCE, 6, Phase::Running)
        .unwrap();
    assert_eq!(vars, before);
    assert!(vars
        .set_real(vr::real::ZETA, 0.04 + 1e-17 + 1e-15, Phase::Running)
        .is_err());
    assert!(vars
        .set_integer(vr::integer::SOLVER, 2, Phase::Running)
        .is_err());
    assert_eq!(vars.params.zeta, 0.04);
    assert_eq!(vars.params.seed, 7);
    assert_eq!(vars.params.load_source, LoadSource::Cyclic);

    for phase in PHASES {
        vars.set_real(vr::real::T_IN, 5e5, phase).unwrap();
        vars.set_real(vr::real::V_WIND, 9.0, phase).unwrap();
    }
    assert_eq!(vars.inputs.t_in, 5e5);
    assert_eq!(vars.inputs.v_wind, 9.0);
}

#[test]
fn coded_values_must_be_codes() {
    let mut vars = Variables::default();
    for bad in [0, 9, -1] {
        let err = vars
            .set_integer(vr::integer::LOAD_SOURCE, bad, Phase::Initialization)
            .unwrap_err();
        assert_eq!(
            err.kind,
            VariableErrorKind::OutOfRange {
                value: f64::from(bad)
            }
        );
        let message = err.to_string();
        assert!(
            message.contains("load_source") && message.contains("1 (weibull_wind)"),
            "{message}"
        );
    }
    let err = vars
        .set_integer(vr::integer::SOLVER, 4, Phase::Instantiated)
        .unwrap_err();
    assert_eq!(err.kind, VariableErrorKind::OutOfRange { value: 4.0 });
    vars.set_integer(vr::integer::SOLVER, 2, Phase::Instantiated)
        .unwrap();
    assert_eq!(vars.settings.kind, SolverKind::Rk4);
    vars.set_integer(vr::integer::SOLVER, 3, Phase::Instantiated)
        .unwrap();
    assert_eq!(vars.settings.kind, SolverKind::Rk4Guarded);
}

#[test]
fn unknown_and_mistyped_value_references_are_refused() {
    let mut vars = Variables::default();
    let err = vars.get_real_with(9999, None, None).unwrap_err();
    assert_eq!(err.kind, VariableErrorKind::UnknownValueReference);
    assert_eq!(err.name(), None);
    assert!(err.to_string().contains("9999"), "{err}");

    let err = vars.get_integer(vr::real::K_SP).unwrap_err();
    assert_eq!(
        err.kind,
        VariableErrorKind::WrongType {
            declared: VariableType::Real
        }
    );
    assert!(err.to_string().contains("k_sp"), "{err}");

    let err = vars
        .set_real(vr::integer::Z_S, 21.0, Phase::Instantiated)
        .unwrap_err();
    assert!(matches!(err.kind, VariableErrorKind::WrongType { .. }));

    assert!(vars.get_boolean(vr::integer::SEED).is_err());
    assert!(vars.set_boolean(0, true, Phase::Instantiated).is_err());
    assert!(vars.get_string(0).is_err());
    let err = vars.set_string(77, "x", Phase::Instantiated).unwrap_err();
    assert_eq!(err.kind, VariableErrorKind::UnknownValueReference);
    assert_eq!(
        lookup(VariableType::Integer, vr::integer::SOLVER)
            .unwrap()
            .name,
        "solver"
    );
}

#[test]
fn outputs_before_the_model_exists_are_not_available() {
    let vars = Variables::default();
    let err = vars.get_real_with(vr::real::X_SP1, None, None).unwrap_err();
    assert_eq!(err.kind, VariableErrorKind::NotAvailable);
    let err = vars
        .get_real_with(vr::real::OMEGA_N, None, None)
        .unwrap_err();
    assert_eq!(err.kind, VariableErrorKind::NotAvailable);
    assert!(err.to_string().contains("omega_n"), "{err}");
}

#[test]
fn the_packaged_description_carries_the_guid() {
    assert_eq!(MODEL_IDENTIFIER, "PlanetaryGear");
    assert!(MODEL_DESCRIPTION.contains(&format!("guid=\"{GUID}\"")));
    assert!(!MODEL_DESCRIPTION.contains("@GUID@"));
    assert!(GUID.starts_with('{') && GUID.ends_with('}') && GUID.len() == 38);
    let names: Vec<_> = LOG_CATEGORIES.iter().map(|c| c.name).collect();
    assert!(names.contains(&"logCalls") && names.contains(&"logEvents"));
}
