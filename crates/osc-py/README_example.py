import numpy as np
import osc_gait as osc

model = osc.Model.from_urdf("../shared/models/gait20.urdf", floating_base=True)
data = model.create_data()

q = model.neutral()                      # [x y z qx qy qz qw, 14 joint angles]
q[model.idx_q("knee_r")] = -0.6          # bend the right knee [rad]
v = np.zeros(model.nv)
a = np.zeros(model.nv)

M = osc.crba(model, data, q)                           # (nv, nv) mass matrix
h = osc.nonlinear_effects(model, data, q, v)           # (nv,) C(q, v) v + g(q)
J = osc.frame_jacobian(model, data, q, "foot_r")       # (6, nv), world axes at the frame origin
pos, rot = osc.frame_placement(model, data, q, "foot_r")

# Inverse dynamics with 400 N of ground reaction under the right foot (tau[:6]: residual base wrench):
tau = osc.rnea(model, data, q, v, a, external={"foot_r": [0, 0, 400.0, 0, 0, 0]})
print(f"nq={model.nq} nv={model.nv} M{M.shape} J{J.shape}")
print(f"right knee torque: {tau[model.idx_v('knee_r')]:.2f} N·m")
