"""The examples in `examples/` run as a user runs them, and show what they say:
fmpy with a parameter change and an input signal (a plot), libcosimpy with observers,
and the Rust `fmi` importer (built by `cargo test`)."""

import subprocess
import sys

from conftest import ROOT, TARGET

EXAMPLES = ROOT / "examples"


def run(command):
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_fmpy_example_plots_the_gust_response(fmu_path, tmp_path):
    out = run([sys.executable, str(EXAMPLES / "fmpy_torque_input.py"), "--out", str(tmp_path)])
    png = tmp_path / "fmpy_torque_input.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # The peak force follows the 30 % gust: 1.3 × the static share at rated torque.
    peak = float(out.split("peak F_sp1 = ")[1].split(" kN")[0])
    assert abs(peak - 1.3 * 275.9) < 0.05 * 1.3 * 275.9, out


def test_libcosim_example_reports_the_cyclic_run(fmu_path):
    out = run([sys.executable, str(EXAMPLES / "libcosim_execution.py")])
    assert "load_source = 6 (cyclic)" in out, out
    assert "t = 5.0 s" in out, out
    mean = float(out.split("mean ")[1].split(" kN")[0])
    assert abs(mean - 275.9) < 0.01 * 275.9, out


def test_rust_importer_example_follows_the_torque_step(fmu_path):
    binary = TARGET / "release" / "examples" / "fmi_importer"
    assert binary.is_file(), f"{binary} is missing: `cargo test --release` builds it"
    out = run([str(binary), fmu_path])
    rows = [line.split() for line in out.splitlines()[1:]]
    assert len(rows) == 10
    before, after = float(rows[4][2]), float(rows[-1][2])
    # A step from 700 to 800 kN·m scales the static mesh force by 8/7.
    assert abs(before - 275.9) < 0.01 * 275.9, out
    assert abs(after - 275.9 * 8 / 7) < 0.01 * 275.9 * 8 / 7, out
