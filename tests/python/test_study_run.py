"""The study command end to end on Dask, at test size (2 wind bins × 2 seeds × a
few seconds): tables and plots, bit-identical tables with 1 and 2 workers, a
worker process killed mid-study, a killed study resumed without recomputing what
had finished, and a study terminated by SIGTERM."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

ROOT = Path(__file__).resolve().parents[2]
TABLES = ("runs.csv", "ldd.csv", "rainflow.csv", "del.csv", "load_sharing.csv")
PLOTS = ("ldd.png", "rainflow_F_sp1.png", "rainflow_F_rp1.png", "del_vs_wind.png")

STUDY = """
name = "test"
[wind]
v_min = 8.0
v_max = 12.0
seeds = 2
[run]
duration = {duration}
[fmu.parameters]
e_pos2 = -20e-6
"""


def command(study, out, fmu_path, workers):
    return [sys.executable, "-m", "study", str(study), "--out", str(out), "--fmu", fmu_path,
            "--workers", str(workers)]


def write_study(tmp_path, duration):
    path = tmp_path / "study.toml"
    path.write_text(STUDY.format(duration=duration))
    return path


def run_study(study, out, fmu_path, workers):
    done = subprocess.run(command(study, out, fmu_path, workers), cwd=ROOT,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return done.stdout


def tables(out):
    return {name: (out / name).read_bytes() for name in TABLES}


@pytest.fixture(scope="module")
def reference(tmp_path_factory, fmu_path):
    """The test study on one worker."""
    tmp = tmp_path_factory.mktemp("one-worker")
    study = write_study(tmp, 3.0)
    out = tmp / "out"
    log = run_study(study, out, fmu_path, 1)
    assert "4 tasks, 0 already finished, 4 to compute" in log
    return study, out


def test_study_writes_tables_and_plots(reference):
    _, out = reference
    for name in TABLES + PLOTS:
        assert (out / name).stat().st_size > 0, name
    assert (out / "ldd.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    runs = (out / "runs.csv").read_text().splitlines()
    assert len(runs) == 1 + 4
    # Planet 2's pin behind: planets 1 and 3 carry more than planet 2.
    header = runs[0].split(",")
    row = dict(zip(header, runs[1].split(",")))
    assert float(row["F_sp1_mean [N]"]) > float(row["F_sp2_mean [N]"])
    sharing = (out / "load_sharing.csv").read_text().splitlines()
    life = dict(zip(sharing[0].split(","), sharing[-1].split(",")))
    assert life["wind_bin [m/s]"] == "lifetime" and float(life["K_gamma_sp_mean [1]"]) > 1.02


def test_two_workers_give_bit_identical_tables(reference, tmp_path, fmu_path):
    study, out = reference
    two = tmp_path / "two"
    run_study(study, two, fmu_path, 2)
    assert tables(two) == tables(out)


def worker_processes(parent):
    """The live Dask worker processes the study command spawned."""
    workers = []
    for p in psutil.Process(parent).children(recursive=True):
        try:
            line = " ".join(p.cmdline())
        except psutil.Error:  # exited meanwhile
            continue
        if "spawn_main" in line and "resource_tracker" not in line:
            workers.append(p)
    return workers


def wait_for(predicate, timeout=120.0, interval=0.05):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(interval)
    raise TimeoutError


def test_killed_worker_is_replaced_and_the_tables_are_unchanged(reference, tmp_path,
                                                                fmu_path):
    study, out = reference
    killed = tmp_path / "killed-worker"
    process = subprocess.Popen(command(study, killed, fmu_path, 2), cwd=ROOT,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Mid-study: one task has finished, the two workers are busy with the next. The
    # workers are looked up before (a lookup after the first result took long enough
    # on a fast machine for the whole study to end first), and the result is polled
    # every 10 ms, so the kill lands within about 10 ms of the first result.
    workers = wait_for(lambda: len(w := worker_processes(process.pid)) >= 2 and w)
    task_dir = killed / "tasks"
    wait_for(lambda: task_dir.is_dir() and len(list(task_dir.glob("v*.pkl"))) >= 1,
             interval=0.01)
    victim = workers[0]
    victim.send_signal(signal.SIGKILL)
    assert len(list(task_dir.glob("v*.pkl"))) < 4, "killed before the study ended"
    stdout, stderr = process.communicate(timeout=300)
    assert process.returncode == 0, stderr
    assert not victim.is_running() or victim.status() == psutil.STATUS_ZOMBIE
    assert tables(killed) == tables(out)


def test_killed_study_resumes_without_recomputing_finished_tasks(reference, tmp_path,
                                                                 fmu_path):
    study, out = reference
    resumed = tmp_path / "resumed"
    process = subprocess.Popen(command(study, resumed, fmu_path, 1), cwd=ROOT,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               start_new_session=True)
    task_dir = resumed / "tasks"
    wait_for(lambda: task_dir.is_dir() and len(list(task_dir.glob("v*.pkl"))) >= 1)
    os.killpg(process.pid, signal.SIGKILL)
    process.wait(timeout=60)
    finished = {p.name: p.stat().st_mtime_ns for p in task_dir.glob("v*.pkl")}
    assert 1 <= len(finished) < 4, finished
    log = run_study(study, resumed, fmu_path, 2)
    assert f"4 tasks, {len(finished)} already finished, {4 - len(finished)} to compute" in log
    for name, mtime in finished.items():
        assert (task_dir / name).stat().st_mtime_ns == mtime, f"{name} was recomputed"
    assert tables(resumed) == tables(out)
    # Nothing left to do: a third run computes nothing and writes the same tables.
    log = run_study(study, resumed, fmu_path, 1)
    assert "4 tasks, 4 already finished, 0 to compute" in log
    assert tables(resumed) == tables(out)


def test_a_terminated_study_keeps_its_finished_tasks_and_ends_by_sigterm(tmp_path,
                                                                         fmu_path):
    """SIGTERM to the study command mid-study: one line, the finished task results
    kept and no partial file, no worker left running, and the process ended by
    SIGTERM once it has cleaned up (so a shell loop around it stops)."""
    study = write_study(tmp_path, 100.0)  # tasks of a second or two each
    out = tmp_path / "out"
    # SIGTERM's default action whatever this test inherited.
    process = subprocess.Popen(command(study, out, fmu_path, 1), cwd=ROOT,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               preexec_fn=lambda: signal.signal(signal.SIGTERM,
                                                                signal.SIG_DFL))
    workers = wait_for(lambda: worker_processes(process.pid))
    task_dir = out / "tasks"
    wait_for(lambda: task_dir.is_dir() and len(list(task_dir.glob("v*.pkl"))) >= 1,
             interval=0.01)
    process.terminate()
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == -signal.SIGTERM, stderr
    assert stderr.strip().splitlines()[-1] == (
        f"study: interrupted; the finished tasks are kept in {out}, the same command "
        f"resumes")
    finished = sorted(p.name for p in task_dir.iterdir())
    assert 1 <= len(finished) < 4 and all(n.startswith("v") for n in finished), finished
    assert not (out / "runs.csv").exists()
    wait_for(lambda: not any(w.is_running() and w.status() != psutil.STATUS_ZOMBIE
                             for w in workers), timeout=30)


def test_an_existing_cluster_is_used_unchanged(reference, tmp_path, fmu_path):
    """A scheduler and a worker started apart from the repository (another working
    directory, no PYTHONPATH): the study uploads its package and sends the FMU as
    bytes, and the tables are those of the local cluster."""
    study, out = reference
    bin_dir = Path(sys.executable).parent
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    scheduler_file = tmp_path / "scheduler.json"
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    processes = [subprocess.Popen([str(bin_dir / "dask"), "scheduler", "--host", "127.0.0.1",
                                   "--port", "0", "--no-dashboard",
                                   "--scheduler-file", str(scheduler_file)],
                                  cwd=elsewhere, env=env, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL, start_new_session=True)]
    try:
        wait_for(lambda: scheduler_file.is_file() and scheduler_file.stat().st_size > 0)
        import json
        address = json.loads(scheduler_file.read_text())["address"]
        processes.append(subprocess.Popen(
            [str(bin_dir / "dask"), "worker", address, "--nthreads", "1", "--no-dashboard"],
            cwd=elsewhere, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            start_new_session=True))
        remote = tmp_path / "remote"
        done = subprocess.run([sys.executable, "-m", "study", str(study), "--out", str(remote),
                               "--fmu", fmu_path, "--scheduler", address], cwd=ROOT,
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        assert tables(remote) == tables(out)
    finally:
        for p in processes:
            os.killpg(p.pid, signal.SIGTERM)
            p.wait(timeout=30)
