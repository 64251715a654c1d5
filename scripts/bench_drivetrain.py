"""Benchmark of the closed-loop drivetrain: 600 s of the default scenario (Kaimal
turbulence about 12 m/s, 1 ms communication step) under libcosim, wall time and
real-time factor (median of RUNS runs, the simulation alone: system set-up and
reading the recorded series excluded), and the share of the time spent in each
FMU's fmi2DoStep, measured in the Gauss-Seidel master over fmpy (one run, each
fmi2DoStep timed; the rest is the Python loop and fmi2Get/SetReal).

    bash scripts/package_fmus.sh && .venv/bin/python scripts/bench_drivetrain.py [RUNS]
"""

import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from drivetrain.gauss_seidel import run_gauss_seidel  # noqa: E402
from drivetrain.run import run_libcosim  # noqa: E402
from drivetrain.system import Scenario, write_system  # noqa: E402

RECORDED = {"rotor": ["omega_r"], "gear": ["F_sp1"]}


def main():
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 3
    scenario = Scenario()
    walls = []
    for _ in range(runs):
        with tempfile.TemporaryDirectory() as tmp:
            write_system(tmp, scenario)
            _, wall = run_libcosim(tmp, scenario.stop, scenario.step, RECORDED)
        walls.append(wall)
    wall = statistics.median(walls)
    print(f"libcosim, {scenario.stop:g} s at {scenario.step * 1e3:g} ms: wall "
          + ", ".join(f"{w:.2f}" for w in walls)
          + f" s; median {wall:.2f} s, real-time factor {scenario.stop / wall:.1f}")
    timings = {}
    _, loop = run_gauss_seidel(scenario, RECORDED, timings)
    inside = sum(timings.values())
    print(f"Gauss-Seidel over fmpy: wall {loop:.2f} s, real-time factor "
          f"{scenario.stop / loop:.1f}; fmi2DoStep {inside:.2f} s "
          f"({100 * inside / loop:.1f} % of the loop)")
    for name, seconds in sorted(timings.items(), key=lambda kv: -kv[1]):
        steps = scenario.stop / scenario.step
        print(f"  {name:<10} {seconds:7.2f} s  {100 * seconds / inside:5.1f} % of fmi2DoStep  "
              f"{1e6 * seconds / steps:6.2f} us per step")


if __name__ == "__main__":
    main()
