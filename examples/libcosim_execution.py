"""PlanetaryGear in OSP libcosim (libcosimpy): an execution with observers.

Run from the repository root after `bash scripts/test.sh` (or `bash scripts/setup.sh
--test` and `cargo build --release && target/release/planetary-gear fmu`):

    .venv/bin/python examples/libcosim_execution.py

It adds the FMU to an execution with a 10 ms step, selects the `cyclic` load source
and the RK4 solver through their Integer codes (libcosim ignores Enumeration
variables, which is why the FMU declares them as Integers), sets the fluctuation
amplitude, records the sun–planet mesh force with a time-series observer and the
torques with a last-value observer, simulates 5 s and prints what it saw.
"""

import os
from pathlib import Path

import numpy as np
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave

ROOT = Path(__file__).resolve().parents[1]
# Where the build puts it: $CARGO_TARGET_DIR (relative to the repository root) or target.
FMU = ROOT / os.environ.get("CARGO_TARGET_DIR", "target") / "fmu" / "PlanetaryGear.fmu"
NANOS = 1_000_000_000


def main():
    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_step_size(step_size=10_000_000)  # 10 ms
    gear = execution.add_local_slave(
        local_slave=CosimLocalSlave(fmu_path=str(FMU), instance_name="gear"))
    ref = {v.name.decode(): v.reference for v in execution.slave_variables(gear)}

    execution.integer_initial_value(gear, ref["load_source"], 6)  # 6 = cyclic
    execution.integer_initial_value(gear, ref["solver"], 2)  # 2 = rk4
    execution.real_initial_value(gear, ref["cyclic_amplitude"], 0.2)

    series = CosimObserver.create_time_series()
    last = CosimObserver.create_last_value()
    execution.add_observer(observer=series)
    execution.add_observer(observer=last)
    series.start_time_series(gear, value_reference=ref["F_sp1"],
                             variable_type=CosimVariableType.REAL)

    execution.simulate_until(target_time=5 * NANOS)

    _, _, force = series.time_series_real_samples(
        gear, value_reference=ref["F_sp1"], from_step=1, sample_count=500)
    force = np.array(force)
    names = ["T_c", "T_s", "F_mesh_rated", "ratio"]
    values = dict(zip(names, last.last_real_values(gear, [ref[n] for n in names])))
    source, = last.last_integer_values(gear, [ref["load_source"]])
    print(f"load_source = {source} (cyclic), t = {execution.status().current_time / NANOS} s")
    print(f"T_c = {values['T_c'] / 1e3:.1f} kN·m, T_s = {values['T_s'] / 1e3:.1f} kN·m "
          f"(ratio {values['ratio']:.3f})")
    print(f"F_sp1 over {force.size} steps: mean {force.mean() / 1e3:.1f} kN, "
          f"min {force.min() / 1e3:.1f} kN, max {force.max() / 1e3:.1f} kN "
          f"(static at rated torque {values['F_mesh_rated'] / 1e3:.1f} kN)")


if __name__ == "__main__":
    main()
