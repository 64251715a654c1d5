//! The watchdog and the run's counters.
//!
//! Every fuzzed call runs through [`timed`], which records its start; a thread
//! checks every 50 ms and, if one call has run longer than the watchdog time
//! (`FMI_FUZZ_WATCHDOG` seconds, default 20: on a loaded machine a call at the
//! default step budget was measured at up to 2 s), prints the sequence's seed and the call
//! and ends the process (a hang cannot be interrupted from inside). The longest call
//! is reported with the counts.

use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use crate::oracle::F;

static EPOCH: OnceLock<Instant> = OnceLock::new();
/// Start of the running call in µs since `EPOCH` plus one (0: no call running).
static STARTED: AtomicU64 = AtomicU64::new(0);
static SEED: AtomicU64 = AtomicU64::new(0);
static CALL: AtomicUsize = AtomicUsize::new(0);
static CALL_NAMES: OnceLock<std::sync::Mutex<Vec<String>>> = OnceLock::new();

fn micros() -> u64 {
    EPOCH.get_or_init(Instant::now).elapsed().as_micros() as u64
}

/// The watchdog time.
pub fn limit() -> Duration {
    let seconds = std::env::var("FMI_FUZZ_WATCHDOG")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .unwrap_or(20.0);
    Duration::from_secs_f64(seconds)
}

/// Starts the watchdog thread (once per process).
pub fn start() {
    static STARTED_ONCE: OnceLock<()> = OnceLock::new();
    STARTED_ONCE.get_or_init(|| {
        micros();
        let limit = limit();
        std::thread::spawn(move || loop {
            std::thread::sleep(Duration::from_millis(50));
            let started = STARTED.load(Ordering::Acquire);
            if started != 0 && micros().saturating_sub(started - 1) > limit.as_micros() as u64 {
                let names = CALL_NAMES.get().map(|m| m.lock().unwrap().clone());
                let call = names
                    .and_then(|n| n.get(CALL.load(Ordering::Relaxed)).cloned())
                    .unwrap_or_default();
                eprintln!(
                    "fuzzer watchdog: {call} of sequence {} has run for more than {limit:?}",
                    SEED.load(Ordering::Relaxed)
                );
                std::process::exit(3);
            }
        });
    });
}

/// Runs `call` (the function `f` of sequence `seed`) under the watchdog.
pub fn timed<R>(seed: u64, f: F, call: impl FnOnce() -> R) -> R {
    let names = CALL_NAMES.get_or_init(Default::default);
    let name = format!("{f:?}");
    {
        let mut names = names.lock().unwrap();
        let index = names.iter().position(|n| *n == name).unwrap_or_else(|| {
            names.push(name);
            names.len() - 1
        });
        CALL.store(index, Ordering::Relaxed);
    }
    SEED.store(seed, Ordering::Relaxed);
    let t0 = micros();
    STARTED.store(t0 + 1, Ordering::Release);
    let r = call();
    STARTED.store(0, Ordering::Release);
    let took = micros() - t0;
    if took > LONGEST.fetch_max(took, Ordering::Relaxed) {
        *LONGEST_CALL.lock().unwrap() = format!("{f:?} of sequence {seed}");
    }
    r
}

/// Which call took longest.
pub static LONGEST_CALL: std::sync::Mutex<String> = std::sync::Mutex::new(String::new());

/// The longest call so far [µs].
pub static LONGEST: AtomicU64 = AtomicU64::new(0);

/// Counts of one run and the first violations.
#[derive(Default, Debug)]
pub struct Stats {
    pub sequences: u64,
    pub calls: u64,
    /// Calls per function and status.
    pub by_status: BTreeMap<(String, u32), u64>,
    pub refusals: u64,
    pub non_atomic: u64,
    pub fatal: u64,
    pub non_finite: u64,
    pub failed_steps: u64,
    pub discarded_steps: u64,
    pub replays: u64,
    pub replay_mismatches: u64,
    pub violations: u64,
    /// The first violations, with the seed of their sequence.
    pub first: Vec<String>,
}

impl Stats {
    pub fn count(&mut self, f: F, status: u32) {
        self.calls += 1;
        *self
            .by_status
            .entry((format!("{f:?}"), status))
            .or_default() += 1;
    }

    pub fn violation(&mut self, seed: u64, what: String) {
        self.violations += 1;
        if self.first.len() < 20 {
            self.first.push(format!("sequence {seed}: {what}"));
        }
    }

    /// The summary printed at the end of a run.
    pub fn summary(&self) -> String {
        let mut statuses = [0u64; 6];
        for ((_, s), n) in &self.by_status {
            statuses[(*s as usize).min(5)] += n;
        }
        format!(
            "{} sequences, {} fuzzed calls (OK {}, Warning {}, Discard {}, Error {}, Fatal {}, \
             other {}); {} refusals, {} non-atomic refusals, {} fmi2Fatal, 0 hangs (watchdog \
             {:?}, longest call {:.3} s: {}), {} non-finite outputs, {} failed and {} discarded \
             steps, {} replays with {} mismatches; {} violations",
            self.sequences,
            self.calls,
            statuses[0],
            statuses[1],
            statuses[2],
            statuses[3],
            statuses[4],
            statuses[5],
            self.refusals,
            self.non_atomic,
            self.fatal,
            limit(),
            LONGEST.load(Ordering::Relaxed) as f64 * 1e-6,
            LONGEST_CALL.lock().unwrap(),
            self.non_finite,
            self.failed_steps,
            self.discarded_steps,
            self.replays,
            self.replay_mismatches,
            self.violations
        )
    }
}
