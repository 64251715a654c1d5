"""Tables (CSV) and plots (PNG) of a study, written into ``<out>`` under temporary
names and put in place all together once every one is complete (``Staged``).

Tables (numbers as Python ``repr``, round-trip exact, so two runs of a study can
be compared byte for byte; every numeric column is ``name [unit]``, as the
command line's CSV files; ``wind_bin`` is a bin centre or ``lifetime``):

- ``runs.csv``: per task, mean wind, mean and maximum of each signal and, for each
  Wöhler exponent, its equivalent load over the run's load cycles (``_eq_cycles``)
  and its rainflow DEL, 1 Hz equivalent (``_DEL1Hz``);
- ``ldd.csv``: lifetime load-duration distribution, per variant and signal and
  load bin: time [h] and load cycles (mesh cycles; carrier revolutions for
  ``T_c``); the under- and overflow bins have an open end;
- ``rainflow.csv``: lifetime rainflow matrix (non-zero cells) per variant and
  signal: range and mean bin, cycles;
- ``del.csv``: DEL per variant, signal, method, exponent: lifetime at N_ref, and per
  wind bin that of one run, over its mean count of load cycles (method
  ``load_cycles``, the gear rating's) or 1 Hz equivalent (method ``rainflow``, the
  force's fluctuation; ``study.loads``);
- ``load_sharing.csv``: per variant and bin and over the lifetime: mean and
  maximum of K_gamma_sp, K_gamma_rp (where defined) and the lifetime share of the
  time above 1.05, 1.1, 1.25;
- ``summary.txt``: the study, operating share of the climate, task count.

Plots: ``ldd.png``, ``rainflow_F_sp1.png``, ``rainflow_F_rp1.png``,
``del_vs_wind.png``.
"""

import io
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

from pycli import interrupts
from study import aggregate, loads, store, task
from study.task import MESHES, SHARING, SIGNALS

HOUR = 3600.0
MIXED = "N; N.m for T_c"  # unit of a column holding mesh forces and the carrier torque


def unit(signal):
    return "N.m" if signal == "T_c" else "N"


class Stranded(OSError):
    """A failed replacement whose undoing failed too: names where the earlier files
    are."""


class InterruptedAfterCommit(KeyboardInterrupt):
    """An interrupt once the new tables were in place, while the earlier ones were
    being deleted."""


class Staged:
    """Files written under temporary names beside their targets (with the mode the
    umask gives, not ``mkstemp``'s 0600) and put in place all together by
    ``commit``, or removed by ``discard``: the tables and plots of a study are
    replaced only by a complete new set. A target that exists and is not a regular
    file (a folder, a link) is refused when it is staged, and left as it is."""

    def __init__(self):
        self.files = []  # (temporary, target)

    def open(self, path, mode="wb"):
        """A new temporary file for ``path``, open for writing."""
        path = Path(path)
        if path.is_symlink() or (path.exists() and not path.is_file()):
            raise FileExistsError(f"{path} exists and is not a file: it is left as it is; "
                                  f"move or delete it, or give another --out")
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=store.STAGED_PREFIX)
        self.files.append((tmp, path))
        os.fchmod(fd, store.file_mode())
        return os.fdopen(fd, mode)

    def write(self, path, data):
        with self.open(path) as f:
            f.write(data if isinstance(data, bytes) else data.encode())

    def commit(self):
        """Puts every staged file in place: the earlier targets renamed aside, the new
        files renamed in, then the earlier ones deleted. If a rename fails, those
        done are undone, so the targets are all old or all new (``Stranded`` names
        what could not be undone); an interrupt waits for the renames and their
        undoing to end. An earlier file that cannot be deleted once the new ones are
        in place is named in a warning on standard error."""
        with interrupts.shielded(InterruptedAfterCommit):
            aside = self._replace()
            self.files = []
        leftover = []  # the new tables are in place: a failure here loses nothing
        try:
            for old, _ in aside:
                try:
                    os.unlink(old)
                except OSError as e:
                    leftover.append(f"{old} ({e.strerror})")
        except KeyboardInterrupt:
            raise InterruptedAfterCommit() from None
        if leftover:
            print(f"study: the earlier tables could not all be deleted: delete "
                  f"{', '.join(leftover)}", file=sys.stderr)

    def _replace(self):
        """The renames of ``commit``, undone if one fails; returns the earlier files
        renamed aside, as (aside, target)."""
        aside, placed = [], []
        try:
            for _, path in self.files:
                if path.exists():
                    fd, old = tempfile.mkstemp(dir=path.parent, prefix=store.ASIDE_PREFIX)
                    os.close(fd)
                    try:
                        os.replace(path, old)
                    except BaseException:
                        os.unlink(old)  # the empty placeholder
                        raise
                    aside.append((old, path))
            for tmp, path in self.files:
                os.replace(tmp, path)
                placed.append((tmp, path))
        except BaseException:
            kept_in = []  # new tables that could not be taken back out
            for tmp, path in reversed(placed):
                try:
                    os.replace(path, tmp)
                except OSError:
                    kept_in.append(path)
            stranded = []  # earlier tables that could not be put back
            for old, path in reversed(aside):
                try:
                    os.replace(old, path)  # a new table left in is replaced
                except OSError:
                    stranded.append(f"{old} (for {path})")
            if stranded:
                raise Stranded(f"the earlier tables could not all be put back: they are "
                               f"in {', '.join(stranded)}")
            earlier = {path for _, path in aside}
            if left := [str(path) for path in kept_in if path not in earlier]:
                raise Stranded(f"new tables of the failed write could not be taken back "
                               f"out: {', '.join(left)} (delete them); the earlier ones "
                               f"are as they were")
            raise
        return aside

    def discard(self):
        for tmp, _ in self.files:
            if os.path.exists(tmp):
                os.unlink(tmp)
        self.files = []


def _csv(header, rows):
    buf = io.StringIO()
    buf.write(",".join(header) + "\n")
    for row in rows:
        buf.write(",".join(x if isinstance(x, str) else repr(float(x)) if not isinstance(x, int)
                           else str(x) for x in row) + "\n")
    return buf.getvalue()


def _bounds(edges):
    """(low, high) of each bin including the open under- and overflow bins."""
    e = np.concatenate(([-np.inf], edges, [np.inf]))
    return list(zip(e[:-1], e[1:]))


def short_term_del(damage, study, exponent):
    return loads.damage_equivalent_load(damage, exponent, study.duration * 1.0)


def bin_damage(acc, variant, bin_index, signal, damage, k, study):
    """The mean damage sum of one run of a bin (``damage`` names the kind, ``k`` the
    exponent) and its reference cycles: the runs' mean count of load cycles for the
    load cycles' sums, ``T · 1 Hz`` for the rainflow's."""
    sums, runs = acc.sums[(variant, bin_index)], acc.count[(variant, bin_index)]
    if damage == "load_cycle_damage":
        cycles = float(sums[f"{signal}/load_cycles"]) / runs
    else:
        cycles = study.duration * 1.0
    return sums[f"{signal}/{damage}"][k] / runs, cycles


def write(study, out, digest):
    """Aggregates the task results of ``out`` (all of ``digest``, the study's digest
    for its FMU) and writes every table and plot, all put in place together once
    every one is complete."""
    staged = Staged()
    try:
        _write(study, Path(out), digest, staged)
        staged.commit()
    except BaseException:
        staged.discard()
        raise


def _write(study, out, digest, staged):
    variants = [v[0] for v in study.variants]
    bins = study.bins()
    exps = study.wohler_exponents
    header = ["task", "variant", "v_bin [m/s]", "seed [1]", "mean_wind [m/s]"]
    for s in SIGNALS:
        u = unit(s)
        header += [f"{s}_mean [{u}]", f"{s}_max [{u}]"]
        header += [f"{s}_eq_cycles_m{m:g} [{u}]" for m in exps]
        header += [f"{s}_DEL1Hz_m{m:g} [{u}]" for m in exps]
    with staged.open(out / "runs.csv", "w") as runs:
        runs.write(_csv(header, []))

        def each(r):
            # One row per run, written at once: the spectra are then dropped.
            row = [r["key"], variants[r["variant"]], bins[r["bin"]][2], r["seed"],
                   r["mean_wind"]]
            for s in SIGNALS:
                row += [r[f"{s}/mean"], r[f"{s}/max"]]
                row += [loads.damage_equivalent_load(d, m, r[f"{s}/load_cycles"])
                        for d, m in zip(r[f"{s}/load_cycle_damage"], exps)]
                row += [short_term_del(d, study, m) for d, m in zip(r[f"{s}/damage"], exps)]
            runs.write(_csv([], [row]).lstrip("\n"))

        acc = aggregate.accumulate(study, out, digest, each)
    totals = aggregate.lifetime(acc)

    rows = []
    for v, name in enumerate(variants):
        for s in SIGNALS:
            edges = task.signal_bins(study, s)["load"]
            t, c = totals[v][f"{s}/time"], totals[v][f"{s}/cycles"]
            for j, (lo, hi) in enumerate(_bounds(edges)):
                if t[j] > 0.0:
                    rows.append([name, s, lo, hi, t[j] / HOUR, c[j]])
    staged.write(out / "ldd.csv", _csv(["variant", "signal", f"load_low [{MIXED}]",
                                        f"load_high [{MIXED}]", "time [h]", "cycles [1]"],
                                       rows))

    rows = []
    for v, name in enumerate(variants):
        for s in SIGNALS:
            b = task.signal_bins(study, s)
            matrix = totals[v][f"{s}/rainflow"]
            for i, (rlo, rhi) in enumerate(_bounds(b["range"])):
                for j, (mlo, mhi) in enumerate(_bounds(b["mean"])):
                    if matrix[i, j] > 0.0:
                        rows.append([name, s, rlo, rhi, mlo, mhi, matrix[i, j]])
    staged.write(out / "rainflow.csv", _csv(["variant", "signal", f"range_low [{MIXED}]",
                                             f"range_high [{MIXED}]", f"mean_low [{MIXED}]",
                                             f"mean_high [{MIXED}]", "cycles [1]"], rows))

    rows = []
    for v, name in enumerate(variants):
        for s in SIGNALS:
            for method, damage in (("load_cycles", "load_cycle_damage"), ("rainflow", "damage")):
                for k, m in enumerate(exps):
                    life = loads.damage_equivalent_load(totals[v][f"{s}/{damage}"][k], m,
                                                        study.reference_cycles)
                    rows.append([name, s, method, m, "lifetime", study.reference_cycles, life])
                    for b, (_, _, centre) in enumerate(bins):
                        mean_damage, cycles = bin_damage(acc, v, b, s, damage, k, study)
                        rows.append([name, s, method, m, repr(centre), cycles,
                                     loads.damage_equivalent_load(mean_damage, m, cycles)])
    staged.write(out / "del.csv", _csv(["variant", "signal", "method", "wohler_exponent [1]",
                                        "wind_bin [m/s]", "reference_cycles [1]",
                                        f"DEL [{MIXED}]"], rows))

    rows = []
    for v, name in enumerate(variants):
        cells = [(repr(c), acc.sums[(v, b)], [acc.maxima[((v, b), f"{k}/max")]
                                              for k in SHARING])
                 for b, (_, _, c) in enumerate(bins)]
        cells.append(("lifetime", totals[v],
                      [max(acc.maxima[((v, b), f"{k}/max")] for b in range(len(bins)))
                       for k in SHARING]))
        for label, sums, maxima in cells:
            row = [name, label]
            for k, mx in zip(SHARING, maxima):
                t = sums[f"{k}/time"]
                defined = float(np.sum(t))
                row += [sums[f"{k}/sum"] / defined if defined > 0 else 0.0, mx]
                lows = np.concatenate(([-np.inf], task.SHARING_EDGES))
                row += [float(np.sum(t[lows >= x])) / defined if defined > 0 else 0.0
                        for x in (1.05, 1.1, 1.25)]
            rows.append(row)
    header = ["variant", "wind_bin [m/s]"]
    for k in SHARING:
        header += [f"{k}_mean [1]", f"{k}_max [1]", f"{k}_share_above_1.05 [1]",
                   f"{k}_share_above_1.1 [1]", f"{k}_share_above_1.25 [1]"]
    staged.write(out / "load_sharing.csv", _csv(header, rows))

    summary = [f"study {study.name} (digest {digest})",
               f"variants: {', '.join(variants)}",
               f"wind bins: {len(bins)} from {study.v_min} to {study.v_max} m/s, "
               f"{study.seeds} seeds, {study.duration} s per run, model {study.wind_model}",
               f"tasks: {len(task.tasks(study))}",
               f"climate: Weibull k = {study.weibull_k}, c = {study.weibull_c} m/s, "
               f"{study.lifetime_years} years; share of time in the bins "
               f"{aggregate.operating_share(study):.4f}"]
    staged.write(out / "summary.txt", "\n".join(summary) + "\n")
    plot(study, out, acc, totals, staged)


def plot(study, out, acc, totals, staged):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    variants = [v[0] for v in study.variants]
    title = f"{study.name}: {study.lifetime_years:g} years, Weibull k={study.weibull_k:g} " \
            f"c={study.weibull_c:g} m/s"
    fig, ax = plt.subplots(figsize=(8, 5))
    for v, name in enumerate(variants):
        for s in MESHES:
            edges = task.signal_bins(study, s)["load"]
            t = totals[v][f"{s}/time"][1:-1] / HOUR
            ax.step(edges[:-1] / 1e3, np.where(t > 0, t, np.nan), where="post",
                    label=f"{name} {s}", linestyle="-" if "sp" in s else "--")
    ax.set_yscale("log")
    ax.set_xlabel("mesh force [kN]")
    ax.set_ylabel(f"time per {study.force_bins[2] / 1e3:g} kN bin over the lifetime [h]")
    ax.set_title(f"Load-duration distribution\n{title}", fontsize=9)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    _save(fig, staged, out / "ldd.png")

    for s in ("F_sp1", "F_rp1"):
        b = task.signal_bins(study, s)
        matrix = totals[0][f"{s}/rainflow"][1:-1, 1:-1]
        fig, ax = plt.subplots(figsize=(7, 5))
        shown = np.where(matrix > 0, matrix, np.nan)
        mesh = ax.pcolormesh(b["mean"] / 1e3, b["range"] / 1e3, np.log10(shown),
                             shading="flat")
        fig.colorbar(mesh, ax=ax, label="log10 cycles over the lifetime")
        ax.set_xlabel("cycle mean [kN]")
        ax.set_ylabel("cycle range [kN]")
        ax.set_title(f"Rainflow matrix {s} ({variants[0]})\n{title}", fontsize=9)
        fig.tight_layout()
        _save(fig, staged, out / f"rainflow_{s}.png")

    bins = study.bins()
    centres = [c for _, _, c in bins]
    kinds = (("load_cycle_damage", "equivalent mesh force over a run's mesh cycles [kN]"),
             ("damage", "rainflow DEL of the force, 1 Hz equivalent of a run [kN]"))
    fig, axes = plt.subplots(len(kinds), len(study.wohler_exponents),
                             figsize=(11, 8.5), squeeze=False)
    for row, (damage, label) in enumerate(kinds):
        for k, m in enumerate(study.wohler_exponents):
            ax = axes[row][k]
            for v, name in enumerate(variants):
                for s in MESHES:
                    dels = []
                    for b in range(len(bins)):
                        mean_damage, cycles = bin_damage(acc, v, b, s, damage, k, study)
                        dels.append(loads.damage_equivalent_load(mean_damage, m, cycles) / 1e3)
                    ax.plot(centres, dels, marker="o", markersize=4,
                            linestyle="-" if "sp" in s else "--", label=f"{name} {s}")
            ax.set_xlabel("wind-speed bin [m/s]")
            ax.set_ylabel(label, fontsize=8)
            ax.set_title(f"Wöhler exponent m = {m:g}", fontsize=9)
            ax.legend(fontsize=7)
    fig.suptitle(f"Damage-equivalent mesh force against wind speed\n{title}", fontsize=9)
    fig.tight_layout()
    _save(fig, staged, out / "del_vs_wind.png")


def _save(fig, staged, path):
    import matplotlib.pyplot as plt
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    staged.write(path, buf.getvalue())
