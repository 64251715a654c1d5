//! FMU states: get/set, serialization to bytes and back, refusal of bad bytes.

mod fmi_support;

use fmi2_export::abi::*;
use fmi_support::{bits, vr, Fmu};
use planetary_gear::fmu::exports::*;
use planetary_gear::model::STATES;

fn started(name: &str) -> Fmu {
    let fmu = Fmu::new(name);
    assert_eq!(fmu.set_integer(vr::SEED, 11), fmi2OK);
    fmu.start(0.0, Some(1.0));
    fmu
}

/// Steps of 1 ms from `t0` for `n` steps, returning every output after every step.
fn trace(fmu: &Fmu, t0: f64, n: usize) -> Vec<u64> {
    let mut out = Vec::new();
    for k in 0..n {
        assert_eq!(
            fmu.do_step(t0 + k as f64 * 1e-3, 1e-3),
            fmi2OK,
            "{:?}",
            fmu.messages()
        );
        out.extend(bits(&fmu.reals(&vr::OUTPUTS)));
    }
    out
}

#[test]
fn restoring_a_state_repeats_the_run_bit_identically() {
    let fmu = started("get-set");
    trace(&fmu, 0.0, 30);
    let saved = fmu.get_state();
    let first = trace(&fmu, 0.03, 40);
    assert_eq!(fmu.set_state(saved), fmi2OK);
    assert_eq!(fmu.last_successful_time(), 0.03);
    let second = trace(&fmu, 0.03, 40);
    assert_eq!(first, second);
    // Overwriting an existing state reuses it.
    let mut again = saved;
    assert_eq!(unsafe { fmi2GetFMUstate(fmu.c, &mut again) }, fmi2OK);
    assert_eq!(again, saved);
    fmu.free_state(saved);
    // Null is ignored.
    let mut null: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(unsafe { fmi2FreeFMUstate(fmu.c, &mut null) }, fmi2OK);
}

#[test]
fn restoring_recovers_from_a_failed_step() {
    let fmu = Fmu::new("recover");
    assert_eq!(fmu.set_integer(vr::LOAD_SOURCE, 7), fmi2OK); // coupled
    fmu.start(0.0, None);
    fmu.steps(0.0, 1e-3, 5);
    let saved = fmu.get_state();
    // A wrong communication point is only rejected: the instance goes on.
    assert_eq!(fmu.do_step(0.5, 1e-3), fmi2Error);
    assert_eq!(fmu.do_step(0.005, 1e-3), fmi2OK);
    // A runaway integration (the free rigid body under 1e308 N·m) spends the step
    // budget: the step ends early with fmi2Discard and the instance stays in
    // stepFailed, where a further step is refused.
    assert_eq!(fmu.set_real(vr::T_IN, 1e308), fmi2OK);
    assert_eq!(fmu.do_step(0.006, 1.0), fmi2Discard);
    assert!(fmu.logged(&["fmi2DoStep", "max_steps_per_call"]));
    let reached = fmu.last_successful_time();
    assert!(reached > 0.006 && reached < 1.006, "{reached}");
    assert_eq!(fmu.do_step(reached, 1e-3), fmi2Error);
    assert!(fmu.logged(&["fmi2DoStep", "illegal call sequence in state stepFailed"]));
    assert_eq!(fmu.set_state(saved), fmi2OK);
    assert_eq!(fmu.do_step(0.005, 1e-3), fmi2OK);
    fmu.free_state(saved);
    // Recovered: the inputs and the state are those before the runaway, so the step
    // gives the bits of an instance that never failed.
    let straight = Fmu::new("straight");
    assert_eq!(straight.set_integer(vr::LOAD_SOURCE, 7), fmi2OK);
    straight.start(0.0, None);
    straight.steps(0.0, 1e-3, 5);
    assert_eq!(straight.do_step(0.005, 1e-3), fmi2OK);
    assert_eq!(
        bits(&fmu.reals(&vr::OUTPUTS)),
        bits(&straight.reals(&vr::OUTPUTS))
    );
}

#[test]
fn serialized_state_continues_bit_identically_in_a_new_instance() {
    let fmu = started("origin");
    trace(&fmu, 0.0, 25);
    let saved = fmu.get_state();
    let bytes = fmu.serialize(saved);
    let expected = trace(&fmu, 0.025, 40);

    let other = Fmu::new("copy"); // default parameters, still instantiated
    let state = other.deserialize(&bytes).expect("deserialized");
    assert_eq!(other.set_state(state), fmi2OK);
    assert_eq!(other.last_successful_time(), 0.025);
    assert_eq!(trace(&other, 0.025, 40), expected);
    // The parameters came with the state.
    let mut seed = 0;
    assert_eq!(
        unsafe { fmi2GetInteger(other.c, &vr::SEED, 1, &mut seed) },
        fmi2OK
    );
    assert_eq!(seed, 11);
    // Serializing the restored state gives the same bytes.
    let state_bytes = other.serialize(state);
    assert_eq!(state_bytes, bytes);
    other.free_state(state);
    fmu.free_state(saved);
}

#[test]
fn state_saved_before_initialisation_round_trips() {
    let fmu = Fmu::new("early");
    assert_eq!(fmu.set_real(vr::K_SP, 1.5e9), fmi2OK);
    let saved = fmu.get_state();
    let bytes = fmu.serialize(saved);
    let other = Fmu::new("early-copy");
    let state = other.deserialize(&bytes).unwrap();
    assert_eq!(other.set_state(state), fmi2OK);
    other.start(0.0, None);
    assert_eq!(other.real(vr::K_SP), 1.5e9);
    other.free_state(state);
    fmu.free_state(saved);
}

#[test]
fn a_state_keeps_whether_the_host_set_rtol() {
    // Saved before initialisation, in memory or serialized, a state restored then
    // set up with a tolerance: the host's rtol stays where it had set one, and the
    // tolerance is taken where it had not.
    for (rtol, expected) in [(Some(1e-3), 1e-3), (None, 1e-8)] {
        let fmu = Fmu::new("early");
        if let Some(x) = rtol {
            assert_eq!(fmu.set_real(vr::RTOL, x), fmi2OK);
        }
        let saved = fmu.get_state();
        let bytes = fmu.serialize(saved);
        let other = Fmu::new("early-copy");
        let state = other.deserialize(&bytes).unwrap();
        for (instance, handle) in [(&fmu, saved), (&other, state)] {
            assert_eq!(instance.set_state(handle), fmi2OK);
            assert_eq!(instance.setup_with_tolerance(0.0, 1e-8), fmi2OK);
            assert_eq!(instance.enter_init(), fmi2OK);
            assert_eq!(instance.real(vr::RTOL), expected, "rtol set: {rtol:?}");
        }
        other.free_state(state);
        fmu.free_state(saved);
    }
}

/// FNV-1a 64, as documented for the format.
fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn reseal(mut bytes: Vec<u8>) -> Vec<u8> {
    let n = bytes.len() - 8;
    let sum = fnv(&bytes[..n]);
    bytes[n..].copy_from_slice(&sum.to_le_bytes());
    bytes
}

#[test]
fn bad_bytes_are_refused_with_a_message() {
    let fmu = started("bad");
    trace(&fmu, 0.0, 3);
    let saved = fmu.get_state();
    let bytes = fmu.serialize(saved);
    fmu.free_state(saved);
    assert_eq!(&bytes[..8], b"PGEARFMU");

    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("empty", vec![], "wrong magic"),
        ("magic", [b"XXXXXXXX", &bytes[8..]].concat(), "wrong magic"),
        (
            "version",
            // Versions 1 and 2 (before the planet position errors, the origin and
            // `max_steps_per_call`) are no longer read.
            reseal([&bytes[..8], &2u32.to_le_bytes(), &bytes[12..]].concat()),
            "format version 2",
        ),
        (
            "flipped",
            {
                let mut b = bytes.clone();
                b[200] ^= 0x10;
                b
            },
            "checksum mismatch",
        ),
        ("truncated", bytes[..bytes.len() - 9].to_vec(), "checksum"),
        (
            "truncated and resealed",
            reseal(bytes[..bytes.len() - 16].to_vec()),
            "truncated",
        ),
        (
            "longer",
            reseal([&bytes[..], &[0u8; 8]].concat()),
            "the fields end after",
        ),
        (
            "guid",
            {
                let mut b = bytes.clone();
                b[17] ^= 0x01;
                reseal(b)
            },
            "GUID",
        ),
        // The integrator's derivative flag and its first field, before the
        // controller memory (f64), the counters (3 × u64) and the checksum (u64).
        (
            "derivative kept",
            {
                let mut b = bytes.clone();
                let flag = b.len() - 8 - 24 - 8 - 8 * STATES - 1;
                assert_eq!(b[flag], 0);
                b[flag] = 1;
                reseal(b)
            },
            "keep no derivative",
        ),
        (
            "derivative field",
            {
                let mut b = bytes.clone();
                let field = b.len() - 8 - 24 - 8 - 8 * STATES;
                b[field] = 1;
                reseal(b)
            },
            "its fields are not 0",
        ),
    ];
    for (what, bad, message) in cases {
        let other = Fmu::new(what);
        assert_eq!(other.deserialize(&bad), Err(fmi2Error), "{what}");
        assert!(
            other.logged(&["fmi2DeSerializeFMUstate", "cannot read the state", message]),
            "{what}: {:?}",
            other.messages()
        );
    }
}

#[test]
fn serialize_checks_the_size() {
    let fmu = started("size");
    let saved = fmu.get_state();
    let mut size = 0;
    assert_eq!(
        unsafe { fmi2SerializedFMUstateSize(fmu.c, saved, &mut size) },
        fmi2OK
    );
    let mut buffer = vec![0u8; size + 1];
    let s = unsafe { fmi2SerializeFMUstate(fmu.c, saved, buffer.as_mut_ptr().cast(), size + 1) };
    assert_eq!(s, fmi2Error);
    assert!(fmu.logged(&["fmi2SerializeFMUstate", "fmi2SerializedFMUstateSize"]));
    assert_eq!(fmu.set_state(std::ptr::null_mut()), fmi2Error);
    assert!(fmu.logged(&["fmi2SetFMUstate", "null pointer"]));
    // After rejected calls the instance is unchanged and its states can be freed.
    assert_eq!(fmu.do_step(0.0, 1e-3), fmi2OK);
    fmu.free_state(saved);
    assert_eq!(fmu.reset(), fmi2OK);
}

#[test]
fn a_handle_that_names_no_live_state_of_the_instance_is_refused_and_changes_nothing() {
    let fmu = started("owner");
    let other = started("other");
    trace(&fmu, 0.0, 5);
    let saved = fmu.get_state();
    let expected = trace(&fmu, 0.005, 10);
    let freed = fmu.get_state();
    fmu.free_state(freed);
    // A state of another instance, a freed one and an arbitrary address: the handle
    // is compared with the live states, never read.
    let garbage = 0x1234_5678_usize as fmi2FMUstate;
    for (what, handle) in [
        ("another's", saved),
        ("freed", freed),
        ("arbitrary", garbage),
    ] {
        let owner = if what == "another's" { &other } else { &fmu };
        owner.clear_log();
        assert_eq!(owner.set_state(handle), fmi2Error, "{what}");
        assert!(owner.logged(&["fmi2SetFMUstate", "is not a live state of this instance"]));
        let mut size = 7;
        assert_eq!(
            unsafe { fmi2SerializedFMUstateSize(owner.c, handle, &mut size) },
            fmi2Error,
            "{what}"
        );
        assert_eq!(size, 7);
        let mut buffer = [0u8; 16];
        assert_eq!(
            unsafe { fmi2SerializeFMUstate(owner.c, handle, buffer.as_mut_ptr().cast(), 16) },
            fmi2Error,
            "{what}"
        );
        // Neither overwritten nor freed: the slot keeps the handle.
        let mut slot = handle;
        assert_eq!(unsafe { fmi2GetFMUstate(owner.c, &mut slot) }, fmi2Error);
        assert_eq!(slot, handle);
        let bytes = fmu.serialize(saved);
        assert_eq!(
            unsafe {
                fmi2DeSerializeFMUstate(owner.c, bytes.as_ptr().cast(), bytes.len(), &mut slot)
            },
            fmi2Error
        );
        assert_eq!(slot, handle);
        assert_eq!(unsafe { fmi2FreeFMUstate(owner.c, &mut slot) }, fmi2Error);
        assert_eq!(slot, handle);
        assert!(owner.logged(&["fmi2FreeFMUstate", "is not a live state of this instance"]));
    }
    // The refusals changed nothing: the owner's state still restores its run, and the
    // other instance still steps.
    assert_eq!(fmu.set_state(saved), fmi2OK);
    assert_eq!(trace(&fmu, 0.005, 10), expected);
    trace(&other, 0.0, 3);
    // A state not freed by the host is freed with its instance (leak checks:
    // `scripts/valgrind.sh`).
    let _kept = other.get_state();
    fmu.free_state(saved);
}

/// Runs the continuation of a serialized state in a child process (this test binary
/// again, selected by an environment variable) and compares its trace bit by bit.
#[test]
fn serialized_state_continues_bit_identically_in_another_process() {
    const CHILD: &str = "PLANETARY_GEAR_FMU_STATE_FILE";
    if let Some(path) = std::env::var_os(CHILD) {
        let path = std::path::PathBuf::from(path);
        let bytes = std::fs::read(&path).unwrap();
        let fmu = Fmu::new("child");
        let state = fmu.deserialize(&bytes).expect("deserialized in the child");
        assert_eq!(fmu.set_state(state), fmi2OK);
        fmu.free_state(state);
        let out: Vec<u8> = trace(&fmu, 0.025, 40)
            .iter()
            .flat_map(|b| b.to_le_bytes())
            .collect();
        std::fs::write(path.with_extension("trace"), out).unwrap();
        return;
    }
    let fmu = started("parent");
    trace(&fmu, 0.0, 25);
    let saved = fmu.get_state();
    let bytes = fmu.serialize(saved);
    fmu.free_state(saved);
    let expected = trace(&fmu, 0.025, 40);

    let path =
        std::env::temp_dir().join(format!("planetary-gear-state-{}.bin", std::process::id()));
    std::fs::write(&path, &bytes).unwrap();
    let status = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "serialized_state_continues_bit_identically_in_another_process",
        ])
        .env(CHILD, &path)
        .status()
        .unwrap();
    assert!(status.success());
    let out = std::fs::read(path.with_extension("trace")).unwrap();
    let _ = std::fs::remove_file(&path);
    let _ = std::fs::remove_file(path.with_extension("trace"));
    let got: Vec<u64> = out
        .chunks_exact(8)
        .map(|c| u64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(got, expected);
}
