"""Every bad input raises the documented class of the OscError hierarchy, with a message that
names the problem, and never crashes the interpreter."""

from __future__ import annotations

import errno
import re
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

import osc_gait as osc


def test_hierarchy() -> None:
    assert issubclass(osc.InputError, osc.OscError) and issubclass(osc.InputError, ValueError)
    assert issubclass(osc.UnknownNameError, osc.OscError) and issubclass(osc.UnknownNameError, KeyError)
    assert issubclass(osc.UnknownNameError, LookupError)
    assert issubclass(osc.ModelFileError, osc.OscError)
    assert issubclass(osc.ModelFileNotFoundError, osc.ModelFileError)
    assert issubclass(osc.ModelFileNotFoundError, FileNotFoundError)
    assert issubclass(osc.NumericalError, osc.OscError)
    assert issubclass(osc.OscError, Exception)


def call_all(model: osc.Model, data: osc.Data, q: Any, v: Any) -> list[Callable[[], Any]]:
    """Every function with (q, v) as given (the other vectors valid)."""
    z = np.zeros(model.nv)
    return [
        lambda: osc.crba(model, data, q),
        lambda: osc.nonlinear_effects(model, data, q, v),
        lambda: osc.gravity_torques(model, data, q),
        lambda: osc.rnea(model, data, q, v, z),
        lambda: osc.forward_dynamics(model, data, q, v, z),
        lambda: osc.frame_placement(model, data, q, "foot_r"),
        lambda: osc.frame_jacobian(model, data, q, "foot_r"),
        lambda: osc.frame_velocity(model, data, q, v, "foot_r"),
        lambda: osc.frame_bias_acceleration(model, data, q, v, "foot_r"),
        lambda: osc.center_of_mass(model, data, q),
        lambda: osc.kinetic_energy(model, data, q, v),
        lambda: osc.potential_energy(model, data, q),
        lambda: osc.integrate(model, data, q, v, 0.1),
    ]


BAD_Q: list[tuple[str, Callable[[osc.Model], Any], str]] = [
    ("too short", lambda m: m.neutral()[:-1], "q: expected length 21, got 20"),
    ("too long", lambda m: np.r_[m.neutral(), 0.0], "q: expected length 21, got 22"),
    ("empty", lambda m: np.zeros(0), "q: expected length 21, got 0"),
    ("NaN", lambda m: np.r_[m.neutral()[:9], np.nan, m.neutral()[10:]], "q: element 9 is not finite (NaN)"),
    ("inf", lambda m: np.r_[m.neutral()[:12], np.inf, m.neutral()[13:]], "q: element 12 is not finite (inf)"),
    ("-inf", lambda m: np.r_[-np.inf, m.neutral()[1:]], "q: element 0 is not finite (-inf)"),
    ("complex", lambda m: m.neutral().astype(complex), "q: expected real numbers (a float64 array), got an array of dtype complex128"),
    ("str", lambda m: np.array(["0"] * 21), "q: expected real numbers (a float64 array), got an array of dtype <U1"),
    ("str list", lambda m: ["a"] * 21, "q: expected real numbers"),
    ("bool", lambda m: np.zeros(21, dtype=bool), "q: expected real numbers (a float64 array), got an array of dtype bool"),
    ("object", lambda m: np.array([None] * 21), "q: expected real numbers (a float64 array), got an array of dtype object"),
    ("None", lambda m: None, "q: expected real numbers (a float64 array), got an array of dtype object"),
    ("scalar", lambda m: 1.0, "q: expected a 1-D array, got shape ()"),
    ("2-D", lambda m: m.neutral().reshape(-1, 1), "q: expected a 1-D array, got shape (21, 1)"),
    ("ragged", lambda m: [[1.0], [1.0, 2.0]], "q: cannot be read as an array of numbers"),
    ("quaternion", lambda m: np.r_[m.neutral()[:6], 2.0, m.neutral()[7:]], "joint 'root_joint': quaternion norm is 2, not 1"),
]


@pytest.mark.parametrize("make_q, message", [(b[1], b[2]) for b in BAD_Q], ids=[b[0] for b in BAD_Q])
def test_bad_q(gait20: osc.Model, data: osc.Data, make_q: Callable[[osc.Model], Any], message: str) -> None:
    q = make_q(gait20)
    for call in call_all(gait20, data, q, np.zeros(gait20.nv)):
        with pytest.raises(osc.InputError, match="^" + re.escape(message)):
            call()


BAD_V: list[tuple[str, Any, str]] = [
    ("too short", np.zeros(19), "v: expected length 20, got 19"),
    ("NaN", np.r_[np.zeros(5), np.nan, np.zeros(14)], "v: element 5 is not finite (NaN)"),
    ("inf", np.r_[np.zeros(19), np.inf], "v: element 19 is not finite (inf)"),
    ("complex", np.zeros(20, dtype=np.complex64), "v: expected real numbers (a float64 array), got an array of dtype complex64"),
    ("2-D", np.zeros((4, 5)), "v: expected a 1-D array, got shape (4, 5)"),
]


@pytest.mark.parametrize("v, message", [(b[1], b[2]) for b in BAD_V], ids=[b[0] for b in BAD_V])
def test_bad_v(gait20: osc.Model, data: osc.Data, v: Any, message: str) -> None:
    calls = call_all(gait20, data, gait20.neutral(), v)
    with_v = [calls[i] for i in (1, 3, 4, 7, 8, 10, 12)]
    for call in with_v:
        with pytest.raises(osc.InputError) as info:
            call()
        assert str(info.value).startswith(message), str(info.value)


def test_bad_a_and_tau(gait20: osc.Model, data: osc.Data) -> None:
    q, z = gait20.neutral(), np.zeros(20)
    with pytest.raises(osc.InputError, match=r"^a: expected length 20, got 3"):
        osc.rnea(gait20, data, q, z, np.zeros(3))
    with pytest.raises(osc.InputError, match=r"^a: element 2 is not finite \(NaN\)"):
        osc.rnea(gait20, data, q, z, np.r_[0, 0, np.nan, np.zeros(17)])
    with pytest.raises(osc.InputError, match=r"^tau: expected length 20, got 21"):
        osc.forward_dynamics(gait20, data, q, z, np.zeros(21))
    with pytest.raises(osc.InputError, match=r"^tau: element 0 is not finite \(inf\)"):
        osc.forward_dynamics(gait20, data, q, z, np.r_[np.inf, np.zeros(19)])
    with pytest.raises(osc.InputError, match=r"^tau: expected real numbers"):
        osc.forward_dynamics(gait20, data, q, z, np.array(["x"] * 20))


def test_bad_dt(gait20: osc.Model, data: osc.Data) -> None:
    q, z = gait20.neutral(), np.zeros(20)
    for dt in (np.nan, np.inf, -np.inf):
        with pytest.raises(osc.InputError, match=r"^dt: not finite"):
            osc.integrate(gait20, data, q, z, dt)
    with pytest.raises(TypeError):
        osc.integrate(gait20, data, q, z, "0.1")  # type: ignore[arg-type]


def test_difference_bad_input(gait20: osc.Model, data: osc.Data) -> None:
    q = gait20.neutral()
    with pytest.raises(osc.InputError, match=r"^q: expected length 21, got 20"):
        osc.difference(gait20, data, q, q[:-1])
    with pytest.raises(osc.InputError, match=r"^q1: expected real numbers"):
        osc.difference(gait20, data, q, q.astype(complex))


def test_unknown_frame(gait20: osc.Model, data: osc.Data) -> None:
    q, z = gait20.neutral(), np.zeros(20)
    calls = [
        lambda: osc.frame_placement(gait20, data, q, "foot_x"),
        lambda: osc.frame_jacobian(gait20, data, q, "foot_x"),
        lambda: osc.frame_velocity(gait20, data, q, z, "foot_x"),
        lambda: osc.frame_bias_acceleration(gait20, data, q, z, "foot_x"),
        lambda: osc.rnea(gait20, data, q, z, z, external={"foot_x": np.zeros(6)}),
        lambda: osc.forward_dynamics(gait20, data, q, z, z, external={"foot_x": np.zeros(6)}),
    ]
    for call in calls:
        with pytest.raises(osc.UnknownNameError) as info:
            call()
        assert str(info.value) == "unknown frame 'foot_x'"
        assert isinstance(info.value, KeyError)


def test_unknown_joint(gait20: osc.Model) -> None:
    for method in (gait20.idx_q, gait20.idx_v, gait20.joint_nq, gait20.joint_nv):
        with pytest.raises(osc.UnknownNameError, match="^unknown joint 'knee_x'$"):
            method("knee_x")
    with pytest.raises(KeyError):
        gait20.idx_q("universe")  # the world is not a joint of q
    with pytest.raises(KeyError):
        gait20.idx_v("foot_r_fixed")  # merged away


def test_bad_reference(gait20: osc.Model, data: osc.Data) -> None:
    q, z = gait20.neutral(), np.zeros(20)
    for call in (
        lambda: osc.frame_jacobian(gait20, data, q, "foot_r", reference="world"),
        lambda: osc.frame_velocity(gait20, data, q, z, "foot_r", reference="LOCAL"),
        lambda: osc.frame_bias_acceleration(gait20, data, q, z, "foot_r", reference=""),
    ):
        with pytest.raises(osc.InputError, match=r"^reference: expected 'world_aligned' or 'local'"):
            call()


def test_bad_external(gait20: osc.Model, data: osc.Data) -> None:
    q, z = gait20.neutral(), np.zeros(20)
    cases: list[tuple[Any, str]] = [
        ({"foot_r": np.zeros(5)}, 'external["foot_r"]: expected length 6 ([fx fy fz tx ty tz]), got 5'),
        ({"foot_r": [0, 0, np.nan, 0, 0, 0]}, 'external["foot_r"]: element 2 is not finite (NaN)'),
        ({"foot_r": [0, 0, 0, 0, 0, np.inf]}, 'external["foot_r"]: element 5 is not finite (inf)'),
        ({"foot_r": np.zeros(6, dtype=complex)}, 'external["foot_r"]: expected real numbers'),
        ({"foot_r": np.zeros((2, 3))}, 'external["foot_r"]: expected a 1-D array, got shape (2, 3)'),
        ({3: np.zeros(6)}, "external: keys must be frame names (str), got 3"),
        ([("foot_r", np.zeros(6))], "external: expected a dict mapping frame names to 6-vector wrenches, got list"),
        (np.zeros(6), "external: expected a dict mapping frame names to 6-vector wrenches, got ndarray"),
    ]
    for external, message in cases:
        for call in (
            lambda: osc.rnea(gait20, data, q, z, z, external=external),
            lambda: osc.forward_dynamics(gait20, data, q, z, z, external=external),
        ):
            with pytest.raises(osc.InputError) as info:
                call()
            assert str(info.value).startswith(message), str(info.value)


def test_data_of_another_model(gait20: osc.Model, gait20_path: Path) -> None:
    other = osc.Model.from_urdf(gait20_path, floating_base=False)
    wrong = other.create_data()
    q = gait20.neutral()
    for call in call_all(gait20, wrong, q, np.zeros(20)):
        with pytest.raises(osc.InputError, match="^data: this Data belongs to another Model object"):
            call()


def test_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "nowhere" / "robot.urdf"
    with pytest.raises(osc.ModelFileNotFoundError) as info:
        osc.Model.from_urdf(path, floating_base=True)
    e = info.value
    assert isinstance(e, FileNotFoundError) and isinstance(e, osc.ModelFileError)
    assert str(path) in str(e) and "cannot read the file" in str(e)
    assert e.errno == errno.ENOENT
    assert e.filename == str(path)
    with pytest.raises(FileNotFoundError):
        osc.Model.from_urdf(str(path), floating_base=False)


def test_unreadable_path_is_a_model_file_error(tmp_path: Path) -> None:
    with pytest.raises(osc.ModelFileError, match="cannot read the file"):
        osc.Model.from_urdf(tmp_path, floating_base=True)  # a directory


MALFORMED: list[tuple[str, str, str]] = [
    ("not xml", "<robot name='r'><link name='a'></robot>", "XML error: ill-formed document"),
    ("truncated", "<robot name='r'><link name='a'>", "<link> is not closed before the end of the file"),
    ("empty", "", "not a valid URDF"),
    ("joint type", """<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j" type="weird"><parent link="a"/><child link="b"/></joint></robot>""", "joint 'j': unknown type 'weird'"),
    ("no links", "<html><body/></html>", "the robot has no links"),
    ("two roots", "<robot name='r'><link name='a'/><link name='b'/></robot>", "several root links (a, b)"),
    ("cycle", """<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j1" type="fixed"><parent link="a"/><child link="b"/></joint>
        <joint name="j2" type="fixed"><parent link="b"/><child link="a"/></joint></robot>""", "cycle"),
    ("missing link", """<robot name="r"><link name="a"/>
        <joint name="j" type="fixed"><parent link="a"/><child link="ghost"/></joint></robot>""",
     "joint 'j' names child link 'ghost', which is not defined"),
    ("bad mass", """<robot name="r"><link name="a"/><link name="b"><inertial><mass value="-1"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>""", "link 'b': mass -1 is not positive"),
    ("planar", """<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j" type="planar"><parent link="a"/><child link="b"/></joint></robot>""",
     "joint 'j': type 'planar' is not supported"),
]


@pytest.mark.parametrize("text, message", [(m[1], m[2]) for m in MALFORMED], ids=[m[0] for m in MALFORMED])
def test_malformed_urdf(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.urdf"
    path.write_text(text)
    with pytest.raises(osc.ModelFileError) as info:
        osc.Model.from_urdf(path, floating_base=True)
    assert not isinstance(info.value, FileNotFoundError)
    assert str(path) in str(info.value) and message in str(info.value), str(info.value)
    with pytest.raises(osc.ModelFileError) as info:
        osc.Model.from_urdf_string(text, floating_base=False)
    assert str(info.value).startswith("<string>") and message in str(info.value), str(info.value)


def test_not_positive_definite() -> None:
    # A massless pendulum: M = 0 is not positive definite.
    text = """<robot name="r"><link name="a"/><link name="b"/>
        <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""
    m = osc.Model.from_urdf_string(text, floating_base=False)
    d = m.create_data()
    with pytest.raises(osc.NumericalError, match=r"^mass matrix is not positive definite: pivot 0 at dof 0 \('j'\)"):
        osc.forward_dynamics(m, d, [0.0], [0.0], [1.0])


def test_wrong_python_types_raise_type_error(gait20: osc.Model, data: osc.Data) -> None:
    q = gait20.neutral()
    with pytest.raises(TypeError):
        osc.crba(None, data, q)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        osc.crba(gait20, None, q)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        osc.frame_jacobian(gait20, data, q, 3)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        osc.Model.from_urdf(42, floating_base=True)  # type: ignore[arg-type]


def test_errors_leave_data_usable(gait20: osc.Model, data: osc.Data) -> None:
    q = gait20.neutral()
    expected = osc.crba(gait20, data, q)
    with pytest.raises(osc.InputError):
        osc.crba(gait20, data, np.full(21, np.nan))
    np.testing.assert_array_equal(osc.crba(gait20, data, q), expected)


def test_garbage_never_crashes(gait20: osc.Model, data: osc.Data) -> None:
    """Odd objects in every array position raise InputError or TypeError, nothing else."""
    q = gait20.neutral()
    garbage: list[Any] = [
        None, 0, 1.5, "q", b"bytes", {"a": 1}, {1, 2}, object(), [], [[]], [None], [1, "a"], [[1.0] * 21],
        np.float64(1.0), np.array(1.0), np.zeros((0, 21)), np.zeros(10**6), q[::-1], q[::2],
        np.zeros(21, dtype="datetime64[s]"), np.zeros(21, dtype=[("x", "f8")]), memoryview(b"x" * 168),
        np.ma.masked_array(q), np.broadcast_to(1.0, (21,)), np.zeros(21, dtype=np.float16),
        range(21), iter(q.tolist()), np.full(21, 1e308),
    ]  # fmt: skip
    z = np.zeros(gait20.nv)
    for g in garbage:
        for call in call_all(gait20, data, g, z) + call_all(gait20, data, q, g):
            try:
                call()
            except (osc.InputError, TypeError):
                pass
    # Still working afterwards.
    assert osc.crba(gait20, data, q).shape == (20, 20)
