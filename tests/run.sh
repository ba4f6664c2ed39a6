#!/usr/bin/env bash
# Runs every test: packages the FMU with fmu-build (and runs a short simulation through it), the
# Rust suite (physics, FMI through a libloading importer), then the Python suite (fmpy, and
# libcosim through libcosimpy, against each other) in a venv this script creates under
# target/venv. examples/rust-master (a master through rust-fmi's
# importer, whose bindgen build needs libclang) is a workspace member: Debian's libclang-dev is
# installed when it is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
target=${CARGO_TARGET_DIR:-target}
if ! dpkg -s libclang-dev >/dev/null 2>&1; then
    sudo=$([ "$(id -u)" = 0 ] || echo sudo)
    $sudo apt-get update -q && $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q libclang-dev
fi
# the Python suite's venv, and fmu-build's zig tools in the venv fmu-build uses, fill while
# cargo compiles (pip mostly downloads: on two cores it takes little from the compiler); the
# log is shown if it fails. fmu-build keeps its own stamp: its pip install then finds every
# package in place.
venv=$target/venv
zig=$target/zigbuild-venv
mkdir -p "$target"
(
    [ -x "$zig/bin/python" ] || python3 -m venv "$zig"
    "$zig/bin/pip" install -q -r fmu-build/zig-tools.txt
    [ -x "$venv/bin/python" ] || python3 -m venv "$venv"
    "$venv/bin/pip" install -q "fmpy==0.3.*" pytest pytest-xdist "dask[distributed]" matplotlib tomli-w "pythonfmu==0.6.*" "fmu-manipulation-toolbox==2.0.*" "libcosimpy==0.0.6" "vtk==9.*"
) >"$target/venv-install.log" 2>&1 &
venv_job=$!
trap 'kill "$venv_job" 2>/dev/null || true' EXIT
# every target of the workspace in the test profile in one cargo invocation: cargo resolves
# features per invocation, and `cargo run -p fmu-build` on its own would build the library and
# half its dependencies a second time with fmu-build's feature set (measured: 104 s of a clean
# clone's run). fmu-build then runs from that build (the FMU's binary itself is built in
# release by cargo-zigbuild, whatever profile runs fmu-build).
cargo build --profile test --workspace --bins --tests --examples
if ! wait "$venv_job"; then
    cat "$target/venv-install.log"
    echo "tests/run.sh: the Python venvs could not be set up (above)" >&2
    exit 1
fi
"$target/debug/fmu-build" --simulate --stop-time 1e-4
# from here four test processes share two cores (two Rust tests, two pytest workers): an
# instance's threads = 0, every core, would put eight threads on them, and spinning workers of
# one test took the cores of the others (fmi_fuzz ran 188 s instead of 94). Results are
# bit-identical on any count (tests/suite/threads.rs sets its counts explicitly).
export LAMINATED_GLASS_THREADS=1
# the Python suite (two workers, each test file on one: their module fixtures are computed once)
# runs beside the Rust one: either alone leaves a core idle at its end, waiting on its longest
# test (test_coupled.py, ~110 s); its report follows the Rust suite's
py_log="$target/pytest.log"
"$venv/bin/python" -m pytest -q -n 2 --dist loadfile tests/python >"$py_log" 2>&1 &
py_job=$!
trap 'kill "$py_job" 2>/dev/null || true' EXIT
# the test binaries in parallel, each test in a process of its own (cargo-nextest, on this
# machine kind), the slowest first (tests/nextest.toml); plain cargo test where it is missing.
# The crates have no doc tests.
rust=0
if cargo nextest --version >/dev/null 2>&1; then
    cargo nextest run --workspace --no-fail-fast --config-file tests/nextest.toml || rust=$?
else
    cargo test --workspace --no-fail-fast || rust=$?
fi
py=0
wait "$py_job" || py=$?
cat "$py_log"
[ "$rust" = 0 ] && [ "$py" = 0 ]
