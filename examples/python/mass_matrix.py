"""Loads the gait20 model and prints its sizes, the diagonal of its mass matrix and the shape of
the right foot's Jacobian (the Python twin of the Rust mass-matrix example).

Run from anywhere: ``python examples/python/mass_matrix.py``. The model is found in
``$OSC_SHARED/models/`` or, by default, in ``../shared/models/`` next to the repository.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

import osc_gait as osc


def shared_dir() -> Path:
    env = os.environ.get("OSC_SHARED")
    return Path(env) if env else Path(__file__).resolve().parents[2].parent / "shared"


def main() -> None:
    model = osc.Model.from_urdf(shared_dir() / "models" / "gait20.urdf", floating_base=True)
    data = model.create_data()
    q = model.neutral()

    m = osc.crba(model, data, q)
    j = osc.frame_jacobian(model, data, q, "foot_r")

    print(f"nq = {model.nq}, nv = {model.nv}")
    print("diag(M) =", np.array2string(np.diag(m), precision=4, max_line_width=100))
    print("J(foot_r) shape:", j.shape)


if __name__ == "__main__":
    main()
