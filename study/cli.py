"""The study command:

    python -m study STUDY.toml [--out DIR] [--workers N] [--scheduler ADDRESS]
                               [--fmu PATH]

Computes the unfinished tasks (``study.runner``), then aggregates every task
result into the tables and plots (``study.report``). ``--out`` defaults to
``out/study/<name>``; ``--fmu`` to ``target/fmu/PlanetaryGear.fmu``. Existing
tables are replaced only by complete new ones (atomic writes); a refused study
description changes nothing. Every error (a refused description, an ``--out``
holding another study's results, a failed task, an unreachable scheduler, a disk
error, a refused ``--workers``) is one ``study: …`` line on standard error and exit status 2 (refused
before running) or 1 (failed while running or writing); an interrupt (Ctrl-C) is
one such line, the finished task results kept (SIGTERM too), and then the process ends by
that signal (``pycli.interrupts``; ``main`` itself returns 130). The tables and
plots are replaced all together, after every one of them is complete: a failure or
an interrupt while they are written leaves the earlier ones as they were.

One study command at a time writes into an output folder: it holds the lock of
``<out>/.study.lock`` (an empty file, which stays) while it runs and writes, and a
second command in the same folder is refused (exit status 2). A folder whose first
task result is another study's is refused before the lock file is created (one whose
later results are, under the lock, and the lock file it created is removed again).

Before anything runs, every parameter is checked against the FMU's declared range
and every variant's parameters are initialised once in the FMU (a combination the
FMU refuses is reported with its message), and the wind bins must lie within each
variant's [v_cut_in, v_cut_out].

``--workers`` sizes the embedded local cluster: an integer from 1 to
``MAX_WORKERS_PER_CPU`` (4) times the CPU count (more worker processes than that
only compete for the cores and each holds a run's series in memory). It is refused
together with ``--scheduler``, whose cluster has the workers it has.
"""

import argparse
import os
import sys
from pathlib import Path

from pycli import interrupts
from study import config, fmu_run, report, runner, store

ROOT = Path(__file__).resolve().parents[1]
MAX_WORKERS_PER_CPU = 4
OWN = (config.StudyError, store.ForeignResults, store.Busy, runner.TaskError)  # own messages


def _message(e):
    """An exception as one line: its message, with its type unless it is one of ours
    or an OSError (whose message names the errno and the file)."""
    text = " ".join(str(e).split()) or repr(e)
    return text if isinstance(e, OWN + (OSError,)) else f"{type(e).__name__}: {text}"


def main(argv=None):
    if argv is None:  # the command, not a caller of main
        interrupts.install()
    try:
        return _main(argv)
    except KeyboardInterrupt:  # before the run (the run and the report say more)
        print("study: interrupted before the run; no task result or table was written",
              file=sys.stderr)
        return 130


def _main(argv):
    parser = argparse.ArgumentParser(prog="study", description=__doc__.splitlines()[0])
    parser.add_argument("study", help="study description (TOML)")
    parser.add_argument("--out", help="output directory (default out/study/<name>)")
    parser.add_argument("--workers", type=int, default=None,
                        help=f"worker processes of the local cluster (default: CPU count; "
                             f"at most {MAX_WORKERS_PER_CPU} × the CPU count; not with "
                             f"--scheduler)")
    parser.add_argument("--scheduler", help="address of an existing Dask scheduler")
    parser.add_argument("--fmu", default=str(ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
                                             / "fmu" / "PlanetaryGear.fmu"),
                        help="the packaged FMU")
    args = parser.parse_args(argv)
    if args.workers is not None and args.scheduler is not None:
        print(f"study: invalid --workers = {args.workers} with --scheduler = "
              f"{args.scheduler}: allowed one of them (--workers sizes the local cluster, "
              f"the scheduler's cluster has its own workers)", file=sys.stderr)
        return 2
    cpus = os.cpu_count() or 1
    if args.workers is not None and not 1 <= args.workers <= MAX_WORKERS_PER_CPU * cpus:
        print(f"study: invalid --workers = {args.workers}: allowed integer in "
              f"[1, {MAX_WORKERS_PER_CPU * cpus}] ({MAX_WORKERS_PER_CPU} × the CPU count "
              f"{cpus})", file=sys.stderr)
        return 2
    try:
        study = config.load(args.study)
    except (OSError, config.StudyError) as e:
        print(f"study: {_message(e)}", file=sys.stderr)
        return 2
    if not Path(args.fmu).is_file():
        print(f"study: the FMU {args.fmu} is missing (build it with "
              "`cargo build --release && target/release/planetary-gear fmu`)",
              file=sys.stderr)
        return 2
    try:
        fmu_run.check_parameters(args.fmu, study)
        fmu_run.check_variants(args.fmu, study)
    except ValueError as e:  # a refused parameter or variant (names it)
        print(f"study: {' '.join(str(e).split())}", file=sys.stderr)
        return 2
    except Exception as e:  # not a readable FMU
        print(f"study: the FMU {args.fmu} cannot be read: {_message(e)}", file=sys.stderr)
        return 2
    out = Path(args.out or ROOT / "out" / "study" / study.name)
    if out.exists() and not out.is_dir():
        print(f"study: --out {out} is not a folder", file=sys.stderr)
        return 2
    where = f" (scheduler {args.scheduler})" if args.scheduler else ""
    try:
        # Before the lock, which creates <out>/.study.lock: a folder of another
        # study is refused untouched. Its first result decides here (reading them
        # all twice would double a large study's start); all are checked again
        # under the lock.
        store.check_digest(out, study.digest(config.fmu_sha256(args.fmu)),
                           store.digests(out, limit=1))
    except store.ForeignResults as e:
        print(f"study: {_message(e)}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"study: the FMU {args.fmu} cannot be read: {_message(e)}", file=sys.stderr)
        return 2
    fresh = not (out / store.LOCK).exists()
    try:
        held = store.lock(out)
    except store.Busy as e:
        print(f"study: {_message(e)}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"study: running the study into {out}{where} failed: {_message(e)}",
              file=sys.stderr)
        return 1
    code = None
    try:
        code = _run_and_report(args, study, out, where)
        return code
    finally:
        # Refused under the lock (2: a later task result of another study): the
        # lock file this command created goes too.
        store.unlock(out, held, remove=fresh and code == 2)


def _run_and_report(args, study, out, where):
    try:
        _, _, digest = runner.run(study, out, args.fmu, workers=args.workers,
                                  scheduler=args.scheduler)
    except store.ForeignResults as e:
        print(f"study: {_message(e)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"study: interrupted; the finished tasks are kept in {out}, the same "
              f"command resumes", file=sys.stderr)
        return 130
    except Exception as e:
        print(f"study: running the study into {out}{where} failed: {_message(e)}",
              file=sys.stderr)
        return 1
    try:
        report.write(study, out, digest)
    except report.InterruptedAfterCommit:
        print(f"study: interrupted; the new tables and plots are in place in {out} (delete "
              f"any {store.ASIDE_PREFIX}* file left there)", file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        print(f"study: interrupted while writing the tables and plots; the earlier ones "
              f"in {out} are as they were, the task results are kept, the same command "
              f"writes them", file=sys.stderr)
        return 130
    except report.Stranded as e:
        print(f"study: writing the tables and plots into {out} failed: {_message(e)}",
              file=sys.stderr)
        return 1
    except Exception as e:
        print(f"study: writing the tables and plots into {out} failed: {_message(e)} (the "
              f"earlier ones are as they were)", file=sys.stderr)
        return 1
    print(f"study: tables and plots in {out}")
    return 0
