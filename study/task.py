"""One task of a study, (variant, wind-speed bin, seed): simulate, then reduce the
time series to what the aggregation needs.

Signals: the six mesh forces ``F_sp1..3``, ``F_rp1..3`` (force bins, load cycles =
mesh cycles ``∫ f_mesh dt``) and the carrier torque ``T_c`` (torque bins, load
cycles = carrier revolutions ``∫ ω_c/2π dt``). Per signal: LDD (time, cycles),
rainflow matrix and damage sums (``study.loads``). Load sharing: time-weighted
histogram of ``K_gamma_sp`` and ``K_gamma_rp`` over the samples where they are
defined (> 0), their sums and maxima. The task's wind seed is
``SeedSequence([base_seed, bin, seed])``: every run of a bin has its own stream,
the same in whatever process or order it runs, and the variants share them
(common random numbers: two variants are compared under the same winds, so their
difference is that of the design, not of the turbulence seeds).
"""

import hashlib
import time

import numpy as np

from study import fmu_run, loads

MESHES = ("F_sp1", "F_sp2", "F_sp3", "F_rp1", "F_rp2", "F_rp3")
SIGNALS = MESHES + ("T_c",)
SHARING = ("K_gamma_sp", "K_gamma_rp")
SHARING_EDGES = np.round(np.arange(1.0, 3.0 + 1e-9, 0.005), 6)


def key(variant, bin_index, seed):
    """The task key: sorts as (variant, bin, seed)."""
    return f"v{variant:03d}-b{bin_index:03d}-s{seed:04d}"


def tasks(study):
    """Every task of the study as (key, variant, bin, seed), sorted by key."""
    return [(key(v, b, s), v, b, s)
            for v in range(len(study.variants))
            for b in range(len(study.bins()))
            for s in range(study.seeds)]


def signal_bins(study, signal):
    force = signal != "T_c"
    load = study.force_bins if force else study.torque_bins
    ranges = study.range_bins if force else study.torque_range_bins
    means = study.mean_bins if force else study.torque_bins
    return {"load": loads.edges(*load), "range": loads.edges(*ranges),
            "mean": loads.edges(*means), "exponents": study.wohler_exponents}


def compute(task, study, fmu_bytes):
    """The result of one task: a dict of numpy arrays and numbers, stamped with the
    study's digest for the FMU it ran (``fmu_bytes``)."""
    began = time.perf_counter()
    name, variant, bin_index, seed = task
    v_mean = study.bins()[bin_index][2]
    series = fmu_run.simulate(fmu_bytes, study, study.parameters_of(variant), v_mean,
                              [study.base_seed, bin_index, seed])
    simulated = time.perf_counter() - began
    h = study.output_interval
    digest = study.digest(hashlib.sha256(fmu_bytes).hexdigest())
    result = {"key": name, "digest": digest, "variant": variant, "bin": bin_index,
              "seed": seed, "duration": h * series["v"].size,
              "mean_wind": float(np.mean(series["v"])),
              # The wind's fingerprint: runs that met the same wind have the same.
              "wind_sha256": hashlib.sha256(np.ascontiguousarray(series["v"])).hexdigest()}
    for signal in SIGNALS:
        per_cycle = series["f_mesh"] if signal != "T_c" else series["omega_c"] / (2 * np.pi)
        spectra = loads.spectra(series[signal], per_cycle, h, signal_bins(study, signal))
        for part, value in spectra.items():
            result[f"{signal}/{part}"] = value
        result[f"{signal}/max"] = float(np.max(series[signal]))
        result[f"{signal}/mean"] = float(np.mean(series[signal]))
    for k in SHARING:
        x = series[k]
        defined = x[x > 0.0]
        result[f"{k}/time"] = loads.load_duration(defined, np.full(defined.shape, h),
                                                  SHARING_EDGES)
        result[f"{k}/sum"] = float(np.sum(defined) * h)
        result[f"{k}/max"] = float(np.max(defined)) if defined.size else 0.0
    result["wall_simulate"] = simulated
    result["wall_total"] = time.perf_counter() - began
    return result
