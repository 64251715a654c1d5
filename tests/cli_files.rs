//! The command line through the binary: a failed run never loses or truncates a
//! file and leaves no directory or temporary file behind; negative numbers reach the
//! range checks; outputs above the size limit are refused; a parameter given twice
//! is refused; `--help` says what runs without a command; an interrupted run
//! (SIGINT, SIGTERM) removes its temporary files and the directories it created; a
//! closed or full standard output is no panic.

mod cli_common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use cli_common::assert_convention;

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pg-files-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs the binary; returns success and standard error.
fn run(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_planetary-gear"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The entries of `dir`, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Runs a command that must fail with a message containing `expected`, in an output
/// directory holding `file` with known content; checks that the directory holds
/// exactly that file, unchanged, afterwards.
fn fails_keeping(dir: &Path, file: &str, args: &[&str], expected: &str) {
    let keep = dir.join(file);
    fs::write(&keep, "precious\n").unwrap();
    let mut all = args.to_vec();
    all.extend(["--out", dir.to_str().unwrap()]);
    let (ok, err) = run(&all);
    assert!(!ok, "{args:?} succeeded");
    assert!(err.contains(expected), "{args:?}: {err}");
    assert_eq!(fs::read_to_string(&keep).unwrap(), "precious\n", "{args:?}");
    assert_eq!(entries(dir), [file], "{args:?} left files behind");
    fs::remove_file(&keep).unwrap();
}

#[test]
fn failed_runs_leave_existing_files_untouched() {
    let dir = scratch("keep");
    for (args, expected) in [
        (
            vec!["--stop", "1", "--step", "0"],
            "--step must be a positive",
        ),
        (vec!["--stop=-1", "--step", "0.01"], "--stop must be"),
        (
            vec!["--stop", "1", "--step", "0.01", "--set", "k_sp=-1"],
            "allowed range",
        ),
        (
            vec!["--stop", "1", "--step", "0.01", "--set", "no_such=1"],
            "no_such",
        ),
        (
            vec![
                "--stop",
                "1",
                "--step",
                "0.01",
                "--set",
                "solver=rk4",
                "--set",
                "rk4_step=0.005",
            ],
            "NaN or infinite",
        ),
    ] {
        let mut all = vec!["reference"];
        all.extend(args);
        fails_keeping(&dir, "reference.csv", &all, expected);
    }
    for (args, expected) in [
        (
            vec!["simulate", "--duration", "0.1", "--set", "k_sp=-1"],
            "allowed range",
        ),
        (vec!["simulate", "--duration", "-5"], "--duration must be"),
        // Fails while integrating (RK4 far beyond its stability limit), after
        // rows were written to the temporary file.
        (
            vec!["simulate", "--set", "solver=rk4", "--set", "rk4_step=0.005"],
            "NaN or infinite",
        ),
        (
            vec!["simulate", "--duration", "2", "--dt", "1e-7"],
            "--allow-large",
        ),
    ] {
        fails_keeping(&dir, "simulate.csv", &args, expected);
    }
    fails_keeping(
        &dir,
        "orbit_phase.csv",
        &["orbit", "--omega", "0"],
        "--omega",
    );
    fails_keeping(
        &dir,
        "bifurcation.csv",
        &["bifurcation", "--omega-min", "-1"],
        "--omega-min",
    );
    fails_keeping(
        &dir,
        "spectrum3d.csv",
        &["spectrum3d", "--order-step", "-0.1"],
        "--order-step",
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn failed_runs_create_no_directories() {
    let dir = scratch("nodirs");
    let out = dir.join("a/b");
    let out = out.to_str().unwrap();
    for args in [
        vec!["orbit", "--omega", "0", "--out", out],
        vec!["orbit", "--omega", "-1", "--out", out],
        vec!["bifurcation", "--points", "0", "--out", out],
        vec!["spectrum3d", "--set", "zeta=lots", "--out", out],
        vec!["simulate", "--dt", "-0.01", "--out", out],
        vec!["reference", "--stop", "1", "--step", "0", "--out", out],
        vec![
            "reference",
            "--stop",
            "1",
            "--step",
            "0.01",
            "--set",
            "solver=rk4",
            "--set",
            "rk4_step=0.005",
            "--out",
            out,
        ],
    ] {
        let (ok, err) = run(&args);
        assert!(!ok && err.starts_with("error: "), "{args:?}: {err}");
        assert!(
            entries(&dir).is_empty(),
            "{args:?} left {:?}",
            entries(&dir)
        );
    }
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_successful_run_replaces_its_files_and_leaves_no_temporary_file() {
    let dir = scratch("replace");
    fs::write(dir.join("reference.csv"), "old\n").unwrap();
    let out = dir.to_str().unwrap();
    let (ok, err) = run(&[
        "reference",
        "--stop",
        "0.02",
        "--step",
        "0.01",
        "--out",
        out,
    ]);
    assert!(ok, "{err}");
    assert_eq!(entries(&dir), ["reference.csv"]);
    let text = fs::read_to_string(dir.join("reference.csv")).unwrap();
    assert_eq!(text.lines().count(), 4, "{text}");
    assert!(text.starts_with("time [s],"));
    let names = assert_convention(&dir.join("reference.csv"), &[]);
    assert!(names.iter().any(|n| n == "F_sp1") && names.iter().any(|n| n == "omega_s"));
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn negative_numbers_reach_the_range_checks() {
    for (args, expected) in [
        (
            vec!["simulate", "--duration", "-5"],
            "--duration must be a positive",
        ),
        (vec!["simulate", "--dt", "-1e-3"], "--dt must be a positive"),
        (
            vec!["orbit", "--omega", "-1"],
            "--omega must be positive, got -1",
        ),
        (vec!["orbit", "--ki", "-1"], "error: --ki -1: `ki=-1`"),
        (
            vec!["orbit", "--max-order", "-2"],
            "--max-order must be positive",
        ),
        (vec!["bifurcation", "--omega-max", "-2"], "--omega-max"),
        (
            vec!["bifurcation", "--fluct-ratio", "-1"],
            "--fluct-ratio must be positive",
        ),
        (
            vec!["bifurcation", "--points", "-3"],
            "whole number ≥ 0, got '-3'",
        ),
        (
            vec!["orbit", "--sampled", "-1"],
            "whole number ≥ 0, got '-1'",
        ),
        (
            vec!["spectrum3d", "--decades", "-4"],
            "--decades -4: allowed a number in (0, 30]",
        ),
        // Orders above the sampling's Nyquist order are not in the samples.
        (
            vec![
                "spectrum3d",
                "--max-order",
                "12",
                "--samples-per-period",
                "16",
            ],
            "--max-order 12: allowed at most 8, the Nyquist order of \
             --samples-per-period 16 (half of it); raise --samples-per-period to at \
             least 24",
        ),
        (
            vec!["orbit", "--max-order", "64.5"],
            "--max-order 64.5: allowed at most 64",
        ),
        (
            vec!["spectrum3d", "--max-order", "16", "--order-step", "6"],
            "--max-order 16 with --order-step 6: the top bin, at order 18, lies above \
             the Nyquist order 16 of --samples-per-period 32",
        ),
        (
            vec!["reference", "--stop", "-1", "--step", "0.1"],
            "--stop must be",
        ),
        (
            vec!["reference", "--stop", "1", "--step", "-0.1"],
            "--step must be",
        ),
        (
            vec![
                "reference",
                "--stop",
                "1",
                "--step",
                "0.1",
                "--set",
                "k_sp=-1",
            ],
            "allowed range",
        ),
    ] {
        let dir = std::env::temp_dir().join(format!("pg-files-neg-{}", std::process::id()));
        let mut all = args.clone();
        all.extend(["--out", dir.to_str().unwrap()]);
        let (ok, err) = run(&all);
        assert!(!ok, "{args:?}");
        assert!(!err.contains("unexpected argument"), "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(!dir.exists(), "{args:?} created {}", dir.display());
    }
}

#[test]
fn outputs_above_the_size_limit_are_refused_with_an_estimate() {
    let dir = scratch("large");
    let out = dir.to_str().unwrap();
    let (ok, err) = run(&["simulate", "--duration", "2", "--dt", "1e-7", "--out", out]);
    assert!(!ok);
    assert!(
        err.contains("simulate.csv would have 20000001 rows") && err.contains("GB"),
        "{err}"
    );
    assert!(err.contains("--allow-large"), "{err}");
    for args in [
        vec!["reference", "--stop", "1000", "--step", "1e-6"],
        vec!["bifurcation", "--points", "100000", "--sampled", "10000"],
        vec!["spectrum3d", "--points", "100000", "--order-step", "0.0001"],
        vec![
            "orbit",
            "--sampled",
            "1000000",
            "--samples-per-period",
            "128",
        ],
    ] {
        let mut all = args.clone();
        all.extend(["--out", out]);
        let (ok, err) = run(&all);
        assert!(!ok && err.contains("--allow-large"), "{args:?}: {err}");
    }
    assert!(entries(&dir).is_empty());
    // Under the limit nothing is refused: 2 s at 1 ms.
    let (ok, err) = run(&[
        "simulate",
        "--duration",
        "0.2",
        "--dt",
        "1e-3",
        "--out",
        out,
    ]);
    assert!(ok, "{err}");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_parameter_given_twice_is_refused_by_every_subcommand() {
    let dir = scratch("twice");
    let out = dir.to_str().unwrap();
    for (args, expected) in [
        (
            vec![
                "simulate",
                "--source",
                "cyclic",
                "--set",
                "load_source=coupled",
            ],
            "load_source is given twice (--set load_source=coupled and --source cyclic)",
        ),
        (
            vec![
                "reference",
                "--stop",
                "1",
                "--step",
                "0.1",
                "--source",
                "cyclic",
                "--set",
                "load_source=cyclic",
            ],
            "load_source is given twice",
        ),
        (
            vec!["orbit", "--ki", "1", "--set", "ki=2"],
            "ki is given twice",
        ),
        (
            vec!["bifurcation", "--seed", "3", "--set", "seed=3"],
            "seed is given twice",
        ),
        (
            vec!["spectrum3d", "--set", "zeta=0.1", "--set", "zeta=0.2"],
            "zeta is given twice",
        ),
        (
            vec!["bifurcation", "--set", "load_source=coupled"],
            "bifurcation sets load_source itself (choose the load with --load)",
        ),
        (
            vec!["orbit", "--set", "solver=adaptive"],
            "orbit sets solver itself (choose the integrator with --solver)",
        ),
        (
            vec!["spectrum3d", "--set", "omega_const=1"],
            "spectrum3d sets omega_const",
        ),
    ] {
        let mut all = args.clone();
        all.extend(["--out", out]);
        let (ok, err) = run(&all);
        assert!(!ok, "{args:?}");
        assert!(err.contains(expected), "{args:?}: {err}");
    }
    // A bad value is reported under the option that gave it.
    for args in [
        vec!["simulate", "--source", "banana"],
        vec![
            "reference",
            "--stop",
            "1",
            "--step",
            "0.1",
            "--source",
            "banana",
        ],
    ] {
        let mut all = args.clone();
        all.extend(["--out", out]);
        let (ok, err) = run(&all);
        assert!(!ok && err.starts_with("error: --source banana: "), "{err}");
        assert!(err.contains("7 (coupled)"), "{err}");
    }
    assert!(entries(&dir).is_empty());
    // --source alone, or --set load_source alone, selects the source.
    for args in [
        vec!["simulate", "--source", "cyclic"],
        vec!["simulate", "--set", "load_source=cyclic"],
    ] {
        let mut all = args.clone();
        all.extend(["--duration", "0.05", "--out", out]);
        let out = Command::new(env!("CARGO_BIN_EXE_planetary-gear"))
            .args(&all)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(stdout.contains("of cyclic"), "{args:?}: {stdout}");
    }
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn help_says_what_runs_without_a_command_and_every_command_takes_out() {
    let out = Command::new(env!("CARGO_BIN_EXE_planetary-gear"))
        .arg("--help")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains(
            "Without a command, planetary-gear packages the FMU and runs its default experiment"
        ),
        "{text}"
    );
    assert!(
        text.contains("none of the commands above runs it"),
        "{text}"
    );
    for command in [
        "simulate",
        "bifurcation",
        "spectrum3d",
        "orbit",
        "fmu",
        "reference",
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_planetary-gear"))
            .args([command, "--help"])
            .output()
            .unwrap();
        let help = String::from_utf8_lossy(&out.stdout);
        assert!(help.contains("--out <DIR>"), "{command}: {help}");
    }
}

#[test]
fn fmu_out_writes_the_archive_into_the_directory() {
    cli_common::build_fmu_binary();
    let dir = scratch("fmu");
    let out = dir.join("pkg");
    let (ok, err) = run(&["fmu", "--out", out.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert_eq!(
        entries(&out),
        ["PlanetaryGear.fmu", "PlanetaryGear_OspModelDescription.xml"]
    );
    let bytes = fs::read(out.join("PlanetaryGear.fmu")).unwrap();
    assert_eq!(&bytes[..4], b"PK\x03\x04");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn fmu_refuses_a_binary_built_from_other_sources_and_keeps_the_archive() {
    use planetary_gear::fmu::variables::BUILD_ID;
    let exe = cli_common::build_fmu_binary();
    let library = format!(
        "{}planetary_gear{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    );
    let binary = fs::read(exe.with_file_name(&library)).unwrap();
    // The executable beside a copy of the FMU binary of other sources: the same
    // bytes with the build ID changed (as a `cargo run` after an edit leaves it).
    let dir = scratch("stale");
    let release = dir.join("target").join("release");
    fs::create_dir_all(&release).unwrap();
    let copy = release.join(exe.file_name().unwrap());
    fs::copy(&exe, &copy).unwrap();
    let other = if BUILD_ID.starts_with('0') { "1" } else { "0" };
    let other_id = format!("{other}{}", &BUILD_ID[1..]);
    let mut stale = binary.clone();
    let id = BUILD_ID.as_bytes();
    let mut replaced = 0;
    for at in 0..stale.len().saturating_sub(id.len()) {
        if &stale[at..at + id.len()] == id {
            stale[at..at + id.len()].copy_from_slice(other_id.as_bytes());
            replaced += 1;
        }
    }
    assert!(replaced > 0, "the FMU binary lacks its build ID {BUILD_ID}");
    fs::write(release.join(&library), &stale).unwrap();
    let out = dir.join("pkg");
    fs::create_dir_all(&out).unwrap();
    fs::write(out.join("PlanetaryGear.fmu"), "precious\n").unwrap();
    let result = Command::new(&copy)
        .args(["fmu", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&result.stderr);
    assert!(!result.status.success(), "packaged a stale binary");
    assert!(err.contains("built from other sources"), "{err}");
    assert!(err.contains(BUILD_ID), "{err}");
    assert!(err.contains("`cargo build --release`"), "{err}");
    assert_eq!(
        fs::read_to_string(out.join("PlanetaryGear.fmu")).unwrap(),
        "precious\n"
    );
    assert_eq!(entries(&out), ["PlanetaryGear.fmu"]);
    // The same copy with the FMU binary of its own sources packages.
    fs::write(release.join(&library), &binary).unwrap();
    let result = Command::new(&copy)
        .args(["fmu", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    fs::remove_dir_all(&dir).unwrap();
}

/// Runs a command that must fail before it creates anything, with an output
/// directory that does not exist: returns its standard error and checks that the
/// directory was not created.
fn refused(args: &[&str]) -> String {
    static RUNS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let run_number = RUNS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = scratch(&format!("refused-{run_number}"));
    let out = dir.join("out");
    let mut all = args.to_vec();
    all.extend(["--out", out.to_str().unwrap()]);
    let (ok, err) = run(&all);
    assert!(!ok, "{args:?} succeeded");
    assert!(err.starts_with("error: "), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    assert!(
        entries(&dir).is_empty(),
        "{args:?} left {:?}",
        entries(&dir)
    );
    fs::remove_dir_all(&dir).unwrap();
    err
}

#[test]
fn runs_above_the_work_limit_are_refused_before_anything() {
    // A transient of 2^64 − 1 mesh periods once ran for ever (its output and memory
    // are small): the work is estimated and refused like a size.
    for (args, expected) in [
        // 400 Ω (the default) of about 2^64 periods each.
        (
            vec!["bifurcation", "--transient", "18446744073709551615"],
            "bifurcation would integrate 7.378697629483821e21 mesh periods",
        ),
        // 20000 Ω, each (300 − 100) + 2 (100 + 30000) periods to the first window
        // and (600 − 100) + 2 (100 + 30000) to the check window (100: the Lyapunov
        // alignment; the window twice, both trajectories).
        (
            vec!["bifurcation", "--points", "20000", "--sampled", "30000"],
            "bifurcation would integrate 2422000000 mesh periods",
        ),
        (
            vec!["spectrum3d", "--transient", "18446744073709551615"],
            "spectrum3d would integrate",
        ),
        (
            vec!["orbit", "--omega", "1", "--transient", "2000000000"],
            "orbit would integrate 2000001600 mesh periods",
        ),
        (
            vec!["simulate", "--duration", "1e8", "--dt", "1000"],
            "simulate would integrate 100000000 s of simulated time",
        ),
        (
            vec!["reference", "--stop", "1e12", "--step", "1e6"],
            "reference would integrate 1e12 s of simulated time",
        ),
    ] {
        let err = refused(&args);
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(
            err.contains("limit 1e") && err.contains("or pass --allow-large"),
            "{args:?}: {err}"
        );
    }
    // With --allow-large the estimate is no refusal: the run goes on to the next
    // check (here the output folder, a file).
    let dir = scratch("work-allowed");
    fs::create_dir_all(&dir).unwrap();
    let file = dir.join("file");
    fs::write(&file, "kept").unwrap();
    let (ok, err) = run(&[
        "simulate",
        "--duration",
        "1e8",
        "--dt",
        "1000",
        "--allow-large",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(!ok && !err.contains("would integrate"), "{err}");
    assert_eq!(fs::read_to_string(&file).unwrap(), "kept");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn spectrum3d_estimates_its_memory_and_bins_before_it_allocates_or_creates_anything() {
    // A billion sampled periods: the series alone would be 1e9 × 32 samples of both
    // meshes (the run once aborted allocating them, leaving a partial file).
    let err = refused(&[
        "spectrum3d",
        "--points",
        "1",
        "--transient",
        "0",
        "--sampled",
        "1000000000",
        "--threads",
        "1",
    ]);
    assert!(
        err.contains("spectrum3d would hold about") && err.contains("GB in memory"),
        "{err}"
    );
    assert!(
        err.contains("--sampled") && err.contains("--allow-large"),
        "{err}"
    );
    // 5e8 order bins per Ω: refused by the size estimate, before the bins are listed.
    let err = refused(&["spectrum3d", "--order-step", "1e-8"]);
    assert!(
        err.contains("spectrum3d.csv would have 200000000400 rows") && err.contains("GB"),
        "{err}"
    );
    // Bin counts that used to wrap to 0 bins.
    for (args, expected) in [
        (
            vec!["--max-order", "inf"],
            "--max-order inf: allowed a finite number ≥ --order-step 0.02",
        ),
        (
            vec!["--max-order", "NaN"],
            "--max-order NaN: allowed a finite number",
        ),
        (
            vec!["--order-step", "inf"],
            "--order-step inf: allowed a finite number in (0, --max-order 5]",
        ),
        (
            vec!["--max-order", "1e300"],
            "--max-order 1e300: allowed at most 16, the Nyquist order",
        ),
        (vec!["--order-step", "1e-300"], "--allow-large"),
        (
            vec!["--order-step", "1e-300", "--allow-large"],
            "more than a process can address",
        ),
    ] {
        let mut all = vec!["spectrum3d"];
        all.extend(&args);
        let err = refused(&all);
        assert!(err.contains(expected), "{args:?}: {err}");
    }
    // The sizes are quoted compactly, not as 300-digit numbers.
    let err = refused(&["spectrum3d", "--order-step", "1e-300"]);
    assert!(
        err.contains("would have 2.000e303 rows") && err.len() < 300,
        "{err}"
    );
    let err = refused(&["spectrum3d", "--max-order", "1e300"]);
    assert!(err.contains("at least 2e300 ") && err.len() < 300, "{err}");
}

#[test]
fn orbit_estimates_its_memory_before_it_runs() {
    // 90000 × 128 samples: the phase CSV is within its limit (0.92 GB), the samples,
    // their spectra and charts are not.
    let err = refused(&["orbit", "--sampled", "90000", "--samples-per-period", "128"]);
    assert!(err.contains("orbit would hold about"), "{err}");
    assert!(
        err.contains("reduce --sampled or --samples-per-period, or pass --allow-large"),
        "{err}"
    );
}

#[test]
fn threads_are_bounded_and_offered_only_where_they_are_used() {
    for value in ["0", "257", "18446744073709551615", "-1", "many"] {
        for command in ["bifurcation", "spectrum3d"] {
            let err = refused(&[command, "--threads", value]);
            assert!(
                err.contains(&format!(
                    "invalid value '{value}' for '--threads <N>': expected a whole number \
                     from 1 to 256"
                )),
                "{command} {value}: {err}"
            );
        }
    }
    // orbit runs one Ω (its two trajectories in turn) and has no --threads;
    // spectrum3d has no convergence check and no --check-periods.
    let err = refused(&["orbit", "--threads", "2"]);
    assert!(err.contains("unexpected argument '--threads'"), "{err}");
    let err = refused(&["spectrum3d", "--check-periods", "0"]);
    assert!(
        err.contains("unexpected argument '--check-periods'"),
        "{err}"
    );
    let help = |command: &str| {
        let out = Command::new(env!("CARGO_BIN_EXE_planetary-gear"))
            .args([command, "--help"])
            .output()
            .unwrap();
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    for command in ["bifurcation", "spectrum3d"] {
        assert!(
            help(command).contains("Worker threads, 1 to 256 [default: one per core]"),
            "{command}: {}",
            help(command)
        );
    }
    assert!(!help("orbit").contains("--threads"), "{}", help("orbit"));
    assert!(help("orbit").contains("--check-periods"));
    assert!(help("bifurcation").contains("--check-periods"));
    assert!(!help("spectrum3d").contains("--check-periods"));
}

#[test]
fn simulate_runs_exactly_its_duration() {
    for (args, expected) in [
        (
            ["--duration", "1", "--dt", "0.4"],
            "--duration 1 is not a whole number of --dt 0.4 steps (2.5 steps); allowed: a \
             multiple of --dt, e.g. 0.8 or 1.2",
        ),
        (
            ["--duration", "10", "--dt", "100"],
            "--dt 100: allowed (0, --duration 10] s",
        ),
        (
            ["--duration", "1", "--dt", "0.3000001"],
            "is not a whole number of --dt",
        ),
    ] {
        let mut all = vec!["simulate"];
        all.extend(args);
        let err = refused(&all);
        assert!(err.contains(expected), "{args:?}: {err}");
    }
    // 3 × 0.1 is 0.30000000000000004: within the tolerance, and the last row is at
    // --duration itself.
    let dir = scratch("duration");
    let out = Command::new(env!("CARGO_BIN_EXE_planetary-gear"))
        .args(["simulate", "--duration", "0.3", "--dt", "0.1", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("simulate: 0.3 s of weibull_wind in 4 rows"),
        "{stdout}"
    );
    let (_, rows) = cli_common::read_csv(&dir.join("simulate.csv"));
    let time = cli_common::column(&rows, 0);
    assert_eq!(time, [0.0, 0.1, 0.2, 0.3]);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sweeps_check_the_parameters_they_set_per_omega_before_creating_anything() {
    for (args, expected) in [
        // ωc = Ω ωn/z_r above omega_const's 1000 rad/s from Ω = 28.37 on.
        (vec!["orbit", "--omega", "50"], "--omega 50: allowed ["),
        (
            vec![
                "bifurcation",
                "--omega-min",
                "1e300",
                "--omega-max",
                "1e300",
            ],
            "--omega-min 1e300: allowed [",
        ),
        (
            vec!["bifurcation", "--omega-max", "30"],
            "--omega-max 30: allowed [",
        ),
        (
            vec!["spectrum3d", "--omega-max", "30"],
            "--omega-max 30: allowed [",
        ),
    ] {
        let err = refused(&args);
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(
            err.contains(", 28.37]; at Ω = ")
                && err.contains("above omega_const's maximum 1000 rad/s"),
            "{args:?}: {err}"
        );
        assert!(!err.contains("invalid parameter"), "{args:?}: {err}");
    }
    // The RK4 step T/1024 at Ω = 20 is below rk4_step's 1e-7 s.
    let err = refused(&[
        "spectrum3d",
        "--omega-min",
        "20",
        "--omega-max",
        "25",
        "--steps-per-period",
        "1000",
    ]);
    assert!(
        err.contains("--omega-min 20: allowed [")
            && err.contains("below rk4_step's minimum 1e-7 s")
            && err.contains("or at most --steps-per-period 896 at this Ω"),
        "{err}"
    );
    // The cyclic load at 20 f_mesh above cyclic_frequency's 10 kHz.
    let err = refused(&["bifurcation", "--fluct-ratio", "20", "--omega-max", "2"]);
    assert!(
        err.contains("--omega-max 2: allowed [")
            && err.contains("above cyclic_frequency's maximum 10000 Hz")
            && err.contains("or at most --fluct-ratio 9.005 at this Ω"),
        "{err}"
    );
    let err = refused(&[
        "bifurcation",
        "--load",
        "wind",
        "--wind-sample-periods",
        "1e9",
    ]);
    assert!(
        err.contains("--omega-min 0.1: allowed")
            && err.contains("outside wind_sample_period's range [0.001, 10000] s"),
        "{err}"
    );
    // The bound quoted is itself allowed: the orbit at Ω = 28.37 runs.
    let err = refused(&["orbit", "--omega", "28.38"]);
    assert!(err.contains(", 28.37]"), "{err}");
    let dir = scratch("omega-bound");
    let (ok, err) = run(&[
        "orbit",
        "--omega",
        "28.37",
        "--transient",
        "20",
        "--sampled",
        "8",
        "--check-periods",
        "0",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn outputs_in_the_way_are_found_before_the_integration() {
    // RK4 far beyond its stability limit fails while integrating; a directory in
    // place of an output is found first, before any step.
    let dir = scratch("in-the-way");
    for name in ["simulate.png", "turbine.csv", "turbine.png"] {
        fs::create_dir(dir.join(name)).unwrap();
        let (ok, err) = run(&[
            "simulate",
            "--set",
            "solver=rk4",
            "--set",
            "rk4_step=0.005",
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(!ok);
        assert!(
            err.contains(&format!("{name} is a directory")) && !err.contains("NaN"),
            "{name}: {err}"
        );
        assert_eq!(entries(&dir), [name], "{name}");
        fs::remove_dir(dir.join(name)).unwrap();
    }
    fs::create_dir(dir.join("orbit.png")).unwrap();
    let (ok, err) = run(&["orbit", "--out", dir.to_str().unwrap()]);
    assert!(!ok && err.contains("orbit.png is a directory"), "{err}");
    assert!(!err.contains("orbit: "), "the orbit ran first: {err}");
    assert_eq!(entries(&dir), ["orbit.png"]);
    fs::remove_dir_all(&dir).unwrap();
}

/// Starts a long `simulate` into `out` (with SIGHUP ignored if `hangup_ignored`, as
/// `nohup` starts it), sends each of `signals` once its temporary CSV exists, and
/// returns the signal that ended it and its standard error.
#[cfg(unix)]
fn interrupted(out: &Path, hangup_ignored: bool, signals: &[i32]) -> (Option<i32>, String) {
    use std::os::unix::process::{CommandExt, ExitStatusExt};
    let mut command = Command::new(env!("CARGO_BIN_EXE_planetary-gear"));
    command
        .args(["simulate", "--duration", "3000", "--out"])
        .arg(out)
        .stderr(std::process::Stdio::piped());
    // The default actions whatever this test inherited (a shell starting a job in
    // the background ignores SIGINT in it), then SIGHUP ignored if asked.
    // SAFETY: signal(2) is async-signal-safe, as pre_exec requires.
    unsafe {
        command.pre_exec(move || {
            for signal in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
                libc::signal(signal, libc::SIG_DFL);
            }
            if hangup_ignored {
                libc::signal(libc::SIGHUP, libc::SIG_IGN);
            }
            Ok(())
        });
    }
    let mut child = command.spawn().unwrap();
    let started = std::time::Instant::now();
    let writing = || {
        fs::read_dir(out).is_ok_and(|mut d| {
            d.any(|e| {
                let name = e.unwrap().file_name();
                name.to_string_lossy().starts_with(".simulate.partial-")
            })
        })
    };
    while !writing() {
        if started.elapsed().as_secs() > 60 {
            let _ = child.kill();
            panic!("no temporary file appeared");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    for &signal in signals {
        // SAFETY: a plain signal to the child, which is not waited for before this.
        assert_eq!(unsafe { libc::kill(child.id() as i32, signal) }, 0);
        std::thread::sleep(std::time::Duration::from_millis(200));
    }
    let output = child.wait_with_output().unwrap();
    (
        output.status.signal(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[cfg(unix)]
#[test]
fn an_interrupted_run_removes_its_temporary_files_and_keeps_the_earlier_ones() {
    let dir = scratch("interrupt");
    fs::write(dir.join("simulate.csv"), "precious\n").unwrap();
    // Ended by the signal itself (a shell loop around the command stops).
    let (signal, err) = interrupted(&dir, false, &[libc::SIGINT]);
    assert_eq!(signal, Some(libc::SIGINT), "{err}");
    assert!(
        err.contains("interrupted (signal 2): the partial outputs are removed, earlier files"),
        "{err}"
    );
    assert_eq!(entries(&dir), ["simulate.csv"]);
    assert_eq!(
        fs::read_to_string(dir.join("simulate.csv")).unwrap(),
        "precious\n"
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn a_terminated_run_removes_the_directories_it_created() {
    let dir = scratch("terminate");
    let (signal, err) = interrupted(&dir.join("new/deeper"), false, &[libc::SIGTERM]);
    assert_eq!(signal, Some(libc::SIGTERM), "{err}");
    assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
    fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn an_ignored_hangup_stays_ignored() {
    // Started as nohup starts it: the hangup does nothing, the interrupt after it
    // ends the run.
    let dir = scratch("nohup");
    let (signal, err) = interrupted(&dir, true, &[libc::SIGHUP, libc::SIGINT]);
    assert_eq!(signal, Some(libc::SIGINT), "{err}");
    assert!(err.contains("interrupted (signal 2)"), "{err}");
    assert!(entries(&dir).is_empty(), "{:?}", entries(&dir));
    fs::remove_dir_all(&dir).unwrap();
}

#[cfg(target_os = "linux")]
#[test]
fn a_closed_or_full_standard_output_is_no_panic() {
    let dir = scratch("stdout");
    let out = dir.join("out");
    let command = || {
        let mut c = Command::new(env!("CARGO_BIN_EXE_planetary-gear"));
        c.args(["reference", "--stop", "0.1", "--step", "0.01", "--out"])
            .arg(&out)
            .stderr(std::process::Stdio::piped());
        c
    };
    // A reader that has gone (`| head`): the outputs are written, nothing to say.
    let mut child = command()
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let gone = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&gone.stderr);
    assert!(gone.status.success() && !err.contains("panicked"), "{err}");
    assert!(out.join("reference.csv").is_file());
    // A full one (`> /dev/full`): one line, and a failure.
    let full = command()
        .stdout(fs::File::create("/dev/full").unwrap())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&full.stderr);
    assert_eq!(full.status.code(), Some(1), "{err}");
    assert!(
        err.starts_with("error: the outputs are written, but the summary cannot be: ")
            && !err.contains("panicked"),
        "{err}"
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn huge_values_are_refused_in_a_short_line() {
    let dir = scratch("huge");
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    for (args, message) in [
        (
            vec!["simulate", "--ki", "1e308"],
            "error: --ki 1e308: `ki=1e308`: `ki` (vr 10) refuses 1e308: allowed range",
        ),
        (
            vec!["simulate", "--duration", "1e308"],
            "error: --duration 1e308: allowed at most 9.007199254740992e15 steps of --dt 0.01",
        ),
        (
            vec!["spectrum3d", "--decades", "1e308"],
            "error: --decades 1e308: allowed a number in (0, 30]",
        ),
    ] {
        let mut all = args.clone();
        all.extend(["--out", out]);
        let (ok, err) = run(&all);
        assert!(!ok && err.starts_with(message), "{args:?}: {err}");
        assert!(err.len() < 200, "{args:?}: {err}");
    }
    assert!(entries(&dir).is_empty());
    fs::remove_dir_all(&dir).unwrap();
}
