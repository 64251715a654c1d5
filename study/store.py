"""Per-task result files: ``<out>/tasks/<key>.pkl`` (a pickled dict of numpy
arrays), written atomically (a temporary file renamed into place) as each task
finishes, so a killed study leaves only complete files. A file counts as finished
when it holds the study's digest (``Study.digest``: the description and the FMU
build).

One output folder holds the results of one digest: a study whose ``<out>/tasks``
holds results of another digest is refused (``check_digest``) before anything is
written, so a new run never overwrites, one task at a time, the results of an
earlier study; the user deletes that folder or gives another ``--out``.

Wall times are kept in the files (for the benchmark) but never enter the tables.
"""

import os
import pickle
import tempfile
from pathlib import Path


# Prefixes of the temporary files of the tables and plots being written, and of the
# earlier ones while they are replaced (``report.Staged``; a killed study's earlier
# tables are kept, its new ones removed by ``remove_partial``).
STAGED_PREFIX = ".tmp-study-"
ASIDE_PREFIX = ".old-study-"


class ForeignResults(Exception):
    """The output folder holds task results of another study digest."""


class Busy(Exception):
    """Another study command is running in the output folder."""


LOCK = ".study.lock"


def lock(out):
    """Creates ``out`` if missing and takes the exclusive lock of its file
    ``.study.lock`` (``flock``: released when the returned descriptor is closed or
    the process ends, however it ends). ``Busy`` if another study command holds it:
    two commands in one folder would remove each other's temporary files and
    replace each other's tables. The lock is taken on the file that is there once
    it is held (a command that removed its own lock file, ``unlock``, may have
    left an opened one behind: that is taken again)."""
    import fcntl

    Path(out).mkdir(parents=True, exist_ok=True)
    path = Path(out) / LOCK
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, file_mode())
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            held, there = os.fstat(fd), os.stat(path)
        except BlockingIOError:
            os.close(fd)
            raise Busy(f"{out} is in use by another study command (it holds {path}); "
                       f"wait for it to end or give another --out") from None
        except FileNotFoundError:  # removed between the lock and the check
            os.close(fd)
            continue
        except BaseException:
            os.close(fd)
            raise
        if (held.st_dev, held.st_ino) == (there.st_dev, there.st_ino):
            return fd
        os.close(fd)


def unlock(out, fd, remove):
    """Releases the lock ``lock`` returned, and first removes the lock file if
    ``remove`` (a command refused under the lock, which created the file, leaves
    the folder as it found it)."""
    try:
        if remove:
            (Path(out) / LOCK).unlink(missing_ok=True)
    finally:
        os.close(fd)


def task_dir(out):
    return Path(out) / "tasks"


def path(out, key):
    return task_dir(out) / f"{key}.pkl"


def file_mode():
    """The mode of a new file under the process's umask (``0o666 & ~umask``), which
    the temporary files of the atomic writes get instead of ``mkstemp``'s 0600, so
    that the results are as readable as any file the user writes."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def write(out, result):
    directory = task_dir(out)
    directory.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=".tmp-", suffix=".pkl")
    try:
        os.fchmod(fd, file_mode())
        with os.fdopen(fd, "wb") as f:
            pickle.dump(result, f, protocol=pickle.HIGHEST_PROTOCOL)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path(out, result["key"]))
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def read(out, key):
    with open(path(out, key), "rb") as f:
        return pickle.load(f)


def _digest_of(p):
    """The digest a result file holds, or None if it cannot be read as a result."""
    try:
        with open(p, "rb") as f:
            result = pickle.load(f)
        return result.get("digest") if isinstance(result, dict) else None
    except Exception:  # a damaged file: pickle raises many kinds
        return None


def digests(out, limit=None):
    """{key: digest} of every result file in ``<out>/tasks`` (None: unreadable), or
    of the first ``limit`` of them in key order."""
    directory = task_dir(out)
    if not directory.is_dir():
        return {}
    files = [p for p in sorted(directory.glob("*.pkl")) if not p.name.startswith(".tmp-")]
    return {p.stem: _digest_of(p) for p in files[:limit]}


def check_digest(out, digest, found=None):
    """Refuses (``ForeignResults``) an output folder whose results were written for
    another digest; ``found`` is ``digests(out)`` if already read."""
    found = digests(out) if found is None else found
    other = sorted({d for d in found.values() if d is not None and d != digest})
    if other:
        n = sum(1 for d in found.values() if d in other)
        raise ForeignResults(
            f"{task_dir(out)} holds {n} task result(s) of another study description or "
            f"FMU build (digest {', '.join(other)}; this study's is {digest}); they are "
            f"kept: give another --out, or delete {task_dir(out)} to recompute there")


def finished(out, key, digest):
    """Whether the task's result is on disk for this study description and FMU."""
    p = path(out, key)
    return p.is_file() and _digest_of(p) == digest


def size(out, key):
    return path(out, key).stat().st_size


def remove_partial(out):
    """Removes the temporary files a killed study left, of task results and of the
    tables and plots being written (never a finished result)."""
    for directory, pattern in ((task_dir(out), ".tmp-*.pkl"), (Path(out), f"{STAGED_PREFIX}*")):
        if directory.is_dir():
            for tmp in directory.glob(pattern):
                tmp.unlink()
