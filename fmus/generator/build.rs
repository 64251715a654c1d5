//! Build script: checks `modelDescription.xml` and generates the FMU interface
//! (value references, variable table, GUID) with `fmi2_export::build`.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    fmi2_export::build::run("modelDescription.xml");
}
