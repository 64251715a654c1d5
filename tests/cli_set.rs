//! `--set` through the binary: unknown names and invalid values are refused with a
//! message naming them; no subcommand prints the help.

use std::process::Command;

fn run(args: &[&str]) -> (bool, String, String) {
    let dir = std::env::temp_dir().join(format!("planetary-gear-set-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_planetary-gear"))
        .args(args)
        .args(["--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn unknown_parameter_is_named() {
    let (ok, _, err) = run(&["orbit", "--set", "stiffness=3"]);
    assert!(!ok);
    assert!(err.contains("unknown parameter 'stiffness'"), "{err}");
    assert!(err.contains("k_sp"), "lists the known names: {err}");
}

#[test]
fn unparsable_value_is_named() {
    let (ok, _, err) = run(&["orbit", "--set", "zeta=lots"]);
    assert!(!ok);
    assert!(
        err.contains("`lots`") && err.contains("zeta") && err.contains("range [0, 2]"),
        "{err}"
    );
}

#[test]
fn out_of_range_value_names_parameter_value_and_range() {
    let (ok, _, err) = run(&["simulate", "--duration", "0.1", "--set", "k_sp=-5"]);
    assert!(!ok);
    assert!(
        err.contains("k_sp") && err.contains("-5") && err.contains("range [1000, 1e12] N/m"),
        "{err}"
    );
    let (ok, _, err) = run(&["bifurcation", "--set", "k_fluct=3"]);
    assert!(!ok);
    assert!(
        err.contains("k_fluct = 3") && err.contains("allowed"),
        "{err}"
    );
    let (ok, _, err) = run(&["orbit", "--set", "rk4_step=1"]);
    assert!(!ok);
    assert!(err.contains("rk4_step"), "{err}");
}

#[test]
fn malformed_assignment_is_refused() {
    let (ok, _, err) = run(&["orbit", "--set", "zeta"]);
    assert!(!ok);
    assert!(err.contains("name=value"), "{err}");
}

#[test]
fn help_lists_the_subcommands() {
    // Without a subcommand the executable runs the FMU's default experiment instead.
    let out = Command::new(env!("CARGO_BIN_EXE_planetary-gear"))
        .arg("--help")
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for cmd in [
        "simulate",
        "bifurcation",
        "spectrum3d",
        "orbit",
        "fmu",
        "reference",
    ] {
        assert!(text.contains(cmd), "{text}");
    }
}

#[test]
fn a_whole_number_beyond_an_integer_is_out_of_range_not_malformed() {
    for value in [
        "99999999999",
        "-99999999999",
        "2147483648",
        "123456789012345678901234567890",
    ] {
        let (ok, _, err) = run(&["simulate", "--set", &format!("seed={value}")]);
        assert!(!ok);
        assert!(
            err.contains(&format!(
                "`{value}` is out of range; allowed range [0, 2147483647]"
            )),
            "{value}: {err}"
        );
        assert!(!err.contains("not a whole number"), "{value}: {err}");
    }
    let (ok, _, err) = run(&["simulate", "--set", "seed=1.5"]);
    assert!(!ok && err.contains("`1.5` is not a whole number"), "{err}");
}

#[test]
fn help_shows_units_in_plain_brackets() {
    for (command, needles) in [
        (
            "simulate",
            &["Simulated time [s]", "Output sampling interval [s]"][..],
        ),
        (
            "reference",
            &[
                "Stop time [s] (the start time is 0)",
                "Communication step size H [s]",
            ],
        ),
        ("bifurcation", &[]),
        ("spectrum3d", &[]),
        ("orbit", &[]),
        ("fmu", &[]),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_planetary-gear"))
            .args([command, "--help"])
            .output()
            .unwrap();
        let help = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success());
        assert!(!help.contains('\\'), "{command}: {help}");
        for needle in needles {
            assert!(help.contains(needle), "{command}: {help}");
        }
    }
}
