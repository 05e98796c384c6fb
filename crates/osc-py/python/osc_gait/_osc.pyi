"""Type stubs of the compiled module ``osc_gait._osc`` (re-exported by ``osc_gait``).

Shapes: nq = ``model.nq``, nv = ``model.nv``. Every array argument accepts what numpy reads as a
1-D array of real numbers (float64 C-contiguous arrays are read without a copy); wrong length,
shape or dtype, NaN and inf raise ``InputError``; unknown frame names ``UnknownNameError``.
Every returned array is a fresh float64 array.

OpenSim: ``Model.from_osim`` (q and v follow ``coordinate_names``), ``Table`` and the file
functions (re-exported by ``osc_gait.io``), ``inverse_dynamics``. Missing files raise
``ModelFileNotFoundError``, malformed ones ``ModelFileError``.
"""

import os
from collections.abc import Iterable, Mapping, Sequence
from typing import Any, Literal, TypeAlias, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "__version__",
    "Model",
    "Data",
    "Coordinate",
    "ImportSummary",
    "Table",
    "ExternalLoads",
    "ExternalForce",
    "crba",
    "nonlinear_effects",
    "gravity_torques",
    "rnea",
    "forward_dynamics",
    "frame_placement",
    "frame_jacobian",
    "frame_velocity",
    "frame_bias_acceleration",
    "center_of_mass",
    "kinetic_energy",
    "potential_energy",
    "integrate",
    "difference",
    "read_storage",
    "write_storage",
    "read_external_loads",
    "inverse_dynamics",
    "TrackingResult",
    "track",
    "DemoTrial",
    "demo_trial",
]

__version__: str

_Array: TypeAlias = NDArray[np.float64]
"""Every array returned: float64, C-contiguous, owned by the caller."""
_Reference: TypeAlias = Literal["world_aligned", "local"]
"""Axes of Jacobians, velocities and accelerations: world axes, or the frame's own."""
_Path: TypeAlias = str | os.PathLike[str]
_Lock: TypeAlias = Mapping[str, float | None] | Iterable[str]
"""Coordinates to weld: {name: value (None: the default)}, or names (each at its default)."""

@final
class Model:
    """A kinematic tree with inertias, frames and gravity; immutable and shareable."""

    @staticmethod
    def from_urdf(path: _Path, floating_base: bool) -> Model:
        """Loads a URDF file; ``floating_base=True`` adds a free flyer "root_joint" (q: 7, v: 6).

        Raises ``ModelFileNotFoundError`` for a missing file, ``ModelFileError`` for an
        unreadable, malformed or unsupported one.
        """

    @staticmethod
    def from_urdf_string(text: str, floating_base: bool, origin: str = "<string>") -> Model:
        """Builds a model from URDF text; ``origin`` names it in error messages."""

    @staticmethod
    def from_osim(path: _Path, lock: _Lock | None = None) -> Model:
        """Loads an OpenSim 4.x model (.osim); q and v follow ``coordinate_names`` (nq == nv).

        ``lock`` welds coordinates: ``{name: value}`` [rad or m; None: the default] or a list of
        names (at their defaults); coordinates locked in the file are welded too. Muscles, other
        forces, geometry and controllers are skipped (``import_summary.skipped``).

        Raises ``ModelFileNotFoundError`` for a missing file, ``ModelFileError`` for an
        unreadable, malformed or unsupported one, ``InputError`` for a ``lock`` naming a
        coordinate the model does not have (the message lists its coordinates).
        """

    @staticmethod
    def from_osim_string(text: str, lock: _Lock | None = None, origin: str = "<string>") -> Model:
        """Builds a model from .osim text, as ``from_osim``; ``origin`` names it in error messages."""

    @staticmethod
    def human_lower_body(height: float = 1.75, mass: float = 75.0) -> Model:
        """The built-in 20-dof human lower-body model scaled to ``height`` [m] and ``mass`` [kg].

        gait2392's bodies, coordinate names, order and signs without the lumbar joint; masses and
        radii of gyration from de Leva (1996), lengths from Winter's fractions of height. It
        behaves as a model from ``from_osim``; ``pelvis_ty``'s default puts the soles on y = 0.
        Raises ``InputError`` for a height outside 1.0–2.5 m or a mass outside 20–300 kg.
        """

    @staticmethod
    def human_lower_body_sole_depth(height: float = 1.75) -> float:
        """The sole's depth below the calcn origin [m] of the built-in model of this height: the
        ``sole_depth`` that puts the default contact points on its soles."""

    @property
    def name(self) -> str:
        """The model's name (the URDF robot name, the .osim Model name)."""

    @property
    def coordinate_names(self) -> list[str]:
        """Dof names in v order: the free coordinates of an .osim model (q follows them too);
        for a URDF model the joint names ("root_joint_vx" … "root_joint_wz" for a free flyer)."""

    @property
    def coordinates(self) -> list[Coordinate]:
        """Every coordinate of the .osim file (locked ones included), in file order; [] for URDF."""

    @property
    def import_summary(self) -> ImportSummary | None:
        """What the .osim import kept, welded and skipped; None for a URDF model."""

    @property
    def nq(self) -> int:
        """Size of a configuration q."""

    @property
    def nv(self) -> int:
        """Size of a velocity v (and of a, tau and the sides of M)."""

    @property
    def joint_names(self) -> list[str]:
        """Moving joints in q/v order (fixed joints are merged; "universe" is not listed)."""

    @property
    def frame_names(self) -> list[str]:
        """Frames (one per URDF link), in model order."""

    @property
    def gravity(self) -> _Array:
        """Gravity in world axes [m/s²], shape (3,)."""

    @property
    def total_mass(self) -> float:
        """Mass of the moving bodies [kg]."""

    def idx_q(self, joint_name: str) -> int:
        """First index of the joint in q; ``UnknownNameError`` if there is no such joint."""

    def idx_v(self, joint_name: str) -> int:
        """First index of the joint in v; ``UnknownNameError`` if there is no such joint."""

    def joint_nq(self, joint_name: str) -> int:
        """Number of q entries of the joint (7 for the free flyer, 1 for revolute/prismatic)."""

    def joint_nv(self, joint_name: str) -> int:
        """Number of v entries of the joint (6 for the free flyer, 1 for revolute/prismatic)."""

    def neutral(self) -> _Array:
        """The neutral configuration, shape (nq,)."""

    def create_data(self) -> Data:
        """A new workspace for this model."""

@final
class Data:
    """The preallocated workspace of one model; pass it only with that model."""

    def __new__(cls, model: Model) -> Data: ...

_MotionType: TypeAlias = Literal["rotational", "translational", "coupled"]

@final
class Coordinate:
    """One coordinate of an .osim model, as the file defines it (read-only)."""

    @property
    def name(self) -> str:
        """The coordinate's name (in ``model.coordinate_names`` unless locked)."""

    @property
    def joint(self) -> str:
        """The joint it belongs to."""

    @property
    def default_value(self) -> float:
        """``<default_value>`` [rad or m]."""

    @property
    def range(self) -> tuple[float, float]:
        """``<range>`` (min, max) [rad or m]; (-inf, inf) when absent."""

    @property
    def clamped(self) -> bool:
        """``<clamped>`` (not enforced by osc)."""

    @property
    def locked(self) -> bool:
        """Welded in this model (locked in the file or by ``lock=``): not a dof."""

    @property
    def locked_value(self) -> float | None:
        """The value it is welded at; None if free."""

    @property
    def locked_in_file(self) -> bool:
        """``<locked>`` in the file."""

    @property
    def motion_type(self) -> _MotionType:
        """OpenSim's motion type: rotational (rad), translational (m) or coupled."""

    @property
    def dof(self) -> int | None:
        """Its index in q and v; None if locked."""

@final
class ImportSummary:
    """What an .osim import kept, welded and skipped (read-only)."""

    @property
    def skipped(self) -> list[str]:
        """Elements not imported, one line per set, e.g. "ForceSet (forces): 92 × Thelen2003Muscle"."""

    @property
    def locked(self) -> list[tuple[str, float]]:
        """The welded coordinates with their values [rad or m], in file order."""

    @property
    def bodies(self) -> int:
        """Bodies imported (ground excluded)."""

    @property
    def markers(self) -> int:
        """Markers imported (each a frame named after it)."""

@final
class Table:
    """A time series with named columns: what a storage file (.mot/.sto) holds. Immutable.

    ``time`` (n,) strictly increasing and finite [s]; ``labels`` unique names without whitespace
    (not "time"); ``data`` (n, len(labels)), rows by time. ``in_degrees``: the rotational columns
    are in degrees (values are never converted). Bad arguments raise ``InputError``.
    """

    def __new__(
        cls, time: ArrayLike, labels: Iterable[str], data: ArrayLike, name: str = "", in_degrees: bool = False
    ) -> Table: ...
    @property
    def time(self) -> _Array:
        """The times [s], shape (n,)."""

    @property
    def labels(self) -> list[str]:
        """The column labels, time excluded."""

    @property
    def name(self) -> str:
        """The table's name (a storage file's first header line; "" if none)."""

    @property
    def in_degrees(self) -> bool:
        """Whether the rotational columns are in degrees (the ``inDegrees`` header)."""

    @property
    def header(self) -> dict[str, str]:
        """The file's other ``key=value`` header entries, in file order."""

    @property
    def description(self) -> list[str]:
        """The header's free-text lines."""

    def to_numpy(self) -> _Array:
        """The data, shape (n, len(labels)), without the time column."""

    def column(self, name: str) -> _Array:
        """The column labelled ``name``, shape (n,); ``UnknownNameError`` if there is none."""

    def to_pandas(self) -> Any:
        """A ``pandas.DataFrame`` indexed by time (index name "time"), one column per label;
        ``attrs`` holds "name", "in_degrees", "header". ``ImportError`` without pandas."""

    def __len__(self) -> int:
        """Number of rows (time samples)."""

@final
class ExternalForce:
    """One ``<ExternalForce>`` of an ExternalLoads file (read-only)."""

    @property
    def name(self) -> str: ...
    @property
    def enabled(self) -> bool:
        """False when the file disables it."""

    @property
    def applied_to_body(self) -> str:
        """The body it acts on."""

    @property
    def force_expressed_in_body(self) -> str:
        """Frame of the force and torque vectors ("ground" by default)."""

    @property
    def point_expressed_in_body(self) -> str:
        """Frame of the point of application ("ground" by default)."""

    @property
    def force_identifier(self) -> str | None:
        """Prefix of the force columns (``ground_force_v`` → ``ground_force_vx/vy/vz``)."""

    @property
    def point_identifier(self) -> str | None:
        """Prefix of the point columns; None: the body's origin."""

    @property
    def torque_identifier(self) -> str | None:
        """Prefix of the torque columns; None: no torque."""

@final
class ExternalLoads:
    """An ExternalLoads file with its force data (``read_external_loads``); immutable."""

    @property
    def name(self) -> str:
        """The ``name`` attribute of ``<ExternalLoads>``."""

    @property
    def path(self) -> str:
        """The ExternalLoads file it was read from."""

    @property
    def data_path(self) -> str:
        """The data file, ``<datafile>`` resolved against the XML file's folder."""

    @property
    def forces(self) -> list[ExternalForce]:
        """The ``<ExternalForce>`` objects, in file order."""

    @property
    def data(self) -> Table:
        """The force data."""

def crba(model: Model, data: Data, q: ArrayLike) -> _Array:
    """Mass matrix M(q), shape (nv, nv)."""

def nonlinear_effects(model: Model, data: Data, q: ArrayLike, v: ArrayLike) -> _Array:
    """h(q, v) = C(q, v) v + g(q), shape (nv,)."""

def gravity_torques(model: Model, data: Data, q: ArrayLike) -> _Array:
    """g(q), shape (nv,)."""

def rnea(
    model: Model,
    data: Data,
    q: ArrayLike,
    v: ArrayLike,
    a: ArrayLike,
    external: Mapping[str, ArrayLike] | None = None,
) -> _Array:
    """Inverse dynamics tau = M a + h − Σ Jᵀ w, shape (nv,).

    ``external`` maps frame names to wrenches [fx fy fz tx ty tz] in world axes, torque about
    the frame origin, acting on the body that carries the frame (a ``dict``).
    """

def forward_dynamics(
    model: Model,
    data: Data,
    q: ArrayLike,
    v: ArrayLike,
    tau: ArrayLike,
    external: Mapping[str, ArrayLike] | None = None,
) -> _Array:
    """a = M⁻¹ (tau + Σ Jᵀ w − h), shape (nv,); ``NumericalError`` if M is not positive definite."""

def frame_placement(model: Model, data: Data, q: ArrayLike, frame: str) -> tuple[_Array, _Array]:
    """World placement of a frame: (translation (3,), rotation world_R_frame (3, 3))."""

def frame_jacobian(
    model: Model, data: Data, q: ArrayLike, frame: str, reference: _Reference = "world_aligned"
) -> _Array:
    """Frame Jacobian, shape (6, nv): [origin velocity; angular velocity] = J v."""

def frame_velocity(
    model: Model, data: Data, q: ArrayLike, v: ArrayLike, frame: str, reference: _Reference = "world_aligned"
) -> _Array:
    """Frame velocity J v, shape (6,)."""

def frame_bias_acceleration(
    model: Model, data: Data, q: ArrayLike, v: ArrayLike, frame: str, reference: _Reference = "world_aligned"
) -> _Array:
    """Bias acceleration J̇ v, shape (6,): classical origin acceleration and angular acceleration at a = 0."""

def center_of_mass(model: Model, data: Data, q: ArrayLike) -> _Array:
    """World position of the centre of mass, shape (3,)."""

def kinetic_energy(model: Model, data: Data, q: ArrayLike, v: ArrayLike) -> float:
    """½ vᵀ M v [J]."""

def potential_energy(model: Model, data: Data, q: ArrayLike) -> float:
    """−Σ mᵢ g·cᵢ [J]."""

def integrate(model: Model, data: Data, q: ArrayLike, v: ArrayLike, dt: float) -> _Array:
    """q ⊕ v·dt, shape (nq,)."""

def difference(model: Model, data: Data, q0: ArrayLike, q1: ArrayLike) -> _Array:
    """q1 ⊖ q0 (the velocity over unit time from q0 to q1), shape (nv,)."""

def read_storage(path: _Path) -> Table:
    """Reads a storage file (.mot/.sto); values as written (see ``Table.in_degrees``).

    ``ModelFileNotFoundError`` for a missing file, ``ModelFileError`` for a malformed one.
    """

def write_storage(path: _Path, table: Table) -> None:
    """Writes a storage file (OpenSim's Storage style; numbers read back bit for bit)."""

def read_external_loads(path: _Path) -> ExternalLoads:
    """Reads an ExternalLoads .xml file and its data file (relative to the XML's folder)."""

def inverse_dynamics(
    model: Model,
    motion: Table | _Path,
    external_loads: ExternalLoads | _Path | None = None,
    lowpass_hz: float | None = 6.0,
    time_range: tuple[float, float] | Sequence[float] | None = None,
) -> Table:
    """Generalized forces along a measured motion, as OpenSim's InverseDynamicsTool.

    ``model`` from ``Model.from_osim``; ``motion`` a Table or storage-file path with a column per
    free coordinate (degrees if ``in_degrees``); ``external_loads`` an ``ExternalLoads`` or the
    path of its .xml; ``lowpass_hz`` the coordinates' low-pass cutoff (None or negative: none);
    ``time_range`` (t_start, t_end) [s] to report. Returns columns ``<coordinate>_moment`` [N·m]
    or ``_force`` [N] in ``coordinate_names`` order. ``InputError`` for a URDF model, a missing
    coordinate column, loads on an unknown body, bad ``lowpass_hz``/``time_range``.
    """

@final
class TrackingResult:
    """The result of ``track``: time series, metrics (METHOD §8) and the result folder's files."""

    @property
    def time(self) -> _Array:
        """Sample times [s] (the settle time before the analysed range included)."""
    @property
    def time_range(self) -> tuple[float, float]:
        """The analysed range [s] the metrics cover."""
    @property
    def coordinate_names(self) -> list[str]: ...
    @property
    def q(self) -> _Array:
        """Simulated coordinates (n, nq), radians and metres."""
    @property
    def v(self) -> _Array:
        """Simulated velocities (n, nv)."""
    @property
    def q_reference(self) -> _Array:
        """Filtered measured coordinates (n, nq)."""
    @property
    def tau(self) -> _Array:
        """Generalized forces (n, nv); the pelvis dofs' are the residuals."""
    @property
    def residuals(self) -> _Array:
        """Pelvis residuals (n, 6): FX FY FZ [N], MX MY MZ [N·m], ground axes."""
    @property
    def feet(self) -> list[str]:
        """The foot bodies."""
    @property
    def metrics(self) -> dict[str, Any]:
        """The content of metrics.json."""
    def tables(self) -> dict[str, Table]:
        """The result's storage tables by file name."""
    def write(self, folder: _Path) -> list[str]:
        """Writes the .sto files and metrics.json into ``folder``; returns the paths."""

def track(
    model: Model,
    motion: Table | _Path,
    external_loads: ExternalLoads | _Path,
    settings: dict[str, Any] | None = None,
    time_range: tuple[float, float] | Sequence[float] | None = None,
    grf: Table | _Path | None = None,
) -> TrackingResult:
    """Tracks a measured motion: filter → measured feet → optimal feet → forward simulation
    under operational-space control → metrics.

    ``model`` from ``Model.from_osim`` (or ``Model.human_lower_body``); ``motion`` IK
    coordinates; ``external_loads`` one force per foot body (``calcn_r``, ``calcn_l``),
    expressed in ground; ``grf`` replaces the loads' data file. ``settings`` keys:
    ``belt_velocity`` [vx, vy, vz] m/s, ``ground_height`` m, ``sample_rate`` Hz, ``lowpass_hz``,
    ``law`` ("anderson", "gerritsen", "hunt_crossley"), ``sole_depth`` m, ``foot_kp`` s⁻²,
    ``substeps``. Raises ``InputError`` for inputs that do not fit, ``NumericalError`` when the
    simulation diverges (with the time and cause).
    """

@final
class DemoTrial:
    """The built-in walking trial (``data/walking_trial``): the built-in model on a 1.1 m/s
    treadmill, measured copies with documented offsets and noise, and the truth."""

    @property
    def model(self) -> Model:
        """The built-in model it was made with (``Model.human_lower_body(1.75, 75.0)``)."""
    @property
    def motion(self) -> Table:
        """Measured coordinates (degrees): truth + offsets (``biases``) + 0.3° noise."""
    @property
    def external_loads(self) -> ExternalLoads:
        """Measured ground reactions (noisy), applied to ``calcn_r`` and ``calcn_l``."""
    @property
    def truth(self) -> Table:
        """True coordinates (degrees)."""
    @property
    def truth_grf(self) -> Table:
        """True ground reactions (OpenSim GRF columns)."""
    @property
    def truth_forces(self) -> Table:
        """True generalized forces; the ``pelvis_*`` ones are the truth's residuals."""
    @property
    def time_range(self) -> tuple[float, float]:
        """The analysed stride [s]."""
    @property
    def biases(self) -> dict[str, float]:
        """The offsets added to the measured coordinates, degrees by coordinate."""
    @property
    def settings(self) -> dict[str, Any]:
        """``track`` settings that fit the trial: ``belt_velocity``, ``ground_height``, ``sole_depth``."""

def demo_trial() -> DemoTrial:
    """The built-in walking trial, compiled into the package (no files needed)::

        trial = osc_gait.demo_trial()
        result = osc_gait.track(trial.model, trial.motion, trial.external_loads,
                                settings=trial.settings, time_range=trial.time_range)
    """
