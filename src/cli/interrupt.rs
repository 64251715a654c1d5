//! An interrupted command (SIGINT, SIGTERM, SIGHUP) removes its partial outputs
//! before it ends, as a failed one does.
//!
//! [`watch`], called by `main` before any other thread exists, blocks those of the
//! three signals that are not ignored (a signal the parent set to be ignored, as
//! `nohup` does for SIGHUP, stays ignored) in the calling thread, whose mask every
//! thread started later inherits, and starts one thread that waits for them with
//! `sigwait`. On one it first restores the signals' default action and unblocks them
//! in itself, so that a second signal ends the process at once whatever the clean-up
//! is waiting for; says so on standard error; takes the registry of pending outputs;
//! removes every temporary file ([`Pending::file`]), every temporary directory tree
//! ([`Pending::tree`]) and every directory a run created ([`Pending::dir`], if
//! empty); and raises the signal again, so that the process ends by it, as it would
//! have without the watch (a shell loop around the command stops on Ctrl-C). A commit
//! holds the registry while it renames ([`hold`]), so an interrupt waits for it: the
//! outputs are then all from this run or all from the last, and the message says
//! whether a commit of this run had completed. Without [`watch`] (in the tests, in a
//! host that links the library) the registry is kept all the same and the signals
//! keep their default action.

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

/// The pending runs' leftovers, by registration, and whether a run has committed.
pub struct Registry {
    pending: BTreeMap<u64, Leftovers>,
    committed: bool,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    pending: BTreeMap::new(),
    committed: false,
});
static NEXT: AtomicU64 = AtomicU64::new(0);

/// The registry, held: an interrupt waits until the guard is dropped. (A poisoned
/// lock is taken all the same: the registry is a list of paths, never half-written.)
pub fn hold() -> MutexGuard<'static, Registry> {
    REGISTRY.lock().unwrap_or_else(|e| e.into_inner())
}

/// The leftovers of one pending run: removed by an interrupt, and by the drop (a run
/// that failed or ended early), unless [`Pending::done`] was called. The one clean-up
/// of a failed run and of an interrupted one.
#[derive(Debug)]
pub struct Pending(u64);

impl Pending {
    pub fn new() -> Pending {
        Pending(NEXT.fetch_add(1, Ordering::Relaxed))
    }

    fn add(&self, add: impl FnOnce(&mut Leftovers)) {
        add(hold().pending.entry(self.0).or_default());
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

    /// Nothing is left to remove: the run committed its outputs (within a held
    /// registry).
    pub fn done(&self, registry: &mut Registry) {
        registry.pending.remove(&self.0);
        registry.committed = true;
    }
}

impl Default for Pending {
    fn default() -> Self {
        Pending::new()
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        // Removed within the held registry, so that an interrupt cannot end the
        // process between forgetting the leftovers and removing them.
        let mut registry = hold();
        if let Some(leftovers) = registry.pending.remove(&self.0) {
            leftovers.remove();
        }
    }
}

impl Leftovers {
    fn remove(&self) {
        for f in &self.files {
            let _ = std::fs::remove_file(f);
        }
        for t in &self.trees {
            let _ = std::fs::remove_dir_all(t);
        }
        // Innermost first; `remove_dir` leaves a directory that is not empty.
        for d in self.dirs.iter().rev() {
            let _ = std::fs::remove_dir(d);
        }
    }
}

/// Removes every pending run's leftovers.
#[cfg(any(unix, test))]
fn remove_leftovers(registry: &mut Registry) {
    for leftovers in registry.pending.values() {
        leftovers.remove();
    }
    registry.pending.clear();
}

/// Starts the watch for SIGINT, SIGTERM and SIGHUP (see the module docs). Call it
/// before any other thread is started; an error leaves the signals as they were.
#[cfg(unix)]
pub fn watch() -> std::io::Result<()> {
    use std::mem::MaybeUninit;
    // SAFETY: the signal sets are initialised by sigemptyset before use; sigaction
    // with a null new action only reads the current one; the mask is changed for
    // this thread only, before any other exists, and restored on failure.
    unsafe {
        let mut set = MaybeUninit::<libc::sigset_t>::uninit();
        libc::sigemptyset(set.as_mut_ptr());
        let mut set = set.assume_init();
        for signal in WATCHED {
            let mut current = MaybeUninit::<libc::sigaction>::uninit();
            if libc::sigaction(signal, std::ptr::null(), current.as_mut_ptr()) == 0
                && current.assume_init().sa_sigaction != libc::SIG_IGN
            {
                libc::sigaddset(&mut set, signal);
            }
        }
        let mut previous = MaybeUninit::<libc::sigset_t>::uninit();
        let error = libc::pthread_sigmask(libc::SIG_BLOCK, &set, previous.as_mut_ptr());
        if error != 0 {
            return Err(std::io::Error::from_raw_os_error(error));
        }
        let previous = previous.assume_init();
        let spawned = std::thread::Builder::new()
            .name("interrupt".into())
            .spawn(move || wait_and_clean_up(set));
        if let Err(e) = spawned {
            libc::pthread_sigmask(libc::SIG_SETMASK, &previous, std::ptr::null_mut());
            return Err(e);
        }
    }
    Ok(())
}

/// The signals [`watch`] waits for.
#[cfg(unix)]
const WATCHED: [libc::c_int; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];

/// The interrupt thread: waits for a signal of `set`, then cleans up and ends the
/// process by that signal (see the module docs).
#[cfg(unix)]
fn wait_and_clean_up(set: libc::sigset_t) {
    let mut signal: libc::c_int = 0;
    // SAFETY: `set` is an initialised signal set, `signal` a valid out pointer;
    // signal(2) and pthread_sigmask with a valid set; raise(3) of a signal whose
    // action is the default ends the process.
    unsafe {
        while libc::sigwait(&set, &mut signal) != 0 {}
        for s in WATCHED {
            if libc::sigismember(&set, s) == 1 {
                libc::signal(s, libc::SIG_DFL);
            }
        }
        // From here a second signal ends the process at once.
        libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut());
        let mut registry = hold();
        let message = if registry.committed {
            format!(
                "interrupted (signal {signal}): the partial outputs are removed; the files \
                 this run had completed are in place"
            )
        } else {
            format!(
                "interrupted (signal {signal}): the partial outputs are removed, earlier \
                 files are as they were"
            )
        };
        super::console::eprint_line(&message);
        remove_leftovers(&mut registry);
        libc::raise(signal);
        std::process::exit(128 + signal);
    }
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
        assert!(hold().committed, "a done run has committed");
        // Only this test's runs: others may be pending in parallel tests.
        let mut mine = Registry {
            pending: hold()
                .pending
                .remove(&pending.0)
                .map(|l| (pending.0, l))
                .into_iter()
                .collect(),
            committed: false,
        };
        assert!(
            !hold().pending.contains_key(&finished.0),
            "a done run is forgotten"
        );
        remove_leftovers(&mut mine);
        assert!(!inner.exists(), "the emptied inner directory is removed");
        assert!(dir.join("kept").is_file(), "a finished run's file is kept");
        assert!(dir.is_dir(), "a directory that is not empty stays");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
