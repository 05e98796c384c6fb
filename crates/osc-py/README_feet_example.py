import tempfile
from pathlib import Path

import numpy as np
import osc_gait as osc

# Contact: the built-in 20-dof model, Anderson's law with its published defaults, the default
# 8-point sole on each foot.
body = osc.Model.human_lower_body(height=1.75, mass=75.0)
contact = osc.ContactModel(body, "anderson", sole_depth=osc.Model.human_lower_body_sole_depth())
default = {c.name: c.default_value for c in body.coordinates}
q = np.array([default[name] for name in body.coordinate_names])  # soles on the ground (y = 0)
q[body.coordinate_names.index("pelvis_ty")] += 0.0027  # where each of the 16 points carries ≈ 46 N
ev = contact.evaluate(q, np.zeros(body.nv))  # per point, per foot (force, COP, free moment), tau = Jᵀw
state = contact.advance_state(ev.state, ev, 1e-3)  # the explicit set-point update
print(f"feet {contact.feet}: normal force {ev.normal_force.sum():.0f} N of weight {body.total_mass * 9.80665:.0f} N")

# Optimal foot trajectories (METHOD §5) of subject01's treadmill trial.
trial = Path("../shared/data/opensim-gait2392")
model = osc.Model.from_osim(trial / "subject01_simbody.osim", lock=["lumbar_extension", "lumbar_bending", "lumbar_rotation"])
feet = osc.optimal_foot_trajectories(
    model, trial / "subject01_walk1_ik.mot", trial / "subject01_walk1_grf.xml",
    settings={"belt_velocity": [-1.13, 0.0, 0.0]}, time_range=(0.618, 1.852),
)
feet.write(Path(tempfile.gettempdir()) / "subject01_feet")  # foot_poses.sto, grf_model.sto, ...
print(f"{feet.feet}: position {feet.position.shape}, velocity {feet.velocity.shape}")
print(f"converged: {(feet.status == 'converged').mean(axis=1).round(2)}")
