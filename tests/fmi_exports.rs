//! The shared library exports exactly the FMI 2.0 common and Co-Simulation functions.

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::Command;

/// FMI 2.0 §2.1 (common functions) and §4.2 (Co-Simulation functions).
const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Builds the cdylib (in the same target directory, dev profile) and returns its path.
fn build_library() -> PathBuf {
    let status = Command::new(env!("CARGO"))
        .args(["build", "--lib", "--quiet", "--manifest-path"])
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"))
        .status()
        .expect("cargo could not be run");
    assert!(status.success(), "cargo build --lib failed");
    // The test binary is <target>/<profile>/deps/<name>; the library is built into
    // <target>/debug.
    let exe = std::env::current_exe().unwrap();
    let target = exe.ancestors().nth(3).unwrap().to_path_buf();
    let target = std::env::var_os("CARGO_TARGET_DIR").map_or(target, PathBuf::from);
    let lib = target.join("debug").join(format!(
        "{}planetary_gear{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ));
    assert!(lib.exists(), "{} not found", lib.display());
    lib
}

#[test]
#[cfg(target_os = "linux")]
fn the_library_exports_exactly_the_fmi2_cs_functions() {
    let lib = build_library();
    let output = match Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(&lib)
        .output()
    {
        Ok(output) => output,
        Err(e) => panic!("cannot run nm ({e}): install the Debian package `binutils`"),
    };
    assert!(
        output.status.success(),
        "nm failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    // Lines are "<address> <type> <name>"; text and data symbols count as exported.
    let exported: BTreeSet<String> = String::from_utf8_lossy(&output.stdout)
        .lines()
        .filter_map(|line| {
            let mut fields = line.split_whitespace().rev();
            let name = fields.next()?;
            let kind = fields.next()?;
            (kind != "w" && kind != "U").then(|| name.to_string())
        })
        .collect();
    let expected: BTreeSet<String> = FMI2_CS_FUNCTIONS.iter().map(|s| s.to_string()).collect();
    assert_eq!(
        exported,
        expected,
        "unexpected: {:?}; missing: {:?}",
        exported.difference(&expected).collect::<Vec<_>>(),
        expected.difference(&exported).collect::<Vec<_>>()
    );
}
