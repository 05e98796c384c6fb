#!/usr/bin/env bash
# Sets up and runs the main job on the embedded default model and data: tracks the built-in
# walking trial (data/walking_trial, the built-in 20-dof model) in Rust, installs the Python
# package osc_gait into .venv, and runs `osc-gait demo`, which writes the report (figures,
# metrics against the known truth) to results/demo. Needs only a Rust toolchain and
# Python >= 3.11 with pip. With ../shared (or $OSC_SHARED) present it also runs the examples
# on the shared models and the subject01 trial.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
echo "== Rust example: the built-in walking trial against its truth"
cargo run --locked --release --example track_walking_trial
echo "== Python package into $repo/.venv"
[ -x "$repo/.venv/bin/python" ] || python3 -m venv "$repo/.venv"
"$repo/.venv/bin/python" -m pip install --disable-pip-version-check --progress-bar off --quiet "$repo/crates/osc-py"
echo "== osc-gait demo (report in results/demo)"
"$repo/.venv/bin/osc-gait" demo --out "$repo/results/demo"
echo "== Python example: the same task as the Rust one"
"$repo/.venv/bin/python" "$repo/examples/python/track_walking_trial.py"
if [ -n "${OSC_SHARED:-}" ]; then
    echo "== examples on the shared models and data ($OSC_SHARED)"
    cargo run --locked --release --example gait20_mass_matrix
    cargo run --locked --release --example subject01_inverse_dynamics
    "$repo/.venv/bin/python" "$repo/examples/python/mass_matrix.py"
    (cd "$repo" && "$repo/.venv/bin/python" "$repo/crates/osc-py/README_opensim_example.py")
else
    echo "SKIPPED: the examples on the shared models and subject01 (no ../shared; set OSC_SHARED)"
fi
