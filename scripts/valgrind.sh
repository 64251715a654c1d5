#!/usr/bin/env bash
# valgrind (memcheck) run of the call-sequence fuzzer (tests/fmi_fuzz/) against the
# packaged FMU binary: SEQUENCES sequences (default 2000), step budgets capped at
# 1000 so that the run takes minutes (valgrind is ~50x slower). Any invalid read or
# write, use of uninitialised memory or definite leak fails the run.
#   bash scripts/valgrind.sh [SEQUENCES]
set -euo pipefail
cd "$(dirname "$0")/.."
sequences="${1:-2000}"
command -v valgrind >/dev/null || { echo "valgrind: apt-get install -y valgrind" >&2; exit 1; }
binary="$(cargo test --release --test fmi_fuzz --no-run 2>&1 |
    sed -n 's/.*Executable tests\/fmi_fuzz\/main.rs (\(.*\))/\1/p')"
FMI_FUZZ_SEQUENCES="$sequences" FMI_FUZZ_MAX_BUDGET=1000 FMI_FUZZ_WATCHDOG=600 \
    valgrind --error-exitcode=9 --leak-check=full --errors-for-leak-kinds=definite \
    "$binary" --ignored long_run --nocapture --test-threads=1
