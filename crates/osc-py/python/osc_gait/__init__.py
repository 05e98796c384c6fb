"""osc_gait: rigid-body dynamics for gait simulation, bindings to the osc Rust core.

Load a model, make its workspace, then call the functions with both::

    import numpy as np
    import osc_gait as osc

    model = osc.Model.from_urdf("gait20.urdf", floating_base=True)
    data = model.create_data()
    q = model.neutral()
    M = osc.crba(model, data, q)                      # (nv, nv)
    J = osc.frame_jacobian(model, data, q, "foot_r")  # (6, nv)

Conventions (as Pinocchio): spatial vectors are [linear; angular]; a floating base has
q = [x y z qx qy qz qw] and v = [linear; angular] in the base frame; Jacobians, frame velocities
and bias accelerations are in world axes at the frame origin unless ``reference="local"``.
Index q and v by joint name with ``model.idx_q(name)`` and ``model.idx_v(name)``.

Arrays in: anything numpy reads as a 1-D array of real numbers; float64 contiguous arrays are
read without a copy. Arrays out: fresh float64 numpy arrays. The GIL is released during each
computation. Errors: see ``osc_gait.OscError`` and its subclasses.
"""

from __future__ import annotations

from ._errors import (
    InputError,
    ModelFileError,
    ModelFileNotFoundError,
    NumericalError,
    OscError,
    UnknownNameError,
)
from ._osc import (
    Data,
    Model,
    __version__,
    center_of_mass,
    crba,
    difference,
    forward_dynamics,
    frame_bias_acceleration,
    frame_jacobian,
    frame_placement,
    frame_velocity,
    gravity_torques,
    integrate,
    kinetic_energy,
    nonlinear_effects,
    potential_energy,
    rnea,
)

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
    "OscError",
    "InputError",
    "UnknownNameError",
    "ModelFileError",
    "ModelFileNotFoundError",
    "NumericalError",
]
