//! `reference --inputs` through the binary: the inputs applied at each communication
//! point are the table interpolated linearly (checked against an independent
//! interpolation), headers with units and `;` separators are read, and the
//! messages about the table (ignored columns, its end, sources without inputs) are
//! given; an inputs file that is the output is refused. fmpy's own handling of the
//! same table is compared in `tests/python/test_inputs.py`.

mod cli_common;

use std::fs;
use std::path::Path;
use std::process::Command;

use cli_common::{column, read_csv};

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("pg-inputs-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// `reference` of load source `source` to `stop` in 10 ms steps, the inputs from
/// the file `inputs`, into `out`: whether it succeeded, and its standard error.
fn reference(source: &str, stop: &str, inputs: &Path, out: &Path) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_planetary-gear"))
        .arg("reference")
        .args([
            "--source", source, "--stop", stop, "--step", "0.01", "--inputs",
        ])
        .arg(inputs)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Linear interpolation in the table `(t, v)`, values held outside it.
fn interpolate(table: &[(f64, f64)], t: f64) -> f64 {
    if t <= table[0].0 {
        return table[0].1;
    }
    for w in table.windows(2) {
        let ((t0, v0), (t1, v1)) = (w[0], w[1]);
        if t <= t1 {
            return v0 + (v1 - v0) * (t - t0) / (t1 - t0);
        }
    }
    table[table.len() - 1].1
}

#[test]
fn torque_input_follows_the_interpolated_table() {
    let dir = scratch("interp");
    let table = [(0.0, 700e3), (0.033, 500e3), (0.1, 650e3), (0.17, 600e3)];
    let mut text = String::from("time [s];T_in [N.m];v_wind [m/s]\n");
    for (t, v) in table {
        text.push_str(&format!("{t};{v};9\n"));
    }
    let path = dir.join("in.csv");
    fs::write(&path, text).unwrap();
    let out = dir.join("out");
    let (ok, err) = reference("torque_input", "0.2", &path, &out);
    assert!(ok, "{err}");
    assert!(
        err.contains("column v_wind is ignored by load source torque_input"),
        "{err}"
    );
    assert!(
        err.contains("ends at t = 0.17 s, before the stop time 0.2 s"),
        "{err}"
    );
    let (header, rows) = read_csv(&out.join("reference.csv"));
    let t_c = header.iter().position(|h| h == "T_c [N.m]").unwrap();
    let (time, torque) = (column(&rows, 0), column(&rows, t_c));
    assert_eq!(rows.len(), 21);
    // The carrier torque at t_k+1 is the input applied over the step from t_k.
    for k in 0..20 {
        let expected = interpolate(&table, time[k]);
        assert!(
            (torque[k + 1] - expected).abs() <= 1e-9 * expected,
            "t = {}: {} vs {expected}",
            time[k],
            torque[k + 1]
        );
    }
    // Not piecewise constant: between rows the value is neither neighbour's.
    assert!((torque[3] - 500e3).abs() > 1e3 && (torque[3] - 700e3).abs() > 1e3);
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_inputs_file_for_a_source_without_inputs_is_refused() {
    let dir = scratch("refuse");
    let path = dir.join("in.csv");
    let out = dir.join("out");
    // Tables refused for the load source `source`, with the message and no output.
    let refused = |source: &str, table: &str, message: &str| {
        fs::write(&path, table).unwrap();
        let (ok, err) = reference(source, "0.1", &path, &out);
        assert!(!ok && err.contains(message), "{err}");
        assert!(!out.exists());
    };
    refused(
        "weibull_wind",
        "time,T_in\n0,1\n",
        "load source weibull_wind takes no inputs",
    );
    refused(
        "torque_input",
        "time;T_in\n0;1,5\n",
        "line 2, column T_in: `1,5` is not a number (use a decimal point",
    );
    // A column that is no input: the message lists every Real input of the FMU.
    refused(
        "torque_input",
        "time,k_sp\n0,1e9\n",
        "`k_sp` is not an input of the FMU (inputs: T_in, omega_in, v_wind, T_gen, \
         omega_rotor, T_em)",
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn an_inputs_file_that_is_the_output_is_refused_and_kept() {
    let dir = scratch("same");
    let table = "time,T_in\n0,600000\n1,600000\n";
    let path = dir.join("reference.csv");
    fs::write(&path, table).unwrap();
    std::os::unix::fs::symlink("reference.csv", dir.join("link.csv")).unwrap();
    // By its own name and through a link: the run would replace it.
    for given in [&path, &dir.join("link.csv")] {
        let (ok, err) = reference("torque_input", "0.1", given, &dir);
        assert!(!ok, "accepted");
        assert!(
            err.contains("which the run would replace; give another --out"),
            "{err}"
        );
        assert_eq!(fs::read_to_string(&path).unwrap(), table);
    }
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_input_given_by_set_and_by_the_inputs_file_is_refused() {
    let dir = scratch("twice");
    let path = dir.join("in.csv");
    fs::write(&path, "time,T_in\n0,5e5\n1,5e5\n").unwrap();
    let out = dir.join("out");
    let reference_with = |set: &str| {
        Command::new(env!("CARGO_BIN_EXE_planetary-gear"))
            .args(["reference", "--source", "torque_input", "--set", set])
            .args(["--stop", "0.1", "--step", "0.01", "--inputs"])
            .arg(&path)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap()
    };
    let result = reference_with("T_in=4e5");
    let err = String::from_utf8_lossy(&result.stderr);
    assert!(!result.status.success(), "{err}");
    assert!(
        err.contains("T_in is given twice (--set T_in=4e5 and column T_in of --inputs"),
        "{err}"
    );
    assert!(!out.exists());
    // An input the file does not have may be set.
    let result = reference_with("v_wind=9");
    assert!(
        result.status.success(),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
    fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_byte_order_mark_before_the_header_is_ignored() {
    let dir = scratch("bom");
    let table = "time [s],T_in [N.m]\n0,700000\n0.05,500000\n0.1,600000\n";
    let (plain, marked) = (dir.join("plain.csv"), dir.join("marked.csv"));
    fs::write(&plain, table).unwrap();
    fs::write(&marked, format!("\u{feff}{table}")).unwrap();
    assert_eq!(&fs::read(&marked).unwrap()[..3], b"\xef\xbb\xbf");
    let (ok, err) = reference("torque_input", "0.1", &plain, &dir.join("a"));
    assert!(ok, "{err}");
    let (ok, err) = reference("torque_input", "0.1", &marked, &dir.join("b"));
    assert!(ok, "{err}");
    assert_eq!(
        fs::read(dir.join("a/reference.csv")).unwrap(),
        fs::read(dir.join("b/reference.csv")).unwrap()
    );
    fs::remove_dir_all(&dir).unwrap();
}
