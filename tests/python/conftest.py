"""Shared fixtures of the FMI host tests.

The FMU is the packaged ``<target>/fmu/PlanetaryGear.fmu`` and the native reference
is ``<target>/release/planetary-gear reference``, where ``<target>`` is
``$CARGO_TARGET_DIR`` (relative to the repository root) or ``target``.
The companion ``<target>/fmu/Wind.fmu`` is packaged by
``cargo build --release -p companion-wind && target/release/wind-fmu``, and
``<target>/fmu/Controller.fmu`` by
``cargo build --release -p companion-controller && target/release/controller-fmu``;
``<target>/fmu/Rotor.fmu`` and ``<target>/fmu/Generator.fmu`` by
``cargo build --release -p companion-rotor -p companion-generator`` then
``target/release/rotor-fmu`` and ``target/release/generator-fmu``.
``scripts/test.sh`` builds all of them before it runs pytest.
"""

import csv
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import fmpy

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))  # the `study` and `drivetrain` packages
TARGET = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
FMU = TARGET / "fmu" / "PlanetaryGear.fmu"
WIND_FMU = TARGET / "fmu" / "Wind.fmu"
CONTROLLER_FMU = TARGET / "fmu" / "Controller.fmu"
ROTOR_FMU = TARGET / "fmu" / "Rotor.fmu"
GENERATOR_FMU = TARGET / "fmu" / "Generator.fmu"
BINARY = TARGET / "release" / "planetary-gear"


@pytest.fixture(scope="session")
def fmu_path():
    if not FMU.is_file():
        pytest.fail(f"{FMU} is missing: build it with "
                    "`cargo build --release && target/release/planetary-gear fmu`")
    return str(FMU)


@pytest.fixture(scope="session")
def wind_fmu_path():
    if not WIND_FMU.is_file():
        pytest.fail(
            f"{WIND_FMU} is missing: build it with "
            "`cargo build --release -p companion-wind && target/release/wind-fmu`"
        )
    return str(WIND_FMU)


@pytest.fixture(scope="session")
def controller_fmu_path():
    if not CONTROLLER_FMU.is_file():
        pytest.fail(
            f"{CONTROLLER_FMU} is missing: build it with "
            "`cargo build --release -p companion-controller && target/release/controller-fmu`"
        )
    return str(CONTROLLER_FMU)


@pytest.fixture(scope="session")
def rotor_fmu_path():
    if not ROTOR_FMU.is_file():
        pytest.fail(
            f"{ROTOR_FMU} is missing: build it with "
            "`cargo build --release -p companion-rotor && target/release/rotor-fmu`"
        )
    return str(ROTOR_FMU)


@pytest.fixture(scope="session")
def generator_fmu_path():
    if not GENERATOR_FMU.is_file():
        pytest.fail(
            f"{GENERATOR_FMU} is missing: build it with "
            "`cargo build --release -p companion-generator && target/release/generator-fmu`"
        )
    return str(GENERATOR_FMU)


@pytest.fixture(scope="session")
def drivetrain_fmus():
    """The five FMUs of the drivetrain system and its operating-point tool
    (``bash scripts/package_fmus.sh`` builds them all)."""
    from drivetrain.system import OPERATING_POINT, fmu_paths
    try:
        paths = fmu_paths()
    except FileNotFoundError as e:
        pytest.fail(str(e))
    if not OPERATING_POINT.is_file():
        pytest.fail(f"{OPERATING_POINT} is missing: run `bash scripts/package_fmus.sh`")
    return paths


@pytest.fixture(scope="session")
def shaft_load_path(tmp_path_factory):
    """The test FMU ``tests/osp/ShaftLoad`` (a shaft torque T0 + k·omega), compiled
    with the C compiler against FMPy's FMI 2.0 headers and zipped, with its OSP
    metadata beside it, as ``<tmp>/ShaftLoad.fmu``."""
    source = ROOT / "tests" / "osp" / "ShaftLoad"
    directory = tmp_path_factory.mktemp("shaft_load")
    library = directory / "ShaftLoad.so"
    headers = Path(fmpy.__file__).parent / "c-code"
    compiler = shutil.which("cc") or shutil.which("gcc")
    if compiler is None:
        pytest.fail("no C compiler (cc or gcc) to build the ShaftLoad test FMU")
    subprocess.run([compiler, "-shared", "-fPIC", "-O2", "-Wall", "-Werror",
                    f"-I{headers}", str(source / "ShaftLoad.c"), "-o", str(library)],
                   check=True)
    fmu = directory / "ShaftLoad.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(source / "modelDescription.xml", "modelDescription.xml")
        z.write(library, "binaries/linux64/ShaftLoad.so")
    shutil.copy(source / "ShaftLoad_OspModelDescription.xml", directory)
    return fmu


@pytest.fixture(scope="session")
def reference(tmp_path_factory):
    """Runs the native core like an FMI host (the `reference` subcommand) and returns
    its outputs as a structured array with the column names of its header."""
    if not BINARY.is_file():
        pytest.fail(f"{BINARY} is missing: build it with `cargo build --release`")
    directory = tmp_path_factory.mktemp("reference")
    runs = iter(range(1_000_000))

    def run(source, stop, step, inputs=None, settings=()):
        n = next(runs)
        out = directory / f"run{n}"
        command = [str(BINARY), "reference", "--source", source, "--stop", repr(stop),
                   "--step", repr(step), "--out", str(out)]
        for name, value in settings:
            command += ["--set", f"{name}={value}"]
        if inputs is not None:
            path = directory / f"inputs{n}.csv"
            write_csv(path, inputs)
            command += ["--inputs", str(path)]
        subprocess.run(command, check=True, capture_output=True, text=True)
        return read_csv(out / "reference.csv")

    return run


def write_csv(path, table):
    """Writes a structured array as CSV with round-trip numbers (repr)."""
    names = table.dtype.names
    with open(path, "w", newline="") as f:
        f.write(",".join(names) + "\n")
        for row in table:
            f.write(",".join(repr(float(row[n])) for n in names) + "\n")


def column_name(field):
    """The name of a header field `name [unit]` (the command line's convention)."""
    name, bracket, unit = field.partition(" [")
    assert bracket and unit.endswith("]"), f"`{field}` is not `name [unit]`"
    return name


def read_csv(path):
    """Reads a CSV of numbers written by the command line into a structured float64
    array named by the columns' names without units (exact parsing)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names = [column_name(field) for field in rows[0]]
    values = [tuple(float(x) for x in row) for row in rows[1:]]
    return np.array(values, dtype=[(n, np.float64) for n in names])
