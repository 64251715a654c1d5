"""Load spectra of one signal: load-duration distribution, rainflow matrix and
damage sums for damage-equivalent loads.

Load-duration distribution (LDD, IEC 61400-4 / ISO 6336-6): with samples ``F_k``
held over the output interval ``Δt`` and bin edges ``e_0 < … < e_B`` (an underflow
and an overflow bin are added, so nothing is lost),

    time_b   = Σ_{k: F_k in b} Δt                 (Σ_b time_b = simulated time)
    cycles_b = Σ_{k: F_k in b} f_mesh,k Δt        (mesh cycles spent at that load)

Rainflow matrix: counts (1 per cycle, 0.5 per half cycle, ``study.rainflow``)
binned by range and by mean.

Damage-equivalent load for a Wöhler exponent m and a reference cycle count N_ref
(Palmgren–Miner, no mean-stress correction: mesh forces are pulsating loads):

    D_m = Σ_j n_j S_j^m          DEL_m = (D_m / N_ref)^(1/m)

``D_m`` is additive over runs, so runs are combined by their damage sums and the
DEL is taken once, at the end. A pure sine of range R over N_ref cycles has
DEL = R for every m.
"""

import numpy as np

from study import rainflow


def edges(low, high, width):
    """Bin edges from ``low`` to at least ``high`` with ``width`` (fixed per study,
    so every run bins identically)."""
    n = int(np.ceil((high - low) / width - 1e-9))
    return low + width * np.arange(n + 1)


def bin_index(values, bin_edges):
    """Bin of each value: 0 underflow, 1..B the bins ``[e_{b-1}, e_b)``, B+1 overflow."""
    return np.searchsorted(bin_edges, values, side="right")


def load_duration(values, weights, bin_edges):
    """Sums of ``weights`` per bin (with under- and overflow bins), in a fixed order
    of summation (``np.bincount`` adds in sample order)."""
    return np.bincount(bin_index(values, bin_edges), weights=weights,
                       minlength=len(bin_edges) + 1)


def rainflow_matrix(ranges, means, counts, range_edges, mean_edges):
    """Cycle counts binned by range (rows) and mean (columns), with overflow bins."""
    r = bin_index(ranges, range_edges)
    m = bin_index(means, mean_edges)
    cols = len(mean_edges) + 1
    flat = np.bincount(r * cols + m, weights=counts, minlength=(len(range_edges) + 1) * cols)
    return flat.reshape(len(range_edges) + 1, cols)


def damage_sums(ranges, counts, exponents):
    """``D_m = Σ n_j S_j^m`` for each exponent m."""
    return np.array([float(np.sum(counts * ranges ** m)) for m in exponents])


def damage_equivalent_load(damage, exponent, reference_cycles):
    """``(D_m / N_ref)^(1/m)``."""
    return (damage / reference_cycles) ** (1.0 / exponent)


def spectra(values, mesh_cycles, dt, bins):
    """Everything one task keeps of one signal: LDD (time, cycles), the rainflow
    matrix and the damage sums; ``bins`` holds the study's edges and exponents."""
    ranges, means, counts = rainflow.cycles(values)
    return {
        "time": load_duration(values, np.full(values.shape, dt), bins["load"]),
        "cycles": load_duration(values, mesh_cycles * dt, bins["load"]),
        "rainflow": rainflow_matrix(ranges, means, counts, bins["range"], bins["mean"]),
        "damage": damage_sums(ranges, counts, bins["exponents"]),
        "rainflow_cycles": float(np.sum(counts)),
    }
