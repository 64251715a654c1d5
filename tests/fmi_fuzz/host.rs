//! The fuzzer's FMI host: the FMU binary loaded with `libloading` and called through
//! the function types of the standard's headers (`fmi-sys`), as a C master would.
//!
//! The binary is the one packaged in the `.fmu` (extracted from the archive that
//! this crate's executable writes), or the library named by `FMI_FUZZ_LIBRARY` (the
//! AddressSanitizer build of `scripts/asan.sh`). The logger callback counts the
//! messages of each status per instance; it is non-variadic, which on x86-64 System
//! V and AArch64 Linux receives the "%s" argument where a variadic callee would (see
//! `tests/fmi_support/mod.rs`).

use std::ffi::c_char;
use std::io::Read;
use std::path::PathBuf;
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

use fmi_sys::fmi2::*;
use libloading::Library;

/// The bare function type of the `Option<fn>` aliases of `fmi-sys`.
pub trait Nullable {
    type Fn: Copy;
}

impl<F: Copy> Nullable for Option<F> {
    type Fn = F;
}

pub type Func<T> = <T as Nullable>::Fn;

macro_rules! api {
    ($($field:ident: $ty:ident = $name:literal,)*) => {
        /// The FMU's functions and the library they come from.
        pub struct Api {
            $(pub $field: Func<$ty>,)*
            _library: Library,
        }

        impl Api {
            /// Loads the library at `path`.
            pub fn load(path: &std::path::Path) -> Api {
                // SAFETY: an FMI 2.0 binary; the symbols have the headers' types.
                unsafe {
                    let library = Library::new(path)
                        .unwrap_or_else(|e| panic!("load {}: {e}", path.display()));
                    Api {
                        $($field: *library
                            .get::<Func<$ty>>(concat!($name, "\0").as_bytes())
                            .unwrap_or_else(|e| panic!("{}: {e}", $name)),)*
                        _library: library,
                    }
                }
            }
        }
    };
}

api! {
    set_debug_logging: fmi2SetDebugLoggingTYPE = "fmi2SetDebugLogging",
    instantiate: fmi2InstantiateTYPE = "fmi2Instantiate",
    free_instance: fmi2FreeInstanceTYPE = "fmi2FreeInstance",
    setup_experiment: fmi2SetupExperimentTYPE = "fmi2SetupExperiment",
    enter_initialization_mode: fmi2EnterInitializationModeTYPE = "fmi2EnterInitializationMode",
    exit_initialization_mode: fmi2ExitInitializationModeTYPE = "fmi2ExitInitializationMode",
    terminate: fmi2TerminateTYPE = "fmi2Terminate",
    reset: fmi2ResetTYPE = "fmi2Reset",
    get_real: fmi2GetRealTYPE = "fmi2GetReal",
    get_integer: fmi2GetIntegerTYPE = "fmi2GetInteger",
    get_boolean: fmi2GetBooleanTYPE = "fmi2GetBoolean",
    get_string: fmi2GetStringTYPE = "fmi2GetString",
    set_real: fmi2SetRealTYPE = "fmi2SetReal",
    set_integer: fmi2SetIntegerTYPE = "fmi2SetInteger",
    set_boolean: fmi2SetBooleanTYPE = "fmi2SetBoolean",
    set_string: fmi2SetStringTYPE = "fmi2SetString",
    get_fmu_state: fmi2GetFMUstateTYPE = "fmi2GetFMUstate",
    set_fmu_state: fmi2SetFMUstateTYPE = "fmi2SetFMUstate",
    free_fmu_state: fmi2FreeFMUstateTYPE = "fmi2FreeFMUstate",
    serialized_size: fmi2SerializedFMUstateSizeTYPE = "fmi2SerializedFMUstateSize",
    serialize: fmi2SerializeFMUstateTYPE = "fmi2SerializeFMUstate",
    deserialize: fmi2DeSerializeFMUstateTYPE = "fmi2DeSerializeFMUstate",
    get_directional_derivative: fmi2GetDirectionalDerivativeTYPE = "fmi2GetDirectionalDerivative",
    set_real_input_derivatives: fmi2SetRealInputDerivativesTYPE = "fmi2SetRealInputDerivatives",
    get_real_output_derivatives: fmi2GetRealOutputDerivativesTYPE = "fmi2GetRealOutputDerivatives",
    do_step: fmi2DoStepTYPE = "fmi2DoStep",
    cancel_step: fmi2CancelStepTYPE = "fmi2CancelStep",
    get_status: fmi2GetStatusTYPE = "fmi2GetStatus",
    get_real_status: fmi2GetRealStatusTYPE = "fmi2GetRealStatus",
    get_integer_status: fmi2GetIntegerStatusTYPE = "fmi2GetIntegerStatus",
    get_boolean_status: fmi2GetBooleanStatusTYPE = "fmi2GetBooleanStatus",
    get_string_status: fmi2GetStringStatusTYPE = "fmi2GetStringStatus",
}

/// Whether `FMI_FUZZ_TRACE` is set: every call and message is printed.
pub fn trace() -> bool {
    static TRACE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *TRACE.get_or_init(|| std::env::var_os("FMI_FUZZ_TRACE").is_some())
}

/// Messages logged by one instance, per status (OK … Pending).
#[derive(Default)]
pub struct LogCounts(pub [AtomicUsize; 6]);

impl LogCounts {
    pub fn count(&self, status: fmi2Status) -> usize {
        self.0[status as usize % 6].load(Ordering::Relaxed)
    }
}

unsafe extern "C" fn count_message(
    env: fmi2ComponentEnvironment,
    _instance_name: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
) {
    // SAFETY: `env` is the `LogCounts` given at instantiation; the FMU passes
    // NUL-terminated strings with the format "%s".
    unsafe {
        let format = std::ffi::CStr::from_ptr(format);
        assert_eq!(
            format.to_bytes(),
            b"%s",
            "the FMU logged with a format other than %s"
        );
        assert!(!arg.is_null());
        let counts = &*(env as *const LogCounts);
        counts.0[status as usize % 6].fetch_add(1, Ordering::Relaxed);
        if trace() {
            eprintln!(
                "  log {status}: {}",
                std::ffi::CStr::from_ptr(arg).to_string_lossy()
            );
        }
    }
}

type Fixed = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);

/// The counting logger as the callback type (see the module documentation).
pub fn counting_logger() -> fmi2CallbackLogger {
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
        >(count_message as Fixed)
    })
}

/// The library to fuzz: `FMI_FUZZ_LIBRARY`, or the binary of the packaged `.fmu`.
pub fn library_path() -> PathBuf {
    if let Some(path) = std::env::var_os("FMI_FUZZ_LIBRARY") {
        return PathBuf::from(path);
    }
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_planetary-gear"));
    let mut build = Command::new(env!("CARGO"));
    build.args(["build", "--quiet", "--lib", "--manifest-path"]);
    build.arg(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"));
    if exe.parent().and_then(|p| p.file_name()) == Some("release".as_ref()) {
        build.arg("--release");
    }
    assert!(build.status().expect("run cargo build --lib").success());
    let output = Command::new(&exe)
        .arg("fmu")
        .output()
        .expect("run planetary-gear fmu");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let fmu = exe
        .parent()
        .and_then(|p| p.parent())
        .unwrap()
        .join("fmu/PlanetaryGear.fmu");
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&fmu).expect("open the .fmu"))
        .expect("read the .fmu");
    let mut binary = Vec::new();
    archive
        .by_name("binaries/linux64/PlanetaryGear.so")
        .expect("the .fmu holds binaries/linux64/PlanetaryGear.so")
        .read_to_end(&mut binary)
        .unwrap();
    // One file per process: a library that another run has mapped is never rewritten.
    let name = format!("fuzz-{}-PlanetaryGear.so", std::process::id());
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&path, binary).unwrap();
    path
}
