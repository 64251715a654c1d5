"""The study command:

    python -m study STUDY.toml [--out DIR] [--workers N] [--scheduler ADDRESS]
                               [--fmu PATH]

Computes the unfinished tasks (``study.runner``), then aggregates every task
result into the tables and plots (``study.report``). ``--out`` defaults to
``out/study/<name>``; ``--fmu`` to ``target/fmu/PlanetaryGear.fmu``. Existing
tables are replaced only by complete new ones (atomic writes); a refused study
description changes nothing.
"""

import argparse
import os
import sys
from pathlib import Path

from study import config, fmu_run, report, runner

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None):
    parser = argparse.ArgumentParser(prog="study", description=__doc__.splitlines()[0])
    parser.add_argument("study", help="study description (TOML)")
    parser.add_argument("--out", help="output directory (default out/study/<name>)")
    parser.add_argument("--workers", type=int, default=None,
                        help="worker processes of the local cluster (default: CPU count)")
    parser.add_argument("--scheduler", help="address of an existing Dask scheduler")
    parser.add_argument("--fmu", default=str(ROOT / os.environ.get("CARGO_TARGET_DIR", "target")
                                             / "fmu" / "PlanetaryGear.fmu"),
                        help="the packaged FMU")
    args = parser.parse_args(argv)
    try:
        study = config.load(args.study)
    except (OSError, config.StudyError) as e:
        print(f"study: {e}", file=sys.stderr)
        return 2
    if args.workers is not None and args.workers < 1:
        print(f"study: invalid --workers = {args.workers}: allowed integer >= 1",
              file=sys.stderr)
        return 2
    if not Path(args.fmu).is_file():
        print(f"study: the FMU {args.fmu} is missing (build it with "
              "`cargo build --release && target/release/planetary-gear fmu`)",
              file=sys.stderr)
        return 2
    try:
        fmu_run.check_parameters(args.fmu, study)
    except ValueError as e:
        print(f"study: {e}", file=sys.stderr)
        return 2
    out = Path(args.out or ROOT / "out" / "study" / study.name)
    runner.run(study, out, args.fmu, workers=args.workers, scheduler=args.scheduler)
    report.write(study, out)
    print(f"study: tables and plots in {out}")
    return 0
