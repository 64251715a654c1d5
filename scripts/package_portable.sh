#!/usr/bin/env bash
# Every FMU of the project (PlanetaryGear and the companions Wind, Rotor, Generator,
# Controller) built for glibc 2.17 and later, into target/fmu-portable. The binaries
# that `cargo build` makes need the glibc of the machine that built them (2.34 on
# Debian 12), so they do not load on older Linux hosts of Dymola, Simulink or
# OMSimulator (RHEL 8: 2.28, Ubuntu 20.04: 2.31). This build links against glibc
# 2.17's symbols (RHEL 7 and later, the manylinux2014 baseline) with cargo-zigbuild,
# which uses zig as the linker; the code is compiled by the same rustc with the same
# settings, so on this machine the FMUs give the same results bit for bit (checked by
# tests/python/test_portable.py when PORTABLE=1; an older host's libm may round pow,
# exp and log differently). Fails, packaging nothing, if any binary needs a newer
# glibc symbol.
#   bash scripts/package_portable.sh
# The tools go into target/portable-tools on the first run (zig from PyPI, the
# `ziglang` package; cargo-zigbuild from crates.io), the build into
# target/portable, so the native build stays as it is.
set -euo pipefail
cd "$(dirname "$0")/.."
tools=target/portable-tools
if [ ! -x "$tools/venv/bin/python-zig" ]; then
    echo "package_portable: installing zig (PyPI package ziglang) into $tools/venv"
    python3 -m venv "$tools/venv"
    "$tools/venv/bin/pip" install -q --disable-pip-version-check ziglang==0.17.1
fi
if [ ! -x "$tools/bin/cargo-zigbuild" ]; then
    echo "package_portable: installing cargo-zigbuild into $tools"
    cargo install --quiet --locked --root "$tools" cargo-zigbuild --version 0.25.0
fi
export PATH="$PWD/$tools/bin:$PWD/$tools/venv/bin:$PATH"
export CARGO_TARGET_DIR=target/portable
triple=x86_64-unknown-linux-gnu
glibc=2.17
cargo zigbuild --release --quiet --target "$triple.$glibc" --lib --bins
cargo zigbuild --release --quiet --target "$triple.$glibc" -p companion-wind \
    -p companion-rotor -p companion-generator -p companion-controller
release="$CARGO_TARGET_DIR/$triple/release"
# Checked before anything is packaged: a binary that needs a newer glibc leaves
# target/fmu-portable as it was.
status=0
for library in "$release"/lib*.so; do
    newest="$(objdump -T "$library" | grep -o 'GLIBC_[0-9.]*' | sed 's/GLIBC_//' | sort -V | tail -1)"
    if [ "$(printf '%s\n%s\n' "$newest" "$glibc" | sort -V | tail -1)" != "$glibc" ]; then
        echo "package_portable: $library needs glibc $newest, above $glibc" >&2
        status=1
    else
        echo "package_portable: $(basename "$library") needs glibc $newest at most"
    fi
done
if [ "$status" -ne 0 ]; then
    echo "package_portable: nothing packaged" >&2
    exit "$status"
fi
out=target/fmu-portable
"$release/planetary-gear" fmu --out "$out"
for tool in wind-fmu rotor-fmu generator-fmu controller-fmu; do
    "$release/$tool" "$out"
done
