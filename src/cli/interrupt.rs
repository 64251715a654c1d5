//! An interrupted command (SIGINT, SIGTERM, SIGHUP) removes its partial outputs
//! before it exits, as a failed one does.
//!
//! [`watch`], called by `main` before any other thread exists, blocks the three
//! signals in the calling thread (every thread started later inherits the mask) and
//! starts one thread that waits for them with `sigwait`. On one it takes the
//! registry of pending outputs, removes every temporary file ([`Pending::file`]), every
//! temporary directory tree ([`Pending::tree`]) and every directory a run created
//! ([`Pending::dir`], if empty), says so on standard error and exits with status
//! 128 + the signal's number (130 for Ctrl-C), as a shell reports a process the
//! signal ended. A commit holds the registry while it renames ([`hold`]), so an
//! interrupt waits for it: the outputs are then all from this run or all from the
//! last. Without [`watch`] (in the tests, in a host that links the library) the
//! registry is kept all the same and the signals keep their default action.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

/// What one pending run would leave behind if it ended now.
#[derive(Debug, Default)]
struct Leftovers {
    files: Vec<PathBuf>,
    trees: Vec<PathBuf>,
    /// Outermost first.
    dirs: Vec<PathBuf>,
}

/// The pending runs' leftovers, by registration.
pub struct Registry(BTreeMap<u64, Leftovers>);

static REGISTRY: Mutex<Registry> = Mutex::new(Registry(BTreeMap::new()));
static NEXT: AtomicU64 = AtomicU64::new(0);

/// The registry, held: an interrupt waits until the guard is dropped. (A poisoned
/// lock is taken all the same: the registry is a list of paths, never half-written.)
pub fn hold() -> MutexGuard<'static, Registry> {
    REGISTRY.lock().unwrap_or_else(|e| e.into_inner())
}

/// The leftovers of one pending run, removed by an interrupt until [`Pending::done`]
/// or the drop.
#[derive(Debug)]
pub struct Pending(u64);

impl Pending {
    pub fn new() -> Pending {
        Pending(NEXT.fetch_add(1, Ordering::Relaxed))
    }

    fn add(&self, add: impl FnOnce(&mut Leftovers)) {
        add(hold().0.entry(self.0).or_default());
    }

    /// A temporary file, removed on an interrupt.
    pub fn file(&self, path: &Path) {
        self.add(|l| l.files.push(path.to_path_buf()));
    }

    /// A temporary directory, removed with its contents on an interrupt.
    pub fn tree(&self, path: &Path) {
        self.add(|l| l.trees.push(path.to_path_buf()));
    }

    /// A directory the run created (register the outermost first), removed on an
    /// interrupt if it is empty then.
    pub fn dir(&self, path: &Path) {
        self.add(|l| l.dirs.push(path.to_path_buf()));
    }

    /// Nothing is left to remove (the run committed), within a held registry.
    pub fn done(&self, registry: &mut Registry) {
        registry.0.remove(&self.0);
    }
}

impl Default for Pending {
    fn default() -> Self {
        Pending::new()
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        hold().0.remove(&self.0);
    }
}

/// Removes every pending run's leftovers.
fn remove_leftovers(registry: &mut Registry) {
    for leftovers in registry.0.values() {
        for f in &leftovers.files {
            let _ = std::fs::remove_file(f);
        }
        for t in &leftovers.trees {
            let _ = std::fs::remove_dir_all(t);
        }
        // Innermost first; `remove_dir` leaves a directory that is not empty.
        for d in leftovers.dirs.iter().rev() {
            let _ = std::fs::remove_dir(d);
        }
    }
    registry.0.clear();
}

/// Starts the watch for SIGINT, SIGTERM and SIGHUP (see the module docs). Call it
/// before any other thread is started; an error leaves the signals as they were.
#[cfg(unix)]
pub fn watch() -> std::io::Result<()> {
    // SAFETY: the signal set is initialised by sigemptyset before use; the mask is
    // changed for this thread only, before any other exists.
    let set = unsafe {
        let mut set: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut set);
        for signal in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
            libc::sigaddset(&mut set, signal);
        }
        let error = libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut());
        if error != 0 {
            return Err(std::io::Error::from_raw_os_error(error));
        }
        set
    };
    let spawned = std::thread::Builder::new()
        .name("interrupt".into())
        .spawn(move || {
            let mut signal: libc::c_int = 0;
            // SAFETY: `set` is an initialised signal set, `signal` a valid out pointer.
            while unsafe { libc::sigwait(&set, &mut signal) } != 0 {}
            let mut registry = hold();
            remove_leftovers(&mut registry);
            super::console::eprint_line(&format!(
                "interrupted (signal {signal}): the partial outputs are removed, earlier \
                 files are as they were"
            ));
            std::process::exit(128 + signal);
        });
    if let Err(e) = spawned {
        // SAFETY: as above; the signals are unblocked again.
        unsafe { libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut()) };
        return Err(e);
    }
    Ok(())
}

/// Without Unix signals there is nothing to watch.
#[cfg(not(unix))]
pub fn watch() -> std::io::Result<()> {
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leftovers_are_removed_innermost_first_and_a_done_run_is_forgotten() {
        let dir = std::env::temp_dir().join(format!("pg-interrupt-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let inner = dir.join("inner");
        std::fs::create_dir_all(inner.join("tree")).unwrap();
        std::fs::write(inner.join(".a.partial"), "x").unwrap();
        std::fs::write(inner.join("tree/file"), "x").unwrap();
        let (pending, finished) = (Pending::new(), Pending::new());
        pending.dir(&dir);
        pending.dir(&inner);
        pending.file(&inner.join(".a.partial"));
        pending.tree(&inner.join("tree"));
        std::fs::write(dir.join("kept"), "x").unwrap();
        finished.file(&dir.join("kept"));
        finished.done(&mut hold());
        let mut registry = hold();
        // Only this test's runs: others may be pending in parallel tests.
        let mine = Registry(
            [pending.0]
                .into_iter()
                .filter_map(|id| registry.0.remove(&id).map(|l| (id, l)))
                .collect(),
        );
        drop(registry);
        let mut mine = mine;
        remove_leftovers(&mut mine);
        assert!(!inner.exists(), "the emptied inner directory is removed");
        assert!(dir.join("kept").is_file(), "a finished run's file is kept");
        assert!(dir.is_dir(), "a directory that is not empty stays");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
