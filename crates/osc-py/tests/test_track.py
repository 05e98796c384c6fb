"""osc_gait.track on subject01's right stride, and its input errors."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest

import osc_gait as osc
from conftest import REPO, require_shared

LUMBAR = {"lumbar_extension": 0.0, "lumbar_bending": 0.0, "lumbar_rotation": 0.0}


@pytest.fixture(scope="module")
def subject01() -> tuple[osc.Model, Path]:
    folder = require_shared("data", "opensim-gait2392")
    return osc.Model.from_osim(folder / "subject01_simbody.osim", lock=LUMBAR), folder


def test_track_subject01_returns_arrays_metrics_and_files(subject01: tuple[osc.Model, Path], tmp_path: Path) -> None:
    model, folder = subject01
    result = osc.track(
        model,
        folder / "subject01_walk1_ik.mot",
        folder / "subject01_walk1_grf.xml",
        settings={"belt_velocity": [-1.13, 0.0, 0.0]},
        time_range=(0.618, 1.852),
    )
    n = len(result.time)
    assert result.q.shape == (n, 20) and result.tau.shape == (n, 20) and result.residuals.shape == (n, 6)
    assert np.isfinite(result.q).all()
    assert result.feet == ["calcn_r", "calcn_l"]
    m = result.metrics
    assert m["schema_version"] == 1 and abs(m["body_mass_kg"] - 72.6) < 1e-6
    assert set(m["foot_position_rms_mm"]) == {"calcn_r", "calcn_l"}
    paths = result.write(tmp_path / "out")
    assert len(paths) == 10
    assert json.loads((tmp_path / "out" / "metrics.json").read_text()) == m
    q = osc.io.read_storage(tmp_path / "out" / "kinematics_q.sto")
    assert q.in_degrees and "knee_angle_r" in q.labels


def test_track_needs_only_the_files_of_another_trial(subject01: tuple[osc.Model, Path]) -> None:
    """Issue 6's "another trial needs no code change, only its files": RRA's adjusted model with
    RRA's Kinematics_q.sto (an integrator's output: 1 ms report times and the steps between them,
    one of which ends 1.1e-13 s after a report time; it is dropped as a repeat of that instant and
    reported), and the IK trial's left stride (heel strike 1.245 s to 2.459 s). The feet follow
    their optimal trajectories within the issue's 2 mm and 1°, and the knee and ankle torques
    correlate with inverse dynamics as on the right stride."""
    model, folder = subject01
    loads = folder / "subject01_walk1_grf.xml"
    belt = {"belt_velocity": [-1.13, 0.0, 0.0]}
    adjusted = osc.Model.from_osim(folder / "reference" / "models" / "subject01_simbody_adjusted.osim", lock=LUMBAR)
    rra = folder / "reference" / "rra" / "subject01_walk1_RRA_Kinematics_q.sto"
    runs = {
        "rra": osc.track(adjusted, rra, loads, settings=belt, time_range=(0.618, 1.852)).metrics,
        "left stride": osc.track(model, folder / "subject01_walk1_ik.mot", loads, settings=belt, time_range=(1.245, 2.459)).metrics,
    }
    repeats = runs["rra"]["motion_repeated_instants_s"]
    assert len(repeats) == 1 and 0.5 < repeats[0] < 2.0, repeats
    assert runs["left stride"]["motion_repeated_instants_s"] == []
    for name, m in runs.items():
        for foot in ("calcn_r", "calcn_l"):
            assert m["foot_position_rms_mm"][foot] <= 2.0 and m["foot_orientation_rms_deg"][foot] <= 1.0, (name, foot)
        corr = m["torque_correlation_vs_id"]
        coordinates = ["ankle_angle_r", "ankle_angle_l"] + (["knee_angle_r", "knee_angle_l"] if name == "rra" else [])
        assert all(corr[c] >= 0.9 for c in coordinates), (name, {c: corr[c] for c in coordinates})


def test_track_names_a_nan_in_the_motion_or_the_ground_reactions(tmp_path: Path) -> None:
    """A NaN in a measured coordinate or in a force-plate column stops the run with an error that
    names the column and the time (on the built-in trial: no shared data needed)."""
    trial = osc.demo_trial()
    m = trial.motion
    i = len(m.time) // 2
    values = m.to_numpy().copy()
    values[i, m.labels.index("knee_angle_r")] = np.nan
    motion = osc.io.Table(m.time, m.labels, values, name=m.name, in_degrees=m.in_degrees)
    with pytest.raises(osc.InputError, match=rf"^{m.name}: column 'knee_angle_r' is NaN at t = {m.time[i]} s"):
        osc.track(trial.model, motion, trial.external_loads, settings=trial.settings, time_range=trial.time_range)
    # Read from a file, the table names the file.
    path = tmp_path / "walk_ik_nan.mot"
    osc.io.write_storage(path, motion)
    assert motion.source is None and osc.io.read_storage(path).source == str(path)
    with pytest.raises(osc.InputError) as info:
        osc.track(trial.model, path, trial.external_loads, settings=trial.settings, time_range=trial.time_range)
    assert str(info.value) == f"{path}: column 'knee_angle_r' is NaN at t = {m.time[i]} s", str(info.value)
    loads = trial.external_loads
    grf = loads.data
    inside = int(np.searchsorted(grf.time, 0.5 * sum(trial.time_range)))
    values = grf.to_numpy().copy()
    values[inside, 1] = np.nan  # the second column: a force component of the first plate
    folder = tmp_path / "loads"
    folder.mkdir()
    osc.io.write_storage(folder / Path(loads.data_path).name, osc.io.Table(grf.time, grf.labels, values, name=grf.name))
    (folder / Path(loads.path).name).write_text((REPO / loads.path).read_text())  # the embedded trial's paths are the repository's
    data_file = re.escape(str(folder / Path(loads.data_path).name))
    with pytest.raises(osc.InputError, match=rf"^measured data: {data_file}: the ground reaction on calcn_\w \(ground_force_v\w\) is NaN at t = "):
        osc.track(trial.model, trial.motion, folder / Path(loads.path).name, settings=trial.settings, time_range=trial.time_range)


def test_track_refuses_an_implausible_coordinate_value() -> None:
    """A corrupt sample (10³⁰⁰ m of pelvis translation) is an InputError that names the column,
    the value and the time, not a NaN mass matrix further down."""
    trial = osc.demo_trial()
    m = trial.motion
    i = len(m.time) // 2
    values = m.to_numpy().copy()
    values[i, m.labels.index("pelvis_tx")] = 1e300
    motion = osc.io.Table(m.time, m.labels, values, name=m.name, in_degrees=m.in_degrees)
    with pytest.raises(osc.InputError) as info:
        osc.track(trial.model, motion, trial.external_loads, settings=trial.settings, time_range=trial.time_range)
    assert str(info.value) == (
        f"{m.name}: column 'pelvis_tx' is 1e300 m at t = {m.time[i]} s, beyond the ±1e4 m a coordinate may take"
    ), str(info.value)


def test_track_reads_the_belt_or_refuses_a_treadmill_trial_without_it(subject01: tuple[osc.Model, Path]) -> None:
    """belt_velocity 'estimate' reads subject01's belt from the loaded feet (about −1.15 m/s;
    its README says about −1.13); with no belt at all the treadmill trial is refused."""
    model, folder = subject01
    ik, loads = folder / "subject01_walk1_ik.mot", folder / "subject01_walk1_grf.xml"
    m = osc.track(model, ik, loads, settings={"belt_velocity": "estimate"}, time_range=(0.618, 1.852)).metrics
    assert m["settings"]["belt_velocity_estimated"] is True
    assert m["settings"]["belt_velocity_m_s"] == m["belt_velocity_estimate"]["velocity_m_s"]
    assert -1.18 <= m["settings"]["belt_velocity_m_s"][0] <= -1.10
    with pytest.raises(osc.InputError, match="treadmill"):
        osc.track(model, ik, loads, time_range=(0.618, 1.852))
    with pytest.raises(osc.InputError, match="or 'estimate'"):
        osc.track(model, ik, loads, settings={"belt_velocity": "fast"})


def test_track_refuses_bad_settings_and_ranges(subject01: tuple[osc.Model, Path]) -> None:
    model, folder = subject01
    ik, loads = folder / "subject01_walk1_ik.mot", folder / "subject01_walk1_grf.xml"
    with pytest.raises(osc.InputError, match="unknown key 'belt'"):
        osc.track(model, ik, loads, settings={"belt": 1.0})
    with pytest.raises(osc.InputError, match="unknown contact law"):
        osc.track(model, ik, loads, settings={"law": "coulomb"})
    with pytest.raises(osc.InputError, match="time range"):
        osc.track(model, ik, loads, time_range=(3.0, 5.0))
    urdf = osc.Model.from_urdf_string(
        '<robot name="r"><link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>',
        floating_base=True,
    )
    with pytest.raises(osc.InputError, match="OpenSim-style model"):
        osc.track(urdf, ik, loads)


def test_track_settings_reach_the_controller_and_refuse_bad_values() -> None:
    """The controller's settings from Python: each bad value names its key; good ones run (on the
    built-in trial, which needs no shared data)."""
    trial = osc.demo_trial()
    args = (trial.model, trial.motion, trial.external_loads)
    for settings, message in [
        ({"joint_tracking": "pid"}, r"settings\['joint_tracking'\]: unknown 'pid'"),
        ({"expected_wrench": "guess"}, r"settings\['expected_wrench'\]: unknown 'guess'"),
        ({"foot_kp": -1.0}, "foot_kp"),
        ({"coordinate_gains": {"knee_angle_r": (100.0, -1.0)}}, "coordinate kv"),
        ({"coordinate_gains": [1.0]}, r"settings\['coordinate_gains'\]: expected"),
        ({"reference_transition": [0.04]}, r"settings\['reference_transition'\]: expected \(window s, weight\), got 1 numbers"),
        ({"law_parameters": {"stiffness": 1.0}}, "unknown parameter 'stiffness' of the anderson law"),
        ({"coordinate_gains": {"knee_flexion_r": 100.0}}, "knee_flexion_r"),
        ({"sole_pairs": [(0.1, 0.1, 0.0)] * 4}, r"settings\['sole_pairs'\]\[0\]: expected \(forward, lateral, half_width, lift, on_toes\)"),
        ({"sole_pairs": [(0.1, 0.0, 0.1, float("inf"), False)] * 4}, "sole_pairs"),
        ({"level_soles": "yes"}, r"settings\['level_soles'\]: expected a bool, got str"),
        ({"sample_rate": 1e9}, "samples; at most 200000"),
    ]:
        with pytest.raises(osc.InputError, match=message):
            osc.track(*args, settings={**trial.settings, **settings}, time_range=trial.time_range)
    settings = {**trial.settings, "expected_wrench": "model", "joint_tracking": "pd", "joint_kp": 300.0,
                "coordinate_gains": {"subtalar_angle_r": 600.0, "subtalar_angle_l": (600.0, 50.0)},
                "distal_joint_kp": 1e4, "reference_transition": (0.04, 0.01), "law": "anderson",
                "law_parameters": {"friction": (0.7, 0.5)}}  # fmt: skip
    result = osc.track(*args, settings=settings, time_range=trial.time_range)
    assert result.metrics["time_range_s"] == pytest.approx(list(trial.time_range))
    level = osc.track(*args, settings={**trial.settings, "level_soles": True}, time_range=trial.time_range)
    assert level.metrics["settings"]["level_soles"] is True and result.metrics["settings"]["level_soles"] is False
    root = osc.track(*args, settings={**trial.settings, "joint_tracking": "decoupled_root"}, time_range=trial.time_range)
    pd = osc.track(*args, settings=trial.settings, time_range=trial.time_range)
    assert np.isfinite(root.tau).all() and not np.allclose(root.tau, pd.tau)


def test_the_accurate_preset_is_its_documented_settings_and_the_other_keys_override_it() -> None:
    """settings['preset'] = "accurate" (Rust TrackSettings::accurate_builder) gives the same run
    as the five settings the README spells out, wherever the key stands in the dict; a key next
    to it wins; an unknown preset is refused by name (on the built-in trial: no shared data)."""
    trial = osc.demo_trial()
    args = (trial.model, trial.motion, trial.external_loads)
    spelled = {**trial.settings, "weak_direction_stiffness": 1e5, "refinement": True,
               "law_parameters": {"spring_zero": "elastic"}, "expected_wrench": "model", "foot_kp": 3e5}  # fmt: skip
    explicit = osc.track(*args, settings=spelled, time_range=trial.time_range)
    preset = osc.track(*args, settings={**trial.settings, "preset": "accurate"}, time_range=trial.time_range)
    s = preset.metrics["settings"]
    assert s == explicit.metrics["settings"]
    assert (s["weak_direction_stiffness"], s["foot_kp"], s["spring_zero_update"], s["expected_wrench"]) == (1e5, 3e5, "Elastic", "Model")
    assert s["optimal_feet_refinement"] is not None
    assert np.array_equal(preset.q, explicit.q) and np.array_equal(preset.tau, explicit.tau)
    default = osc.track(*args, settings={**trial.settings, "preset": "default"}, time_range=trial.time_range).metrics["settings"]
    assert default["optimal_feet_refinement"] is None and default["weak_direction_stiffness"] is None and default["foot_kp"] == 3e4
    overridden = osc.track(*args, settings={"preset": "accurate", **trial.settings, "foot_kp": 1e5}, time_range=trial.time_range).metrics["settings"]
    assert overridden["foot_kp"] == 1e5 and overridden["weak_direction_stiffness"] == 1e5
    with pytest.raises(osc.InputError, match=r"settings\['preset'\]: expected 'default' or 'accurate', got 'fast'"):
        osc.track(*args, settings={**trial.settings, "preset": "fast"}, time_range=trial.time_range)
