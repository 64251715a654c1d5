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
import math
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

from pycli import fmpy_host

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

    def check(self, names=None):
        """Refuses a value outside its range, naming the field (or ``names[field]``,
        e.g. the command's option) and the range."""
        def name(field):
            return (names or {}).get(field, field)

        if self.wind not in WIND_MODES:
            raise ValueError(f"{name('wind')} = {self.wind!r}: allowed 'steady' or 'turbulent'")
        if not 3.0 <= self.v_mean <= 25.0:
            raise ValueError(f"{name('v_mean')} = {self.v_mean} m/s: allowed [3, 25]")
        if not STEP_MIN <= self.step <= STEP_MAX:
            raise ValueError(f"{name('step')} = {self.step} s: allowed [{STEP_MIN:g}, "
                             f"{STEP_MAX:g}]")
        if not self.step * (1 - WHOLE) <= self.stop <= STOP_MAX:
            raise ValueError(f"{name('stop')} = {self.stop} s: allowed [{name('step')}, "
                             f"{STOP_MAX:g}]")
        n = whole_steps(self.stop, self.step)
        if n is None:
            raise ValueError(f"{name('stop')} = {self.stop} s: allowed a whole number of "
                             f"steps of {self.step} s ({self.stop / self.step:.12g} steps)")
        if n > MAX_STEPS:
            raise ValueError(f"{name('stop')} / {name('step')} = {n} steps: allowed at most "
                             f"{MAX_STEPS}")
        if not 0 <= self.seed <= 2**31 - 1:
            raise ValueError(f"{name('seed')} = {self.seed}: allowed [0, 2147483647]")
        if not 0.0 <= self.i_ref <= 0.5:
            raise ValueError(f"{name('i_ref')} = {self.i_ref}: allowed [0, 0.5]")


# The communication step's and the stop time's ranges [s].
STEP_MIN, STEP_MAX = 1e-5, 0.1
STOP_MAX = 1e6
# At most this many communication steps in one run: every step of every recorded
# signal is kept in memory (8 bytes each, 256 per step for the command's 31 signals
# and the time, read out of libcosim's observer chunk by chunk, `run.CHUNK`), so the
# cap bounds the arrays at about 1 GB. 4000 s at the default 1 ms step: an hour at 1 ms (3.6
# million steps) and the default 600 s are inside it.
MAX_STEPS = 4_000_000
# How close to a whole number of steps a duration must be (relative).
WHOLE = 1e-9


def whole_steps(duration, step):
    """``duration / step`` if it is a whole number (within ``WHOLE``) of at least one
    step, else None."""
    if not (math.isfinite(duration) and math.isfinite(step) and step > 0):
        return None
    k = duration / step
    n = round(k)
    return n if n >= 1 and abs(k - n) <= WHOLE * n else None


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
    variable that cannot be set (not a parameter or input, a constant, or one whose
    start value the FMU calculates), or with a value that is not a finite number of
    the variable's type inside its declared [min, max] (the type's when the variable
    declares none; an Integer also inside the 32 bits of fmi2Integer); returns them
    with the values converted. Reads the model descriptions only: nothing is run."""
    from fmpy import read_model_description

    paths = fmu_paths()
    described = {}
    checked = []
    for instance, name, value in overrides:
        if instance not in SIMULATORS:
            raise ValueError(f"--set {instance}.{name}: no instance {instance!r} "
                             f"(instances: {', '.join(SIMULATORS)})")
        model = SIMULATORS[instance]
        if model not in described:
            described[model] = read_model_description(str(paths[model])).modelVariables
        variables = described[model]
        settable = sorted(v.name for v in variables if _settable(v))
        found = [v for v in variables if v.name == name]
        if not found:
            raise ValueError(f"--set {instance}.{name}: {model} has no parameter or input "
                             f"{name!r} (it has: {', '.join(settable)})")
        v = found[0]
        if not _settable(v):
            raise ValueError(
                f"--set {instance}.{name}: {model}'s {name} cannot be set (causality "
                f"{v.causality}, variability {v.variability}, initial {v.initial}); "
                f"settable are its parameters and inputs: {', '.join(settable)}")
        if v.type not in ("Real", "Integer"):
            raise ValueError(f"--set {instance}.{name}: a {v.type} variable, and only "
                             "Real and Integer ones can be set")
        lo, hi = _declared_range(v)
        try:
            x = int(value) if v.type == "Integer" else float(value)
        except ValueError:
            raise ValueError(f"--set {instance}.{name}={value}: not a number of type "
                             f"{v.type}") from None
        if not (math.isfinite(x) and lo[0] <= x <= hi[0]):
            kind = "an integer" if v.type == "Integer" else "a finite number"
            declared = (f"in the range [{lo[1]}, {hi[1]}] that {model} declares"
                        if lo[1] or hi[1] else f"({model} declares no min or max)")
            if v.type == "Integer" and not (lo[1] and hi[1]):
                declared = (f"in [{lo[1] or INT32[0]}, {hi[1] or INT32[1]}] (fmi2Integer; "
                            f"{model} declares {'min ' + lo[1] if lo[1] else 'no min'}, "
                            f"{'max ' + hi[1] if hi[1] else 'no max'})")
            raise ValueError(f"--set {instance}.{name}={value}: allowed {kind} {declared}")
        checked.append((instance, name, x))
    return tuple(checked)


def _settable(v):
    """Whether a host may set ``v``'s value before the initialisation (FMI 2.0: a
    parameter or input that is not a constant and whose start value is not
    calculated)."""
    return (v.causality in ("parameter", "input") and v.variability != "constant"
            and v.initial != "calculated")


INT32 = (-2**31, 2**31 - 1)


def _declared_range(v):
    """(min, text), (max, text): the variable's declared min and max, else its
    type's, with the text as declared; an undeclared one is unbounded (an Integer:
    fmi2Integer's 32 bits), with the text None."""
    def bound(attribute, default):
        text = getattr(v, attribute)
        if text is None and v.declaredType is not None:
            text = getattr(v.declaredType, attribute, None)
        if text is None:
            return default, None
        return (int(text) if v.type == "Integer" else float(text)), text

    unbounded = INT32 if v.type == "Integer" else (-math.inf, math.inf)
    return bound("min", unbounded[0]), bound("max", unbounded[1])


def check_initialisation(scenario):
    """Refuses, before anything is written or run, initial values that an FMU refuses
    as a whole (a combination of parameters it cannot simulate, e.g. tooth numbers that
    are not coaxial): each FMU is instantiated with fmpy in a temporary folder, given
    the scenario's initial values and initialised, then freed. libcosim aborts the
    process on such an error (it is thrown in a worker thread), which would skip every
    clean-up; here it is a ``ValueError`` carrying the FMU's message."""
    from fmpy import extract, read_model_description

    values = initial_values(scenario)
    paths = fmu_paths()
    with tempfile.TemporaryDirectory(prefix="drivetrain-check-") as scratch:
        for instance, model in SIMULATORS.items():
            messages = []
            callbacks = fmpy_host.error_logger(messages)
            try:
                md = read_model_description(str(paths[model]))
                unzipped = extract(str(paths[model]), unzipdir=f"{scratch}/{instance}")
                fmu = fmpy_host.instantiated(md, unzipped, instance, callbacks)
            except Exception as e:  # not an FMU fmpy can load and instantiate
                raise RuntimeError(f"{paths[model]} cannot be instantiated: "
                                   f"{messages[-1] if messages else e}") from None
            variables = {v.name: v for v in md.modelVariables}
            try:
                fmu.setupExperiment(startTime=0.0)
                for name, x in values[instance].items():
                    v = variables[name]
                    if v.type == "Integer":
                        fmu.setInteger([v.valueReference], [int(x)])
                    else:
                        fmu.setReal([v.valueReference], [float(x)])
                fmu.enterInitializationMode()
                fmu.exitInitializationMode()
                fmu.terminate()
            except Exception as e:  # fmpy's FMICallException: the FMU said why in the log
                why = messages[-1] if messages else str(e)
                raise ValueError(f"{instance} ({model}) refuses the initial values: "
                                 f"{why}") from None
            finally:
                fmu.freeInstance()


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
