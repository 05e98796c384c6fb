"""Reports of a tracking run: PNG figures and ``report.md`` written into the result folder.

::

    result = osc_gait.track(model, motion, loads)
    result.write("out")
    osc_gait.report.write_report("out")   # out/report.md, out/fig1_stick_figures.png, ...

The figures are the paper's Fig 1 (stick figures with the ground and the foot paths), Fig 2
(simulated vs measured coordinates, stance shaded), Fig 3 (joint torques vs inverse dynamics),
the ground reaction forces per foot and the pelvis residuals; the tables hold every row of
METHOD §8 with verdicts against OpenSim's checklist and the project's targets (``_checklist``).
Only ``metrics.json`` is required: a figure whose files are absent is skipped with a note.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from matplotlib.figure import Figure

from . import _figures
import numpy as np

from ._checklist import fmt, metrics_markdown, number
from ._results import TRUTH_FILE, MissingFile, ResultFolder

__all__ = ["write_report", "REPORT_FILE", "FIGURES"]

REPORT_FILE = "report.md"

FIGURES: list[tuple[str, str, Callable[..., Figure]]] = [
    ("fig1_stick_figures.png", "Fig 1 — stick figures, ground and foot paths", _figures.stick_figures),
    ("fig2_joint_angles.png", "Fig 2 — joint angles, simulated vs measured", _figures.joint_angles),
    ("fig3_joint_torques.png", "Fig 3 — joint torques vs inverse dynamics", _figures.joint_torques),
    ("grf.png", "Ground reaction forces per foot", _figures.ground_reactions),
    ("residuals.png", "Pelvis residual forces and moments", _figures.residuals),
]
"""(file, caption, drawing function) of every figure, in report order."""


def _header(res: ResultFolder, title: str | None) -> list[str]:
    m = res.metrics
    span = res.time_range()
    mass = number(m.get("body_mass_kg"))
    facts = [
        f"model **{m.get('model', '?')}**",
        f"body mass {mass:.1f} kg" if mass is not None else None,
        f"interval {span[0]:.3f}–{span[1]:.3f} s" if span else None,
        f"{len(m.get('coordinates') or [])} coordinates",
        "feet " + ", ".join(res.feet()) if res.feet() else None,
    ]
    lines = [f"# {title or 'Tracking report: ' + str(m.get('model', res.path.name))}", ""]
    lines += ["; ".join(f for f in facts if f) + ".", ""]
    for foot, spans in res.stance().items():
        lines.append(f"- stance of {foot}: " + ", ".join(f"{a:.3f}–{b:.3f} s" for a, b in spans))
    return lines + [""]


def _truth_lines(res: ResultFolder) -> list[str]:
    """For a synthetic trial with a known truth: how far the measured (biased, noisy) and the
    simulated coordinates are from it, RMS over the simulated interval."""
    try:
        truth, sim, ref = res.table(TRUTH_FILE), res.table("kinematics_q.sto"), res.table("reference_q.sto")
    except MissingFile:
        return []
    lines = ["## Against the known truth", "", "| coordinate | measured − truth, RMS | simulated − truth, RMS |", "|---|---|---|"]
    for name in (n for n in sim.labels if n in truth.labels and n in ref.labels):
        true = np.interp(sim.time, truth.time, truth.column(name))
        measured = np.interp(sim.time, ref.time, ref.column(name))
        unit, scale = ("°", 1.0) if name in res.rotational() else ("mm", 1000.0)  # translations in mm
        rms = [scale * float(np.sqrt(np.mean((x - true) ** 2))) for x in (measured, sim.column(name))]
        lines.append(f"| {name} | {fmt(rms[0], 2)} {unit} | {fmt(rms[1], 2)} {unit} |")
    return lines + [""]


def write_report(
    folder: str | Path,
    title: str | None = None,
    *,
    belt_velocity: float | None = None,
    ground_height: float | None = None,
    dpi: int = 110,
) -> Path:
    """Writes the figures (PNG) and ``report.md`` into ``folder``, a ``TrackingResult.write``
    folder; returns the path of ``report.md``.

    ``belt_velocity`` (forward, m/s) and ``ground_height`` (m) place the ground in Fig 1; by
    default they are estimated from the measured feet and the centres of pressure. Raises
    ``FileNotFoundError`` when ``folder`` has no ``metrics.json``, ``ModelFileError`` when a file
    is malformed.
    """
    res = ResultFolder.open(folder)
    lines = _header(res, title)
    notes: list[str] = []
    lines += ["## Figures", ""]
    for name, caption, draw in FIGURES:
        kwargs = {"belt_velocity": belt_velocity, "ground_height": ground_height} if draw is _figures.stick_figures else {}
        try:
            figure = draw(res, **kwargs)
        except MissingFile as missing:
            notes.append(f"- {caption}: skipped, {missing}.")
            continue
        figure.savefig(res.path / name, dpi=dpi)
        lines += [f"### {caption}", "", f"![{caption}]({name})", ""]
    if notes:
        lines += ["Not drawn:", "", *notes, ""]
    lines += _truth_lines(res)
    lines += metrics_markdown(res.metrics, res.feet())
    path = res.path / REPORT_FILE
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
