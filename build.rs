//! Build script: checks `modelDescription/modelDescription.xml`, computes its GUID and
//! generates the Rust side of the FMU interface with the code generator of
//! `fmi2-export` (`fmi2_export::build`): `model_description.rs` (included by
//! `src/fmu/variables.rs`), `parameter_ranges.rs` (included by `src/model/ranges.rs`)
//! and the `modelDescription.xml` to package, in `OUT_DIR`.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    fmi2_export::build::run("modelDescription/modelDescription.xml");
}
