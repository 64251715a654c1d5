//! Per-step FMI overhead: `cargo bench --bench fmi_overhead`.
//!
//! Runs the same 1 ms communication steps of the default experiment (Weibull wind,
//! seed 1, start values) in this process, twice:
//! - natively: `Simulation::advance_to(t_k)`;
//! - through FMI: `fmi2DoStep(t_{k-1}, t_k − t_{k-1})` of the packaged FMU binary
//!   (`binaries/linux64/PlanetaryGear.so`, taken out of the `.fmu` that this
//!   crate's executable packages, loaded with `libloading`), without and with an
//!   `fmi2GetReal` of all 20 outputs after each step.
//!
//! Prints medians of several runs: time per 1 ms step natively and through FMI, the
//! overhead in % (target ≤ 5 %), and the time of one `fmi2GetReal` of all outputs.
//! As a check, the outputs after the last step must be bit-identical.
//!
//! Host assumptions as in the default experiment: the library outlives the function
//! pointers taken from it (both live in [`Fmu`]); the non-variadic logger is
//! transmuted to the variadic `fmi2CallbackLogger`, which is ABI-compatible on
//! x86-64 System V because the FMU logs with the format `"%s"` and exactly one
//! `const char*` argument; each instance is freed exactly once.

use std::ffi::{c_char, CStr, CString};
use std::fs::{self, File};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use fmi_sys::fmi2::{
    fmi2CallbackFunctions, fmi2CallbackLogger, fmi2Component, fmi2ComponentEnvironment,
    fmi2DoStepTYPE, fmi2EnterInitializationModeTYPE, fmi2ExitInitializationModeTYPE,
    fmi2FreeInstanceTYPE, fmi2GetRealTYPE, fmi2InstantiateTYPE, fmi2SetupExperimentTYPE,
    fmi2Status, fmi2String, fmi2Type_fmi2CoSimulation,
};
use libloading::Library;
use planetary_gear::fmu::variables::{Causality, Variables, GUID, MODEL_IDENTIFIER, VARIABLES};
use planetary_gear::simulation::Simulation;

const STEP: f64 = 1e-3;
const STEPS: usize = 2000;
const RUNS: usize = 7;

/// The bare function type of the `Option<fn>` aliases of `fmi-sys`.
trait Nullable {
    type Fn: Copy;
}

impl<F: Copy> Nullable for Option<F> {
    type Fn = F;
}

type Func<T> = <T as Nullable>::Fn;

/// The FMU's functions used here and the library they come from (dropped last).
struct Fmu {
    instantiate: Func<fmi2InstantiateTYPE>,
    setup_experiment: Func<fmi2SetupExperimentTYPE>,
    enter_initialization_mode: Func<fmi2EnterInitializationModeTYPE>,
    exit_initialization_mode: Func<fmi2ExitInitializationModeTYPE>,
    do_step: Func<fmi2DoStepTYPE>,
    get_real: Func<fmi2GetRealTYPE>,
    free_instance: Func<fmi2FreeInstanceTYPE>,
    _library: Library,
}

unsafe fn symbol<T: Copy>(library: &Library, name: &str) -> T {
    let c_name = format!("{name}\0");
    // SAFETY: the caller states the type (that of the standard's header).
    *unsafe { library.get::<T>(c_name.as_bytes()) }.unwrap_or_else(|e| panic!("{name}: {e}"))
}

impl Fmu {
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
                free_instance: symbol(&library, "fmi2FreeInstance"),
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
struct Instance<'a> {
    fmu: &'a Fmu,
    component: fmi2Component,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl<'a> Instance<'a> {
    fn new(fmu: &'a Fmu, stop: f64) -> Instance<'a> {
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
        let guid = CString::new(GUID).unwrap();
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

    fn do_step(&self, t: f64, h: f64) {
        // SAFETY: a live, initialised component.
        let status = unsafe { (self.fmu.do_step)(self.component, t, h, 1) };
        assert_eq!(status, 0, "fmi2DoStep at t = {t}");
    }

    fn get_real(&self, vrs: &[u32], values: &mut [f64]) {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of equal length.
        let status = unsafe {
            (self.fmu.get_real)(self.component, vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        assert_eq!(status, 0, "fmi2GetReal");
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: freed exactly once.
        unsafe { (self.fmu.free_instance)(self.component) }
    }
}

/// Packages the FMU with this crate's executable and extracts its binary.
fn packaged_binary() -> PathBuf {
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_planetary-gear"));
    let status = Command::new(&exe)
        .arg("fmu")
        .stdout(std::process::Stdio::null())
        .status()
        .expect("run planetary-gear fmu");
    assert!(status.success(), "planetary-gear fmu failed");
    let fmu_dir = exe.parent().and_then(Path::parent).unwrap().join("fmu");
    let archive = fmu_dir.join(format!("{MODEL_IDENTIFIER}.fmu"));
    let mut zip = zip::ZipArchive::new(File::open(&archive).unwrap()).unwrap();
    let entry = format!(
        "binaries/linux64/{MODEL_IDENTIFIER}{}",
        std::env::consts::DLL_SUFFIX
    );
    let mut bytes = Vec::new();
    zip.by_name(&entry)
        .unwrap_or_else(|e| panic!("{entry} in {}: {e}", archive.display()))
        .read_to_end(&mut bytes)
        .unwrap();
    let dir = fmu_dir.join("bench");
    fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!(
        "{MODEL_IDENTIFIER}{}",
        std::env::consts::DLL_SUFFIX
    ));
    fs::write(&path, bytes).unwrap();
    println!("FMU binary: {entry} of {}", archive.display());
    path
}

fn point(k: usize) -> f64 {
    k as f64 * STEP
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let binary = packaged_binary();
    // SAFETY: the binary packaged from this crate.
    let fmu = unsafe { Fmu::load(&binary) };
    let vrs: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.value_reference)
        .collect();
    let stop = point(STEPS);
    let variables = Variables::default();

    let native_run = || {
        let mut sim = Simulation::new(
            variables.params.clone(),
            variables.settings,
            variables.inputs,
            0.0,
        )
        .unwrap();
        let began = Instant::now();
        for k in 1..=STEPS {
            sim.advance_to(point(k)).unwrap();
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
    let fmi_run = |read_outputs: bool| {
        let instance = Instance::new(&fmu, stop);
        let mut values = vec![0.0; vrs.len()];
        let began = Instant::now();
        for k in 0..STEPS {
            let (t, next) = (point(k), point(k + 1));
            instance.do_step(t, next - t);
            if read_outputs {
                instance.get_real(&vrs, &mut values);
            }
        }
        let seconds = began.elapsed().as_secs_f64();
        instance.get_real(&vrs, &mut values);
        (seconds, values)
    };

    let mut native = Vec::new();
    let mut fmi = Vec::new();
    let mut fmi_get = Vec::new();
    let mut last = None;
    for _ in 0..RUNS {
        // Interleaved, so that drifts of the machine affect both alike.
        let (s, a) = native_run();
        native.push(s);
        let (s, b) = fmi_run(false);
        fmi.push(s);
        let (s, c) = fmi_run(true);
        fmi_get.push(s);
        let identical =
            |x: &[f64], y: &[f64]| x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits());
        assert!(
            identical(&a, &b) && identical(&a, &c),
            "FMU and core differ"
        );
        last = Some(a);
    }
    let per_step = |v: &[f64]| median(v.to_vec()) / STEPS as f64 * 1e6;
    let native_us = per_step(&native);
    let fmi_us = per_step(&fmi);
    let fmi_get_us = per_step(&fmi_get);
    let overhead = 100.0 * (fmi_us - native_us) / native_us;
    println!(
        "{STEPS} communication steps of {} ms (default experiment, adaptive solver), \
         medians of {RUNS} runs, one process:",
        STEP * 1e3
    );
    println!("  native Simulation::advance_to   {native_us:>9.3} µs per step");
    println!("  fmi2DoStep (packaged .so)       {fmi_us:>9.3} µs per step");
    println!(
        "  FMI overhead                    {overhead:>9.2} % (target ≤ 5 %), {:.3} µs per step",
        fmi_us - native_us
    );
    println!(
        "  fmi2DoStep + fmi2GetReal of {} outputs  {fmi_get_us:>9.3} µs per step ({:.3} µs per \
         fmi2GetReal)",
        vrs.len(),
        fmi_get_us - fmi_us
    );
    println!(
        "  outputs after the last step bit-identical natively and through FMI ({} values)",
        last.map_or(0, |v| v.len())
    );
}
