//! A seeded random call-sequence fuzzer of the packaged FMU binary.
//!
//! Each sequence instantiates the FMU and makes random calls — every function of
//! the FMI 2.0 Co-Simulation interface, in any state, with null pointers, wrong and
//! unknown value references, NaN, ±inf, subnormal, huge and random-bit values,
//! extreme parameter sets, absurd times and step sizes, and FMU states saved,
//! serialized, truncated, mutated and re-checksummed — checking the invariants of
//! `sequence.rs` after every call (status allowed by the state table, a refused call
//! leaves the instance's digest unchanged, a watchdog on every call, finite outputs,
//! bit-identical replays after save/restore and serialize/deserialize).
//!
//! - `short_run` (in the normal suite): `FMI_FUZZ_SEQUENCES` sequences, default
//!   3,000 (about a minute);
//! - `long_run` (ignored; `cargo test --release --test fmi_fuzz -- --ignored`):
//!   default 100,000 sequences.
//!
//! Environment: `FMI_FUZZ_LIBRARY` (the binary to fuzz; default the packaged one),
//! `FMI_FUZZ_FIRST` (first seed, default 0), `FMI_FUZZ_SEQUENCES`,
//! `FMI_FUZZ_WATCHDOG` (seconds, default 20), `FMI_FUZZ_MAX_BUDGET` (largest valid
//! `max_steps_per_call` drawn, default the FMU's default 200,000; a smaller cap
//! keeps the work per call small under valgrind). Budgets above the default are not
//! drawn: the budget *is* the documented bound of the work of one call, and the
//! watchdog checks that the default bounds it (the longest call is reported; about
//! 0.5 s on an idle machine). `FMI_FUZZ_TRACE` prints every call and message. The
//! counts are
//! printed at the end (run with `--nocapture` to see them).

mod host;
mod oracle;
mod sequence;
mod values;
mod watchdog;

use host::{library_path, Api};
use sequence::Sequence;
use watchdog::Stats;

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn fuzz(default_sequences: u64) {
    let api = Api::load(&library_path());
    let first = env_u64("FMI_FUZZ_FIRST", 0);
    let n = env_u64("FMI_FUZZ_SEQUENCES", default_sequences);
    let cap = env_u64("FMI_FUZZ_MAX_BUDGET", 200_000).clamp(1, 200_000) as i32;
    watchdog::start();
    let mut stats = Stats::default();
    let started = std::time::Instant::now();
    for seed in first..first + n {
        let calls = 10 + (seed % 50) as usize;
        Sequence::new(&api, &mut stats, seed, cap).run(calls);
    }
    println!(
        "fmi_fuzz: seeds {first}..{}: {} in {:.1} s",
        first + n,
        stats.summary(),
        started.elapsed().as_secs_f64()
    );
    for v in &stats.first {
        println!("  {v}");
    }
    assert_eq!(stats.violations, 0, "{:#?}", stats.first);
    assert_eq!(stats.fatal, 0);
    assert_eq!(stats.non_atomic, 0);
    assert!(stats.replays > 0 && stats.discarded_steps > 0 && stats.refusals > 0);
}

#[test]
fn short_run() {
    fuzz(3_000);
}

#[test]
#[ignore = "long: 100,000 sequences, behind a flag as a heavy check; scripts/asan.sh and scripts/valgrind.sh run it, or cargo test --release --test fmi_fuzz -- --ignored"]
fn long_run() {
    fuzz(100_000);
}
