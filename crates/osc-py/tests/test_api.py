"""Every function and attribute of the API on gait20 (and a fixed-base model): shapes, dtypes,
fresh outputs, input conversion, and the identities that tie the functions together."""

from __future__ import annotations

import threading
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import osc_gait as osc
from conftest import random_configuration, require_shared

State = tuple[np.ndarray, np.ndarray, np.ndarray]


def is_fresh_f64(x: Any, shape: tuple[int, ...]) -> bool:
    return isinstance(x, np.ndarray) and x.dtype == np.float64 and x.shape == shape and x.flags.c_contiguous


# --- Model and Data ---------------------------------------------------------------------------


def test_model_attributes(gait20: osc.Model) -> None:
    assert (gait20.nq, gait20.nv) == (21, 20)
    assert gait20.name == "gait20"
    assert gait20.joint_names[0] == "root_joint"
    assert len(gait20.joint_names) == 15
    assert {"knee_r", "knee_l", "mtp_r"} <= set(gait20.joint_names)
    assert "foot_r_fixed" not in gait20.joint_names  # fixed joints are merged
    assert {"pelvis", "foot_r", "foot_l", "toes_r", "calcn_l"} <= set(gait20.frame_names)
    assert gait20.total_mass == pytest.approx(40.928)
    g = gait20.gravity
    assert is_fresh_f64(g, (3,))
    np.testing.assert_array_equal(g, [0.0, 0.0, -9.81])
    g[2] = 0.0
    assert gait20.gravity[2] == -9.81  # a copy, not a view into the model
    assert "nq=21" in repr(gait20) and "gait20" in repr(gait20)


def test_joint_indices(gait20: osc.Model) -> None:
    assert (gait20.idx_q("root_joint"), gait20.idx_v("root_joint")) == (0, 0)
    assert (gait20.joint_nq("root_joint"), gait20.joint_nv("root_joint")) == (7, 6)
    iq = sorted(gait20.idx_q(n) for n in gait20.joint_names)
    iv = sorted(gait20.idx_v(n) for n in gait20.joint_names)
    assert iq == [0] + list(range(7, 21))
    assert iv == list(range(0, 1)) + list(range(6, 20))
    for n in gait20.joint_names[1:]:
        assert (gait20.joint_nq(n), gait20.joint_nv(n)) == (1, 1)
        assert gait20.idx_q(n) == gait20.idx_v(n) + 1


def test_neutral(gait20: osc.Model) -> None:
    q = gait20.neutral()
    assert is_fresh_f64(q, (21,))
    expected = np.zeros(21)
    expected[6] = 1.0  # qw of the free flyer
    np.testing.assert_array_equal(q, expected)
    q[0] = 5.0
    assert gait20.neutral()[0] == 0.0


def test_create_data(gait20: osc.Model) -> None:
    d1, d2, d3 = gait20.create_data(), gait20.create_data(), osc.Data(gait20)
    assert d1 is not d2
    assert isinstance(d3, osc.Data)
    assert "gait20" in repr(d1)
    q = gait20.neutral()
    np.testing.assert_array_equal(osc.crba(gait20, d1, q), osc.crba(gait20, d3, q))


def test_from_urdf_accepts_str_and_pathlike(gait20_path: Path) -> None:
    a = osc.Model.from_urdf(str(gait20_path), floating_base=True)
    b = osc.Model.from_urdf(gait20_path, True)
    assert a.nq == b.nq == 21


def test_fixed_base(gait20_path: Path) -> None:
    m = osc.Model.from_urdf(gait20_path, floating_base=False)
    assert (m.nq, m.nv) == (14, 14)
    assert "root_joint" not in m.joint_names
    d = m.create_data()
    q = m.neutral()
    assert osc.crba(m, d, q).shape == (14, 14)
    assert osc.frame_jacobian(m, d, q, "foot_r").shape == (6, 14)


def test_from_urdf_string(gait20_path: Path) -> None:
    m = osc.Model.from_urdf_string(gait20_path.read_text(), floating_base=True)
    assert (m.nq, m.nv) == (21, 20)
    tiny = """<robot name="pendulum">
      <link name="base"/>
      <link name="bob"><inertial><origin xyz="0 0 -1"/><mass value="2"/>
        <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
      <joint name="swing" type="revolute"><parent link="base"/><child link="bob"/>
        <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    </robot>"""
    p = osc.Model.from_urdf_string(tiny, floating_base=False, origin="pendulum.urdf")
    assert (p.nq, p.nv, p.joint_names) == (1, 1, ["swing"])
    d = p.create_data()
    q = np.array([0.3])
    np.testing.assert_allclose(osc.crba(p, d, q), [[2.0]], rtol=1e-14)  # m l²
    np.testing.assert_allclose(osc.gravity_torques(p, d, q), [2 * 9.81 * np.sin(0.3)], rtol=1e-14)
    np.testing.assert_allclose(osc.potential_energy(p, d, q), 2 * 9.81 * -np.cos(0.3), rtol=1e-14)


# --- the computations -------------------------------------------------------------------------


def test_crba(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, _, _ = state
    m = osc.crba(gait20, data, q)
    assert is_fresh_f64(m, (20, 20))
    np.testing.assert_allclose(m, m.T, rtol=0, atol=1e-12)
    assert np.linalg.eigvalsh(m).min() > 0
    np.testing.assert_allclose(np.diag(m)[:3], gait20.total_mass, rtol=1e-12)
    m2 = osc.crba(gait20, data, q)
    assert m2 is not m and not np.shares_memory(m, m2)


def test_rnea_is_mass_matrix_plus_nonlinear_effects(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, v, a = state
    tau = osc.rnea(gait20, data, q, v, a)
    assert is_fresh_f64(tau, (20,))
    h = osc.nonlinear_effects(gait20, data, q, v)
    assert is_fresh_f64(h, (20,))
    m = osc.crba(gait20, data, q)
    np.testing.assert_allclose(tau, m @ a + h, rtol=0, atol=1e-10)
    np.testing.assert_allclose(osc.rnea(gait20, data, q, v, a, external=None), tau, rtol=0, atol=0)
    np.testing.assert_allclose(osc.rnea(gait20, data, q, v, a, {}), tau, rtol=0, atol=0)


def test_gravity_torques(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, _, _ = state
    g = osc.gravity_torques(gait20, data, q)
    assert is_fresh_f64(g, (20,))
    zero = np.zeros(20)
    np.testing.assert_allclose(g, osc.rnea(gait20, data, q, zero, zero), rtol=0, atol=1e-12)
    np.testing.assert_allclose(g, osc.nonlinear_effects(gait20, data, q, zero), rtol=0, atol=1e-12)


def test_forward_dynamics_inverts_rnea(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, v, a = state
    tau = osc.rnea(gait20, data, q, v, a)
    acc = osc.forward_dynamics(gait20, data, q, v, tau)
    assert is_fresh_f64(acc, (20,))
    np.testing.assert_allclose(acc, a, rtol=0, atol=1e-8)
    # With an external wrench as well.
    w = {"foot_r": np.array([10.0, -5.0, 300.0, 1.0, 2.0, -0.5]), "toes_l": [0, 0, 50.0, 0, 0, 0]}
    tau_w = osc.rnea(gait20, data, q, v, a, external=w)
    np.testing.assert_allclose(osc.forward_dynamics(gait20, data, q, v, tau_w, external=w), a, rtol=0, atol=1e-8)


def test_free_fall(gait20: osc.Model, data: osc.Data) -> None:
    q, zero = gait20.neutral(), np.zeros(20)
    acc = osc.forward_dynamics(gait20, data, q, zero, zero)
    np.testing.assert_allclose(acc, np.r_[0, 0, -9.81, np.zeros(17)], rtol=0, atol=1e-12)


def test_external_wrench_is_minus_jacobian_transpose(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, v, a = state
    tau = osc.rnea(gait20, data, q, v, a)
    w_r, w_l = np.array([1.0, 2.0, 300.0, 0.1, -0.2, 0.3]), np.array([-4.0, 0.0, 120.0, 0.0, 1.0, 0.0])
    tau_w = osc.rnea(gait20, data, q, v, a, external={"foot_r": w_r, "calcn_l": w_l})
    j_r = osc.frame_jacobian(gait20, data, q, "foot_r")
    j_l = osc.frame_jacobian(gait20, data, q, "calcn_l")
    np.testing.assert_allclose(tau_w, tau - j_r.T @ w_r - j_l.T @ w_l, rtol=0, atol=1e-10)
    # Two frames of one body add up.
    tau_2 = osc.rnea(gait20, data, q, v, a, external={"foot_r": w_r, "calcn_r": w_l})
    j_c = osc.frame_jacobian(gait20, data, q, "calcn_r")
    np.testing.assert_allclose(tau_2, tau - j_r.T @ w_r - j_c.T @ w_l, rtol=0, atol=1e-10)


def test_frame_placement(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, _, _ = state
    p, r = osc.frame_placement(gait20, data, q, "foot_r")
    assert is_fresh_f64(p, (3,)) and is_fresh_f64(r, (3, 3))
    np.testing.assert_allclose(r @ r.T, np.eye(3), rtol=0, atol=1e-12)
    assert np.linalg.det(r) == pytest.approx(1.0)
    p0, r0 = osc.frame_placement(gait20, data, gait20.neutral(), "pelvis")
    np.testing.assert_array_equal(p0, np.zeros(3))
    np.testing.assert_array_equal(r0, np.eye(3))


def test_frame_jacobian_matches_finite_differences(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, v, _ = state
    j = osc.frame_jacobian(gait20, data, q, "foot_r")
    assert is_fresh_f64(j, (6, 20))
    h = 1e-6
    p_plus, r_plus = osc.frame_placement(gait20, data, osc.integrate(gait20, data, q, v, h), "foot_r")
    p_minus, r_minus = osc.frame_placement(gait20, data, osc.integrate(gait20, data, q, v, -h), "foot_r")
    np.testing.assert_allclose((p_plus - p_minus) / (2 * h), j[:3] @ v, rtol=0, atol=1e-6)
    dr = (r_plus - r_minus) / (2 * h)
    _, r = osc.frame_placement(gait20, data, q, "foot_r")
    w = dr @ r.T  # skew(ω) in world axes
    np.testing.assert_allclose([w[2, 1], w[0, 2], w[1, 0]], j[3:] @ v, rtol=0, atol=1e-6)


def test_frame_jacobian_local(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, _, _ = state
    world = osc.frame_jacobian(gait20, data, q, "foot_l")
    same = osc.frame_jacobian(gait20, data, q, "foot_l", reference="world_aligned")
    np.testing.assert_array_equal(world, same)
    local = osc.frame_jacobian(gait20, data, q, "foot_l", "local")
    _, r = osc.frame_placement(gait20, data, q, "foot_l")
    np.testing.assert_allclose(local[:3], r.T @ world[:3], rtol=0, atol=1e-12)
    np.testing.assert_allclose(local[3:], r.T @ world[3:], rtol=0, atol=1e-12)


def test_frame_velocity(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, v, _ = state
    vel = osc.frame_velocity(gait20, data, q, v, "toes_r")
    assert is_fresh_f64(vel, (6,))
    np.testing.assert_allclose(vel, osc.frame_jacobian(gait20, data, q, "toes_r") @ v, rtol=0, atol=1e-12)
    local = osc.frame_velocity(gait20, data, q, v, "toes_r", reference="local")
    np.testing.assert_allclose(local, osc.frame_jacobian(gait20, data, q, "toes_r", "local") @ v, rtol=0, atol=1e-12)


def test_frame_bias_acceleration(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, v, _ = state
    bias = osc.frame_bias_acceleration(gait20, data, q, v, "foot_r")
    assert is_fresh_f64(bias, (6,))
    np.testing.assert_array_equal(osc.frame_bias_acceleration(gait20, data, q, np.zeros(20), "foot_r"), np.zeros(6))
    # J̇ v = d/dt (J(q(t)) v) along q(t) = q ⊕ t v.
    h = 1e-6
    j_plus = osc.frame_jacobian(gait20, data, osc.integrate(gait20, data, q, v, h), "foot_r")
    j_minus = osc.frame_jacobian(gait20, data, osc.integrate(gait20, data, q, v, -h), "foot_r")
    fd = (j_plus - j_minus) @ v / (2 * h)
    # The angular part is ω̇ exactly; the linear part is classical: d/dt(J v)[:3] is too.
    np.testing.assert_allclose(bias, fd, rtol=0, atol=1e-5)
    local = osc.frame_bias_acceleration(gait20, data, q, v, "foot_r", reference="local")
    assert local.shape == (6,)


def test_center_of_mass_and_potential_energy(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, _, _ = state
    com = osc.center_of_mass(gait20, data, q)
    assert is_fresh_f64(com, (3,))
    pe = osc.potential_energy(gait20, data, q)
    assert isinstance(pe, float)
    assert pe == pytest.approx(-gait20.total_mass * float(gait20.gravity @ com), rel=1e-12)
    # Moving the base up by 1 m raises the centre of mass by 1 m.
    q_up = q.copy()
    q_up[2] += 1.0
    np.testing.assert_allclose(osc.center_of_mass(gait20, data, q_up), com + [0, 0, 1], rtol=0, atol=1e-12)


def test_kinetic_energy(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, v, _ = state
    ke = osc.kinetic_energy(gait20, data, q, v)
    assert isinstance(ke, float)
    assert ke == pytest.approx(0.5 * v @ osc.crba(gait20, data, q) @ v, rel=1e-12)
    assert osc.kinetic_energy(gait20, data, q, np.zeros(20)) == 0.0


def test_integrate_and_difference(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, v, _ = state
    q1 = osc.integrate(gait20, data, q, v, 0.01)
    assert is_fresh_f64(q1, (21,))
    assert np.linalg.norm(q1[3:7]) == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_array_equal(osc.integrate(gait20, data, q, v, 0.0), q)
    # The revolute joints simply add.
    iq = [gait20.idx_q(n) for n in gait20.joint_names[1:]]
    iv = [gait20.idx_v(n) for n in gait20.joint_names[1:]]
    np.testing.assert_allclose(q1[iq], q[iq] + 0.01 * v[iv], rtol=0, atol=1e-15)
    d = osc.difference(gait20, data, q, q1)
    assert is_fresh_f64(d, (20,))
    np.testing.assert_allclose(d, 0.01 * v, rtol=0, atol=1e-12)


# --- input handling ---------------------------------------------------------------------------


def test_inputs_converted(gait20: osc.Model, data: osc.Data, state: State) -> None:
    q, v, _ = state
    expected = osc.nonlinear_effects(gait20, data, q, v)
    qq = np.zeros((21, 2))
    qq[:, 0] = q
    big_endian = q.astype(">f8")
    for q_in in (q.tolist(), tuple(q), qq[:, 0], big_endian, np.asfortranarray(q)):
        np.testing.assert_array_equal(osc.nonlinear_effects(gait20, data, q_in, v), expected)
    np.testing.assert_allclose(osc.nonlinear_effects(gait20, data, q.astype(np.float32), v), expected, rtol=1e-5, atol=1e-4)
    q_int = gait20.neutral().astype(np.int64)
    np.testing.assert_array_equal(osc.crba(gait20, data, q_int), osc.crba(gait20, data, gait20.neutral()))
    assert osc.crba(gait20, data, list(q_int)).shape == (20, 20)


def test_float64_contiguous_input_is_not_copied(
    gait20: osc.Model, data: osc.Data, state: State, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A float64 C-contiguous array is read in place: numpy's conversion is never called."""
    q, v, _ = state
    calls: list[Any] = []
    real_asarray, real_require = np.asarray, np.require

    def spy_asarray(*args: Any, **kwargs: Any) -> Any:
        calls.append("asarray")
        return real_asarray(*args, **kwargs)

    def spy_require(*args: Any, **kwargs: Any) -> Any:
        calls.append("require")
        return real_require(*args, **kwargs)

    monkeypatch.setattr(np, "asarray", spy_asarray)
    monkeypatch.setattr(np, "require", spy_require)
    osc.nonlinear_effects(gait20, data, q, v)
    osc.rnea(gait20, data, q, v, v, external={"foot_r": np.ones(6)})
    assert calls == []
    osc.nonlinear_effects(gait20, data, q[::1].tolist(), v)  # a list: converted once
    assert calls == ["asarray", "require"]


def test_threads_with_own_data(gait20: osc.Model, state: State) -> None:
    """The GIL is released inside the calls; each thread works in its own Data."""
    q, v, a = state
    expected = osc.rnea(gait20, gait20.create_data(), q, v, a)
    results: list[bool] = []

    def work() -> None:
        d = gait20.create_data()
        results.append(all(np.array_equal(osc.rnea(gait20, d, q, v, a), expected) for _ in range(200)))

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results == [True] * 4


def test_every_shared_model_loads() -> None:
    models = sorted(require_shared("models").glob("*.urdf"))
    assert models
    for path in models:
        for floating in (True, False):
            m = osc.Model.from_urdf(path, floating_base=floating)
            d = m.create_data()
            q = random_configuration(m, np.random.default_rng(1))
            assert osc.crba(m, d, q).shape == (m.nv, m.nv)
            for frame in m.frame_names:
                assert osc.frame_jacobian(m, d, q, frame).shape == (6, m.nv)
