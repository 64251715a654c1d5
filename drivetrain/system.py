"""The system: scenario, static operating point, OSP system structure.

``write_system(directory, scenario)`` puts everything libcosim needs into one
directory: the five FMUs, the OSP metadata of the three with mechanical ports (the
gear's ``rotor_shaft`` and ``generator_shaft``, the rotor's and the generator's
``shaft``) and ``OspSystemStructure.xml``. Connections:

    wind.v               -> rotor.v_wind
    rotor.shaft          <-> gear.rotor_shaft     (omega_r -> omega_rotor, T_c -> T_shaft)
    gear.generator_shaft <-> generator.shaft      (omega_gen -> omega_gen, T_em -> T_em)
    gear.omega_gen       -> controller.omega_gen
    controller.T_cmd     -> generator.T_cmd
    controller.pitch_cmd -> rotor.pitch

The gear FMU (load source 8) carries the main shaft and the generator rotor's
inertia (rigidly on its sun); the rotor FMU the rotor's inertia; the generator FMU
the converter. Each joint that is cut by the coupling has a heavy inertia on the
side that receives the torque, which keeps the one-step delay of the fixed-step
algorithm stable (docs/DRIVETRAIN.md).

Every state starts at the static operating point of the scenario's mean wind
(``operating-point``, crates/turbine-steady), so the loop starts in its equilibrium
and not in the stalled one that exists at high wind (docs/DRIVETRAIN.md).
"""

import json
import os
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGET = ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
FMU_DIR = TARGET / "fmu"
OPERATING_POINT = TARGET / "release" / "operating-point"

# Instance name -> FMU model identifier.
SIMULATORS = {
    "wind": "Wind",
    "rotor": "Rotor",
    "gear": "PlanetaryGear",
    "generator": "Generator",
    "controller": "Controller",
}
# OSP metadata of the FMUs with mechanical ports: where it is kept in the repository
# (the gear's is written beside its FMU by packaging).
OSP_METADATA = {
    "PlanetaryGear": FMU_DIR / "PlanetaryGear_OspModelDescription.xml",
    "Rotor": ROOT / "fmus" / "rotor" / "Rotor_OspModelDescription.xml",
    "Generator": ROOT / "fmus" / "generator" / "Generator_OspModelDescription.xml",
}
WIND_MODES = {"steady": 0, "turbulent": 1}
SHAFT_COUPLED = 8
# The gear stage's ratio 1 + z_r/z_s = 120/21 and the WindPACT gearbox ratio 87.965
# (FAST test 13 GBRatio): the rigid stages after the planetary stage make up the rest.
GEARBOX_RATIO = 87.965
STAGE_RATIO = 120 / 21


@dataclass(frozen=True)
class Scenario:
    """One closed-loop run."""

    wind: str = "turbulent"  # "steady" or "turbulent" (Kaimal about v_mean)
    v_mean: float = 12.0  # m/s
    seed: int = 1
    i_ref: float = 0.14  # IEC class B
    step: float = 1e-3  # communication step, s
    stop: float = 600.0  # s
    # Further initial values, ((instance, variable, value), ...), applied over the
    # operating point's (see ``check_overrides``).
    overrides: tuple = ()

    def check(self):
        if self.wind not in WIND_MODES:
            raise ValueError(f"wind = {self.wind!r}: allowed 'steady' or 'turbulent'")
        if not 3.0 <= self.v_mean <= 25.0:
            raise ValueError(f"v_mean = {self.v_mean} m/s: allowed [3, 25]")
        if not 1e-5 <= self.step <= 0.1:
            raise ValueError(f"step = {self.step} s: allowed [1e-5, 0.1]")
        if not self.step <= self.stop <= 1e6:
            raise ValueError(f"stop = {self.stop} s: allowed [step, 1e6]")
        if not 0 <= self.seed <= 2**31 - 1:
            raise ValueError(f"seed = {self.seed}: allowed [0, 2147483647]")
        if not 0.0 <= self.i_ref <= 0.5:
            raise ValueError(f"i_ref = {self.i_ref}: allowed [0, 0.5]")


def operating_point(v):
    """The static operating point at steady wind ``v`` (crates/turbine-steady)."""
    if not OPERATING_POINT.exists():
        raise FileNotFoundError(
            f"{OPERATING_POINT} is missing: run `cargo build --release -p turbine-steady`")
    out = subprocess.run([str(OPERATING_POINT), repr(float(v))], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out)


def check_overrides(overrides):
    """Refuses an override of an instance or variable the system does not have, of a
    variable that is not a parameter or input, or with a value that is not a number of
    the variable's type; returns them with the values converted."""
    from fmpy import read_model_description

    paths = fmu_paths()
    checked = []
    for instance, name, value in overrides:
        if instance not in SIMULATORS:
            raise ValueError(f"--set {instance}.{name}: no instance {instance!r} "
                             f"(instances: {', '.join(SIMULATORS)})")
        md = read_model_description(str(paths[SIMULATORS[instance]]))
        found = [v for v in md.modelVariables if v.name == name]
        if not found or found[0].causality not in ("parameter", "input"):
            settable = sorted(v.name for v in md.modelVariables
                              if v.causality in ("parameter", "input"))
            raise ValueError(f"--set {instance}.{name}: {SIMULATORS[instance]} has no "
                             f"parameter or input {name!r} (it has: {', '.join(settable)})")
        try:
            x = int(value) if found[0].type == "Integer" else float(value)
        except ValueError:
            raise ValueError(f"--set {instance}.{name}={value}: not a number of type "
                             f"{found[0].type}") from None
        checked.append((instance, name, x))
    return tuple(checked)


def initial_values(scenario):
    """{instance: {variable: value}} for the scenario (Integers: ``INTEGERS`` and the
    overridden Integer variables)."""
    values = _operating_point_values(scenario)
    for instance, name, x in scenario.overrides:
        values[instance][name] = x
    return values


def _operating_point_values(scenario):
    op = operating_point(scenario.v_mean)
    return {
        "wind": {"mode": WIND_MODES[scenario.wind], "v_mean": scenario.v_mean,
                 "seed": scenario.seed, "I_ref": scenario.i_ref},
        "rotor": {"omega_start": op["rotor_speed"], "v_wind": scenario.v_mean,
                  "pitch": op["pitch"], "T_shaft": op["aero_torque"]},
        "gear": {"load_source": SHAFT_COUPLED, "omega_in": op["rotor_speed"],
                 "T_in": op["aero_torque"], "hss_ratio": GEARBOX_RATIO / STAGE_RATIO,
                 "omega_rotor": op["rotor_speed"], "T_em": op["generator_torque"]},
        "generator": {"T_start": op["generator_torque"], "T_cmd": op["generator_torque"],
                      "omega_gen": op["generator_speed"]},
        "controller": {"speed_start": op["generator_speed"], "pitch_start": op["pitch"],
                       "omega_gen": op["generator_speed"]},
    }


# The Integer variables among the initial values (every other one is a Real).
INTEGERS = {"mode", "seed", "load_source"}


def _value(name, x):
    if name in INTEGERS or isinstance(x, int):
        return f'<Integer value="{int(x)}"/>'
    return f'<Real value="{float(x)!r}"/>'


def structure(scenario):
    """The text of OspSystemStructure.xml for ``scenario``."""
    scenario.check()
    values = initial_values(scenario)
    simulators = []
    for name, model in SIMULATORS.items():
        rows = "\n".join(
            f'        <InitialValue variable="{k}">{_value(k, v)}</InitialValue>'
            for k, v in values[name].items())
        simulators.append(f'    <Simulator name="{name}" source="{model}.fmu">\n'
                          f'      <InitialValues>\n{rows}\n      </InitialValues>\n'
                          f'    </Simulator>')
    signals = [("wind", "v", "rotor", "v_wind"),
               ("gear", "omega_gen", "controller", "omega_gen"),
               ("controller", "T_cmd", "generator", "T_cmd"),
               ("controller", "pitch_cmd", "rotor", "pitch")]
    groups = [("rotor", "shaft", "gear", "rotor_shaft"),
              ("gear", "generator_shaft", "generator", "shaft")]
    connections = [
        f'    <VariableConnection>\n      <Variable simulator="{a}" name="{x}"/>\n'
        f'      <Variable simulator="{b}" name="{y}"/>\n    </VariableConnection>'
        for a, x, b, y in signals
    ] + [
        f'    <VariableGroupConnection>\n      <VariableGroup simulator="{a}" name="{x}"/>\n'
        f'      <VariableGroup simulator="{b}" name="{y}"/>\n    </VariableGroupConnection>'
        for a, x, b, y in groups
    ]
    nl = "\n"
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<!-- The closed-loop drivetrain: {scenario.wind} wind at {scenario.v_mean} m/s (seed {scenario.seed}),
     every state at the static operating point of that wind. Written by drivetrain/system.py. -->
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <StartTime>0.0</StartTime>
  <BaseStepSize>{scenario.step!r}</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
{nl.join(simulators)}
  </Simulators>
  <Connections>
{nl.join(connections)}
  </Connections>
</OspSystemStructure>
"""


def fmu_paths():
    """The packaged FMUs, refusing to go on without one of them."""
    paths = {model: FMU_DIR / f"{model}.fmu" for model in SIMULATORS.values()}
    missing = [str(p) for p in paths.values() if not p.exists()]
    if missing:
        raise FileNotFoundError(
            "FMUs missing (run `bash scripts/drivetrain.sh`, which packages them): "
            + ", ".join(missing))
    return paths


def write_system(directory, scenario):
    """Writes the FMUs, their OSP metadata and OspSystemStructure.xml to ``directory``."""
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    for model, path in fmu_paths().items():
        shutil.copy(path, directory / path.name)
    for model, path in OSP_METADATA.items():
        shutil.copy(path, directory / f"{model}_OspModelDescription.xml")
    (directory / "OspSystemStructure.xml").write_text(structure(scenario))
    return directory
