"""The packaged FMU in libcosim (through libcosimpy): an execution with observers,
every parameter settable (the coded Integers `load_source` and `solver` included),
the `coupled` and `torque_input` sources driven through the execution and equal to
the same runs in fmpy, and an OSP system structure that connects the FMU by its OSP
mechanical ports."""

import math
import shutil

import numpy as np
import pytest
from lxml import etree
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimManipulator import CosimManipulator
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

NANOS = 1_000_000_000
STEP = 10_000_000  # 10 ms
STOP = 2 * NANOS
RATIO = 1 + 99 / 21


@pytest.fixture(autouse=True)
def quiet_libcosim():
    # libcosim instantiates with logging on; keep its trace of every call quiet.
    log_output_level(CosimLogLevel.WARNING)


def references_of(execution, index):
    return {v.name.decode(): v.reference for v in execution.slave_variables(index)}


def test_libcosim_runs_the_fmu_and_reads_plausible_outputs(fmu_path):
    execution = CosimExecution.from_step_size(step_size=STEP)
    slave = CosimLocalSlave(fmu_path=fmu_path, instance_name="gear")
    index = execution.add_local_slave(local_slave=slave)
    assert index == 0
    references = references_of(execution, index)
    names = ["v", "T_c", "omega_c", "F_sp1", "F_rp1", "T_rated", "F_mesh_rated"]
    for name in names + ["load_source", "solver"]:
        assert name in references, name

    last = CosimObserver.create_last_value()
    series = CosimObserver.create_time_series()
    assert execution.add_observer(observer=last)
    assert execution.add_observer(observer=series)
    assert series.start_time_series(index, value_reference=references["F_sp1"],
                                    variable_type=CosimVariableType.REAL)

    assert execution.simulate_until(target_time=STOP)
    status = execution.status()
    assert status.current_time == STOP

    values = dict(zip(names, last.last_real_values(index, [references[n] for n in names])))
    for name, value in values.items():
        assert math.isfinite(value), name
    assert 0 < values["v"] < 40
    assert 0 < values["T_c"] <= 1.01 * values["T_rated"]
    assert 0 < values["omega_c"] < 3
    # The static share of one mesh: T_c / (2 N r_bc) = T_c · F_mesh_rated / T_rated.
    static = values["T_c"] * values["F_mesh_rated"] / values["T_rated"]
    assert abs(values["F_sp1"] - static) < 0.5 * static
    assert abs(values["F_rp1"] - static) < 0.5 * static

    times, steps, samples = series.time_series_real_samples(
        index, value_reference=references["F_sp1"], from_step=1, sample_count=50)
    assert len(samples) == 50
    assert all(math.isfinite(x) for x in samples)
    assert list(steps) == list(range(1, 51))
    assert all(t2 - t1 == STEP for t1, t2 in zip(times, times[1:]))


# Signals applied at the start of step k (t_k = k·h) and held over it.
def carrier_torque(t):
    return 700e3 * (1 + 0.1 * math.sin(2 * math.pi * 0.8 * t))


def generator_torque(t):
    # Balances the carrier torque through the ratio, with a small offset, so the
    # free rigid-body motion of the coupled source does not run away.
    return carrier_torque(t) / RATIO - 50.0


CASES = {
    "coupled": (7, {"T_in": carrier_torque, "T_gen": generator_torque}),
    "torque_input": (3, {"T_in": carrier_torque}),
}
OBSERVED = ["omega_c", "omega_s", "T_c", "T_s", "F_sp1", "F_rp2", "x_sp1"]


def run_libcosim(fmu_path, code, signals, steps, h_ns, parameters):
    execution = CosimExecution.from_step_size(step_size=h_ns)
    index = execution.add_local_slave(
        local_slave=CosimLocalSlave(fmu_path=fmu_path, instance_name="gear"))
    refs = references_of(execution, index)
    assert execution.integer_initial_value(index, refs["load_source"], code)
    for name, value in parameters.items():
        if isinstance(value, int):
            assert execution.integer_initial_value(index, refs[name], value)
        else:
            assert execution.real_initial_value(index, refs[name], value)
    manipulator = CosimManipulator.create_override()
    assert execution.add_manipulator(manipulator=manipulator)
    last = CosimObserver.create_last_value()
    assert execution.add_observer(observer=last)
    names = list(signals)
    rows = []
    for k in range(steps):
        t = k * h_ns / NANOS
        assert manipulator.slave_real_values(index, [refs[n] for n in names],
                                             [signals[n](t) for n in names])
        assert execution.step()
        rows.append(last.last_real_values(index, [refs[n] for n in OBSERVED])
                    + last.last_integer_values(index, [refs["load_source"]]))
    return np.array(rows)


def run_fmpy(fmu_path, code, signals, steps, h_ns, parameters):
    """The same calls as libcosim makes, with its times (integer nanoseconds)."""
    description = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in description.modelVariables}
    directory = extract(fmu_path)
    try:
        fmu = FMU2Slave(guid=description.guid, unzipDirectory=directory,
                        modelIdentifier=description.coSimulation.modelIdentifier,
                        instanceName="gear")
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setInteger([vr["load_source"]], [code])
        for name, value in parameters.items():
            if isinstance(value, int):
                fmu.setInteger([vr[name]], [value])
            else:
                fmu.setReal([vr[name]], [value])
        fmu.exitInitializationMode()
        rows = []
        names = list(signals)
        for k in range(steps):
            t = k * h_ns / NANOS
            fmu.setReal([vr[n] for n in names], [signals[n](t) for n in names])
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h_ns / NANOS)
            rows.append(list(fmu.getReal([vr[n] for n in OBSERVED]))
                        + list(fmu.getInteger([vr["load_source"]])))
        fmu.terminate()
        fmu.freeInstance()
    finally:
        shutil.rmtree(directory, ignore_errors=True)
    return np.array(rows)


@pytest.mark.parametrize("source", sorted(CASES))
def test_driven_sources_in_libcosim_equal_fmpy(fmu_path, source):
    """The source is selected in libcosim through the coded Integer `load_source`
    (and the solver through `solver`), its inputs are driven through the execution by
    an override manipulator, and every output equals fmpy's run of the same calls."""
    code, signals = CASES[source]
    parameters = {"solver": 2, "rk4_step": 1e-4, "seed": 3}
    steps = 150
    cosim = run_libcosim(fmu_path, code, signals, steps, STEP, parameters)
    reference = run_fmpy(fmu_path, code, signals, steps, STEP, parameters)
    assert np.all(cosim[:, -1] == code), "libcosim did not set load_source"
    np.testing.assert_array_equal(cosim, reference)
    # The driven torque reached the model: T_c follows the input signal.
    t = np.arange(steps) * STEP / NANOS
    np.testing.assert_allclose(cosim[:, OBSERVED.index("T_c")],
                               [carrier_torque(x) for x in t], rtol=1e-12)


def test_osp_system_structure_connects_the_mechanical_ports(fmu_path, shaft_load_path,
                                                            tmp_path):
    """An OSP system structure wires a constant driving torque to the carrier port and
    a linear generator load T = T0 + k·omega to the sun port, by VariableGroup
    connections of the ports in the OSP metadata. The closed loop must settle at the
    steady state of the torque balance T_in = ratio·(T0 + k·omega_s), and approach it
    with the time constant of the drivetrain's inertia at the carrier,
    I = I_c + ratio²·J_s + N·J_p·(a/r_p)²."""
    # libcosim crashes on metadata that is not well-formed XML: check it strictly first.
    for path in [fmu_path.replace(".fmu", "_OspModelDescription.xml"),
                 str(shaft_load_path).replace(".fmu", "_OspModelDescription.xml")]:
        etree.parse(path)
    shutil.copy(fmu_path, tmp_path / "PlanetaryGear.fmu")
    shutil.copy(fmu_path.replace(".fmu", "_OspModelDescription.xml"), tmp_path)
    shutil.copy(shaft_load_path, tmp_path / "ShaftLoad.fmu")
    shutil.copy(str(shaft_load_path).replace(".fmu", "_OspModelDescription.xml"), tmp_path)
    t_in, k, omega_rated = 700e3, 200.0, 2.1428
    omega_s_steady = RATIO * omega_rated
    t0 = t_in / RATIO - k * omega_s_steady
    omega_start = 0.9 * omega_rated
    (tmp_path / "OspSystemStructure.xml").write_text(f"""<?xml version="1.0" encoding="UTF-8"?>
<OspSystemStructure xmlns="http://opensimulationplatform.com/MSMI/OSPSystemStructure" version="0.1">
  <BaseStepSize>0.001</BaseStepSize>
  <Algorithm>fixedStep</Algorithm>
  <Simulators>
    <Simulator name="rotor" source="ShaftLoad.fmu">
      <InitialValues><InitialValue variable="T0"><Real value="{t_in!r}"/></InitialValue></InitialValues>
    </Simulator>
    <Simulator name="gear" source="PlanetaryGear.fmu">
      <InitialValues>
        <InitialValue variable="load_source"><Integer value="7"/></InitialValue>
        <InitialValue variable="omega_in"><Real value="{omega_start!r}"/></InitialValue>
        <InitialValue variable="T_in"><Real value="{t_in!r}"/></InitialValue>
        <InitialValue variable="T_gen"><Real value="{t0 + k * RATIO * omega_start!r}"/></InitialValue>
      </InitialValues>
    </Simulator>
    <Simulator name="generator" source="ShaftLoad.fmu">
      <InitialValues>
        <InitialValue variable="T0"><Real value="{t0!r}"/></InitialValue>
        <InitialValue variable="k"><Real value="{k!r}"/></InitialValue>
      </InitialValues>
    </Simulator>
  </Simulators>
  <Connections>
    <VariableGroupConnection>
      <VariableGroup simulator="rotor" name="shaft"/>
      <VariableGroup simulator="gear" name="carrier"/>
    </VariableGroupConnection>
    <VariableGroupConnection>
      <VariableGroup simulator="gear" name="sun"/>
      <VariableGroup simulator="generator" name="shaft"/>
    </VariableGroupConnection>
  </Connections>
</OspSystemStructure>
""")
    execution = CosimExecution.from_osp_config_file(osp_path=str(tmp_path))
    gear = execution.slave_index_from_instance_name("gear")
    generator = execution.slave_index_from_instance_name("generator")
    refs = references_of(execution, gear)
    series = CosimObserver.create_time_series()
    last = CosimObserver.create_last_value()
    assert execution.add_observer(observer=series)
    assert execution.add_observer(observer=last)
    assert series.start_time_series(gear, value_reference=refs["omega_s"],
                                    variable_type=CosimVariableType.REAL)
    assert series.start_time_series(generator, value_reference=2,  # ShaftLoad's omega
                                    variable_type=CosimVariableType.REAL)
    stop = 3.0
    assert execution.simulate_until(target_time=int(stop * NANOS))

    i_c, = last.last_real_values(gear, [refs["I_c"]])
    source, = last.last_integer_values(gear, [refs["load_source"]])
    assert source == 7
    # Inertia at the carrier (specification §1; planets: a/r_p = (z_s + z_p)/z_p).
    inertia = i_c + RATIO**2 * 3.64 + 3 * 18.7 * ((21 + 39) / 39) ** 2
    tau = inertia / (k * RATIO**2)
    times, _, omega_s = series.time_series_real_samples(
        gear, value_reference=refs["omega_s"], from_step=1, sample_count=int(stop * 1000))
    times = np.array(times) / NANOS
    omega_s = np.array(omega_s)
    assert len(times) == int(stop * 1000)
    # The sun speed carries a mesh-frequency ripple (mesh errors, stiffness
    # fluctuation) of a few 0.01 rad/s; its mean over the last second, more than ten
    # time constants after the start, is the steady state of the torque balance.
    assert stop - 1.0 > 10 * tau
    mean = omega_s[times > stop - 1.0].mean()
    assert abs(mean - omega_s_steady) < 2e-4 * omega_s_steady, (mean, omega_s_steady)
    # The generator saw the sun speed through the port.
    # The generator saw the sun speed through the port, one communication step late
    # (libcosim transfers outputs to inputs before each step).
    _, _, omega_seen = series.time_series_real_samples(
        generator, value_reference=2, from_step=1, sample_count=int(stop * 1000))
    np.testing.assert_array_equal(np.array(omega_seen)[1:], omega_s[:-1])
    # First-order approach with the drivetrain time constant, fitted to the speed
    # averaged over 64 ms (two mesh periods at the start speed, which removes the
    # ripple) while the gap is well above the ripple (coupling delay of one 1 ms
    # step and the averaging allowed for: 5 %).
    box = np.ones(64) / 64
    mean_t, mean_omega = np.convolve(times, box, "valid"), np.convolve(omega_s, box, "valid")
    early = (mean_t > 0.03) & (mean_t < 0.3)
    slope, _ = np.polyfit(mean_t[early], np.log(omega_s_steady - mean_omega[early]), 1)
    assert abs(-1 / slope - tau) < 0.05 * tau, (-1 / slope, tau)
