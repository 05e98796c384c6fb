"""Shared fixtures: where the repository and `../shared` are, and a gait20 model."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import osc_gait as osc

REPO = Path(__file__).resolve().parents[3]
"""The repository root (tests/ → osc-py/ → crates/ → repo)."""


def shared_dir() -> Path:
    """`$OSC_SHARED`, else `shared/` next to the repository."""
    env = os.environ.get("OSC_SHARED")
    return Path(env) if env else (REPO / ".." / "shared").resolve()


def require_shared(*parts: str) -> Path:
    """The path `shared/<parts>`, or skip the test with the reason when it is absent."""
    path = shared_dir().joinpath(*parts)
    if not path.exists():
        pytest.skip(f"{path} not found (set OSC_SHARED to the shared data folder)")
    return path


@pytest.fixture(scope="session")
def gait20_path() -> Path:
    return require_shared("models", "gait20.urdf")


@pytest.fixture(scope="session")
def gait20(gait20_path: Path) -> osc.Model:
    return osc.Model.from_urdf(gait20_path, floating_base=True)


@pytest.fixture()
def data(gait20: osc.Model) -> osc.Data:
    return gait20.create_data()


def random_configuration(model: osc.Model, rng: np.random.Generator) -> np.ndarray:
    """Angles in [−1, 1] rad, base position in [−1, 1] m, a random unit quaternion."""
    q = model.neutral()
    for name in model.joint_names:
        iq, nq = model.idx_q(name), model.joint_nq(name)
        if nq == 7:
            q[iq : iq + 3] = rng.uniform(-1, 1, 3)
            quat = rng.normal(size=4)
            q[iq + 3 : iq + 7] = quat / np.linalg.norm(quat)
        else:
            q[iq : iq + nq] = rng.uniform(-1, 1, nq)
    return q


@pytest.fixture()
def state(gait20: osc.Model) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A random (q, v, a) of gait20, the same every run."""
    rng = np.random.default_rng(7)
    return random_configuration(gait20, rng), rng.normal(size=gait20.nv), rng.normal(size=gait20.nv)
