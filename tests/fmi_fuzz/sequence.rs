//! One random call sequence on one instance, with the invariants checked after
//! every call (see `main.rs`).
//!
//! Before and after each call the instance's digest is taken: its FMU state,
//! serialized (fmi2GetFMUstate, fmi2SerializedFMUstateSize, fmi2SerializeFMUstate,
//! fmi2FreeFMUstate). The checks:
//! - the status is one the oracle allows (a call outside the state table: fmi2Error);
//! - a refused call (fmi2Error, or fmi2Discard of a status inquiry) leaves the
//!   digest unchanged, and so does an accepted call that only reads; the one
//!   exception is a failed fmi2DoStep, which may change only the state (to error);
//! - the state in the digest is the one the oracle expects;
//! - every refusal is logged with its status;
//! - fmi2GetReal with fmi2OK gives finite values, and after an accepted step every
//!   output can be read;
//! - fmi2DoStep with fmi2Discard stops at a last successful time in [t, t + h);
//! - replays: from a saved FMU state, the same steps with the same inputs give
//!   bit-identical outputs and digests after fmi2SetFMUstate, after serialization
//!   and deserialization, and in a second instance.

use std::ffi::{c_char, CString};
use std::ptr;

use fmi_sys::fmi2::*;
use planetary_gear::fmu::variables::{vr, Causality, VariableType, GUID, VARIABLES};
use planetary_gear::model::ranges;
use rand::seq::IndexedRandom;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::host::{counting_logger, Api, LogCounts};
use crate::oracle::{budget_of, reseal, set_budget, state_of, times_of, with_state, F, S};
use crate::values;
use crate::watchdog::{self, Stats};

const OK: fmi2Status = fmi2Status_fmi2OK;
const WARNING: fmi2Status = fmi2Status_fmi2Warning;
const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
const ERROR: fmi2Status = fmi2Status_fmi2Error;
const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

/// An instance with its logger.
struct Slave {
    c: fmi2Component,
    log: Box<LogCounts>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

/// One sequence in progress.
pub struct Sequence<'a> {
    api: &'a Api,
    rng: ChaCha8Rng,
    pub stats: &'a mut Stats,
    seed: u64,
    /// The largest step budget drawn.
    cap: i32,
    slave: Slave,
    /// The state the oracle expects.
    state: S,
    /// FMU states the host owns.
    saved: Vec<fmi2FMUstate>,
    /// Serialized states seen (to deserialize, possibly mutated).
    blobs: Vec<Vec<u8>>,
    guid: CString,
    /// Whether the call being made may return fmi2Warning (fmi2SetupExperiment with a
    /// tolerance `rtol` cannot take).
    warning_allowed: bool,
    /// Whether the status categories `logStatusError`, `logStatusWarning` and
    /// `logStatusDiscard` are on (all are at instantiation, whatever `loggingOn`;
    /// fmi2SetDebugLogging switches them, fmi2Reset does not): a refusal must be
    /// logged only under a category that is on.
    error_logged: bool,
    warning_logged: bool,
    discard_logged: bool,
}

fn instantiate(api: &Api, guid: &CString, logging: bool) -> Slave {
    let log = Box::<LogCounts>::default();
    let callbacks = Box::new(fmi2CallbackFunctions {
        logger: counting_logger(),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: &*log as *const LogCounts as *mut _,
    });
    // SAFETY: valid strings and callbacks that outlive the instance.
    let c = unsafe {
        (api.instantiate)(
            c"fuzz".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            c"file:///nowhere".as_ptr(),
            &*callbacks,
            fmi2False as i32,
            logging as i32,
        )
    };
    assert!(!c.is_null(), "fmi2Instantiate refused valid arguments");
    Slave {
        c,
        log,
        _callbacks: callbacks,
    }
}

/// The serialized FMU state of `c` (`None` in the state fatal, where nothing is
/// allowed).
fn digest(api: &Api, c: fmi2Component) -> Option<Vec<u8>> {
    let mut state: fmi2FMUstate = ptr::null_mut();
    // SAFETY: `c` is live; the pointers are valid for the calls.
    unsafe {
        if (api.get_fmu_state)(c, &mut state) != OK {
            return None;
        }
        let mut size = 0;
        assert_eq!((api.serialized_size)(c, state, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            (api.serialize)(c, state, bytes.as_mut_ptr().cast(), size),
            OK
        );
        assert_eq!((api.free_fmu_state)(c, &mut state), OK);
        Some(bytes)
    }
}

/// The value references of all outputs.
fn outputs() -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.value_reference)
        .collect()
}

/// A replay step: inputs (T_in, omega_in, v_wind, T_gen) and step size.
type ReplayStep = ([f64; 4], f64);

/// What a replay run observed: statuses, output bits and the final digest.
type Observed = (Vec<fmi2Status>, Vec<Vec<u64>>, Option<Vec<u8>>);

impl<'a> Sequence<'a> {
    pub fn new(api: &'a Api, stats: &'a mut Stats, seed: u64, cap: i32) -> Sequence<'a> {
        use rand::SeedableRng;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let guid = CString::new(GUID).unwrap();
        let slave = instantiate(api, &guid, rng.random_bool(0.2));
        Sequence {
            api,
            rng,
            stats,
            seed,
            cap,
            slave,
            state: S::Instantiated,
            saved: Vec::new(),
            blobs: Vec::new(),
            guid,
            warning_allowed: false,
            error_logged: true,
            warning_logged: true,
            discard_logged: true,
        }
    }

    fn violation(&mut self, what: String) {
        self.stats.violation(self.seed, what);
    }

    /// Runs `call` as the function `f` and checks the invariants; returns the status.
    fn call(&mut self, f: F, call: impl FnOnce(fmi2Component) -> fmi2Status) -> fmi2Status {
        let c = self.slave.c;
        let before = digest(self.api, c);
        let logged = |log: &LogCounts, s| log.count(s);
        let errors_before = logged(&self.slave.log, ERROR) + logged(&self.slave.log, DISCARD);
        let warnings_before = logged(&self.slave.log, WARNING);
        let allowed = f.allowed_in(self.state);
        let status = watchdog::timed(self.seed, f, || call(c));
        self.stats.count(f, status);
        if crate::host::trace() {
            eprintln!("{f:?} in {:?} -> {status}", self.state);
        }
        let after = if status == FATAL {
            None
        } else {
            digest(self.api, c)
        };
        let errors_after = logged(&self.slave.log, ERROR) + logged(&self.slave.log, DISCARD);
        let refused = status == ERROR || (status == DISCARD && f != F::DoStep);
        if status == FATAL {
            self.stats.fatal += 1;
            self.violation(format!(
                "{f:?} returned fmi2Fatal in state {:?}",
                self.state
            ));
            self.state = S::Fatal;
            return status;
        }
        if (status == WARNING && !self.warning_allowed) || status > FATAL {
            self.violation(format!("{f:?} returned status {status}"));
        }
        if status == WARNING
            && self.warning_logged
            && logged(&self.slave.log, WARNING) == warnings_before
        {
            self.violation(format!("{f:?} returned fmi2Warning without logging why"));
        }
        if !allowed && status != ERROR {
            self.violation(format!(
                "{f:?} is not allowed in {:?} but returned {status}",
                self.state
            ));
        }
        if status == DISCARD && !(f == F::DoStep || f.is_status_inquiry()) {
            self.violation(format!("{f:?} returned fmi2Discard"));
        }
        if refused || status == DISCARD {
            self.stats.refusals += 1;
            let category_on = if status == ERROR {
                self.error_logged
            } else {
                self.discard_logged
            };
            if category_on && errors_after == errors_before {
                self.violation(format!("{f:?} returned {status} without logging why"));
            }
        }
        let failed_step = f == F::DoStep && status == ERROR && allowed && {
            let failed = before.as_deref().map(|b| with_state(b, 7));
            after.is_some() && after == failed && before != after
        };
        if failed_step {
            self.stats.failed_steps += 1;
            self.state = S::Error;
        } else if (refused || (status == OK && f.reads_only())) && before != after {
            if refused {
                self.stats.non_atomic += 1;
            }
            self.violation(format!(
                "{f:?} returned {status} in {:?} but changed the instance",
                self.state
            ));
        }
        if let Some(actual) = after.as_deref().and_then(state_of) {
            if status == OK {
                self.state = match f {
                    F::EnterInitializationMode => S::Initialization,
                    F::ExitInitializationMode | F::DoStep => S::StepComplete,
                    F::Terminate => S::Terminated,
                    F::Reset => S::Instantiated,
                    // The state of the FMU state set, which the digest shows.
                    F::SetFmuState => actual,
                    _ => self.state,
                };
            } else if f == F::DoStep && status == DISCARD {
                self.state = S::StepFailed;
            }
            if actual != self.state {
                self.violation(format!(
                    "after {f:?} returned {status}: state {actual:?}, expected {:?}",
                    self.state
                ));
                self.state = actual;
            }
        }
        status
    }

    fn time(&self) -> f64 {
        digest(self.api, self.slave.c)
            .as_deref()
            .and_then(times_of)
            .map_or(0.0, |t| t.0)
    }

    /// Runs the sequence: `calls` random calls, then the instance is freed.
    pub fn run(mut self, calls: usize) {
        if self.rng.random_bool(0.05) {
            self.bad_instantiations();
        }
        // Most sequences set a step budget first; the others run with the default.
        if self.rng.random_bool(0.95) {
            let b = values::budget(&mut self.rng, self.cap).clamp(1, self.cap);
            if self.set_integers(&[(vr::integer::MAX_STEPS_PER_CALL, b)]) == OK {
                let recorded = digest(self.api, self.slave.c).and_then(|d| budget_of(&d));
                if recorded != Some(b) {
                    self.violation(format!(
                        "max_steps_per_call {b} set, the FMU state records {recorded:?}"
                    ));
                }
            }
        }
        for _ in 0..calls {
            self.random_call();
            if self.state == S::Fatal {
                break;
            }
        }
        self.finish();
    }

    fn finish(mut self) {
        let c = self.slave.c;
        if self.state != S::Fatal {
            for mut s in std::mem::take(&mut self.saved) {
                // SAFETY: `s` is a live state of this FMU.
                let status = unsafe { (self.api.free_fmu_state)(c, &mut s) };
                if status != OK {
                    self.violation(format!("fmi2FreeFMUstate returned {status}"));
                }
            }
        }
        // SAFETY: `c` is live and released once.
        unsafe { (self.api.free_instance)(c) };
        self.stats.sequences += 1;
    }

    /// fmi2Instantiate with arguments that are not for this FMU must return null.
    fn bad_instantiations(&mut self) {
        let wrong_guid = c"{00000000-0000-0000-0000-000000000000}";
        let cases: [(*const c_char, fmi2Type, *const c_char); 4] = [
            (ptr::null(), fmi2Type_fmi2CoSimulation, self.guid.as_ptr()),
            (
                c"x".as_ptr(),
                fmi2Type_fmi2ModelExchange,
                self.guid.as_ptr(),
            ),
            (
                c"x".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                wrong_guid.as_ptr(),
            ),
            (c"x".as_ptr(), fmi2Type_fmi2CoSimulation, ptr::null()),
        ];
        for (name, kind, guid) in cases {
            // SAFETY: null or valid strings; null callbacks.
            let c =
                unsafe { (self.api.instantiate)(name, kind, guid, ptr::null(), ptr::null(), 0, 0) };
            if !c.is_null() {
                self.violation("fmi2Instantiate accepted invalid arguments".into());
                unsafe { (self.api.free_instance)(c) };
            }
        }
    }

    fn random_call(&mut self) {
        let r = self.rng.random_range(0..100);
        match r {
            0..=9 => self.set_reals_random(),
            10..=14 => self.set_integers_random(),
            15 => self.set_boolean_or_string(),
            16..=21 => self.get_random(),
            22..=24 => self.setup_experiment(),
            25..=28 => {
                self.call(F::EnterInitializationMode, |c| unsafe {
                    (self.api.enter_initialization_mode)(c)
                });
            }
            29..=33 => {
                self.call(F::ExitInitializationMode, |c| unsafe {
                    (self.api.exit_initialization_mode)(c)
                });
            }
            34..=51 => self.do_step(),
            52 => {
                self.call(F::Terminate, |c| unsafe { (self.api.terminate)(c) });
            }
            53 => {
                self.call(F::Reset, |c| unsafe { (self.api.reset)(c) });
            }
            54..=61 => self.fmu_states(),
            62..=65 => self.replay(),
            66..=69 => self.status_inquiry(),
            70 => self.debug_logging(),
            71 => self.derivatives(),
            72 => {
                self.call(F::CancelStep, |c| unsafe { (self.api.cancel_step)(c) });
            }
            73..=79 => self.extreme_parameters(),
            _ => self.set_inputs(),
        }
    }

    /// `n` pointer for an array call: usually the array, sometimes null.
    fn maybe_null<T>(&mut self, p: *const T) -> *const T {
        if self.rng.random_bool(0.03) {
            ptr::null()
        } else {
            p
        }
    }

    fn set_reals(&mut self, pairs: &[(u32, f64)]) -> fmi2Status {
        if crate::host::trace() {
            eprintln!("  fmi2SetReal {pairs:?}");
        }
        let refs: Vec<u32> = pairs.iter().map(|p| p.0).collect();
        let values: Vec<f64> = pairs.iter().map(|p| p.1).collect();
        let (r, v) = (
            self.maybe_null(refs.as_ptr()),
            self.maybe_null(values.as_ptr()),
        );
        self.call(F::SetReal, |c| unsafe {
            (self.api.set_real)(c, r, refs.len(), v)
        })
    }

    fn set_integers(&mut self, pairs: &[(u32, i32)]) -> fmi2Status {
        if crate::host::trace() {
            eprintln!("  fmi2SetInteger {pairs:?}");
        }
        let refs: Vec<u32> = pairs.iter().map(|p| p.0).collect();
        let values: Vec<i32> = pairs.iter().map(|p| p.1).collect();
        let (r, v) = (
            self.maybe_null(refs.as_ptr()),
            self.maybe_null(values.as_ptr()),
        );
        self.call(F::SetInteger, |c| unsafe {
            (self.api.set_integer)(c, r, refs.len(), v)
        })
    }

    fn set_reals_random(&mut self) {
        let n = self.rng.random_range(1..=4);
        let pairs: Vec<(u32, f64)> = (0..n)
            .map(|_| {
                let r = values::value_reference(&mut self.rng, VariableType::Real);
                (r, values::real(&mut self.rng, r))
            })
            .collect();
        self.set_reals(&pairs);
    }

    fn set_integers_random(&mut self) {
        let n = self.rng.random_range(1..=3);
        let pairs: Vec<(u32, i32)> = (0..n)
            .map(|_| {
                let r = values::value_reference(&mut self.rng, VariableType::Integer);
                let x =
                    values::integer(&mut self.rng, r, vr::integer::MAX_STEPS_PER_CALL, self.cap);
                (r, x)
            })
            .collect();
        self.set_integers(&pairs);
    }

    /// Physically extreme but finite parameters, then the exit from initialisation.
    fn extreme_parameters(&mut self) {
        let params: Vec<u32> = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Parameter && v.var_type == VariableType::Real)
            .map(|v| v.value_reference)
            .collect();
        let n = self.rng.random_range(1..=3);
        let pairs: Vec<(u32, f64)> = (0..n)
            .map(|_| {
                let r = *params.choose(&mut self.rng).unwrap();
                let x = if self.rng.random_bool(0.5) {
                    values::SPECIAL_REALS[self.rng.random_range(0..values::SPECIAL_REALS.len())]
                } else {
                    values::real(&mut self.rng, r)
                };
                (r, x)
            })
            .collect();
        self.set_reals(&pairs);
        if self.state == S::Instantiated {
            self.call(F::EnterInitializationMode, |c| unsafe {
                (self.api.enter_initialization_mode)(c)
            });
        }
        self.call(F::ExitInitializationMode, |c| unsafe {
            (self.api.exit_initialization_mode)(c)
        });
    }

    fn set_inputs(&mut self) {
        let inputs = [
            vr::real::T_IN,
            vr::real::OMEGA_IN,
            vr::real::V_WIND,
            vr::real::T_GEN,
        ];
        let n = self.rng.random_range(1..=4);
        let pairs: Vec<(u32, f64)> = (0..n)
            .map(|_| {
                let r = *inputs.choose(&mut self.rng).unwrap();
                (r, values::real(&mut self.rng, r))
            })
            .collect();
        self.set_reals(&pairs);
    }

    fn set_boolean_or_string(&mut self) {
        let r = values::value_reference(&mut self.rng, VariableType::Boolean);
        if self.rng.random_bool(0.5) {
            let x: i32 = self.rng.random_range(-1..3);
            self.call(F::SetBoolean, |c| unsafe {
                (self.api.set_boolean)(c, &r, 1, &x)
            });
        } else {
            let s: fmi2String = if self.rng.random_bool(0.3) {
                ptr::null()
            } else {
                c"text".as_ptr()
            };
            self.call(F::SetString, |c| unsafe {
                (self.api.set_string)(c, &r, 1, &s)
            });
        }
    }

    fn get_random(&mut self) {
        let n = self.rng.random_range(0..=6);
        match self.rng.random_range(0..4) {
            0 => {
                let refs: Vec<u32> = (0..n)
                    .map(|_| values::value_reference(&mut self.rng, VariableType::Integer))
                    .collect();
                let mut out = vec![0i32; n];
                let r = self.maybe_null(refs.as_ptr());
                self.call(F::GetInteger, |c| unsafe {
                    (self.api.get_integer)(c, r, n, out.as_mut_ptr())
                });
            }
            1 => {
                let refs: Vec<u32> = (0..n).map(|_| self.rng.random_range(0..400)).collect();
                let mut out = vec![0i32; n];
                self.call(F::GetBoolean, |c| unsafe {
                    (self.api.get_boolean)(c, refs.as_ptr(), n, out.as_mut_ptr())
                });
                let mut strings = vec![ptr::null(); n];
                self.call(F::GetString, |c| unsafe {
                    (self.api.get_string)(c, refs.as_ptr(), n, strings.as_mut_ptr())
                });
            }
            _ => {
                let refs: Vec<u32> = (0..n)
                    .map(|_| values::value_reference(&mut self.rng, VariableType::Real))
                    .collect();
                self.get_reals(&refs, true);
            }
        }
    }

    /// fmi2GetReal of `refs` (sometimes passed as null if `may_be_null`); an
    /// accepted read must be finite.
    fn get_reals(&mut self, refs: &[u32], may_be_null: bool) -> Option<Vec<f64>> {
        let mut out = vec![f64::NAN; refs.len()];
        let r = if may_be_null {
            self.maybe_null(refs.as_ptr())
        } else {
            refs.as_ptr()
        };
        let status = self.call(F::GetReal, |c| unsafe {
            (self.api.get_real)(c, r, refs.len(), out.as_mut_ptr())
        });
        if status != OK {
            return None;
        }
        if let Some(x) = out.iter().find(|x| !x.is_finite()) {
            self.stats.non_finite += 1;
            self.violation(format!("fmi2GetReal returned {x} with fmi2OK"));
        }
        Some(out)
    }

    fn setup_experiment(&mut self) {
        let start = if self.rng.random_bool(0.3) {
            self.rng.random_range(-10.0..1e4)
        } else {
            *values::START_TIMES.choose(&mut self.rng).unwrap()
        };
        let stop_defined = self.rng.random_bool(0.3);
        let stop = start + [0.0, 1.0, 100.0, -1.0, f64::NAN][self.rng.random_range(0..5)];
        let tol = values::SPECIAL_REALS[self.rng.random_range(0..values::SPECIAL_REALS.len())];
        let tol_defined = self.rng.random_range(0..2);
        // A tolerance outside rtol's range [1e-12, 0.01] (or not a number) is replaced
        // or ignored with fmi2Warning, the call accepted.
        self.warning_allowed = tol_defined != 0 && !(1e-12..=0.01).contains(&tol);
        self.call(F::SetupExperiment, |c| unsafe {
            (self.api.setup_experiment)(c, tol_defined, tol, start, stop_defined as i32, stop)
        });
        self.warning_allowed = false;
    }

    fn do_step(&mut self) {
        let t = self.time();
        let t_c = match self.rng.random_range(0..20) {
            0 => t + 1.0,
            1 => f64::NAN,
            2 => t * (1.0 + 1e-12),
            _ => t,
        };
        let h = if self.rng.random_bool(0.6) {
            [1e-3, 1e-2, 1e-2, 0.02][self.rng.random_range(0..4)]
        } else {
            *values::STEP_SIZES.choose(&mut self.rng).unwrap()
        };
        self.step(t_c, h);
    }

    /// fmi2DoStep and the checks of a step's outcome.
    fn step(&mut self, t_c: f64, h: f64) -> fmi2Status {
        let t = self.time();
        if crate::host::trace() {
            eprintln!("  fmi2DoStep(t_c = {t_c:e}, h = {h:e}) at t = {t:e}");
        }
        let status = self.call(F::DoStep, |c| unsafe {
            (self.api.do_step)(c, t_c, h, fmi2True as i32)
        });
        if status != OK && status != DISCARD {
            return status;
        }
        let (now, last) = digest(self.api, self.slave.c)
            .as_deref()
            .and_then(times_of)
            .unwrap_or((f64::NAN, f64::NAN));
        let mut reported = f64::NAN;
        self.call(F::GetRealStatus, |c| unsafe {
            (self.api.get_real_status)(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut reported)
        });
        if reported.to_bits() != last.to_bits() || last.to_bits() != now.to_bits() {
            self.violation(format!(
                "after fmi2DoStep: fmi2LastSuccessfulTime {reported}, saved {last}, time {now}"
            ));
        }
        if status == DISCARD {
            self.stats.discarded_steps += 1;
            if !(last >= t && last < t + h) {
                self.violation(format!(
                    "fmi2Discard at fmi2LastSuccessfulTime {last}, not in [{t}, {t} + {h})"
                ));
            }
        } else if now.is_nan() || now <= t {
            self.violation(format!(
                "fmi2DoStep from {t} by {h} returned fmi2OK at {now}"
            ));
        }
        if self.get_reals(&outputs(), false).is_none() {
            self.violation(format!(
                "the outputs cannot be read after fmi2DoStep returned {status}"
            ));
        }
        status
    }

    fn status_inquiry(&mut self) {
        let kind: fmi2StatusKind = self.rng.random_range(0..6);
        match self.rng.random_range(0..5) {
            0 => {
                let mut s: fmi2Status = 0;
                self.call(F::GetStatus, |c| unsafe {
                    (self.api.get_status)(c, kind, &mut s)
                });
            }
            1 => {
                let mut x = 0.0;
                let p: *mut f64 = if self.rng.random_bool(0.1) {
                    ptr::null_mut()
                } else {
                    &mut x
                };
                self.call(F::GetRealStatus, |c| unsafe {
                    (self.api.get_real_status)(c, kind, p)
                });
            }
            2 => {
                let mut x = 0;
                self.call(F::GetIntegerStatus, |c| unsafe {
                    (self.api.get_integer_status)(c, kind, &mut x)
                });
            }
            3 => {
                let mut x = 0;
                self.call(F::GetBooleanStatus, |c| unsafe {
                    (self.api.get_boolean_status)(c, kind, &mut x)
                });
            }
            _ => {
                let mut x: fmi2String = ptr::null();
                self.call(F::GetStringStatus, |c| unsafe {
                    (self.api.get_string_status)(c, kind, &mut x)
                });
            }
        }
    }

    fn debug_logging(&mut self) {
        let names = [
            c"logStatusError".as_ptr(),
            c"logAll".as_ptr(),
            c"nonsense".as_ptr(),
        ];
        let n = self.rng.random_range(0..=3);
        let categories = if self.rng.random_bool(0.1) {
            ptr::null()
        } else {
            names.as_ptr()
        };
        let on = self.rng.random_range(0..2);
        let status = self.call(F::SetDebugLogging, |c| unsafe {
            (self.api.set_debug_logging)(c, on, n, categories)
        });
        if status == OK {
            // Accepted only with no category named (all switched) or the first name
            // alone (the others are unknown, which refuses the whole call).
            let on = on != 0;
            self.error_logged = on;
            if n == 0 {
                self.warning_logged = on;
                self.discard_logged = on;
            }
        }
    }

    fn derivatives(&mut self) {
        let r = [vr::real::T_IN];
        let mut x = [0.0];
        let orders = [1i32];
        match self.rng.random_range(0..3) {
            0 => self.call(F::GetDirectionalDerivative, |c| unsafe {
                (self.api.get_directional_derivative)(
                    c,
                    r.as_ptr(),
                    1,
                    r.as_ptr(),
                    1,
                    x.as_ptr(),
                    x.as_mut_ptr(),
                )
            }),
            1 => self.call(F::SetRealInputDerivatives, |c| unsafe {
                (self.api.set_real_input_derivatives)(c, r.as_ptr(), 1, orders.as_ptr(), x.as_ptr())
            }),
            _ => self.call(F::GetRealOutputDerivatives, |c| unsafe {
                (self.api.get_real_output_derivatives)(
                    c,
                    r.as_ptr(),
                    1,
                    orders.as_ptr(),
                    x.as_mut_ptr(),
                )
            }),
        };
    }

    /// Get, set, free, serialize and deserialize FMU states, including garbage and
    /// mutated, re-checksummed bytes.
    fn fmu_states(&mut self) {
        match self.rng.random_range(0..8) {
            0 | 1 => {
                let mut s: fmi2FMUstate = ptr::null_mut();
                let overwrite = !self.saved.is_empty() && self.rng.random_bool(0.3);
                if overwrite {
                    s = self.saved[self.rng.random_range(0..self.saved.len())];
                }
                let status = self.call(F::GetFmuState, |c| unsafe {
                    (self.api.get_fmu_state)(c, &mut s)
                });
                if status == OK && !overwrite {
                    self.saved.push(s);
                }
            }
            2 => {
                let s = if self.saved.is_empty() || self.rng.random_bool(0.1) {
                    ptr::null_mut()
                } else {
                    self.saved[self.rng.random_range(0..self.saved.len())]
                };
                self.call(F::SetFmuState, |c| unsafe {
                    (self.api.set_fmu_state)(c, s)
                });
            }
            3 => {
                if !self.saved.is_empty() {
                    let i = self.rng.random_range(0..self.saved.len());
                    let mut s = self.saved[i];
                    let status = self.call(F::FreeFmuState, |c| unsafe {
                        (self.api.free_fmu_state)(c, &mut s)
                    });
                    if status == OK {
                        self.saved.swap_remove(i);
                    }
                }
            }
            4 => {
                if let Some(&s) = self.saved.choose(&mut self.rng) {
                    let mut size = 0;
                    if self.call(F::SerializedSize, |c| unsafe {
                        (self.api.serialized_size)(c, s, &mut size)
                    }) == OK
                    {
                        let wrong = self.rng.random_bool(0.1);
                        let n = if wrong { size.saturating_sub(1) } else { size };
                        let mut bytes = vec![0u8; n];
                        if self.call(F::Serialize, |c| unsafe {
                            (self.api.serialize)(c, s, bytes.as_mut_ptr().cast(), n)
                        }) == OK
                        {
                            self.blobs.push(bytes);
                        }
                    }
                }
            }
            _ => self.deserialize_random(),
        }
    }

    fn deserialize_random(&mut self) {
        let mut bytes = match self.blobs.choose(&mut self.rng) {
            Some(b) => b.clone(),
            None => match digest(self.api, self.slave.c) {
                Some(d) => d,
                None => return,
            },
        };
        match self.rng.random_range(0..8) {
            0 => {}
            1 => bytes.truncate(self.rng.random_range(0..=bytes.len())),
            2 => {
                bytes = (0..self.rng.random_range(0..300))
                    .map(|_| self.rng.random())
                    .collect()
            }
            _ => {
                // Mutated fields, with the checksum recomputed.
                for _ in 0..self.rng.random_range(1..=4) {
                    let i = self.rng.random_range(0..bytes.len());
                    let at = i & !7;
                    if at + 8 <= bytes.len() && self.rng.random_bool(0.5) {
                        let x = values::SPECIAL_REALS
                            [self.rng.random_range(0..values::SPECIAL_REALS.len())];
                        bytes[at..at + 8].copy_from_slice(&x.to_le_bytes());
                    } else {
                        bytes[i] ^= 1 << self.rng.random_range(0..8);
                    }
                }
                // A valid budget above the cap would make one call take minutes by
                // design (the budget is the documented bound of the work per call).
                if budget_of(&bytes)
                    .is_some_and(|b| b > self.cap && b <= ranges::MAX_STEPS_PER_CALL.max)
                {
                    set_budget(&mut bytes, self.cap);
                }
                reseal(&mut bytes);
            }
        }
        let mut s: fmi2FMUstate = ptr::null_mut();
        let data = self.maybe_null(bytes.as_ptr());
        let status = self.call(F::DeSerialize, |c| unsafe {
            (self.api.deserialize)(c, data.cast(), bytes.len(), &mut s)
        });
        if status == OK {
            self.saved.push(s);
            if self.rng.random_bool(0.7) {
                self.call(F::SetFmuState, |c| unsafe {
                    (self.api.set_fmu_state)(c, s)
                });
            }
        } else if !s.is_null() {
            self.violation("a refused fmi2DeSerializeFMUstate allocated a state".into());
        }
    }

    /// The replay check of the module documentation.
    fn replay(&mut self) {
        if self.state != S::StepComplete {
            return;
        }
        let steps: Vec<ReplayStep> = (0..self.rng.random_range(1..=3))
            .map(|_| {
                let u = [
                    7e5 * self.rng.random_range(0.5..1.2),
                    2.1428 * self.rng.random_range(0.5..1.0),
                    self.rng.random_range(4.0..20.0),
                    1.2e5 * self.rng.random_range(0.5..1.2),
                ];
                (u, [1e-3, 1e-2, 0.05][self.rng.random_range(0..3)])
            })
            .collect();
        let api = self.api;
        let c = self.slave.c;
        let mut saved: fmi2FMUstate = ptr::null_mut();
        if unsafe { (api.get_fmu_state)(c, &mut saved) } != OK {
            self.violation("fmi2GetFMUstate refused in stepComplete".into());
            return;
        }
        let Some(bytes) = digest(api, c) else { return };
        let first = run_steps(api, c, &steps);
        let mut results = vec![("fmi2SetFMUstate", {
            unsafe { (api.set_fmu_state)(c, saved) };
            run_steps(api, c, &steps)
        })];
        let mut copy: fmi2FMUstate = ptr::null_mut();
        unsafe {
            if (api.deserialize)(c, bytes.as_ptr().cast(), bytes.len(), &mut copy) == OK {
                (api.set_fmu_state)(c, copy);
                results.push(("serialized", run_steps(api, c, &steps)));
                (api.free_fmu_state)(c, &mut copy);
            } else {
                self.violation("the instance's own serialized state was refused".into());
            }
        }
        let other = instantiate(api, &self.guid, false);
        unsafe {
            let mut s: fmi2FMUstate = ptr::null_mut();
            if (api.deserialize)(other.c, bytes.as_ptr().cast(), bytes.len(), &mut s) == OK
                && (api.set_fmu_state)(other.c, s) == OK
            {
                results.push(("second instance", run_steps(api, other.c, &steps)));
                (api.free_fmu_state)(other.c, &mut s);
            } else {
                self.violation("a second instance refused the serialized state".into());
            }
            (api.free_instance)(other.c);
            (api.set_fmu_state)(c, saved);
            (api.free_fmu_state)(c, &mut saved);
        }
        self.stats.replays += 1;
        for (how, observed) in results {
            if observed != first {
                self.stats.replay_mismatches += 1;
                self.violation(format!(
                    "replay after {how} differs: {observed:?} vs {first:?}"
                ));
            }
        }
    }
}

/// Sets the inputs, steps and reads the outputs for each replay step; stops at the
/// first step that is not fmi2OK.
fn run_steps(api: &Api, c: fmi2Component, steps: &[ReplayStep]) -> Observed {
    let inputs = [
        vr::real::T_IN,
        vr::real::OMEGA_IN,
        vr::real::V_WIND,
        vr::real::T_GEN,
    ];
    let outs = outputs();
    let mut statuses = Vec::new();
    let mut bits = Vec::new();
    for (u, h) in steps {
        let t = digest(api, c)
            .as_deref()
            .and_then(times_of)
            .map_or(0.0, |t| t.0);
        // SAFETY: live instance, valid arrays.
        let status = unsafe {
            (api.set_real)(c, inputs.as_ptr(), 4, u.as_ptr());
            (api.do_step)(c, t, *h, fmi2True as i32)
        };
        statuses.push(status);
        let mut y = vec![0.0; outs.len()];
        unsafe { (api.get_real)(c, outs.as_ptr(), outs.len(), y.as_mut_ptr()) };
        bits.push(y.iter().map(|x| x.to_bits()).collect());
        if status != OK {
            break;
        }
    }
    (statuses, bits, digest(api, c))
}
