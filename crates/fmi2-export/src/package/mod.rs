//! The `.fmu` archive (feature `package`).
//!
//! An FMU is a zip archive (deflate) of what an FMI 2.0 host needs:
//! - `modelDescription.xml`: the description the code generator wrote, byte for byte;
//! - `binaries/<platform>/<modelIdentifier>.<ext>` ([`binary_entry`]): the FMU's
//!   `cdylib`, found next to the running executable and packaged only if it
//!   carries the build ID of the running tool's sources ([`read_cdylib`]);
//! - `documentation/index.html`: a page the FMU writes (with the helpers of [`html`]).
//!
//! [`write_archive`] writes the entries in this order without timestamps (zip's 1980
//! default), so packaging the same build twice gives the same bytes.
//!
//! [`write_fmu`] is the whole packaging step of an FMU's packaging tool: it finds the
//! `cdylib`, writes the documentation page ([`documentation`]: a description
//! paragraph and the variable tables) and writes the archive to a temporary file
//! renamed on success, so that a failure never destroys an existing `.fmu`.
//!
//! [`main_with`] is the whole `main` of such a tool.

pub mod html;

use std::ffi::OsString;
use std::fs::{self, File};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

use crate::variables::VariableInfo;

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
/// `cargo build` with the same profile. (Private: a packaging tool reads it through
/// [`read_cdylib`], which checks its build ID.)
fn cdylib(lib_name: &str) -> Result<PathBuf, Error> {
    use std::env::consts::{DLL_PREFIX, DLL_SUFFIX};
    let exe = std::env::current_exe()
        .map_err(|e| format!("cannot locate the running executable: {e}"))?;
    let dir = exe
        .parent()
        .ok_or_else(|| format!("{} has no parent directory", exe.display()))?;
    let path = dir.join(format!("{DLL_PREFIX}{lib_name}{DLL_SUFFIX}"));
    if !path.is_file() {
        let build = format!("{} --lib", build_command(dir));
        return Err(format!(
            "the FMU binary {} is missing; build it with `{build}` (the same profile as this \
             executable; `-p PACKAGE` for a member of a workspace)",
            path.display()
        )
        .into());
    }
    Ok(path)
}

/// The bytes of the `cdylib` of `lib_name` next to the running executable (built
/// by the same `cargo build` with the same profile), checked to carry
/// `build_id`, the build ID of the running packaging tool (the generated
/// `BUILD_ID`, `fmi2_export::build::sources`): a `cdylib` without it was built from
/// other sources than the tool (`cargo run` and `cargo build --bin` rebuild only the
/// library's `rlib`), and packaging it would put the binary of other code into the
/// FMU.
pub fn read_cdylib(lib_name: &str, build_id: &str) -> Result<Vec<u8>, Error> {
    let path = cdylib(lib_name)?;
    let bytes = fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    check_build_id(&path, &bytes, build_id)?;
    Ok(bytes)
}

/// Whether `binary` (the file at `path`) carries `build_id`; the error says how to
/// rebuild it.
fn check_build_id(path: &Path, binary: &[u8], build_id: &str) -> Result<(), Error> {
    let id = build_id.as_bytes();
    if !id.is_empty() && binary.windows(id.len()).any(|w| w == id) {
        return Ok(());
    }
    let build = build_command(path.parent().unwrap_or(path));
    Err(format!(
        "the FMU binary {} was built from other sources than this executable (it lacks \
         this build's ID {build_id}: `cargo run` and `cargo build --bin` rebuild the library \
         only for the executable); build both with `{build}` (the same profile as this \
         executable; `-p PACKAGE` for a member of a workspace) and package again",
        path.display()
    )
    .into())
}

/// The `cargo build` command of the profile whose output directory is `dir`
/// (`<target>/debug`: the dev profile; any other: `--release`).
fn build_command(dir: &Path) -> &'static str {
    if dir.file_name().and_then(|n| n.to_str()) == Some("debug") {
        "cargo build"
    } else {
        "cargo build --release"
    }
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
pub fn write_archive(
    mut file: File,
    contents: &Contents<'_>,
) -> Result<Vec<(String, usize)>, Error> {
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
    // Built in memory, then written: a `ZipWriter` dropped after a failed write to the
    // file itself would print its own Debug message beside ours.
    let mut zip = ZipWriter::new(std::io::Cursor::new(Vec::new()));
    for (name, bytes, mode) in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .unix_permissions(mode);
        zip.start_file(name, options)?;
        zip.write_all(bytes)?;
    }
    let archive = zip.finish()?.into_inner();
    file.write_all(&archive)?;
    file.sync_all()?;
    Ok(entries
        .iter()
        .map(|(name, bytes, _)| (name.to_string(), bytes.len()))
        .collect())
}

/// What an FMU's packaging tool knows of its FMU (mostly the generated constants of
/// its `model_description.rs`).
#[derive(Clone, Copy, Debug)]
pub struct FmuFiles<'a> {
    /// The model identifier: the archive's name (`<id>.fmu`) and the binary's.
    pub model_identifier: &'a str,
    /// The model description's `version`.
    pub model_version: &'a str,
    /// The model description's GUID.
    pub guid: &'a str,
    /// The packaged model description (GUID filled in).
    pub model_description: &'a str,
    /// The crate name of the FMU's library (`my_fmu` for `libmy_fmu.so`), whose
    /// `cdylib` is found next to the running executable ([`read_cdylib`]).
    pub library: &'a str,
    /// The build ID of the library's sources (the generated `BUILD_ID`), which that
    /// `cdylib` must carry ([`read_cdylib`]).
    pub build_id: &'a str,
    /// The generated variable table, for the documentation's tables.
    pub variables: &'a [VariableInfo],
    /// One paragraph of HTML describing the model (the page's text before the
    /// tables; without the enclosing `<p>`).
    pub description_html: &'a str,
}

/// The documentation page of `fmu`: title, version, GUID and build ID, the description
/// paragraph and the variable tables ([`html::variable_tables`]).
pub fn documentation(fmu: &FmuFiles<'_>) -> String {
    let id = html::escape(fmu.model_identifier);
    let mut page = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{id} — FMU documentation</title>\n<style>{style}</style>\n\
         </head>\n<body>\n<h1>{id}</h1>\n\
         <p class=\"meta\">FMI 2.0 Co-Simulation · version {version} · GUID \
         <code>{guid}</code> · build <code>{build}</code></p>\n<p>{description}</p>\n",
        style = html::STYLE,
        version = html::escape(fmu.model_version),
        guid = html::escape(fmu.guid),
        build = html::escape(fmu.build_id),
        description = fmu.description_html,
    );
    html::variable_tables(&mut page, fmu.variables);
    page.push_str("</body>\n</html>\n");
    page
}

/// Packages `fmu` as `dir/<model_identifier>.fmu` with the `cdylib` of
/// [`FmuFiles::library`] built beside the running executable from the same sources
/// ([`read_cdylib`]; see [`write_fmu_with_binary`]); returns the path written.
pub fn write_fmu(dir: &Path, fmu: &FmuFiles<'_>) -> Result<PathBuf, Error> {
    let binary = read_cdylib(fmu.library, fmu.build_id)?;
    write_fmu_with_binary(dir, fmu, &binary)
}

/// The `main` of the packaging tool `tool` of `fmu` (`tool [DIR]`): packages it with
/// [`write_fmu`] in the directory of the one argument, by default `<target>/fmu`
/// ([`target_dir`]), and prints `wrote PATH (GUID ...)`; `-h` or `--help` prints the
/// usage. On failure, or for arguments it does not take ([`request`]), prints the
/// error after `tool: ` to stderr and returns [`ExitCode::FAILURE`].
pub fn main_with(tool: &str, fmu: &FmuFiles<'_>) -> ExitCode {
    let args: Vec<OsString> = std::env::args_os().skip(1).collect();
    let usage = format!(
        "usage: {tool} [DIR]   writes DIR/{}.fmu (default DIR: <target>/fmu)",
        fmu.model_identifier
    );
    let written = match request(&args) {
        Ok(Request::Help) => {
            // (Not `println!`, which panics on a closed or full standard output.)
            let _ = writeln!(std::io::stdout(), "{usage}");
            return ExitCode::SUCCESS;
        }
        Ok(Request::Package(Some(dir))) => write_fmu(&dir, fmu),
        Ok(Request::Package(None)) => target_dir().and_then(|t| write_fmu(&t.join("fmu"), fmu)),
        Err(e) => Err(format!("{e}\n{usage}").into()),
    };
    match written {
        Ok(path) => {
            let _ = writeln!(
                std::io::stdout(),
                "wrote {} (GUID {})",
                path.display(),
                fmu.guid
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "{tool}: {e}");
            ExitCode::FAILURE
        }
    }
}

/// What a packaging tool's command line asks for.
#[derive(Debug, PartialEq)]
pub enum Request {
    /// `-h` or `--help`: the usage.
    Help,
    /// The `.fmu`, into the directory given, or the default one.
    Package(Option<PathBuf>),
}

/// The request of a packaging tool's arguments (after the program name): none, one
/// directory, or `-h`/`--help`. Anything else beginning with `-` is an unknown
/// option, and a second argument is refused (a typo must not become a directory).
pub fn request(args: &[OsString]) -> Result<Request, String> {
    match args {
        [] => Ok(Request::Package(None)),
        [one] if one == "-h" || one == "--help" => Ok(Request::Help),
        [one] if one.to_string_lossy().starts_with('-') => Err(format!(
            "unknown option {} (the one argument is the output directory; for a \
             directory whose name begins with `-`, write ./{})",
            one.to_string_lossy(),
            one.to_string_lossy()
        )),
        [one] => Ok(Request::Package(Some(PathBuf::from(one)))),
        _ => Err(format!(
            "{} arguments, but the tool takes at most one, the output directory",
            args.len()
        )),
    }
}

/// Packages `fmu` with the shared library `binary` as `dir/<model_identifier>.fmu`
/// (creating `dir`); returns the path written. The archive is written to
/// `dir/.<model_identifier>.fmu.partial-<process ID>` (two packaging runs at once do
/// not write into one file), synced and renamed over the `.fmu` only
/// when complete: on any failure the partial file is removed and an existing `.fmu`
/// is left untouched.
pub fn write_fmu_with_binary(
    dir: &Path,
    fmu: &FmuFiles<'_>,
    binary: &[u8],
) -> Result<PathBuf, Error> {
    let id = fmu.model_identifier;
    let binary_entry = binary_entry(id)?;
    let documentation = documentation(fmu);
    let contents = Contents {
        model_description: fmu.model_description,
        binary_entry: &binary_entry,
        binary,
        documentation: &documentation,
    };
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let path = dir.join(format!("{id}.fmu"));
    let partial = dir.join(format!(".{id}.fmu.partial-{}", std::process::id()));
    let written = File::create(&partial)
        .map_err(Into::into)
        .and_then(|f| write_archive(f, &contents))
        .and_then(|_| fs::rename(&partial, &path).map_err(Into::into));
    if let Err(e) = written {
        let _ = fs::remove_file(&partial);
        return Err(format!("cannot write {}: {e}", path.display()).into());
    }
    Ok(path)
}

#[cfg(test)]
mod tests {
    use std::io::Read as _;

    use super::*;

    const XML: &str = "<?xml version=\"1.0\"?><fmiModelDescription/>";

    fn files(id: &str) -> FmuFiles<'_> {
        FmuFiles {
            model_identifier: id,
            model_version: "1.2.3",
            guid: "{0000}",
            model_description: XML,
            library: "no_such_library",
            build_id: "0123456789abcdef",
            variables: &[],
            description_html: "A <em>test</em> model.",
        }
    }

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("fmi2-export-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn the_archive_holds_the_description_the_binary_and_the_page() {
        let dir = scratch("archive");
        let path = write_fmu_with_binary(&dir, &files("Toy"), b"\x7fELF binary").unwrap();
        assert_eq!(path, dir.join("Toy.fmu"));
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1, "only Toy.fmu");
        let mut zip = zip::ZipArchive::new(File::open(&path).unwrap()).unwrap();
        let names: Vec<String> = zip.file_names().map(str::to_string).collect();
        let binary = binary_entry("Toy").unwrap();
        assert_eq!(
            names,
            [
                MODEL_DESCRIPTION_ENTRY,
                binary.as_str(),
                DOCUMENTATION_ENTRY
            ]
        );
        #[cfg(all(target_os = "linux", target_arch = "x86_64"))]
        assert_eq!(binary, "binaries/linux64/Toy.so");
        let read = |zip: &mut zip::ZipArchive<File>, name: &str| {
            let mut bytes = Vec::new();
            zip.by_name(name).unwrap().read_to_end(&mut bytes).unwrap();
            bytes
        };
        assert_eq!(read(&mut zip, MODEL_DESCRIPTION_ENTRY), XML.as_bytes());
        assert_eq!(read(&mut zip, &binary), b"\x7fELF binary");
        let page = String::from_utf8(read(&mut zip, DOCUMENTATION_ENTRY)).unwrap();
        assert!(page.contains("<h1>Toy</h1>"));
        assert!(page.contains("<p>A <em>test</em> model.</p>"));
        assert!(page.contains("version 1.2.3") && page.contains("<code>{0000}</code>"));
        assert!(page.contains("build <code>0123456789abcdef</code>"));
        assert!(page.contains("<h2>Variables</h2>"));
        // Packaging the same inputs again gives the same bytes.
        let first = fs::read(&path).unwrap();
        write_fmu_with_binary(&dir, &files("Toy"), b"\x7fELF binary").unwrap();
        assert_eq!(fs::read(&path).unwrap(), first);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_packaging_tool_takes_one_directory_or_asks_for_help() {
        let args = |a: &[&str]| -> Vec<OsString> { a.iter().map(OsString::from).collect() };
        assert_eq!(request(&args(&[])), Ok(Request::Package(None)));
        assert_eq!(
            request(&args(&["out/fmu"])),
            Ok(Request::Package(Some(PathBuf::from("out/fmu"))))
        );
        assert_eq!(request(&args(&["--help"])), Ok(Request::Help));
        assert_eq!(request(&args(&["-h"])), Ok(Request::Help));
        let unknown = request(&args(&["--out"])).unwrap_err();
        assert!(unknown.contains("unknown option --out"), "{unknown}");
        let two = request(&args(&["a", "b"])).unwrap_err();
        assert!(two.contains("2 arguments"), "{two}");
    }

    #[test]
    fn a_failed_write_leaves_an_existing_fmu_untouched() {
        let dir = scratch("failure");
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("Toy.fmu");
        fs::write(&path, b"the previous archive").unwrap();
        // The temporary file cannot be created: a directory has its name.
        fs::create_dir(dir.join(format!(".Toy.fmu.partial-{}", std::process::id()))).unwrap();
        let err = write_fmu_with_binary(&dir, &files("Toy"), b"binary").unwrap_err();
        assert!(err.to_string().contains("Toy.fmu"), "{err}");
        assert_eq!(fs::read(&path).unwrap(), b"the previous archive");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_missing_library_is_an_error_naming_it() {
        let dir = scratch("missing");
        let err = write_fmu(&dir, &files("Toy")).unwrap_err();
        assert!(err.to_string().contains("no_such_library"), "{err}");
        assert!(!dir.join("Toy.fmu").exists());
    }

    #[test]
    fn a_binary_without_the_build_id_is_refused_with_the_command_that_rebuilds_it() {
        let id = "0123456789abcdef";
        let release = Path::new("target/release/libtoy.so");
        let carrying = b"\x7fELF ... build 0123456789abcdef ...".as_slice();
        assert!(check_build_id(release, carrying, id).is_ok());
        let stale = b"\x7fELF ... build 0123456789abcdee ...".as_slice();
        let err = check_build_id(release, stale, id).unwrap_err().to_string();
        assert!(err.contains("target/release/libtoy.so"), "{err}");
        assert!(err.contains(id), "{err}");
        assert!(err.contains("`cargo build --release`"), "{err}");
        let debug = Path::new("target/debug/libtoy.so");
        let err = check_build_id(debug, stale, id).unwrap_err().to_string();
        assert!(err.contains("`cargo build`"), "{err}");
        // An empty ID is in every binary: it proves nothing and is refused.
        assert!(check_build_id(release, carrying, "").is_err());
    }
}
