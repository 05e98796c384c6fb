"""What each ``osc-gait`` subcommand does, once ``cli`` has parsed its arguments.

The inputs are checked here before any long stage (columns of the motion against the model's
coordinates, columns of an overriding GRF file against the ExternalLoads identifiers), so that a
user error costs a second and names the file, not a failure deep in the tracker.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

import numpy as np

from . import _osc
from ._checklist import fmt, number, summary_rows
from ._errors import InputError
from ._progress import Progress
from ._results import TRUTH_FILE
from .io import ExternalLoads, Table, read_external_loads, read_storage, write_storage

__all__ = ["CliError", "Unavailable", "run_info", "run_id", "run_track", "run_demo", "load_model"]

Lock = tuple[str, float | None]


class CliError(Exception):
    """A user error found by the command line itself (exit status 1, one line)."""


class Unavailable(Exception):
    """A part of osc_gait this build does not have yet (exit status 2, one line)."""


def say(text: str = "") -> None:
    print(text, flush=True)


def warn(text: str) -> None:
    import sys

    print(f"osc-gait: warning: {text}", file=sys.stderr, flush=True)


# --- inputs -----------------------------------------------------------------------------------


BUILTIN = "builtin"


def builtin_size(path: str) -> tuple[float, float] | None:
    """(height, mass) if ``path`` names the built-in model: ``builtin`` (1.75 m, 75 kg) or
    ``builtin:HEIGHT,MASS``; None for a file."""
    if path != BUILTIN and not path.startswith(BUILTIN + ":"):
        return None
    if path == BUILTIN:
        return (1.75, 75.0)
    parts = path[len(BUILTIN) + 1 :].split(",")
    try:
        height, mass = (float(x) for x in parts)
    except ValueError:
        raise CliError(f"--model {path}: expected builtin or builtin:HEIGHT,MASS (m, kg), e.g. builtin:1.80,80") from None
    return (height, mass)


def load_model(path: str, locks: list[Lock]) -> _osc.Model:
    """The .osim model with ``locks`` welded; lock values are in the motion file's units (degrees
    for rotational coordinates, metres otherwise) and converted to the model's (rad, m). ``builtin``
    or ``builtin:HEIGHT,MASS`` is the built-in 20-dof model instead."""
    size = builtin_size(path)
    if size is not None:
        if locks:
            raise CliError("--lock: the built-in model has no coordinates to lock (it is the 20-dof model already)")
        try:
            return _osc.Model.human_lower_body(*size)
        except InputError as e:
            raise CliError(f"--model {path}: {e}") from None
    names = [name for name, _ in locks]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise CliError(f"--lock: {', '.join(twice)} given more than once")
    if not locks:
        return _osc.Model.from_osim(path)
    kinds: dict[str, str] = {}
    if any(value is not None for _, value in locks):
        kinds = {c.name: c.motion_type for c in _osc.Model.from_osim(path).coordinates}
    lock = {
        name: (math.radians(value) if kinds.get(name) == "rotational" else value) if value is not None else None
        for name, value in locks
    }
    return _osc.Model.from_osim(path, lock=lock)


def load_motion(path: str, model: _osc.Model) -> Table:
    """The motion, with a column for every free coordinate of the model (else a one-line error);
    columns naming no coordinate at all (a typo, another model's file) are reported, then ignored."""
    motion = read_storage(path)
    missing = [c for c in model.coordinate_names if c not in motion.labels]
    if missing:
        shown = ", ".join(missing[:6]) + (f" and {len(missing) - 6} more" if len(missing) > 6 else "")
        raise CliError(
            f"{path}: no column for the model's coordinate(s) {shown} (model '{model.name}'; "
            f"the file has {len(motion.labels)} columns: {', '.join(motion.labels[:6])}{', …' if len(motion.labels) > 6 else ''})"
        )
    known = {c.name for c in model.coordinates}
    stray = [label for label in motion.labels if label not in known]
    if stray:
        warn(f"{path}: ignoring column(s) that name no coordinate of model '{model.name}': {', '.join(stray)}")
    return motion


def load_loads(path: str, model: _osc.Model) -> ExternalLoads:
    loads = read_external_loads(path)
    bodies = set(model.frame_names)
    for force in loads.forces:
        if force.enabled and force.applied_to_body not in bodies:
            raise CliError(f"{path}: ExternalForce '{force.name}' is applied to '{force.applied_to_body}', a body model '{model.name}' does not have")
    return loads


def load_grf(path: str, loads: ExternalLoads) -> Table:
    """A GRF data file that replaces the one the ExternalLoads file names: it must hold the columns
    the loads' identifiers locate (OpenSim's rule: exactly three labels start with each)."""
    grf = read_storage(path)
    for force in loads.forces:
        if not force.enabled:
            continue
        for what, prefix in (("force", force.force_identifier), ("point", force.point_identifier), ("torque", force.torque_identifier)):
            if prefix is None:
                continue
            found = [label for label in grf.labels if label.startswith(prefix)]
            if len(found) != 3:
                raise CliError(
                    f"{path}: ExternalForce '{force.name}' needs three {what} columns starting with '{prefix}', "
                    f"the file has {len(found)}{': ' + ', '.join(found) if found else ''}"
                )
    return grf


def time_range(values: list[float] | None) -> tuple[float, float] | None:
    if values is None:
        return None
    t0, t1 = values
    if not (math.isfinite(t0) and math.isfinite(t1) and t0 < t1):
        raise CliError(f"--time: expected START < END (seconds), got {t0:g} {t1:g}")
    return (t0, t1)


# --- info, id ---------------------------------------------------------------------------------


def run_info(args: argparse.Namespace, progress: Progress) -> int:
    with progress.stage("reading the model"):
        model = load_model(args.model, args.lock)
    summary = model.import_summary
    g = model.gravity
    say(f"model {model.name} ({args.model})")
    say(f"  {model.nv} dofs, mass {model.total_mass:.3f} kg, gravity ({g[0]:g}, {g[1]:g}, {g[2]:g}) m/s²")
    say(f"  coordinates (units of the motion files: rotational in degrees):")
    for c in model.coordinates:
        deg = c.motion_type == "rotational"
        lo, hi = (math.degrees(v) if deg else v for v in c.range)
        unit = "°" if deg else "m"
        default = math.degrees(c.default_value) if deg else c.default_value
        state = f"dof {c.dof:2d}" if c.dof is not None else "locked"
        if c.locked_value is not None:
            value = math.degrees(c.locked_value) if deg else c.locked_value
            state += f" at {value:g} {unit}" + (" (in the file)" if c.locked_in_file else "")
        say(f"    {c.name:20s} {c.joint:16s} {c.motion_type:13s} [{lo:9.3f}, {hi:9.3f}] {unit:2s} default {default:g}  {state}")
    if summary is not None:
        frames = [f for f in model.frame_names if f != "ground"][: summary.bodies]
        say(f"  bodies ({summary.bodies}): {', '.join(frames)}")
        say(f"  joints ({len(model.joint_names)} moving): {', '.join(model.joint_names)}")
        say(f"  markers: {summary.markers} (imported as frames)")
        say("  skipped by the import:" if summary.skipped else "  skipped by the import: nothing")
        for line in summary.skipped:
            say(f"    {line}")
    return 0


def run_id(args: argparse.Namespace, progress: Progress) -> int:
    span = time_range(args.time)
    with progress.stage("reading the inputs"):
        model = load_model(args.model, args.lock)
        motion = load_motion(args.motion, model)
        loads = load_loads(args.loads, model) if args.loads else None
    lowpass = args.lowpass if args.lowpass is not None and args.lowpass > 0 else None
    with progress.stage("inverse dynamics"):
        tau = _osc.inverse_dynamics(model, motion, loads, lowpass_hz=lowpass, time_range=span)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    write_storage(out, tau)
    say(f"wrote {out}: {len(tau)} rows, {len(tau.labels)} generalized forces, {tau.time[0]:.3f}–{tau.time[-1]:.3f} s")
    return 0


# --- track, demo ------------------------------------------------------------------------------


def _tracker() -> Any:
    import osc_gait

    track = getattr(osc_gait, "track", None)
    if track is None:
        raise Unavailable("the tracker (osc_gait.track) is not available in this build of osc_gait")
    return track


def settings_file(path: str | None) -> dict[str, Any]:
    """The ``osc_gait.track`` settings in a JSON file (an object; its keys are checked by
    ``track``, which names an unknown one); ``{}`` without a file."""
    if path is None:
        return {}
    import json

    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as e:
        raise CliError(f"--settings {path}: {e.strerror or e}") from e
    try:
        value = json.loads(text)
    except json.JSONDecodeError as e:
        raise CliError(f"--settings {path}: not JSON ({e.msg} at line {e.lineno}, column {e.colno})") from e
    if not isinstance(value, dict):
        raise CliError(f"--settings {path}: expected a JSON object of track settings, got {type(value).__name__}")
    return value


def settings_from(args: argparse.Namespace) -> dict[str, Any]:
    """The settings file's, then the options' (which win)."""
    settings: dict[str, Any] = settings_file(getattr(args, "settings", None))
    size = builtin_size(args.model)
    if args.sole_depth is not None:
        settings["sole_depth"] = args.sole_depth
    elif size is not None:  # the built-in model's soles are where its default contact points go
        settings["sole_depth"] = _osc.Model.human_lower_body_sole_depth(size[0])
    if args.belt_speed == "estimate":
        settings["belt_velocity"] = "estimate"
    elif args.belt_speed is not None:
        settings["belt_velocity"] = [args.belt_speed, 0.0, 0.0]
    for key, value in (("ground_height", args.ground_height), ("sample_rate", args.sample_rate),
                       ("lowpass_hz", args.lowpass), ("law", args.law),
                       ("preset", getattr(args, "preset", None))):  # fmt: skip
        if value is not None:
            settings[key] = value
    return settings


def print_summary(metrics: dict[str, Any], out: Path, report: Path) -> None:
    span = metrics.get("time_range_s") or [math.nan, math.nan]
    say(f"tracked {metrics.get('model', '?')} over {span[0]:.3f}–{span[1]:.3f} s")
    for foot in metrics.get("feet") or []:
        pos = number((metrics.get("foot_position_rms_mm") or {}).get(foot))
        ang = number((metrics.get("foot_orientation_rms_deg") or {}).get(foot))
        bw = number((metrics.get("grf_force_rms_percent_bw") or {}).get(foot))
        say(f"  {foot}: foot tracking RMS {fmt(pos)} mm, {fmt(ang)}°; GRF error RMS {fmt(bw)} % BW")
    for label, value, criterion, verdict in summary_rows(metrics):
        say(f"  {label}: {value} — {verdict} (OpenSim: {criterion})")
    total = number((metrics.get("wall_time_s") or {}).get("total"))
    if total is not None:
        say(f"  wall time {total:.3f} s")
    say(f"results in {out}")
    say(f"report: {report}")


def run_track(args: argparse.Namespace, progress: Progress) -> int:
    span = time_range(args.time)
    track = _tracker()
    with progress.stage("reading the inputs"):
        model = load_model(args.model, args.lock)
        motion = load_motion(args.motion, model)
        loads = load_loads(args.loads, model)
        grf = load_grf(args.grf, loads) if args.grf else None
    with progress.stage("tracking"):
        result = track(model, motion, loads, settings=settings_from(args) or None, time_range=span, grf=grf)
    out = Path(args.out)
    from .report import write_report  # matplotlib is imported only by the commands that draw

    with progress.stage("writing the results and the report"):
        result.write(out)
        # The belt the run used (given, from a settings file, or estimated) places the ground.
        belt = (result.metrics.get("settings") or {}).get("belt_velocity_m_s")
        used = belt[0] if belt else (args.belt_speed if isinstance(args.belt_speed, float) else None)
        report = write_report(out, title=args.title, belt_velocity=used, ground_height=args.ground_height)
    print_summary(result.metrics, out, report)
    return 0


def truth_in_degrees(truth: Table, rotational: set[str]) -> Table:
    """The true coordinates as the result's .sto files hold them (rotational in degrees)."""
    data = truth.to_numpy().copy()
    if not truth.in_degrees:
        for j, label in enumerate(truth.labels):
            if label in rotational:
                data[:, j] = np.degrees(data[:, j])
    return Table(truth.time, truth.labels, data, name="truth", in_degrees=True)


SAGITTAL = ("hip_flexion", "knee_angle", "ankle_angle")


def say_against_truth(result: Any, truth: Table) -> None:
    """One line: the mean RMS distance from the truth of the measured and of the tracked hip,
    knee and ankle angles over the analysed range (the report has every coordinate); nothing for a
    result without the time series (a stand-in)."""
    if not all(hasattr(result, a) for a in ("time", "time_range", "coordinate_names", "q", "q_reference")):
        return
    t0, t1 = result.time_range
    rows = (result.time >= t0 - 1e-9) & (result.time <= t1 + 1e-9)
    names = [f"{c}_{s}" for c in SAGITTAL for s in ("r", "l") if f"{c}_{s}" in result.coordinate_names]
    if not names or not rows.any():
        return
    scale = 1.0 if truth.in_degrees else math.degrees(1.0)
    rms: dict[str, list[float]] = {"measured": [], "tracked": []}
    for name in names:
        j = result.coordinate_names.index(name)
        true = np.interp(result.time[rows], truth.time, truth.column(name)) * scale
        for key, q in (("measured", result.q_reference), ("tracked", result.q)):
            rms[key].append(float(np.sqrt(np.mean((np.degrees(q[rows, j]) - true) ** 2))))
    say(f"  against the truth (hip, knee, ankle flexion, mean RMS): measured {np.mean(rms['measured']):.2f}°, "
        f"tracked {np.mean(rms['tracked']):.2f}°")  # fmt: skip


def run_demo(args: argparse.Namespace, progress: Progress) -> int:
    import osc_gait

    unavailable = Unavailable("the built-in trial (osc_gait.demo_trial) is not available in this build of osc_gait")
    make_trial = getattr(osc_gait, "demo_trial", None)
    if make_trial is None:
        raise unavailable
    track = _tracker()
    with progress.stage("making the built-in model and trial"):
        trial = make_trial()
    if not all(hasattr(trial, a) for a in ("model", "motion", "external_loads", "truth", "settings")):
        raise unavailable
    with progress.stage("tracking"):
        result = track(trial.model, trial.motion, trial.external_loads, settings=trial.settings,
                       time_range=getattr(trial, "time_range", None))
    out = Path(args.out)
    belt = (trial.settings or {}).get("belt_velocity")
    from .report import write_report
    with progress.stage("writing the results and the report"):
        result.write(out)
        rotational = set((result.metrics.get("joint_angle_rms_deg") or {}).keys())
        write_storage(out / TRUTH_FILE, truth_in_degrees(trial.truth, rotational))
        report = write_report(
            out,
            title="osc-gait demo: the built-in model and walking trial",
            belt_velocity=float(belt[0]) if belt else None,
            ground_height=(trial.settings or {}).get("ground_height"),
        )
    print_summary(result.metrics, out, report)
    say_against_truth(result, trial.truth)
    return 0
