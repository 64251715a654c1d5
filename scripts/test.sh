#!/usr/bin/env bash
# The whole test suite: Rust unit and integration tests of the workspace (the FMU,
# the crate fmi2-export and the companion FMUs), then the FMUs checked by real FMI
# hosts (fmpy, libcosimpy) in Python, the closed-loop drivetrain system included.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --test
cargo test --release --workspace
# Every FMU (PlanetaryGear, Wind, Rotor, Generator, Controller) into target/fmu and
# the drivetrain system's operating-point tool.
bash scripts/package_fmus.sh
# -s: the tests print the wall time of the default experiment in fmpy and the
# drivetrain system's figures (steady-wind deviations, energy balance, convergence).
.venv/bin/python -m pytest -q -s tests/python
