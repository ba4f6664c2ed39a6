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
# fmu-build itself in the test profile: it shares the library the tests link (the FMU's binary
# is built in release by cargo-zigbuild, whatever profile runs fmu-build)
cargo run --profile test -p fmu-build -- --simulate --stop-time 1e-4
# the test binaries in parallel, each test in a process of its own (cargo-nextest, on this
# machine kind), the slowest first (tests/nextest.toml); plain cargo test where it is missing.
# The crates have no doc tests.
if cargo nextest --version >/dev/null 2>&1; then
    cargo nextest run --workspace --no-fail-fast --config-file tests/nextest.toml
else
    cargo test --workspace --no-fail-fast
fi
venv=target/venv
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install -q "fmpy==0.3.*" pytest pytest-xdist "dask[distributed]" matplotlib tomli-w "pythonfmu==0.6.*" "fmu-manipulation-toolbox==2.0.*" "libcosimpy==0.0.6" "vtk==9.*"
# two workers, each test file on one (their module fixtures are computed once)
"$venv/bin/python" -m pytest -q -n 2 --dist loadfile tests/python
