"""The portable FMUs of ``scripts/package_portable.sh`` (linked against glibc 2.17)
against the native ones: the same model descriptions, binaries that need glibc 2.17
at most, and, in fmpy on this machine (the same libm), the same results bit for
bit. Behind a flag, as building them takes minutes: ``PORTABLE=1`` after
``bash scripts/package_portable.sh`` (the test fails if the FMUs are missing)."""

import os
import re
import subprocess
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest

from conftest import ROOT, TARGET

pytestmark = pytest.mark.skipif(os.environ.get("PORTABLE") != "1",
                                reason="PORTABLE=1 after bash scripts/package_portable.sh")
PORTABLE = ROOT / "target" / "fmu-portable"
NATIVE = TARGET / "fmu"
# FMU, stop time and the start values of its run (each FMU alone, inputs at their
# start values).
RUNS = [("PlanetaryGear", 2.0, {"seed": 3}), ("Wind", 20.0, {"seed": 5}), ("Rotor", 2.0, {}),
        ("Generator", 2.0, {"T_cmd": 8000.0, "omega_gen": 180.0}),
        ("Controller", 2.0, {"omega_gen": 200.0})]


def newest_glibc(library):
    symbols = subprocess.run(["objdump", "-T", str(library)], check=True, capture_output=True,
                             text=True).stdout
    return max(tuple(int(x) for x in v.split("."))
               for v in re.findall(r"\bGLIBC_(\d+(?:\.\d+)*)", symbols))


@pytest.mark.parametrize("name, stop, start", RUNS, ids=[r[0] for r in RUNS])
def test_a_portable_fmu_is_the_native_one_for_older_linux(name, stop, start, tmp_path):
    portable, native = PORTABLE / f"{name}.fmu", NATIVE / f"{name}.fmu"
    assert portable.is_file(), f"{portable} is missing: bash scripts/package_portable.sh"
    with zipfile.ZipFile(portable) as p, zipfile.ZipFile(native) as n:
        assert p.read("modelDescription.xml") == n.read("modelDescription.xml")
        binary = f"binaries/linux64/{name}.so"
        (tmp_path / "p.so").write_bytes(p.read(binary))
        (tmp_path / "n.so").write_bytes(n.read(binary))
    assert newest_glibc(tmp_path / "p.so") <= (2, 17)
    assert newest_glibc(tmp_path / "n.so") > (2, 17), "the native build is portable already"
    md = fmpy.read_model_description(str(native))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    results = [fmpy.simulate_fmu(str(fmu), stop_time=stop, output_interval=0.01,
                                 start_values=start, output=outputs)
               for fmu in (portable, native)]
    for output in outputs:
        a, b = (r[output] for r in results)
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), output
    assert any(np.ptp(results[1][o]) > 0 for o in outputs), "nothing moved"
