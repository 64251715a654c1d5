//! `planetary-gear` without a subcommand: packages the FMU, then runs its default
//! experiment (0–120 s, communication step 10 ms, Weibull wind with seed 1: the
//! start values) through the FMU's C interface, as an FMI host does.
//!
//! The host side, and what it assumes:
//! - the packaged `.fmu` is unpacked into `<target>/fmu/PlanetaryGear/` and its
//!   binary is loaded with `libloading` (so the run proves the package, not just the
//!   crate); its model description must be the one this executable was built with,
//!   whose [`GUID`] is passed to `fmi2Instantiate`;
//! - the function types are those of the standard's headers (`fmi-sys` bindings);
//!   the library stays loaded as long as the function pointers taken from it
//!   ([`Api`] owns both);
//! - the instance is owned by `Instance`, which frees it exactly once (also on
//!   errors); no `fmi2FMUstate` is created;
//! - the logger: `fmi2CallbackLogger` is C-variadic, which stable Rust cannot define.
//!   `log_message` is a non-variadic `extern "C"` function with one extra
//!   `*const c_char` parameter, transmuted to the variadic type. This FMU calls its
//!   logger with the format `"%s"` and exactly one `const char*` argument; on the
//!   x86-64 System V ABI (linux64, the platform packaged here) a variadic pointer
//!   argument travels in the same register as a sixth non-variadic pointer
//!   parameter, so the call is ABI-compatible. Any other format is printed verbatim
//!   without reading the argument;
//! - communication points as [`super::reference::communication_points`] computes
//!   them, with step sizes `t_{k+1} − t_k`, so the run matches the `reference`
//!   subcommand bit for bit.
//!
//! Writes `out/default_experiment.csv` and `out/default_experiment.png` and returns
//! a summary (FMU, GUID, wall time, realtime factor, output ranges, turbine regions,
//! contact loss) for the executable to print.

use std::ffi::{c_char, c_void, CStr, CString};
use std::fmt::Write as _;
use std::fs::{self, File};
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::analysis::csv::CsvWriter;
use crate::analysis::plot::{save_png, Labels, Panel, Points, Series};
use crate::fmu::variables::{default_experiment, vr, Variables, GUID};
use crate::load::{Region, TurbineCurve};
use crate::model::modes::natural_frequencies;
use crate::model::{Derived, PLANETS};
use fmi2_export::abi::{
    fmi2Boolean, fmi2CallbackFunctions, fmi2CallbackLogger, fmi2CoSimulation, fmi2Component,
    fmi2ComponentEnvironment, fmi2False, fmi2Real, fmi2Status, fmi2String, fmi2True, fmi2Type,
    fmi2ValueReference,
};
use libloading::Library;

use super::columns::{fmu_outputs, output_header};
use super::interrupt::{self, Pending};
use super::output::OutputFiles;
use super::package::{self, MODEL_DESCRIPTION_ENTRY};
use super::progress::Progress;
use super::reference::communication_points;
use super::BoxError;

// The function types of `fmi2FunctionTypes.h` that are called here, in the C types of
// `fmi2_export::abi` (whose tests check them against the `fmi-sys` bindings).
type Instantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
type SetupExperiment = unsafe extern "C" fn(
    fmi2Component,
    fmi2Boolean,
    fmi2Real,
    fmi2Real,
    fmi2Boolean,
    fmi2Real,
) -> fmi2Status;
type ComponentCall = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
type DoStep = unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
type GetReal = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2Real,
) -> fmi2Status;
type FreeInstance = unsafe extern "C" fn(fmi2Component);
/// The variadic logger type without its `Option`.
type VariadicLogger = <fmi2CallbackLogger as IntoIterator>::Item;

/// The fmi2 functions the default experiment calls, and the library they live in.
pub struct Api {
    instantiate: Instantiate,
    setup_experiment: SetupExperiment,
    enter_initialization_mode: ComponentCall,
    exit_initialization_mode: ComponentCall,
    do_step: DoStep,
    get_real: GetReal,
    terminate: ComponentCall,
    free_instance: FreeInstance,
    /// Keeps the functions above valid; dropped last.
    _library: Library,
}

impl Api {
    /// Loads the FMU binary at `path`.
    ///
    /// # Safety
    /// `path` is an FMI 2.0 binary whose exported `fmi2…` symbols have the types of
    /// the standard's headers (loading runs its initialisers).
    pub unsafe fn load(path: &Path) -> Result<Api, BoxError> {
        // SAFETY: by the contract.
        let library = unsafe { Library::new(path) }
            .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        unsafe fn symbol<T: Copy>(library: &Library, name: &str) -> Result<T, BoxError> {
            let c_name = format!("{name}\0");
            // SAFETY: the caller states the symbol's type.
            let symbol = unsafe { library.get::<T>(c_name.as_bytes()) }
                .map_err(|e| format!("the FMU does not export {name}: {e}"))?;
            Ok(*symbol)
        }
        // SAFETY: the types are those of the standard (contract of `load`).
        unsafe {
            Ok(Api {
                instantiate: symbol(&library, "fmi2Instantiate")?,
                setup_experiment: symbol(&library, "fmi2SetupExperiment")?,
                enter_initialization_mode: symbol(&library, "fmi2EnterInitializationMode")?,
                exit_initialization_mode: symbol(&library, "fmi2ExitInitializationMode")?,
                do_step: symbol(&library, "fmi2DoStep")?,
                get_real: symbol(&library, "fmi2GetReal")?,
                terminate: symbol(&library, "fmi2Terminate")?,
                free_instance: symbol(&library, "fmi2FreeInstance")?,
                _library: library,
            })
        }
    }
}

/// The name of an `fmi2Status`.
fn status_name(status: fmi2Status) -> &'static str {
    match status {
        0 => "OK",
        1 => "Warning",
        2 => "Discard",
        3 => "Error",
        4 => "Fatal",
        5 => "Pending",
        _ => "unknown status",
    }
}

/// `text` as a Rust string ("" for null).
///
/// # Safety
/// `text` is null or NUL-terminated.
unsafe fn text<'a>(text: fmi2String) -> std::borrow::Cow<'a, str> {
    if text.is_null() {
        "".into()
    } else {
        // SAFETY: non-null and NUL-terminated by the contract.
        unsafe { CStr::from_ptr(text) }.to_string_lossy()
    }
}

/// The logger given to the FMU, as a non-variadic function (see the module docs):
/// prints `[status] instance (category): message` to standard error.
///
/// # Safety
/// The strings are null or NUL-terminated; `argument` is read only when `format` is
/// exactly `"%s"`, and must then be null or NUL-terminated.
unsafe extern "C" fn log_message(
    _environment: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    format: fmi2String,
    argument: *const c_char,
) {
    // SAFETY: by the contract.
    unsafe {
        let format_text = text(format);
        let message = if format_text == "%s" {
            text(argument)
        } else {
            format_text
        };
        // Never a panic here: it would unwind into the FMU's C frames.
        super::console::eprint_line(&format!(
            "[{}] {} ({}): {message}",
            status_name(status),
            text(instance),
            text(category)
        ));
    }
}

/// The callbacks passed to `fmi2Instantiate`: the logger, calloc/free, no
/// step-finished callback (steps are synchronous), no environment.
pub fn callbacks() -> fmi2CallbackFunctions {
    type Plain = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        *const c_char,
    );
    let plain: Plain = log_message;
    // SAFETY: a non-variadic function with one trailing pointer parameter called as
    // `(…, "%s", const char*)` receives that pointer as its sixth argument on the
    // calling conventions this is packaged for (see the module docs).
    let logger = unsafe { std::mem::transmute::<Plain, VariadicLogger>(plain) };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: Some(libc::calloc),
        freeMemory: Some(libc::free),
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut::<c_void>(),
    }
}

/// An FMU instance, freed with `fmi2FreeInstance` when dropped.
struct Instance<'a> {
    api: &'a Api,
    component: fmi2Component,
    /// Passed to `fmi2Instantiate`; must outlive the instance.
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the component came from fmi2Instantiate and is freed only here.
        unsafe { (self.api.free_instance)(self.component) }
    }
}

/// Refuses a status other than OK or Warning.
fn check(status: fmi2Status, call: &str) -> Result<(), BoxError> {
    match status {
        0 | 1 => Ok(()),
        _ => Err(format!(
            "{call} returned fmi2{} (the FMU's log above says why)",
            status_name(status)
        )
        .into()),
    }
}

/// `path` as a `file://` URI (bytes outside the unreserved set percent-encoded).
fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    for &b in path.as_os_str().as_encoded_bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}

/// Unpacks the FMU into `dir` (replacing what was there) and checks that its model
/// description is the one this executable knows. The archive is extracted into a
/// temporary sibling directory first, so a failed unpacking leaves `dir` as it was.
/// A `dir` that exists and holds no model description (so is no earlier unpacking)
/// is refused, not replaced.
fn unpack(fmu: &Path, dir: &Path) -> Result<(), BoxError> {
    let name = dir
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("unpacked");
    let partial = dir.with_file_name(format!(".{name}.partial-{}", std::process::id()));
    // Removed when `unpack` returns, unless renamed into place by then.
    let pending = Pending::new();
    pending.tree(&partial);
    let extract = || -> Result<(), BoxError> {
        let mut archive = zip::ZipArchive::new(File::open(fmu)?)?;
        archive
            .extract(&partial)
            .map_err(|e| format!("cannot unpack {}: {e}", fmu.display()))?;
        let description = fs::read_to_string(partial.join(MODEL_DESCRIPTION_ENTRY))?;
        if description != crate::fmu::variables::MODEL_DESCRIPTION {
            return Err(format!(
                "{} holds another model description than this executable's",
                fmu.display()
            )
            .into());
        }
        Ok(())
    };
    extract()?;
    // An earlier unpacking is replaced: moved aside, the new one moved in, then the
    // old removed, so that no moment holds neither. Anything else of that name is
    // left alone.
    let aside = dir.with_file_name(format!(".{name}.old-{}", std::process::id()));
    // Held over the renames: an interrupt waits until `dir` is back or replaced.
    let _held = interrupt::hold();
    if dir.exists() {
        if !dir.join(MODEL_DESCRIPTION_ENTRY).is_file() {
            return Err(format!(
                "{} exists and is not an unpacked FMU (no {MODEL_DESCRIPTION_ENTRY}): \
                 move it away, it is where the FMU is unpacked",
                dir.display()
            )
            .into());
        }
        fs::rename(dir, &aside).map_err(|e| format!("cannot move {} aside: {e}", dir.display()))?;
    }
    if let Err(e) = fs::rename(&partial, dir) {
        let _ = fs::rename(&aside, dir); // the earlier unpacking back, if there was one
        return Err(format!("cannot create {}: {e}", dir.display()).into());
    }
    let _ = fs::remove_dir_all(&aside);
    Ok(())
}

/// The recorded run: time and every FMU output ([`output_header`]), one row per
/// communication point.
struct Run {
    rows: Vec<Vec<f64>>,
    t_rated: f64,
    omega_rated: f64,
    wall_seconds: f64,
}

/// Runs the default experiment on the FMU binary at `binary`, writing `csv`.
fn simulate(
    binary: &Path,
    resources: &Path,
    mut csv: CsvWriter<File>,
    csv_path: &Path,
) -> Result<Run, BoxError> {
    // SAFETY: the binary is the FMU packaged from this crate's cdylib.
    let api = unsafe { Api::load(binary)? };
    let vrs: Vec<u32> = fmu_outputs().map(|v| v.value_reference).collect();

    let start = default_experiment::START_TIME;
    let stop = default_experiment::STOP_TIME;
    let step = default_experiment::STEP_SIZE;
    let began = Instant::now();
    let name = c"default_experiment";
    let guid = CString::new(GUID)?;
    let resource_uri = CString::new(file_uri(resources))?;
    let callbacks = Box::new(callbacks());
    // SAFETY: valid NUL-terminated strings and callbacks that outlive the instance.
    let component = unsafe {
        (api.instantiate)(
            name.as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            resource_uri.as_ptr(),
            &*callbacks,
            fmi2False,
            fmi2False,
        )
    };
    if component.is_null() {
        return Err("fmi2Instantiate returned null (the FMU's log above says why)".into());
    }
    let instance = Instance {
        api: &api,
        component,
        _callbacks: callbacks,
    };
    let c = instance.component;
    let mut rows = Vec::new();
    let mut read = |t: f64| -> Result<(), BoxError> {
        let mut row = vec![0.0; 1 + vrs.len()];
        row[0] = t;
        // SAFETY: `vrs` and `row[1..]` have the same length.
        check(
            unsafe { (api.get_real)(c, vrs.as_ptr(), vrs.len(), row[1..].as_mut_ptr()) },
            "fmi2GetReal",
        )?;
        csv.write_values(&row)?;
        rows.push(row);
        Ok(())
    };
    let mut rated = [0.0; 2];
    // SAFETY: a live component; argument arrays of matching lengths.
    unsafe {
        check(
            (api.setup_experiment)(
                c,
                fmi2True,
                default_experiment::TOLERANCE,
                start,
                fmi2True,
                stop,
            ),
            "fmi2SetupExperiment",
        )?;
        check(
            (api.enter_initialization_mode)(c),
            "fmi2EnterInitializationMode",
        )?;
        check(
            (api.exit_initialization_mode)(c),
            "fmi2ExitInitializationMode",
        )?;
        let rated_vrs = [vr::real::T_RATED, vr::real::OMEGA_RATED];
        check(
            (api.get_real)(c, rated_vrs.as_ptr(), 2, rated.as_mut_ptr()),
            "fmi2GetReal",
        )?;
    }
    read(start)?;
    let mut t = start;
    let points: Vec<f64> = communication_points(start, step, stop).collect();
    let progress = Progress::new("default experiment", "steps", points.len() as u64);
    for next in points {
        // SAFETY: a live component in the state stepComplete.
        check(
            unsafe { (api.do_step)(c, t, next - t, fmi2True) },
            &format!("fmi2DoStep at t = {t}"),
        )?;
        t = next;
        read(t)?;
        progress.inc(1);
    }
    progress.finish();
    // SAFETY: a live component.
    check(unsafe { (api.terminate)(c) }, "fmi2Terminate")?;
    drop(instance);
    let wall_seconds = began.elapsed().as_secs_f64();
    csv.finish()
        .map_err(|e| format!("cannot write {}: {e}", csv_path.display()))?;
    Ok(Run {
        rows,
        t_rated: rated[0],
        omega_rated: rated[1],
        wall_seconds,
    })
}

/// Column `name` of the run (`time` or an FMU output).
fn column(run: &Run, name: &str) -> Vec<f64> {
    let i = if name == "time" {
        0
    } else {
        1 + fmu_outputs()
            .position(|v| v.name == name)
            .expect("an FMU output")
    };
    run.rows.iter().map(|r| r[i]).collect()
}

/// The four stacked panels: wind; carrier torque and speed (per unit of rated); the
/// displacements of the first sun–planet and ring–planet meshes (as points: they
/// oscillate at the mesh frequency, above the sampling rate's Nyquist limit); the
/// forces of those meshes.
fn plot(run: &Run, path: &Path) -> Result<(), BoxError> {
    let time = column(run, "time");
    let scaled = |name: &str, factor: f64| -> Vec<f64> {
        column(run, name).iter().map(|x| x * factor).collect()
    };
    let v = column(run, "v");
    let torque = scaled("T_c", 1.0 / run.t_rated);
    let speed = scaled("omega_c", 1.0 / run.omega_rated);
    let (x_sp, x_rp) = (scaled("x_sp1", 1e6), scaled("x_rp1", 1e6));
    let (f_sp, f_rp) = (scaled("F_sp1", 1e-3), scaled("F_rp1", 1e-3));
    let both_times = [time.as_slice(), time.as_slice()].concat();
    let displacements = [x_sp.as_slice(), x_rp.as_slice()].concat();
    let classes: Vec<usize> = (0..2).flat_map(|c| vec![c; time.len()]).collect();
    let line = |name, y| Series { name, x: &time, y };
    let wind = [line("v", &v)];
    let carrier = [
        line("T_c / T_rated", &torque),
        line("omega_c / omega_rated", &speed),
    ];
    let forces = [line("F_sp1", &f_sp), line("F_rp1", &f_rp)];
    let panels = [
        Panel::Lines {
            labels: Labels {
                title: "Weibull wind (seed 1)",
                x: "t [s]",
                y: "v [m/s]",
            },
            series: &wind,
        },
        Panel::Lines {
            labels: Labels {
                title: "Carrier torque and speed",
                x: "t [s]",
                y: "per unit of rated",
            },
            series: &carrier,
        },
        Panel::Scatter {
            labels: Labels {
                title: "Relative mesh displacements (every communication point)",
                x: "t [s]",
                y: "x [um]",
            },
            points: Points {
                x: &both_times,
                y: &displacements,
                class: Some(&classes),
                class_names: &["x_sp1", "x_rp1"],
                radius: 1,
            },
        },
        Panel::Lines {
            labels: Labels {
                title: "Dynamic mesh forces",
                x: "t [s]",
                y: "F [kN]",
            },
            series: &forces,
        },
    ];
    save_png(path, (1400, 1800), (4, 1), &panels)?;
    Ok(())
}

/// Minimum, mean and maximum.
fn min_mean_max(values: &[f64]) -> (f64, f64, f64) {
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mean = values.iter().sum::<f64>() / values.len() as f64;
    (min, mean, max)
}

/// The summary of the run.
fn summarise(run: &Run, fmu: &Path) -> String {
    let mut out = String::new();
    let simulated = default_experiment::STOP_TIME - default_experiment::START_TIME;
    let _ = writeln!(out, "FMU        {}", fmu.display());
    let _ = writeln!(out, "GUID       {GUID}");
    let _ = writeln!(
        out,
        "run        {simulated} s of simulated time, {} communication points of {} s, \
         through the FMU's C interface",
        run.rows.len(),
        default_experiment::STEP_SIZE
    );
    let _ = writeln!(
        out,
        "wall time  {:.3} s (realtime factor {:.1}: simulated / wall time)",
        run.wall_seconds,
        simulated / run.wall_seconds
    );
    let _ = writeln!(
        out,
        "{:<10} {:>14} {:>14} {:>14}",
        "output", "min", "mean", "max"
    );
    for (name, unit, factor) in [
        ("v", "m/s", 1.0),
        ("T_c", "kN.m", 1e-3),
        ("F_sp1", "kN", 1e-3),
        ("F_rp1", "kN", 1e-3),
    ] {
        let (min, mean, max) = min_mean_max(&column(run, name));
        let _ = writeln!(
            out,
            "{:<10} {:>14.3} {:>14.3} {:>14.3}",
            format!("{name} [{unit}]"),
            min * factor,
            mean * factor,
            max * factor
        );
    }
    // The run uses the start values, so these are the FMU's parameters.
    let params = Variables::default().params;
    let curve = TurbineCurve::new(&params);
    let v = column(run, "v");
    let share = |count: usize, total: usize| 100.0 * count as f64 / total as f64;
    let regions = [
        (Region::BelowCutIn, "below cut-in"),
        (Region::PartialLoad, "partial load"),
        (Region::Rated, "rated"),
        (Region::AboveCutOut, "above cut-out"),
    ]
    .map(|(region, name)| {
        let count = v.iter().filter(|&&v| curve.region(v) == region).count();
        format!("{name} {:.1} %", share(count, v.len()))
    });
    let _ = writeln!(out, "regions    {}", regions.join(", "));
    let in_gap = |prefix: &str, b: f64| {
        let mut count = 0;
        let mut total = 0;
        for i in 1..=3 {
            let x = column(run, &format!("{prefix}{i}"));
            count += x.iter().filter(|x| x.abs() <= b).count();
            total += x.len();
        }
        share(count, total)
    };
    let _ = writeln!(
        out,
        "contact    loss (|x| <= b, inside the backlash) at {:.2} % of the sun-planet and \
         {:.2} % of the ring-planet mesh samples",
        in_gap("x_sp", params.b_sp),
        in_gap("x_rp", params.b_rp)
    );
    if let Ok(derived) = Derived::new(&params) {
        let modes: Vec<String> = natural_frequencies(&params, &derived, PLANETS)[1..]
            .iter()
            .map(|f| format!("{f:.1}"))
            .collect();
        let _ = writeln!(
            out,
            "modes      elastic natural frequencies (mean stiffness, no backlash): {} Hz; \
             the mesh frequency ran up to {:.1} Hz",
            modes.join(", "),
            column(run, "f_mesh").iter().copied().fold(0.0, f64::max)
        );
    }
    out
}

/// `planetary-gear` without a subcommand: returns what it wrote and the summary.
pub fn run() -> Result<String, BoxError> {
    let packaged = package::package(&package::default_dir()?)?;
    let unpacked = packaged.path.with_extension("");
    unpack(&packaged.path, &unpacked)?;
    let binary: PathBuf = unpacked.join(&packaged.binary_entry);
    let mut files = OutputFiles::begin(Path::new("out"))?;
    let (csv, csv_path) = files.csv("default_experiment.csv", &output_header())?;
    let png = files.file("default_experiment.png")?;
    let run = simulate(&binary, &unpacked.join("resources"), csv, &csv_path)?;
    plot(&run, &png.temp)?;
    files.commit()?;
    Ok(format!(
        "{}\nwrote {} and {}\n{}",
        package::describe(&packaged),
        csv_path.display(),
        png.target.display(),
        summarise(&run, &packaged.path).trim_end()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmu::exports;

    #[test]
    fn the_function_types_are_those_of_the_exports() {
        let _: Instantiate = exports::fmi2Instantiate;
        let _: SetupExperiment = exports::fmi2SetupExperiment;
        let _: [ComponentCall; 3] = [
            exports::fmi2EnterInitializationMode,
            exports::fmi2ExitInitializationMode,
            exports::fmi2Terminate,
        ];
        let _: DoStep = exports::fmi2DoStep;
        let _: GetReal = exports::fmi2GetReal;
        let _: FreeInstance = exports::fmi2FreeInstance;
    }

    #[test]
    fn file_uris_are_percent_encoded() {
        assert_eq!(file_uri(Path::new("/a b/ü")), "file:///a%20b/%C3%BC");
    }

    #[test]
    fn unpacking_replaces_an_earlier_unpacking_and_nothing_else() {
        use std::io::Write as _;
        let root = std::env::temp_dir().join(format!("pg-unpack-{}", std::process::id()));
        let _ = fs::remove_dir_all(&root);
        fs::create_dir_all(&root).unwrap();
        let fmu = root.join("PlanetaryGear.fmu");
        let mut zip = zip::ZipWriter::new(File::create(&fmu).unwrap());
        zip.start_file(
            MODEL_DESCRIPTION_ENTRY,
            zip::write::SimpleFileOptions::default(),
        )
        .unwrap();
        zip.write_all(crate::fmu::variables::MODEL_DESCRIPTION.as_bytes())
            .unwrap();
        zip.finish().unwrap();
        let dir = root.join("PlanetaryGear");
        let entries = || -> Vec<String> {
            let mut names: Vec<String> = fs::read_dir(&root)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            names.sort();
            names
        };
        // Fresh, then over an earlier unpacking (whose stale file goes).
        unpack(&fmu, &dir).unwrap();
        fs::write(dir.join("stale"), "x").unwrap();
        unpack(&fmu, &dir).unwrap();
        assert!(dir.join(MODEL_DESCRIPTION_ENTRY).is_file() && !dir.join("stale").exists());
        assert_eq!(entries(), ["PlanetaryGear", "PlanetaryGear.fmu"]);
        // A directory of that name that is no unpacked FMU is refused, kept as it was.
        fs::remove_dir_all(&dir).unwrap();
        fs::create_dir(&dir).unwrap();
        fs::write(dir.join("precious"), "keep").unwrap();
        let error = unpack(&fmu, &dir).unwrap_err().to_string();
        assert!(error.contains("is not an unpacked FMU"), "{error}");
        assert_eq!(fs::read_to_string(dir.join("precious")).unwrap(), "keep");
        assert_eq!(entries(), ["PlanetaryGear", "PlanetaryGear.fmu"]);
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn statuses_other_than_ok_and_warning_are_refused() {
        assert!(check(0, "f").is_ok() && check(1, "f").is_ok());
        assert!(check(3, "f").unwrap_err().to_string().contains("fmi2Error"));
    }
}
