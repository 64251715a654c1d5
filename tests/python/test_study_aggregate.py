"""The study's aggregation and report on real task results (computed here without a
cluster, 2 wind bins × 2 seeds × 1 s, three variants): the lifetime DELs and the
load-duration time against a computation by hand from the Weibull distribution,
variants that share their winds, tables replaced only by a complete new set, and
variants the FMU or the wind bins refuse, refused before anything runs."""

import math
import re
from pathlib import Path

import pytest

from study import cli, config, report, store, task

DESCRIPTION = """
name = "aggregate"
[wind]
v_min = 8.0
v_max = 12.0
seeds = 2
[run]
duration = 1.0
[climate]
weibull_k = 2.0
weibull_c = 9.0
lifetime_years = 20
[[variants]]
name = "base"
[[variants]]
name = "same"
[[variants]]
name = "ahead"
parameters = {e_pos1 = 30e-6}
"""
TABLES = ("runs.csv", "ldd.csv", "rainflow.csv", "del.csv", "load_sharing.csv",
          "summary.txt", "ldd.png", "rainflow_F_sp1.png", "rainflow_F_rp1.png",
          "del_vs_wind.png")


@pytest.fixture(scope="module")
def computed(tmp_path_factory, fmu_path):
    """(study, out, digest): every task computed into ``out`` and the report written."""
    study = config.parse(DESCRIPTION)
    out = tmp_path_factory.mktemp("aggregate")
    fmu_bytes = Path(fmu_path).read_bytes()
    for t in task.tasks(study):
        store.write(out, task.compute(t, study, fmu_bytes))
    digest = store.read(out, task.tasks(study)[0][0])["digest"]
    report.write(study, out, digest)
    return study, out, digest


def rows(path):
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    return [dict(zip(header, line.split(","))) for line in lines[1:]]


def weibull_share(lo, hi, k, c):
    """P(lo ≤ v < hi) of the two-parameter Weibull distribution, from its CDF."""
    cdf = lambda v: 1.0 - math.exp(-((v / c) ** k))  # noqa: E731
    return cdf(hi) - cdf(lo)


def test_lifetime_dels_are_the_weibull_weighted_damage_sums(computed):
    study, out, _ = computed
    life = 20 * 365.25 * 86400.0  # the Julian year
    n_ref = study.reference_cycles
    dels = {(r["variant"], r["signal"], r["method"], float(r["wohler_exponent [1]"])):
            float(r["DEL [N; N.m for T_c]"]) for r in rows(out / "del.csv")
            if r["wind_bin [m/s]"] == "lifetime"}
    checked = 0
    for v, (name, _) in enumerate(study.variants):
        for signal in ("F_sp1", "F_rp2", "T_c"):
            for method, part in (("load_cycles", "load_cycle_damage"), ("rainflow", "damage")):
                for k, m in enumerate(study.wohler_exponents):
                    damage = 0.0
                    for b, (lo, hi, _) in enumerate(study.bins()):
                        weight = life * weibull_share(lo, hi, 2.0, 9.0) / (2 * 1.0)
                        for s in range(2):
                            result = store.read(out, task.key(v, b, s))
                            damage += weight * result[f"{signal}/{part}"][k]
                    by_hand = (damage / n_ref) ** (1.0 / m)
                    got = dels[(name, signal, method, m)]
                    assert got == pytest.approx(by_hand, rel=1e-12), (name, signal, method, m)
                    assert got > 0.0
                    checked += 1
    assert checked == 3 * 3 * 2 * 2


def test_the_load_duration_time_is_the_lifetime_share_of_the_bins(computed):
    study, out, _ = computed
    hours = 20 * 365.25 * 24 * weibull_share(8.0, 12.0, 2.0, 9.0)
    for name, _ in study.variants:
        for signal in ("F_sp1", "F_rp3", "T_c"):
            total = sum(float(r["time [h]"]) for r in rows(out / "ldd.csv")
                        if r["variant"] == name and r["signal"] == signal)
            assert total == pytest.approx(hours, rel=1e-12), (name, signal)
    summary = (out / "summary.txt").read_text()
    assert f"share of time in the bins {weibull_share(8.0, 12.0, 2.0, 9.0):.4f}" in summary


def test_variants_meet_the_same_winds(computed):
    # Common random numbers: a variant with the base's parameters gives the base's
    # runs bit for bit, one with a pin error differs (by its design, not its winds).
    study, out, _ = computed
    for b in range(len(study.bins())):
        for s in range(2):
            base, same, ahead = (store.read(out, task.key(v, b, s)) for v in range(3))
            assert base["wind_sha256"] == same["wind_sha256"] == ahead["wind_sha256"]
            for signal in task.SIGNALS:
                for part in ("damage", "load_cycle_damage", "time", "rainflow"):
                    name = f"{signal}/{part}"
                    assert (base[name] == same[name]).all(), name
            assert not (base["F_sp1/load_cycle_damage"] == ahead["F_sp1/load_cycle_damage"]).all()
    # And each run of a bin has its own wind.
    first, second = (store.read(out, task.key(0, 0, s)) for s in range(2))
    assert first["wind_sha256"] != second["wind_sha256"]
    assert not (first["F_sp1/time"] == second["F_sp1/time"]).all()


@pytest.mark.parametrize("failure", [OSError(28, "No space left on device"),
                                     KeyboardInterrupt()])
def test_a_failed_report_leaves_the_earlier_tables_as_they_were(computed, tmp_path,
                                                               monkeypatch, failure):
    # The plots come last: a failure there must not leave new tables beside old plots.
    study, out, digest = computed
    copy = copy_of(out, tmp_path)

    def failing(*args, **kwargs):
        raise failure

    monkeypatch.setattr(report, "_save", failing)
    with pytest.raises(type(failure)):
        report.write(study, copy, digest)
    for name in TABLES:
        assert (copy / name).read_text() == f"earlier {name}", name
    assert not list(copy.glob(".tmp*")), list(copy.glob(".tmp*"))
    monkeypatch.undo()
    report.write(study, copy, digest)
    for name in TABLES:
        assert (copy / name).read_bytes() == (out / name).read_bytes(), name


def test_an_interrupted_report_is_one_line(computed, tmp_path, capsys, fmu_path,
                                           monkeypatch):
    _, _, digest = computed
    description = tmp_path / "aggregate.toml"
    description.write_text(DESCRIPTION)
    monkeypatch.setattr(cli.runner, "run", lambda *a, **k: (0, 12, digest))

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli.report, "write", interrupted)
    code = cli.main([str(description), "--out", str(tmp_path / "out"), "--fmu", fmu_path])
    err = capsys.readouterr().err.strip()
    assert code == 130
    assert err == (f"study: interrupted while writing the tables and plots; the earlier ones "
                   f"in {tmp_path / 'out'} are as they were, the task results are kept, the "
                   f"same command writes them")


def test_an_interrupt_after_the_new_tables_are_in_says_so(computed, tmp_path, capsys,
                                                          fmu_path, monkeypatch):
    study, out, digest = computed
    copy = copy_of(out, tmp_path)
    description = tmp_path / "aggregate.toml"
    description.write_text(DESCRIPTION)
    monkeypatch.setattr(cli.runner, "run", lambda *a, **k: (0, 12, digest))
    real = report.os.unlink

    def unlink(path, **kwargs):
        if Path(path).name.startswith(store.ASIDE_PREFIX):
            raise KeyboardInterrupt  # while the earlier tables are deleted
        return real(path, **kwargs)

    monkeypatch.setattr(report.os, "unlink", unlink)
    code = cli.main([str(description), "--out", str(copy), "--fmu", fmu_path])
    err = capsys.readouterr().err.strip()
    assert (code, err) == (130, f"study: interrupted; the new tables and plots are in place "
                                f"in {copy} (delete any {store.ASIDE_PREFIX}* file left there)")
    for name in TABLES:
        assert (copy / name).read_bytes() == (out / name).read_bytes(), name


@pytest.mark.parametrize("extra, shown", [
    ("[fmu.parameters]\nz_r = 100\n",
     "study: invalid variant base: the FMU refuses its parameters {'z_r': 100}: "
     "fmi2ExitInitializationMode: cannot start the simulation: invalid parameter z_r = 100: "
     "allowed z_r = z_s + 2 z_p = 99 (coaxial sun, planets and ring)"),
    ("[fmu.parameters]\nv_cut_out = 11.0\n",
     "study: invalid wind.v_max = 12.0 with v_cut_out = 11.0 (variant base): allowed "
     "wind.v_max <= v_cut_out (the runs stay in power production: a bin above cut-out "
     "would run at v_cut_out)"),
    ("[[variants]]\nname = 'early'\n[[variants]]\nname = 'late'\n"
     "parameters = {v_cut_in = 9.0}\n",
     "study: invalid wind.v_min = 8.0 with v_cut_in = 9.0 (variant late): allowed "
     "wind.v_min >= v_cut_in (the runs stay in power production: a bin below cut-in "
     "would run at v_cut_in)"),
])
def test_variants_the_fmu_or_the_bins_refuse_are_refused_before_anything_runs(
        tmp_path, capsys, fmu_path, monkeypatch, extra, shown):
    description = tmp_path / "refused.toml"
    description.write_text(DESCRIPTION.split("[[variants]]")[0] + extra)
    calls = []
    monkeypatch.setattr(cli.runner, "run", lambda *a, **k: calls.append(k))
    code = cli.main([str(description), "--out", str(tmp_path / "out"), "--fmu", fmu_path])
    err = capsys.readouterr().err.strip()
    assert (code, err) == (2, shown)
    assert calls == [] and not (tmp_path / "out").exists()


def copy_of(out, tmp_path):
    """A copy of the task results of ``out`` with earlier tables of known content."""
    copy = tmp_path / "out"
    (copy / "tasks").mkdir(parents=True)
    for p in (out / "tasks").glob("*.pkl"):
        (copy / "tasks" / p.name).write_bytes(p.read_bytes())
    for name in TABLES:
        (copy / name).write_text(f"earlier {name}")
    return copy


def test_a_rename_failing_while_the_tables_are_replaced_puts_the_earlier_ones_back(
        computed, tmp_path, monkeypatch):
    # The new runs.csv and ldd.csv are in place when moving in del.csv fails: those
    # two are moved out again and every earlier file put back.
    study, out, digest = computed
    copy = copy_of(out, tmp_path)
    real = report.os.replace

    def replace(source, target):
        if Path(target).name == "del.csv" and Path(source).name.startswith(".tmp-study-"):
            raise OSError(5, "Input/output error", str(target))
        return real(source, target)

    monkeypatch.setattr(report.os, "replace", replace)
    with pytest.raises(OSError, match="Input/output error"):
        report.write(study, copy, digest)
    for name in TABLES:
        assert (copy / name).read_text() == f"earlier {name}", name
    assert sorted(p.name for p in copy.iterdir() if p.name.startswith(".")) == []


def test_a_new_table_that_cannot_be_taken_back_out_is_named(computed, tmp_path,
                                                            monkeypatch):
    # No earlier runs.csv: the new one is in place when moving in del.csv fails, and
    # taking it back out fails too. It is named; the earlier tables are back.
    study, out, digest = computed
    copy = copy_of(out, tmp_path)
    (copy / "runs.csv").unlink()
    real = report.os.replace

    def replace(source, target):
        if Path(target).name == "del.csv" and Path(source).name.startswith(".tmp-study-"):
            raise OSError(5, "Input/output error", str(target))
        if Path(source) == copy / "runs.csv":
            raise OSError(5, "Input/output error", str(source))
        return real(source, target)

    monkeypatch.setattr(report.os, "replace", replace)
    with pytest.raises(report.Stranded, match=(
            rf"new tables of the failed write could not be taken back out: "
            rf"{re.escape(str(copy / 'runs.csv'))} \(delete them\); the earlier ones "
            rf"are as they were")):
        report.write(study, copy, digest)
    for name in TABLES[1:]:
        assert (copy / name).read_text() == f"earlier {name}", name


def test_an_earlier_table_that_cannot_be_deleted_is_named_after_the_new_ones_are_in(
        computed, tmp_path, monkeypatch, capsys):
    study, out, digest = computed
    copy = copy_of(out, tmp_path)
    real = report.os.unlink

    def unlink(path):
        if Path(path).name.startswith(store.ASIDE_PREFIX):
            raise OSError(13, "Permission denied", str(path))
        return real(path)

    monkeypatch.setattr(report.os, "unlink", unlink)
    report.write(study, copy, digest)  # no error: the new tables are in place
    for name in TABLES:
        assert (copy / name).read_bytes() == (out / name).read_bytes(), name
    left = sorted(p for p in copy.iterdir() if p.name.startswith(store.ASIDE_PREFIX))
    assert len(left) == len(TABLES)
    err = capsys.readouterr().err.strip()
    assert err.startswith("study: the earlier tables could not all be deleted: delete ")
    assert all(f"{p} (Permission denied)" in err for p in left)


def test_a_table_that_is_a_folder_is_refused_and_kept(computed, tmp_path, capsys,
                                                      fmu_path, monkeypatch):
    study, out, digest = computed
    copy = copy_of(out, tmp_path)
    (copy / "del.csv").unlink()
    (copy / "del.csv").mkdir()
    (copy / "del.csv" / "mine.txt").write_text("keep me")
    with pytest.raises(FileExistsError, match="del.csv exists and is not a file: it is "
                                              "left as it is"):
        report.write(study, copy, digest)
    assert (copy / "del.csv" / "mine.txt").read_text() == "keep me"
    for name in TABLES:
        if name != "del.csv":
            assert (copy / name).read_text() == f"earlier {name}", name
    assert sorted(p.name for p in copy.iterdir() if p.name.startswith(".")) == []


def test_a_second_command_in_the_same_folder_is_refused(tmp_path, capsys, fmu_path,
                                                        monkeypatch):
    # Two commands in one folder would remove each other's temporary files.
    description = tmp_path / "aggregate.toml"
    description.write_text(DESCRIPTION)
    out = tmp_path / "out"
    calls = []
    monkeypatch.setattr(cli.runner, "run", lambda *a, **k: calls.append(k))
    held = store.lock(out)
    try:
        code = cli.main([str(description), "--out", str(out), "--fmu", fmu_path])
    finally:
        import os
        os.close(held)
    err = capsys.readouterr().err.strip()
    assert (code, err) == (2, f"study: {out} is in use by another study command (it holds "
                              f"{out / '.study.lock'}); wait for it to end or give another "
                              f"--out")
    assert calls == []


def test_a_killed_study_leaves_no_new_table_behind_but_keeps_the_earlier_ones(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / ".tmp-study-abc").write_text("a table being written")
    (out / ".old-study-def").write_text("an earlier table moved aside")
    (out / "del.csv").write_text("a table")
    store.remove_partial(out)
    assert sorted(p.name for p in out.iterdir()) == [".old-study-def", "del.csv"]


def test_an_fmu_that_cannot_be_loaded_is_not_blamed_on_the_parameters(tmp_path, capsys,
                                                                      fmu_path):
    import zipfile
    broken = tmp_path / "PlanetaryGear.fmu"
    with zipfile.ZipFile(fmu_path) as z, zipfile.ZipFile(broken, "w") as w:
        for item in z.infolist():
            data = z.read(item)
            w.writestr(item, b"not a library" if item.filename.endswith(".so") else data)
    description = tmp_path / "aggregate.toml"
    description.write_text(DESCRIPTION)
    cwd = Path.cwd()
    code = cli.main([str(description), "--out", str(tmp_path / "out"), "--fmu", str(broken)])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert err.startswith(f"study: the FMU {broken} cannot be read: ") and "\n" not in err
    assert "refuses its parameters" not in err
    assert not (tmp_path / "out").exists()
    assert Path.cwd() == cwd, "the working directory moved"


def test_an_interrupt_before_the_run_is_one_line(tmp_path, capsys, fmu_path, monkeypatch):
    description = tmp_path / "aggregate.toml"
    description.write_text(DESCRIPTION)

    def interrupted(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli.fmu_run, "check_variants", interrupted)
    code = cli.main([str(description), "--out", str(tmp_path / "out"), "--fmu", fmu_path])
    err = capsys.readouterr().err.strip()
    assert (code, err) == (130, "study: interrupted before the run; no task result or table "
                           "was written")
    assert not (tmp_path / "out").exists()
