"""A second master for the same system: a plain Gauss-Seidel loop over fmpy's
``FMU2Slave``, for comparison with libcosim's fixed-step (Jacobi) algorithm.

Each communication step runs the FMUs in the order of the signal flow, each with the
newest outputs of the others: wind, rotor (wind of this step, the shaft torque and
pitch of the last), gear (this step's rotor speed, the last generator torque),
generator (this step's generator speed, the last command), controller (this step's
generator speed). libcosim steps all FMUs from the values of the last communication
point, so the two differ by the coupling's one-step delays: a difference of order
h that shrinks with the communication step h."""

import shutil
import tempfile
import time

import numpy as np
from fmpy import extract, read_model_description

from pycli import fmpy_host

from .system import SIMULATORS, fmu_paths, initial_values

# (instance, input) <- (instance, output)
INPUTS = {
    "rotor": {"v_wind": ("wind", "v"), "pitch": ("controller", "pitch_cmd"),
              "T_shaft": ("gear", "T_c")},
    "gear": {"omega_rotor": ("rotor", "omega_r"), "T_em": ("generator", "T_em")},
    "generator": {"omega_gen": ("gear", "omega_gen"), "T_cmd": ("controller", "T_cmd")},
    "controller": {"omega_gen": ("gear", "omega_gen")},
}
ORDER = ["wind", "rotor", "gear", "generator", "controller"]


class _Slave:
    def __init__(self, name, path, directory):
        self.name = name
        self.md = read_model_description(path)
        unzipped = extract(path, unzipdir=f"{directory}/{name}")
        self.fmu = fmpy_host.instantiated(self.md, unzipped, name)
        self.vars = {v.name: v for v in self.md.modelVariables}

    def vr(self, name):
        return self.vars[name].valueReference

    def set_start(self, values):
        for name, x in values.items():
            v = self.vars[name]
            if v.type == "Integer":  # the names of system.INTEGERS
                self.fmu.setInteger([v.valueReference], [int(x)])
            else:
                self.fmu.setReal([v.valueReference], [float(x)])


def run_gauss_seidel(scenario, recorded, timings=None):
    """The scenario under the Gauss-Seidel master; returns ({"time": t,
    "instance.variable": samples}, wall seconds of the loop), sampled after every
    communication step like ``run_libcosim``. With a dict ``timings``, the seconds
    spent in each instance's fmi2DoStep are added to ``timings[instance]``."""
    scenario.check()
    values = initial_values(scenario)
    h, steps = scenario.step, int(round(scenario.stop / scenario.step))
    tmp = tempfile.mkdtemp()
    paths = fmu_paths()
    slaves = {}
    try:
        for name in ORDER:
            s = _Slave(name, str(paths[SIMULATORS[name]]), tmp)
            s.fmu.setupExperiment(startTime=0.0)
            s.set_start(values[name])
            s.fmu.enterInitializationMode()
            s.fmu.exitInitializationMode()
            slaves[name] = s
        outputs = {}  # (instance, output) -> value
        needed = {src for table in INPUTS.values() for src in table.values()}
        for inst, names in recorded.items():
            needed |= {(inst, n) for n in names}
        reads = {}
        for inst, out in needed:
            reads.setdefault(inst, []).append(out)
        read_refs = {i: [slaves[i].vr(n) for n in names] for i, names in reads.items()}
        input_refs = {i: [slaves[i].vr(n) for n in table] for i, table in INPUTS.items()}

        def read(inst):
            for n, x in zip(reads[inst], slaves[inst].fmu.getReal(read_refs[inst])):
                outputs[(inst, n)] = x

        for inst in ORDER:
            read(inst)
        record = {f"{i}.{n}": np.empty(steps) for i, names in recorded.items() for n in names}
        start = time.perf_counter()
        for k in range(steps):
            t = k * h
            for inst in ORDER:
                if inst in INPUTS:
                    slaves[inst].fmu.setReal(
                        input_refs[inst], [outputs[src] for src in INPUTS[inst].values()])
                # fmpy raises on a status other than fmi2OK.
                if timings is None:
                    slaves[inst].fmu.doStep(currentCommunicationPoint=t,
                                            communicationStepSize=h)
                else:
                    tic = time.perf_counter()
                    slaves[inst].fmu.doStep(currentCommunicationPoint=t,
                                            communicationStepSize=h)
                    timings[inst] = timings.get(inst, 0.0) + time.perf_counter() - tic
                read(inst)
            for key, arr in record.items():
                inst, name = key.split(".", 1)
                arr[k] = outputs[(inst, name)]
        wall = time.perf_counter() - start
        record["time"] = h * np.arange(1, steps + 1)
        return record, wall
    finally:
        for s in slaves.values():
            s.fmu.terminate()
            s.fmu.freeInstance()
        shutil.rmtree(tmp, ignore_errors=True)
