"""`reference --inputs` against fmpy's own handling of the same input table: linear
interpolation between rows, a step at a repeated time, the last values held past the
table's end; and the CSV column convention against fmpy's result names and the model
description's units.

The table is written for `reference` with units in the header and `;` separators,
and given to fmpy as the structured array it reads, so both read the same numbers.
"""

import subprocess

import fmpy
import numpy as np
from fmpy import read_model_description

from conftest import BINARY, read_csv

H = 0.01
STOP = 1.2


def table():
    """T_in and omega_in at rows off the communication grid, a step at t = 0.5 (on
    the grid) and an end at t = 1.0, before the stop time."""
    rows = [(0.0, 700e3, 2.1428), (0.137, 640e3, 2.0), (0.5, 610e3, 2.05),
            (0.5, 520e3, 1.9), (0.8134, 690e3, 2.2), (1.0, 600e3, 2.1)]
    return np.array(rows, dtype=[("time", np.float64), ("T_in", np.float64),
                                 ("omega_in", np.float64)])


def run_reference(tmp_path, signals):
    path = tmp_path / "inputs.csv"
    with open(path, "w") as f:
        f.write("time [s];T_in [N.m];omega_in [rad/s]\n")
        for row in signals:
            f.write(";".join(repr(float(x)) for x in row) + "\n")
    out = tmp_path / "ref"
    done = subprocess.run([str(BINARY), "reference", "--source", "torque_speed_input",
                           "--stop", repr(STOP), "--step", repr(H), "--inputs", str(path),
                           "--out", str(out)], check=True, capture_output=True, text=True)
    return read_csv(out / "reference.csv"), done.stderr


def test_inputs_are_interpolated_as_fmpy_interpolates_them(fmu_path, tmp_path):
    signals = table()
    outputs = [v.name for v in read_model_description(fmu_path).modelVariables
               if v.causality == "output"]
    result = fmpy.simulate_fmu(fmu_path, start_time=0.0, stop_time=STOP, output_interval=H,
                               start_values={"load_source": 5}, input=signals,
                               output=outputs + ["T_in", "omega_in"])
    ref, stderr = run_reference(tmp_path, signals)
    assert "ends at t = 1 s" in stderr and "held" in stderr, stderr
    assert len(result) == len(ref) == int(round(STOP / H)) + 1
    np.testing.assert_allclose(result["time"], ref["time"], rtol=1e-12, atol=0)
    for name in outputs:
        same = result[name].view(np.uint64) == ref[name].view(np.uint64)
        assert same.all(), f"{name} differs first at t = {result['time'][~same][0]}"
    # What the inputs were, independently of both: linear between rows, the value
    # after the step from t = 0.5 on, the last row's values after t = 1.
    t = result["time"][:-1]
    expected = np.where(t < 0.5 - 1e-12,
                        np.interp(t, [0.0, 0.137, 0.5], [700e3, 640e3, 610e3]),
                        np.interp(t, [0.5, 0.8134, 1.0], [520e3, 690e3, 600e3]))
    # The torque input of the step from t_k is the carrier torque reported at t_k+1.
    np.testing.assert_allclose(ref["T_c"][1:], expected, rtol=1e-12)
    assert not np.allclose(ref["T_c"][1:], np.repeat(signals["T_in"][0], len(t)))


def test_reference_columns_are_fmpy_names_with_model_description_units(fmu_path, tmp_path):
    description = read_model_description(fmu_path)
    units = {}
    for v in description.modelVariables:
        unit = v.unit if v.unit is not None else (v.declaredType.unit if v.declaredType else None)
        units[v.name] = unit
    outputs = [v.name for v in description.modelVariables if v.causality == "output"]
    out = tmp_path / "ref"
    subprocess.run([str(BINARY), "reference", "--stop", "0.02", "--step", "0.01", "--out",
                    str(out)], check=True, capture_output=True)
    header = (out / "reference.csv").read_text().splitlines()[0].split(",")
    result = fmpy.simulate_fmu(fmu_path, stop_time=0.02, output_interval=0.01, output=outputs)
    assert header == ["time [s]"] + [f"{n} [{units[n]}]" for n in result.dtype.names[1:]]
