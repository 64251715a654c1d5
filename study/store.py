"""Per-task result files: ``<out>/tasks/<key>.pkl`` (a pickled dict of numpy arrays), written atomically (a
temporary file renamed into place) as each task finishes, so a killed study
leaves only complete files. A file counts as finished when it holds the study's
digest; a result of another study description is recomputed.

Wall times are kept in the files (for the benchmark) but never enter the tables.
"""

import os
import pickle
import tempfile
from pathlib import Path


def task_dir(out):
    return Path(out) / "tasks"


def path(out, key):
    return task_dir(out) / f"{key}.pkl"


def write(out, result):
    directory = task_dir(out)
    directory.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=".tmp-", suffix=".pkl")
    try:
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


def finished(out, key, digest):
    """Whether the task's result is on disk for this study description."""
    p = path(out, key)
    if not p.is_file():
        return False
    try:
        return read(out, key).get("digest") == digest
    except (OSError, EOFError, pickle.UnpicklingError):
        return False


def size(out, key):
    return path(out, key).stat().st_size


def remove_partial(out):
    """Removes the temporary files a killed study left (never a finished result)."""
    directory = task_dir(out)
    if directory.is_dir():
        for tmp in directory.glob(".tmp-*.pkl"):
            tmp.unlink()
