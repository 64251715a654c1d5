//! The packaged `.fmu` imported and run by the `fmi` crate's FMI 2.0 importer (an
//! independent host: it unpacks the archive, reads the model description with its
//! own schema and loads the binary).
//!
//! The FMU is packaged first by running this crate's executable with `fmu` (the
//! executable and the `cdylib` it packages are built by `cargo test` itself), so the
//! tests work from a clean checkout. Each instance is owned by the importer, which
//! frees its saved FMU states and the instance when dropped.

mod cli_common;

use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance, FmiStatus};
use planetary_gear::fmu::variables::{vr, Causality, BUILD_ID, GUID, VARIABLES};

const STEP: f64 = 0.01;

/// Builds the cdylib and packages the FMU once per test binary; returns its path.
/// (`cargo test` builds the library only as an rlib, so from a clean checkout the
/// FMU binary is built here, in the profile of the executable.)
fn fmu() -> &'static PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let exe = cli_common::build_fmu_binary();
        let output = Command::new(&exe)
            .arg("fmu")
            .output()
            .expect("run the planetary-gear executable");
        assert!(
            output.status.success(),
            "`planetary-gear fmu` failed: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let target = exe.parent().and_then(|p| p.parent()).expect("target dir");
        let path = target.join("fmu").join("PlanetaryGear.fmu");
        assert!(path.is_file(), "{} was not written", path.display());
        path
    })
}

fn import_fmu() -> Fmi2Import {
    fmi::import::from_path::<Fmi2Import>(fmu()).expect("import the FMU")
}

/// The value references of all outputs, in the model description's order.
fn outputs() -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.value_reference)
        .collect()
}

/// An initialised Co-Simulation instance at t = 0.
fn start(import: &Fmi2Import, name: &str, stop: f64) -> InstanceCS {
    let mut instance = import
        .instantiate_cs(name, false, false)
        .expect("instantiate");
    FmiInstance::enter_initialization_mode(&mut instance, Some(1e-6), 0.0, Some(stop))
        .expect("setup and enter initialization mode");
    FmiInstance::exit_initialization_mode(&mut instance).expect("exit initialization mode");
    instance
}

/// Steps `n` times from communication point `k0`, returning the outputs after each.
fn run(instance: &mut InstanceCS, k0: usize, n: usize) -> Vec<Vec<f64>> {
    let vrs = outputs();
    (k0..k0 + n)
        .map(|k| {
            let t = k as f64 * STEP;
            let next = (k + 1) as f64 * STEP;
            instance.do_step(t, next - t, true).expect("fmi2DoStep");
            let mut values = vec![0.0; vrs.len()];
            instance.get_real(&vrs, &mut values).expect("fmi2GetReal");
            values
        })
        .collect()
}

fn bits(rows: &[Vec<f64>]) -> Vec<Vec<u64>> {
    rows.iter()
        .map(|r| r.iter().map(|x| x.to_bits()).collect())
        .collect()
}

#[test]
fn the_importer_reads_the_packaged_description() {
    let import = import_fmu();
    let description = import.model_description();
    assert_eq!(description.guid, GUID);
    assert_eq!(
        description
            .co_simulation
            .as_ref()
            .map(|cs| cs.model_identifier.as_str()),
        Some("PlanetaryGear")
    );
}

#[test]
fn the_packaged_binary_carries_the_build_id_of_these_sources() {
    use std::io::Read as _;
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu()).unwrap()).unwrap();
    let entry = planetary_gear::cli::package::binary_entry().unwrap();
    let mut binary = Vec::new();
    archive
        .by_name(&entry)
        .unwrap()
        .read_to_end(&mut binary)
        .unwrap();
    let id = BUILD_ID.as_bytes();
    assert_eq!(id.len(), 16);
    assert!(
        binary.windows(id.len()).any(|w| w == id),
        "{entry} lacks the build ID {BUILD_ID}"
    );
}

#[test]
fn a_few_hundred_steps_give_finite_plausible_outputs() {
    let import = import_fmu();
    let mut instance = start(&import, "steps", 10.0);
    let rows = run(&mut instance, 0, 300);
    let vrs = outputs();
    let index = |r: u32| vrs.iter().position(|&x| x == r).unwrap();
    for row in &rows {
        assert!(row.iter().all(|x| x.is_finite()));
        let v = row[index(vr::real::V)];
        assert!(v > 0.0 && v < 40.0, "v = {v}");
        assert!(row[index(vr::real::F_MESH)] >= 0.0);
    }
    let mut rated = [0.0];
    instance
        .get_real(&[vr::real::F_MESH_RATED], &mut rated)
        .expect("calculated parameter");
    assert!(rated[0] > 1e5, "F_mesh_rated = {}", rated[0]);
    assert_eq!(instance.last_successful_time().unwrap(), 300.0 * STEP);
    FmiInstance::terminate(&mut instance).expect("fmi2Terminate");
}

#[test]
fn a_restored_fmu_state_reruns_bit_identically() {
    let import = import_fmu();
    let mut instance = start(&import, "state", 10.0);
    run(&mut instance, 0, 50);
    let saved = instance.get_fmu_state().expect("fmi2GetFMUstate");
    let first = run(&mut instance, 50, 100);
    instance
        .set_fmu_state(&saved)
        .ok()
        .expect("fmi2SetFMUstate");
    let again = run(&mut instance, 50, 100);
    assert_eq!(bits(&first), bits(&again));

    // Through the serialized form as well.
    let bytes = instance
        .serialize_fmu_state(&saved)
        .expect("serialize the state");
    assert!(!bytes.is_empty());
    let restored = instance
        .deserialize_fmu_state(&bytes)
        .expect("deserialize the state");
    instance
        .set_fmu_state(&restored)
        .ok()
        .expect("fmi2SetFMUstate");
    let third = run(&mut instance, 50, 100);
    assert_eq!(bits(&first), bits(&third));
}

#[test]
fn two_instances_at_once_give_identical_results() {
    let import = import_fmu();
    let mut a = start(&import, "a", 10.0);
    let mut b = start(&import, "b", 10.0);
    let mut rows_a = Vec::new();
    let mut rows_b = Vec::new();
    for k in 0..200 {
        rows_a.extend(run(&mut a, k, 1));
        rows_b.extend(run(&mut b, k, 1));
    }
    assert_eq!(bits(&rows_a), bits(&rows_b));
    // And a second import (another unpacked copy, the same library) agrees too.
    let other = import_fmu();
    let mut c = start(&other, "c", 10.0);
    assert_eq!(bits(&run(&mut c, 0, 200)), bits(&rows_a));
}

/// Every parameter can be set through the importer (the coded Integers `load_source`
/// and `solver` and the related tooth numbers included: the sequentially phased
/// 22/38/98 stage of the same size): each is set to a value inside its declared
/// range and read back exactly after initialisation, and the cyclic source selected
/// this way drives the stage with its torque `T_mean (1 + a sin 2πft)`.
#[test]
fn every_parameter_is_settable_through_the_importer() {
    use planetary_gear::fmu::variables::{declared_range, VariableType};
    let import = import_fmu();
    let mut instance = import
        .instantiate_cs("parameters", false, false)
        .expect("instantiate");
    FmiInstance::enter_initialization_mode(&mut instance, None, 0.0, None)
        .expect("enter initialization mode");
    // Every value set, to be read back: (value reference, Integer?, value).
    let mut set = Vec::new();
    for v in VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let (Some(lo), Some(hi)) = declared_range(v) else {
            panic!("{} declares no range", v.name)
        };
        let integer = |x: i32| {
            assert!((lo..=hi).contains(&(x as f64)), "{}: {x}", v.name);
            (vec![x], vec![])
        };
        let (integers, reals) = match (v.name, v.var_type) {
            // Related (z_r = z_s + 2 z_p); the cyclic source is wanted.
            ("z_s", _) => integer(22),
            ("z_p", _) => integer(38),
            ("z_r", _) => integer(98),
            ("load_source", _) => integer(6),
            ("solver", _) => integer(2),
            (_, VariableType::Integer) => {
                // One above the start (one below it at the top of the range).
                let start = match v.start {
                    Some(planetary_gear::fmu::variables::Start::Integer(x)) => x,
                    other => panic!("{}: {other:?}", v.name),
                };
                integer(if start < hi as i32 {
                    start + 1
                } else {
                    start - 1
                })
            }
            _ => {
                // A value inside the range, close to the start so the set stays sound.
                let start = match v.start {
                    Some(planetary_gear::fmu::variables::Start::Real(x)) => x,
                    other => panic!("{}: {other:?}", v.name),
                };
                let x = if start < hi {
                    start + (hi - start) * 1e-3
                } else {
                    start - (start - lo) * 1e-3
                };
                (vec![], vec![x])
            }
        };
        let refused = if integers.is_empty() {
            instance.set_real(&[v.value_reference], &reals).is_err()
        } else {
            instance
                .set_integer(&[v.value_reference], &integers)
                .is_err()
        };
        assert!(!refused, "{} was refused", v.name);
        set.push((v.name, v.value_reference, integers, reals));
    }
    assert_eq!(set.len(), 47);
    FmiInstance::exit_initialization_mode(&mut instance).expect("exit initialization mode");
    for (name, vr, integers, reals) in &set {
        if integers.is_empty() {
            let mut x = [f64::NAN];
            instance.get_real(&[*vr], &mut x).expect(name);
            assert_eq!(x[0].to_bits(), reals[0].to_bits(), "{name} read back");
        } else {
            let mut x = [0];
            instance.get_integer(&[*vr], &mut x).expect(name);
            assert_eq!(x[0], integers[0], "{name} read back");
        }
    }
    let mut p = [0.0; 4];
    instance
        .get_real(
            &[
                vr::real::T_MEAN,
                vr::real::CYCLIC_AMPLITUDE,
                vr::real::CYCLIC_FREQUENCY,
                vr::real::T_C,
            ],
            &mut p,
        )
        .expect("read the cyclic parameters");
    let t = 0.25;
    instance.do_step(0.0, t, true).expect("fmi2DoStep");
    let mut torque = [0.0];
    instance
        .get_real(&[vr::real::T_C], &mut torque)
        .expect("T_c");
    let expected = p[0] * (1.0 + p[1] * (2.0 * std::f64::consts::PI * p[2] * t).sin());
    assert!(
        (torque[0] - expected).abs() < 1e-9 * expected,
        "{} vs {expected}",
        torque[0]
    );
}
