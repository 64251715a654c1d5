"""The study's bookkeeping without a study run: the digest covers the FMU file and
the study code, an
output folder holding results of another digest is refused and kept, a finished
folder is resumed, and the command reports every error as one `study: …` line
(a refused description, a foreign folder, a failing task, an unreachable
scheduler, a disk error, ``--workers`` out of range or with ``--scheduler``) instead
of a traceback."""

import hashlib
import os
import stat
import sys

import pytest

from study import aggregate, cli, config, report, runner, store, task

SMALL = """
name = "small"
[wind]
v_min = 8.0
v_max = 10.0
seeds = 2
[run]
duration = 1.0
"""


def fake_fmu(tmp_path, content, name="PlanetaryGear.fmu"):
    path = tmp_path / name
    path.write_bytes(content)
    return path


def fake_result(key, digest):
    return {"key": key, "digest": digest, "wall_total": 0.0}


def test_fmu_sha256_is_the_hash_of_the_file_read_in_chunks(tmp_path):
    content = os.urandom(3 * 1024 + 5)
    path = fake_fmu(tmp_path, content)
    assert config.fmu_sha256(path) == hashlib.sha256(content).hexdigest()
    assert config.fmu_sha256(path, chunk=7) == hashlib.sha256(content).hexdigest()


def test_the_digest_changes_with_the_fmu_bytes(tmp_path):
    study = config.parse(SMALL)
    a = config.fmu_sha256(fake_fmu(tmp_path, b"build 1", "a.fmu"))
    b = config.fmu_sha256(fake_fmu(tmp_path, b"build 2", "b.fmu"))
    same = config.fmu_sha256(fake_fmu(tmp_path, b"build 1", "c.fmu"))
    assert study.digest(a) != study.digest(b)
    assert study.digest(a) == study.digest(same), "the file's name does not count"
    assert config.parse(SMALL.replace("seeds = 2", "seeds = 3")).digest(a) != study.digest(a)


def test_the_digest_changes_with_the_study_code(tmp_path, monkeypatch):
    # The code hash covers every module of the package, read as a worker reads it
    # from the uploaded archive; results of other study code are not reused.
    package = os.path.dirname(config.__file__)
    modules = sorted(f for f in os.listdir(package) if f.endswith(".py"))
    h = hashlib.sha256()
    for name in modules:
        with open(os.path.join(package, name), "rb") as f:
            h.update(name.removesuffix(".py").encode() + b"\0" + f.read())
    assert config.code_sha256() == h.hexdigest()
    study = config.parse(SMALL)
    fmu = config.fmu_sha256(fake_fmu(tmp_path, b"build 1"))
    before = study.digest(fmu)
    monkeypatch.setattr(config, "code_sha256", lambda: "other study code")
    assert study.digest(fmu) != before


def test_a_rebuilt_fmu_does_not_reuse_the_results_of_the_old_one(tmp_path):
    """Every task finished with build 1: nothing to compute (no cluster starts).
    After a rebuild the same folder is refused, not resumed with build 1's results."""
    study = config.parse(SMALL)
    out = tmp_path / "out"
    fmu = fake_fmu(tmp_path, b"build 1")
    digest = study.digest(config.fmu_sha256(fmu))
    for key, *_ in task.tasks(study):
        store.write(out, fake_result(key, digest))
    assert runner.run(study, out, fmu, log=lambda *_: None) == (0, 2, digest)
    fmu.write_bytes(b"build 2")
    with pytest.raises(store.ForeignResults):
        runner.run(study, out, fmu, log=lambda *_: None)


def test_results_of_another_digest_are_refused_and_kept(tmp_path):
    """An --out holding one result of another description: refused before anything
    is written or a cluster starts, the message names the folder and the way on,
    and the old result is untouched."""
    study = config.parse(SMALL)
    out = tmp_path / "out"
    key = task.tasks(study)[0][0]
    store.write(out, fake_result(key, "0123456789abcdef"))
    before = store.path(out, key).read_bytes(), store.path(out, key).stat().st_mtime_ns
    fmu = fake_fmu(tmp_path, b"an FMU")
    with pytest.raises(store.ForeignResults) as e:
        runner.run(study, out, fmu, log=lambda *_: None)
    message = str(e.value)
    assert f"{out / 'tasks'} holds 1 task result(s) of another study description" in message
    assert "0123456789abcdef" in message and study.digest(config.fmu_sha256(fmu)) in message
    assert "give another --out" in message and f"delete {out / 'tasks'}" in message
    assert (store.path(out, key).read_bytes(),
            store.path(out, key).stat().st_mtime_ns) == before
    assert sorted(p.name for p in (out / "tasks").iterdir()) == [f"{key}.pkl"]


def test_a_damaged_result_file_is_recomputed_not_taken_for_another_study(tmp_path):
    study = config.parse(SMALL)
    out = tmp_path / "out"
    fmu = fake_fmu(tmp_path, b"an FMU")
    digest = study.digest(config.fmu_sha256(fmu))
    keys = [k for k, *_ in task.tasks(study)]
    store.write(out, fake_result(keys[0], digest))
    store.task_dir(out).joinpath(f"{keys[1]}.pkl").write_bytes(b"\x80\x05truncated")
    assert store.digests(out) == {keys[0]: digest, keys[1]: None}
    store.check_digest(out, digest)  # no refusal
    assert store.finished(out, keys[0], digest) and not store.finished(out, keys[1], digest)


def test_the_aggregation_refuses_a_result_of_another_digest(tmp_path):
    study = config.parse(SMALL)
    out = tmp_path / "out"
    for key, *_ in task.tasks(study):
        store.write(out, fake_result(key, "other"))
    with pytest.raises(store.ForeignResults) as e:
        aggregate.accumulate(study, out, "mine")
    assert "digest other, not of this study's mine" in str(e.value)


# The command: one line on standard error, no traceback.

def run_cli(argv, capsys):
    code = cli.main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return code, err.strip()


def test_a_foreign_output_folder_is_refused_by_the_command(tmp_path, capsys, fmu_path):
    description = tmp_path / "small.toml"
    description.write_text(SMALL)
    out = tmp_path / "out"
    store.write(out, fake_result(task.tasks(config.parse(SMALL))[0][0], "0123456789abcdef"))
    before = sorted(p.relative_to(out) for p in out.rglob("*"))
    code, err = run_cli([description, "--out", out, "--fmu", fmu_path], capsys)
    assert code == 2
    assert err.startswith(f"study: {out / 'tasks'} holds 1 task result(s)") and "\n" not in err
    # Refused before the lock: not even the lock file is written into the folder.
    assert sorted(p.relative_to(out) for p in out.rglob("*")) == before


def test_a_folder_refused_under_the_lock_is_left_as_it_was(tmp_path, capsys, fmu_path):
    # The first task result is this study's (the check before the lock passes), a
    # later one another study's: refused under the lock, and the lock file the
    # command created goes again.
    description = tmp_path / "small.toml"
    description.write_text(SMALL)
    study = config.parse(SMALL)
    mine = study.digest(config.fmu_sha256(fmu_path))
    out = tmp_path / "out"
    keys = [key for key, *_ in task.tasks(study)]
    store.write(out, fake_result(keys[0], mine))
    store.write(out, fake_result(keys[1], "0123456789abcdef"))
    before = sorted(p.relative_to(out) for p in out.rglob("*"))
    code, err = run_cli([description, "--out", out, "--fmu", fmu_path], capsys)
    assert code == 2
    assert err.startswith(f"study: {out / 'tasks'} holds 1 task result(s) of another") \
        and "\n" not in err
    assert sorted(p.relative_to(out) for p in out.rglob("*")) == before
    # A lock file that was there stays.
    (out / store.LOCK).touch()
    assert run_cli([description, "--out", out, "--fmu", fmu_path], capsys)[0] == 2
    assert (out / store.LOCK).is_file()


@pytest.mark.parametrize("replaced", [False, True])
def test_the_lock_is_taken_on_the_file_that_is_there(tmp_path, monkeypatch, replaced):
    # The holder removes the lock file (``unlock``) after this command opened it and
    # before it locks: the lock it then gets is on a removed file, which excludes no
    # one, so it takes the lock again on the file at the path (created anew, or one
    # a third command created meanwhile).
    import fcntl

    out = tmp_path / "out"
    out.mkdir()
    real_flock, calls = fcntl.flock, []

    def flock(fd, operation):
        calls.append(fd)
        if len(calls) == 1:
            (out / store.LOCK).unlink()
            if replaced:
                (out / store.LOCK).touch()
        return real_flock(fd, operation)

    monkeypatch.setattr(fcntl, "flock", flock)
    held = store.lock(out)
    monkeypatch.setattr(fcntl, "flock", real_flock)
    try:
        assert len(calls) == 2
        assert os.fstat(held).st_ino == os.stat(out / store.LOCK).st_ino
        with pytest.raises(store.Busy):
            store.lock(out)
    finally:
        store.unlock(out, held, remove=False)


def test_a_description_that_is_not_utf8_is_one_line(tmp_path, capsys, fmu_path):
    description = tmp_path / "latin1.toml"
    description.write_bytes('name = "Süd"\n'.encode("latin-1"))
    code, err = run_cli([description, "--fmu", fmu_path], capsys)
    assert code == 2
    assert err.startswith(f"study: study description {description} is not UTF-8 text")


@pytest.mark.parametrize("error, phase, shown", [
    (runner.TaskError("task v000-b001-s0000 failed: Exception: fmi2SetReal failed"),
     "running the study into", "task v000-b001-s0000 failed: Exception: fmi2SetReal failed"),
    (OSError(28, "No space left on device"), "running the study into",
     "[Errno 28] No space left on device"),
    (ValueError("multi\nline"), "running the study into", "ValueError: multi line"),
])
def test_errors_of_the_run_are_one_line(tmp_path, capsys, fmu_path, monkeypatch, error,
                                        phase, shown):
    description = tmp_path / "small.toml"
    description.write_text(SMALL)

    def failing(*args, **kwargs):
        raise error

    monkeypatch.setattr(runner, "run", failing)
    code, err = run_cli([description, "--out", tmp_path / "out", "--fmu", fmu_path], capsys)
    assert code == 1
    assert err == f"study: {phase} {tmp_path / 'out'} failed: {shown}"


def stub_run(monkeypatch):
    """Replaces the run and the report; returns the keyword arguments of each run."""
    calls = []
    monkeypatch.setattr(runner, "run", lambda *a, **k: calls.append(k) or (0, 2, "digest"))
    monkeypatch.setattr(cli.report, "write", lambda *a, **k: None)
    return calls


@pytest.mark.parametrize("workers, shown", [
    (0, "invalid --workers = 0: allowed integer in [1, 8] (4 × the CPU count 2)"),
    (-3, "invalid --workers = -3: allowed integer in [1, 8] (4 × the CPU count 2)"),
    (9, "invalid --workers = 9: allowed integer in [1, 8] (4 × the CPU count 2)"),
    (10**6, "invalid --workers = 1000000: allowed integer in [1, 8] (4 × the CPU count 2)"),
])
def test_workers_out_of_range_are_refused_before_anything_runs(tmp_path, capsys, fmu_path,
                                                               monkeypatch, workers, shown):
    code, err, calls = run_with_workers(tmp_path, capsys, fmu_path, monkeypatch, workers)
    assert (code, err) == (2, f"study: {shown}")
    assert calls == [] and not (tmp_path / "out").exists()


def run_with_workers(tmp_path, capsys, fmu_path, monkeypatch, workers):
    """The command on a small description with ``--workers``, on 2 CPUs, the run
    stubbed: (exit status, standard error, the runs it started)."""
    description = tmp_path / "small.toml"
    description.write_text(SMALL)
    calls = stub_run(monkeypatch)
    monkeypatch.setattr(cli.os, "cpu_count", lambda: 2)
    code, err = run_cli([description, "--out", tmp_path / "out", "--fmu", fmu_path,
                         "--workers", workers], capsys)
    return code, err, calls


@pytest.mark.parametrize("workers", [1, 8])
def test_workers_within_the_range_reach_the_local_cluster(tmp_path, capsys, fmu_path,
                                                          monkeypatch, workers):
    code, _, calls = run_with_workers(tmp_path, capsys, fmu_path, monkeypatch, workers)
    assert code == 0
    assert calls == [{"workers": workers, "scheduler": None}]


def test_workers_with_a_scheduler_are_refused_naming_both(tmp_path, capsys, fmu_path,
                                                          monkeypatch):
    # The scheduler's cluster has the workers it has: --workers would be ignored.
    description = tmp_path / "small.toml"
    description.write_text(SMALL)
    calls = stub_run(monkeypatch)
    code, err = run_cli([description, "--out", tmp_path / "out", "--fmu", fmu_path,
                         "--workers", 2, "--scheduler", "tcp://127.0.0.1:8786"], capsys)
    assert code == 2
    assert err == ("study: invalid --workers = 2 with --scheduler = tcp://127.0.0.1:8786: "
                   "allowed one of them (--workers sizes the local cluster, the scheduler's "
                   "cluster has its own workers)")
    assert calls == [] and not (tmp_path / "out").exists()
    code, _ = run_cli([description, "--out", tmp_path / "out", "--fmu", fmu_path,
                       "--scheduler", "tcp://127.0.0.1:8786"], capsys)
    assert code == 0 and calls == [{"workers": None, "scheduler": "tcp://127.0.0.1:8786"}]


def test_a_refused_description_is_one_line_naming_both_keys(tmp_path, capsys, fmu_path,
                                                            monkeypatch):
    description = tmp_path / "huge.toml"
    description.write_text("[run]\nduration = 36000\noutput_interval = 1e-9\n")
    calls = stub_run(monkeypatch)
    code, err = run_cli([description, "--out", tmp_path / "out", "--fmu", fmu_path], capsys)
    assert code == 2
    assert err == ("study: invalid run.duration = 36000.0 with run.output_interval = 1e-09: "
                   "allowed at most 7200000 samples per run (run.duration / "
                   "run.output_interval), here 3.6e+13")
    assert calls == [] and not (tmp_path / "out").exists()


def test_errors_of_the_report_are_one_line(tmp_path, capsys, fmu_path, monkeypatch):
    description = tmp_path / "small.toml"
    description.write_text(SMALL)
    monkeypatch.setattr(runner, "run", lambda *a, **k: (0, 2, "digest"))

    def failing(*args, **kwargs):
        raise PermissionError(13, "Permission denied", str(tmp_path / "out" / "runs.csv"))

    monkeypatch.setattr(cli.report, "write", failing)
    code, err = run_cli([description, "--out", tmp_path / "out", "--fmu", fmu_path], capsys)
    assert code == 1
    assert err == (f"study: writing the tables and plots into {tmp_path / 'out'} failed: "
                   f"[Errno 13] Permission denied: '{tmp_path / 'out' / 'runs.csv'}' (the "
                   f"earlier ones are as they were)")


def test_an_out_that_is_a_file_is_one_line(tmp_path, capsys, fmu_path):
    description = tmp_path / "small.toml"
    description.write_text(SMALL)
    out = tmp_path / "a-file"
    out.write_text("not a folder")
    code, err = run_cli([description, "--out", out, "--fmu", fmu_path], capsys)
    assert (code, err) == (2, f"study: --out {out} is not a folder")
    assert out.read_text() == "not a folder"


def test_an_out_under_a_file_is_one_line(tmp_path, capsys, fmu_path):
    description = tmp_path / "small.toml"
    description.write_text(SMALL)
    (tmp_path / "a-file").write_text("not a folder")
    out = tmp_path / "a-file" / "out"
    code, err = run_cli([description, "--out", out, "--fmu", fmu_path], capsys)
    assert code == 1
    assert err.startswith(f"study: running the study into {out} failed: [Errno 20] Not a "
                          f"directory: ")


def test_an_unreachable_scheduler_is_one_line(tmp_path, capsys, fmu_path):
    import dask
    import distributed  # noqa: F401 (its configuration is loaded before the override)
    description = tmp_path / "small.toml"
    description.write_text(SMALL)
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        code, err = run_cli([description, "--out", tmp_path / "out", "--fmu", fmu_path,
                             "--scheduler", "tcp://127.0.0.1:9"], capsys)
    assert code == 1
    assert err.startswith(f"study: running the study into {tmp_path / 'out'} (scheduler "
                          f"tcp://127.0.0.1:9) failed: ")
    assert "\n" not in err


def test_a_failing_task_is_named(tmp_path, capfd):
    """A task the FMU cannot run (here: the "FMU" is no zip file) stops the study with
    an error naming the task and its cause, and the local workers do not log its
    traceback; one local worker, a task that fails at once."""
    study = config.parse(SMALL.replace("seeds = 2", "seeds = 1"))
    fmu = fake_fmu(tmp_path, b"not a zip file")
    with pytest.raises(runner.TaskError) as e:
        runner.run(study, tmp_path / "out", fmu, workers=1, log=lambda *_: None)
    assert str(e.value) == "task v000-b000-s0000 failed: BadZipFile: File is not a zip file"
    assert not list((tmp_path / "out" / "tasks").glob("*.pkl"))
    err = capfd.readouterr().err
    assert "Compute Failed" not in err and "Traceback" not in err, err



def test_results_and_tables_are_as_readable_as_the_umask_allows(tmp_path):
    # mkstemp creates its files 0600; the staged writes give them the usual mode.
    old = os.umask(0o022)
    try:
        store.write(tmp_path, {"key": "v000-b000-s0000", "digest": "d"})
        staged = report.Staged()
        staged.write(tmp_path / "table.csv", "a\n")
        staged.commit()
    finally:
        os.umask(old)
    for p in (store.path(tmp_path, "v000-b000-s0000"), tmp_path / "table.csv"):
        assert stat.S_IMODE(p.stat().st_mode) == 0o644, p


def test_the_command_installs_the_interrupt_handling(tmp_path, monkeypatch, capsys):
    # Run as the command (no argv), SIGINT and SIGTERM raise the interrupt that every
    # phase turns into one line and its clean-up (tests/python/test_interrupts.py; a
    # SIGTERM during a real study: test_study_run.py). A caller of main(argv) keeps
    # its own handlers.
    import signal

    from pycli import interrupts

    previous = {s: signal.getsignal(s) for s in interrupts.SIGNALS}
    try:
        assert cli.main([str(tmp_path / "missing.toml")]) == 2
        assert {s: signal.getsignal(s) for s in interrupts.SIGNALS} == previous
        monkeypatch.setattr(sys, "argv", ["study", str(tmp_path / "missing.toml")])
        assert cli.main() == 2
        # (A signal this process inherited as ignored, as a background job's SIGINT,
        # stays ignored.)
        for s in interrupts.SIGNALS:
            expected = signal.SIG_IGN if previous[s] is signal.SIG_IGN else interrupts._handler
            assert signal.getsignal(s) is expected, s
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    assert capsys.readouterr().err.startswith("study: ")
