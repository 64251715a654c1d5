#!/usr/bin/env bash
# The closed-loop drivetrain under OSP libcosim: builds and packages the five FMUs
# (PlanetaryGear, Wind, Rotor, Generator, Controller) into target/fmu, then runs
# `python -m drivetrain` (default: 600 s of IEC Kaimal turbulence about 12 m/s at a
# 1 ms communication step), which writes out/drivetrain/drivetrain.csv and
# drivetrain.png. Arguments go to `python -m drivetrain` (`--help` lists them).
# Works on a fresh clone: sets up .venv (libcosimpy, fmpy, matplotlib) itself.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --study
bash scripts/package_fmus.sh
.venv/bin/python -m drivetrain "$@"
