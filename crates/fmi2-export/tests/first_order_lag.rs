//! A toy model — a first-order lag `τ ẏ = u − y`, whose output a Boolean input
//! `hold` freezes, with a String parameter `label` and its rate `ẏ` as a second
//! output — exported with `export_fmi2!` and driven through its C functions: the
//! crate is independent of any particular model.
//! Also checks every export against the bindgen types of `fmi-sys` at compile time
//! (see `fmi2_export::abi` for why an FMU does not link `fmi-sys` itself).

use std::cell::Cell;
use std::ffi::CString;
use std::ptr;

use fmi2_export::abi::*;
use fmi2_export::bytes::{Reader, Writer};
use fmi2_export::values::apply_start_values;
use fmi2_export::variables::{
    Causality, Initial, Start, Variability, VariableErrorKind, VariableInfo, VariableType,
};
use fmi2_export::{Fmi2Model, SavedTimes, StepResult, ValueStore};

const GUID: &str = "{00000000-0000-0000-0000-00000000001a}";
const TAU: u32 = 0;
const U: u32 = 1;
const Y: u32 = 2;
const HOLD: u32 = 3;
const LABEL: u32 = 4;
const RATE: u32 = 5;

const fn variable(
    name: &'static str,
    value_reference: u32,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
    start: Option<Start>,
) -> VariableInfo {
    VariableInfo {
        name,
        var_type: VariableType::Real,
        value_reference,
        index: value_reference as usize + 1,
        causality,
        variability,
        initial,
        start,
        declared_type: None,
        min: None,
        max: None,
        codes: &[],
        unit: None,
        display_unit: None,
        description: "",
    }
}

/// The table the code generator would write for the lag's model description.
static VARIABLES: &[VariableInfo] = &[
    VariableInfo {
        min: Some(Start::Real(1e-3)),
        max: Some(Start::Real(1e3)),
        unit: Some("s"),
        ..variable(
            "tau",
            TAU,
            Causality::Parameter,
            Variability::Fixed,
            Some(Initial::Exact),
            Some(Start::Real(1.0)),
        )
    },
    variable(
        "u",
        U,
        Causality::Input,
        Variability::Continuous,
        None,
        Some(Start::Real(0.0)),
    ),
    variable(
        "y",
        Y,
        Causality::Output,
        Variability::Continuous,
        Some(Initial::Calculated),
        None,
    ),
    VariableInfo {
        var_type: VariableType::Boolean,
        ..variable(
            "hold",
            HOLD,
            Causality::Input,
            Variability::Discrete,
            None,
            Some(Start::Boolean(false)),
        )
    },
    VariableInfo {
        var_type: VariableType::String,
        ..variable(
            "label",
            LABEL,
            Causality::Parameter,
            Variability::Fixed,
            Some(Initial::Exact),
            Some(Start::String("lag")),
        )
    },
    variable(
        "rate",
        RATE,
        Causality::Output,
        Variability::Continuous,
        Some(Initial::Calculated),
        None,
    ),
];

/// Parameters and inputs of the lag.
#[derive(Clone, Debug, PartialEq)]
struct LagValues {
    tau: f64,
    u: f64,
    hold: bool,
    label: String,
}

thread_local! {
    /// Makes this thread's start values panic: a model that fails inside
    /// fmi2Instantiate.
    static BROKEN_START_VALUES: Cell<bool> = const { Cell::new(false) };
}

impl Default for LagValues {
    fn default() -> Self {
        assert!(
            !BROKEN_START_VALUES.with(Cell::get),
            "the lag's start values are broken"
        );
        let mut values = LagValues {
            tau: f64::NAN,
            u: f64::NAN,
            hold: true,
            label: String::new(),
        };
        apply_start_values(&mut values);
        values
    }
}

impl ValueStore for LagValues {
    fn variables() -> &'static [VariableInfo] {
        VARIABLES
    }
    fn real(&self, vr: u32) -> Option<f64> {
        match vr {
            TAU => Some(self.tau),
            U => Some(self.u),
            _ => None,
        }
    }
    fn store_real(&mut self, vr: u32, value: f64) -> Result<(), VariableErrorKind> {
        match vr {
            TAU => self.tau = value,
            U => self.u = value,
            _ => return Err(VariableErrorKind::NotMapped),
        }
        Ok(())
    }
    fn integer(&self, _vr: u32) -> Option<i32> {
        None
    }
    fn store_integer(&mut self, _vr: u32, _value: i32) -> Result<(), VariableErrorKind> {
        Err(VariableErrorKind::NotMapped)
    }
    fn boolean(&self, vr: u32) -> Option<bool> {
        (vr == HOLD).then_some(self.hold)
    }
    fn store_boolean(&mut self, vr: u32, value: bool) -> Result<(), VariableErrorKind> {
        if vr != HOLD {
            return Err(VariableErrorKind::NotMapped);
        }
        self.hold = value;
        Ok(())
    }
    fn string(&self, vr: u32) -> Option<&str> {
        (vr == LABEL).then_some(self.label.as_str())
    }
    fn store_string(&mut self, vr: u32, value: &str) -> Result<(), VariableErrorKind> {
        if vr != LABEL {
            return Err(VariableErrorKind::NotMapped);
        }
        self.label = value.to_owned();
        Ok(())
    }
}

/// The lag's state: time and output.
#[derive(Clone, Copy, Debug, PartialEq)]
struct LagState {
    t: f64,
    y: f64,
}

/// The first-order lag, stepped exactly: `y(t + h) = u + (y − u) e^(−h/τ)`, or
/// `y(t + h) = y` while held. Its rate `(u − y)/τ` overflows for inputs near the
/// largest double.
struct Lag {
    tau: f64,
    u: f64,
    hold: bool,
    state: LagState,
}

impl Lag {
    fn rate(&self) -> f64 {
        (self.u - self.state.y) / self.tau
    }
}

thread_local! {
    /// How many times this thread's lags evaluated their results.
    static EVALUATIONS: Cell<usize> = const { Cell::new(0) };
}

fn evaluations() -> usize {
    EVALUATIONS.with(Cell::get)
}

impl Fmi2Model for Lag {
    const GUID: &'static str = GUID;
    const BUILD_ID: &'static str = "0000000000000000";
    const MODEL_NAME: &'static str = "Lag";
    const STATE_MAGIC: [u8; 8] = *b"LAGSTATE";
    const STATE_FORMAT_VERSION: u32 = 1;
    type Values = LagValues;
    /// `y` and the rate.
    type Results = (f64, f64);
    type Snapshot = LagState;

    fn build(values: &LagValues, time: f64) -> Result<Self, String> {
        if values.tau < 0.01 {
            return Err(format!("tau = {} is below 0.01 s", values.tau));
        }
        Ok(Lag {
            tau: values.tau,
            u: values.u,
            hold: values.hold,
            state: LagState { t: time, y: 0.0 },
        })
    }
    fn set_inputs(&mut self, values: &LagValues) {
        self.u = values.u;
        self.hold = values.hold;
    }
    fn time(&self) -> f64 {
        self.state.t
    }
    fn results(&self) -> (f64, f64) {
        EVALUATIONS.with(|n| n.set(n.get() + 1));
        (self.state.y, self.rate())
    }
    fn result(&self, &(y, rate): &(f64, f64), vr: u32) -> Option<f64> {
        match vr {
            Y => Some(y),
            RATE => Some(rate),
            _ => None,
        }
    }
    /// Known from the state and input without evaluating the results (which
    /// [`evaluations`] counts): the instance then neither evaluates nor checks them.
    fn results_known_finite(&self) -> bool {
        self.state.y.is_finite() && self.rate().is_finite()
    }
    fn do_step(&mut self, from: f64, to: f64) -> StepResult {
        if self.u > 1e6 {
            return StepResult::Error("u is too large".into());
        }
        // A budget of one time unit per step.
        let end = to.min(from + 1.0);
        if !self.hold {
            self.state.y = self.u + (self.state.y - self.u) * (-(end - from) / self.tau).exp();
        }
        self.state.t = end;
        if end < to {
            StepResult::Discard {
                reached: end,
                reason: "one second per step".into(),
            }
        } else {
            StepResult::Done
        }
    }
    fn snapshot(&self) -> LagState {
        self.state
    }
    fn rollback(&mut self, to: &LagState) {
        self.state = *to;
    }
    fn from_snapshot(values: &LagValues, snapshot: &LagState) -> Result<Self, String> {
        let mut lag = Lag::build(values, snapshot.t)?;
        lag.state = *snapshot;
        Ok(lag)
    }
    fn write_values(values: &LagValues, w: &mut Writer) {
        w.f64(values.tau);
        w.f64(values.u);
        w.bool(values.hold);
        w.u32(values.label.len() as u32);
        w.bytes(values.label.as_bytes());
    }
    fn read_values(r: &mut Reader<'_>) -> Result<LagValues, String> {
        Ok(LagValues {
            tau: r.f64()?,
            u: r.f64()?,
            hold: r.bool()?,
            label: {
                let n = r.u32()? as usize;
                String::from_utf8(r.slice(n)?.to_vec()).map_err(|e| e.to_string())?
            },
        })
    }
    fn write_snapshot(s: &LagState, w: &mut Writer) {
        w.f64(s.t);
        w.f64(s.y);
    }
    fn read_snapshot(r: &mut Reader<'_>) -> Result<LagState, String> {
        Ok(LagState {
            t: r.f64()?,
            y: r.f64()?,
        })
    }
    fn validate_snapshot(
        _values: &LagValues,
        s: &LagState,
        times: SavedTimes,
    ) -> Result<(), String> {
        if s.y.is_finite() && s.t == times.time {
            Ok(())
        } else {
            Err("the lag's state does not match the instance".into())
        }
    }
}

mod exports {
    fmi2_export::export_fmi2!(super::Lag);
}
use exports::*;

fn instantiate(guid: &str) -> fmi2Component {
    let guid = CString::new(guid).unwrap();
    unsafe {
        fmi2Instantiate(
            c"lag".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            ptr::null(),
            fmi2False,
            fmi2False,
        )
    }
}

/// The messages logged through [`record`], whose environment is a `Messages`.
type Messages = std::cell::RefCell<Vec<(fmi2Status, String)>>;

/// A logger callback for a "%s" message (`tests/fmi_support/mod.rs` of the FMU
/// explains the fixed signature behind the variadic type).
unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    _instance_name: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    _format: fmi2String,
    message: *const std::ffi::c_char,
) {
    let text = unsafe { std::ffi::CStr::from_ptr(message) }.to_string_lossy();
    unsafe { &*(env as *const Messages) }
        .borrow_mut()
        .push((status, text.into_owned()));
}

#[test]
fn a_panic_inside_fmi2instantiate_is_logged_and_gives_no_instance() {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        *const std::ffi::c_char,
    );
    let messages = Messages::default();
    let callbacks = fmi2CallbackFunctions {
        // SAFETY: both are `extern "C"` function pointers (see `record`).
        logger: Some(unsafe {
            std::mem::transmute::<
                Fixed,
                unsafe extern "C" fn(
                    fmi2ComponentEnvironment,
                    fmi2String,
                    fmi2Status,
                    fmi2String,
                    fmi2String,
                    ...
                ),
            >(record as Fixed)
        }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: ptr::from_ref(&messages).cast_mut().cast(),
    };
    let guid = CString::new(GUID).unwrap();
    BROKEN_START_VALUES.with(|b| b.set(true));
    let c = unsafe {
        fmi2Instantiate(
            c"lag".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &callbacks,
            fmi2False,
            fmi2False,
        )
    };
    BROKEN_START_VALUES.with(|b| b.set(false));
    assert!(c.is_null());
    let logged = messages.borrow();
    assert_eq!(logged.len(), 1, "{logged:?}");
    assert_eq!(logged[0].0, fmi2Fatal);
    assert!(
        logged[0].1.starts_with("fmi2Instantiate: internal error")
            && logged[0].1.ends_with("the lag's start values are broken"),
        "{logged:?}"
    );
}

fn get_y(c: fmi2Component) -> (fmi2Status, f64) {
    let mut y = f64::NAN;
    let status = unsafe { fmi2GetReal(c, &Y, 1, &mut y) };
    (status, y)
}

/// The Boolean input and the String parameter after initialisation: read, set, and
/// refused by type, by variability and for a value reference of another type.
unsafe fn check_boolean_and_string(c: fmi2Component) {
    unsafe {
        let mut hold = fmi2True;
        assert_eq!(fmi2GetBoolean(c, &HOLD, 1, &mut hold), fmi2OK);
        assert_eq!(hold, fmi2False);
        let mut label: fmi2String = ptr::null();
        assert_eq!(fmi2GetString(c, &LABEL, 1, &mut label), fmi2OK);
        assert_eq!(std::ffi::CStr::from_ptr(label).to_str(), Ok("lag"));
        // A fixed parameter set again to its value changes nothing; another value is
        // refused.
        assert_eq!(fmi2SetString(c, &LABEL, 1, &c"lag".as_ptr()), fmi2OK);
        assert_eq!(fmi2SetString(c, &LABEL, 1, &c"gal".as_ptr()), fmi2Error);
        // Wrong types, and a value reference no variable of the type has.
        let mut n = 0;
        assert_eq!(fmi2GetInteger(c, &HOLD, 1, &mut n), fmi2Error);
        assert_eq!(fmi2GetBoolean(c, &LABEL, 1, &mut hold), fmi2Error);
        assert_eq!(fmi2GetString(c, &TAU, 1, &mut label), fmi2Error);
        assert_eq!(fmi2SetBoolean(c, &U, 1, &fmi2True), fmi2Error);
        // A refused element leaves the whole call without effect.
        let (refs, values) = ([HOLD, LABEL], [fmi2True, fmi2True]);
        assert_eq!(
            fmi2SetBoolean(c, refs.as_ptr(), 2, values.as_ptr()),
            fmi2Error
        );
        assert_eq!(fmi2GetBoolean(c, &HOLD, 1, &mut hold), fmi2OK);
        assert_eq!(hold, fmi2False);
    }
}

#[test]
fn the_lag_runs_through_its_c_functions() {
    assert!(instantiate("{not the lag}").is_null());
    let c = instantiate(GUID);
    assert!(!c.is_null());
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, fmi2True), fmi2Error); // not initialised
        assert_eq!(
            fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, 2.0),
            fmi2OK
        );
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        // Out of the declared range: refused at once, nothing changes.
        let values = [2.0, 1e9];
        assert_eq!(
            fmi2SetReal(c, [U, TAU].as_ptr(), 2, values.as_ptr()),
            fmi2Error
        );
        let mut u = f64::NAN;
        assert_eq!(fmi2GetReal(c, &U, 1, &mut u), fmi2OK);
        assert_eq!(u, 0.0);
        // In range but refused by the model when initialisation ends.
        assert_eq!(fmi2SetReal(c, &TAU, 1, &0.005), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2Error);
        assert_eq!(fmi2SetReal(c, &TAU, 1, &0.5), fmi2OK);
        assert_eq!(fmi2SetReal(c, &U, 1, &1.0), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        // A fixed parameter cannot change after initialisation.
        assert_eq!(fmi2SetReal(c, &TAU, 1, &0.7), fmi2Error);
        check_boolean_and_string(c);
        for k in 0..10 {
            let t = f64::from(k) * 0.1;
            assert_eq!(fmi2DoStep(c, t, 0.1, fmi2True), fmi2OK, "t = {t}");
        }
        let (status, y) = get_y(c);
        assert_eq!(status, fmi2OK);
        assert!((y - (1.0 - (-1.0f64 / 0.5).exp())).abs() < 1e-12, "y = {y}");

        // Save, serialize, step on, then restore the bytes in a new FMU state.
        let mut saved: fmi2FMUstate = ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut saved), fmi2OK);
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, saved, &mut size), fmi2OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, saved, bytes.as_mut_ptr().cast(), size),
            fmi2OK
        );
        assert_eq!(&bytes[..8], b"LAGSTATE");
        assert_eq!(fmi2DoStep(c, 1.0, 0.5, fmi2True), fmi2OK);
        let mut copy: fmi2FMUstate = ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), size, &mut copy),
            fmi2OK
        );
        assert_eq!(fmi2SetFMUstate(c, copy), fmi2OK);
        assert_eq!(get_y(c).1, y);
        bytes[size - 1] ^= 1;
        let mut broken: fmi2FMUstate = ptr::null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), size, &mut broken),
            fmi2Error
        );
        assert!(broken.is_null());
        assert_eq!(fmi2FreeFMUstate(c, &mut saved), fmi2OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut copy), fmi2OK);

        // The stop time bounds the steps; a step the model ends early is a discard.
        assert_eq!(fmi2DoStep(c, 1.0, 1.5, fmi2True), fmi2Error);
        assert_eq!(fmi2DoStep(c, 1.0, 1e-30, fmi2True), fmi2Error);
        assert_eq!(fmi2Terminate(c), fmi2OK);
        // A string handed out stays valid until the next fmi2GetString, across
        // fmi2Reset too (as documented at the export).
        let mut label: fmi2String = ptr::null();
        assert_eq!(fmi2GetString(c, &LABEL, 1, &mut label), fmi2OK);
        assert_eq!(fmi2Reset(c), fmi2OK);
        assert_eq!(std::ffi::CStr::from_ptr(label).to_str(), Ok("lag"));
        assert_eq!(
            fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            fmi2OK
        );
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        assert_eq!(fmi2DoStep(c, 0.0, 2.5, fmi2True), fmi2Discard);
        let mut reached = f64::NAN;
        assert_eq!(
            fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &mut reached),
            fmi2OK
        );
        assert_eq!(reached, 1.0);
        assert_eq!(fmi2DoStep(c, 1.0, 0.1, fmi2True), fmi2Error); // stepFailed
        assert_eq!(fmi2Reset(c), fmi2OK);

        // Held, a step leaves the output as it is.
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(fmi2SetBoolean(c, &HOLD, 1, &fmi2True), fmi2OK);
        assert_eq!(fmi2SetReal(c, &U, 1, &1.0), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, fmi2True), fmi2OK);
        assert_eq!(get_y(c), (fmi2OK, 0.0));
        assert_eq!(fmi2SetBoolean(c, &HOLD, 1, &fmi2False), fmi2OK);
        assert_eq!(fmi2DoStep(c, 0.1, 0.1, fmi2True), fmi2OK);
        let (_, y) = get_y(c);
        assert!((y - (1.0 - (-0.1f64).exp())).abs() < 1e-12, "y = {y}");
        assert_eq!(fmi2Reset(c), fmi2OK);

        // After a step whose results the lag knows finite they are evaluated at the
        // first read, once; a non-finite output (the rate overflows) is refused when
        // read, and a step ending on one is refused, rolled back, and puts the
        // instance in the state error.
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(fmi2SetReal(c, &TAU, 1, &0.01), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        let evaluated = evaluations();
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, fmi2True), fmi2OK);
        assert_eq!(evaluations(), evaluated);
        let mut outputs = [f64::NAN; 2];
        assert_eq!(
            fmi2GetReal(c, [Y, RATE].as_ptr(), 2, outputs.as_mut_ptr()),
            fmi2OK
        );
        assert_eq!(outputs, [0.0, 0.0]);
        assert_eq!(fmi2GetReal(c, &RATE, 1, &mut outputs[1]), fmi2OK);
        assert_eq!(evaluations(), evaluated + 1);
        assert_eq!(fmi2SetReal(c, &U, 1, &-f64::MAX), fmi2OK);
        // The rate follows the input at once, and its overflow is refused when read.
        let mut rate = 0.0;
        assert_eq!(fmi2GetReal(c, &RATE, 1, &mut rate), fmi2Error);
        assert_eq!(rate, 0.0);
        assert_eq!(evaluations(), evaluated + 2);
        assert_eq!(fmi2DoStep(c, 0.1, 1e-12, fmi2True), fmi2Error);
        assert_eq!(evaluations(), evaluated + 3);
        assert_eq!(get_y(c), (fmi2OK, 0.0));
        assert_eq!(fmi2DoStep(c, 0.1, 0.1, fmi2True), fmi2Error); // state error
        assert_eq!(fmi2Reset(c), fmi2OK);

        // A failed step rolls back and enters the state error.
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        assert_eq!(fmi2SetReal(c, &U, 1, &1e7), fmi2OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, fmi2True), fmi2Error);
        assert_eq!(get_y(c), (fmi2OK, 0.0));
        assert_eq!(fmi2SetReal(c, &U, 1, &1.0), fmi2Error); // state error
        fmi2FreeInstance(c);
    }
}

/// Compile-time check of every export against the bindgen types of `fmi-sys`.
mod signatures {
    use super::exports::*;
    use fmi2_export::abi::fmi2CallbackFunctions;
    use fmi_sys::fmi2 as sys;
    use std::mem::{align_of, offset_of, size_of};

    const _: sys::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
    const _: sys::fmi2GetVersionTYPE = Some(fmi2GetVersion);
    const _: sys::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
    const _: sys::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
    const _: sys::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
    const _: sys::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
    const _: sys::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
    const _: sys::fmi2TerminateTYPE = Some(fmi2Terminate);
    const _: sys::fmi2ResetTYPE = Some(fmi2Reset);
    const _: sys::fmi2GetRealTYPE = Some(fmi2GetReal);
    const _: sys::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
    const _: sys::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
    const _: sys::fmi2GetStringTYPE = Some(fmi2GetString);
    const _: sys::fmi2SetRealTYPE = Some(fmi2SetReal);
    const _: sys::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
    const _: sys::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
    const _: sys::fmi2SetStringTYPE = Some(fmi2SetString);
    const _: sys::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
    const _: sys::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
    const _: sys::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
    const _: sys::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
    const _: sys::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
    const _: sys::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
    const _: sys::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
    const _: sys::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
    const _: sys::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
    const _: sys::fmi2DoStepTYPE = Some(fmi2DoStep);
    const _: sys::fmi2CancelStepTYPE = Some(fmi2CancelStep);
    const _: sys::fmi2GetStatusTYPE = Some(fmi2GetStatus);
    const _: sys::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
    const _: sys::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
    const _: sys::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
    const _: sys::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);

    // fmi2Instantiate differs from `sys::fmi2InstantiateTYPE` only in the nominal type
    // of the callback struct, whose layout is checked field by field below.
    const _: unsafe extern "C" fn(
        sys::fmi2String,
        sys::fmi2Type,
        sys::fmi2String,
        sys::fmi2String,
        *const fmi2CallbackFunctions,
        sys::fmi2Boolean,
        sys::fmi2Boolean,
    ) -> sys::fmi2Component = fmi2Instantiate;
    type Ours = fmi2CallbackFunctions;
    type Theirs = sys::fmi2CallbackFunctions;
    const _: () = assert!(size_of::<Ours>() == size_of::<Theirs>());
    const _: () = assert!(align_of::<Ours>() == align_of::<Theirs>());
    const _: () = assert!(offset_of!(Ours, logger) == offset_of!(Theirs, logger));
    const _: () = assert!(offset_of!(Ours, allocateMemory) == offset_of!(Theirs, allocateMemory));
    const _: () = assert!(offset_of!(Ours, freeMemory) == offset_of!(Theirs, freeMemory));
    const _: () = assert!(offset_of!(Ours, stepFinished) == offset_of!(Theirs, stepFinished));
    const _: () =
        assert!(offset_of!(Ours, componentEnvironment) == offset_of!(Theirs, componentEnvironment));
    // The field types, through the aliases they are declared with.
    const _: fn(
        Ours,
    ) -> (
        sys::fmi2CallbackLogger,
        sys::fmi2CallbackAllocateMemory,
        sys::fmi2CallbackFreeMemory,
        sys::fmi2StepFinished,
        sys::fmi2ComponentEnvironment,
    ) = |f| {
        (
            f.logger,
            f.allocateMemory,
            f.freeMemory,
            f.stepFinished,
            f.componentEnvironment,
        )
    };
    // The enumeration values.
    const _: () = {
        use fmi2_export::abi as ours;
        assert!(
            ours::fmi2OK == sys::fmi2Status_fmi2OK
                && ours::fmi2Warning == sys::fmi2Status_fmi2Warning
                && ours::fmi2Discard == sys::fmi2Status_fmi2Discard
                && ours::fmi2Error == sys::fmi2Status_fmi2Error
                && ours::fmi2Fatal == sys::fmi2Status_fmi2Fatal
                && ours::fmi2CoSimulation == sys::fmi2Type_fmi2CoSimulation
                && ours::fmi2ModelExchange == sys::fmi2Type_fmi2ModelExchange
                && ours::fmi2DoStepStatus == sys::fmi2StatusKind_fmi2DoStepStatus
                && ours::fmi2PendingStatus == sys::fmi2StatusKind_fmi2PendingStatus
                && ours::fmi2LastSuccessfulTime == sys::fmi2StatusKind_fmi2LastSuccessfulTime
                && ours::fmi2Terminated == sys::fmi2StatusKind_fmi2Terminated
        )
    };
}
