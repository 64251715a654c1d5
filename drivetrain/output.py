"""What a run leaves behind: a CSV of the recorded signals (at a chosen output
interval) and a multi-panel PNG. Both are written to a hidden partial file first and
renamed, so a failed run never destroys an existing result."""

import os
from pathlib import Path

import numpy as np

from .system import whole_steps

UNITS = {
    "time": "s", "wind.v": "m/s", "rotor.omega_r": "rad/s", "rotor.T_aero": "N.m",
    "rotor.P_aero": "W", "rotor.E_aero": "J", "rotor.E_kin": "J", "rotor.E_shaft": "J",
    "rotor.tsr": "1", "rotor.Cp": "1", "gear.T_c": "N.m", "gear.omega_gen": "rad/s",
    "gear.omega_c": "rad/s", "gear.omega_s": "rad/s", "gear.K_gamma_sp": "1",
    "gear.K_gamma_rp": "1", "generator.T_em": "N.m",
    "generator.P_elec": "W", "generator.P_loss": "W", "generator.E_conv": "J",
    "generator.E_elec": "J", "generator.E_loss": "J",
    "controller.T_cmd": "N.m", "controller.pitch_cmd": "rad",
    "controller.omega_filt": "rad/s", "controller.region": "1",
}
for _mesh in ("sp", "rp"):
    for _i in (1, 2, 3):
        UNITS[f"gear.F_{_mesh}{_i}"] = "N"


def _replace(path, write):
    path = Path(path)
    partial = path.with_name(f".{path.name}.partial-{os.getpid()}")
    try:
        write(partial)
        os.replace(partial, path)
    finally:
        if partial.exists():
            partial.unlink()


def write_csv(path, run, interval, step):
    """The signals every ``interval`` seconds, a whole number of steps ``step`` (the
    run's samples are one a step, from the first step on); refuses an interval that is
    not one, or that leaves no row, before anything is written."""
    every = whole_steps(interval, step)
    if every is None:
        raise ValueError(f"output interval {interval} s: allowed a whole number of "
                         f"steps of {step} s")
    names = list(run)
    rows = len(run["time"]) // every
    if rows == 0:
        raise ValueError(f"output interval {interval} s: longer than the run "
                         f"({len(run['time'])} steps of {step} s), no row to write")
    table = np.column_stack([run[n][every - 1::every] for n in names])
    header = ",".join(f"{n} [{UNITS.get(n, '')}]" for n in names)
    _replace(path, lambda p: np.savetxt(p, table, delimiter=",", header=header,
                                        comments="", fmt="%.10g"))


def write_png(path, run, title):
    """Wind, rotor speed, pitch, generator torque and power, carrier torque, mesh
    forces and load-sharing factors over time."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = run["time"]
    panels = [
        ("wind speed [m/s]", [("wind.v", 1.0, "v")]),
        ("rotor speed [rpm]", [("rotor.omega_r", 30 / np.pi, "rotor")]),
        ("pitch [deg]", [("controller.pitch_cmd", 180 / np.pi, "command")]),
        ("generator torque [kN·m]", [("generator.T_em", 1e-3, "T_em"),
                                     ("controller.T_cmd", 1e-3, "T_cmd")]),
        ("power [MW]", [("rotor.P_aero", 1e-6, "aerodynamic"),
                        ("generator.P_elec", 1e-6, "electrical")]),
        ("carrier torque [kN·m]", [("gear.T_c", 1e-3, "main shaft T_c")]),
        ("mesh forces [kN]", [(f"gear.F_sp{i}", 1e-3, f"F_sp{i}") for i in (1, 2, 3)]
         + [("gear.F_rp1", 1e-3, "F_rp1")]),
        ("load-sharing factor", [("gear.K_gamma_sp", 1.0, "K_γ,sp"),
                                 ("gear.K_gamma_rp", 1.0, "K_γ,rp")]),
    ]
    fig, axes = plt.subplots(len(panels), 1, figsize=(10, 2.0 * len(panels)), sharex=True)
    for ax, (label, curves) in zip(axes, panels):
        for key, scale, name in curves:
            ax.plot(t, run[key] * scale, lw=0.6, label=name)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
        if len(curves) > 1:
            ax.legend(fontsize=7, loc="upper right", ncol=len(curves))
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title(title, fontsize=9)
    fig.tight_layout()
    _replace(path, lambda p: fig.savefig(p, dpi=110, format="png"))
    plt.close(fig)
