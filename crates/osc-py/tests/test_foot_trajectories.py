"""osc_gait.optimal_foot_trajectories: subject01's right stride with the settings of the Rust test
`tests/opt_subject01.rs` (its figures and thresholds), the arrays' shapes and consistency, the
tables, and the settings errors."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import osc_gait as osc
from conftest import require_shared

LUMBAR = {"lumbar_extension": 0.0, "lumbar_bending": 0.0, "lumbar_rotation": 0.0}
STRIDE = (0.618, 1.852)
MASS = 72.6
# As tests/opt_subject01.rs: from the first IK sample (the contact state settles before the
# stride), the belt's ground at y = −7.5 mm, the soles levelled at foot-flat (right 0.85 s, left
# 1.45 s), the defaults otherwise (Anderson law, 600 Hz, sole depth 0.055 m, 6 Hz low-pass).
SETTINGS: dict[str, Any] = {"belt_velocity": [-1.13, 0.0, 0.0], "ground_height": -0.0075, "level_soles_at": [0.85, 1.45]}
STATUSES = {"converged", "iteration_limit", "infeasible", "stalled", "solver_failure"}
assert {s.value for s in osc.SampleStatus} == STATUSES


@pytest.fixture(scope="module")
def subject01() -> tuple[osc.Model, Path]:
    folder = require_shared("data", "opensim-gait2392")
    return osc.Model.from_osim(folder / "subject01_simbody.osim", lock=LUMBAR), folder


@pytest.fixture(scope="module")
def stride(subject01: tuple[osc.Model, Path]) -> osc.FootTrajectories:
    model, folder = subject01
    return osc.optimal_foot_trajectories(
        model, folder / "subject01_walk1_ik.mot", folder / "subject01_walk1_grf.xml", SETTINGS, time_range=(0.5, STRIDE[1])
    )


def test_shapes_and_consistency(stride: osc.FootTrajectories) -> None:
    r = stride
    n = len(r.time)
    assert n == round((STRIDE[1] - 0.5) * 600) + 1 == 812
    np.testing.assert_allclose(np.diff(r.time), 1 / 600, rtol=1e-9)
    assert r.feet == ["calcn_r", "calcn_l"] and r.law == "anderson" and r.ground_height == -0.0075
    assert r.sample_rate == 600.0 and r.wall_time > 0 and 0 < r.swing_clearance < 0.05
    for name in ["position", "measured_position", "smoothed_position", "force_residual", "moment_residual", "grf_force", "grf_cop", "grf_free_moment", "measured_grf_force", "measured_grf_cop", "measured_grf_free_moment"]:
        a = getattr(r, name)
        assert a.shape == (2, n, 3) and a.dtype == np.float64 and np.isfinite(a).all(), name
    for name in ["rotation", "measured_rotation", "smoothed_rotation"]:
        rot = getattr(r, name)
        assert rot.shape == (2, n, 3, 3), name
        np.testing.assert_allclose(rot @ rot.transpose(0, 1, 3, 2), np.broadcast_to(np.eye(3), rot.shape), atol=1e-12)
        np.testing.assert_allclose(np.linalg.det(rot), 1.0, atol=1e-12)
    for name in ["velocity", "acceleration", "deviation"]:
        a = getattr(r, name)
        assert a.shape == (2, n, 6) and np.isfinite(a).all(), name
    assert r.status.shape == (2, n) and set(np.unique(r.status)) <= STATUSES
    assert r.stance.shape == (2, n) and r.stance.dtype == np.bool_
    assert r.iterations.shape == (2, n) and r.iterations.dtype == np.int64 and (r.iterations <= 30).all()
    assert r.qp_solves.shape == (2, n) and (r.qp_solves <= r.iterations).all()  # Clarabel calls: none on subject01 (dense QPs)
    assert r.point_heights.shape == (2, n, 8) and r.point_normal_forces.shape == (2, n, 8)
    assert r.point_positions.shape == (2, n, 8, 3) and r.point_slip.shape == (2, n, 8, 3)
    # The deviations are the difference of the optimal and measured poses.
    np.testing.assert_allclose(r.deviation[..., :3], r.position - r.measured_position, atol=1e-15)
    np.testing.assert_allclose(r.position_deviation, np.linalg.norm(r.deviation[..., :3], axis=-1), rtol=1e-12)
    np.testing.assert_allclose(r.rotation_deviation, np.linalg.norm(r.deviation[..., 3:], axis=-1), rtol=1e-12)
    # In stance the residual is model minus measured; the model's GRF is the sum of its points'.
    st = r.stance
    np.testing.assert_allclose(r.force_residual[st], (r.grf_force - r.measured_grf_force)[st], atol=1e-9)
    np.testing.assert_allclose(r.point_normal_forces.sum(axis=-1), r.grf_force[..., 1], rtol=1e-9, atol=1e-9)
    # The smooth differentiation: its velocity integrates its positions (trapezoid, 1/600 s).
    dt = 1 / 600
    dp = np.diff(r.smoothed_position, axis=1)
    mid = 0.5 * (r.velocity[:, 1:, :3] + r.velocity[:, :-1, :3]) * dt
    assert np.abs(dp - mid).max() < 1e-5


def test_subject01_meets_the_rust_tests_figures(stride: osc.FootTrajectories) -> None:
    r = stride
    bw = MASS * 9.80665
    sel = r.time >= STRIDE[0] - 1e-9
    up = np.array([0.0, 1.0, 0.0])
    for f in range(2):
        stance = r.stance[f] & sel
        swing = ~r.stance[f] & sel
        force_rms = np.sqrt(np.mean(np.sum(r.force_residual[f][stance] ** 2, axis=1)))
        free = (r.grf_free_moment[f] - r.measured_grf_free_moment[f])[stance] @ up
        free_rms = np.sqrt(np.mean(free**2))
        # Force first; moments least-squares where they cannot be matched (BENCHMARKS: right
        # 0.10 N and 0.66 N·m, left 1.69 N and 0.90 N·m).
        assert force_rms <= 0.01 * bw, (f, force_rms)
        assert free_rms <= 1.0, (f, free_rms)
        assert -r.point_heights[f][stance].min() < 1e-3
        # Swing converges, with (almost) no force.
        assert (r.status[f][swing] == "converged").mean() >= 0.99
        assert np.linalg.norm(r.grf_force[f][swing], axis=1).max() < 5.0
    # Right foot flat (0.74–1.13 s) converges to the measured wrench.
    flat = (r.time >= 0.74) & (r.time <= 1.13)
    assert (r.status[0][flat] == osc.SampleStatus.CONVERGED).all()
    assert np.abs(r.force_residual[0][flat]).max() < 1e-2
    assert np.abs(r.moment_residual[0][flat]).max() < 1e-3


def test_tables_and_write(stride: osc.FootTrajectories, tmp_path: Path) -> None:
    tables = stride.tables()
    assert list(tables) == ["foot_poses.sto", "foot_rates.sto", "grf_model.sto", "grf_measured.sto", "foot_solver.sto"]
    poses = tables["foot_poses.sto"]
    np.testing.assert_array_equal(poses.time, stride.time)
    np.testing.assert_array_equal(poses.column("calcn_l_optimal_py"), stride.position[1, :, 1])
    np.testing.assert_array_equal(tables["foot_rates.sto"].column("calcn_r_velocity_wz"), stride.velocity[0, :, 5])
    np.testing.assert_array_equal(tables["grf_measured.sto"].column("calcn_r_force_vy"), stride.measured_grf_force[0, :, 1])
    codes = tables["foot_solver.sto"].column("calcn_r_status")
    names = np.array([s.value for s in osc.SampleStatus])  # the codes are the members' positions
    np.testing.assert_array_equal(names[codes.astype(int)], stride.status[0])
    paths = stride.write(tmp_path / "feet")
    assert [Path(p).name for p in paths] == list(tables)
    back = osc.io.read_storage(tmp_path / "feet" / "foot_solver.sto")
    np.testing.assert_array_equal(back.column("calcn_l_force_residual_x"), stride.force_residual[1, :, 0])


def test_inputs_as_objects_and_defaults(subject01: tuple[osc.Model, Path]) -> None:
    """A Table and an ExternalLoads give the run of the paths; without a ground height it is the
    median loaded COP height (subject01's belt at −7.5 mm)."""
    model, folder = subject01
    motion = osc.io.read_storage(folder / "subject01_walk1_ik.mot")
    loads = osc.io.read_external_loads(folder / "subject01_walk1_grf.xml")
    r = osc.optimal_foot_trajectories(model, motion, loads, {"belt_velocity": [-1.13, 0.0, 0.0], "law": "gerritsen"}, (0.9, 1.0))
    assert r.ground_height == pytest.approx(-0.0075, abs=1e-4) and r.law == "gerritsen"
    assert len(r.time) == 61 and r.time[0] == 0.9
    assert np.isfinite(r.position).all()


def test_refined_feet_are_smooth_and_keep_the_force(subject01: tuple[osc.Model, Path], stride: osc.FootTrajectories) -> None:
    """settings['refinement'] with the Anderson law's Simbody set-point rule: the feet's second
    differences in stance drop more than tenfold, the force residual stays below 1 % BW (as
    tests/opt_subject01.rs)."""
    model, folder = subject01
    settings = {**SETTINGS, "law_parameters": {"spring_zero": "elastic"}, "refinement": True}
    r = osc.optimal_foot_trajectories(model, folder / "subject01_walk1_ik.mot", folder / "subject01_walk1_grf.xml", settings, time_range=(0.5, STRIDE[1]))
    bw = MASS * 9.80665

    def shake(x: osc.FootTrajectories, f: int, stance: np.ndarray) -> float:
        return float(np.sqrt(np.mean(np.sum(np.diff(x.position[f], 2, axis=0)[stance[1:-1]] ** 2, axis=1))))

    for f in range(2):
        stance = r.stance[f] & (r.time >= STRIDE[0] - 1e-9)
        assert shake(r, f, stance) < 0.1 * shake(stride, f, stance), (f, shake(r, f, stance), shake(stride, f, stance))
        assert np.sqrt(np.mean(np.sum(r.force_residual[f][stance] ** 2, axis=1))) <= 0.01 * bw


def test_weak_directions_stay_at_the_measured_feet(subject01: tuple[osc.Model, Path]) -> None:
    """settings['weak_direction_stiffness'] (the tracker's flat soles): the stance directions the
    wrench hardly determines follow the measured pose, so the optimal feet stay nearer the
    measured ones, in position and orientation (the price, a force residual that the refinement
    takes back: BENCHMARKS.md, "Weak directions")."""
    model, folder = subject01
    flat = {"belt_velocity": [-1.13, 0.0, 0.0], "ground_height": -0.0075}
    default, weak = (
        osc.optimal_foot_trajectories(model, folder / "subject01_walk1_ik.mot", folder / "subject01_walk1_grf.xml", settings, time_range=(0.5, STRIDE[1]))
        for settings in (flat, {**flat, "weak_direction_stiffness": 1e5})
    )
    for f in range(2):
        stance = default.stance[f] & (default.time >= STRIDE[0] - 1e-9)

        def rms(a: np.ndarray, f: int = f, stance: np.ndarray = stance) -> float:
            return float(np.sqrt(np.mean(a[f][stance] ** 2)))

        near, far = rms(weak.position_deviation), rms(default.position_deviation)
        turned, turned_default = rms(weak.rotation_deviation), rms(default.rotation_deviation)
        print(f"foot {f}: stance deviation RMS {1e3 * near:.1f} mm, {np.degrees(turned):.1f}° (default {1e3 * far:.1f} mm, {np.degrees(turned_default):.1f}°)")
        assert near < 0.7 * far and turned < 0.7 * turned_default, (f, near, far, turned, turned_default)


def test_settings_errors(subject01: tuple[osc.Model, Path]) -> None:
    model, folder = subject01
    ik, grf = folder / "subject01_walk1_ik.mot", folder / "subject01_walk1_grf.xml"
    cases: list[tuple[type[Exception], str, Any]] = [
        (osc.InputError, "settings: unknown key 'belt'", {"belt": 1.0}),
        (osc.InputError, "settings['sample_rate']: expected a number, got str", {"sample_rate": "600"}),
        (osc.InputError, "settings['sole_depth']: expected a number, got bool", {"sole_depth": True}),
        (osc.InputError, "setting `sample_rate` = NaN is invalid: must be positive and finite", {"sample_rate": float("nan")}),
        (osc.InputError, "setting `max_iterations` = 0 is invalid", {"max_iterations": 0}),
        (osc.InputError, "settings['max_iterations']: expected an integer ≥ 1, got 1.5", {"max_iterations": 1.5}),
        (osc.InputError, "setting `differentiation_cutoff` = 400 is invalid", {"differentiation_cutoff": 400.0}),
        (osc.InputError, "setting `position_weight` = -1 is invalid", {"position_weight": -1.0}),
        (osc.InputError, "settings['law']: unknown contact law 'coulomb'", {"law": "coulomb"}),
        (osc.InputError, "settings['law_parameters']: unknown parameter 'radius' of the anderson law", {"law_parameters": {"radius": 0.01}}),
        (osc.InputError, "Hunt-Crossley contact law: parameter 'radius R' must be > 0", {"law": "hunt_crossley", "law_parameters": {"radius": -0.01}}),
        (osc.InputError, "settings['belt_velocity']: expected 3 numbers, got 2", {"belt_velocity": [1.0, 0.0]}),
        (osc.InputError, "settings['wrench_penalty']: expected 2 numbers, got 3", {"wrench_penalty": [1.0, 2.0, 3.0]}),
        (osc.InputError, "setting lowpass_hz = -1: must be finite and > 0", {"lowpass_hz": -1.0}),
        (osc.InputError, "setting ground_height = inf: must be finite", {"ground_height": float("inf")}),
        (osc.InputError, "settings['level_soles_at'][1]: 3 s is outside the analysed range", {"level_soles_at": [0.95, 3.0]}),
        (osc.InputError, "settings: expected a dict, got list", ["belt_velocity"]),
        (osc.InputError, "settings['refinement']: unknown field 'speed'", {"refinement": {"speed": 1.0}}),
        (osc.InputError, "settings['refinement']: expected True, None or a dict", {"refinement": "yes"}),
        (osc.InputError, "setting `refinement.moment_scale` = 0 is invalid", {"refinement": {"moment_scale": 0.0}}),
        (osc.InputError, "setting `weak_direction_stiffness` = -1 is invalid: must be positive and finite", {"weak_direction_stiffness": -1.0}),
        (osc.InputError, "settings['law_parameters']['spring_zero']: expected 'total' (METHOD §6) or 'elastic'", {"law_parameters": {"spring_zero": "simbody"}}),
    ]
    for kind, message, settings in cases:
        with pytest.raises(kind, match="^" + re.escape(message)):
            osc.optimal_foot_trajectories(model, ik, grf, settings, time_range=(0.9, 1.0))
    with pytest.raises(osc.InputError, match="time range"):
        osc.optimal_foot_trajectories(model, ik, grf, time_range=(3.0, 5.0))
    with pytest.raises(osc.ModelFileNotFoundError):
        osc.optimal_foot_trajectories(model, ik, folder / "missing_grf.xml")


def test_input_errors_without_shared_data(tmp_path: Path) -> None:
    model = osc.Model.human_lower_body()
    motion = osc.io.Table([0.0, 0.01], ["pelvis_tx"], [[0.0], [0.0]])
    urdf = osc.Model.from_urdf_string('<robot name="r"><link name="a"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>', floating_base=True)
    missing = tmp_path / "missing.xml"
    with pytest.raises(osc.InputError, match="^model: optimal_foot_trajectories needs an OpenSim-style model"):
        osc.optimal_foot_trajectories(urdf, motion, missing)
    with pytest.raises(osc.InputError, match="^motion: expected an osc_gait.io.Table or the path"):
        osc.optimal_foot_trajectories(model, 3.0, missing)  # type: ignore[arg-type]
    with pytest.raises(osc.InputError, match="^external_loads: the measured ground reactions are needed"):
        osc.optimal_foot_trajectories(model, motion, None)  # type: ignore[arg-type]
    with pytest.raises(osc.InputError, match="^settings: unknown key 'x'"):
        osc.optimal_foot_trajectories(model, motion, missing, {"x": 1})
    with pytest.raises(osc.InputError, match=re.escape("settings['sole_pairs']: expected four (forward, lateral, half_width, lift, on_toes) entries")):
        osc.optimal_foot_trajectories(model, motion, missing, {"sole_pairs": [(0.1, 0.0, 0.1, 0.0, False)]})
    with pytest.raises(osc.InputError, match="sole_pairs"):
        osc.optimal_foot_trajectories(model, motion, missing, {"sole_pairs": [(0.1, 0.0, -0.1, 0.0, False)] * 4})
    with pytest.raises(osc.InputError, match="^time_range"):
        osc.optimal_foot_trajectories(model, motion, missing, time_range=(1.0, 0.0))
    with pytest.raises(osc.ModelFileNotFoundError):
        osc.optimal_foot_trajectories(model, motion, missing)


def test_garbage_never_crashes(tmp_path: Path) -> None:
    """Odd objects in every argument and setting raise an OscError or a TypeError, nothing else
    (settings that parse stop at the missing loads file)."""
    model = osc.Model.human_lower_body()
    motion = osc.io.Table([0.0, 0.01], ["pelvis_tx"], [[0.0], [0.0]])
    missing = tmp_path / "missing.xml"
    garbage: list[Any] = [
        None, 0, -1, 1.5, float("nan"), True, "x", b"bytes", {"a": 1}, {1, 2}, object(), [], [[]], [None], [1, "a"],
        (1.0,), (1.0, 2.0), (1.0, 2.0, 3.0), np.zeros((2, 2)), np.array(1.0), np.float64(2.0), np.int64(3),
        np.zeros(3, dtype=complex), iter([1.0, 2.0]), memoryview(b"xy"), model, motion,
    ]  # fmt: skip
    keys = ["position_weight", "max_iterations", "sole_pairs", "law", "law_parameters", "belt_velocity", "max_deviation_rate", "wrench_penalty", "differentiation_cutoff", "lowpass_hz", "ground_height", "level_soles_at", "swing_clearance"]
    for g in garbage:
        calls: list[Any] = [
            lambda: osc.optimal_foot_trajectories(g, motion, missing),
            lambda: osc.optimal_foot_trajectories(model, g, missing),
            lambda: osc.optimal_foot_trajectories(model, motion, g),
            lambda: osc.optimal_foot_trajectories(model, motion, missing, g),
            lambda: osc.optimal_foot_trajectories(model, motion, missing, time_range=g),
            lambda: osc.optimal_foot_trajectories(model, motion, missing, {"law_parameters": {"shape": g}}),
        ] + [lambda key=key: osc.optimal_foot_trajectories(model, motion, missing, {key: g}) for key in keys]
        for call in calls:
            try:
                call()
            except (osc.OscError, TypeError):
                pass
