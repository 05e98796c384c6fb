"""The built-in walking trial from Python, the real `osc-gait demo` on it, the mirrored example,
and the real `osc-gait track` on subject01 against `osc_gait.track` (the CLI's metrics are the
tracker's)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import osc_gait as osc
from osc_gait import cli
from conftest import REPO, require_shared
from test_examples import run

LUMBAR = ["--lock", "lumbar_extension", "--lock", "lumbar_bending", "--lock", "lumbar_rotation"]


@pytest.fixture(scope="module")
def trial() -> osc.DemoTrial:
    return osc.demo_trial()


def test_the_trial_holds_the_built_in_model_and_its_files(trial: osc.DemoTrial) -> None:
    assert trial.model.coordinate_names == osc.Model.human_lower_body().coordinate_names
    assert trial.motion.in_degrees and trial.truth.in_degrees
    assert trial.motion.labels == trial.truth.labels == trial.model.coordinate_names
    assert len(trial.motion) == len(trial.truth) == 264  # 2 strides of 1.1 s at 120 Hz
    assert [f.applied_to_body for f in trial.external_loads.forces] == ["calcn_r", "calcn_l"]
    assert len(trial.external_loads.data) == 1320  # 600 Hz
    assert trial.settings["belt_velocity"] == pytest.approx([-1.1, 0.0, 0.0])
    assert trial.settings["ground_height"] == 0.0
    assert trial.settings["sole_depth"] == pytest.approx(osc.Model.human_lower_body_sole_depth(1.75))
    assert trial.time_range[0] == pytest.approx(1.1)


def test_the_measured_copies_differ_from_the_truth_by_the_documented_offsets(trial: osc.DemoTrial) -> None:
    assert trial.biases["knee_angle_r"] == 3.0
    for name, offset in trial.biases.items():
        diff = trial.motion.column(name) - trial.truth.column(name)
        assert np.mean(diff) == pytest.approx(offset, abs=0.1), name  # 0.3° noise: mean within 0.02°
        assert np.std(diff) == pytest.approx(0.3, rel=0.25), name
    unbiased = trial.motion.column("hip_rotation_r") - trial.truth.column("hip_rotation_r")
    assert abs(np.mean(unbiased)) < 0.1


def test_the_truth_ground_reactions_carry_the_body(trial: osc.DemoTrial) -> None:
    g = trial.truth_grf
    weight = trial.model.total_mass * 9.80665
    vertical = g.column("ground_force_vy") + g.column("1_ground_force_vy")
    assert np.mean(vertical) == pytest.approx(weight, rel=0.02)
    assert vertical.min() > 0.2 * weight  # walking: no flight phase


def test_osc_gait_demo_writes_the_report_with_the_truth(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "demo"
    status = cli.main(["demo", "--out", str(out)])
    stdout = capsys.readouterr().out
    assert status == 0
    assert "tracked human_lower_body over 1.100–2.192 s" in stdout
    for name in ["report.md", "metrics.json", "truth_q.sto", "fig1_stick_figures.png", "fig2_joint_angles.png",
                 "fig3_joint_torques.png", "grf.png", "residuals.png"]:  # fmt: skip
        assert (out / name).is_file(), name
    report = (out / "report.md").read_text()
    assert "## Against the known truth" in report
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["time_range_s"] == pytest.approx([1.1, 2.2 - 1 / 120])  # the second stride, to its last sample


def test_the_python_example_runs_as_the_rust_one() -> None:
    out = run([str(REPO / "examples" / "python" / "track_walking_trial.py")], cwd=REPO)
    lines = out.splitlines()
    assert lines[0].startswith("tracked the built-in walking trial, 1.100–2.192 s")
    assert lines[1].split() == ["coordinate", "measured", "−", "truth", "tracked", "−", "truth"]
    assert [ln.split()[0] for ln in lines[2:8]] == [
        "hip_flexion_r", "knee_angle_r", "ankle_angle_r", "hip_flexion_l", "knee_angle_l", "ankle_angle_l"]  # fmt: skip


def test_osc_gait_track_on_subject01_reports_the_trackers_metrics(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = require_shared("data", "opensim-gait2392")
    out = tmp_path / "subject01"
    status = cli.main(["track", "--model", str(data / "subject01_simbody.osim"), *LUMBAR,
                       "--motion", str(data / "subject01_walk1_ik.mot"), "--loads", str(data / "subject01_walk1_grf.xml"),
                       "--belt-speed", "-1.13", "--time", "0.618", "1.852", "--out", str(out)])  # fmt: skip
    capsys.readouterr()
    assert status == 0
    cli_metrics = json.loads((out / "metrics.json").read_text())
    model = osc.Model.from_osim(data / "subject01_simbody.osim", lock=["lumbar_extension", "lumbar_bending", "lumbar_rotation"])
    direct = osc.track(model, data / "subject01_walk1_ik.mot", data / "subject01_walk1_grf.xml",
                       settings={"belt_velocity": [-1.13, 0.0, 0.0]}, time_range=(0.618, 1.852)).metrics  # fmt: skip
    for key in ["foot_position_rms_mm", "grf_force_rms_percent_bw", "joint_angle_rms_deg", "torque_correlation_vs_id",
                "residual_force_peak_n", "residual_moment_rms_nm", "time_range_s", "body_mass_kg"]:  # fmt: skip
        assert cli_metrics[key] == direct[key], key
    for name in ["report.md", "fig1_stick_figures.png", "fig2_joint_angles.png", "fig3_joint_torques.png"]:
        assert (out / name).is_file(), name


def test_osc_gait_track_on_the_trial_files_with_the_builtin_model_is_the_demo(
    trial: osc.DemoTrial, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Another trial needs only its files: the built-in trial's files through the command line
    give the same metrics as the in-memory demo trial."""
    files = REPO / "data" / "walking_trial"
    out = tmp_path / "walk"
    t0, t1 = trial.time_range
    status = cli.main(["track", "--model", "builtin", "--motion", str(files / "walk_ik.mot"), "--loads", str(files / "walk_grf.xml"),
                       "--belt-speed", "-1.1", "--ground-height", "0", "--time", str(t0), str(t1), "--out", str(out)])  # fmt: skip
    capsys.readouterr()
    assert status == 0
    from_files = json.loads((out / "metrics.json").read_text())
    direct = osc.track(trial.model, trial.motion, trial.external_loads, settings=trial.settings, time_range=trial.time_range).metrics
    for key in ["foot_position_rms_mm", "grf_force_rms_percent_bw", "joint_angle_rms_deg", "residual_force_rms_n", "time_range_s"]:
        assert from_files[key] == direct[key], key


@pytest.mark.parametrize(("spec", "fragment"), [("builtin:tall", "expected builtin or builtin:HEIGHT,MASS"),
                                                ("builtin:9,75", "height")])  # fmt: skip
def test_bad_builtin_model_specs_are_one_line_errors(spec: str, fragment: str, capsys: pytest.CaptureFixture[str]) -> None:
    status = cli.main(["info", spec])
    err = capsys.readouterr().err
    assert status != 0 and "Traceback" not in err and len(err.splitlines()) == 1
    assert fragment in err


def test_osc_gait_info_on_the_builtin_model(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["info", "builtin"]) == 0
    out = capsys.readouterr().out
    assert "human_lower_body" in out and "knee_angle_r" in out


def test_osc_gait_demo_says_how_far_from_the_truth(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["demo", "--out", str(tmp_path / "demo")]) == 0
    lines = [ln for ln in capsys.readouterr().out.splitlines() if "against the truth" in ln]
    assert len(lines) == 1
    measured = float(lines[0].split("measured ")[1].split("°")[0])
    assert measured == pytest.approx(2.2, abs=0.5)  # the offsets (2–3° on the biased ones) and the 6 Hz low-pass


def test_halved_steps_are_counted_and_can_be_turned_off(trial: osc.DemoTrial) -> None:
    """The built-in trial's push-offs need steps taken again in halves (counted in the metrics);
    where none is needed, max_halvings=0 gives the same motion; bad values are InputErrors."""
    whole = osc.track(trial.model, trial.motion, trial.external_loads, settings=trial.settings, time_range=trial.time_range)
    assert whole.metrics["halved_steps"] > 0
    calm = (1.25, 1.45)  # right mid-stance, left swing: no step halved
    checked = osc.track(trial.model, trial.motion, trial.external_loads, settings=trial.settings, time_range=calm)
    plain = osc.track(trial.model, trial.motion, trial.external_loads, settings={**trial.settings, "max_halvings": 0}, time_range=calm)
    assert checked.metrics["halved_steps"] == plain.metrics["halved_steps"] == 0
    np.testing.assert_array_equal(checked.q, plain.q)
    for key, value, fragment in [
        ("max_halvings", -1, "settings['max_halvings']: expected an integer ≥ 0"),
        ("max_halvings", 11, "max_halvings"),
        ("linearisation_tolerance", 0.0, "linearisation_tolerance"),
        ("linearisation_tolerance", float("nan"), "linearisation_tolerance"),
    ]:
        with pytest.raises(osc.InputError, match=fragment.replace("[", r"\[").replace("]", r"\]")):
            osc.track(trial.model, trial.motion, trial.external_loads, settings={**trial.settings, key: value}, time_range=calm)


def test_two_threads_give_the_sequential_track(trial: osc.DemoTrial) -> None:
    """settings['parallel'] (default True) splits the work over two threads (the feet, the
    measured feet's kinematics, the inverse dynamics beside the simulation): the motion and
    torques are those of the sequential run, bit for bit; a non-bool is an InputError naming
    the key."""
    on = osc.track(trial.model, trial.motion, trial.external_loads, settings=trial.settings, time_range=trial.time_range)
    off = osc.track(trial.model, trial.motion, trial.external_loads, settings={**trial.settings, "parallel": False},
                    time_range=trial.time_range)
    assert (on.metrics["settings"]["parallel"], off.metrics["settings"]["parallel"]) == (True, False)
    np.testing.assert_array_equal(on.q, off.q)
    np.testing.assert_array_equal(on.tau, off.tau)
    assert on.metrics["grf_force_rms_percent_bw"] == off.metrics["grf_force_rms_percent_bw"]
    with pytest.raises(osc.InputError, match=r"settings\['parallel'\]: expected a bool, got int"):
        osc.track(trial.model, trial.motion, trial.external_loads, settings={**trial.settings, "parallel": 1},
                  time_range=trial.time_range)
