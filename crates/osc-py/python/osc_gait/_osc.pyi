"""Type stubs of the compiled module ``osc_gait._osc`` (re-exported by ``osc_gait``).

Shapes: nq = ``model.nq``, nv = ``model.nv``. Every array argument accepts what numpy reads as a
1-D array of real numbers (float64 C-contiguous arrays are read without a copy); wrong length,
shape or dtype, NaN and inf raise ``InputError``; unknown frame names ``UnknownNameError``.
Every returned array is a fresh float64 array.
"""

import os
from collections.abc import Mapping
from typing import Literal, TypeAlias, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "__version__",
    "Model",
    "Data",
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
]

__version__: str

_Array: TypeAlias = NDArray[np.float64]
"""Every array returned: float64, C-contiguous, owned by the caller."""
_Reference: TypeAlias = Literal["world_aligned", "local"]
"""Axes of Jacobians, velocities and accelerations: world axes, or the frame's own."""

@final
class Model:
    """A kinematic tree with inertias, frames and gravity; immutable and shareable."""

    @staticmethod
    def from_urdf(path: str | os.PathLike[str], floating_base: bool) -> Model:
        """Loads a URDF file; ``floating_base=True`` adds a free flyer "root_joint" (q: 7, v: 6).

        Raises ``ModelFileNotFoundError`` for a missing file, ``ModelFileError`` for an
        unreadable, malformed or unsupported one.
        """

    @staticmethod
    def from_urdf_string(text: str, floating_base: bool, origin: str = "<string>") -> Model:
        """Builds a model from URDF text; ``origin`` names it in error messages."""

    @property
    def name(self) -> str:
        """The model's name (the URDF robot name)."""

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
