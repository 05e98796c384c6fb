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
    "ContactModel",
    "ContactState",
    "ContactEvaluation",
    "FootTrajectories",
    "optimal_foot_trajectories",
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
    def source(self) -> str | None:
        """The file the table was read from (None for a table made in Python); errors about
        its values name it."""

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
    expressed in ground; ``grf`` replaces the loads' data file. ``settings`` keys (defaults:
    the Rust ``TrackSettings``'):

    - ``preset``: "default", or "accurate" (the Rust ``TrackSettings::accurate_builder``:
      ``weak_direction_stiffness`` 1e5, ``refinement`` on, the Anderson law's ``spring_zero``
      "elastic", ``expected_wrench`` "model", ``foot_kp`` 3e5; subject01's right stride: every
      joint angle within 1.9° RMS, GRF 2.9 / 2.7 % BW, about 6× the cost). The other keys
      override it; ``law`` or ``law_parameters`` replace its law whole (give ``spring_zero``
      again to keep it);

    - data and contact: ``belt_velocity`` [vx, vy, vz] m/s or ``"estimate"`` (read from the
      measured feet: the velocity of each loaded foot's point under its COP, median; the
      metrics' ``belt_velocity_estimate`` has it for every run; with no belt given, a run whose
      loaded feet ride at more than 0.3 m/s raises ``InputError``), ``ground_height`` m (None:
      from the COP), ``sample_rate`` Hz, ``lowpass_hz`` (None: no filter), ``sole_depth`` m,
      ``sole_pairs`` (``_SolePairs``: the sole layout's four point pairs), ``level_soles``
      (bool: each sole levelled flat at its foot's foot-flat instant, the loaded sample where the
      measured foot turns slowest), ``law``
      ("anderson", "gerritsen", "hunt_crossley") and ``law_parameters`` (as ``ContactModel``'s),
      ``settle_time`` s, ``stance_threshold`` N;
    - controller: ``foot_kp`` s⁻² and ``foot_kv`` s⁻¹ (unset: 2√Kp), ``joint_kp``, ``joint_kv``,
      ``joint_tracking`` ("pd"; "decoupled"; "decoupled_root": decoupled for the pelvis dofs,
      so that the body follows the measured pelvis accelerations, PD for the joints),
      ``coordinate_gains`` {coordinate: kp or (kp, kv)},
      ``task_damping``, ``distal_joint_kp`` (the MTPs; None: the common gains),
      ``expected_wrench`` ("measured": the measured GRF fed forward, METHOD §3; "model": the
      contact model's at the current state);
    - reference and step: ``reference_load_weight``, ``reference_transition`` (window s, weight),
      ``substeps``, ``max_halvings`` (levels a step may be taken again in halves where the
      contact's normal forces leave its linearisation or it diverges; default 4, 0: never;
      ``metrics["halved_steps"]`` counts them) and ``linearisation_tolerance`` (that mismatch,
      relative to the force; default 0.25); ``refinement`` (the optimal feet's stance-wide refinement, as
      ``optimal_foot_trajectories``'), ``weak_direction_stiffness`` (experimental, as
      ``optimal_foot_trajectories``'), ``parallel`` (as ``optimal_foot_trajectories``').

    Raises ``InputError`` for inputs that do not fit (naming the key), ``NumericalError`` when the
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

_LawName: TypeAlias = Literal["gerritsen", "anderson", "hunt_crossley"]
"""The contact laws of osc-contact, each with its published defaults:

- "gerritsen": ``stiffness`` k = 5e7 N/m³, ``damping`` b = 0.85 s/m, ``friction`` μ = 1,
  ``transition_velocity`` v0 = 0.01 m/s;
- "anderson" (Simbody's ExponentialSpringForce): ``shape`` (d0, d1, d2) = (0.0065905 m, 0.5336 N,
  1150 m⁻¹), ``normal_viscosity`` 0.5 s/m, ``max_normal_force`` 1e5 N, ``shear_stiffness``
  20000 N/m, ``shear_viscosity`` 2√(k_t·1 kg) N·s/m (reset by ``shear_stiffness``), ``friction``
  (μ_s, μ_k) = (0.7, 0.5), ``sliding_time_constant`` 0.01 s, ``settle_velocity`` 0.01 m/s;
- "hunt_crossley" (smooth spheres): ``radius`` 0.032 m, ``stiffness`` 1e6 N/m², ``dissipation``
  2 s/m, ``friction`` (μ_s, μ_d, μ_v) = (0.8, 0.8, 0.5 s/m), ``transition_velocity`` 0.2 m/s,
  ``smoothing`` (c_f, b_d, b_v) = (1e-5, 300 m⁻¹, 50 s/m).
"""
_LawParameters: TypeAlias = Mapping[str, float | Sequence[float]]
"""Changes to a law's defaults, by the names above (a float, or a sequence for a group)."""
_SolePairs: TypeAlias = Sequence[tuple[float, float, float, float, bool]]
"""The sole layout's four medial–lateral point pairs (8 points), each ``(forward, lateral,
half_width, lift, on_toes)``: distance ahead of the heel body's origin, offset of the pair's centre
to the lateral side (along forward × up; the OpenSim feet mirror it on the left foot), half the
pair's width and height above the sole plane (a rounded heel or toe), all as fractions of the
heel-to-MTP length, and whether the pair is on the toes body. Default ``[(0.10, 0, 0.12, 0,
False), (0.50, 0, 0.15, 0, False), (0.90, 0, 0.20, 0, False), (1.22, 0, 0.15, 0, True)]``: a flat
sole 206 mm long on subject01."""
_Foot: TypeAlias = Mapping[str, Any]
"""A foot: ``{"heel": body, "toes": body}`` (the default 8-point sole layout, ``sole_depth`` below
the heel body's origin; the foot frame is the heel body's; ``"pairs": _SolePairs`` for another
layout, whose lateral offsets point along forward × up, the right foot's lateral side: negate
them for a left foot) or ``{"frame": name, "points": (n, 3), "bodies": [name] * n}`` (explicit points [m] in the
frames ``bodies``, default all in ``frame``)."""

@final
class ContactState:
    """The explicit contact state: each point's shear-spring set point (on the ground plane) and
    sliding fraction, used by the Anderson law (the other laws ignore it). Immutable; the next
    state is ``ContactModel.advance_state``'s result.

    ``ContactState(set_points (npoints, 3) [m], sliding (npoints,) in [0, 1] = 0)``.
    """

    def __new__(cls, set_points: ArrayLike, sliding: ArrayLike | None = None) -> ContactState: ...
    @property
    def set_points(self) -> _Array:
        """Set points [m], shape (npoints, 3), world coordinates."""
    @property
    def sliding(self) -> _Array:
        """Sliding fractions (0: sticking, μ_s; 1: sliding, μ_k), shape (npoints,)."""
    def __len__(self) -> int:
        """Number of contact points."""

@final
class ContactEvaluation:
    """One ``ContactModel.evaluate``: world axes, SI units, fresh arrays on each access.
    Per-point arrays follow the contact model's point order, per-foot arrays ``ContactModel.feet``."""

    @property
    def state(self) -> ContactState:
        """The state evaluated with (pass it to ``advance_state``)."""
    @property
    def point_positions(self) -> _Array:
        """Where each point's force acts [m], (npoints, 3) (spheres: midway between sphere and plane)."""
    @property
    def point_velocities(self) -> _Array:
        """Velocity of the body's material point there [m/s], (npoints, 3)."""
    @property
    def point_forces(self) -> _Array:
        """The ground's force on the body, F_n n + F_t [N], (npoints, 3)."""
    @property
    def normal_forces(self) -> _Array:
        """F_n [N], (npoints,)."""
    @property
    def tangential_forces(self) -> _Array:
        """F_t [N], in the ground plane, (npoints, 3)."""
    @property
    def heights(self) -> _Array:
        """Height of each body point above the plane [m] (negative: penetration), (npoints,)."""
    @property
    def normal_velocities(self) -> _Array:
        """Rate of the height [m/s], (npoints,)."""
    @property
    def slip(self) -> _Array:
        """Tangential slip relative to the belt [m/s], (npoints, 3)."""
    @property
    def saturated(self) -> NDArray[np.bool_]:
        """Anderson law: the friction cap binds, (npoints,)."""
    @property
    def body_wrenches(self) -> _Array:
        """The contact wrench [f; τ] on each moving body about the world origin, (njoints, 6),
        rows in ``Model.joint_names`` order."""
    @property
    def foot_wrenches(self) -> _Array:
        """Each foot's wrench [f; τ] about the world origin [N, N·m], (nfeet, 6)."""
    @property
    def foot_wrenches_at_frame(self) -> _Array:
        """The same about each foot frame's origin, (nfeet, 6): ``rnea(..., external={frame: w})``'s form."""
    @property
    def foot_frame_origins(self) -> _Array:
        """Each foot frame's origin [m], (nfeet, 3)."""
    @property
    def grf_force(self) -> _Array:
        """Force-plate convention: the ground's force on each foot [N], (nfeet, 3)."""
    @property
    def cop(self) -> _Array:
        """Centre of pressure on the ground plane [m], (nfeet, 3); unloaded: the points' centroid, projected."""
    @property
    def free_moment(self) -> _Array:
        """Free moment about the COP, along the normal [N·m], (nfeet, 3); zero if unloaded."""
    @property
    def normal_force(self) -> _Array:
        """n·F [N], (nfeet,)."""
    @property
    def loaded(self) -> NDArray[np.bool_]:
        """n·F above ``cop_threshold``: COP and free moment are meaningful, (nfeet,)."""
    @property
    def tau(self) -> _Array:
        """Generalized contact forces τ = Σ Jᵀ w [N·m or N], (nv,), v order."""

@final
class ContactModel:
    """Foot–ground contact of one model: a law, the ground plane (normal −g/|g|, optionally a
    moving belt) and contact points on the feet; immutable once built.

    ``law`` by name with its published defaults (see ``_LawName``), changed by
    ``law_parameters`` (the Anderson law also takes ``spring_zero``: "total", METHOD §6's
    set-point rule, default, or "elastic", Simbody's, which moves continuously with the feet).
    ``feet``: None for the two feet of an OpenSim gait model ("right" on
    ``calcn_r``/``toes_r``, "left" on ``calcn_l``/``toes_l``, the default 8-point sole layout
    ``sole_depth`` [m] below the calcaneus origin, sphere centres lifted by the radius), or a dict
    {foot name: ``_Foot``}. ``ground_height`` [m] along −g, ``belt_velocity`` [m/s] (tangential),
    ``cop_threshold`` [N]. Raises ``InputError`` for an unknown law or parameter, a value out of
    range, a belt not tangential; ``UnknownNameError`` for a body the model does not have.
    """

    def __new__(
        cls,
        model: Model,
        law: _LawName = "gerritsen",
        law_parameters: _LawParameters | None = None,
        feet: Mapping[str, _Foot] | None = None,
        sole_depth: float = 0.0,
        ground_height: float = 0.0,
        belt_velocity: ArrayLike | None = None,
        cop_threshold: float = 1.0,
    ) -> ContactModel: ...
    def new_state(self, q: ArrayLike) -> ContactState:
        """Set points at the points' current positions on the ground (no stretch), not sliding."""
    def evaluate(self, q: ArrayLike, v: ArrayLike, state: ContactState | None = None) -> ContactEvaluation:
        """The ground's forces at (q, v) with ``state`` (default ``new_state(q)``); nothing is changed."""
    def advance_state(self, state: ContactState, evaluation: ContactEvaluation, dt: float) -> ContactState:
        """The state ``dt`` [s] later, from the evaluation at the step's start (a new object).
        ``InputError`` for an evaluation of another contact model or a negative/NaN ``dt``."""
    @property
    def feet(self) -> list[str]:
        """Foot names, the order of every per-foot array."""
    @property
    def foot_frames(self) -> list[str]:
        """Each foot's reference frame."""
    @property
    def npoints(self) -> int: ...
    @property
    def point_feet(self) -> NDArray[np.int64]:
        """The foot of each point, (npoints,)."""
    @property
    def point_frames(self) -> list[str]:
        """The frame each point is given in."""
    @property
    def point_positions(self) -> _Array:
        """Each point's position in its frame [m], (npoints, 3)."""
    @property
    def law(self) -> _LawName: ...
    @property
    def law_parameters(self) -> dict[str, float | tuple[float, ...]]:
        """The law's parameters, the keys ``law_parameters`` takes."""
    @property
    def ground_point(self) -> _Array:
        """A point of the ground plane [m], (3,)."""
    @property
    def ground_normal(self) -> _Array:
        """The unit normal −g/|g|, (3,)."""
    @property
    def belt_velocity(self) -> _Array:
        """[m/s], (3,)."""
    @property
    def cop_threshold(self) -> float:
        """[N]."""

_Status: TypeAlias = Literal["converged", "iteration_limit", "infeasible", "stalled", "solver_failure"]
"""How one sample's SQP ended (``FootTrajectories.status``)."""

@final
class FootTrajectories:
    """The result of ``optimal_foot_trajectories``: per foot (first axis, ``feet``) and sample
    (second axis, ``time``), world axes, SI units; fresh arrays on each access."""

    @property
    def time(self) -> _Array:
        """Sample times [s], (n,)."""
    @property
    def feet(self) -> list[str]:
        """The foot bodies (``calcn_r``, ``calcn_l``)."""
    @property
    def law(self) -> _LawName: ...
    @property
    def ground_height(self) -> float:
        """Ground height along −g [m] (given, or the median loaded COP height)."""
    @property
    def swing_clearance(self) -> float:
        """[m]."""
    @property
    def sample_rate(self) -> float:
        """[Hz]."""
    @property
    def wall_time(self) -> float:
        """Wall time of the SQP [s]."""
    @property
    def position(self) -> _Array:
        """X_opt: the solved foot-frame origins [m], (nfeet, n, 3)."""
    @property
    def rotation(self) -> _Array:
        """X_opt's rotations world_R_foot, (nfeet, n, 3, 3)."""
    @property
    def measured_position(self) -> _Array:
        """X_exp: the measured (filtered IK) foot origins [m], (nfeet, n, 3)."""
    @property
    def measured_rotation(self) -> _Array:
        """X_exp's rotations, (nfeet, n, 3, 3)."""
    @property
    def smoothed_position(self) -> _Array:
        """The smoothing spline of X_opt (what the tracker follows) [m], (nfeet, n, 3)."""
    @property
    def smoothed_rotation(self) -> _Array:
        """Its rotations, (nfeet, n, 3, 3)."""
    @property
    def velocity(self) -> _Array:
        """[ṗ; ω] of the smooth differentiation, at the foot origin [m/s, rad/s], (nfeet, n, 6)."""
    @property
    def acceleration(self) -> _Array:
        """[p̈; ω̇] [m/s², rad/s²], (nfeet, n, 6)."""
    @property
    def deviation(self) -> _Array:
        """[p_opt − p_exp; log(R_opt R_expᵀ)] [m, rad], (nfeet, n, 6)."""
    @property
    def position_deviation(self) -> _Array:
        """|p_opt − p_exp| [m], (nfeet, n)."""
    @property
    def rotation_deviation(self) -> _Array:
        """|log(R_opt R_expᵀ)| [rad], (nfeet, n)."""
    @property
    def status(self) -> NDArray[np.str_]:
        """Each sample's ``_Status``, (nfeet, n) (the values of ``osc_gait.SampleStatus``)."""
    @property
    def stance(self) -> NDArray[np.bool_]:
        """Measured normal force above ``stance_threshold``, (nfeet, n)."""
    @property
    def iterations(self) -> NDArray[np.int64]:
        """SQP iterations, (nfeet, n)."""
    @property
    def qp_solves(self) -> NDArray[np.int64]:
        """How many of them called Clarabel (the others took the dense step), (nfeet, n)."""
    @property
    def force_residual(self) -> _Array:
        """Contact-model minus measured force [N] (swing: the model's force), (nfeet, n, 3)."""
    @property
    def moment_residual(self) -> _Array:
        """Contact-model minus measured moment about the measured COP [N·m], (nfeet, n, 3)."""
    @property
    def grf_force(self) -> _Array:
        """The contact model's force at X_opt [N], (nfeet, n, 3)."""
    @property
    def grf_cop(self) -> _Array:
        """The contact model's COP [m], (nfeet, n, 3)."""
    @property
    def grf_free_moment(self) -> _Array:
        """The contact model's free moment [N·m], (nfeet, n, 3)."""
    @property
    def measured_grf_force(self) -> _Array:
        """[N], (nfeet, n, 3)."""
    @property
    def measured_grf_cop(self) -> _Array:
        """[m], (nfeet, n, 3)."""
    @property
    def measured_grf_free_moment(self) -> _Array:
        """[N·m], (nfeet, n, 3)."""
    @property
    def point_heights(self) -> _Array:
        """Contact points' heights above the plane at X_opt [m], (nfeet, n, npoints)."""
    @property
    def point_normal_forces(self) -> _Array:
        """[N], (nfeet, n, npoints)."""
    @property
    def point_positions(self) -> _Array:
        """[m], (nfeet, n, npoints, 3)."""
    @property
    def point_slip(self) -> _Array:
        """Slip relative to the belt [m/s], (nfeet, n, npoints, 3)."""
    def tables(self) -> dict[str, Table]:
        """``foot_poses.sto``, ``foot_rates.sto``, ``grf_model.sto``, ``grf_measured.sto``,
        ``foot_solver.sto`` (status codes 0 converged, 1 iteration limit, 2 infeasible,
        3 stalled, 4 solver failure)."""
    def write(self, folder: _Path) -> list[str]:
        """Writes the tables into ``folder``; returns the paths."""

def optimal_foot_trajectories(
    model: Model,
    motion: Table | _Path,
    external_loads: ExternalLoads | _Path,
    settings: dict[str, Any] | None = None,
    time_range: tuple[float, float] | Sequence[float] | None = None,
) -> FootTrajectories:
    """METHOD §5 for a measured trial, as ``track`` computes it before simulating: measured feet
    (forward kinematics of the low-passed coordinates), the per-sample SQP that makes the contact
    model reproduce the measured GRF (stance) or keeps the sole clear (swing), and the smooth
    differentiation of X_opt.

    ``model`` from ``Model.from_osim`` (gait2392 feet ``calcn_*``/``toes_*``); ``motion`` IK
    coordinates; ``external_loads`` one force per foot body, expressed in ground (as
    ``inverse_dynamics`` takes it); ``time_range`` default the span both cover. ``settings``
    (validated by osc-opt's builder; defaults in brackets): ``position_weight`` [1 m⁻²],
    ``rotation_weight`` [0.01 rad⁻²], ``force_tolerance`` [1e-3 N], ``moment_tolerance``
    [1e-4 N·m], ``step_tolerance`` [1e-9], ``max_iterations`` [30], ``trust_radius`` [0.01 m],
    ``sample_rate`` [600 Hz], ``law`` ["anderson"], ``law_parameters``, ``belt_velocity``
    [[0, 0, 0] m/s], ``stance_threshold`` [20 N], ``swing_clearance`` [where the law gives
    0.05 N per point], ``max_position_deviation`` [0.05 m], ``max_rotation_deviation``
    [0.35 rad], ``max_deviation_rate`` [[0.2 m/s, 2 rad/s] or None], ``wrench_penalty`` [None or
    [N, N·m]], ``sole_depth`` [0.055 m], ``sole_pairs`` [``_SolePairs``, the default flat sole],
    ``differentiation_cutoff`` [20 Hz or None], ``refinement`` [None; True for the defaults, or
    a dict of ``force_scale`` [1 N], ``moment_scale`` [1 N·m], ``acceleration_scale`` [30 m/s²],
    ``deviation_scale`` [0.05 m], ``margin`` [30 samples], ``max_iterations`` [40]: all samples
    of each foot smoothed at once with the wrench kept; best with the Anderson law's
    ``spring_zero`` "elastic"], ``weak_direction_stiffness`` [None; experimental, N/m, e.g. 1e5: in stance, the directions
    of the foot pose along which the wrench changes by less than that per metre (moments at
    0.1 m, rotations at 0.1 m/rad) stay at the measured pose instead of chasing the GRF residual
    (two loaded points: the pitch about their line); nearer the measured feet, further from the
    GRF, best with ``refinement``: BENCHMARKS.md, "Weak directions"],
    ``qp_solver`` ["dense": exact dense steps, Clarabel where they do not settle; "clarabel":
    every QP by Clarabel, the same solution ~20× slower], ``parallel`` [True: a second
    thread where the work splits (each foot solved, refined and differentiated on its own
    thread; the measured feet's kinematics in two halves; in ``track``, the filter of the
    measured coordinates in two halves of them and the inverse dynamics beside the simulation),
    the same results; False for callers that already run one job per core], ``lowpass_hz`` [6 Hz or None], ``ground_height`` [None: the median loaded COP height],
    ``level_soles_at`` [None, or the times (right, left) of a foot-flat sample at which each
    sole is levelled with the ground]. Raises ``InputError`` for an unknown key, a value of the
    wrong type or out of range, inputs that do not fit (no force on a foot body, a time range
    outside the data).
    """
