//! Helpers shared by the command-line tests: CSV and PNG checks, temporary output
//! directories, argument parsing and the FMU binary that `planetary-gear fmu`
//! packages.

#![allow(dead_code)]

pub mod floquet;
pub mod single_omega;

use std::path::{Path, PathBuf};

/// A test's output directory: removed when it goes out of scope, unless the test
/// is failing (then it is kept for a look, and its path printed).
pub struct OutDir(PathBuf);

impl std::ops::Deref for OutDir {
    type Target = Path;

    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for OutDir {
    fn drop(&mut self) {
        if std::thread::panicking() {
            eprintln!("test output kept in {}", self.0.display());
        } else {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// Builds the FMU binary (the crate's `cdylib`) beside the executable, in the
/// executable's profile, and returns the executable's path: `cargo test` builds the
/// library only as the executable's `rlib`, and `planetary-gear fmu` refuses a
/// `cdylib` built from other sources (as a missing one).
pub fn build_fmu_binary() -> PathBuf {
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_planetary-gear"));
    let mut build = std::process::Command::new(env!("CARGO"));
    build.args(["build", "--quiet", "--lib", "--manifest-path"]);
    build.arg(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"));
    if exe.parent().and_then(|p| p.file_name()) == Some("release".as_ref()) {
        build.arg("--release");
    }
    let status = build.status().expect("run cargo build --lib");
    assert!(status.success(), "cargo build --lib failed");
    exe
}

/// A fresh, empty output directory for one test.
pub fn out_dir(name: &str) -> OutDir {
    let dir = std::env::temp_dir().join(format!("planetary-gear-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    OutDir(dir)
}

/// Reads a CSV file: header and rows of fields, checking every row has the header's
/// number of columns.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(String::from)
        .collect();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), header.len(), "{} row {i}: {r:?}", path.display());
    }
    (header, rows)
}

/// Checks the column convention of every CSV the command line writes: each header
/// field is `name [unit]` with a non-empty name and unit (`text_columns` excepted,
/// which carry no unit), no name twice; returns the names without units.
pub fn assert_convention(path: &Path, text_columns: &[&str]) -> Vec<String> {
    let (header, _) = read_csv(path);
    let mut names = Vec::new();
    for field in &header {
        let name = if text_columns.contains(&field.as_str()) {
            field.as_str()
        } else {
            let (name, unit) = field
                .strip_suffix(']')
                .and_then(|f| f.split_once(" ["))
                .unwrap_or_else(|| panic!("{}: `{field}` is not `name [unit]`", path.display()));
            assert!(
                !name.is_empty() && !unit.is_empty(),
                "{}: `{field}`",
                path.display()
            );
            assert!(
                !name.contains(' ') && !unit.contains(' '),
                "{}: `{field}`",
                path.display()
            );
            name
        };
        assert!(
            !names.iter().any(|n| n == name),
            "{}: {name} twice",
            path.display()
        );
        names.push(name.to_string());
    }
    names
}

/// Parses column `c` of every row as a number.
pub fn column(rows: &[Vec<String>], c: usize) -> Vec<f64> {
    rows.iter()
        .map(|r| {
            r[c].parse::<f64>()
                .unwrap_or_else(|_| panic!("not a number: {}", r[c]))
        })
        .collect()
}

/// Checks the PNG signature and the image size in the IHDR chunk.
pub fn check_png(path: &Path, min_size: (u32, u32)) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert!(
        w >= min_size.0 && h >= min_size.1,
        "{}: {w}×{h}",
        path.display()
    );
}
