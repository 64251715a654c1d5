//! `cargo build --release -p companion-generator && target/release/generator-fmu [DIR]`:
//! packages the `Generator` FMU as `DIR/Generator.fmu` (default `<target>/fmu`): the model
//! description, the binary `binaries/linux64/Generator.so` (this crate's cdylib, which
//! `cargo build -p companion-generator` builds beside this executable; a `cargo run` of
//! this binary alone builds the library as an rlib only, and the packaging then
//! refuses the older cdylib left beside it, which lacks this build's ID) and a
//! documentation page with the variable tables, with
//! `fmi2_export::package::main_with` (the archive is written to a temporary file and
//! renamed, so a failure leaves an existing `.fmu` untouched).

use std::process::ExitCode;

use companion_generator::fmu::{
    BUILD_ID, GUID, MODEL_DESCRIPTION, MODEL_IDENTIFIER, MODEL_VERSION, VARIABLES,
};
use fmi2_export::package::{self, FmuFiles};

const DESCRIPTION: &str = "Generator and converter of the WindPACT 1.5 MW turbine, \
    electrical side (efficiency GenEff = 95 %, Malcolm &amp; Hansen, NREL/SR-500-32495): \
    the electromagnetic torque <code>T_em</code> follows the command <code>T_cmd</code> \
    through a first-order lag τ and is the generator's load on the gear's high-speed \
    shaft; the generator speed <code>omega_gen</code> comes from the gear FMU, which \
    carries the generator rotor's inertia (J<sub>gen</sub> = 53.036 kg·m<sup>2</sup>, \
    GenIner) rigidly on its sun. The electrical power is η T<sub>em</sub> \
    ω<sub>g</sub> (T<sub>em</sub> ω<sub>g</sub>/η when motoring); the torque and the \
    energies are integrated by fixed-step RK4 with the inputs held over each \
    communication step.";

fn main() -> ExitCode {
    package::main_with(
        env!("CARGO_BIN_NAME"),
        &FmuFiles {
            model_identifier: MODEL_IDENTIFIER,
            model_version: MODEL_VERSION,
            guid: GUID,
            model_description: MODEL_DESCRIPTION,
            library: "companion_generator",
            build_id: BUILD_ID,
            variables: VARIABLES,
            description_html: DESCRIPTION,
        },
    )
}
