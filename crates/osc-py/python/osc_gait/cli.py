"""The ``osc-gait`` command line: ``track``, ``id``, ``info``, ``demo`` (``osc-gait CMD --help``).

User errors (a missing or malformed file, columns that do not fit the model, a bad option) print
one line, ``osc-gait: error: ...``, on stderr and return a non-zero status: 2 for bad usage or a
part this build lacks, 1 for the rest. Anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Sequence
from typing import NoReturn

from ._commands import CliError, Lock, Unavailable, run_demo, run_id, run_info, run_track
from ._errors import InputError, ModelFileError, NumericalError, UnknownNameError
from ._progress import Progress

__all__ = ["main", "build_parser"]

PROG = "osc-gait"
USER_ERRORS = (CliError, InputError, UnknownNameError, ModelFileError, NumericalError, OSError)
"""Errors that are the input's fault. A bare ``OscError`` is an internal error: traceback."""


class _Parser(argparse.ArgumentParser):
    """argparse with its usage errors in one line (the usage itself is one ``--help`` away)."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _finite(text: str, what: str, expected: str) -> float:
    """``text`` as a finite number, else the usage error ``bad {what}: expected …``."""
    try:
        number = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"bad {what}: expected {expected}") from None
    if not math.isfinite(number):
        raise argparse.ArgumentTypeError(f"bad {what}: not a finite number")
    return number


def parse_lock(text: str) -> Lock:
    """``NAME`` (at its default) or ``NAME=VALUE`` (degrees for rotational coordinates, else m)."""
    name, sep, value = text.partition("=")
    name = name.strip()
    if not name or any(ch.isspace() for ch in name):
        raise argparse.ArgumentTypeError(f"bad coordinate name in {text!r}: expected NAME or NAME=VALUE")
    if not sep:
        return (name, None)
    return (name, _finite(value, f"value in {text!r}", "NAME=NUMBER, e.g. lumbar_extension=-18.9"))


def _belt_speed(text: str) -> float | str:
    """``--belt-speed``: a finite number (m/s) or ``estimate``."""
    return text if text == "estimate" else _finite(text, f"belt speed {text!r}", "a number (m/s) or 'estimate'")


def _add_model(p: argparse.ArgumentParser, positional: bool = False) -> None:
    if positional:
        p.add_argument("model", metavar="MODEL", help="the OpenSim model (.osim), or builtin[:HEIGHT,MASS] for the built-in one")
    else:
        p.add_argument("--model", required=True, metavar="M.osim",
                       help="the OpenSim model (.osim), or builtin[:HEIGHT,MASS] for the built-in 20-dof model (default 1.75 m, 75 kg)")  # fmt: skip
    p.add_argument(
        "--lock", action="append", default=[], type=parse_lock, metavar="NAME[=VALUE]",
        help="weld a coordinate, at VALUE (degrees for rotational coordinates, metres otherwise) or at its "
             "default; repeatable, e.g. --lock lumbar_extension --lock lumbar_bending --lock lumbar_rotation",
    )  # fmt: skip


def _add_common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--progress", action="store_true", help="report each stage's time on stderr (default: only on a terminal)")


def build_parser() -> argparse.ArgumentParser:
    return _build()[0]


def _build() -> tuple[argparse.ArgumentParser, dict[str, argparse.ArgumentParser]]:
    """The parser and its subcommands' parsers (these report unknown options in their own name)."""
    commands: dict[str, argparse.ArgumentParser] = {}

    def _subcommand(name: str, text: str, run: Callable[..., int]) -> argparse.ArgumentParser:
        p = commands[name] = sub(name, help=text, description=text)
        p.set_defaults(run=run)
        return p

    parser = _Parser(
        prog=PROG,
        description="Track measured gait (OpenSim files) with a forward-dynamic simulation and report on it.",
        epilog="Run 'osc-gait COMMAND --help' for the options of a command.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser).add_parser

    p = _subcommand("track", "track an OpenSim trial; write the results, metrics.json and a report", run_track)
    _add_model(p)
    p.add_argument("--motion", required=True, metavar="ik.mot", help="the measured coordinates (IK output, .mot/.sto)")
    p.add_argument("--loads", required=True, metavar="grf.xml", help="the ExternalLoads file (its data file is found next to it)")
    p.add_argument("--grf", metavar="grf.mot", help="a GRF data file replacing the one the loads file names")
    p.add_argument("--belt-speed", type=_belt_speed, metavar="V",
                   help="treadmill: forward velocity of the belt surface in the ground frame (m/s), e.g. -1.13, "
                        "or 'estimate' (read from the measured feet)")  # fmt: skip
    p.add_argument("--time", nargs=2, type=float, metavar=("START", "END"), help="the interval to track (s), e.g. 0.618 1.852")
    p.add_argument("--sample-rate", type=float, metavar="HZ", help="output sample rate (default: the tracker's)")
    p.add_argument("--lowpass", type=float, metavar="HZ", help="low-pass cutoff of the measured coordinates (default: the tracker's)")
    p.add_argument("--ground-height", type=float, metavar="Y", help="height of the ground plane (m; default: the tracker's)")
    p.add_argument("--law", choices=("anderson", "gerritsen", "hunt_crossley"), help="contact law (default: the tracker's)")
    p.add_argument("--sole-depth", type=float, metavar="D",
                   help="the soles below the calcn origin (m; default: the built-in model's own, else the tracker's 0.055)")  # fmt: skip
    p.add_argument("--preset", choices=("default", "accurate"),
                   help="where the settings start: the defaults, or the accurate configuration (every subject01 "
                        "joint angle within 1.9 deg RMS, about 6x the cost; README)")  # fmt: skip
    p.add_argument("--settings", metavar="FILE.json",
                   help="more osc_gait.track settings as a JSON object (e.g. {\"joint_tracking\": \"decoupled_root\", "
                        "\"sole_pairs\": [...]}); the options above override its keys")  # fmt: skip
    p.add_argument("--title", help="the report's title")
    p.add_argument("--out", required=True, metavar="DIR", help="folder for the results and the report (created)")
    _add_common(p)

    p = _subcommand("id", "inverse dynamics of a measured motion, as OpenSim's tool, to a .sto file", run_id)
    _add_model(p)
    p.add_argument("--motion", required=True, metavar="ik.mot", help="the measured coordinates (.mot/.sto)")
    p.add_argument("--loads", metavar="grf.xml", help="the ExternalLoads file (default: no external loads)")
    p.add_argument("--lowpass", type=float, default=6.0, metavar="HZ",
                   help="low-pass cutoff of the coordinates (Hz; default 6, as OpenSim's setup; 0 or less: none)")  # fmt: skip
    p.add_argument("--time", nargs=2, type=float, metavar=("START", "END"), help="the interval to report (s)")
    p.add_argument("--out", required=True, metavar="FILE.sto", help="the output storage file")
    _add_common(p)

    p = _subcommand("info", "what a model holds: coordinates, bodies, mass, what the import skipped", run_info)
    _add_model(p, positional=True)
    _add_common(p)

    p = _subcommand("demo", "track the built-in model's built-in walking trial and write its report", run_demo)
    p.add_argument("--out", default="osc-gait-demo", metavar="DIR", help="folder for the results (default: ./osc-gait-demo)")
    _add_common(p)
    return parser, commands


def _one_line(error: BaseException) -> str:
    text = " ".join(str(error).split())
    return text or type(error).__name__


def main(argv: Sequence[str] | None = None) -> int:
    """Runs ``osc-gait`` with ``argv`` (default: the process's arguments); returns the exit status."""
    try:
        parser, commands = _build()
        args, unknown = parser.parse_known_args(argv)
        if unknown:
            commands.get(args.command, parser).error(f"unrecognized arguments: {' '.join(unknown)}")
    except SystemExit as stop:  # --help (0) or a usage error, already printed in one line
        return stop.code if isinstance(stop.code, int) else 2
    progress = Progress(enabled=args.progress or sys.stderr.isatty())
    try:
        status: int = args.run(args, progress)
        return status
    except Unavailable as missing:
        print(f"{PROG}: error: {_one_line(missing)}", file=sys.stderr)
        return 2
    except USER_ERRORS as error:
        print(f"{PROG}: error: {_one_line(error)}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
