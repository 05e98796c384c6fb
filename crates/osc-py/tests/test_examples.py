"""The Python example and the README snippet run as written and print what they promise."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

from conftest import REPO, require_shared

EXAMPLE = REPO / "examples" / "python" / "mass_matrix.py"
README_EXAMPLE = Path(__file__).resolve().parents[1] / "README_example.py"
README_OPENSIM_EXAMPLE = Path(__file__).resolve().parents[1] / "README_opensim_example.py"
README_FEET_EXAMPLE = Path(__file__).resolve().parents[1] / "README_feet_example.py"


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


def run_readme_snippet(snippet: Path, shared: Path, tmp_path: Path) -> str:
    """Run from the repository root, where the README's relative path `../shared` holds; if the
    shared folder is elsewhere ($OSC_SHARED), the same text with that path substituted."""
    if (REPO / ".." / "shared").resolve() == shared.resolve():
        return run([str(snippet)], cwd=REPO)
    moved = tmp_path / snippet.name
    moved.write_text(snippet.read_text().replace('"../shared', f'"{shared.as_posix()}'))
    return run([str(moved)], cwd=REPO)


def test_readme_example(tmp_path: Path) -> None:
    shared = require_shared("models", "gait20.urdf").parents[1]
    out = run_readme_snippet(README_EXAMPLE, shared, tmp_path)
    assert "nq=21 nv=20 M(20, 20) J(6, 20)" in out
    assert "right knee torque:" in out


def test_readme_opensim_example(tmp_path: Path) -> None:
    shared = require_shared("data", "opensim-gait2392").parents[1]
    out = run_readme_snippet(README_OPENSIM_EXAMPLE, shared, tmp_path)
    assert "nv=20 rows=91 columns=20" in out
    assert "peak right knee moment:" in out


def test_readme_feet_example(tmp_path: Path) -> None:
    shared = require_shared("data", "opensim-gait2392").parents[1]
    lines = run_readme_snippet(README_FEET_EXAMPLE, shared, tmp_path).splitlines()
    assert lines[0].startswith("feet ['right', 'left']: normal force ")
    force, weight = (float(w) for w in re.findall(r"(\d+) N", lines[0]))
    assert abs(force - weight) < 0.05 * weight  # 2.7 mm up: the law carries the body weight
    assert lines[1] == "['calcn_r', 'calcn_l']: position (2, 741, 3), velocity (2, 741, 6)"
    assert lines[2].startswith("converged: [")
