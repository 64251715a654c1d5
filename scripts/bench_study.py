"""Benchmark of the design-load study (docs/STUDY.md): a study of 12 wind bins ×
2 seeds × 600 s (bins of 11/6 m/s from cut-in 3 to cut-out 25 m/s) with 1 and with
2 local workers. Reports wall time, parallel efficiency, wall time per simulated
second, peak memory (resident set of the study command and its workers, sampled
every 0.1 s), the bytes of one task result, and the scheduler's throughput on
empty tasks (what bounds a cluster of many workers). Checks that the two runs
wrote identical tables.

    .venv/bin/python scripts/bench_study.py [--bins 12] [--seeds 2] [--duration 600]
"""

import argparse
import logging
import pickle
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import psutil

ROOT = Path(__file__).resolve().parents[1]
TABLES = ("runs.csv", "ldd.csv", "rainflow.csv", "del.csv", "load_sharing.csv")


def study_text(bins, seeds, duration):
    return (f'name = "bench"\n[wind]\nv_min = 3.0\nv_max = 25.0\nbin_width = {22.0 / bins!r}\n'
            f'seeds = {seeds}\n[run]\nduration = {duration!r}\n')


def run(study, out, workers):
    began = time.perf_counter()
    process = subprocess.Popen([sys.executable, "-m", "study", str(study), "--out", str(out),
                                "--workers", str(workers)], cwd=ROOT,
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    parent = psutil.Process(process.pid)
    peak_total = peak_worker = 0
    while process.poll() is None:
        try:
            tree = [parent] + parent.children(recursive=True)
            rss = []
            for p in tree:
                try:
                    rss.append(p.memory_info().rss)
                except psutil.Error:
                    pass
            peak_total = max(peak_total, sum(rss))
            peak_worker = max([peak_worker] + rss[1:])
        except psutil.Error:
            pass
        time.sleep(0.1)
    wall = time.perf_counter() - began
    if process.returncode != 0:
        raise SystemExit(process.stderr.read().decode())
    return wall, peak_total, peak_worker


def scheduler_throughput(n=2000):
    from dask.distributed import Client, LocalCluster
    # Closing the cluster right after the burst makes workers log lost heartbeats.
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None, silence_logs=logging.CRITICAL) as cluster, \
            Client(cluster) as client:
        client.submit(int, 0).result()
        began = time.perf_counter()
        futures = client.map(int, range(n), pure=False)
        client.gather(futures)
        return n / (time.perf_counter() - began)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bins", type=int, default=12)
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--duration", type=float, default=600.0)
    args = parser.parse_args()
    directory = Path(tempfile.mkdtemp(prefix="bench-study-"))
    study = directory / "bench.toml"
    study.write_text(study_text(args.bins, args.seeds, args.duration))
    tasks = args.bins * args.seeds
    simulated = tasks * args.duration
    print(f"study: {args.bins} bins × {args.seeds} seeds × {args.duration:g} s = {tasks} "
          f"tasks, {simulated:g} s simulated")
    walls = {}
    for workers in (1, 2):
        out = directory / f"out{workers}"
        wall, peak_total, peak_worker = run(study, out, workers)
        walls[workers] = wall
        results = [pickle.loads(p.read_bytes()) for p in sorted((out / "tasks").glob("v*.pkl"))]
        task_wall = sum(r["wall_total"] for r in results)
        sim_wall = sum(r["wall_simulate"] for r in results)
        size = sum(p.stat().st_size for p in (out / "tasks").glob("v*.pkl")) / len(results)
        print(f"{workers} worker(s): wall {wall:.1f} s; per simulated second {wall / simulated * 1e3:.2f} ms "
              f"wall, {task_wall / simulated * 1e3:.2f} ms of task time ({sim_wall / simulated * 1e3:.2f} ms "
              f"in the FMU run); peak memory {peak_total / 2**20:.0f} MiB in all, "
              f"{peak_worker / 2**20:.0f} MiB per process; result {size / 1e3:.0f} kB per task")
    print(f"parallel efficiency with 2 workers: {walls[1] / (2 * walls[2]):.2f}")
    same = all((directory / "out1" / t).read_bytes() == (directory / "out2" / t).read_bytes()
               for t in TABLES)
    print(f"tables of 1 and 2 workers identical: {same}")
    print(f"scheduler throughput on empty tasks: {scheduler_throughput():.0f} tasks/s")


if __name__ == "__main__":
    main()
