//! Benchmark of a full bifurcation run: `cargo bench --bench bifurcation`.
//!
//! 1000 Ω values from 0.1 to 4, each 300 transient + 200 sampled mesh periods with
//! 128 RK4 steps per period (more where a step would exceed `rk4_step` = 0.1 ms,
//! i.e. Ω < 0.14), the largest Lyapunov exponent and the classification, on all
//! cores, without the convergence-check window (`--check-periods 0`), CSV and PNG
//! written to a temporary directory. Prints the wall time of each
//! run (the median if there are several) and the process's peak resident memory
//! (`VmHWM` of `/proc/self/status`, see [`peak_memory_mib`]), and the user CPU time
//! of each run (wall time on a shared machine depends on the other load; CPU time /
//! cores does not).
//! Target: ≤ 10 s wall on 2 cores (issue 11).
//!
//! `BENCH_RUNS` sets the number of runs (default 3).

use std::time::Instant;

use clap::Parser;
use planetary_gear::cli::bifurcation::{self, BifurcationArgs};

#[derive(Parser)]
struct Wrap {
    #[command(flatten)]
    args: BifurcationArgs,
}

/// Peak resident set size [MiB] and user CPU time \[s\] of this process so far.
fn usage() -> (f64, f64) {
    let mut usage = std::mem::MaybeUninit::<libc::rusage>::zeroed();
    // SAFETY: getrusage only writes into the provided struct.
    let rc = unsafe { libc::getrusage(libc::RUSAGE_SELF, usage.as_mut_ptr()) };
    assert_eq!(rc, 0, "getrusage failed");
    // SAFETY: initialised by the successful call above (and zeroed before).
    let usage = unsafe { usage.assume_init() };
    let cpu = usage.ru_utime.tv_sec as f64 + usage.ru_utime.tv_usec as f64 * 1e-6;
    let peak = peak_memory_mib().unwrap_or(usage.ru_maxrss as f64 / 1024.0); // kB on Linux
    (peak, cpu)
}

/// The high-water mark of this program's resident memory [MiB], `VmHWM` of
/// `/proc/self/status` (Linux). Not `ru_maxrss`: Linux carries into it the peak of
/// the process before it executed this program, which under `cargo bench` is the
/// forked cargo's (about 74 MiB, against 17–21 MiB of the sweep itself).
fn peak_memory_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line
        .trim_start_matches("VmHWM:")
        .trim()
        .strip_suffix("kB")?
        .trim()
        .parse()
        .ok()?;
    Some(kb / 1024.0)
}

fn main() {
    let runs: usize = std::env::var("BENCH_RUNS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    let dir = std::env::temp_dir().join(format!("planetary-gear-bench-{}", std::process::id()));
    let args = Wrap::parse_from([
        "bench",
        "--out",
        dir.to_str().expect("temporary path is UTF-8"),
        "--omega-min",
        "0.1",
        "--omega-max",
        "4",
        "--points",
        "1000",
        "--transient",
        "300",
        "--sampled",
        "200",
        "--steps-per-period",
        "128",
        "--check-periods",
        "0",
    ])
    .args;
    println!(
        "bifurcation: 1000 Ω in [0.1, 4], 300 + 200 mesh periods, 128 RK4 steps/period, \
         Lyapunov + classification, {} threads",
        rayon::current_num_threads()
    );
    let mut walls = Vec::with_capacity(runs);
    let mut cpu_before = usage().1;
    for run in 1..=runs.max(1) {
        let start = Instant::now();
        let report = bifurcation::run(&args).expect("bifurcation run");
        let wall = start.elapsed().as_secs_f64();
        let cpu = usage().1;
        println!(
            "run {run}: {wall:.2} s wall, {:.2} s user CPU, {} Poincaré rows, class counts {:?}",
            cpu - cpu_before,
            report.rows,
            report.counts()
        );
        cpu_before = cpu;
        walls.push(wall);
    }
    walls.sort_by(f64::total_cmp);
    println!(
        "wall time: median {:.2} s of {} run(s) (min {:.2}, max {:.2}); peak memory {:.1} MiB",
        walls[walls.len() / 2],
        walls.len(),
        walls[0],
        walls[walls.len() - 1],
        usage().0
    );
    let _ = std::fs::remove_dir_all(&dir);
}
