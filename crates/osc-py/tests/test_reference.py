"""Every JSON of `$OSC_SHARED/reference/pinocchio/` (Pinocchio 4.1.0 values; schema in that
folder's README) against the package, through the public API only: models loaded with
`Model.from_urdf`, joints mapped by name with `idx_q`/`idx_v`, every quantity within 1e-9
relative (max|ours − theirs| / max(1, max|theirs|))."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import osc_gait as osc
from conftest import shared_dir

TOLERANCE = 1e-9
REFERENCE_DIR = shared_dir() / "reference" / "pinocchio"


def reference_files() -> list[Any]:
    files = sorted(REFERENCE_DIR.glob("*.json")) if REFERENCE_DIR.is_dir() else []
    if files:
        return files
    reason = f"no reference JSON in {REFERENCE_DIR} (set OSC_SHARED to the shared data folder)"
    return [pytest.param(None, marks=pytest.mark.skip(reason=reason))]


def rel_err(ours: Any, theirs: Any) -> float:
    a, b = np.asarray(ours, dtype=float), np.asarray(theirs, dtype=float)
    assert a.shape == b.shape, f"shape {a.shape} here, {b.shape} in the reference"
    return float(np.max(np.abs(a - b), initial=0.0) / max(1.0, float(np.max(np.abs(b), initial=0.0))))


class DofMap:
    """Pinocchio's q/v order onto ours, by joint name."""

    def __init__(self, model: osc.Model, joints: list[dict[str, Any]]) -> None:
        self.model = model
        self.joints = joints
        # perm[k_theirs] = k_ours for every dof.
        self.perm = np.full(model.nv, -1, dtype=np.intp)
        for j in joints:
            name = j["name"]
            assert model.joint_nv(name) == j["nv"], f"joint {name}: nv {j['nv']} there, {model.joint_nv(name)} here"
            iv = model.idx_v(name)
            self.perm[j["idx_v"] : j["idx_v"] + j["nv"]] = np.arange(iv, iv + j["nv"])
        assert (self.perm >= 0).all(), "the reference does not cover every dof of the model"
        assert len(set(self.perm.tolist())) == model.nv

    def q(self, theirs: list[float]) -> np.ndarray:
        q = self.model.neutral()
        for j in self.joints:
            name, iq, nq = j["name"], j["idx_q"], j["nq"]
            ours = self.model.idx_q(name)
            if nq == 2 and self.model.joint_nq(name) == 1:  # Pinocchio's continuous joint: [cos, sin]
                q[ours] = np.arctan2(theirs[iq + 1], theirs[iq])
            else:
                q[ours : ours + nq] = theirs[iq : iq + nq]
        return q

    def v(self, theirs: list[float]) -> np.ndarray:
        out = np.empty(self.model.nv)
        out[self.perm] = theirs
        return out

    def back(self, ours: np.ndarray) -> np.ndarray:
        return ours[..., self.perm]


@pytest.mark.parametrize("path", reference_files(), ids=lambda p: getattr(p, "stem", "absent"))
def test_pinocchio_reference(path: Path) -> None:
    ref = json.loads(path.read_text())
    model_file = shared_dir() / ref["model_file"]
    model = osc.Model.from_urdf(model_file, floating_base=(ref["root_joint"] == "free_flyer"))
    assert (model.nq, model.nv) == (ref["nq"], ref["nv"])
    np.testing.assert_array_equal(model.gravity, ref["gravity"])
    assert model.total_mass == pytest.approx(ref["total_mass"], rel=1e-12)
    data = model.create_data()
    dof = DofMap(model, ref["joints"])

    errors: dict[str, float] = {}

    def add(what: str, ours: Any, theirs: Any) -> None:
        errors[what] = max(errors.get(what, 0.0), rel_err(ours, theirs))

    for s in ref["samples"]:
        q, v, a = dof.q(s["q"]), dof.v(s["v"]), dof.v(s["a"])
        m = osc.crba(model, data, q)
        add("mass_matrix", m[np.ix_(dof.perm, dof.perm)], s["mass_matrix"])
        add("nle", dof.back(osc.nonlinear_effects(model, data, q, v)), s["nle"])
        add("gravity_torque", dof.back(osc.gravity_torques(model, data, q)), s["gravity_torque"])
        add("tau", dof.back(osc.rnea(model, data, q, v, a)), s["tau"])
        tau_in = dof.v(s["tau_in"])
        add("aba_acceleration", dof.back(osc.forward_dynamics(model, data, q, v, tau_in)), s["aba_acceleration"])
        add("com", osc.center_of_mass(model, data, q), s["com"])
        add("kinetic_energy", osc.kinetic_energy(model, data, q, v), s["kinetic_energy"])
        add("potential_energy", osc.potential_energy(model, data, q), s["potential_energy"])
        for frame, fk in s["frame_kinematics"].items():
            translation, rotation = osc.frame_placement(model, data, q, frame)
            add("frame translation", translation, fk["translation"])
            add("frame rotation", rotation, fk["rotation"])
            add("frame velocity", osc.frame_velocity(model, data, q, v, frame), fk["velocity"])
            add("frame jacobian", dof.back(osc.frame_jacobian(model, data, q, frame)), fk["jacobian"])
            add("frame bias", osc.frame_bias_acceleration(model, data, q, v, frame), fk["bias"])
        w = s["external_wrench"]
        external = {w["frame"]: np.array(w["wrench_world_at_frame_origin"])}
        add("tau_with_external_wrench", dof.back(osc.rnea(model, data, q, v, a, external=external)), s["tau_with_external_wrench"])

    expected = {
        "mass_matrix", "nle", "gravity_torque", "tau", "aba_acceleration", "com", "kinetic_energy",
        "potential_energy", "frame translation", "frame rotation", "frame velocity", "frame jacobian",
        "frame bias", "tau_with_external_wrench",
    }  # fmt: skip
    assert set(errors) == expected
    table = "\n".join(f"  {k:<26} {e:10.2e}  {'ok' if e <= TOLERANCE else 'FAIL'}" for k, e in sorted(errors.items()))
    print(f"\n{path.name}: largest relative error per quantity (tolerance {TOLERANCE:.0e})\n{table}")
    failed = {k: e for k, e in errors.items() if not e <= TOLERANCE}
    assert not failed, f"{path.name}: mismatches beyond {TOLERANCE:.0e}:\n{table}"
