#!/usr/bin/env bash
# Sets up and runs the main job on the default model: builds and runs the Rust example (gait20's
# mass matrix, bias forces and a timing), installs the Python package osc_gait into .venv and runs
# its example. Needs only a Rust toolchain and Python >= 3.11 with pip.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
echo "== Rust example"
cargo run --locked --release --example gait20_mass_matrix
cargo run --locked --release --example subject01_inverse_dynamics
echo "== Python package into $repo/.venv"
[ -x "$repo/.venv/bin/python" ] || python3 -m venv "$repo/.venv"
"$repo/.venv/bin/python" -m pip install --disable-pip-version-check --progress-bar off --quiet "$repo/crates/osc-py"
echo "== Python example"
"$repo/.venv/bin/python" "$repo/examples/python/mass_matrix.py"
(cd "$repo" && "$repo/.venv/bin/python" "$repo/crates/osc-py/README_opensim_example.py")
