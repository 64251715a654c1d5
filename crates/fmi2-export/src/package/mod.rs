//! The `.fmu` archive (feature `package`).
//!
//! An FMU is a zip archive (deflate) of what an FMI 2.0 host needs:
//! - `modelDescription.xml`: the description the code generator wrote, byte for byte;
//! - `binaries/<platform>/<modelIdentifier>.<ext>` ([`binary_entry`]): the FMU's
//!   `cdylib`, found next to the running executable ([`cdylib`]);
//! - `documentation/index.html`: a page the FMU writes (with the helpers of [`html`]).
//!
//! [`write_archive`] writes the entries in this order without timestamps (zip's 1980
//! default), so packaging the same build twice gives the same bytes. Where the
//! archive goes (a temporary file renamed on success, beside other files) is the
//! caller's choice.

pub mod html;

use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

/// The archive's path of the model description.
pub const MODEL_DESCRIPTION_ENTRY: &str = "modelDescription.xml";
/// The archive's path of the documentation page.
pub const DOCUMENTATION_ENTRY: &str = "documentation/index.html";

/// An error of packaging, as a message.
pub type Error = Box<dyn std::error::Error>;

/// The cargo target directory of the running executable (its grandparent:
/// `<target>/<profile>/<executable>`).
pub fn target_dir() -> Result<PathBuf, Error> {
    let exe = std::env::current_exe()
        .map_err(|e| format!("cannot locate the running executable: {e}"))?;
    exe.parent()
        .and_then(Path::parent)
        .map(Path::to_path_buf)
        .ok_or_else(|| format!("{} is not inside a cargo target directory", exe.display()).into())
}

/// The FMI 2.0 platform folder of this build (`binaries/<folder>`).
pub fn platform_folder() -> Result<&'static str, Error> {
    use std::env::consts::{ARCH, OS};
    match (OS, ARCH) {
        ("linux", "x86_64") => Ok("linux64"),
        ("linux", "x86") => Ok("linux32"),
        ("windows", "x86_64") => Ok("win64"),
        ("windows", "x86") => Ok("win32"),
        ("macos", "x86_64") => Ok("darwin64"),
        _ => Err(format!("FMI 2.0 defines no binaries folder for {OS}/{ARCH}").into()),
    }
}

/// The archive's path of the binary of `model_identifier` for this platform.
pub fn binary_entry(model_identifier: &str) -> Result<String, Error> {
    Ok(format!(
        "binaries/{}/{model_identifier}{}",
        platform_folder()?,
        std::env::consts::DLL_SUFFIX
    ))
}

/// The `cdylib` of the library `lib_name` (its crate name, `my_fmu` for
/// `libmy_fmu.so`) next to the running executable, i.e. built by the same
/// `cargo build` with the same profile.
pub fn cdylib(lib_name: &str) -> Result<PathBuf, Error> {
    use std::env::consts::{DLL_PREFIX, DLL_SUFFIX};
    let exe = std::env::current_exe()
        .map_err(|e| format!("cannot locate the running executable: {e}"))?;
    let dir = exe
        .parent()
        .ok_or_else(|| format!("{} has no parent directory", exe.display()))?;
    let path = dir.join(format!("{DLL_PREFIX}{lib_name}{DLL_SUFFIX}"));
    if !path.is_file() {
        let profile = dir.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let build = if profile == "debug" {
            "cargo build --lib"
        } else {
            "cargo build --release --lib"
        };
        return Err(format!(
            "the FMU binary {} is missing; build it with `{build}` (the same profile as this \
             executable; `-p PACKAGE` for a member of a workspace)",
            path.display()
        )
        .into());
    }
    Ok(path)
}

/// What goes into an `.fmu`.
#[derive(Clone, Copy, Debug)]
pub struct Contents<'a> {
    /// The packaged model description (GUID filled in).
    pub model_description: &'a str,
    /// The archive path of the binary ([`binary_entry`]).
    pub binary_entry: &'a str,
    /// The shared library's bytes.
    pub binary: &'a [u8],
    /// The documentation page.
    pub documentation: &'a str,
}

/// Writes the archive of `contents` to `file` and syncs it; returns the archive
/// paths and uncompressed sizes, in archive order.
pub fn write_archive(file: File, contents: &Contents<'_>) -> Result<Vec<(String, usize)>, Error> {
    let entries: [(&str, &[u8], u32); 3] = [
        (
            MODEL_DESCRIPTION_ENTRY,
            contents.model_description.as_bytes(),
            0o644,
        ),
        (contents.binary_entry, contents.binary, 0o755),
        (
            DOCUMENTATION_ENTRY,
            contents.documentation.as_bytes(),
            0o644,
        ),
    ];
    let mut zip = ZipWriter::new(file);
    for (name, bytes, mode) in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .unix_permissions(mode);
        zip.start_file(name, options)?;
        zip.write_all(bytes)?;
    }
    zip.finish()?.sync_all()?;
    Ok(entries
        .iter()
        .map(|(name, bytes, _)| (name.to_string(), bytes.len()))
        .collect())
}
