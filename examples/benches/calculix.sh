#!/usr/bin/env bash
# Cost per element-step of our explicit FE against CalculiX's explicit dynamics (ccx, element
# C3D8R) on the same FE-only cantilever mesh, as a ratio: installs CalculiX if `ccx` is missing,
# then runs examples/calculix_compare.rs, which writes the decks, runs and times ccx and our model
# and prints a markdown table (CSV in target/calculix_compare.csv, decks and ccx output in
# target/calculix_compare/). Arguments go to the example, e.g.
#
#   bash examples/benches/calculix.sh --steps 300 --extra 300 --repeat 2
#   bash examples/benches/calculix.sh --de-radius 1e-3 --modes linear,nlgeom
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

if ! command -v ccx > /dev/null 2>&1; then
    sudo=""
    if [ "$(id -u)" -ne 0 ]; then
        sudo="sudo"
    fi
    export DEBIAN_FRONTEND=noninteractive
    # a fresh machine has no package lists yet
    $sudo apt-get install -y calculix-ccx || { $sudo apt-get update && $sudo apt-get install -y calculix-ccx; }
fi
ccx -v | grep -i version || true

cargo run --release --example calculix_compare -- "$@"
