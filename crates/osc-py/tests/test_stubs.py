"""The stubs match the compiled module: `mypy.stubtest` (names, signatures, defaults, kinds),
an introspection check that needs no mypy, and a strict type check of the examples."""

from __future__ import annotations

import ast
import importlib.resources
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

import osc_gait
import osc_gait._osc as _osc
import osc_gait.io
from conftest import REPO

STUB = Path(str(importlib.resources.files("osc_gait") / "_osc.pyi"))


def test_package_is_typed() -> None:
    assert (importlib.resources.files("osc_gait") / "py.typed").is_file()
    assert STUB.is_file()


def test_stubtest(tmp_path: Path) -> None:
    pytest.importorskip("mypy", reason="mypy is not installed (pip install 'osc_gait[test]')")
    done = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "osc_gait", "--mypy-config-file", str(tmp_path / "none.ini")],
        cwd=tmp_path,  # not the source tree: the installed package is checked
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr


def stub_definitions() -> dict[str, ast.AST]:
    tree = ast.parse(STUB.read_text())
    return {
        node.name: node
        for node in tree.body
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and not node.name.startswith("_")
    }


def stub_parameters(fn: ast.FunctionDef) -> list[tuple[str, bool]]:
    """(name, has a default) of each parameter, `self`/`cls` left out."""
    args = fn.args.posonlyargs + fn.args.args
    defaults = [False] * (len(args) - len(fn.args.defaults)) + [True] * len(fn.args.defaults)
    out = [(a.arg, d) for a, d in zip(args, defaults)]
    return [p for p in out if p[0] not in ("self", "cls")]


def runtime_parameters(obj: object) -> list[tuple[str, bool]]:
    sig = inspect.signature(obj)  # type: ignore[arg-type]
    out = [(p.name, p.default is not inspect.Parameter.empty) for p in sig.parameters.values()]
    return [p for p in out if p[0] not in ("self", "cls")]


def test_stub_names_match_runtime() -> None:
    stub = stub_definitions()
    runtime = {n for n in dir(_osc) if not n.startswith("_")}
    assert set(stub) == runtime
    assert set(_osc.__all__) == set(stub) | {"__version__"}
    # Everything compiled is public: at the top level, or (the file readers) in osc_gait.io.
    assert set(osc_gait.__all__) | set(osc_gait.io.__all__) >= set(_osc.__all__)
    assert set(osc_gait.io.__all__) <= set(_osc.__all__)


def test_stub_signatures_match_runtime() -> None:
    for name, node in stub_definitions().items():
        obj = getattr(_osc, name)
        if isinstance(node, ast.FunctionDef):
            assert stub_parameters(node) == runtime_parameters(obj), name
        else:
            assert isinstance(node, ast.ClassDef)
            members = {m.name: m for m in node.body if isinstance(m, ast.FunctionDef)}
            runtime_members = {m for m in vars(obj) if not m.startswith("_")}
            assert {m for m in members if not m.startswith("_")} == runtime_members, name
            for m_name, m in members.items():
                if m_name.startswith("_"):
                    continue
                attr = inspect.getattr_static(obj, m_name)
                is_property = any(isinstance(d, ast.Name) and d.id == "property" for d in m.decorator_list)
                assert is_property == (type(attr).__name__ == "getset_descriptor"), f"{name}.{m_name}"
                if not is_property:
                    assert stub_parameters(m) == runtime_parameters(getattr(obj, m_name)), f"{name}.{m_name}"


def test_examples_type_check(tmp_path: Path) -> None:
    pytest.importorskip("mypy", reason="mypy is not installed (pip install 'osc_gait[test]')")
    crate = Path(__file__).resolve().parents[1]
    files = [
        REPO / "examples" / "python" / "mass_matrix.py",
        REPO / "examples" / "python" / "track_walking_trial.py",
        Path(__file__).resolve().parent / "test_demo_trial.py",
        crate / "README_example.py",
        crate / "README_opensim_example.py",
        crate / "README_feet_example.py",
        Path(__file__).resolve().parent / "test_opensim.py",  # the OpenSim API as the tests use it
        Path(__file__).resolve().parent / "test_contact.py",
        Path(__file__).resolve().parent / "test_foot_trajectories.py",
    ]
    done = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--cache-dir", str(tmp_path / "cache"), *map(str, files)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stdout + done.stderr
