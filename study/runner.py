"""Runs a study's tasks on Dask and writes each result as it finishes.

One Dask task per (variant, bin, seed), submitted under the key
``<study digest>-<task key>``. The client is a ``LocalCluster`` (worker processes,
one thread each; embedded, nothing to start) unless a scheduler address is given,
in which case the existing cluster is used as it is: the ``study`` package (with
the ``pycli`` package it imports) is uploaded to its workers and the FMU travels as bytes (scattered once to every
worker), so the workers need neither this repository nor a shared file system.

Results come back to the client, which writes each one atomically
(``study.store``) the moment it completes, and prints the progress. Tasks whose
result is already on disk for the same digest (study description and FMU file,
``Study.digest``) are not submitted again: a killed study resumes where it
stopped. An output folder holding results of another digest is refused before
anything runs (``store.check_digest``). A worker that dies is replaced by its
nanny and the scheduler reruns its task (tasks are pure functions of their
inputs, so a rerun gives the same bits); a task that fails (twice retried) stops
the study with a ``TaskError`` naming it, the results written so far kept.
"""

import hashlib
import os
import sys
import tempfile
import time
import zipfile
from pathlib import Path

from study import config, store, task


class TaskError(RuntimeError):
    """A task of the study failed."""


def _upload_package(client):
    """Uploads the ``study`` package and the ``pycli`` package it imports."""
    root = Path(__file__).resolve().parent.parent
    # (The client sends the archive's bytes: the folder can go when it returns.)
    with tempfile.TemporaryDirectory(prefix="study-upload-") as directory:
        archive = os.path.join(directory, "study.zip")
        with zipfile.ZipFile(archive, "w") as z:
            for package in ("study", "pycli"):
                for source in sorted((root / package).glob("*.py")):
                    z.write(source, f"{package}/{source.name}")
        client.upload_file(archive)


def run(study, out, fmu_path, workers=None, scheduler=None, log=print):
    """Computes every unfinished task of ``study`` into ``out``; returns the number
    of tasks computed now, the number found finished and the study's digest."""
    from dask.distributed import Client, LocalCluster, as_completed

    from study import quiet

    all_tasks = task.tasks(study)
    fmu_sha = config.fmu_sha256(fmu_path)
    digest = study.digest(fmu_sha)
    store.remove_partial(out)
    found = store.digests(out)
    store.check_digest(out, digest, found)
    todo = [t for t in all_tasks if found.get(t[0]) != digest]
    done_before = len(all_tasks) - len(todo)
    log(f"study {study.name}: {len(all_tasks)} tasks, {done_before} already finished, "
        f"{len(todo)} to compute (digest {digest})")
    if not todo:
        return 0, done_before, digest
    store.task_dir(out).mkdir(parents=True, exist_ok=True)  # a bad --out fails here
    fmu_bytes = Path(fmu_path).read_bytes()
    if hashlib.sha256(fmu_bytes).hexdigest() != fmu_sha:
        raise RuntimeError(f"the FMU {fmu_path} changed while the study started: "
                           f"run the study again")
    cluster = client = None
    try:
        if scheduler:
            client = Client(scheduler)
            _upload_package(client)
        else:
            cluster = LocalCluster(n_workers=workers or os.cpu_count(), threads_per_worker=1,
                                   processes=True, dashboard_address=None)
            client = Client(cluster)
            client.register_plugin(quiet.QuietTaskFailures())
        fmu = client.scatter(fmu_bytes, broadcast=True)
        futures = [client.submit(task.compute, t, study, fmu, key=f"{digest}-{t[0]}",
                                 pure=False, retries=2)
                   for t in todo]
        began = time.perf_counter()
        for n, future in enumerate(as_completed(futures), start=1):
            try:
                result = future.result()
            except Exception as e:
                name = future.key.removeprefix(f"{digest}-")
                raise TaskError(f"task {name} failed: {type(e).__name__}: {e}") from e
            if result.get("digest") != digest:  # the same bytes ran: cannot happen
                raise TaskError(f"task {result['key']} returned digest "
                                f"{result.get('digest')}, not the study's {digest}")
            store.write(out, result)
            log(f"[{done_before + n}/{len(all_tasks)}] {result['key']} "
                f"({result['wall_total']:.1f} s, elapsed {time.perf_counter() - began:.1f} s)")
            future.release()
        sys.stdout.flush()
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    return len(todo), done_before, digest
