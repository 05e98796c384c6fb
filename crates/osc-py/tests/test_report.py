"""`osc_gait.report.write_report` on a synthetic result folder: every figure, the metrics tables with
their verdicts, and a partial folder (figures skipped with a note, never a crash)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

import osc_gait as osc
from osc_gait import report
from osc_gait._checklist import CHECKLIST, grade
from fake_result import write_fake_result

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_every_figure_and_the_tables(tmp_path: Path) -> None:
    folder = write_fake_result(tmp_path / "run")
    path = report.write_report(folder, title="Synthetic run")
    assert path == folder / "report.md"
    for name, _, _ in report.FIGURES:
        png = folder / name
        assert png.is_file() and png.read_bytes()[:8] == PNG_MAGIC, name
        assert png.stat().st_size > 10_000, f"{name} looks empty"
        assert f"]({name})" in path.read_text()
    text = path.read_text()
    assert text.startswith("# Synthetic run\n")
    assert "Not drawn" not in text
    # The checklist at a glance: worst axis / coordinate and the verdicts of fake_result's numbers.
    assert "| residual force, peak | 30.0 N (y) | ≤ 10 N good, ≤ 25 okay | high |" in text
    assert "| residual force, RMS | 9.0 N (y) | ≤ 5 N good, ≤ 15 okay | okay |" in text
    assert "| residual moment, peak | 60.0 N·m (z) | ≤ 50 N·m good, ≤ 75 okay | okay |" in text
    assert "| residual moment, RMS | 20.0 N·m (z) | ≤ 50 N·m | good |" in text
    assert "| joint angle RMS, worst coordinate | 6.00 ° (ankle_angle_r) | ≤ 2 ° good, ≤ 5 okay | high |" in text
    # Every METHOD §8 row.
    for row in [
        "foot position error vs optimal, RMS / max (mm) | 0.80 / 2.40 — met",
        "foot orientation error, RMS / max (°)",
        "sliding of loaded contact points, max (mm) | 1.20 — met",
        "of it, the shear set point's own sliding, max (mm) | 0.50 |",
        "penetration beyond the contact law's, max (mm)",
        "GRF force error, RMS (N / % BW) | 11.00 / 1.50 — met",
        "COP error, RMS (mm)",
        "| ankle_angle_r | 6.00 | 18.00 | 6.00 | 12.00 | 6.00 | 15.00 | high | missed |",
        "| hip_flexion_l | 2.10 |",
        "| knee_angle_r | 0.950 | 4.0 | met |",
        "| pelvis_tilt | n/a | 4.0 | — |",  # a null correlation
        "| FY force (N) | 30.0 | high | 9.0 | okay |",
        "| MZ moment (N·m) | 60.0 | okay | 20.0 | good |",
        "| 0.001 | 0.002 | 0.010 | 0.030 | 0.001 | 0.044 |",
    ]:
        assert row in text, row
    assert "Against the known truth" not in text


def test_truth_table_when_the_folder_has_the_truth(tmp_path: Path) -> None:
    folder = write_fake_result(tmp_path, with_truth=True)
    text = report.write_report(folder).read_text()
    assert "## Against the known truth" in text
    assert "| hip_flexion_r | 1.00 ° |" in text  # fake_result's truth is the measurement − 1°
    assert text.startswith("# Tracking report: fake_walker\n")


def test_partial_folder_skips_figures_with_a_note(tmp_path: Path) -> None:
    folder = write_fake_result(tmp_path)
    for name in ("body_origins.sto", "inverse_dynamics.sto", "grf_simulated.sto", "residuals.sto"):
        (folder / name).unlink()
    metrics = json.loads((folder / "metrics.json").read_text())
    metrics["residual_force_peak_n"] = {"x": None, "y": None, "z": None}
    del metrics["wall_time_s"]
    (folder / "metrics.json").write_text(json.dumps(metrics))
    text = report.write_report(folder).read_text()
    assert (folder / "fig2_joint_angles.png").is_file()
    for name in ("fig1_stick_figures.png", "fig3_joint_torques.png", "grf.png", "residuals.png"):
        assert not (folder / name).exists(), name
    assert "- Fig 1 — stick figures, ground and foot paths: skipped, body_origins.sto not found." in text
    assert "- Fig 3 — joint torques vs inverse dynamics: skipped, inverse_dynamics.sto not found." in text
    assert "| residual force, peak | n/a N | ≤ 10 N good, ≤ 25 okay | n/a |" in text


def test_metrics_only(tmp_path: Path) -> None:
    write_fake_result(tmp_path)
    for sto in tmp_path.glob("*.sto"):
        sto.unlink()
    text = report.write_report(tmp_path).read_text()
    assert text.count("skipped,") == len(report.FIGURES)
    assert "## Metrics" in text


def test_not_a_result_folder(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="metrics.json: no such file"):
        report.write_report(tmp_path)
    (tmp_path / "metrics.json").write_text("{not json")
    with pytest.raises(osc.ModelFileError, match=r"metrics.json:1: not valid JSON"):
        report.write_report(tmp_path)


@pytest.mark.parametrize(
    ("value", "key", "verdict"),
    [(10.0, "residual_force_peak_n", "good"), (10.01, "residual_force_peak_n", "okay"), (25.0, "residual_force_peak_n", "okay"),
     (25.5, "residual_force_peak_n", "high"), (75.0, "residual_moment_peak_nm", "okay"), (75.1, "residual_moment_peak_nm", "high"),
     (2.0, "joint_angle_rms_deg", "good"), (5.0, "joint_angle_rms_deg", "okay"), (None, "joint_angle_rms_deg", "n/a")],
)  # fmt: skip
def test_checklist_bands(value: float | None, key: str, verdict: str) -> None:
    assert grade(value, CHECKLIST[key]) == verdict
