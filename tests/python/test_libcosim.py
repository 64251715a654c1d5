"""The packaged FMU in libcosim (through libcosimpy): an execution of a few seconds
with the FMU as its only slave, outputs read by a last-value and a time-series
observer."""

import math

from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

NANOS = 1_000_000_000
STEP = 10_000_000  # 10 ms
STOP = 2 * NANOS


def test_libcosim_runs_the_fmu_and_reads_plausible_outputs(fmu_path):
    # libcosim instantiates with logging on; keep its trace of every call quiet.
    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_step_size(step_size=STEP)
    slave = CosimLocalSlave(fmu_path=fmu_path, instance_name="gear")
    index = execution.add_local_slave(local_slave=slave)
    assert index == 0
    references = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
    for name in ["v", "T_c", "omega_c", "F_sp1", "F_rp1", "T_rated", "F_mesh_rated"]:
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

    names = ["v", "T_c", "omega_c", "F_sp1", "F_rp1", "T_rated", "F_mesh_rated"]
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
