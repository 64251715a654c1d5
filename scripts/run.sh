#!/usr/bin/env bash
# Builds the FMU and runs its default experiment (120 s of Weibull wind, seed 1)
# through the FMU's C interface; writes CSV and PNG to out/ and prints a summary.
# Works as the first command on a fresh clone: `cargo build --release` builds the
# FMU's shared library (the cdylib) together with the command line, which
# `cargo run` alone would not.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo build --release --lib --bins
cargo run --release -- "$@"
