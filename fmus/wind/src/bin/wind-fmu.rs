//! `cargo build --release -p companion-wind && target/release/wind-fmu [DIR]`:
//! packages the `Wind` FMU as `DIR/Wind.fmu` (default `<target>/fmu`): the model
//! description, the binary `binaries/linux64/Wind.so` (this crate's cdylib, which
//! `cargo build -p companion-wind` builds beside this executable; a `cargo run` of
//! this binary alone builds the library as an rlib only) and a documentation page
//! with the variable tables. The archive is
//! written to a temporary file and renamed, so a failure leaves an existing `.fmu`
//! untouched.

use std::fs::{self, File};
use std::path::PathBuf;
use std::process::ExitCode;

use companion_wind::fmu::{GUID, MODEL_DESCRIPTION, MODEL_IDENTIFIER, MODEL_VERSION, VARIABLES};
use fmi2_export::package::html::{variable_tables, STYLE};
use fmi2_export::package::{self, Contents};

fn documentation() -> String {
    let mut html = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{MODEL_IDENTIFIER} — FMU documentation</title>\n<style>{STYLE}</style>\n\
         </head>\n<body>\n<h1>{MODEL_IDENTIFIER}</h1>\n\
         <p class=\"meta\">FMI 2.0 Co-Simulation · version {MODEL_VERSION} · GUID \
         <code>{GUID}</code></p>\n\
         <p>Hub-height longitudinal wind: 10-minute means from a two-parameter Weibull \
         distribution with IEC 61400-1 Kaimal turbulence of the normal turbulence model \
         (σ = I_ref (0.75 V + 5.6), L = 8.1 Λ1), synthesised per segment by an inverse FFT \
         from a ChaCha20 stream chosen by the seed and the segment: a pure function of \
         the parameters and the time, independent of the communication step.</p>\n"
    );
    variable_tables(&mut html, VARIABLES);
    html.push_str("</body>\n</html>\n");
    html
}

fn run() -> Result<PathBuf, Box<dyn std::error::Error>> {
    let dir = match std::env::args_os().nth(1) {
        Some(d) => PathBuf::from(d),
        None => package::target_dir()?.join("fmu"),
    };
    let library = fs::read(package::cdylib("companion_wind")?)?;
    fs::create_dir_all(&dir)?;
    let path = dir.join(format!("{MODEL_IDENTIFIER}.fmu"));
    let partial = dir.join(format!(".{MODEL_IDENTIFIER}.fmu.partial"));
    let binary_entry = package::binary_entry(MODEL_IDENTIFIER)?;
    let documentation = documentation();
    let contents = Contents {
        model_description: MODEL_DESCRIPTION,
        binary_entry: &binary_entry,
        binary: &library,
        documentation: &documentation,
    };
    let written = File::create(&partial)
        .map_err(Into::into)
        .and_then(|f| package::write_archive(f, &contents));
    if let Err(e) = written {
        let _ = fs::remove_file(&partial);
        return Err(format!("cannot write {}: {e}", path.display()).into());
    }
    fs::rename(&partial, &path)?;
    Ok(path)
}

fn main() -> ExitCode {
    match run() {
        Ok(path) => {
            println!("wrote {} (GUID {GUID})", path.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("wind-fmu: {e}");
            ExitCode::FAILURE
        }
    }
}
