//! `cargo build --release -p companion-controller && target/release/controller-fmu [DIR]`:
//! packages the `Controller` FMU as `DIR/Controller.fmu` (default `<target>/fmu`): the model
//! description, the binary `binaries/linux64/Controller.so` (this crate's cdylib, which
//! `cargo build -p companion-controller` builds beside this executable; a `cargo run` of
//! this binary alone builds the library as an rlib only, and the packaging then
//! refuses the older cdylib left beside it, which lacks this build's ID) and a
//! documentation page with the variable tables, with
//! `fmi2_export::package::main_with` (the archive is written to a temporary file and
//! renamed, so a failure leaves an existing `.fmu` untouched).

use std::process::ExitCode;

use companion_controller::fmu::{
    BUILD_ID, GUID, MODEL_DESCRIPTION, MODEL_IDENTIFIER, MODEL_VERSION, VARIABLES,
};
use fmi2_export::package::{self, FmuFiles};

const DESCRIPTION: &str = "Generator-torque and gain-scheduled collective-pitch \
    controller with the structure of the NREL 5 MW baseline controller (Jonkman et al. \
    2009, NREL/TP-500-38060, §7), re-tuned for the 1.5 MW turbine: a first-order \
    low-pass filter of the generator speed, the torque law of regions 1 to 3 with \
    torque and torque-rate limits, and a PI pitch controller with gain correction \
    1/(1 + θ/θ<sub>K</sub>), anti-windup and a pitch-rate limit. The controller is \
    sampled: it reads <code>omega_gen</code> at the start of each communication step \
    and holds the commands it computes from it until the next step.";

fn main() -> ExitCode {
    package::main_with(
        env!("CARGO_BIN_NAME"),
        &FmuFiles {
            model_identifier: MODEL_IDENTIFIER,
            model_version: MODEL_VERSION,
            guid: GUID,
            model_description: MODEL_DESCRIPTION,
            library: "companion_controller",
            build_id: BUILD_ID,
            variables: VARIABLES,
            description_html: DESCRIPTION,
        },
    )
}
