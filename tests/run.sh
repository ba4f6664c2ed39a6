#!/usr/bin/env bash
# Runs every test: packages the FMU with fmu-build (and runs a short simulation through it), the
# Rust suite (physics, FMI through a libloading importer), then the Python suite (fmpy, and
# libcosim through libcosimpy, against each other) in a venv this script creates under
# target/venv. examples/rust-master (a master through rust-fmi's
# importer, whose bindgen build needs libclang) is a workspace member: Debian's libclang-dev is
# installed when it is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! dpkg -s libclang-dev >/dev/null 2>&1; then
    sudo=$([ "$(id -u)" = 0 ] || echo sudo)
    $sudo apt-get update -q && $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q libclang-dev
fi
cargo run --release -p fmu-build -- --simulate --stop-time 1e-4
cargo test --workspace
venv=target/venv
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install -q "fmpy==0.3.*" pytest "dask[distributed]" matplotlib tomli-w "pythonfmu==0.6.*" "fmu-manipulation-toolbox==2.0.*" "libcosimpy==0.0.6" "vtk==9.*"
"$venv/bin/python" -m pytest -q tests/python
