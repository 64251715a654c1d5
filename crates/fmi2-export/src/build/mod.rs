//! The build-time code generator (feature `build`), for an FMU's `build.rs`.
//!
//! [`run`] reads the FMU's `modelDescription.xml` (with the GUID placeholder
//! [`GUID_PLACEHOLDER`](model_description::GUID_PLACEHOLDER)), checks it
//! ([`model_description`]), and writes to `OUT_DIR`:
//! - `modelDescription.xml`: the description to package, GUID filled in;
//! - `model_description.rs`: GUID, model identifier, value references per type
//!   (`vr::real::NAME`), the variable table, log categories, default experiment (see
//!   [`codegen`]), and the build ID `BUILD_ID` of the package's sources
//!   ([`sources`]), for `include!` in the FMU;
//! - `parameter_ranges.rs`: one [`DeclaredRange`](crate::params::DeclaredRange)
//!   constant per parameter (named like its value reference), for `include!` in a
//!   module of the model where `DeclaredRange` is in scope; the model checks its
//!   parameters with them.
//!
//! An inconsistent description stops the build with an `error:` message naming the
//! problem.

pub mod codegen;
pub mod model_description;
pub mod sources;

use std::path::Path;
use std::{env, fs};

/// File name of the generated Rust source in `OUT_DIR`.
pub const RUST_FILE: &str = "model_description.rs";

/// File name of the generated parameter ranges in `OUT_DIR`.
pub const RANGES_FILE: &str = "parameter_ranges.rs";

/// Runs the generator on `source` (a path relative to the package) from a build
/// script: checks that the description's `version` is the package's version and
/// writes the three files to `OUT_DIR`. Panics with the reason (which fails the
/// build) on any problem.
pub fn run(source: &str) {
    println!("cargo:rerun-if-changed={source}");
    let text = fs::read_to_string(source)
        .unwrap_or_else(|err| panic!("error: cannot read {source}: {err}"));
    let generated =
        codegen::generate(&text).unwrap_or_else(|message| panic!("{source}: {message}"));
    let package_version = env::var("CARGO_PKG_VERSION").unwrap_or_default();
    if generated.description.version.as_deref() != Some(package_version.as_str()) {
        panic!(
            "error: {source}: version {:?} differs from the crate version {package_version:?}",
            generated.description.version
        );
    }
    let package_dir = env::var("CARGO_MANIFEST_DIR").expect("error: CARGO_MANIFEST_DIR is not set");
    let (build_id, watched) = sources::build_id(Path::new(&package_dir), source)
        .unwrap_or_else(|message| panic!("{message}"));
    for path in watched {
        println!("cargo:rerun-if-changed={path}");
    }
    let rust = format!(
        "{}\n/// The build ID of the sources this library is built from (`fmi2_export::build::sources`):\n\
         /// the packaging tool packages a `cdylib` only if it carries the same.\n\
         pub const BUILD_ID: &str = {build_id:?};\n",
        generated.rust
    );
    let out_dir = env::var("OUT_DIR").expect("error: OUT_DIR is not set");
    let out_dir = Path::new(&out_dir);
    for (file, text) in [
        (codegen::XML_FILE, &generated.xml),
        (RUST_FILE, &rust),
        (RANGES_FILE, &generated.ranges),
    ] {
        let path = out_dir.join(file);
        fs::write(&path, text)
            .unwrap_or_else(|err| panic!("error: cannot write {}: {err}", path.display()));
    }
}
