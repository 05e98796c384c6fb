#!/usr/bin/env bash
# Builds the osc_gait package into a fresh virtual environment and runs its pytest suite.
#
#   crates/osc-py/scripts/test.sh [pytest arguments...]
#
# Works from any directory and needs only Rust and Python >= 3.11 with pip: pip fetches maturin
# (the build backend), numpy, pytest and mypy from PyPI and builds the extension in release mode.
# Environment:
#   VENV              the virtual environment, emptied and re-created (default: <repo>/.venv)
#   PYTHON            the interpreter to create it with (default: python3)
#   OSC_SHARED        the shared data folder (default: <repo>/../shared); tests needing it skip without it
#   CARGO_TARGET_DIR  honoured by cargo as usual (default: <repo>/target)
set -euo pipefail

crate="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
repo="$(cd "$crate/../.." && pwd)"
venv="${VENV:-$repo/.venv}"
python="${PYTHON:-python3}"

echo "osc-py: fresh virtual environment at $venv"
"$python" -m venv --clear "$venv"
py="$venv/bin/python"

start=$SECONDS
echo "osc-py: pip install $crate[test] (release build of the extension)"
"$py" -m pip install --disable-pip-version-check --progress-bar off --quiet "$crate[test]"
echo "osc-py: installed in $((SECONDS - start)) s"

# From the tests' folder, so the installed package (not the source tree) is imported.
# pytest's exit status is the script's (5, no test collected, is a failure too).
cd "$crate/tests"
if [ $# -eq 0 ]; then
    set -- .
fi
exec "$py" -m pytest -p no:cacheprovider "$@"
