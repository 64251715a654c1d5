"""Running the system: OSP libcosim through libcosimpy
(``CosimExecution.from_osp_config_file``), every recorded variable sampled at every
communication point by a time-series observer."""

import time

import numpy as np
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver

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


def run_libcosim(system_dir, stop, step, recorded=None):
    """Runs the system in ``system_dir`` to ``stop`` with communication step ``step``.

    Returns ({"time": t, "instance.variable": samples, ...}, wall seconds of the
    simulation alone). ``step`` must be the structure's BaseStepSize."""
    recorded = RECORDED if recorded is None else recorded
    log_output_level(CosimLogLevel.WARNING)
    execution = CosimExecution.from_osp_config_file(osp_path=str(system_dir))
    steps = int(round(stop / step))
    series = CosimObserver.create_time_series(buffer_size=steps + 16)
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
    start = time.perf_counter()
    if not execution.simulate_until(target_time=int(round(stop * NANOS))):
        raise RuntimeError(f"libcosim stopped at {execution.status().current_time / NANOS} s: "
                           "a slave failed (see the log above)")
    wall = time.perf_counter() - start
    out = {}
    for key, index, ref in wanted:
        times, _, samples = series.time_series_real_samples(
            index, value_reference=ref, from_step=1, sample_count=steps)
        if len(samples) != steps:
            raise RuntimeError(f"{key}: {len(samples)} samples of {steps}")
        out.setdefault("time", np.asarray(times, dtype=float) / NANOS)
        out[key] = np.asarray(samples, dtype=float)
    return out, wall
