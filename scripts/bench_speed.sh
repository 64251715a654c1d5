#!/usr/bin/env bash
# The speed benchmark (benches/speed.rs) against the implementation before the speed
# work as its baseline, in the same process: builds the baseline FMU once from the
# commit BASELINE (default 24fb666, the last commit before it) into
# target/baseline/PlanetaryGear-BASELINE.fmu, then runs `cargo bench --bench speed`
# with SPEED_BASELINE_FMU pointing at it. SPEED_BASELINE_FAST=1 times the baseline
# at the fast settings too (for a baseline that has them, e.g. an earlier commit of
# the speed work given as BASELINE).
#   bash scripts/bench_speed.sh [SPEED_RUNS]
#   BASELINE=<commit> SPEED_BASELINE_FAST=1 bash scripts/bench_speed.sh [SPEED_RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
# The benchmark needs the test tools (libclang for the `fmi` crate's bindings).
bash scripts/setup.sh --test
baseline="${BASELINE:-24fb666}"
fmu="$PWD/target/baseline/PlanetaryGear-$baseline.fmu"
if [ ! -f "$fmu" ]; then
    # The baseline is built in a temporary folder outside this checkout: inside it,
    # cargo would take the baseline's manifest for a member of this workspace.
    # (Removed again whether the build succeeds or fails.)
    tmp="$(mktemp -d)"
    src="$tmp/src-$baseline"
    trap 'git worktree remove --force "$src" 2>/dev/null; rm -rf "$tmp"' EXIT
    mkdir -p "$(dirname "$fmu")"
    git worktree add --detach --force "$src" "$baseline" >/dev/null
    (cd "$src" && cargo build --release --quiet --lib --bins && cargo run --release --quiet -- fmu >/dev/null)
    cp "$src/target/fmu/PlanetaryGear.fmu" "$fmu.tmp" && mv "$fmu.tmp" "$fmu"
fi
# The benchmark packages this checkout's FMU from its shared library: build it first.
cargo build --release --quiet --lib --bins
SPEED_BASELINE_FMU="$fmu" SPEED_RUNS="${1:-5}" cargo bench --bench speed
