#!/usr/bin/env bash
# The libFuzzer targets of fuzz/ (cargo-fuzz on the nightly toolchain, built with
# AddressSanitizer, which is cargo-fuzz's default): deserialize_state (bytes into
# fmi2DeSerializeFMUstate) and parameter_set (arbitrary parameter and input sets,
# then initialisation and steps), each for SECONDS seconds (default 1800) on one
# core, starting from the committed seed corpus in fuzz/corpus/<target>/ (new
# inputs go to a scratch folder, so the committed corpus stays as it is).
#   bash scripts/libfuzzer.sh [SECONDS] [TARGET...]
# libFuzzer's own report (executions, coverage, crashes) is in fuzz/fuzz-0.log;
# a crashing input is written to fuzz/artifacts/<target>/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-1800}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(deserialize_state parameter_set)
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
cd fuzz
status=0
for target in "${targets[@]}"; do
    scratch="$(mktemp -d)"
    echo "libfuzzer: $target for $seconds s"
    cargo +nightly fuzz run -O "$target" "$scratch" "corpus/$target" -- \
        -jobs=1 -workers=1 -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 \
        -print_final_stats=1 || status=1
    cp fuzz-0.log "fuzz-$target.log"
    grep -E "^(stat::|Done|==|thread)" "fuzz-$target.log" || true
    rm -rf "$scratch"
done
exit "$status"
