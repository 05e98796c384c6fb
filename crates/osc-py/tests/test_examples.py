"""The Python example and the README snippet run as written and print what they promise."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from conftest import REPO, require_shared

EXAMPLE = REPO / "examples" / "python" / "mass_matrix.py"
README_EXAMPLE = Path(__file__).resolve().parents[1] / "README_example.py"


def run(args: list[str], cwd: Path, env: dict[str, str] | None = None) -> str:
    done = subprocess.run(
        [sys.executable, *args], cwd=cwd, env=env, capture_output=True, text=True, timeout=120, check=False
    )
    assert done.returncode == 0, f"{args} failed ({done.returncode}):\n{done.stdout}\n{done.stderr}"
    return done.stdout


def test_mass_matrix_example(tmp_path: Path) -> None:
    shared = require_shared("models", "gait20.urdf").parents[1]
    env = {**os.environ, "OSC_SHARED": str(shared)}
    out = run([str(EXAMPLE)], cwd=tmp_path, env=env)  # from an unrelated folder
    lines = out.splitlines()
    assert lines[0] == "nq = 21, nv = 20"
    assert lines[1].startswith("diag(M) = [4.0928e+01 4.0928e+01 4.0928e+01")
    assert lines[-1] == "J(foot_r) shape: (6, 20)"


def test_readme_example(tmp_path: Path) -> None:
    """Run from the repository root, where the README's relative path `../shared` holds; if the
    shared folder is elsewhere ($OSC_SHARED), the same text with that path substituted."""
    shared = require_shared("models", "gait20.urdf").parents[1]
    text = README_EXAMPLE.read_text()
    if (REPO / ".." / "shared").resolve() == shared.resolve():
        out = run([str(README_EXAMPLE)], cwd=REPO)
    else:
        moved = tmp_path / "README_example.py"
        moved.write_text(text.replace('"../shared/', f'"{shared.as_posix()}/'))
        out = run([str(moved)], cwd=REPO)
    assert "nq=21 nv=20 M(20, 20) J(6, 20)" in out
    assert "right knee torque:" in out
