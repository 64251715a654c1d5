"""The packaged FMU in libcosim (through libcosimpy): an execution with observers;
the `coupled` and `torque_input` sources, selected through the coded Integer
`load_source` (and the solver through `solver`), driven through the execution and
equal to the same runs in fmpy; every parameter of the model description set to a
non-default value as an initial value of the execution, read back exactly through
the last-value observer, used by the model (calculated parameters, the generator
ratio) and the `shaft_coupled` run equal to fmpy's with the same start values; and an
OSP system structure that connects the FMU by its OSP mechanical ports."""

import math
import shutil

import numpy as np
import pytest
from lxml import etree
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from every_parameter import every_parameter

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


def run_libcosim(fmu_path, code, signals, steps, h_ns, parameters, observed=OBSERVED, read=()):
    """The rows of `observed` (and load_source) after each step and, after the last,
    the values of the variables `read` (name -> "real" or "integer") that libcosim's
    last-value observer holds."""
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
        rows.append(last.last_real_values(index, [refs[n] for n in observed])
                    + last.last_integer_values(index, [refs["load_source"]]))
    values = {}
    for kind, get in (("real", last.last_real_values), ("integer", last.last_integer_values)):
        names = [n for n, k in dict(read).items() if k == kind]
        if names:
            values.update(zip(names, get(index, [refs[n] for n in names])))
    return np.array(rows), values


def run_fmpy(fmu_path, code, signals, steps, h_ns, parameters, observed=OBSERVED):
    """The same calls as libcosim makes, with its times: integer nanoseconds, a
    communication point k·h converted to seconds, and a step size that is the
    difference of the two converted points (libcosim's `to_double_duration`), not h in
    seconds: the step from 0.34 s then ends at 0.35, where 0.34 + 0.01 is one ulp
    above it."""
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
            size = (k + 1) * h_ns / NANOS - t
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=size)
            rows.append(list(fmu.getReal([vr[n] for n in observed]))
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
    cosim, _ = run_libcosim(fmu_path, code, signals, steps, STEP, parameters)
    reference = run_fmpy(fmu_path, code, signals, steps, STEP, parameters)
    assert np.all(cosim[:, -1] == code), "libcosim did not set load_source"
    np.testing.assert_array_equal(cosim, reference)
    # The driven torque reached the model: T_c follows the input signal.
    t = np.arange(steps) * STEP / NANOS
    np.testing.assert_allclose(cosim[:, OBSERVED.index("T_c")],
                               [carrier_torque(x) for x in t], rtol=1e-12)


def test_every_parameter_set_in_libcosim_is_read_back_and_equals_fmpy(fmu_path):
    """Every parameter is set to a non-default value as an initial value of the
    execution (integer_initial_value, real_initial_value); after 100 steps of
    `shaft_coupled`, its inputs driven by an override manipulator, libcosim's
    last-value observer reads every parameter back exactly; the calculated parameters
    follow from the set values; the generator turns at hss_ratio·omega_s and the sun
    carries hss_ratio·T_em; and the observed outputs equal fmpy's run of the same
    calls with the same start values bit for bit."""
    description = read_model_description(fmu_path)
    parameters = every_parameter(description)
    types = {v.name: v.type.lower() for v in description.modelVariables}
    calculated = [v.name for v in description.modelVariables
                  if v.causality == "calculatedParameter"]
    ratio = 1 + parameters["z_r"] / parameters["z_s"]
    hss = parameters["hss_ratio"]
    em = 700e3 / (ratio * hss)  # balances the initial shaft torque, T_in's start

    def omega_rotor(t):  # starts at omega_in's start, the initial carrier speed
        return 2.1428 * (1 + 0.02 * math.sin(2 * math.pi * 0.5 * t))

    def t_em(t):
        return em * (1 + 0.1 * math.sin(2 * math.pi * 0.8 * t))

    signals = {"omega_rotor": omega_rotor, "T_em": t_em}
    observed = OBSERVED + ["omega_gen", "F_sp2", "F_sp3", "K_gamma_sp"]
    steps = 100
    read = {name: types[name] for name in list(parameters) + calculated}
    code = parameters["load_source"]
    cosim, values = run_libcosim(fmu_path, code, signals, steps, STEP, parameters,
                                 observed=observed, read=read)
    reference = run_fmpy(fmu_path, code, signals, steps, STEP, parameters, observed=observed)
    assert np.all(cosim[:, -1] == 8), "libcosim did not set load_source"
    for name, value in parameters.items():
        assert values[name] == value, (name, values[name], value)
    np.testing.assert_array_equal(cosim, reference)
    assert np.all(np.isfinite(cosim))

    # The calculated parameters are those of the set values (specification §1, §2;
    # I_c as its description states it).
    p = parameters
    a = p["module"] * (p["z_s"] + p["z_p"]) / 2  # centre distance
    assert values["ratio"] == pytest.approx(ratio, rel=1e-14)
    assert values["T_rated"] == pytest.approx(p["P_rated"] / p["omega_rated"], rel=1e-14)
    assert values["v_rated"] == pytest.approx(
        (2 * p["P_rated"] / (p["rho"] * math.pi * p["R"] ** 2 * p["Cp"])) ** (1 / 3), rel=1e-12)
    assert values["I_c"] == pytest.approx(p["J_c"] + 3 * p["m_p"] * a ** 2, rel=1e-12)
    # The generator ratio and the driven torque reached the model.
    column = {name: i for i, name in enumerate(observed)}
    np.testing.assert_allclose(cosim[:, column["omega_gen"]], hss * cosim[:, column["omega_s"]],
                               rtol=1e-14)
    t = np.arange(steps) * STEP / NANOS
    np.testing.assert_allclose(cosim[:, column["T_s"]], [hss * t_em(x) for x in t], rtol=1e-14)
    # The sequentially phased planets and their position errors share unequally
    # (with the defaults K_gamma_sp is 1: test_fmpy.py).
    assert np.all(cosim[:, column["K_gamma_sp"]] > 1)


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
