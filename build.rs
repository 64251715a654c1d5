//! Build script: checks `modelDescription/modelDescription.xml`, computes its GUID and
//! generates the Rust side of the FMU interface (see `build/codegen.rs`).
//!
//! Writes to `OUT_DIR`: `modelDescription.xml` (the description to package, GUID filled
//! in), `model_description.rs` (included by `src/fmi/variables.rs`) and
//! `parameter_ranges.rs` (the declared parameter ranges, included by
//! `src/model/ranges.rs`). An inconsistent
//! description stops the build with an `error:` message naming the problem.

#[path = "build/codegen.rs"]
mod codegen;
#[path = "build/fmi_types.rs"]
mod fmi_types;
#[path = "build/model_description.rs"]
mod model_description;

use std::path::Path;
use std::{env, fs};

const SOURCE: &str = "modelDescription/modelDescription.xml";

/// File name of the generated Rust source in `OUT_DIR` (see `src/fmi/variables.rs`).
const RUST_FILE: &str = "model_description.rs";

/// File name of the generated parameter ranges in `OUT_DIR` (see `src/model/ranges.rs`).
const RANGES_FILE: &str = "parameter_ranges.rs";

fn main() {
    println!("cargo:rerun-if-changed={SOURCE}");
    println!("cargo:rerun-if-changed=build");
    println!("cargo:rerun-if-changed=build.rs");
    let source = fs::read_to_string(SOURCE)
        .unwrap_or_else(|err| panic!("error: cannot read {SOURCE}: {err}"));
    let generated =
        codegen::generate(&source).unwrap_or_else(|message| panic!("{SOURCE}: {message}"));
    let package_version = env::var("CARGO_PKG_VERSION").unwrap_or_default();
    if generated.description.version.as_deref() != Some(package_version.as_str()) {
        panic!(
            "error: {SOURCE}: version {:?} differs from the crate version {package_version:?}",
            generated.description.version
        );
    }
    let out_dir = env::var("OUT_DIR").expect("error: OUT_DIR is not set");
    let out_dir = Path::new(&out_dir);
    for (file, text) in [
        (codegen::XML_FILE, &generated.xml),
        (RUST_FILE, &generated.rust),
        (RANGES_FILE, &generated.ranges),
    ] {
        let path = out_dir.join(file);
        fs::write(&path, text)
            .unwrap_or_else(|err| panic!("error: cannot write {}: {err}", path.display()));
    }
}
