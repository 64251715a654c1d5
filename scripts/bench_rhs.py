"""The gear model's right-hand side of two builds, timed in turn in one process.

Usage: python3 scripts/bench_rhs.py BASELINE.so CURRENT.so [ROUNDS]
(built by scripts/bench_rhs.sh). Each round calls both libraries' loops, in
alternating order; prints medians (with the spread) of the isolated and the chained
call and the current/baseline ratio, against the ratio of issue 11's target to
the baseline's figure when it was set (30 ns against 41 ns).
"""

import ctypes
import statistics
import sys

CALLS = 2_000_000
TARGET_RATIO = 30.0 / 41.0


def load(path):
    lib = ctypes.CDLL(path)
    for name in ("bench_rhs", "bench_rhs_chained"):
        getattr(lib, name).restype = ctypes.c_double
        getattr(lib, name).argtypes = [ctypes.c_uint64]
    return lib


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    libs = {"baseline": load(sys.argv[1]), "current": load(sys.argv[2])}
    rounds = int(sys.argv[3]) if len(sys.argv) == 4 else 7
    times = {(name, loop): [] for name in libs for loop in ("isolated", "chained")}
    for r in range(rounds):
        order = list(libs) if r % 2 == 0 else list(reversed(list(libs)))
        for name in order:
            times[(name, "isolated")].append(libs[name].bench_rhs(CALLS))
            times[(name, "chained")].append(libs[name].bench_rhs_chained(CALLS))
    for loop in ("isolated", "chained"):
        medians = {}
        for name in libs:
            v = times[(name, loop)]
            medians[name] = statistics.median(v)
            print(
                f"right-hand side, {loop:<8} {name:<8} median {medians[name]:7.2f} ns "
                f"(min {min(v):.2f}, max {max(v):.2f}, {rounds} rounds)"
            )
        ratio = medians["current"] / medians["baseline"]
        print(
            f"  {loop}: current/baseline {ratio:.3f} "
            f"(the target's 30 ns against the baseline's 41 ns: {TARGET_RATIO:.3f})"
        )


if __name__ == "__main__":
    main()
