"""osc_gait.ContactModel: a foot resting under a known load at the penetration each law predicts
analytically (the static form of the Rust test `tests/contact_resting.rs`), the explicit Anderson
state, the belt, Jᵀw against the frame Jacobian, the default gait layout, and the input errors."""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np
import pytest

import osc_gait as osc

MASS = 1.2
LOAD = 600.0  # N, pressing straight down through the centre of mass
GROUND = -0.0075  # m, along −g (z up: URDF gravity)
DEPTH = 0.01  # m, the sole points below the body origin

# A free-floating 1.2 kg "foot" (centre of mass 1 cm ahead of its origin).
FOOT_URDF = """<robot name="foot"><link name="foot"><inertial><origin xyz="0.01 0 0"/><mass value="1.2"/>
<inertia ixx="4e-3" ixy="0" ixz="0" iyy="4e-3" iyz="0" izz="4e-3"/></inertial></link></robot>"""


@pytest.fixture(scope="module")
def foot() -> osc.Model:
    return osc.Model.from_urdf_string(FOOT_URDF, floating_base=True)


def sole(depth: float) -> np.ndarray:
    """Eight points symmetric about the centre of mass (x = 0.01, y = 0), `depth` below the origin."""
    return np.array([[x, y, -depth] for x in (-0.08, -0.02, 0.04, 0.10) for y in (-0.035, 0.035)])


def contact(model: osc.Model, law: Any, depth: float = DEPTH, **kw: Any) -> osc.ContactModel:
    feet = {"foot": {"frame": "foot", "points": sole(depth)}}
    return osc.ContactModel(model, law, feet=feet, ground_height=GROUND, **kw)


def q_at(model: osc.Model, height: float, depth: float = DEPTH) -> np.ndarray:
    """The foot level, its sole points `height` above the ground."""
    q = model.neutral()
    q[:3] = [0.3, -0.2, GROUND + depth + height]
    return q


def gerritsen_depth(k: float, f: float) -> float:
    """k d³ + d = F (Cardano, then Newton to full precision; the +d is gait2d's 1 N/m term −h)."""
    p, q = 1.0 / k, -f / k
    r = math.sqrt(q * q / 4 + p**3 / 27)
    d = float(np.cbrt(-q / 2 + r) + np.cbrt(-q / 2 - r))
    for _ in range(3):
        d -= (k * d**3 + d - f) / (3 * k * d**2 + 1)
    return d


def hunt_crossley_indentation(f: float) -> float:
    """A (δ² + c_f)^(3/4) (½ + ½ tanh(b_d δ)) σ_v = F by bisection on the published formula."""
    r, e, c, cf, bd, bv = 0.032, 1e6, 2.0, 1e-5, 300.0, 50.0
    k = 0.5 * e ** (2 / 3)
    a = 4 / 3 * k * math.sqrt(r * k)
    sv = 0.5 + 0.5 * math.tanh(bv * 2 / (3 * c))
    lo, hi = 0.0, 0.1
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if a * (mid * mid + cf) ** 0.75 * (0.5 + 0.5 * math.tanh(bd * mid)) * sv < f:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def predicted(law: str, per_point: float) -> tuple[float, float]:
    """(depth of the points below the origin, their predicted rest height) for each law."""
    if law == "gerritsen":
        return DEPTH, -gerritsen_depth(5e7, per_point)
    if law == "anderson":
        return DEPTH, 0.0065905 - math.log(per_point / 0.5336) / 1150.0
    radius = 0.032  # the sphere centres: the points are the centres, R above the sole
    return DEPTH - radius, radius - hunt_crossley_indentation(per_point)


@pytest.mark.parametrize("law", ["gerritsen", "anderson", "hunt_crossley"])
def test_a_foot_under_a_known_load_rests_at_the_analytic_penetration(foot: osc.Model, law: str) -> None:
    g = float(np.linalg.norm(foot.gravity))
    total = MASS * g + LOAD
    per_point = total / 8
    depth, h_star = predicted(law, per_point)
    c = contact(foot, law, depth)
    q, v = q_at(foot, h_star, depth), np.zeros(foot.nv)
    e = c.evaluate(q, v)
    np.testing.assert_allclose(e.heights, h_star, rtol=0, atol=1e-12)
    # Every point carries an eighth of the load: the law's force at the analytic height.
    np.testing.assert_allclose(e.normal_forces, per_point, rtol=1e-9)
    np.testing.assert_allclose(e.normal_force, [total], rtol=1e-9)
    # At rest there is no shear, so the ground reaction is vertical, with its COP under the
    # centre of mass, on the ground, and no free moment.
    np.testing.assert_allclose(e.tangential_forces, 0.0, atol=1e-9)
    np.testing.assert_allclose(e.grf_force, [[0.0, 0.0, total]], rtol=1e-9, atol=1e-9)
    assert e.loaded.tolist() == [True]
    np.testing.assert_allclose(e.cop, [[q[0] + 0.01, q[1], GROUND]], rtol=0, atol=1e-12)
    np.testing.assert_allclose(e.free_moment, 0.0, atol=1e-9)
    # Weight and load balanced: the generalized contact forces equal gravity plus the load's.
    data = foot.create_data()
    com = q[:3] + [0.01, 0.0, 0.0]
    load = np.r_[0.0, 0.0, -LOAD, np.cross(com - q[:3], [0.0, 0.0, -LOAD])]
    tau_static = osc.rnea(foot, data, q, v, np.zeros(foot.nv), external={"foot": load})
    np.testing.assert_allclose(e.tau, tau_static, rtol=0, atol=1e-8 * total)


def test_tau_is_the_transposed_frame_jacobian_times_the_wrench(foot: osc.Model) -> None:
    """Jᵀw against the frame Jacobian, at a tilted, moving, penetrating pose."""
    c = contact(foot, "hunt_crossley", DEPTH - 0.032)
    q = q_at(foot, -0.004, DEPTH - 0.032)
    axis = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    q[3:7] = [*np.sin(0.05) * axis, np.cos(0.05)]
    v = np.array([0.2, -0.1, -0.05, 0.3, 0.1, -0.2])
    e = c.evaluate(q, v)
    data = foot.create_data()
    jac = osc.frame_jacobian(foot, data, q, "foot")
    np.testing.assert_allclose(e.tau, jac.T @ e.foot_wrenches_at_frame[0], rtol=1e-12, atol=1e-9)
    # One body: its wrench is the foot's.
    assert foot.joint_names == ["root_joint"]
    np.testing.assert_allclose(e.body_wrenches, e.foot_wrenches, rtol=1e-14)
    # The foot wrench is the sum of the point forces, about the frame origin and the world origin.
    f = e.point_forces
    np.testing.assert_allclose(e.foot_wrenches[0, :3], f.sum(axis=0), rtol=1e-12)
    np.testing.assert_allclose(e.foot_wrenches[0, 3:], np.cross(e.point_positions, f).sum(axis=0), rtol=1e-10, atol=1e-10)
    w = e.foot_wrenches_at_frame[0]
    np.testing.assert_allclose(w[3:], np.cross(e.point_positions - e.foot_frame_origins[0], f).sum(axis=0), rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(e.point_forces, e.normal_forces[:, None] * c.ground_normal + e.tangential_forces)


def test_the_anderson_state_is_explicit_and_advances_only_when_asked(foot: osc.Model) -> None:
    c = contact(foot, "anderson")
    depth, h = predicted("anderson", 100.0)
    q, v = q_at(foot, h, depth), np.zeros(foot.nv)
    s0 = c.new_state(q)
    np.testing.assert_allclose(s0.set_points[:, 2], GROUND)
    assert len(s0) == 8 and np.all(s0.sliding == 0.0)
    # Set points 1 m behind: the shear spring wants 20 kN per point, the cap μ_s F_n binds.
    stretched = osc.ContactState(s0.set_points - [1.0, 0.0, 0.0])
    e = c.evaluate(q, v, stretched)
    assert e.saturated.all()
    np.testing.assert_allclose(e.tangential_forces[:, 0], -0.7 * e.normal_forces, rtol=1e-12)
    before = stretched.set_points.copy()
    dt = 0.01
    s1 = c.advance_state(stretched, e, dt)
    np.testing.assert_array_equal(stretched.set_points, before)  # the argument is not changed
    assert np.all(stretched.sliding == 0.0)
    # p0 = p_t + F_t/k_t (the spring alone gives the capped force), s relaxes towards 1 over τ.
    np.testing.assert_allclose(s1.set_points, e.point_positions * [1, 1, 0] + [0, 0, GROUND] + e.tangential_forces / 20000.0, atol=1e-12)
    np.testing.assert_allclose(s1.sliding, 1.0 - math.exp(-dt / 0.01), rtol=1e-12)
    # With the new state the spring gives the friction force of the new (kinetic-weighted) μ.
    e1 = c.evaluate(q, v, s1)
    mu = 0.7 - s1.sliding * (0.7 - 0.5)
    np.testing.assert_allclose(np.linalg.norm(e1.tangential_forces, axis=1), mu * e1.normal_forces, rtol=1e-9)
    # Unstretched and at rest nothing moves but the belt (none here).
    e0 = c.evaluate(q, v, s0)
    np.testing.assert_allclose(c.advance_state(s0, e0, dt).set_points, s0.set_points, atol=1e-15)
    # The default state is new_state(q), and the evaluation says which state it used.
    np.testing.assert_array_equal(c.evaluate(q, v).state.set_points, s0.set_points)


def test_belt_friction_drags_the_resting_foot(foot: osc.Model) -> None:
    belt = [-1.13, 0.0, 0.0]
    c = contact(foot, "gerritsen", belt_velocity=belt)
    np.testing.assert_allclose(c.belt_velocity, belt)
    _, h = predicted("gerritsen", 50.0)
    e = c.evaluate(q_at(foot, h), np.zeros(foot.nv))
    np.testing.assert_allclose(e.slip, np.tile([1.13, 0.0, 0.0], (8, 1)), atol=1e-12)
    # F_t = −μ F_n tanh(|w|/(2 v0)) w/|w|: along the belt, μ = 1.
    np.testing.assert_allclose(e.tangential_forces[:, 0], -e.normal_forces * math.tanh(1.13 / 0.02), rtol=1e-12)
    # The Anderson set points ride with the belt.
    a = contact(foot, "anderson", belt_velocity=belt)
    q = q_at(foot, predicted("anderson", 50.0)[1])
    s0 = a.new_state(q)
    ea = a.evaluate(q, np.zeros(foot.nv), s0)
    # The damper alone (c_t · 1.13 m/s ≈ 320 N) exceeds μ_s F_n = 35 N: the cap binds, the set
    # points jump to p_t + F_t/k_t, then ride with the belt.
    assert ea.saturated.all()
    s1 = a.advance_state(s0, ea, 1e-3)
    p_t = ea.point_positions * [1, 1, 0] + [0, 0, GROUND]
    np.testing.assert_allclose(s1.set_points, p_t + ea.tangential_forces / 20000.0 + [-1.13e-3, 0.0, 0.0], atol=1e-15)


def test_law_parameters_defaults_and_changes(foot: osc.Model) -> None:
    c = contact(foot, "anderson")
    assert c.law == "anderson"
    p = c.law_parameters
    assert p["shape"] == (0.0065905, 0.5336, 1150.0) and p["friction"] == (0.7, 0.5)
    assert p["shear_stiffness"] == 20000.0 and p["shear_viscosity"] == pytest.approx(2 * math.sqrt(20000.0))
    # shear_stiffness resets the viscosity, whatever the dict order.
    d = contact(foot, "anderson", law_parameters={"shear_viscosity": 10.0, "shear_stiffness": 1e4}).law_parameters
    assert d["shear_stiffness"] == 1e4 and d["shear_viscosity"] == 10.0
    assert contact(foot, "gerritsen").law_parameters == {
        "stiffness": 5e7,
        "damping": 0.85,
        "friction": 1.0,
        "transition_velocity": 0.01,
    }
    hc = contact(foot, "hunt_crossley", law_parameters={"radius": 0.02, "friction": [0.9, 0.8, 0.1]}).law_parameters
    assert hc["radius"] == 0.02 and hc["friction"] == (0.9, 0.8, 0.1) and hc["smoothing"] == (1e-5, 300.0, 50.0)


def test_default_gait_feet_on_the_built_in_model() -> None:
    model = osc.Model.human_lower_body()
    depth = osc.Model.human_lower_body_sole_depth()
    c = osc.ContactModel(model, "gerritsen", sole_depth=depth)
    assert c.feet == ["right", "left"] and c.foot_frames == ["calcn_r", "calcn_l"]
    assert c.npoints == 16 and c.point_feet.tolist() == [0] * 8 + [1] * 8
    assert c.point_frames == ["calcn_r"] * 6 + ["toes_r"] * 2 + ["calcn_l"] * 6 + ["toes_l"] * 2
    np.testing.assert_allclose(c.ground_normal, [0.0, 1.0, 0.0])  # OpenSim: y up
    default = {co.name: co.default_value for co in model.coordinates}
    q = np.array([default[name] for name in model.coordinate_names])
    e = c.evaluate(q, np.zeros(model.nv))
    # The default pose puts the soles on y = 0: every point on the plane.
    np.testing.assert_allclose(e.heights, 0.0, atol=1e-9)
    assert e.point_positions.shape == (16, 3) and e.foot_wrenches.shape == (2, 6) and e.tau.shape == (model.nv,)


def test_sole_pairs_lift_and_move_the_layout_points() -> None:
    """``pairs`` replaces the default layout's four pairs: a lifted heel-back pair sits its lift
    (a fraction of the heel-to-MTP length) above the sole plane, the toe pair moves forward."""
    model = osc.Model.human_lower_body()
    depth = osc.Model.human_lower_body_sole_depth()
    pairs = [(-0.05, 0.0, 0.1, 0.06, False), (0.1, 0.0, 0.12, 0.0, False), (0.9, 0.0, 0.2, 0.0, False), (1.42, 0.0, 0.12, 0.0, True)]
    feet = {"right": {"heel": "calcn_r", "toes": "toes_r", "pairs": pairs}}
    c = osc.ContactModel(model, "gerritsen", feet=feet, sole_depth=depth)
    default = osc.ContactModel(model, "gerritsen", feet={"right": {"heel": "calcn_r", "toes": "toes_r"}}, sole_depth=depth)
    q = np.array([{co.name: co.default_value for co in model.coordinates}[n] for n in model.coordinate_names])
    heights = c.evaluate(q, np.zeros(model.nv)).heights
    x = c.evaluate(q, np.zeros(model.nv)).point_positions[:, 0]
    # Heel-to-MTP length: the toes pair's default forward fraction 1.22 spans the default points.
    x0 = default.evaluate(q, np.zeros(model.nv)).point_positions[:, 0]
    length = (x0[6] - x0[0]) / (1.22 - 0.10)
    np.testing.assert_allclose(heights[:2], 0.06 * length, atol=1e-9)
    np.testing.assert_allclose(heights[2:], 0.0, atol=1e-9)
    np.testing.assert_allclose(x[6] - x[2], (1.42 - 0.1) * length, rtol=1e-6)
    assert c.point_frames == ["calcn_r"] * 6 + ["toes_r"] * 2
    bad = [(0.1, 0.0, 0.1, 0.0, False)] * 3
    with pytest.raises(osc.InputError, match=re.escape("feet['right']['pairs']: expected four (forward, lateral, half_width, lift, on_toes) entries, got 3 entries")):
        osc.ContactModel(model, feet={"right": {"heel": "calcn_r", "toes": "toes_r", "pairs": bad}})
    with pytest.raises(osc.InputError, match=re.escape("feet['right']['pairs'][3]: expected (forward, lateral, half_width, lift, on_toes)")):
        osc.ContactModel(model, feet={"right": {"heel": "calcn_r", "toes": "toes_r", "pairs": bad + [(1.0, 0.0, "wide", 0.0, True)]}})
    with pytest.raises(osc.InputError, match="pair 1: forward 0.1, lateral 0 and lift NaN must be finite"):
        osc.ContactModel(model, feet={"right": {"heel": "calcn_r", "toes": "toes_r", "pairs": [pairs[0], (0.1, 0.0, 0.1, math.nan, False), pairs[2], pairs[3]]}})
    with pytest.raises(osc.InputError, match="'pairs' goes with 'heel' and 'toes'"):
        osc.ContactModel(model, feet={"f": {"frame": "calcn_r", "points": np.zeros((1, 3)), "pairs": pairs}})


def test_contact_errors(foot: osc.Model) -> None:
    c = contact(foot, "anderson")
    q, v = q_at(foot, 0.0), np.zeros(foot.nv)
    cases: list[tuple[type[Exception], str, Any]] = [
        (osc.InputError, "q: expected length 7, got 6", lambda: c.evaluate(q[:6], v)),
        (osc.InputError, "v: element 2 is not finite (NaN)", lambda: c.evaluate(q, [0, 0, np.nan, 0, 0, 0])),
        (osc.InputError, "q: expected a 1-D array, got shape (7, 1)", lambda: c.evaluate(q[:, None], v)),
        (osc.InputError, "law: unknown contact law 'coulomb'", lambda: contact(foot, "coulomb")),
        (osc.InputError, "law_parameters: unknown parameter 'stifness' of the gerritsen law", lambda: contact(foot, "gerritsen", law_parameters={"stifness": 1.0})),
        (osc.InputError, "Gerritsen contact law: parameter 'stiffness k' must be > 0, got -1", lambda: contact(foot, "gerritsen", law_parameters={"stiffness": -1.0})),
        (osc.InputError, "law_parameters['friction']: expected 2 number(s), got 1", lambda: contact(foot, "anderson", law_parameters={"friction": 0.5})),
        (osc.InputError, "law_parameters['damping']: expected a number or a sequence of numbers, got bool", lambda: contact(foot, "gerritsen", law_parameters={"damping": True})),
        (osc.InputError, "law_parameters: expected a dict", lambda: contact(foot, "gerritsen", law_parameters=[1.0])),
        (osc.UnknownNameError, "unknown body or frame 'heel'", lambda: osc.ContactModel(foot, feet={"f": {"frame": "heel", "points": sole(0.0)}})),
        (osc.UnknownNameError, "unknown body or frame 'calcn_r'", lambda: osc.ContactModel(foot)),
        (osc.InputError, "feet['f']['points']: expected shape (n, 3), got (8, 2)", lambda: osc.ContactModel(foot, feet={"f": {"frame": "foot", "points": sole(0.0)[:, :2]}})),
        (osc.InputError, "feet['f']['bodies']: expected 8 frame names", lambda: osc.ContactModel(foot, feet={"f": {"frame": "foot", "points": sole(0.0), "bodies": ["foot"]}})),
        (osc.InputError, "feet['f']: unknown key 'toe'", lambda: osc.ContactModel(foot, feet={"f": {"heel": "foot", "toe": "foot"}})),
        (osc.InputError, "feet['f']: give either", lambda: osc.ContactModel(foot, feet={"f": {"heel": "foot"}})),
        (osc.InputError, "feet: expected a dict", lambda: osc.ContactModel(foot, feet=["foot"])),  # type: ignore[arg-type]
        (osc.InputError, "foot 'f', point 0: position", lambda: osc.ContactModel(foot, feet={"f": {"frame": "foot", "points": np.full((1, 3), np.nan)}})),
        (osc.InputError, "belt velocity [0.0, 0.0, 1.0] is not tangential", lambda: contact(foot, "gerritsen", belt_velocity=[0, 0, 1.0])),
        (osc.InputError, "default sole layout of foot 'f': sole depth NaN", lambda: osc.ContactModel(foot, feet={"f": {"heel": "foot", "toes": "foot"}}, sole_depth=math.nan)),
        (osc.InputError, "contact model: parameter 'cop_threshold' must be finite and ≥ 0, got -1", lambda: contact(foot, "gerritsen", cop_threshold=-1.0)),
        (osc.InputError, "belt_velocity: expected 3 numbers", lambda: contact(foot, "gerritsen", belt_velocity=[1.0, 0.0])),
        (osc.InputError, "ground: point [NaN, NaN, NaN] is not finite", lambda: osc.ContactModel(foot, feet={"f": {"frame": "foot", "points": sole(0.0)}}, ground_height=math.nan)),
        (osc.InputError, "contact state has 1 contact points, the contact model 8", lambda: c.evaluate(q, v, osc.ContactState(np.zeros((1, 3))))),
        (osc.InputError, "sliding: element 0 is 2 (expected a fraction in [0, 1])", lambda: osc.ContactState(np.zeros((1, 3)), [2.0])),
        (osc.InputError, "set_points: element (0, 1) is not finite (inf)", lambda: osc.ContactState([[0.0, math.inf, 0.0]])),
        (osc.InputError, "time step -0.001 must be finite and ≥ 0", lambda: c.advance_state(c.new_state(q), c.evaluate(q, v), -1e-3)),
        (osc.InputError, "evaluation: it was made by another ContactModel", lambda: c.advance_state(c.new_state(q), contact(foot, "anderson").evaluate(q, v), 1e-3)),
    ]
    for kind, message, call in cases:
        with pytest.raises(kind, match="^" + re.escape(message)):
            call()
    with pytest.raises(TypeError):
        c.advance_state(q, c.evaluate(q, v), 1e-3)  # type: ignore[arg-type]


def test_garbage_never_crashes(foot: osc.Model) -> None:
    """Odd objects in every argument raise an OscError or a TypeError, nothing else."""
    c = contact(foot, "anderson")
    q, v = q_at(foot, 0.0), np.zeros(foot.nv)
    e = c.evaluate(q, v)
    garbage: list[Any] = [
        None, 0, -1, 1.5, float("nan"), True, "x", b"bytes", {"a": 1}, {1, 2}, object(), [], [[]], [None], [1, "a"],
        (1.0,), (1.0, 2.0, 3.0), np.zeros((2, 2)), np.zeros((8, 3)), np.array(1.0), np.float64(2.0), np.int64(3),
        np.zeros(3, dtype=complex), iter([1.0, 2.0]), memoryview(b"xy"), foot, c, e,
    ]  # fmt: skip
    for g in garbage:
        calls: list[Any] = [
            lambda: osc.ContactModel(g),
            lambda: osc.ContactModel(foot, g),
            lambda: osc.ContactModel(foot, "anderson", g),
            lambda: osc.ContactModel(foot, "anderson", {"friction": g}),
            lambda: osc.ContactModel(foot, "hunt_crossley", {g: 1.0}),
            lambda: osc.ContactModel(foot, feet=g),
            lambda: osc.ContactModel(foot, feet={"f": g}),
            lambda: osc.ContactModel(foot, feet={"f": {"frame": "foot", "points": g}}),
            lambda: osc.ContactModel(foot, feet={"f": {"frame": g, "points": sole(0.0)}}),
            lambda: osc.ContactModel(foot, feet={"f": {"frame": "foot", "points": sole(0.0), "bodies": g}}),
            lambda: osc.ContactModel(foot, feet={"f": {"heel": g, "toes": "foot"}}),
            lambda: contact(foot, "gerritsen", sole_depth=g),
            lambda: contact(foot, "gerritsen", ground_height=g),
            lambda: contact(foot, "gerritsen", belt_velocity=g),
            lambda: contact(foot, "gerritsen", cop_threshold=g),
            lambda: c.evaluate(g, v),
            lambda: c.evaluate(q, g),
            lambda: c.evaluate(q, v, g),
            lambda: c.new_state(g),
            lambda: c.advance_state(g, e, 1e-3),
            lambda: c.advance_state(e.state, g, 1e-3),
            lambda: c.advance_state(e.state, e, g),
            lambda: osc.ContactState(g),
            lambda: osc.ContactState(np.zeros((8, 3)), g),
        ]
        for call in calls:  # called at once, with this g
            try:
                call()
            except (osc.OscError, TypeError):
                pass
    assert c.evaluate(q, v).normal_forces.shape == (8,)
