//! `cargo build --release -p companion-rotor && target/release/rotor-fmu [DIR]`:
//! packages the `Rotor` FMU as `DIR/Rotor.fmu` (default `<target>/fmu`): the model
//! description, the binary `binaries/linux64/Rotor.so` (this crate's cdylib, which
//! `cargo build -p companion-rotor` builds beside this executable; a `cargo run` of
//! this binary alone builds the library as an rlib only, and the packaging then
//! refuses the older cdylib left beside it, which lacks this build's ID) and a
//! documentation page with the variable tables, with
//! `fmi2_export::package::main_with` (the archive is written to a temporary file and
//! renamed, so a failure leaves an existing `.fmu` untouched).

use std::process::ExitCode;

use companion_rotor::fmu::{
    BUILD_ID, GUID, MODEL_DESCRIPTION, MODEL_IDENTIFIER, MODEL_VERSION, VARIABLES,
};
use fmi2_export::package::{self, FmuFiles};

const DESCRIPTION: &str = "Wind-turbine rotor of the WindPACT 1.5 MW turbine \
    (R = 35 m, rotor inertia 2 962 443.75 kg·m<sup>2</sup>, Malcolm &amp; Hansen, \
    NREL/SR-500-32495) with the power-coefficient surface Cp(λ, β) of Slootweg et al. \
    (IEEE Trans. Power Systems 18(1), 2003, eq. 3): the aerodynamic torque \
    ½ρπR<sup>2</sup>v<sup>3</sup>Cp/ω<sub>r</sub> drives the rotor inertia against the \
    main-shaft torque <code>T_shaft</code>, integrated by fixed-step RK4 with the \
    inputs held over each communication step; the rotor speed <code>omega_r</code> \
    goes to the gear model.";

fn main() -> ExitCode {
    package::main_with(
        env!("CARGO_BIN_NAME"),
        &FmuFiles {
            model_identifier: MODEL_IDENTIFIER,
            model_version: MODEL_VERSION,
            guid: GUID,
            model_description: MODEL_DESCRIPTION,
            library: "companion_rotor",
            build_id: BUILD_ID,
            variables: VARIABLES,
            description_html: DESCRIPTION,
        },
    )
}
