"""Weibull-weighted aggregation of the task results into lifetime spectra.

Bin b = [v_lo, v_hi) of the wind speed has the probability
``P_b = exp(−(v_lo/c)^k) − exp(−(v_hi/c)^k)`` (two-parameter Weibull). Its runs
(S seeds of duration T each) stand for ``T_life P_b`` of the lifetime, so every
additive quantity q (LDD time and cycles, rainflow counts, damage sums and load
cycles) of a run
enters the lifetime total with the weight

    w_b = T_life P_b / (S T)        Q_life = Σ_b w_b Σ_s q_{b,s}

and the lifetime DELs are ``(D_m,life / N_ref)^(1/m)``. Per bin, the load cycles'
equivalent load is that over one run's mean count of them,
``(mean_s D_m / mean_s n)^(1/m)``, and the rainflow DEL the 1 Hz equivalent of one
run, ``(mean_s D_m / T·1 Hz)^(1/m)``. The time the wind
spends outside [v_min, v_max] (parked or idling) is not part of the spectra; its
share is reported.

Streaming and deterministic: the results are read one at a time, in the order of
their keys, into per-bin accumulators of fixed size, so memory does not grow with
the number of seeds and the sums are formed in the same order whatever the number
of workers or the order in which tasks finished.
"""

import math

import numpy as np

from study import store, task
from study.task import SHARING

YEAR = 365.25 * 24 * 3600.0
ADDITIVE = ("time", "cycles", "rainflow", "damage", "load_cycle_damage", "load_cycles")


def bin_probability(study, lo, hi):
    k, c = study.weibull_k, study.weibull_c
    return math.exp(-((lo / c) ** k)) - math.exp(-((hi / c) ** k))


class Accumulator:
    """Sums per (variant, bin) of every additive quantity, and maxima."""

    def __init__(self, study):
        self.study = study
        self.sums = {}
        self.count = {}
        self.maxima = {}

    def add(self, r):
        cell = (r["variant"], r["bin"])
        sums = self.sums.setdefault(cell, {})
        for name, value in r.items():
            part = name.rsplit("/", 1)[-1]
            if "/" in name and (part in ADDITIVE or (name.split("/")[0] in SHARING
                                                     and part in ("time", "sum"))):
                sums[name] = sums[name] + value if name in sums else np.array(value, float)
        for name, value in r.items():
            if name.endswith("/max"):
                self.maxima[(cell, name)] = max(self.maxima.get((cell, name), -np.inf), value)
        self.count[cell] = self.count.get(cell, 0) + 1


def accumulate(study, out, digest, each=None):
    """Reads every task result in key order into an ``Accumulator``, handing each
    result to ``each`` (e.g. to write its row of the run table) before dropping it.
    Refuses (``store.ForeignResults``) a result of another digest than ``digest``."""
    acc = Accumulator(study)
    for name, *_ in task.tasks(study):
        result = store.read(out, name)
        if result.get("digest") != digest:
            raise store.ForeignResults(f"{store.path(out, name)} holds a result of digest "
                                       f"{result.get('digest')}, not of this study's "
                                       f"{digest}")
        acc.add(result)
        if each is not None:
            each(result)
    return acc


def lifetime(acc):
    """Lifetime totals per variant: dict name -> array, plus per-bin weights."""
    study = acc.study
    bins = study.bins()
    life = study.lifetime_years * YEAR
    totals = {}
    for v in range(len(study.variants)):
        total = {}
        for b, (lo, hi, _) in enumerate(bins):
            w = life * bin_probability(study, lo, hi) / (study.seeds * study.duration)
            for name, value in acc.sums[(v, b)].items():
                total[name] = total[name] + w * value if name in total else w * value
        totals[v] = total
    return totals


def operating_share(study):
    """Share of the lifetime the wind spends inside [v_min, v_max]."""
    return bin_probability(study, study.v_min, study.v_max)
