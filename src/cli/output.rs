//! The files a command writes, as one transaction: nothing is lost when a run fails.
//!
//! A command first validates everything it was given, then opens its outputs with
//! [`OutputFiles::begin`]. Every file is written to a temporary file in the target
//! directory (`.<stem>.partial-<pid>.<ext>`, the extension kept so that the PNG
//! encoder recognises it) and renamed over its target only by [`OutputFiles::commit`],
//! after the whole run succeeded. Dropping [`OutputFiles`] without committing (an error,
//! a panic) removes the temporary files and every directory `begin` created, so a
//! failed run leaves the file system as it was: existing files untouched, no empty
//! directories, no header-only CSVs.
//!
//! The rename is atomic within a directory, so a reader sees either the old or the
//! new file. A run that is killed (not failed) may leave its `.partial` files behind.

use std::fs::{self, File};
use std::path::{Path, PathBuf};

use crate::analysis::csv::CsvWriter;

use super::{io_error, CliError};

/// One output file: where it is written and where it goes on success.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputFile {
    /// The temporary file the command writes.
    pub temp: PathBuf,
    /// The file it becomes on [`OutputFiles::commit`].
    pub target: PathBuf,
}

/// The output files of one run (see the module docs).
#[derive(Debug)]
pub struct OutputFiles {
    dir: PathBuf,
    /// Directories created by [`OutputFiles::begin`], outermost first.
    created: Vec<PathBuf>,
    files: Vec<OutputFile>,
    committed: bool,
}

impl OutputFiles {
    /// Opens the output directory `dir`, creating it (and missing parents) if needed.
    pub fn begin(dir: &Path) -> Result<OutputFiles, CliError> {
        let mut missing = Vec::new();
        let mut d = dir;
        loop {
            if d.as_os_str().is_empty() || d.is_dir() {
                break;
            }
            if d.exists() {
                return Err(CliError::Usage(format!(
                    "output directory {}: {} exists and is not a directory",
                    dir.display(),
                    d.display()
                )));
            }
            missing.push(d.to_path_buf());
            match d.parent() {
                Some(p) => d = p,
                None => break,
            }
        }
        let mut outputs = OutputFiles {
            dir: dir.to_path_buf(),
            created: Vec::new(),
            files: Vec::new(),
            committed: false,
        };
        for d in missing.into_iter().rev() {
            fs::create_dir(&d).map_err(io_error(&d))?;
            outputs.created.push(d);
        }
        Ok(outputs)
    }

    /// Registers the output `name` (a file name inside the directory) and returns
    /// its temporary and target paths.
    pub fn file(&mut self, name: &str) -> Result<OutputFile, CliError> {
        let target = self.dir.join(name);
        if target.is_dir() {
            return Err(CliError::Usage(format!(
                "{} is a directory; it cannot be replaced by an output file",
                target.display()
            )));
        }
        let path = Path::new(name);
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or(name);
        let temp_name = match path.extension().and_then(|e| e.to_str()) {
            Some(ext) => format!(".{stem}.partial-{}.{ext}", std::process::id()),
            None => format!(".{stem}.partial-{}", std::process::id()),
        };
        let file = OutputFile {
            temp: self.dir.join(temp_name),
            target,
        };
        self.files.push(file.clone());
        Ok(file)
    }

    /// Registers the CSV output `name` and opens its temporary file with `header`.
    pub fn csv<S: AsRef<str>>(
        &mut self,
        name: &str,
        header: &[S],
    ) -> Result<(CsvWriter<File>, PathBuf), CliError> {
        let file = self.file(name)?;
        let header: Vec<&str> = header.iter().map(AsRef::as_ref).collect();
        let writer = CsvWriter::create(&file.temp, &header).map_err(io_error(&file.target))?;
        Ok((writer, file.target))
    }

    /// Renames every temporary file over its target; returns the targets in the
    /// order they were registered.
    pub fn commit(mut self) -> Result<Vec<PathBuf>, CliError> {
        for f in &self.files {
            fs::rename(&f.temp, &f.target).map_err(io_error(&f.target))?;
        }
        self.committed = true;
        Ok(self.files.iter().map(|f| f.target.clone()).collect())
    }
}

impl Drop for OutputFiles {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        for f in &self.files {
            let _ = fs::remove_file(&f.temp);
        }
        // Innermost first; `remove_dir` leaves a directory that is not empty.
        for d in self.created.iter().rev() {
            let _ = fs::remove_dir(d);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("pg-output-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_committed_run_replaces_its_files_and_leaves_no_temporary_files() {
        let dir = scratch("commit");
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join("a.csv"), "old\n").unwrap();
        let mut out = OutputFiles::begin(&dir).unwrap();
        let (mut csv, _) = out.csv("a.csv", &["time [s]"]).unwrap();
        csv.write_values(&[1.0]).unwrap();
        csv.finish().unwrap();
        assert_eq!(fs::read_to_string(dir.join("a.csv")).unwrap(), "old\n");
        let files = out.commit().unwrap();
        assert_eq!(files, [dir.join("a.csv")]);
        assert_eq!(
            fs::read_to_string(dir.join("a.csv")).unwrap(),
            "time [s]\n1\n"
        );
        assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_run_keeps_existing_files_and_removes_what_it_created() {
        let dir = scratch("fail");
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join("a.csv"), "old\n").unwrap();
        {
            let mut out = OutputFiles::begin(&dir.join("new/deeper")).unwrap();
            let (csv, _) = out.csv("a.csv", &["time [s]"]).unwrap();
            drop(csv);
            let mut out2 = OutputFiles::begin(&dir).unwrap();
            let (csv, _) = out2.csv("a.csv", &["time [s]"]).unwrap();
            drop(csv);
            assert!(dir.join("new/deeper").is_dir());
        }
        assert_eq!(fs::read_to_string(dir.join("a.csv")).unwrap(), "old\n");
        let left: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        assert_eq!(left, [dir.join("a.csv")]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_output_directory_that_is_a_file_is_refused() {
        let dir = scratch("notadir");
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join("f"), "x").unwrap();
        let e = OutputFiles::begin(&dir.join("f/sub"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("is not a directory"), "{e}");
        assert_eq!(fs::read_to_string(dir.join("f")).unwrap(), "x");
        fs::remove_dir_all(&dir).unwrap();
    }
}
