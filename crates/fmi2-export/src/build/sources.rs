//! The build ID: a fingerprint of the sources an FMU's library is built from.
//!
//! `cargo build` builds a library's `cdylib` (the FMU binary) only when it is asked
//! for; `cargo run` or `cargo build --bin TOOL` rebuilds the library as the `rlib`
//! its executables link and leaves an older `cdylib` in place. A packaging tool
//! run after such a build would package the binary of older sources without
//! noticing. So the generator hands the library a build ID (the generated
//! constant `BUILD_ID`), which its exported `fmi2Instantiate` carries (it logs it),
//! and the packaging tool, which carries the same constant, packages a `cdylib`
//! only if its bytes contain it ([`crate::package::read_cdylib`]).
//!
//! The ID is the first 16 hexadecimal digits of the SHA-256 of the sources, in a
//! fixed order, each as its path relative to the package (with `/`), its length
//! and its bytes:
//! - the package's `Cargo.toml`, `build.rs`, model description and every file
//!   under `src/`;
//! - the workspace's `Cargo.lock` (the first one found from the package upwards),
//!   which pins the versions of the registry dependencies;
//! - for every dependency given by `path = "…"` in a `Cargo.toml` (recursively),
//!   its `Cargo.toml`, `build.rs` and every file under its `src/`.
//!
//! Paths are taken lexically relative to the package, so the ID does not depend on
//! where the sources lie: the same sources give the same ID on every machine, and
//! packaging stays reproducible. A file included from elsewhere (`include_bytes!`
//! of `../assets/…`) is not part of it. Cargo reruns the build script (and so
//! recomputes the ID) when any of these paths changes (`rerun-if-changed`).

use std::fs;
use std::path::{Component, Path, PathBuf};

use sha2::{Digest, Sha256};

/// The build ID of the package in `package_dir` whose model description is
/// `model_description` (relative to the package), and the paths (relative to the
/// package) a build script must watch so that the ID stays that of the sources.
pub fn build_id(
    package_dir: &Path,
    model_description: &str,
) -> Result<(String, Vec<String>), String> {
    let mut watched = Vec::new();
    let mut crates = vec![PathBuf::new()];
    let mut seen = Vec::new();
    while let Some(dir) = crates.pop() {
        if seen.contains(&dir) {
            continue;
        }
        let manifest = dir.join("Cargo.toml");
        let text = fs::read_to_string(package_dir.join(&manifest))
            .map_err(|e| format!("error: cannot read {}: {e}", manifest.display()))?;
        for dependency in path_dependencies(&text) {
            let dependency = normalize(&dir.join(dependency));
            if package_dir.join(&dependency).join("Cargo.toml").is_file() {
                crates.push(dependency);
            }
        }
        for part in ["Cargo.toml", "build.rs", "src"] {
            let path = dir.join(part);
            if package_dir.join(&path).exists() {
                watched.push(path);
            }
        }
        seen.push(dir);
    }
    watched.push(PathBuf::from(model_description));
    if let Some(lock) = workspace_lock(package_dir) {
        watched.push(lock);
    }

    let mut files = Vec::new();
    for path in &watched {
        collect_files(package_dir, path, &mut files)?;
    }
    files.sort();
    files.dedup();
    let mut hasher = Sha256::new();
    for file in &files {
        let bytes = fs::read(package_dir.join(file))
            .map_err(|e| format!("error: cannot read {}: {e}", file.display()))?;
        let name = slashed(file);
        hasher.update((name.len() as u64).to_le_bytes());
        hasher.update(name.as_bytes());
        hasher.update((bytes.len() as u64).to_le_bytes());
        hasher.update(&bytes);
    }
    let digest = hasher.finalize();
    let id = digest[..8].iter().map(|b| format!("{b:02x}")).collect();
    Ok((id, watched.iter().map(|p| slashed(p)).collect()))
}

/// The values of `path = "…"` keys in a `Cargo.toml` (of inline tables and of
/// `[dependencies.NAME]` tables alike; a `path` of a target such as `[[bin]]`
/// names a file, which the caller skips).
fn path_dependencies(manifest: &str) -> Vec<&str> {
    let mut paths = Vec::new();
    for line in manifest.lines() {
        let line = line.split('#').next().unwrap_or("");
        let mut rest = line;
        while let Some(at) = rest.find("path") {
            let before = rest[..at].chars().next_back();
            let after = rest[at + 4..].trim_start();
            rest = &rest[at + 4..];
            if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '-') {
                continue;
            }
            let Some(value) = after.strip_prefix('=') else {
                continue;
            };
            let value = value.trim_start();
            if let Some(quoted) = value.strip_prefix('"') {
                if let Some(end) = quoted.find('"') {
                    paths.push(&quoted[..end]);
                }
            }
        }
    }
    paths
}

/// `path` without `.` and with each `name/..` removed (leading `..` kept).
fn normalize(path: &Path) -> PathBuf {
    let mut out: Vec<Component<'_>> = Vec::new();
    for part in path.components() {
        match part {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out.iter().collect()
}

/// The first `Cargo.lock` from the package upwards, relative to the package.
fn workspace_lock(package_dir: &Path) -> Option<PathBuf> {
    let absolute = package_dir.canonicalize().ok()?;
    let mut relative = PathBuf::new();
    for dir in absolute.ancestors() {
        if dir.join("Cargo.lock").is_file() {
            return Some(relative.join("Cargo.lock"));
        }
        relative.push("..");
    }
    None
}

/// Appends the files at `path` (the file itself, or every file below the
/// directory), relative to `package_dir`; a missing path adds nothing.
fn collect_files(package_dir: &Path, path: &Path, files: &mut Vec<PathBuf>) -> Result<(), String> {
    let full = package_dir.join(path);
    if full.is_file() {
        files.push(path.to_path_buf());
    } else if full.is_dir() {
        let entries = fs::read_dir(&full)
            .map_err(|e| format!("error: cannot list {}: {e}", path.display()))?;
        for entry in entries {
            let entry = entry.map_err(|e| format!("error: cannot list {}: {e}", path.display()))?;
            collect_files(package_dir, &path.join(entry.file_name()), files)?;
        }
    }
    Ok(())
}

/// `path` with `/` between its components, whatever the platform's separator.
fn slashed(path: &Path) -> String {
    let parts: Vec<_> = path
        .components()
        .map(|c| c.as_os_str().to_string_lossy())
        .collect();
    parts.join("/")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fresh directory under the system's temporary directory.
    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("fmi2-export-sources-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn write(path: &Path, text: &str) {
        fs::create_dir_all(path.parent().unwrap()).unwrap();
        fs::write(path, text).unwrap();
    }

    /// A workspace with the FMU package `fmu/` depending on `../helper`.
    fn workspace(name: &str) -> PathBuf {
        let root = scratch(name);
        write(&root.join("Cargo.lock"), "# lock\n");
        write(
            &root.join("fmu/Cargo.toml"),
            "[package]\nname = \"fmu\"\n[[bin]]\npath = \"src/main.rs\"\n\
             [dependencies]\nhelper = { version = \"1\", path = \"../helper\" } # shared code\n",
        );
        write(&root.join("fmu/src/lib.rs"), "pub fn f() {}\n");
        write(&root.join("fmu/src/main.rs"), "fn main() {}\n");
        write(
            &root.join("fmu/modelDescription.xml"),
            "<fmiModelDescription/>\n",
        );
        write(&root.join("fmu/tests/t.rs"), "#[test] fn t() {}\n");
        write(
            &root.join("helper/Cargo.toml"),
            "[package]\nname = \"helper\"\n",
        );
        write(&root.join("helper/src/lib.rs"), "pub fn g() {}\n");
        root
    }

    #[test]
    fn path_dependencies_are_found_in_inline_and_dotted_tables() {
        let manifest = "[dependencies]\na = { path = \"../a\", features = [\"x\"] }\n\
                        b = { version = \"1\", path=\"b\" }\nxpath = \"no\"\n\
                        # c = { path = \"commented\" }\n[dependencies.d]\npath = \"../../d\"\n";
        assert_eq!(path_dependencies(manifest), ["../a", "b", "../../d"]);
    }

    #[test]
    fn normalize_removes_inner_parent_steps_and_keeps_leading_ones() {
        assert_eq!(normalize(Path::new("a/./b/../c")), PathBuf::from("a/c"));
        assert_eq!(
            normalize(Path::new("../x/../../y")),
            PathBuf::from("../../y")
        );
    }

    #[test]
    fn the_id_covers_the_package_its_path_dependencies_and_the_lock_only() {
        let root = workspace("covers");
        let package = root.join("fmu");
        let (id, watched) = build_id(&package, "modelDescription.xml").unwrap();
        assert_eq!(id.len(), 16);
        assert!(id.bytes().all(|b| b.is_ascii_hexdigit()));
        assert_eq!(
            watched,
            [
                "Cargo.toml",
                "src",
                "../helper/Cargo.toml",
                "../helper/src",
                "modelDescription.xml",
                "../Cargo.lock"
            ]
        );
        // Unchanged sources: the same ID.
        assert_eq!(build_id(&package, "modelDescription.xml").unwrap().0, id);
        // A test, outside the library's sources: the same ID.
        write(&package.join("tests/t.rs"), "#[test] fn t2() {}\n");
        assert_eq!(build_id(&package, "modelDescription.xml").unwrap().0, id);
        // Each source changes it.
        let edits = [
            ("fmu/src/lib.rs", "pub fn f2() {}\n"),
            ("fmu/src/new/deep.rs", "\n"),
            ("fmu/modelDescription.xml", "<fmiModelDescription />\n"),
            ("fmu/build.rs", "fn main() {}\n"),
            ("helper/src/lib.rs", "pub fn g2() {}\n"),
            ("Cargo.lock", "# lock 2\n"),
        ];
        let mut ids = vec![id];
        for (file, text) in edits {
            write(&root.join(file), text);
            let id = build_id(&package, "modelDescription.xml").unwrap().0;
            assert!(!ids.contains(&id), "{file} did not change the ID");
            ids.push(id);
        }
        // The same sources elsewhere: the same ID.
        let copy = workspace("covers-copy");
        for (file, text) in edits {
            write(&copy.join(file), text);
        }
        assert_eq!(
            build_id(&copy.join("fmu"), "modelDescription.xml")
                .unwrap()
                .0,
            *ids.last().unwrap()
        );
        fs::remove_dir_all(root).unwrap();
        fs::remove_dir_all(copy).unwrap();
    }

    #[test]
    fn a_package_without_a_manifest_is_an_error() {
        let dir = scratch("no-manifest");
        let message = build_id(&dir, "modelDescription.xml").unwrap_err();
        assert!(
            message.starts_with("error: cannot read Cargo.toml"),
            "{message}"
        );
        fs::remove_dir_all(dir).unwrap();
    }
}
