"""The packaged FMU in fmpy: validation, declared ranges, every load source (1
`weibull_wind` to 8 `shaft_coupled`) against the native core bit for bit, the main
shaft and generator of `shaft_coupled`, every parameter set to a non-default value,
read back exactly and run against the native core given the same values bit for bit,
seeds, the fixed-step and the guarded RK4 against the native core, communication-step
independence, planet position errors and the default experiment (against the native
core bit for bit).

Inputs are piecewise constant: a step signal whose value changes exactly at the
communication points ``t_k = k·h`` (duplicated time points, computed as fmpy computes
its communication points), so fmpy applies ``u_k`` for the step starting at ``t_k``
without interpolating. The inputs are also recorded (``output=``) to check what the
FMU actually held: after the step from ``t_k`` it reports ``u_k``.
"""

import time

import fmpy
from fmpy.validation import validate_fmu
import numpy as np
import pytest
from fmpy import read_model_description
from every_parameter import every_parameter

H = 0.01
STOP = 3.0

SOURCES = ["weibull_wind", "wind_input", "torque_input", "speed_input",
           "torque_speed_input", "cyclic", "coupled", "shaft_coupled"]

RATIO = 1 + 99 / 21  # carrier-to-sun ratio at the start values (z_r = 99, z_s = 21)
HSS_RATIO = 15.393875  # start value of hss_ratio (generator to sun)
# The electromagnetic torque that balances the start value of T_in (the initial
# main-shaft torque of shaft_coupled, the rated carrier torque 700 kN·m) through both
# ratios: the start value of T_em.
T_EM = 700e3 / (RATIO * HSS_RATIO)


@pytest.fixture(scope="module")
def description(fmu_path):
    return read_model_description(fmu_path)


@pytest.fixture(scope="module")
def outputs(description):
    return [v.name for v in description.modelVariables if v.causality == "output"]


def input_values(source, t):
    """The input signals a load source needs, as functions of the step start times."""
    torque = 700e3 * (1 + 0.1 * np.sin(2 * np.pi * 0.8 * t))
    speed = 2.1428 * (1 + 0.05 * np.sin(2 * np.pi * 0.5 * t))
    return {
        "weibull_wind": {},
        "wind_input": {"v_wind": 10.0 + 3.0 * np.sin(2 * np.pi * 0.4 * t)},
        "torque_input": {"T_in": torque},
        "speed_input": {"omega_in": speed},
        "torque_speed_input": {"T_in": torque, "omega_in": speed},
        "cyclic": {},
        # The generator load balances the carrier torque through the ratio, with a
        # small offset, so the free rigid-body motion does not run away.
        "coupled": {"T_in": torque, "T_gen": torque / RATIO - 50.0},
        # The rotor speed starts at the start value of omega_in (the initial carrier
        # speed) and T_em at the balance of the initial shaft torque, so the run starts
        # at the rated operating point; the speed varies by 2 % only, as the main
        # shaft's damping c_lss turns each step of the held speed into a torque step.
        "shaft_coupled": {"omega_rotor": 2.1428 * (1 + 0.02 * np.sin(2 * np.pi * 0.5 * t)),
                          "T_em": T_EM * (1 + 0.1 * np.sin(2 * np.pi * 0.8 * t))},
    }[source]


def step_signal(values, stop, h):
    """A signal for fmpy whose value u_k holds from t_k = k·h to t_{k+1}."""
    n = int(round(stop / h))
    t = np.arange(n) * h
    names = list(values)
    times = [t[0]]
    rows = [[values[name][0] for name in names]]
    for k in range(1, n):
        times += [t[k], t[k]]
        rows += [[values[name][k - 1] for name in names], [values[name][k] for name in names]]
    times.append(n * h)
    rows.append([values[name][n - 1] for name in names])
    signal = np.array([(tk, *row) for tk, row in zip(times, rows)],
                      dtype=[("time", np.float64)] + [(name, np.float64) for name in names])
    steps = np.array([(tk, *(values[name][k] for name in names)) for k, tk in enumerate(t)],
                     dtype=signal.dtype)
    return signal, steps


def simulate(fmu_path, outputs, source, stop=STOP, h=H, values=None, start_values=None,
             extra=(), fmu_instance=None):
    start = {"load_source": SOURCES.index(source) + 1}
    start.update(start_values or {})
    signal = None
    steps = None
    if values:
        signal, steps = step_signal(values, stop, h)
    result = fmpy.simulate_fmu(fmu_path, start_time=0.0, stop_time=stop, output_interval=h,
                               start_values=start, input=signal,
                               output=list(outputs) + list(values or {}) + list(extra),
                               fmu_instance=fmu_instance)
    return result, steps


def assert_bit_identical(result, ref, names):
    assert len(result) == len(ref)
    np.testing.assert_allclose(result["time"], ref["time"], rtol=1e-12, atol=0)
    for name in names:
        a, b = result[name], ref[name]
        mismatch = np.flatnonzero(a.view(np.uint64) != b.view(np.uint64))
        assert mismatch.size == 0, (
            f"{name}: {mismatch.size} values differ, first at t = {result['time'][mismatch[0]]}: "
            f"{a[mismatch[0]]!r} (fmpy) vs {b[mismatch[0]]!r} (native)")


def test_validate_fmu_reports_no_problem(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_every_parameter_declares_a_range_that_holds_its_start(description):
    """fmpy reads a min and a max for every parameter, the start value lies between
    them, and the coded Integers list their codes in the description."""
    parameters = [v for v in description.modelVariables if v.causality == "parameter"]
    assert len(parameters) == 47  # spec section 3, solver settings, e_pos1..3, step budget, drivetrain of source 8
    for v in parameters:
        assert v.type in ("Real", "Integer"), v.name
        assert v.min is not None and v.max is not None, v.name
        low, high, start = float(v.min), float(v.max), float(v.start)
        assert low <= start <= high, (v.name, low, start, high)
    codes = {v.name: v for v in parameters}
    assert "6 = cyclic" in codes["load_source"].description
    assert (codes["load_source"].min, codes["load_source"].max) == ("1", "8")
    assert "2 = rk4" in codes["solver"].description
    assert (codes["solver"].min, codes["solver"].max) == ("1", "3")


def test_a_value_outside_its_range_is_refused_at_once(fmu_path, description):
    """fmi2SetReal refuses k_sp outside [min, max] with fmi2Error, logs the name,
    value and range, and keeps the old value."""
    from ctypes import byref
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import (FMU2Slave, defaultCallbacks, fmi2CallbackFunctions,
                           fmi2CallbackLoggerTYPE)
    from fmpy.logging import addLoggerProxy
    vr = {v.name: v.valueReference for v in description.modelVariables}
    messages = []
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(
        lambda env, name, status, category, message: messages.append(message.decode()))
    callbacks.allocateMemory = defaultCallbacks.allocateMemory
    callbacks.freeMemory = defaultCallbacks.freeMemory
    addLoggerProxy(byref(callbacks))  # formats the variadic message before the callback
    directory = fmpy.extract(fmu_path)
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=directory,
                    modelIdentifier="PlanetaryGear", instanceName="ranges")
    fmu.instantiate(callbacks=callbacks, loggingOn=True)
    with pytest.raises(FMICallException):
        fmu.setReal([vr["k_sp"]], [-5.0])
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()  # parameters can be read from here on
    assert fmu.getReal([vr["k_sp"]]) == [1.21e9]
    assert any("k_sp" in m and "-5" in m and "range [1000, 1e12]" in m for m in messages), messages
    fmu.freeInstance()


@pytest.mark.parametrize("source", SOURCES)
def test_every_load_source_matches_the_native_core_bit_for_bit(fmu_path, outputs, reference,
                                                               source):
    t = np.arange(int(round(STOP / H))) * H
    values = input_values(source, t)
    result, steps = simulate(fmu_path, outputs, source, values=values)
    for name in values:
        # What the FMU held: the initial value, then u_k after the step from t_k.
        held = result[name]
        assert held[0] == steps[name][0]
        assert np.array_equal(held[1:], steps[name]), f"{name} was not applied as given"
    ref = reference(source, STOP, H, inputs=steps if values else None)
    assert_bit_identical(result, ref, outputs)
    for name in outputs:
        assert np.all(np.isfinite(result[name])), name


def test_shaft_coupled_carries_the_generator_through_the_main_shaft(fmu_path, outputs):
    """Source 8 with the inputs of the comparison above: the sun carries hss_ratio·T_em
    of the held input, the generator turns at hss_ratio·omega_s, the carrier follows
    the rotor speed through the stiff main shaft (within 0.6 %), and the main-shaft
    torque T_c, which carries the stage's mesh-frequency ripple, balances the
    generator torque through both ratios on average (within 1 %) and stays bounded."""
    t = np.arange(int(round(STOP / H))) * H
    values = input_values("shaft_coupled", t)
    result, steps = simulate(fmu_path, outputs, "shaft_coupled", values=values)
    after = result[1:]  # after the step from t_k, which held u_k
    np.testing.assert_allclose(after["T_s"], HSS_RATIO * steps["T_em"], rtol=1e-14)
    np.testing.assert_allclose(result["omega_gen"], HSS_RATIO * result["omega_s"],
                               rtol=1e-14)
    # The carrier lags the ±2 % speed steps through the shaft's torsion by at most
    # 4.5e-3 (measured); a carrier that did not follow them would be 2e-2 off.
    np.testing.assert_allclose(after["omega_c"], steps["omega_rotor"], rtol=6e-3)
    balance = RATIO * HSS_RATIO * steps["T_em"]
    assert abs(after["T_c"].mean() / balance.mean() - 1) < 1e-2
    assert np.all(np.abs(result["T_c"]) < 2 * 700e3)
    assert np.all(result["F_sp1"] > 0) and np.all(result["F_rp1"] > 0)  # meshes loaded


def test_every_parameter_set_in_fmpy_is_read_back_and_matches_the_native_core(
        fmu_path, outputs, description, reference):
    """Every parameter is given a non-default value as a start value (fmpy sets it
    with fmi2SetReal/fmi2SetInteger before initialisation), the `shaft_coupled` run
    driven by the inputs above equals the native core given the same values bit for
    bit, and after the run every parameter reads back exactly (fmi2GetReal,
    fmi2GetInteger)."""
    from fmpy.fmi2 import FMU2Slave
    parameters = every_parameter(description)
    assert parameters["load_source"] == SOURCES.index("shaft_coupled") + 1
    variables = {v.name: v for v in description.modelVariables}
    t = np.arange(int(round(STOP / H))) * H
    ratio = 1 + parameters["z_r"] / parameters["z_s"]
    values = {"omega_rotor": 2.1428 * (1 + 0.02 * np.sin(2 * np.pi * 0.5 * t)),
              "T_em": 700e3 / (ratio * parameters["hss_ratio"])
              * (1 + 0.1 * np.sin(2 * np.pi * 0.8 * t))}
    directory = fmpy.extract(fmu_path)
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=directory,
                    modelIdentifier=description.coSimulation.modelIdentifier,
                    instanceName="parameters")
    fmu.instantiate()
    try:
        result, steps = simulate(fmu_path, outputs, "shaft_coupled", values=values,
                                 start_values=parameters, fmu_instance=fmu)
        read = {}
        for name in parameters:
            v = variables[name]
            get = fmu.getInteger if v.type == "Integer" else fmu.getReal
            read[name], = get([v.valueReference])
    finally:
        fmu.freeInstance()
    for name, value in parameters.items():
        assert read[name] == value and type(read[name]) is type(value), \
            (name, read[name], value)
    # The native core takes load_source as its --source.
    settings = [(name, value) for name, value in parameters.items() if name != "load_source"]
    ref = reference("shaft_coupled", STOP, H, inputs=steps, settings=settings)
    assert_bit_identical(result, ref, outputs)
    # The values were used: hss_ratio links the generator to the sun.
    np.testing.assert_allclose(result["omega_gen"], parameters["hss_ratio"] * result["omega_s"],
                               rtol=1e-14)
    for name in outputs:
        assert np.all(np.isfinite(result[name])), name


def test_same_seed_gives_identical_results_and_another_seed_differs(fmu_path, outputs):
    a, _ = simulate(fmu_path, outputs, "weibull_wind", start_values={"seed": 1})
    b, _ = simulate(fmu_path, outputs, "weibull_wind", start_values={"seed": 1})
    c, _ = simulate(fmu_path, outputs, "weibull_wind", start_values={"seed": 2})
    for name in outputs:
        assert np.array_equal(a[name], b[name]), name
    assert not np.array_equal(a["v"], c["v"])
    assert not np.array_equal(a["F_sp1"], c["F_sp1"])


def test_other_seed_matches_the_native_core(fmu_path, outputs, reference):
    result, _ = simulate(fmu_path, outputs, "weibull_wind", start_values={"seed": 7})
    ref = reference("weibull_wind", STOP, H, settings=[("seed", 7)])
    assert_bit_identical(result, ref, outputs)


def test_guarded_rk4_matches_the_native_core(fmu_path, outputs, reference):
    """solver = 3 (rk4_guarded) in fmpy: the fast setting of the speed benchmark,
    over the start-up transient where some grid intervals go to Dormand-Prince."""
    settings = {"solver": 3, "rk4_step": 2.5e-4, "rtol": 1e-4, "max_step": 4e-4}
    result, _ = simulate(fmu_path, outputs, "weibull_wind", start_values=settings)
    ref = reference("weibull_wind", STOP, H, settings=list(settings.items()))
    assert_bit_identical(result, ref, outputs)


def test_fixed_step_rk4_matches_the_native_core(fmu_path, outputs, reference):
    """solver = 2 (rk4) in fmpy against the native core at the same settings."""
    settings = {"solver": 2, "rk4_step": 2.5e-4}
    result, _ = simulate(fmu_path, outputs, "weibull_wind", start_values=settings)
    ref = reference("weibull_wind", STOP, H, settings=list(settings.items()))
    assert_bit_identical(result, ref, outputs)


def test_communication_step_1_ms_and_10_ms_agree(fmu_path, outputs):
    forces = [name for name in outputs if name.startswith("F_")]
    fine, _ = simulate(fmu_path, outputs, "weibull_wind", h=0.001, extra=["F_mesh_rated"])
    coarse, _ = simulate(fmu_path, outputs, "weibull_wind", h=0.01)
    rated = fine["F_mesh_rated"][-1]
    assert rated > 0
    common = fine[::10]
    assert len(common) == len(coarse)
    np.testing.assert_allclose(common["time"], coarse["time"], rtol=1e-12, atol=1e-15)
    # The wind is a pure function of time: identical wherever the times are.
    same_time = common["time"] == coarse["time"]
    assert same_time.mean() > 0.5
    assert np.array_equal(common["v"][same_time], coarse["v"][same_time])
    np.testing.assert_allclose(common["v"], coarse["v"], rtol=1e-12)
    for name in forces:
        worst = np.max(np.abs(common[name] - coarse[name]))
        # Each within 2e-5 of a tight reference at the defaults
        # (tests/solver_accuracy_reference.rs), so the two within twice that
        # (measured: 1.3e-6); 0.1 % would let an upset step control pass.
        assert worst <= 4e-5 * rated, f"{name}: {worst} N > 4e-5 of {rated} N"


def test_the_hosts_relative_tolerance_is_the_solvers_rtol(fmu_path, outputs):
    # fmpy hands its relative tolerance to fmi2SetupExperiment (the DefaultExperiment's
    # 1e-6, the default rtol, unless given): the adaptive solver then runs at it, as
    # with the rtol parameter set. fmpy sets start values after fmi2SetupExperiment,
    # so the last run is the host's rtol set after the tolerance (both orders:
    # tests/fmi_calls.rs).
    forces = [name for name in outputs if name.startswith("F_")]

    def run(**kwargs):
        return fmpy.simulate_fmu(fmu_path, stop_time=0.2, output_interval=0.01,
                                 output=forces, **kwargs)

    by_tolerance = run(relative_tolerance=1e-3)
    by_rtol = run(start_values={"rtol": 1e-3})
    default = run()
    assert_bit_identical(by_tolerance, by_rtol, forces)
    assert any(not np.array_equal(by_tolerance[n], default[n]) for n in forces)
    assert_bit_identical(run(relative_tolerance=1e-3, start_values={"rtol": 1e-6}), default,
                         forces)


def test_default_experiment_with_fmpy_defaults(fmu_path, outputs, description, reference):
    experiment = description.defaultExperiment
    began = time.perf_counter()
    result = fmpy.simulate_fmu(fmu_path, output=outputs)
    defaults_wall = time.perf_counter() - began
    assert result["time"][0] == float(experiment.startTime)
    assert result["time"][-1] == pytest.approx(float(experiment.stopTime))
    for name in outputs:
        assert np.all(np.isfinite(result[name])), name
    step = float(experiment.stepSize)
    began = time.perf_counter()
    full = fmpy.simulate_fmu(fmu_path, output_interval=step, output=outputs)
    full_wall = time.perf_counter() - began
    assert len(full) == int(round(float(experiment.stopTime) / step)) + 1
    # The whole default experiment is the native core's, bit for bit.
    assert_bit_identical(full, reference("weibull_wind", float(experiment.stopTime), step),
                         outputs)
    print(f"\nfmpy, default experiment ({experiment.stopTime} s): fmpy's defaults "
          f"(communication step {result['time'][1] - result['time'][0]:g} s, "
          f"{len(result) - 1} steps) {defaults_wall:.2f} s wall; "
          f"stepSize {step:g} s ({len(full) - 1} steps) {full_wall:.2f} s wall")


def test_planet_position_errors_and_load_sharing_factors(fmu_path, outputs, description,
                                                         reference):
    """fmpy sees e_pos1..3 and K_gamma_sp/rp; a positive error on planet 1 makes it
    carry more, the factors follow their definition N max_i F_i / sum_i F_i, and the
    run equals the native core bit for bit."""
    variables = {v.name: v for v in description.modelVariables}
    for i in (1, 2, 3):
        v = variables[f"e_pos{i}"]
        assert (v.causality, v.variability, v.unit or v.declaredType.unit) == \
            ("parameter", "fixed", "m")
        assert float(v.start) == 0.0
    for mesh in ("sp", "rp"):
        assert variables[f"K_gamma_{mesh}"].causality == "output"
    start = {"e_pos1": 30e-6}
    result, _ = simulate(fmu_path, outputs, "weibull_wind", start_values=start)
    ref = reference("weibull_wind", STOP, H, settings=list(start.items()))
    assert_bit_identical(result, ref, outputs)
    for mesh in ("sp", "rp"):
        forces = np.stack([result[f"F_{mesh}{i}"] for i in (1, 2, 3)])
        assert np.all(forces[0] > forces[1]) and np.all(forces[0] > forces[2])
        expected = 3 * forces.max(axis=0) / forces.sum(axis=0)
        np.testing.assert_allclose(result[f"K_gamma_{mesh}"], expected, rtol=1e-14)
        assert np.all(result[f"K_gamma_{mesh}"] > 1.05)
    # Without errors (the default) the in-phase planets share perfectly.
    plain, _ = simulate(fmu_path, outputs, "weibull_wind")
    np.testing.assert_allclose(plain["K_gamma_sp"], 1.0, rtol=1e-14)
