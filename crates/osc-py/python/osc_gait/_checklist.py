"""The report's metrics tables (the rows of METHOD §8) with their verdicts.

Two kinds of criteria, kept apart in the text so that a reader knows whose bar is applied:

* OpenSim's checklist for RRA ("Simulation with OpenSim – Best Practices", section "Checklist –
  Evaluating your Simulation", opensim documentation): joint-angle RMS error 2–5°, peak residual
  forces 10–25 N, RMS residual forces 5–15 N, peak residual moments 75 N·m, RMS residual moments
  50 N·m. Where it gives a range, the low end is "good" and the high end "okay". For the peak
  moments it gives one bound (75 N·m); the "good" band below 50 N·m is ours (the same figure as its
  RMS bound), so that a peak moment has three grades like the peak force.
* the project's own targets for the tracker (issue 6: feet ≤ 2 mm and ≤ 1° RMS, sliding and
  penetration ≤ 2 mm, GRF ≤ 2 % body weight, stance joint angles ≤ 10° max, torque correlation with
  inverse dynamics ≥ 0.9 for hip, knee and ankle flexion): "met" or "missed".
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

__all__ = ["Grade", "CHECKLIST", "grade", "summary_rows", "metrics_markdown"]

AXES_F = ("x", "y", "z")


@dataclass(frozen=True)
class Grade:
    """OpenSim checklist bands: value ≤ good → "good", ≤ okay → "okay", else "high"."""

    good: float
    okay: float
    unit: str

    def criterion(self) -> str:
        if self.good == self.okay:
            return f"≤ {self.good:g} {self.unit}"
        return f"≤ {self.good:g} {self.unit} good, ≤ {self.okay:g} okay"


CHECKLIST: dict[str, Grade] = {
    "residual_force_peak_n": Grade(10.0, 25.0, "N"),
    "residual_force_rms_n": Grade(5.0, 15.0, "N"),
    "residual_moment_peak_nm": Grade(50.0, 75.0, "N·m"),
    "residual_moment_rms_nm": Grade(50.0, 50.0, "N·m"),
    "joint_angle_rms_deg": Grade(2.0, 5.0, "°"),
}

# The project's targets (see the module docstring): (bound, unit, at most?).
TARGET_FOOT_POSITION_RMS_MM = 2.0
TARGET_FOOT_ORIENTATION_RMS_DEG = 1.0
TARGET_SLIDING_MM = 2.0
TARGET_PENETRATION_MM = 2.0
TARGET_GRF_PERCENT_BW = 2.0
TARGET_STANCE_MAX_DEG = 10.0
TARGET_TORQUE_CORRELATION = 0.9
FLEXION_PREFIXES = ("hip_flexion", "knee_angle", "ankle_angle")
"""The coordinates whose torque correlation with ID is held to the target."""


def number(value: Any) -> float | None:
    """A metric as a float, None when the schema left it null (undefined) or it is absent."""
    if value is None or isinstance(value, bool):
        return None
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def grade(value: float | None, bands: Grade) -> str:
    if value is None:
        return "n/a"
    return "good" if value <= bands.good else "okay" if value <= bands.okay else "high"


def target(value: float | None, bound: float, at_most: bool = True) -> str:
    if value is None:
        return "n/a"
    return "met" if (value <= bound if at_most else value >= bound) else "missed"


def fmt(value: float | None, digits: int = 2) -> str:
    return "n/a" if value is None else f"{value:.{digits}f}"


def _table(header: Iterable[str], rows: Iterable[Iterable[str]]) -> list[str]:
    header = list(header)
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return lines


def _sub(metrics: Mapping[str, Any], key: str) -> Mapping[str, Any]:
    value = metrics.get(key)
    return value if isinstance(value, Mapping) else {}


def worst(values: Mapping[str, Any]) -> tuple[str, float] | None:
    """The key with the largest known value, and that value; None when every value is undefined."""
    known = [(k, v) for k, v in ((k, number(v)) for k, v in values.items()) if v is not None]
    return max(known, key=lambda kv: kv[1]) if known else None


def summary_rows(metrics: Mapping[str, Any]) -> list[tuple[str, str, str, str]]:
    """(quantity, worst value and where, OpenSim criterion, verdict) for the checklist items."""
    items = [
        ("residual force, peak", "residual_force_peak_n", 1),
        ("residual force, RMS", "residual_force_rms_n", 1),
        ("residual moment, peak", "residual_moment_peak_nm", 1),
        ("residual moment, RMS", "residual_moment_rms_nm", 1),
        ("joint angle RMS, worst coordinate", "joint_angle_rms_deg", 2),
    ]
    rows = []
    for label, key, digits in items:
        bands = CHECKLIST[key]
        found = worst(_sub(metrics, key))
        value = found[1] if found else None
        where = f" ({found[0]})" if found else ""
        rows.append((label, f"{fmt(value, digits)} {bands.unit}{where}", bands.criterion(), grade(value, bands)))
    return rows


def _foot_rows(metrics: Mapping[str, Any], feet: list[str]) -> list[str]:
    def cell(key: str, foot: str, key2: str | None = None, check: Callable[[float | None], str] | None = None) -> str:
        value = number(_sub(metrics, key).get(foot))
        text = fmt(value)
        if key2 is not None:
            text += " / " + fmt(number(_sub(metrics, key2).get(foot)))
        return text + (f" — {check(value)}" if check else "")

    specs: list[tuple[str, str, str | None, Callable[[float | None], str] | None, str]] = [
        ("foot position error vs optimal, RMS / max (mm)", "foot_position_rms_mm", "foot_position_max_mm",
         lambda v: target(v, TARGET_FOOT_POSITION_RMS_MM), f"RMS ≤ {TARGET_FOOT_POSITION_RMS_MM:g} mm"),
        ("foot orientation error, RMS / max (°)", "foot_orientation_rms_deg", "foot_orientation_max_deg",
         lambda v: target(v, TARGET_FOOT_ORIENTATION_RMS_DEG), f"RMS ≤ {TARGET_FOOT_ORIENTATION_RMS_DEG:g}°"),
        ("sliding of loaded contact points, max (mm)", "sliding_max_mm", None,
         lambda v: target(v, TARGET_SLIDING_MM), f"≤ {TARGET_SLIDING_MM:g} mm"),
        ("of it, the shear set point's own sliding, max (mm)", "set_point_sliding_max_mm", None, None,
         "— (the rest: the shear spring's stretch)"),
        ("penetration beyond the contact law's, max (mm)", "penetration_excess_max_mm", None,
         lambda v: target(v, TARGET_PENETRATION_MM), f"≤ {TARGET_PENETRATION_MM:g} mm"),
        ("GRF force error, RMS (N / % BW)", "grf_force_rms_n", "grf_force_rms_percent_bw", None,
         f"≤ {TARGET_GRF_PERCENT_BW:g} % BW"),
        ("COP error, RMS (mm)", "cop_rms_mm", None, None, "—"),
    ]  # fmt: skip
    rows = []
    for label, key, key2, check, criterion in specs:
        cells = [cell(key, foot, key2, check) for foot in feet]
        if key == "grf_force_rms_n":  # the target is on the % BW figure, the second one
            cells = [
                c + " — " + target(number(_sub(metrics, "grf_force_rms_percent_bw").get(f)), TARGET_GRF_PERCENT_BW)
                for c, f in zip(cells, feet)
            ]
        rows.append([label, *cells, criterion])
    return _table(["quantity", *feet, "project target"], rows)


def _angle_rows(metrics: Mapping[str, Any]) -> list[str]:
    keys = [
        "joint_angle_rms_deg", "joint_angle_max_deg", "joint_angle_rms_stance_deg",
        "joint_angle_max_stance_deg", "joint_angle_rms_swing_deg", "joint_angle_max_swing_deg",
    ]  # fmt: skip
    names = list(_sub(metrics, "joint_angle_rms_deg").keys())
    rows = []
    for name in names:
        values = [number(_sub(metrics, k).get(name)) for k in keys]
        rows.append(
            [name, *(fmt(v) for v in values), grade(values[0], CHECKLIST["joint_angle_rms_deg"]),
             target(values[3], TARGET_STANCE_MAX_DEG)]
        )  # fmt: skip
    header = ["coordinate", "RMS", "max", "RMS stance", "max stance", "RMS swing", "max swing",
              f"OpenSim ({CHECKLIST['joint_angle_rms_deg'].criterion()} RMS)", f"max stance ≤ {TARGET_STANCE_MAX_DEG:g}°"]  # fmt: skip
    return _table(header, rows)


def _torque_rows(metrics: Mapping[str, Any]) -> list[str]:
    corr, diff = _sub(metrics, "torque_correlation_vs_id"), _sub(metrics, "torque_rms_diff_vs_id")
    rows = []
    for name in dict.fromkeys([*corr, *diff]):
        r = number(corr.get(name))
        held = name.startswith(FLEXION_PREFIXES)
        verdict = target(r, TARGET_TORQUE_CORRELATION, at_most=False) if held else "—"
        rows.append([name, fmt(r, 3), fmt(number(diff.get(name)), 1), verdict])
    return _table(["coordinate", "correlation r", "RMS difference (N·m)", f"r ≥ {TARGET_TORQUE_CORRELATION:g} (flexion)"], rows)


def _residual_rows(metrics: Mapping[str, Any]) -> list[str]:
    rows = []
    for kind, peak_key, rms_key, letter in [
        ("force (N)", "residual_force_peak_n", "residual_force_rms_n", "F"),
        ("moment (N·m)", "residual_moment_peak_nm", "residual_moment_rms_nm", "M"),
    ]:
        for axis in AXES_F:
            peak = number(_sub(metrics, peak_key).get(axis))
            rms = number(_sub(metrics, rms_key).get(axis))
            rows.append(
                [f"{letter}{axis.upper()} {kind}", fmt(peak, 1), grade(peak, CHECKLIST[peak_key]), fmt(rms, 1),
                 grade(rms, CHECKLIST[rms_key])]
            )  # fmt: skip
    return _table(["residual", "peak", "OpenSim (peak)", "RMS", "OpenSim (RMS)"], rows)


def metrics_markdown(metrics: Mapping[str, Any], feet: list[str]) -> list[str]:
    """The report's metrics section: the checklist at a glance, then every METHOD §8 row."""
    lines = ["## Metrics", "", "### OpenSim checklist at a glance", ""]
    lines += _table(["quantity", "worst", "OpenSim checklist (RRA)", "verdict"], [list(r) for r in summary_rows(metrics)])
    lines += ["", "### Feet and ground reaction forces", ""]
    lines += _foot_rows(metrics, feet) if feet else ["No feet in metrics.json."]
    lines += ["", "### Joint angles: simulated − measured (°)", ""]
    lines += _angle_rows(metrics)
    lines += ["", "### Joint torques vs inverse dynamics on the same data", ""]
    lines += _torque_rows(metrics)
    lines += ["", "### Pelvis residuals (RRA form, ground axes)", ""]
    lines += _residual_rows(metrics)
    wall = _sub(metrics, "wall_time_s")
    if wall:
        lines += ["", "### Cost: wall time (s)", ""]
        lines += _table(list(wall.keys()), [[fmt(number(v), 3) for v in wall.values()]])
    lines += [
        "",
        "OpenSim: the checklist for RRA of OpenSim's documentation (Simulation with OpenSim – Best Practices); "
        "the good band of the peak moment (≤ 50 N·m) is ours, the checklist gives only ≤ 75 N·m. "
        "Project targets: the tracker's acceptance criteria on subject01.",
    ]
    return lines
