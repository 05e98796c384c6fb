"""Tracks the built-in walking trial (no files needed) and prints how close the tracked motion
comes to the trial's known truth, next to the measured (biased, noisy) coordinates.
The same task as ``examples/track_walking_trial.rs``.

    python examples/python/track_walking_trial.py [OUT_FOLDER]
"""

import sys

import numpy as np

import osc_gait as osc

trial = osc.demo_trial()
result = osc.track(trial.model, trial.motion, trial.external_loads, settings=trial.settings, time_range=trial.time_range)

# The analysed samples, and the truth (degrees) at their times.
t0, t1 = result.time_range
rows = (result.time >= t0 - 1e-9) & (result.time <= t1 + 1e-9)
names = result.coordinate_names
truth = trial.truth


def rms_vs_truth(q: np.ndarray, name: str) -> float:
    true = np.radians(np.interp(result.time[rows], truth.time, truth.column(name)))
    return float(np.degrees(np.sqrt(np.mean((q[rows, names.index(name)] - true) ** 2))))


print(f"tracked the built-in walking trial, {t0:.3f}–{t1:.3f} s, in {result.metrics['wall_time_s']['total']:.3f} s")
print(f"{'coordinate':<18} {'measured − truth':>16} {'tracked − truth':>16}")
for name in ["hip_flexion_r", "knee_angle_r", "ankle_angle_r", "hip_flexion_l", "knee_angle_l", "ankle_angle_l"]:
    print(f"{name:<18} {rms_vs_truth(result.q_reference, name):>14.2f} ° {rms_vs_truth(result.q, name):>14.2f} °")
if len(sys.argv) > 1:
    written = result.write(sys.argv[1])
    print(f"wrote {len(written)} files to {sys.argv[1]}")
