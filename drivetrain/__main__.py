"""``python -m drivetrain``: one closed-loop run of the drivetrain under libcosim.

Writes ``OUT/drivetrain.csv``, ``OUT/drivetrain.png`` (default ``out/drivetrain``) and
the system it ran, ``OUT/system/`` (the FMUs, their OSP metadata and
``OspSystemStructure.xml``, to open in any OSP tool), and prints a summary: wall time, real-time factor, mean powers and mesh-force
statistics. ``bash scripts/drivetrain.sh`` builds and packages the FMUs first.

Every option and ``--set`` value is checked before anything is created or run: the
times (finite, ``--step`` ≤ ``--output-interval`` ≤ ``--stop``, both whole numbers of
steps, at most 4 000 000 steps), each ``--set`` against the variable's declared range,
and the initial values as a whole by initialising each FMU once with them. The CSV,
the PNG and the system are renamed into ``OUT`` together, replacing the earlier
ones, only when all are done; a failed run (a failed rename included) leaves the
earlier result as it was and removes what it wrote and the folders of ``--out`` it
created; so does an interrupted one (Ctrl-C or SIGTERM: one line, then the process ends
by that signal, ``pycli.interrupts``; ``main`` itself returns 130).

``OUT/system/`` is replaced only if this command wrote it (it holds
``OspSystemStructure.xml`` and the marker ``.drivetrain-system``); a ``system/``
folder of anything else is refused before the run and left as it is. The new
result replaces the old by renames: the old moved aside, the new moved in, then
the old deleted (``install``)."""

import argparse
import math
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from pycli import interrupts

from .output import write_csv, write_png
from .run import run_libcosim
from .system import (MAX_STEPS, STEP_MAX, STEP_MIN, STOP_MAX, WHOLE, Scenario,
                     check_initialisation, check_overrides, whole_steps, write_system)


def parse(argv):
    d = Scenario()
    p = argparse.ArgumentParser(prog="python -m drivetrain", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--wind", choices=["steady", "turbulent"], default=d.wind,
                   help="steady wind or IEC Kaimal turbulence about --v-mean (default %(default)s)")
    p.add_argument("--v-mean", type=float, default=d.v_mean, help="mean wind [m/s] (default %(default)s)")
    p.add_argument("--seed", type=int, default=d.seed, help="turbulence seed (default %(default)s)")
    p.add_argument("--i-ref", type=float, default=d.i_ref,
                   help="IEC reference turbulence intensity (default %(default)s, class B)")
    p.add_argument("--step", type=float, default=d.step,
                   help="communication step [s] (default %(default)s; see docs/DRIVETRAIN.md)")
    p.add_argument("--stop", type=float, default=d.stop,
                   help="end time [s], a whole number of steps, at most "
                        f"{MAX_STEPS} steps (default %(default)s)")
    p.add_argument("--output-interval", type=float, default=0.01,
                   help="CSV row interval [s], a whole number of steps from --step to "
                        "--stop (default %(default)s)")
    p.add_argument("--out", default="out/drivetrain", help="output directory (default %(default)s)")
    p.add_argument("--set", action="append", default=[], metavar="INSTANCE.NAME=VALUE",
                   help="an initial value of any parameter or input, e.g. gear.e_pos1=5e-5 "
                        "(instances: wind, rotor, gear, generator, controller); repeatable")
    return p.parse_args(argv)


def parse_sets(items):
    """``INSTANCE.NAME=VALUE`` strings as (instance, name, value) triples."""
    out = []
    for item in items:
        target, sep, value = item.partition("=")
        instance, dot, name = target.partition(".")
        if not (sep and dot and instance and name and value):
            raise ValueError(f"--set {item!r}: expected INSTANCE.NAME=VALUE, "
                             "e.g. gear.e_pos1=5e-5")
        out.append((instance, name, value))
    return out


MARKER = ".drivetrain-system"  # in OUT/system/: this command wrote the folder


def ours(system):
    """Whether ``system`` is a system folder this command wrote (not a link)."""
    return (system.is_dir() and not system.is_symlink()
            and (system / "OspSystemStructure.xml").is_file()
            and (system / MARKER).is_file())


def check_replaceable(system):
    """Refuses a ``system`` path that exists and is not a system folder of ours, and
    a CSV or PNG path beside it that exists and is not a regular file (a folder, a
    link): the command replaces only what it wrote."""
    if (system.exists() or system.is_symlink()) and not ours(system):
        raise FileExistsError(
            f"{system} exists and was not written by this command (no "
            f"OspSystemStructure.xml and {MARKER} in it): it is left as it is; move or "
            f"delete it, or give another --out")
    for name in OUTPUTS:
        path = system.parent / name
        if path.is_symlink() or (path.exists() and not path.is_file()):
            raise FileExistsError(f"{path} exists and is not a file: it is left as it is; "
                                  f"move or delete it, or give another --out")


class InterruptedAfterInstall(KeyboardInterrupt):
    """An interrupt once the new result was in place, while the earlier one was being
    deleted."""


def install(fresh, out, names):
    """Moves ``names`` (the CSV, the PNG and ``system``) from the folder ``fresh``
    into ``out``, replacing the earlier ones all together: those that exist are
    renamed aside, the new ones renamed in, then the old ones deleted. If any rename
    fails, everything is put back as it was (the new files stay in ``fresh``); an
    interrupt waits for the renames and their undoing to end. A ``system`` that
    exists must be a system folder of ours (``check_replaceable``)."""
    check_replaceable(out / "system")
    with interrupts.shielded(InterruptedAfterInstall):
        aside = Path(tempfile.mkdtemp(prefix=".drivetrain-old-", dir=out))
        _replace(fresh, out, names, aside)
    try:
        shutil.rmtree(aside)
    except KeyboardInterrupt:
        raise InterruptedAfterInstall() from None
    except OSError as e:  # the new result is in place: only the old one is left over
        print(f"drivetrain: the earlier result could not be deleted ({e}): delete {aside}",
              file=sys.stderr)


def _replace(fresh, out, names, aside):
    """The renames of ``install`` (the earlier entries into the empty folder
    ``aside``), undone if one fails, ``aside`` removed then."""
    moved, placed = [], []
    try:
        for name in names:
            if (out / name).exists() or (out / name).is_symlink():
                (out / name).rename(aside / name)
                moved.append(name)
        for name in names:
            (fresh / name).rename(out / name)
            placed.append(name)
    except BaseException:
        kept_in = []  # new entries that could not be taken back out
        for n in reversed(placed):
            try:
                (out / n).rename(fresh / n)
            except OSError:
                kept_in.append(n)
        stranded = []  # earlier entries that could not be put back
        for n in reversed(moved):
            try:
                (aside / n).rename(out / n)  # a new file left in is replaced
            except OSError:
                stranded.append(n)
        if stranded:
            raise OSError(f"the earlier result could not all be put back: "
                          f"{', '.join(str(aside / n) for n in stranded)} (move them "
                          f"into {out})") from None
        aside.rmdir()
        if left := [n for n in kept_in if n not in moved]:
            raise OSError(f"the run's {', '.join(str(out / n) for n in left)} could not "
                          f"be taken back out (delete them); the earlier result is back "
                          f"in place") from None
        raise


def _g(x):
    return f"{x:.12g}"


def check_times(step, stop, interval):
    """Refuses, naming the option, its value and the rule, a ``--step``, ``--stop`` or
    ``--output-interval`` that is not finite, outside step <= interval <= stop, not a
    whole number of steps (the step: of nanoseconds, libcosim's clock), or a run of
    more than ``MAX_STEPS`` steps."""
    for option, x in (("--step", step), ("--stop", stop), ("--output-interval", interval)):
        if not math.isfinite(x):
            raise ValueError(f"{option} {_g(x)}: allowed a finite number of seconds")
    if not STEP_MIN <= step <= STEP_MAX:
        raise ValueError(f"--step {_g(step)}: allowed [{_g(STEP_MIN)}, {_g(STEP_MAX)}] s")
    if whole_steps(step, 1e-9) is None:
        raise ValueError(f"--step {_g(step)}: allowed a whole number of nanoseconds "
                         "(libcosim's clock)")
    if not step * (1 - WHOLE) <= stop <= STOP_MAX:  # (within a round-off of the rule)
        raise ValueError(f"--stop {_g(stop)}: allowed [--step {_g(step)}, {_g(STOP_MAX)}] s")
    steps = whole_steps(stop, step)
    if steps is None:
        raise ValueError(f"--stop {_g(stop)}: allowed a whole number of --step {_g(step)} s "
                         f"steps (it is {_g(stop / step)} steps)")
    if steps > MAX_STEPS:
        raise ValueError(f"--stop {_g(stop)} at --step {_g(step)}: {steps} steps, allowed at "
                         f"most {MAX_STEPS} (every step is kept in memory; "
                         f"{_g(MAX_STEPS * 1e-3)} s at a 1 ms step)")
    if not step * (1 - WHOLE) <= interval <= stop * (1 + WHOLE):
        raise ValueError(f"--output-interval {_g(interval)}: allowed [--step {_g(step)}, "
                         f"--stop {_g(stop)}] s")
    if whole_steps(interval, step) is None:
        raise ValueError(f"--output-interval {_g(interval)}: allowed a whole number of "
                         f"--step {_g(step)} s steps (it is {_g(interval / step)} steps)")


def make_folders(out):
    """Creates ``out`` and its missing parents; returns the folders created, outermost
    first (on an error, those created are removed again)."""
    missing = []
    p = out
    while not (p.exists() or p.is_symlink()):
        missing.append(p)
        p = p.parent
    created = []
    try:
        for folder in reversed(missing):
            folder.mkdir()
            created.append(folder)
    except BaseException:
        remove_folders(created)
        raise
    return created


def remove_folders(created):
    """Removes the folders ``make_folders`` created, innermost first, each only if it
    is empty (what else has been put in it since is kept, with its parents)."""
    for folder in reversed(created):
        try:
            folder.rmdir()
        except OSError:
            return


def _one_line(e):
    if isinstance(e, subprocess.CalledProcessError):
        detail = " ".join((e.stderr or "").split()) if isinstance(e.stderr, str) else ""
        text = f"{' '.join(map(str, e.cmd))} exited with status {e.returncode}"
        return f"{text}: {detail}" if detail else text
    text = " ".join(str(e.args[0] if isinstance(e, KeyError) and e.args else e).split())
    return text if isinstance(e, (ValueError, OSError, RuntimeError)) \
        else f"{type(e).__name__}: {text}"


OUTPUTS = ("drivetrain.csv", "drivetrain.png")
# The options of the scenario's fields, by which its refusals name them.
OPTIONS = {"wind": "--wind", "v_mean": "--v-mean", "seed": "--seed", "i_ref": "--i-ref",
           "step": "--step", "stop": "--stop"}


def main(argv=None):
    a = parse(sys.argv[1:] if argv is None else argv)
    if argv is None:  # the command, not a caller of main
        interrupts.install()
    installed = False
    try:
        check_times(a.step, a.stop, a.output_interval)
        scenario = Scenario(wind=a.wind, v_mean=a.v_mean, seed=a.seed, i_ref=a.i_ref,
                            step=a.step, stop=a.stop,
                            overrides=check_overrides(parse_sets(a.set)))
        scenario.check(OPTIONS)
        out = Path(a.out)
        if out.exists() and not out.is_dir():
            raise NotADirectoryError(f"--out {out} is not a folder")
        system = out / "system"
        check_replaceable(system)  # before the run, not after it
        check_initialisation(scenario)  # libcosim would abort the process on these
        created = make_folders(out)
        try:
            # The outputs and the new system are written into a hidden folder of
            # OUT and moved in together, replacing the earlier ones, only when the
            # run and its files are done.
            staging = Path(tempfile.mkdtemp(prefix=".drivetrain-new-", dir=out))
            try:
                fresh = staging / "system"
                fresh.mkdir()
                write_system(fresh, scenario)
                (fresh / MARKER).write_text("written by python -m drivetrain; this folder "
                                            "is replaced by its next run\n")
                run, wall = run_libcosim(fresh, scenario.stop, scenario.step)
                write_csv(staging / OUTPUTS[0], run, a.output_interval, scenario.step)
                title = (f"Closed-loop drivetrain (libcosim, step {scenario.step * 1e3:g} "
                         f"ms): {scenario.wind} wind, mean {scenario.v_mean:g} m/s, seed "
                         f"{scenario.seed}")
                write_png(staging / OUTPUTS[1], run, title)
                install(staging, out, OUTPUTS + ("system",))
                installed = True
            finally:
                shutil.rmtree(staging, ignore_errors=True)
        except BaseException:
            remove_folders(created)
            raise
    except (ValueError, OSError, RuntimeError, KeyError,
            subprocess.CalledProcessError) as e:
        print(f"drivetrain: {_one_line(e)}", file=sys.stderr)
        return 1
    except KeyboardInterrupt as e:
        # Interrupted while the earlier result or the staging folder was deleted.
        if installed or isinstance(e, InterruptedAfterInstall):
            print(f"drivetrain: interrupted; the new result is in place in {out} (delete "
                  f"any .drivetrain-old-* folder left there)", file=sys.stderr)
        else:
            print("drivetrain: interrupted; the earlier result is as it was, nothing of "
                  "this run is left", file=sys.stderr)
        return 130
    f = np.concatenate([run[f"gear.F_sp{i}"] for i in (1, 2, 3)])
    print(f"drivetrain: {scenario.stop:g} s of {scenario.wind} wind (mean {scenario.v_mean:g} m/s) "
          f"in {wall:.2f} s wall, real-time factor {scenario.stop / wall:.1f}")
    print(f"  mean aerodynamic power {run['rotor.P_aero'].mean() / 1e6:.4f} MW, "
          f"electrical {run['generator.P_elec'].mean() / 1e6:.4f} MW; "
          f"rotor speed {run['rotor.omega_r'].mean():.4f} rad/s "
          f"(min {run['rotor.omega_r'].min():.4f}, max {run['rotor.omega_r'].max():.4f})")
    print(f"  sun-planet mesh force mean {f.mean() / 1e3:.1f} kN, std {f.std() / 1e3:.1f} kN, "
          f"max {f.max() / 1e3:.1f} kN; K_gamma,sp max {run['gear.K_gamma_sp'].max():.4f}")
    print(f"  wrote {out / 'drivetrain.csv'}, {out / 'drivetrain.png'} and {out / 'system'}/")
    if stall := stalled(run):
        print(f"drivetrain: warning: {stall}", file=sys.stderr)
    return 0


# Below this tip-speed ratio the rotor's Cp surface has almost no torque: a rotor
# braked there does not recover (docs/DRIVETRAIN.md, "Rotor" and "Closed loop").
STALL_TSR = 2.0


def stalled(run):
    """Why the run's rotor stalled, or None: its tip-speed ratio fell below
    ``STALL_TSR``."""
    tsr = run["rotor.tsr"]
    k = int(np.argmin(tsr))
    if tsr[k] >= STALL_TSR:
        return None
    return (f"the rotor stalled: its tip-speed ratio fell to {tsr[k]:.2f} at "
            f"t = {run['time'][k]:g} s, below {STALL_TSR:g}, where the Cp surface has "
            f"almost no torque and the rotor does not recover; in turbulence the closed "
            f"loop holds mean winds up to about 18 m/s, 20 m/s with "
            f"--set controller.constant_torque_region3=1 (docs/DRIVETRAIN.md, \"Closed "
            f"loop\")")


if __name__ == "__main__":
    sys.exit(interrupts.exit_status(main()))
