"""The model description's output dependencies against the FMU's behaviour in fmpy:
for every load source and every input, the outputs that change when the input alone
changes after a step (an input acts at once on the outputs with direct feedthrough,
FMI 2.0 §4.2.2). Over all the load sources, the outputs that an input was seen to
move are exactly those that declare it: none is missing (a host would build a wrong
evaluation order) and none is declared that never acts (a host would see an
algebraic loop that is not there, e.g. in a coupled drivetrain)."""

import collections
import shutil
import tempfile

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

LOAD_SOURCES = range(1, 9)
# Each input is changed up and down (one change could leave the turbine curve in its
# flat region 3), with planet 1's pin ahead so that the load-sharing factors move.
CHANGES = ((1.1, 0.37), (0.5, -0.37))


@pytest.fixture(scope="module")
def unpacked(fmu_path):
    directory = tempfile.mkdtemp(prefix="model-structure-")
    yield read_model_description(fmu_path), extract(fmu_path, unzipdir=directory)
    shutil.rmtree(directory, ignore_errors=True)


def moved_by_inputs(md, unzipped, source, factor, offset):
    """{input: {outputs that change when only that input changes to
    ``factor · value + offset``}} after one step."""
    variables = {v.name: v for v in md.modelVariables}
    inputs = [v for v in md.modelVariables if v.causality == "input"]
    outputs = [u.variable for u in md.outputs]
    moved = {}
    for changed in inputs:
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName="ms")
        fmu.instantiate()
        try:
            fmu.setupExperiment(startTime=0.0)
            fmu.setInteger([variables["load_source"].valueReference], [source])
            fmu.setReal([variables["e_pos1"].valueReference], [30e-6])
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
            refs = [o.valueReference for o in outputs]
            before = fmu.getReal(refs)
            value = fmu.getReal([changed.valueReference])[0]
            fmu.setReal([changed.valueReference], [factor * value + offset])
            after = fmu.getReal(refs)
            fmu.terminate()
        finally:
            fmu.freeInstance()
        moved[changed.name] = {o.name for o, a, b in zip(outputs, before, after) if a != b}
    return moved


def test_outputs_depend_on_exactly_the_inputs_that_act_on_them(unpacked):
    md, unzipped = unpacked
    declared = {u.variable.name: {d.name for d in (u.dependencies or [])} for u in md.outputs}
    seen = collections.defaultdict(set)
    for source in LOAD_SOURCES:
        for factor, offset in CHANGES:
            for changed, outputs in moved_by_inputs(md, unzipped, source, factor,
                                                    offset).items():
                for name in outputs:
                    assert changed in declared[name], (
                        f"load source {source}: {changed} moves {name}, which does not "
                        f"declare it")
                    seen[name].add(changed)
    for name, inputs in declared.items():
        assert inputs == seen[name], f"{name} declares {sorted(inputs - seen[name])} in vain"
    # Something to test: the feedthrough of the speed and torque inputs.
    assert seen["omega_c"] and seen["T_c"]
