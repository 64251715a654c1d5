"""Running the system: OSP libcosim through libcosimpy
(``CosimExecution.from_osp_config_file``), every recorded variable sampled at every
communication point by a time-series observer, read out chunk by chunk into arrays
(``CHUNK``).

libcosim's fixed-step algorithm steps the slaves on a pool of worker threads, one per
CPU. The five FMUs take 1 to 6 us per step each, less than handing a step to another
core costs: on the 2-core development machine 60 s of the default scenario took
5.6 s on both cores and 2.0-2.5 s with the process on one (real-time factor 10
against 24-30). So the run pins the process to one CPU while libcosim runs (and
restores its affinity afterwards); the results are the same, as every slave's step
depends only on the values of the last communication point."""

import os
import time
from contextlib import contextmanager
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver

from .system import MAX_STEPS, whole_steps

NANOS = 1_000_000_000

# What a run records, {instance: [variables]}: the plot's panels, the mesh forces
# and load sharing, and the energies of the balance.
RECORDED = {
    "wind": ["v"],
    "rotor": ["omega_r", "T_aero", "P_aero", "E_aero", "E_kin", "E_shaft", "tsr", "Cp"],
    "gear": ["T_c", "omega_gen", "omega_c", "omega_s", "F_sp1", "F_sp2", "F_sp3",
             "F_rp1", "F_rp2", "F_rp3", "K_gamma_sp", "K_gamma_rp"],
    "generator": ["T_em", "P_elec", "P_loss", "E_conv", "E_elec", "E_loss"],
    "controller": ["T_cmd", "pitch_cmd", "omega_filt", "region"],
}


@contextmanager
def one_cpu():
    """The process on one CPU of those it may use, while the block runs."""
    if not hasattr(os, "sched_getaffinity"):
        yield
        return
    allowed = os.sched_getaffinity(0)
    os.sched_setaffinity(0, {min(allowed)})
    try:
        yield
    finally:
        os.sched_setaffinity(0, allowed)


# Communication steps simulated and read out at a time: the observer's buffer holds
# one chunk of every recorded variable, and the samples go into arrays of 8 bytes
# each as they are read (the observer's samples, read all at once as Python lists,
# took about 2.8 kB per step for the 31 variables: 1.7 GB for the default 600 s).
CHUNK = 50_000


def load(system_dir):
    """The libcosim execution of the system in ``system_dir``. Its XML files are
    parsed first (libcosim crashes the process on one that is not well-formed); an
    execution libcosim cannot create (libcosimpy raises an ``AssertionError``, e.g.
    for a connection to a variable no FMU has) is a ``RuntimeError`` with libcosim's
    reason."""
    for path in sorted(Path(system_dir).glob("*.xml")):
        try:
            ElementTree.parse(path)
        except ElementTree.ParseError as e:
            raise RuntimeError(f"{path} is not well-formed XML: {e}") from None
    try:
        return CosimExecution.from_osp_config_file(osp_path=str(system_dir))
    except AssertionError as e:
        raise RuntimeError(f"libcosim cannot load the system in {system_dir}: "
                           f"{' '.join(str(e).split())}") from None


def run_libcosim(system_dir, stop, step, recorded=None, chunk=CHUNK):
    """Runs the system in ``system_dir`` to ``stop`` with communication step ``step``.

    Returns ({"time": t, "instance.variable": samples, ...}, wall seconds of the
    simulation alone). ``step`` must be the structure's BaseStepSize, ``stop`` a whole
    number of steps, at most ``MAX_STEPS``. The run goes in ``chunk`` steps at a time,
    each read out before the next (the same steps and values as one call: libcosim's
    fixed-step algorithm takes the same steps to every target on its grid)."""
    steps = whole_steps(stop, step)
    if steps is None or steps > MAX_STEPS:
        raise ValueError(f"stop {stop} s at step {step} s: allowed a whole number of "
                         f"steps, from 1 to {MAX_STEPS}")
    recorded = RECORDED if recorded is None else recorded
    log_output_level(CosimLogLevel.WARNING)
    with one_cpu():
        return _run(system_dir, step, steps, recorded, chunk)


def _run(system_dir, step, steps, recorded, chunk):
    execution = load(system_dir)
    chunk = max(1, min(chunk, steps))
    series = CosimObserver.create_time_series(buffer_size=chunk + 16)
    if not execution.add_observer(observer=series):
        raise RuntimeError("libcosim refused the time-series observer")
    wanted = []
    for instance, names in recorded.items():
        index = execution.slave_index_from_instance_name(instance)
        refs = {v.name.decode(): v.reference for v in execution.slave_variables(index)}
        for name in names:
            if name not in refs:
                raise KeyError(f"{instance} has no variable {name}")
            if not series.start_time_series(index, value_reference=refs[name],
                                            variable_type=CosimVariableType.REAL):
                raise RuntimeError(f"cannot record {instance}.{name}")
            wanted.append((f"{instance}.{name}", index, refs[name]))
    step_ns = int(round(step * NANOS))
    out = {"time": np.empty(steps)} | {key: np.empty(steps) for key, _, _ in wanted}
    wall = 0.0
    for first in range(0, steps, chunk):
        count = min(chunk, steps - first)
        start = time.perf_counter()
        if not execution.simulate_until(target_time=(first + count) * step_ns):
            raise RuntimeError(f"libcosim stopped at {execution.status().current_time / NANOS} "
                               "s: a slave failed (see the log above)")
        wall += time.perf_counter() - start
        for key, index, ref in wanted:
            times, _, samples = series.time_series_real_samples(
                index, value_reference=ref, from_step=first + 1, sample_count=count)
            if len(samples) != count:
                raise RuntimeError(f"{key}: {len(samples)} samples of {count} from step "
                                   f"{first + 1}")
            out[key][first:first + count] = samples
            out["time"][first:first + count] = times
    out["time"] /= NANOS
    return out, wall
