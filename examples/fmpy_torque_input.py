"""PlanetaryGear in fmpy: change parameters, drive the carrier torque with an input
signal, and plot the mesh response.

Run from the repository root after `bash scripts/test.sh` (or `bash scripts/setup.sh
--test` and `cargo build --release && target/release/planetary-gear fmu`):

    .venv/bin/python examples/fmpy_torque_input.py [--out DIR]

It selects the load source `torque_input` (code 3), softens the sun-planet meshes
and raises their damping, drives `T_in` with a gust of +30 % over two seconds on top
of the rated torque, and writes `fmpy_torque_input.png` (torque, mesh forces and
displacements against time) to DIR (default `out/examples`).
"""

import argparse
import os
from pathlib import Path

import fmpy
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
# Where the build puts it: $CARGO_TARGET_DIR (relative to the repository root) or target.
FMU = ROOT / os.environ.get("CARGO_TARGET_DIR", "target") / "fmu" / "PlanetaryGear.fmu"


def gust(t):
    """Rated torque with a 1 − cos gust of +30 % between 1 s and 3 s."""
    rise = np.where((t > 1.0) & (t < 3.0), 0.5 * (1 - np.cos(np.pi * (t - 1.0))), 0.0)
    return 700e3 * (1 + 0.3 * rise)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "out" / "examples")
    args = parser.parse_args()

    # An input signal: fmpy interpolates linearly between its rows. The inputs that
    # torque_input does not use are held at their start values (fmpy wants them all).
    t = np.linspace(0.0, 4.0, 401)
    held = {"omega_in": 2.1428, "v_wind": 12.0, "T_gen": 122500.0}
    signal = np.array([(x, y, *held.values()) for x, y in zip(t, gust(t))],
                      dtype=[("time", float), ("T_in", float)] + [(n, float) for n in held])

    result = fmpy.simulate_fmu(
        str(FMU),
        stop_time=4.0,
        output_interval=1e-3,
        start_values={"load_source": 3, "k_sp": 0.9e9, "zeta": 0.07, "seed": 7},
        input=signal,
        output=["T_c", "F_sp1", "F_rp1", "x_sp1", "x_rp1", "omega_c"],
    )

    # Sun–planet and ring–planet forces carry nearly the same mean load: one panel each
    # so that neither curve hides the other.
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    time = result["time"]
    axes[0].plot(time, result["T_c"] / 1e3, color="tab:blue")
    axes[0].set_ylabel("T_c [kN·m]")
    axes[1].plot(time, result["F_sp1"] / 1e3, color="tab:orange", lw=0.8)
    axes[1].set_ylabel("F_sp1 [kN]\n(sun–planet 1)")
    axes[2].plot(time, result["F_rp1"] / 1e3, color="tab:green", lw=0.8)
    axes[2].set_ylabel("F_rp1 [kN]\n(ring–planet 1)")
    axes[3].plot(time, result["x_sp1"] * 1e6, label="x_sp1", color="tab:orange", lw=0.8)
    axes[3].plot(time, result["x_rp1"] * 1e6, label="x_rp1", color="tab:green", lw=0.8)
    axes[3].set_ylabel("displacement [µm]")
    axes[3].set_xlabel("time [s]")
    axes[3].legend(loc="upper left", ncols=2)
    fig.suptitle("torque_input: +30 % gust on rated torque (k_sp = 0.9e9 N/m, ζ = 0.07)")
    fig.tight_layout()

    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "fmpy_torque_input.png"
    fig.savefig(path, dpi=110)
    peak = result["F_sp1"].max()
    print(f"wrote {path}; peak F_sp1 = {peak / 1e3:.1f} kN at "
          f"T_c = {result['T_c'][result['F_sp1'].argmax()] / 1e3:.1f} kN·m")


if __name__ == "__main__":
    main()
