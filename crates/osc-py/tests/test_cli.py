"""The `osc-gait` command line: `--help` everywhere, `info` and `id` on the subject01 files, `track`
and `demo` with a stand-in tracker (the real one is tested with its own issue), and every user error
as one line on stderr with a non-zero status and no traceback."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

import osc_gait
from osc_gait import cli, io
from osc_gait._commands import load_model
from conftest import require_shared
from fake_result import COORDINATES, metrics, write_fake_result

LUMBAR = ["--lock", "lumbar_extension", "--lock", "lumbar_bending", "--lock", "lumbar_rotation"]
ID_TOLERANCE = 1e-5  # as test_opensim: OpenSim prints 8 decimals


@pytest.fixture(scope="module")
def trial() -> Path:
    return require_shared("data", "opensim-gait2392")


def run(capsys: pytest.CaptureFixture[str], *argv: str | Path) -> tuple[int, str, str]:
    status = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return status, out, err


def assert_one_line_error(status: int, err: str, *fragments: str) -> None:
    assert status != 0
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("osc-gait"), err
    assert ": error: " in lines[0], err
    for fragment in fragments:
        assert fragment in lines[0], (fragment, err)


# --- help -------------------------------------------------------------------------------------


@pytest.mark.parametrize("command", [[], ["track"], ["id"], ["info"], ["demo"]])
def test_help(capsys: pytest.CaptureFixture[str], command: list[str]) -> None:
    status, out, err = run(capsys, *command, "--help")
    assert status == 0 and err == ""
    assert out.startswith("usage: osc-gait" + "".join(" " + c for c in command))
    if command == ["track"]:
        for option in ("--model", "--lock", "--motion", "--loads", "--grf", "--belt-speed", "--time", "--sample-rate", "--out"):
            assert option in out


def test_python_dash_m_and_the_installed_script(tmp_path: Path) -> None:
    done = subprocess.run([sys.executable, "-m", "osc_gait", "info", "--help"], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0 and done.stdout.startswith("usage: osc-gait info"), done.stderr
    done = subprocess.run([sys.executable, "-m", "osc_gait", "info", "missing.osim"], capture_output=True, text=True, cwd=tmp_path)
    assert_one_line_error(done.returncode, done.stderr, "missing.osim")
    script = Path(sys.executable).parent / "osc-gait"
    if not script.exists():
        pytest.skip(f"{script} not installed (osc_gait imported from a source tree)")
    done = subprocess.run([str(script), "--help"], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0 and "track" in done.stdout


# --- info, id on subject01 --------------------------------------------------------------------


def test_info(capsys: pytest.CaptureFixture[str], trial: Path) -> None:
    status, out, err = run(capsys, "info", trial / "subject01_simbody.osim", "--lock", "lumbar_extension=-18.87", *LUMBAR[2:])
    assert status == 0 and err == ""
    assert out.startswith("model subject01 (")
    assert "20 dofs, mass 72.600 kg, gravity (0, -9.80665, 0)" in out
    assert "knee_angle_r" in out and "[ -120.000,    10.000] °" in out
    assert "locked at -18.87 °" in out
    assert "bodies (12): pelvis, femur_r, tibia_r, talus_r, calcn_r, toes_r" in out
    assert "ForceSet (forces): 92 × Thelen2003Muscle" in out


def test_lock_values_are_in_file_units(trial: Path) -> None:
    model = load_model(str(trial / "subject01_simbody.osim"), [("knee_angle_r", -30.0), ("pelvis_ty", 0.9), ("mtp_angle_r", None)])
    locked = {c.name: c.locked_value for c in model.coordinates if c.locked}
    assert locked["knee_angle_r"] == pytest.approx(math.radians(-30.0))
    assert locked["pelvis_ty"] == pytest.approx(0.9)  # a translation: metres, unconverted
    assert locked["mtp_angle_r"] == pytest.approx(0.0)  # its default
    assert model.nv == 20


def test_id_matches_opensim(capsys: pytest.CaptureFixture[str], trial: Path, tmp_path: Path) -> None:
    out_file = tmp_path / "sub" / "id.sto"
    status, out, err = run(
        capsys, "id", "--model", trial / "subject01_simbody.osim", *LUMBAR, "--motion", trial / "subject01_walk1_ik.mot",
        "--loads", trial / "subject01_walk1_grf.xml", "--time", "0.5", "2.0", "--out", out_file,
    )  # fmt: skip
    assert status == 0 and err == "", err
    assert out.startswith(f"wrote {out_file}: 91 rows, 20 generalized forces")
    ours = io.read_storage(out_file)
    ref = io.read_storage(trial / "reference" / "id" / "opensim_id_subject01_simbody_20dof_0.5-2.0s.sto")
    assert len(ours) == len(ref)
    for label in ours.labels:
        np.testing.assert_allclose(ours.column(label), ref.column(label), atol=ID_TOLERANCE, err_msg=label)


# --- user errors ------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def bad_files(trial: Path, tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """A motion with a renamed column, a model whose knee coordinate is named otherwise, GRF data
    without a column the loads need (and its loads file), a model that is not XML."""
    folder = tmp_path_factory.mktemp("bad")
    motion = io.read_storage(trial / "subject01_walk1_ik.mot")
    renamed = ["knee_r" if label == "knee_angle_r" else label for label in motion.labels]
    io.write_storage(folder / "renamed.mot", io.Table(motion.time, renamed, motion.to_numpy(), in_degrees=True))
    osim = (trial / "subject01_simbody.osim").read_text()
    (folder / "other_names.osim").write_text(osim.replace("knee_angle_r", "knee_flexion_r"))
    grf = io.read_storage(trial / "subject01_walk1_grf.mot")
    keep = [i for i, label in enumerate(grf.labels) if label != "ground_force_vy"]
    io.write_storage(folder / "grf_no_vy.mot", io.Table(grf.time, [grf.labels[i] for i in keep], grf.to_numpy()[:, keep]))
    xml = (trial / "subject01_walk1_grf.xml").read_text()
    (folder / "loads_no_vy.xml").write_text(xml.replace("subject01_walk1_grf.mot", "grf_no_vy.mot"))
    (folder / "not_a_model.osim").write_text("time\tx\n0\t1\n")
    return {p.stem: p for p in folder.iterdir()}


def id_args(trial: Path, tmp_path: Path, **override: str | Path) -> list[str | Path]:
    files: dict[str, str | Path] = {
        "--model": trial / "subject01_simbody.osim", "--motion": trial / "subject01_walk1_ik.mot",
        "--loads": trial / "subject01_walk1_grf.xml", "--out": tmp_path / "id.sto",
    }  # fmt: skip
    files.update({f"--{k}": v for k, v in override.items()})
    return ["id", *LUMBAR, *(x for kv in files.items() for x in kv)]


USER_ERRORS: list[tuple[str, dict[str, str], list[str], tuple[str, ...]]] = [
    ("missing model", {"model": "nowhere/m.osim"}, [], ("nowhere/m.osim", "No such file")),
    ("missing motion", {"motion": "nowhere/ik.mot"}, [], ("nowhere/ik.mot",)),
    ("missing loads", {"loads": "nowhere/grf.xml"}, [], ("nowhere/grf.xml",)),
    ("model not XML", {"model": "@not_a_model"}, [], ("not_a_model.osim", "XML")),
    ("motion not a storage file", {"motion": "@other_names"}, [], ("other_names.osim",)),
    ("wrong column names", {"motion": "@renamed"}, [], ("renamed.mot", "no column for the model's coordinate(s) knee_angle_r")),
    ("model without the motion's coordinates", {"model": "@other_names"}, [], ("no column for the model's coordinate(s) knee_flexion_r",)),
    ("GRF without the expected columns", {"loads": "@loads_no_vy"}, [], ("grf_no_vy.mot", "ground_force_vy missing")),
    ("unknown coordinate to lock", {}, ["--lock", "nope"], ("unknown coordinate 'nope' to lock",)),
    ("lock given twice", {}, ["--lock", "lumbar_bending=3"], ("--lock: lumbar_bending given more than once",)),
    ("bad lock syntax", {}, ["--lock", "=3"], ("argument --lock", "bad coordinate name")),
    ("bad lock value", {}, ["--lock", "knee_angle_r=abc"], ("argument --lock", "bad value")),
    ("non-finite lock value", {}, ["--lock", "knee_angle_r=nan"], ("not a finite number",)),
    ("unknown option", {}, ["--bogus"], ("unrecognized arguments: --bogus", "see osc-gait id --help")),
    ("bad number", {}, ["--lowpass", "six"], ("argument --lowpass", "'six'")),
    ("time backwards", {}, ["--time", "2", "1"], ("--time: expected START < END",)),
    ("time outside the motion", {}, ["--time", "10", "11"], ("outside the motion's time range",)),
]  # fmt: skip


@pytest.mark.parametrize(("case", "override", "extra", "fragments"), USER_ERRORS, ids=[c[0] for c in USER_ERRORS])
def test_user_errors(
    capsys: pytest.CaptureFixture[str], trial: Path, tmp_path: Path, bad_files: dict[str, Path],
    case: str, override: dict[str, str], extra: list[str], fragments: tuple[str, ...],
) -> None:  # fmt: skip
    files = {k: bad_files[v[1:]] if v.startswith("@") else v for k, v in override.items()}
    status, out, err = run(capsys, *id_args(trial, tmp_path, **files), *extra)
    assert_one_line_error(status, err, *fragments)
    assert not (tmp_path / "id.sto").exists()


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [([], "the following arguments are required: COMMAND"), (["walk"], "invalid choice: 'walk'"),
     (["info"], "the following arguments are required: MODEL"), (["track", "--model", "m.osim"], "required: --motion, --loads, --out"),
     (["info", "m.osim", "--lock"], "argument --lock: expected one argument")],
)  # fmt: skip
def test_usage_errors(capsys: pytest.CaptureFixture[str], argv: list[str], fragment: str) -> None:
    status, out, err = run(capsys, *argv)
    assert status == 2 and out == ""
    assert_one_line_error(status, err, fragment)


# --- track and demo with a stand-in tracker ---------------------------------------------------


class FakeResult:
    def __init__(self) -> None:
        self.metrics = metrics()

    def write(self, folder: str | Path) -> None:
        write_fake_result(Path(folder))


@pytest.fixture()
def fake_track(monkeypatch: pytest.MonkeyPatch) -> list[dict[str, Any]]:
    """Replaces osc_gait.track; returns the list of the calls it receives."""
    calls: list[dict[str, Any]] = []

    def track(model: Any, motion: Any, external_loads: Any, settings: Any = None, time_range: Any = None, grf: Any = None) -> FakeResult:
        calls.append(dict(model=model, motion=motion, external_loads=external_loads, settings=settings, time_range=time_range, grf=grf))
        return FakeResult()

    monkeypatch.setattr(osc_gait, "track", track, raising=False)
    return calls


def track_args(trial: Path, out: Path, *extra: str | Path) -> list[str | Path]:
    return [
        "track", "--model", trial / "subject01_simbody.osim", *LUMBAR, "--motion", trial / "subject01_walk1_ik.mot",
        "--loads", trial / "subject01_walk1_grf.xml", "--out", out, *extra,
    ]  # fmt: skip


def test_track(capsys: pytest.CaptureFixture[str], trial: Path, tmp_path: Path, fake_track: list[dict[str, Any]]) -> None:
    out = tmp_path / "run"
    status, stdout, err = run(
        capsys, *track_args(trial, out, "--belt-speed", "-1.13", "--time", "0.618", "1.852", "--sample-rate", "300",
                            "--grf", trial / "subject01_walk1_grf.mot"),
    )  # fmt: skip
    assert status == 0 and err == "", err
    (call,) = fake_track
    assert call["model"].nv == 20 and call["model"].name == "subject01"
    assert isinstance(call["motion"], io.Table) and "knee_angle_r" in call["motion"].labels
    assert isinstance(call["external_loads"], io.ExternalLoads)
    assert call["settings"] == {"belt_velocity": [-1.13, 0.0, 0.0], "sample_rate": 300.0}
    assert call["time_range"] == (0.618, 1.852)
    assert isinstance(call["grf"], io.Table) and "ground_force_vy" in call["grf"].labels
    assert (out / "report.md").is_file() and (out / "fig1_stick_figures.png").is_file()
    assert "tracked fake_walker over 0.000–1.000 s" in stdout
    assert "residual force, peak: 30.0 N (y) — high" in stdout
    assert stdout.rstrip().endswith(f"report: {out / 'report.md'}")


def test_track_belt_estimate(capsys: pytest.CaptureFixture[str], trial: Path, tmp_path: Path, fake_track: list[dict[str, Any]]) -> None:
    """--belt-speed estimate asks track to read the belt from the measured feet; anything but a
    number or 'estimate' is a one-line usage error."""
    status, _, err = run(capsys, *track_args(trial, tmp_path / "run", "--belt-speed", "estimate"))
    assert status == 0 and err == "", err
    assert fake_track[0]["settings"] == {"belt_velocity": "estimate"}
    for bad, fragment in (("fast", "bad belt speed 'fast'"), ("inf", "not a finite number")):
        status, _, err = run(capsys, *track_args(trial, tmp_path / "bad", "--belt-speed", bad))
        assert status == 2
        assert_one_line_error(status, err, "argument --belt-speed", fragment)


def test_track_settings_file(capsys: pytest.CaptureFixture[str], trial: Path, tmp_path: Path, fake_track: list[dict[str, Any]]) -> None:
    """--settings passes a JSON object's keys to track; the options override them; a missing
    file, bad JSON or a non-object is a one-line error before any tracking."""
    path = tmp_path / "settings.json"
    path.write_text('{"joint_tracking": "decoupled_root", "sample_rate": 120, "sole_pairs": [[0.1, 0, 0.12, 0, false], [0.5, 0, 0.15, 0, false], [0.9, 0, 0.2, 0, false], [1.22, 0, 0.15, 0, true]]}')
    status, _, err = run(capsys, *track_args(trial, tmp_path / "run", "--settings", path, "--sample-rate", "300"))
    assert status == 0, err
    settings = fake_track[0]["settings"]
    assert settings["joint_tracking"] == "decoupled_root" and settings["sample_rate"] == 300.0
    assert settings["sole_pairs"][3] == [1.22, 0, 0.15, 0, True]
    for text, fragment in [(None, "No such file"), ("{", "not JSON (Expecting property name"), ("[1]", "expected a JSON object of track settings, got list")]:
        bad = tmp_path / "bad.json"
        if text is None:
            bad.unlink(missing_ok=True)
        else:
            bad.write_text(text)
        status, _, err = run(capsys, *track_args(trial, tmp_path / "bad_run", "--settings", bad))
        assert_one_line_error(status, err, f"--settings {bad}", fragment)
    assert len(fake_track) == 1


def test_track_preset(capsys: pytest.CaptureFixture[str], trial: Path, tmp_path: Path, fake_track: list[dict[str, Any]]) -> None:
    """--preset names the settings' starting point (track applies it under the other keys); an
    unknown one is a one-line usage error."""
    status, _, err = run(capsys, *track_args(trial, tmp_path / "run", "--preset", "accurate", "--belt-speed", "-1.13"))
    assert status == 0 and err == "", err
    assert fake_track[0]["settings"] == {"belt_velocity": [-1.13, 0.0, 0.0], "preset": "accurate"}
    status, _, err = run(capsys, *track_args(trial, tmp_path / "bad", "--preset", "fast"))
    assert_one_line_error(status, err, "argument --preset", "invalid choice: 'fast'")


def test_track_defaults(capsys: pytest.CaptureFixture[str], trial: Path, tmp_path: Path, fake_track: list[dict[str, Any]]) -> None:
    status, _, err = run(capsys, *track_args(trial, tmp_path / "run"))
    assert status == 0, err
    assert fake_track[0]["settings"] is None and fake_track[0]["time_range"] is None and fake_track[0]["grf"] is None


def test_track_progress(capsys: pytest.CaptureFixture[str], trial: Path, tmp_path: Path, fake_track: list[dict[str, Any]]) -> None:
    status, _, err = run(capsys, *track_args(trial, tmp_path / "run", "--progress"))
    assert status == 0
    assert "osc-gait: tracking …" in err and "osc-gait: tracking: done in" in err


def test_track_grf_without_the_expected_columns(
    capsys: pytest.CaptureFixture[str], trial: Path, tmp_path: Path, bad_files: dict[str, Path], fake_track: list[dict[str, Any]]
) -> None:
    status, _, err = run(capsys, *track_args(trial, tmp_path / "run", "--grf", bad_files["grf_no_vy"]))
    assert_one_line_error(status, err, "grf_no_vy.mot", "ExternalForce 'ExternalForce_1' needs three force columns starting with 'ground_force_v'")
    assert fake_track == []


def test_track_user_error_from_the_tracker(
    capsys: pytest.CaptureFixture[str], trial: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def diverges(*args: Any, **kwargs: Any) -> None:
        raise osc_gait.NumericalError("simulation diverged at t = 1.2 s:\nknee_angle_r beyond its range")

    monkeypatch.setattr(osc_gait, "track", diverges, raising=False)
    status, _, err = run(capsys, *track_args(trial, tmp_path / "run"))
    assert_one_line_error(status, err, "simulation diverged at t = 1.2 s: knee_angle_r beyond its range")


def test_track_without_the_tracker(capsys: pytest.CaptureFixture[str], trial: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delattr(osc_gait, "track", raising=False)
    status, _, err = run(capsys, *track_args(trial, tmp_path / "run"))
    assert status == 2
    assert_one_line_error(status, err, "the tracker (osc_gait.track) is not available")


def test_demo_without_the_trial(capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delattr(osc_gait, "demo_trial", raising=False)
    status, _, err = run(capsys, "demo", "--out", tmp_path / "demo")
    assert status == 2
    assert_one_line_error(status, err, "the built-in trial (osc_gait.demo_trial) is not available")
    assert not (tmp_path / "demo").exists()


def test_demo(capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch, fake_track: list[dict[str, Any]]) -> None:
    t = np.linspace(0.0, 1.0, 11)
    truth = io.Table(t, COORDINATES, np.zeros((len(t), len(COORDINATES))), in_degrees=False)  # radians, as a simulation's
    trial = SimpleNamespace(model="M", motion="Q", external_loads="L", truth=truth, settings={"belt_velocity": [-1.2, 0.0, 0.0]})
    monkeypatch.setattr(osc_gait, "demo_trial", lambda: trial, raising=False)
    out = tmp_path / "demo"
    status, stdout, err = run(capsys, "demo", "--out", out)
    assert status == 0, err
    assert fake_track[0]["settings"] == trial.settings and fake_track[0]["model"] == "M"
    written = io.read_storage(out / "truth_q.sto")
    assert written.in_degrees and written.labels == COORDINATES
    text = (out / "report.md").read_text()
    assert text.startswith("# osc-gait demo") and "## Against the known truth" in text
    assert f"report: {out / 'report.md'}" in stdout
