import tempfile
from pathlib import Path

import osc_gait as osc
from osc_gait import io

trial = Path("../shared/data/opensim-gait2392")
lumbar = ["lumbar_extension", "lumbar_bending", "lumbar_rotation"]
model = osc.Model.from_osim(trial / "subject01_simbody.osim", lock=lumbar)  # 20 dof
motion = io.read_storage(trial / "subject01_walk1_ik.mot")  # Table: .time, .labels, .to_numpy()

# OpenSim's inverse-dynamics tool: 6 Hz low-pass, ground reactions from the ExternalLoads file
# (its data file is found next to it); columns "<coordinate>_moment" [N·m] or "_force" [N].
tau = osc.inverse_dynamics(model, motion, trial / "subject01_walk1_grf.xml", lowpass_hz=6.0, time_range=(0.5, 2.0))
io.write_storage(Path(tempfile.gettempdir()) / "subject01_id.sto", tau)  # a .sto OpenSim reads

print(f"nv={model.nv} rows={len(tau)} columns={len(tau.labels)}")
print(f"peak right knee moment: {abs(tau.column('knee_angle_r_moment')).max():.1f} N·m")
