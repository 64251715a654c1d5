#!/usr/bin/env bash
# The gear model's right-hand side against the implementation before the speed work
# (BASELINE, default 24fb666), in one process: builds the loops of
# benches/shared/rhs_loops.rs against each version into a shared library (the
# baseline's once, into target/baseline/; this checkout's each time), then
# scripts/bench_rhs.py loads both and times them in turn.
#   bash scripts/bench_rhs.sh [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
baseline="${BASELINE:-24fb666}"
rounds="${1:-7}"
target="$PWD/target/rhs-bench"
tmp="$(mktemp -d)"
trap 'git worktree remove --force "$tmp/src-$baseline" 2>/dev/null; rm -rf "$tmp"' EXIT

# build CRATE OUT: the loops against the crate at CRATE (with its lock file) as OUT.
build() {
    local crate="$1" out="$2" dir
    dir="$(mktemp -d -p "$tmp")"
    mkdir -p "$dir/src"
    cp benches/shared/rhs_loops.rs "$dir/src/lib.rs"
    cp "$crate/Cargo.lock" "$dir/Cargo.lock"
    cat > "$dir/Cargo.toml" <<TOML
[package]
name = "rhs-bench"
version = "0.0.0"
edition = "2021"
publish = false

[lib]
crate-type = ["cdylib"]

[dependencies]
planetary-gear = { path = "$crate" }

# As the project builds its library (one codegen unit).
[profile.release.package.planetary-gear]
codegen-units = 1

[workspace]
TOML
    CARGO_TARGET_DIR="$target" cargo build --release --quiet --manifest-path "$dir/Cargo.toml"
    mkdir -p "$(dirname "$out")"
    cp "$target/release/librhs_bench.so" "$out.tmp" && mv "$out.tmp" "$out"
}

base_lib="$PWD/target/baseline/rhs-bench-$baseline.so"
if [ ! -f "$base_lib" ]; then
    # Outside this checkout, where cargo would take it for a workspace member.
    git worktree add --quiet --detach --force "$tmp/src-$baseline" "$baseline"
    build "$tmp/src-$baseline" "$base_lib"
fi
current_lib="$target/rhs-bench-current.so"
build "$PWD" "$current_lib"
python3 scripts/bench_rhs.py "$base_lib" "$current_lib" "$rounds"
