//! The files a command writes, as one transaction: nothing is lost when a run fails.
//!
//! A command first validates everything it was given, then opens its outputs with
//! [`OutputFiles::begin`]. Every file is written to a temporary file in the target
//! directory (`.<stem>.partial-<pid>.<ext>`, the extension kept so that the PNG
//! encoder recognises it) and renamed over its target only by [`OutputFiles::commit`],
//! after the whole run succeeded. Dropping [`OutputFiles`] without committing (an error,
//! a panic) removes the temporary files and every directory `begin` created (its
//! [`Pending`] registration, which an interrupt removes the same way), so a
//! failed run leaves the file system as it was: existing files untouched, no empty
//! directories, no header-only CSVs.
//!
//! The rename is atomic within a directory, so a reader sees either the old or the
//! new file. The commit is all or nothing for the set too: it first keeps every
//! existing target under a second name (a hard link, or a copy where links are not
//! supported: `.<stem>.previous-<pid>.<ext>`), then renames; if one rename fails, the
//! files already renamed get their old contents back (or are removed if they are
//! new), so the outputs are never half from this run and half from the last. An
//! interrupted run (SIGINT, SIGTERM, SIGHUP) removes its temporary files and the
//! directories it created as a failed one does ([`super::interrupt`]; a commit in
//! progress is finished or undone first); one killed by SIGKILL may leave its
//! `.partial` or `.previous` files behind.

use std::fs::{self, File};
use std::path::{Path, PathBuf};

use crate::analysis::csv::CsvWriter;

use super::interrupt::{self, Pending};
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
    files: Vec<OutputFile>,
    /// The temporary files and the directories `begin` created, removed unless the
    /// run commits.
    pending: Pending,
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
            if d.symlink_metadata().is_ok() {
                return Err(CliError::Usage(format!(
                    "output directory {}: {} is a symbolic link to nothing",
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
        let outputs = OutputFiles {
            dir: dir.to_path_buf(),
            files: Vec::new(),
            pending: Pending::new(),
        };
        for d in missing.into_iter().rev() {
            match fs::create_dir(&d) {
                Ok(()) => outputs.pending.dir(&d),
                // `x/..` exists once `x` is created.
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && d.is_dir() => {}
                Err(e) => return Err(io_error(&d)(e)),
            }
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
        if self.files.iter().any(|f| f.target == file.target) {
            return Err(CliError::Usage(format!(
                "{} is written twice by one run",
                file.target.display()
            )));
        }
        self.pending.file(&file.temp);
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

    /// Renames every temporary file over its target, all or none (see the module
    /// docs); returns the targets in the order they were registered.
    pub fn commit(self) -> Result<Vec<PathBuf>, CliError> {
        // Held to the end: an interrupt waits until the renames are done or undone.
        let mut registry = interrupt::hold();
        let mut kept: Vec<Option<PathBuf>> = Vec::with_capacity(self.files.len());
        let outcome = self.keep_previous(&mut kept).and_then(|()| {
            for (done, f) in self.files.iter().enumerate() {
                if let Err(e) = fs::rename(&f.temp, &f.target) {
                    self.roll_back(&kept[..done]);
                    return Err(io_error(&f.target)(e));
                }
            }
            Ok(())
        });
        for previous in kept.iter().flatten() {
            let _ = fs::remove_file(previous);
        }
        outcome?;
        self.pending.done(&mut registry);
        Ok(self.files.iter().map(|f| f.target.clone()).collect())
    }

    /// Keeps a second name for every existing target, in the order of the files.
    fn keep_previous(&self, kept: &mut Vec<Option<PathBuf>>) -> Result<(), CliError> {
        for f in &self.files {
            if !f.target.exists() {
                kept.push(None);
                continue;
            }
            let previous = with_marker(&f.temp, ".partial-", ".previous-");
            let _ = fs::remove_file(&previous);
            fs::hard_link(&f.target, &previous)
                .or_else(|_| fs::copy(&f.target, &previous).map(|_| ()))
                .map_err(io_error(&f.target))?;
            kept.push(Some(previous));
        }
        Ok(())
    }

    /// Undoes the renames of the first `kept.len()` files: each gets its previous
    /// contents back, or is removed if it did not exist.
    fn roll_back(&self, kept: &[Option<PathBuf>]) {
        for (f, previous) in self.files.iter().zip(kept) {
            let _ = match previous {
                Some(p) => fs::rename(p, &f.target),
                None => fs::remove_file(&f.target),
            };
        }
    }
}

/// `path` with the first `from` in its file name replaced by `to`.
fn with_marker(path: &Path, from: &str, to: &str) -> PathBuf {
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or_default();
    path.with_file_name(name.replacen(from, to, 1))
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
    fn a_commit_that_fails_halfway_keeps_every_previous_file() {
        let dir = scratch("halfway");
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join("a.csv"), "old a\n").unwrap();
        fs::write(dir.join("c.csv"), "old c\n").unwrap();
        let mut out = OutputFiles::begin(&dir).unwrap();
        for name in ["a.csv", "b.csv", "c.csv", "d.csv"] {
            let (csv, _) = out.csv(name, &["x"]).unwrap();
            csv.finish().unwrap();
        }
        // Something takes d.csv's place as a directory before the commit: its
        // rename fails after a, b and c have been renamed.
        fs::create_dir(dir.join("d.csv")).unwrap();
        assert!(out.commit().is_err());
        assert_eq!(fs::read_to_string(dir.join("a.csv")).unwrap(), "old a\n");
        assert_eq!(fs::read_to_string(dir.join("c.csv")).unwrap(), "old c\n");
        let mut left: Vec<_> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        assert_eq!(left, ["a.csv", "c.csv", "d.csv"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_file_registered_twice_is_refused() {
        let dir = scratch("twice");
        let mut out = OutputFiles::begin(&dir).unwrap();
        out.file("a.csv").unwrap();
        let e = out.file("a.csv").unwrap_err().to_string();
        assert!(e.contains("written twice"), "{e}");
        drop(out);
        assert!(!dir.exists());
    }

    #[cfg(unix)]
    #[test]
    fn a_parent_step_and_a_dangling_link_in_the_output_directory() {
        let dir = scratch("dotdot");
        fs::create_dir_all(&dir).unwrap();
        // `x/../y`: `x/..` exists once `x` is created.
        let out = OutputFiles::begin(&dir.join("x/../y")).unwrap();
        drop(out);
        assert_eq!(
            fs::read_dir(&dir).unwrap().count(),
            0,
            "created and removed"
        );
        std::os::unix::fs::symlink("nowhere", dir.join("link")).unwrap();
        let e = OutputFiles::begin(&dir.join("link"))
            .unwrap_err()
            .to_string();
        assert!(e.ends_with("link is a symbolic link to nothing"), "{e}");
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
