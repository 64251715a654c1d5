#!/usr/bin/env bash
# AddressSanitizer run of the call-sequence fuzzer (tests/fmi_fuzz/): builds the FMU
# library and the fuzzer with -Zsanitizer=address (nightly toolchain) in
# target/asan and runs SEQUENCES sequences (default 20000) against the instrumented
# library. ASan reports any out-of-bounds access, use after free or leak and makes
# the run fail; the fuzzer's own invariants are checked as in the normal suite.
#   bash scripts/asan.sh [SEQUENCES]
set -euo pipefail
cd "$(dirname "$0")/.."
sequences="${1:-20000}"
triple="$(rustc -vV | sed -n 's/^host: //p')"
# -rdynamic: the test executable carries the ASan runtime and must export it to the
# instrumented library it loads with dlopen (else: undefined symbol __asan_…).
export RUSTFLAGS="-Zsanitizer=address -Clink-arg=-rdynamic"
export CARGO_TARGET_DIR=target/asan
cargo +nightly build --release --lib --target "$triple"
library="$PWD/target/asan/$triple/release/libplanetary_gear.so"
# A call outside a bounded budget runs ~3x slower under ASan: a longer watchdog.
FMI_FUZZ_LIBRARY="$library" FMI_FUZZ_SEQUENCES="$sequences" FMI_FUZZ_WATCHDOG=60 \
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
    cargo +nightly test --release --target "$triple" --test fmi_fuzz -- \
    --ignored long_run --nocapture
