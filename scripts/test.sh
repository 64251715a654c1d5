#!/usr/bin/env bash
# The whole test suite: Rust unit and integration tests, then the FMU checked by real
# FMI hosts (fmpy, libcosimpy) in Python.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --test
cargo test --release
cargo run --release --quiet -- fmu
.venv/bin/python -m pytest -q tests/python
