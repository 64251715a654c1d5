//! A minimal FMI 2.0 host for the benchmarks: loads an FMU binary with
//! `libloading` and drives one instance through `fmi2SetReal`, `fmi2DoStep`,
//! `fmi2GetReal` and `fmi2GetInteger`.
//!
//! Host assumptions: the library outlives the function pointers taken from it (both
//! live in [`Fmu`]); the non-variadic logger is transmuted to the variadic
//! `fmi2CallbackLogger`, which is ABI-compatible on x86-64 System V because the FMU
//! logs with the format `"%s"` and exactly one `const char*` argument; each instance
//! is freed exactly once.

// Each benchmark that includes this host uses a part of it.
#![allow(dead_code)]

use std::ffi::{c_char, CStr, CString};
use std::fs::{self, File};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

use fmi_sys::fmi2::{
    fmi2CallbackFunctions, fmi2CallbackLogger, fmi2Component, fmi2ComponentEnvironment,
    fmi2DoStepTYPE, fmi2EnterInitializationModeTYPE, fmi2ExitInitializationModeTYPE,
    fmi2FreeInstanceTYPE, fmi2GetIntegerTYPE, fmi2GetRealTYPE, fmi2InstantiateTYPE,
    fmi2SetIntegerTYPE, fmi2SetRealTYPE, fmi2SetupExperimentTYPE, fmi2Status, fmi2String,
    fmi2Type_fmi2CoSimulation,
};
use libloading::Library;
use planetary_gear::fmu::variables::MODEL_IDENTIFIER;

/// The bare function type of the `Option<fn>` aliases of `fmi-sys`.
trait Nullable {
    type Fn: Copy;
}

impl<F: Copy> Nullable for Option<F> {
    type Fn = F;
}

type Func<T> = <T as Nullable>::Fn;

/// The FMU's functions used here and the library they come from (dropped last).
pub struct Fmu {
    instantiate: Func<fmi2InstantiateTYPE>,
    setup_experiment: Func<fmi2SetupExperimentTYPE>,
    enter_initialization_mode: Func<fmi2EnterInitializationModeTYPE>,
    exit_initialization_mode: Func<fmi2ExitInitializationModeTYPE>,
    do_step: Func<fmi2DoStepTYPE>,
    get_real: Func<fmi2GetRealTYPE>,
    set_real: Func<fmi2SetRealTYPE>,
    get_integer: Func<fmi2GetIntegerTYPE>,
    set_integer: Func<fmi2SetIntegerTYPE>,
    free_instance: Func<fmi2FreeInstanceTYPE>,
    /// The GUID instances are created with.
    guid: CString,
    _library: Library,
}

unsafe fn symbol<T: Copy>(library: &Library, name: &str) -> T {
    let c_name = format!("{name}\0");
    // SAFETY: the caller states the type (that of the standard's header).
    *unsafe { library.get::<T>(c_name.as_bytes()) }.unwrap_or_else(|e| panic!("{name}: {e}"))
}

impl Fmu {
    /// Extracts the Linux binary of the `.fmu` `archive` into `dir` and loads it,
    /// to be instantiated with the GUID of the archive's model description (an FMU
    /// built from another commit has another GUID).
    ///
    /// # Safety
    /// `archive` is an FMI 2.0 Co-Simulation FMU of this project (the same
    /// functions and value references).
    pub unsafe fn open(archive: &Path, dir: &Path) -> Fmu {
        let binary = extract_binary(archive, dir);
        // SAFETY: by the contract.
        let mut fmu = unsafe { Fmu::load(&binary) };
        fmu.guid = guid_of(archive);
        fmu
    }

    /// Loads the FMU binary.
    ///
    /// # Safety
    /// `path` is an FMI 2.0 Co-Simulation binary.
    unsafe fn load(path: &Path) -> Fmu {
        // SAFETY: by the contract; the symbols have the standard's types.
        unsafe {
            let library = Library::new(path).expect("load the FMU binary");
            Fmu {
                instantiate: symbol(&library, "fmi2Instantiate"),
                setup_experiment: symbol(&library, "fmi2SetupExperiment"),
                enter_initialization_mode: symbol(&library, "fmi2EnterInitializationMode"),
                exit_initialization_mode: symbol(&library, "fmi2ExitInitializationMode"),
                do_step: symbol(&library, "fmi2DoStep"),
                get_real: symbol(&library, "fmi2GetReal"),
                set_real: symbol(&library, "fmi2SetReal"),
                get_integer: symbol(&library, "fmi2GetInteger"),
                set_integer: symbol(&library, "fmi2SetInteger"),
                free_instance: symbol(&library, "fmi2FreeInstance"),
                guid: CString::default(),
                _library: library,
            }
        }
    }
}

/// The logger, non-variadic (see the module docs).
unsafe extern "C" fn log_message(
    _environment: fmi2ComponentEnvironment,
    _instance: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    format: fmi2String,
    argument: *const c_char,
) {
    // SAFETY: the FMU passes NUL-terminated strings; the argument is read only with
    // the format "%s".
    unsafe {
        let format = CStr::from_ptr(format).to_string_lossy();
        let message = if format == "%s" && !argument.is_null() {
            CStr::from_ptr(argument).to_string_lossy()
        } else {
            format
        };
        eprintln!("FMU log (status {status}): {message}");
    }
}

/// An initialised instance at t = 0, freed on drop.
pub struct Instance<'a> {
    fmu: &'a Fmu,
    component: fmi2Component,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl<'a> Instance<'a> {
    /// An instance with the Real parameters `parameters` and the Integer parameters
    /// `integers` set before initialisation (the others at their start values),
    /// initialised for `[0, stop]`.
    pub fn with_settings(
        fmu: &'a Fmu,
        stop: f64,
        parameters: &[(u32, f64)],
        integers: &[(u32, i32)],
    ) -> Instance<'a> {
        type Plain = unsafe extern "C" fn(
            fmi2ComponentEnvironment,
            fmi2String,
            fmi2Status,
            fmi2String,
            fmi2String,
            *const c_char,
        );
        let plain: Plain = log_message;
        // SAFETY: ABI-compatible for the FMU's calls (see the module docs).
        let logger = unsafe { std::mem::transmute::<Plain, Func<fmi2CallbackLogger>>(plain) };
        let callbacks = Box::new(fmi2CallbackFunctions {
            logger: Some(logger),
            allocateMemory: Some(libc::calloc),
            freeMemory: Some(libc::free),
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        });
        let guid = &fmu.guid;
        // SAFETY: valid strings and callbacks that outlive the instance.
        let component = unsafe {
            (fmu.instantiate)(
                c"bench".as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                c"".as_ptr(),
                &*callbacks,
                0,
                0,
            )
        };
        assert!(!component.is_null(), "fmi2Instantiate failed");
        // SAFETY: a live component.
        unsafe {
            for (vr, value) in parameters {
                assert_eq!((fmu.set_real)(component, vr, 1, value), 0, "set vr {vr}");
            }
            for (vr, value) in integers {
                assert_eq!((fmu.set_integer)(component, vr, 1, value), 0, "set vr {vr}");
            }
            assert_eq!((fmu.setup_experiment)(component, 0, 0.0, 0.0, 1, stop), 0);
            assert_eq!((fmu.enter_initialization_mode)(component), 0);
            assert_eq!((fmu.exit_initialization_mode)(component), 0);
        }
        Instance {
            fmu,
            component,
            _callbacks: callbacks,
        }
    }

    pub fn do_step(&self, t: f64, h: f64) {
        // SAFETY: a live, initialised component.
        let status = unsafe { (self.fmu.do_step)(self.component, t, h, 1) };
        assert_eq!(status, 0, "fmi2DoStep at t = {t}");
    }

    pub fn set_real(&self, vrs: &[u32], values: &[f64]) {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of equal length.
        let status = unsafe {
            (self.fmu.set_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        assert_eq!(status, 0, "fmi2SetReal");
    }

    pub fn get_real(&self, vrs: &[u32], values: &mut [f64]) {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of equal length.
        let status = unsafe {
            (self.fmu.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        assert_eq!(status, 0, "fmi2GetReal");
    }

    pub fn get_integer(&self, vrs: &[u32], values: &mut [i32]) {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of equal length.
        let status = unsafe {
            (self.fmu.get_integer)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        assert_eq!(status, 0, "fmi2GetInteger");
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: freed exactly once.
        unsafe { (self.fmu.free_instance)(self.component) }
    }
}

/// Builds the FMU binary, packages the FMU with this crate's executable and loads
/// its binary (extracted next to the archive). (`cargo bench` builds the library
/// only as an rlib: without the build here, the executable would package whatever
/// cdylib an earlier `cargo build` left, the binary of older code after a change.)
pub fn packaged() -> Fmu {
    let status = Command::new(env!("CARGO"))
        .args(["build", "--release", "--quiet", "--lib", "--manifest-path"])
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"))
        .status()
        .expect("run cargo build --lib");
    assert!(status.success(), "cargo build --release --lib failed");
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_planetary-gear"));
    let status = Command::new(&exe)
        .arg("fmu")
        .stdout(std::process::Stdio::null())
        .status()
        .expect("run planetary-gear fmu");
    assert!(status.success(), "planetary-gear fmu failed");
    let fmu_dir = exe.parent().and_then(Path::parent).unwrap().join("fmu");
    let archive = fmu_dir.join(format!("{MODEL_IDENTIFIER}.fmu"));
    // SAFETY: the FMU packaged from this crate.
    unsafe { Fmu::open(&archive, &fmu_dir.join("bench")) }
}

/// The GUID of the model description in the `.fmu` `archive`.
fn guid_of(archive: &Path) -> CString {
    let mut zip = zip::ZipArchive::new(File::open(archive).unwrap()).unwrap();
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    let start = xml.find("guid=\"").expect("a guid attribute") + "guid=\"".len();
    let end = start + xml[start..].find('"').expect("a closing quote");
    CString::new(&xml[start..end]).unwrap()
}

/// Extracts the Linux binary of the `.fmu` `archive` into `dir`.
fn extract_binary(archive: &Path, dir: &Path) -> PathBuf {
    let mut zip = zip::ZipArchive::new(File::open(archive).unwrap()).unwrap();
    let entry = format!(
        "binaries/linux64/{MODEL_IDENTIFIER}{}",
        std::env::consts::DLL_SUFFIX
    );
    let mut bytes = Vec::new();
    zip.by_name(&entry)
        .unwrap_or_else(|e| panic!("{entry} in {}: {e}", archive.display()))
        .read_to_end(&mut bytes)
        .unwrap();
    fs::create_dir_all(dir).unwrap();
    let path = dir.join(format!(
        "{MODEL_IDENTIFIER}{}",
        std::env::consts::DLL_SUFFIX
    ));
    fs::write(&path, bytes).unwrap();
    println!("FMU binary: {entry} of {}", archive.display());
    path
}
