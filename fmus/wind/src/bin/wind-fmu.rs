//! `cargo build --release -p companion-wind && target/release/wind-fmu [DIR]`:
//! packages the `Wind` FMU as `DIR/Wind.fmu` (default `<target>/fmu`): the model
//! description, the binary `binaries/linux64/Wind.so` (this crate's cdylib, which
//! `cargo build -p companion-wind` builds beside this executable; a `cargo run` of
//! this binary alone builds the library as an rlib only, and the packaging then
//! refuses the older cdylib left beside it, which lacks this build's ID) and a
//! documentation page with the variable tables, with
//! `fmi2_export::package::main_with` (the archive is written to a temporary file and
//! renamed, so a failure leaves an existing `.fmu` untouched).

use std::process::ExitCode;

use companion_wind::fmu::{
    BUILD_ID, GUID, MODEL_DESCRIPTION, MODEL_IDENTIFIER, MODEL_VERSION, VARIABLES,
};
use fmi2_export::package::{self, FmuFiles};

const DESCRIPTION: &str = "Hub-height longitudinal wind: 10-minute means from a \
    two-parameter Weibull distribution with IEC 61400-1 Kaimal turbulence of the normal \
    turbulence model (σ = I_ref (0.75 V + 5.6), L = 8.1 Λ1), synthesised per segment by \
    an inverse FFT from a ChaCha20 stream chosen by the seed and the segment: a pure \
    function of the parameters and the time, independent of the communication step.";

fn main() -> ExitCode {
    package::main_with(
        env!("CARGO_BIN_NAME"),
        &FmuFiles {
            model_identifier: MODEL_IDENTIFIER,
            model_version: MODEL_VERSION,
            guid: GUID,
            model_description: MODEL_DESCRIPTION,
            library: "companion_wind",
            build_id: BUILD_ID,
            variables: VARIABLES,
            description_html: DESCRIPTION,
        },
    )
}
