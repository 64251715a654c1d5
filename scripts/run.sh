#!/usr/bin/env bash
# Builds the FMU and runs its default experiment (120 s of Weibull wind, seed 1)
# through the FMU's C interface; writes CSV and PNG to out/ and prints a summary.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo run --release -- "$@"
