"""A plausible tracking result folder, as `TrackingResult.write` leaves it, made without the tracker:
a planar two-legged walker whose pelvis stays put as on a treadmill, so the report and the CLI can be tested
before (and independently of) the real tracker."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from osc_gait import io

FEET = ["calcn_r", "calcn_l"]
ROTATIONAL = ["pelvis_tilt", "hip_flexion_r", "knee_angle_r", "ankle_angle_r", "hip_flexion_l", "knee_angle_l", "ankle_angle_l"]
COORDINATES = [*ROTATIONAL[:1], "pelvis_tx", "pelvis_ty", *ROTATIONAL[1:]]
BODIES = [
    ("pelvis", None), ("femur_r", "pelvis"), ("tibia_r", "femur_r"), ("calcn_r", "tibia_r"), ("toes_r", "calcn_r"),
    ("femur_l", "pelvis"), ("tibia_l", "femur_l"), ("calcn_l", "tibia_l"), ("toes_l", "calcn_l"), ("torso", "pelvis"),
]  # fmt: skip
STANCE = {"calcn_r": [[0.0, 0.62]], "calcn_l": [[0.5, 1.1]]}
T0, T1 = 0.0, 1.0
XYZ = ("x", "y", "z")


def per(names: list[str], value: float | None) -> dict[str, float | None]:
    return {n: value for n in names}


def metrics() -> dict[str, Any]:
    rms = {n: 0.5 + 0.4 * i for i, n in enumerate(ROTATIONAL)}
    rms["ankle_angle_r"] = 6.0  # one coordinate beyond the checklist's 5°: "high"
    torque_r: dict[str, float | None] = {n: 0.95 for n in ROTATIONAL}
    torque_r["pelvis_tilt"] = None  # undefined (a constant): the schema allows null
    return {
        "schema_version": 1, "model": "fake_walker", "body_mass_kg": 72.6, "time_range_s": [T0, T1],
        "feet": FEET, "coordinates": COORDINATES,
        "bodies": [{"name": n, "parent": p} for n, p in BODIES], "stance": STANCE,
        "foot_position_rms_mm": per(FEET, 0.8), "foot_position_max_mm": per(FEET, 2.4),
        "foot_orientation_rms_deg": per(FEET, 0.3), "foot_orientation_max_deg": per(FEET, 1.1),
        "sliding_max_mm": per(FEET, 1.2), "set_point_sliding_max_mm": per(FEET, 0.5), "penetration_excess_max_mm": per(FEET, 0.4),
        "grf_force_rms_n": per(FEET, 11.0), "grf_force_rms_percent_bw": per(FEET, 1.5), "cop_rms_mm": per(FEET, 6.0),
        "joint_angle_rms_deg": rms, "joint_angle_max_deg": {n: 3 * v for n, v in rms.items()},
        "joint_angle_rms_stance_deg": rms, "joint_angle_max_stance_deg": {n: 2 * v for n, v in rms.items()},
        "joint_angle_rms_swing_deg": rms, "joint_angle_max_swing_deg": {n: 2.5 * v for n, v in rms.items()},
        "torque_correlation_vs_id": torque_r, "torque_rms_diff_vs_id": per(ROTATIONAL, 4.0),
        "residual_force_peak_n": {"x": 8.0, "y": 30.0, "z": 4.0}, "residual_force_rms_n": {"x": 2.0, "y": 9.0, "z": 1.0},
        "residual_moment_peak_nm": {"x": 20.0, "y": 15.0, "z": 60.0}, "residual_moment_rms_nm": {"x": 8.0, "y": 6.0, "z": 20.0},
        "wall_time_s": {"filter": 0.001, "measured_feet": 0.002, "optimal_feet": 0.01, "simulate": 0.03, "metrics": 0.001, "total": 0.044},
    }  # fmt: skip


def _write(folder: Path, name: str, t: np.ndarray, columns: dict[str, np.ndarray], degrees: bool = False) -> None:
    data = np.column_stack(list(columns.values()))
    io.write_storage(folder / name, io.Table(t, list(columns), data, name=name.removesuffix(".sto"), in_degrees=degrees))


def angles(t: np.ndarray) -> dict[str, np.ndarray]:
    w = 2 * np.pi * t / (T1 - T0)
    out = {"pelvis_tilt": 2 * np.sin(2 * w), "pelvis_tx": 0.6 + 0.01 * np.sin(w), "pelvis_ty": 0.95 + 0.02 * np.cos(2 * w)}
    for side, phase in (("r", 0.0), ("l", np.pi)):
        out[f"hip_flexion_{side}"] = 25 * np.cos(w + phase)
        out[f"knee_angle_{side}"] = -30 * (1 - np.cos(w + phase + 0.8)) / 2 - 5
        out[f"ankle_angle_{side}"] = 10 * np.sin(w + phase)
    return {n: out[n] for n in COORDINATES}


def origins(q: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Body origins of the planar walker (x forward, y up, z right)."""
    pelvis = np.stack([q["pelvis_tx"], q["pelvis_ty"], np.zeros_like(q["pelvis_tx"])], axis=1)
    points = {"pelvis": pelvis, "torso": pelvis + [-0.1, 0.08, 0.0]}
    for side, z in (("r", 0.08), ("l", -0.08)):
        hip = np.radians(q[f"hip_flexion_{side}"])
        shank = hip + np.radians(q[f"knee_angle_{side}"])
        femur = pelvis + [-0.07, -0.07, z]
        tibia = femur + 0.42 * np.stack([np.sin(hip), -np.cos(hip), 0 * hip], axis=1)
        calcn = tibia + 0.43 * np.stack([np.sin(shank), -np.cos(shank), 0 * hip], axis=1)
        points |= {f"femur_{side}": femur, f"tibia_{side}": tibia, f"calcn_{side}": calcn, f"toes_{side}": calcn + [0.18, 0.0, 0.0]}
    return {f"{b}_{c}": points[b][:, i] for b, _ in BODIES for i, c in enumerate(("px", "py", "pz"))}


def stance_mask(t: np.ndarray, foot: str) -> np.ndarray:
    return np.asarray(np.any([(t >= a) & (t <= b) for a, b in STANCE[foot]], axis=0))


def grf(t: np.ndarray, scale: float) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for foot in FEET:
        (a, b), on = STANCE[foot][0], stance_mask(t, foot)
        phase = np.clip((t - a) / (b - a), 0, 1)
        out |= {
            f"{foot}_force_vx": scale * on * 150 * np.sin(2 * np.pi * phase),
            f"{foot}_force_vy": scale * on * 750 * np.sin(np.pi * phase),
            f"{foot}_force_vz": scale * on * 30 * np.sin(np.pi * phase),
            f"{foot}_force_px": np.full_like(t, 0.6), f"{foot}_force_py": np.full_like(t, -0.0075),
            f"{foot}_force_pz": np.full_like(t, 0.08 if foot.endswith("_r") else -0.08),
        }  # fmt: skip
        out |= {f"{foot}_torque_{c}": np.zeros_like(t) for c in XYZ}
    return out


def write_fake_result(folder: Path, with_truth: bool = False) -> Path:
    """Writes the folder (created) and returns it."""
    folder.mkdir(parents=True, exist_ok=True)
    t = np.linspace(T0, T1, 101)
    measured = angles(t)
    simulated = {n: v + (0.5 * np.sin(7 * t) if n in ROTATIONAL else 0.001) for n, v in measured.items()}
    (folder / "metrics.json").write_text(json.dumps(metrics(), indent=2))
    _write(folder, "kinematics_q.sto", t, simulated, degrees=True)
    _write(folder, "reference_q.sto", t, measured, degrees=True)
    if with_truth:
        _write(folder, "truth_q.sto", t, {n: v - (1.0 if n in ROTATIONAL else 0.005) for n, v in measured.items()}, degrees=True)
    label = {n: f"{n}_force" if n in ("pelvis_tx", "pelvis_ty") else f"{n}_moment" for n in COORDINATES}
    _write(folder, "joint_torques.sto", t, {label[n]: 40 * np.sin(4 * t + i) for i, n in enumerate(COORDINATES)})
    _write(folder, "inverse_dynamics.sto", t, {label[n]: 38 * np.sin(4 * t + i + 0.05) for i, n in enumerate(COORDINATES)})
    _write(folder, "residuals.sto", t, {"FX": 8 * np.sin(5 * t), "FY": 30 * np.sin(3 * t), "FZ": 4 * np.cos(t),
                                        "MX": 20 * np.sin(t), "MY": 15 * np.cos(2 * t), "MZ": 60 * np.sin(6 * t)})  # fmt: skip
    _write(folder, "grf_measured.sto", t, grf(t, 1.0))
    _write(folder, "grf_simulated.sto", t, grf(t, 1.02))
    body = origins(simulated)
    poses = {}
    for foot in FEET:
        for kind, dx in (("measured", 0.002), ("optimal", 0.0), ("simulated", -0.001)):
            for c, key in (("px", f"{foot}_px"), ("py", f"{foot}_py"), ("pz", f"{foot}_pz")):
                poses[f"{foot}_{kind}_{c}"] = body[key] + dx
            for c in ("rx", "ry", "rz"):
                poses[f"{foot}_{kind}_{c}"] = np.zeros_like(t)
    _write(folder, "foot_poses.sto", t, poses)
    _write(folder, "body_origins.sto", t, body)
    return folder
