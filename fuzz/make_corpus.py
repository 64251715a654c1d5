"""Writes the seed corpora of the libFuzzer targets into fuzz/corpus/<target>/.

deserialize_state: serialized FMU states of the packaged FMU (target/fmu/
PlanetaryGear.fmu, driven by fmpy) in several states and configurations, each as
a target input: control byte 1 | stage << 1 (the target appends the checksum), then
the state without its 8-byte checksum. parameter_set: a start time and
(selector, value) records (see fuzz_targets/parameter_set.rs).

Run from the repository root after
`cargo build --release && target/release/planetary-gear fmu`:
    .venv/bin/python fuzz/make_corpus.py
"""

import pathlib
import struct

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parent
FMU = ROOT.parent / "target" / "fmu" / "PlanetaryGear.fmu"


def write(target, name, data):
    folder = ROOT / "corpus" / target
    folder.mkdir(parents=True, exist_ok=True)
    (folder / name).write_bytes(bytes(data))


def main():
    md = read_model_description(str(FMU))
    unzipped = extract(str(FMU))
    refs = {v.name: v.valueReference for v in md.modelVariables}

    def slave(reals=(), integers=(), start=0.0, steps=0, h=0.01, stage=2):
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                        modelIdentifier=md.coSimulation.modelIdentifier,
                        instanceName="corpus")
        fmu.instantiate()
        for name, x in reals:
            fmu.setReal([refs[name]], [x])
        for name, x in integers:
            fmu.setInteger([refs[name]], [x])
        if stage >= 1:
            fmu.setupExperiment(startTime=start)
            fmu.enterInitializationMode()
        if stage >= 2:
            fmu.exitInitializationMode()
            t = start
            for _ in range(steps):
                try:
                    fmu.doStep(t, h)
                except Exception:  # fmi2Discard: the budget was spent
                    break
                t += h
        data = fmu.serializeFMUstate(fmu.getFMUstate())
        fmu.freeInstance()
        return [1 | (stage << 1)] + list(data[:-8])

    write("deserialize_state", "instantiated", slave(stage=0))
    write("deserialize_state", "initialization", slave(stage=1))
    write("deserialize_state", "adaptive_after_steps", slave(steps=2))
    write("deserialize_state", "rk4_after_steps",
          slave(integers=[("solver", 2)], start=5.0, steps=2))
    write("deserialize_state", "coupled", slave(integers=[("load_source", 7)], steps=1))
    write("deserialize_state", "shaft_coupled",
          slave(reals=[("T_in", 7e5), ("T_em", 7e5 / (120 / 21) / 15.393875)],
                integers=[("load_source", 8)], steps=2))
    write("deserialize_state", "step_discarded",
          slave(integers=[("max_steps_per_call", 10)], steps=1, h=1.0))

    params = [v.name for v in md.modelVariables if v.causality in ("parameter", "input")]

    def record(name, x):
        return [params.index(name)] + list(struct.pack("<d", x))

    def record_int(name, x):
        return [params.index(name)] + list(struct.pack("<q", x))

    write("parameter_set", "defaults", list(struct.pack("<d", 0.0)) + record("T_in", 7e5))
    extreme = list(struct.pack("<d", 1e12))
    for name, x in [("k_sp", 5e-324), ("b_rp", 1e308), ("J_p", 1e20),
                    ("module", 15000.0), ("rtol", 1e-2)]:
        extreme += record(name, x)
    write("parameter_set", "extreme", extreme)
    write("parameter_set", "rk4_small_step",
          list(struct.pack("<d", 0.0)) + record_int("solver", 2)
          + record("rk4_step", 1e-6) + record("omega_const", 100.0))
    write("parameter_set", "coupled_runaway",
          list(struct.pack("<d", 0.0)) + record_int("load_source", 7)
          + record("T_in", 1e9) + record("T_gen", 0.0) + record("v_wind", 10.0))


if __name__ == "__main__":
    main()
