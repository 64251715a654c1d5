"""Load spectra of one signal: load-duration distribution, rainflow matrix and
damage sums for damage-equivalent loads.

Load-duration distribution (LDD, IEC 61400-4 / ISO 6336-6): with samples ``F_k``
held over the output interval ``Δt`` and bin edges ``e_0 < … < e_B`` (an underflow
and an overflow bin are added, so nothing is lost),

    time_b   = Σ_{k: F_k in b} Δt                 (Σ_b time_b = simulated time)
    cycles_b = Σ_{k: F_k in b} f_mesh,k Δt        (mesh cycles spent at that load)

Rainflow matrix: counts (1 per cycle, 0.5 per half cycle, ``study.rainflow``)
binned by range and by mean.

Two damage-equivalent loads for a Wöhler exponent m (Palmgren–Miner):

- From the LDD, the tooth's load cycles (ISO 6336-6 Annex A, IEC 61400-4): every
  mesh cycle takes a tooth pair through one engagement, a pulsating cycle from 0 to
  the mesh force ``F``, so with ``n_k = max(f_mesh,k Δt, 0)`` (net backward
  rotation, at standstill, counts no cycle) and the drive flank's load
  ``max(F_k, 0)`` (a mesh in its gap or on its back flank does not load it),

      D_m = Σ_k n_k max(F_k, 0)^m       DEL_m = (D_m / N_ref)^(1/m)

  the constant force that, applied in N_ref load cycles, does the same damage; over
  a run's own cycles ``n = Σ_k n_k`` it is the m-th power mean of the force. The
  sum is over the samples (no bin rounding), the same as over the LDD's bins at
  their exact loads. For the carrier torque the cycles are carrier revolutions.
- From the rainflow count of the signal ``F(t)`` (as for shafts and structures):

      D_m = Σ_j n_j S_j^m          DEL_m = (D_m / N_ref)^(1/m)

  with the ranges ``S_j`` of its cycles and no mean-stress correction. These cycles
  are the fluctuation of the force about its mean (for a loaded mesh a high load
  ratio), not a tooth's 0 → F engagement; their DEL measures the dynamic part of
  the load, which the gear rating's DEL above contains. A pure sine of range R over
  N_ref cycles has DEL = R for every m.

Damage sums are additive over runs, so runs are combined by them and the DEL is
taken once, at the end.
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


def load_cycle_damage_sums(values, cycle_rate, dt, exponents):
    """``D_m = Σ_k n_k max(F_k, 0)^m`` for each exponent m, and the load cycles
    ``Σ_k n_k``, with ``n_k = max(r_k Δt, 0)`` for the cycle rate ``r`` (f_mesh)."""
    n = np.maximum(cycle_rate * dt, 0.0)
    load = np.maximum(values, 0.0)
    return np.array([float(np.sum(n * load ** m)) for m in exponents]), float(np.sum(n))


def damage_equivalent_load(damage, exponent, reference_cycles):
    """``(D_m / N_ref)^(1/m)`` (0 for no reference cycles: a run at standstill)."""
    if reference_cycles <= 0.0:
        return 0.0
    return (damage / reference_cycles) ** (1.0 / exponent)


def spectra(values, mesh_cycles, dt, bins):
    """Everything one task keeps of one signal: LDD (time, cycles), the rainflow
    matrix and the damage sums of both kinds; ``bins`` holds the study's edges and
    exponents."""
    ranges, means, counts = rainflow.cycles(values)
    load_cycle_damage, load_cycles = load_cycle_damage_sums(values, mesh_cycles, dt,
                                                            bins["exponents"])
    return {
        "time": load_duration(values, np.full(values.shape, dt), bins["load"]),
        "cycles": load_duration(values, mesh_cycles * dt, bins["load"]),
        "rainflow": rainflow_matrix(ranges, means, counts, bins["range"], bins["mean"]),
        "damage": damage_sums(ranges, counts, bins["exponents"]),
        "rainflow_cycles": float(np.sum(counts)),
        "load_cycle_damage": load_cycle_damage,
        "load_cycles": load_cycles,
    }
