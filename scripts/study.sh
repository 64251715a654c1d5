#!/usr/bin/env bash
# A design-load study over the wind climate (docs/STUDY.md), from a fresh clone:
# sets up the Python environment, builds the FMU, then runs the study command.
#   bash scripts/study.sh examples/study.toml [--workers N] [--scheduler ADDRESS] [--out DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
(cd "$root" && bash scripts/setup.sh --study && cargo build --release --lib --bins &&
    cargo run --release --quiet -- fmu >/dev/null)
PYTHONPATH="$root${PYTHONPATH:+:$PYTHONPATH}" exec "$root/.venv/bin/python" -m study "$@"
