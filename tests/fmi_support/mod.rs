//! A minimal FMI host for the tests: calls the exported functions directly, as a C
//! host would, with a logger that records every message.
//!
//! The logger: Rust cannot define a C-variadic function on stable, so the callback is
//! defined with the fixed signature `(env, name, status, category, format, arg)` and
//! converted to the variadic `fmi2CallbackLogger` type. On x86-64 System V (and
//! AArch64 Linux) a call through a variadic pointer with one pointer argument after
//! `format` passes it exactly where a non-variadic function expects its sixth
//! argument, so the callback receives the message the FMU passes for its "%s".
//! The callback checks that the format is "%s" and records it otherwise.

#![allow(dead_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::ptr;
use std::sync::Mutex;

use fmi2_export::abi::*;
use planetary_gear::fmu::exports::*;
pub use planetary_gear::fmu::variables::GUID;

/// Value references, from the generated interface.
pub mod vr {
    pub use planetary_gear::fmu::variables::vr::integer::SEED;
    #[allow(unused_imports)] // not every test file uses them
    pub use planetary_gear::fmu::variables::vr::integer::{LOAD_SOURCE, SOLVER, Z_R};
    pub use planetary_gear::fmu::variables::vr::real::*;
    /// All outputs x_sp1 … k_rp1, K_gamma_sp, K_gamma_rp.
    pub const OUTPUTS: [u32; 22] = [
        X_SP1, X_SP2, X_SP3, X_RP1, X_RP2, X_RP3, F_SP1, F_SP2, F_SP3, F_RP1, F_RP2, F_RP3, T_C,
        T_S, OMEGA_C, OMEGA_S, V, F_MESH, K_SP1, K_RP1, K_GAMMA_SP, K_GAMMA_RP,
    ];
    /// The six mesh forces F_sp1..3, F_rp1..3.
    pub const FORCES: [u32; 6] = [F_SP1, F_SP2, F_SP3, F_RP1, F_RP2, F_RP3];
}

/// One logged message.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    pub status: fmi2Status,
    pub category: String,
    pub text: String,
}

/// The messages of one instance.
#[derive(Default)]
pub struct Log(Mutex<Vec<Message>>);

unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    _instance_name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
) {
    let log = unsafe { &*(env as *const Log) };
    let category = unsafe { CStr::from_ptr(category) }
        .to_string_lossy()
        .into_owned();
    let format = unsafe { CStr::from_ptr(format) }
        .to_string_lossy()
        .into_owned();
    let text = if format == "%s" {
        unsafe { CStr::from_ptr(arg) }
            .to_string_lossy()
            .into_owned()
    } else {
        format!("unexpected format {format:?}")
    };
    log.0.lock().unwrap().push(Message {
        status,
        category,
        text,
    });
}

type Fixed = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);

/// The recording logger as the FMI callback type (see the module documentation).
pub fn recording_logger() -> fmi2CallbackLogger {
    // SAFETY: see the module documentation; both are `extern "C"` function pointers.
    Some(unsafe {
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
    })
}

/// An instance with its log; freed on drop.
pub struct Fmu {
    pub c: fmi2Component,
    pub log: Box<Log>,
    _callbacks: Box<fmi2CallbackFunctions>,
    _name: Option<CString>,
}

impl Fmu {
    /// Instantiates with the given arguments; `c` may be null.
    pub fn try_new(name: Option<&str>, fmu_type: fmi2Type, guid: &str, logging_on: bool) -> Fmu {
        let log = Box::<Log>::default();
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: recording_logger(),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: &*log as *const Log as *mut c_void,
        });
        let name = name.map(|n| CString::new(n).unwrap());
        let guid = CString::new(guid).unwrap();
        let c = unsafe {
            fmi2Instantiate(
                name.as_ref().map_or(ptr::null(), |n| n.as_ptr()),
                fmu_type,
                guid.as_ptr(),
                c"file:///nowhere".as_ptr(),
                &*callbacks,
                fmi2False,
                fmi2Boolean::from(logging_on),
            )
        };
        Fmu {
            c,
            log,
            _callbacks: callbacks,
            _name: name,
        }
    }

    /// A Co-Simulation instance of this FMU, logging off.
    pub fn new(name: &str) -> Fmu {
        let fmu = Fmu::try_new(Some(name), fmi2CoSimulation, GUID, false);
        assert!(
            !fmu.c.is_null(),
            "fmi2Instantiate failed: {:?}",
            fmu.messages()
        );
        fmu
    }

    pub fn messages(&self) -> Vec<Message> {
        self.log.0.lock().unwrap().clone()
    }

    /// Whether some message contains every one of `parts`.
    pub fn logged(&self, parts: &[&str]) -> bool {
        self.messages()
            .iter()
            .any(|m| parts.iter().all(|p| m.text.contains(p)))
    }

    pub fn clear_log(&self) {
        self.log.0.lock().unwrap().clear();
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe {
            fmi2SetupExperiment(
                self.c,
                fmi2False,
                0.0,
                start,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        }
    }

    /// fmi2SetupExperiment with `toleranceDefined` and `tolerance`.
    pub fn setup_with_tolerance(&self, start: f64, tolerance: f64) -> fmi2Status {
        unsafe { fmi2SetupExperiment(self.c, fmi2True, tolerance, start, fmi2False, 0.0) }
    }

    pub fn enter_init(&self) -> fmi2Status {
        unsafe { fmi2EnterInitializationMode(self.c) }
    }

    pub fn exit_init(&self) -> fmi2Status {
        unsafe { fmi2ExitInitializationMode(self.c) }
    }

    /// Setup, enter and exit initialisation, all expected to succeed.
    pub fn start(&self, start: f64, stop: Option<f64>) {
        assert_eq!(self.setup(start, stop), fmi2OK);
        assert_eq!(self.enter_init(), fmi2OK);
        assert_eq!(self.exit_init(), fmi2OK, "{:?}", self.messages());
    }

    pub fn set_real(&self, vr: u32, x: f64) -> fmi2Status {
        unsafe { fmi2SetReal(self.c, &vr, 1, &x) }
    }

    pub fn set_integer(&self, vr: u32, x: i32) -> fmi2Status {
        unsafe { fmi2SetInteger(self.c, &vr, 1, &x) }
    }

    pub fn try_reals(&self, vrs: &[u32]) -> Result<Vec<f64>, fmi2Status> {
        let mut out = vec![f64::NAN; vrs.len()];
        match unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) } {
            0 => Ok(out),
            s => Err(s),
        }
    }

    pub fn reals(&self, vrs: &[u32]) -> Vec<f64> {
        self.try_reals(vrs)
            .unwrap_or_else(|s| panic!("fmi2GetReal: status {s}: {:?}", self.messages()))
    }

    pub fn real(&self, vr: u32) -> f64 {
        self.reals(&[vr])[0]
    }

    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { fmi2DoStep(self.c, t, h, fmi2True) }
    }

    /// `n` steps of `h` from `t0`, expected to succeed; the host's time is
    /// `t0 + k h` (as hosts compute it).
    pub fn steps(&self, t0: f64, h: f64, n: usize) {
        for k in 0..n {
            let t = t0 + k as f64 * h;
            let s = self.do_step(t, h);
            assert_eq!(s, fmi2OK, "fmi2DoStep at {t}: {:?}", self.messages());
        }
    }

    pub fn last_successful_time(&self) -> f64 {
        let mut t = f64::NAN;
        let s = unsafe { fmi2GetRealStatus(self.c, fmi2LastSuccessfulTime, &mut t) };
        assert_eq!(s, fmi2OK);
        t
    }

    pub fn get_state(&self) -> fmi2FMUstate {
        let mut state: fmi2FMUstate = ptr::null_mut();
        assert_eq!(unsafe { fmi2GetFMUstate(self.c, &mut state) }, fmi2OK);
        assert!(!state.is_null());
        state
    }

    pub fn set_state(&self, state: fmi2FMUstate) -> fmi2Status {
        unsafe { fmi2SetFMUstate(self.c, state) }
    }

    pub fn free_state(&self, mut state: fmi2FMUstate) {
        assert_eq!(unsafe { fmi2FreeFMUstate(self.c, &mut state) }, fmi2OK);
        assert!(state.is_null());
    }

    pub fn serialize(&self, state: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0usize;
        assert_eq!(
            unsafe { fmi2SerializedFMUstateSize(self.c, state, &mut size) },
            fmi2OK
        );
        let mut bytes = vec![0u8; size];
        let s = unsafe { fmi2SerializeFMUstate(self.c, state, bytes.as_mut_ptr().cast(), size) };
        assert_eq!(s, fmi2OK, "{:?}", self.messages());
        bytes
    }

    /// Deserializes into a new FMU state.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<fmi2FMUstate, fmi2Status> {
        let mut state: fmi2FMUstate = ptr::null_mut();
        match unsafe {
            fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), &mut state)
        } {
            0 => Ok(state),
            s => Err(s),
        }
    }

    pub fn reset(&self) -> fmi2Status {
        unsafe { fmi2Reset(self.c) }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// The bits of `values`, for bit-identity comparisons.
pub fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|x| x.to_bits()).collect()
}
