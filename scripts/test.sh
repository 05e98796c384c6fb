#!/usr/bin/env bash
# Runs every test of the project: the Rust workspace (cargo test, no Python needed), then the
# Python package osc_gait, built into a fresh virtual environment (.venv) and tested with pytest.
# Needs only a Rust toolchain and Python >= 3.11 with pip. Tests that read ../shared (or
# $OSC_SHARED) print SKIPPED when it is absent.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
echo "== cargo test (OSC_SHARED=${OSC_SHARED:-absent})"
cargo test --locked
echo "== python: osc_gait"
bash "$repo/crates/osc-py/scripts/test.sh"
