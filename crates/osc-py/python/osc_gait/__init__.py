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

OpenSim models: ``Model.from_osim(path, lock=None)`` imports an .osim file; q and v then follow
``model.coordinate_names`` (``model.coordinates`` and ``model.import_summary`` say what the file
held). ``osc_gait.io`` reads and writes storage files (.mot/.sto) as ``Table``s and reads
ExternalLoads files; ``inverse_dynamics(model, motion, external_loads)`` reproduces OpenSim's
inverse-dynamics tool::

    model = osc.Model.from_osim("subject01_simbody.osim")
    tau = osc.inverse_dynamics(model, "subject01_walk1_ik.mot", "subject01_walk1_grf.xml")
    tau.column("knee_angle_r_moment")

Contact and optimal feet: ``ContactModel(model, law="anderson")`` puts the default 8-point sole
layout on each foot and evaluates the ground's forces at ``(q, v)`` (``evaluate``; the Anderson
set points are an explicit ``ContactState``, advanced only by ``advance_state``);
``optimal_foot_trajectories(model, motion, external_loads)`` solves METHOD §5's foot poses that
reproduce the measured ground reactions::

    feet = osc.optimal_foot_trajectories(model, "subject01_walk1_ik.mot", "subject01_walk1_grf.xml",
                                         settings={"belt_velocity": [-1.13, 0.0, 0.0]})
    feet.position, feet.velocity, feet.status      # (2, n, 3), (2, n, 6), (2, n) str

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
from . import io
from ._status import SampleStatus
from ._osc import (
    ContactEvaluation,
    ContactModel,
    ContactState,
    Coordinate,
    Data,
    DemoTrial,
    FootTrajectories,
    ImportSummary,
    Model,
    TrackingResult,
    __version__,
    center_of_mass,
    crba,
    demo_trial,
    difference,
    forward_dynamics,
    frame_bias_acceleration,
    frame_jacobian,
    frame_placement,
    frame_velocity,
    gravity_torques,
    integrate,
    inverse_dynamics,
    kinetic_energy,
    nonlinear_effects,
    optimal_foot_trajectories,
    potential_energy,
    rnea,
    track,
)

__all__ = [
    "__version__",
    "Model",
    "Data",
    "Coordinate",
    "ImportSummary",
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
    "inverse_dynamics",
    "track",
    "TrackingResult",
    "demo_trial",
    "DemoTrial",
    "ContactModel",
    "ContactState",
    "ContactEvaluation",
    "optimal_foot_trajectories",
    "FootTrajectories",
    "SampleStatus",
    "io",
    "OscError",
    "InputError",
    "UnknownNameError",
    "ModelFileError",
    "ModelFileNotFoundError",
    "NumericalError",
]
