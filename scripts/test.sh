#!/usr/bin/env bash
# The whole test suite: Rust unit and integration tests of the workspace (the FMU and
# the crate fmi2-export), then the FMU checked by real FMI hosts (fmpy, libcosimpy)
# in Python.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --test
cargo test --release --workspace
cargo run --release --quiet -- fmu
# The Wind FMU: its cdylib and its packaging tool (a `cargo run` of the tool alone
# would build the library as an rlib only).
cargo build --release --quiet -p companion-wind
target/release/wind-fmu
# The Controller FMU, likewise.
cargo build --release --quiet -p companion-controller
target/release/controller-fmu
# The Rotor and Generator FMUs, likewise.
cargo build --release --quiet -p companion-rotor -p companion-generator
target/release/rotor-fmu
target/release/generator-fmu
# -s: the tests print the wall time of the default experiment in fmpy.
.venv/bin/python -m pytest -q -s tests/python
