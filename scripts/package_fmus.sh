#!/usr/bin/env bash
# Builds and packages every FMU of the project into target/fmu (the cargo target
# directory, CARGO_TARGET_DIR if set, as the Python tests read it): PlanetaryGear (with
# its OSP metadata), Wind, Rotor, Generator and Controller, and the operating-point
# tool of the drivetrain system. Each cdylib is built by `cargo build -p` (a
# `cargo run` of a packaging tool alone would build its library as an rlib only).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --lib --bins
cargo build --release --quiet -p companion-wind -p companion-rotor -p companion-generator \
    -p companion-controller -p turbine-steady
release="${CARGO_TARGET_DIR:-target}/release"
"$release/planetary-gear" fmu
for tool in wind-fmu rotor-fmu generator-fmu controller-fmu; do
    "$release/$tool"
done
