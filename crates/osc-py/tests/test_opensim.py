"""The OpenSim workflow through the public API, on the gait2392 "subject01 walk1" example of
`$OSC_SHARED/data/opensim-gait2392/`: `Model.from_osim` (coordinates, locking, import summary),
`osc_gait.io` (storage tables, ExternalLoads) and `inverse_dynamics` against OpenSim's own ID
tool output (`reference/id/`), for the 23-dof model and the 20-dof model with the lumbar locked;
then every bad input, with its documented error class and a message naming the problem."""

from __future__ import annotations

import errno
import sys
import threading
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

import osc_gait as osc
from osc_gait import io
from conftest import random_configuration, require_shared

#: OpenSim's ID output is printed with 8 decimals; ours matches it to ~1e-8 N·m.
ID_TOLERANCE = 1e-5

COORDINATES_23 = [
    "pelvis_tilt", "pelvis_list", "pelvis_rotation", "pelvis_tx", "pelvis_ty", "pelvis_tz",
    "hip_flexion_r", "hip_adduction_r", "hip_rotation_r", "knee_angle_r", "ankle_angle_r", "subtalar_angle_r",
    "mtp_angle_r", "hip_flexion_l", "hip_adduction_l", "hip_rotation_l", "knee_angle_l", "ankle_angle_l",
    "subtalar_angle_l", "mtp_angle_l", "lumbar_extension", "lumbar_bending", "lumbar_rotation",
]  # fmt: skip
LUMBAR = ["lumbar_extension", "lumbar_bending", "lumbar_rotation"]
TRANSLATIONS = {"pelvis_tx", "pelvis_ty", "pelvis_tz"}


# --- fixtures ---------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def gait2392() -> Path:
    return require_shared("data", "opensim-gait2392")


@pytest.fixture(scope="module")
def osim_path(gait2392: Path) -> Path:
    return gait2392 / "subject01_simbody.osim"


@pytest.fixture(scope="module")
def model23(osim_path: Path) -> osc.Model:
    return osc.Model.from_osim(osim_path)


@pytest.fixture(scope="module")
def model20(osim_path: Path) -> osc.Model:
    return osc.Model.from_osim(osim_path, lock=LUMBAR)


@pytest.fixture(scope="module")
def motion_path(gait2392: Path) -> Path:
    return gait2392 / "subject01_walk1_ik.mot"


@pytest.fixture(scope="module")
def motion(motion_path: Path) -> io.Table:
    return io.read_storage(motion_path)


@pytest.fixture(scope="module")
def grf_path(gait2392: Path) -> Path:
    return gait2392 / "subject01_walk1_grf.xml"


@pytest.fixture(scope="module")
def grf(grf_path: Path) -> io.ExternalLoads:
    return io.read_external_loads(grf_path)


def small_table() -> io.Table:
    t = np.array([0.0, 0.5, 1.0])
    return io.Table(t, ["a", "b"], np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]]), name="small")


# --- Model.from_osim --------------------------------------------------------------------------


def test_from_osim(model23: osc.Model) -> None:
    m = model23
    assert (m.nq, m.nv) == (23, 23)
    assert m.name == "subject01"
    assert m.coordinate_names == COORDINATES_23
    assert m.total_mass == pytest.approx(72.6, abs=1e-3)
    assert {"pelvis", "femur_r", "tibia_r", "calcn_r", "calcn_l", "torso", "ground"} <= set(m.frame_names)
    assert {"R.ASIS", "L.Heel"} <= set(m.frame_names)  # markers are frames
    assert "subject01" in repr(m) and "nv=23" in repr(m)


def test_import_summary(model23: osc.Model) -> None:
    s = model23.import_summary
    assert s is not None
    assert (s.bodies, s.markers) == (12, 39)
    assert s.locked == []
    assert "ForceSet (forces): 92 × Thelen2003Muscle" in s.skipped
    assert any(line.startswith("attached_geometry") for line in s.skipped)
    assert "bodies=12" in repr(s) and "92 × Thelen2003Muscle" in repr(s)


def test_coordinates(model23: osc.Model) -> None:
    cs = model23.coordinates
    assert [c.name for c in cs] == COORDINATES_23
    for k, c in enumerate(cs):
        assert c.dof == k and not c.locked and c.locked_value is None and not c.locked_in_file
        # OpenSim's rule (CustomJoint::constructCoordinates) makes the pelvis translations, which
        # no rotation axis takes linearly, "coupled".
        assert c.motion_type == ("coupled" if c.name in TRANSLATIONS else "rotational"), c.name
        assert isinstance(c.range, tuple) and c.range[0] < c.range[1]
    knee = cs[COORDINATES_23.index("knee_angle_r")]
    assert knee.joint == "knee_r" and knee.default_value == 0.0
    assert knee.range == (-2.0943951, 0.17453293)
    assert "knee_angle_r" in repr(knee) and "rotational" in repr(knee)


def test_from_osim_accepts_str_and_pathlike(osim_path: Path) -> None:
    assert osc.Model.from_osim(str(osim_path)).nv == 23
    text = osim_path.read_text()
    m = osc.Model.from_osim_string(text, lock={"lumbar_rotation": 0.1})
    assert m.nv == 22


def test_lock_list_gives_20_dof(model20: osc.Model) -> None:
    assert (model20.nq, model20.nv) == (20, 20)
    assert model20.coordinate_names == [c for c in COORDINATES_23 if c not in LUMBAR]
    s = model20.import_summary
    assert s is not None and s.locked == [(c, 0.0) for c in LUMBAR]
    by_name = {c.name: c for c in model20.coordinates}
    assert len(by_name) == 23  # locked coordinates are still listed
    for c in LUMBAR:
        assert by_name[c].locked and by_name[c].locked_value == 0.0 and by_name[c].dof is None
        assert not by_name[c].locked_in_file
    assert by_name["knee_angle_r"].dof == model20.coordinate_names.index("knee_angle_r")


def test_lock_forms(osim_path: Path) -> None:
    """A list, tuple, set or generator of names; a dict of values (None: the default)."""
    for lock in (tuple(LUMBAR), set(LUMBAR), (c for c in LUMBAR), {c: None for c in LUMBAR}, {c: 0.0 for c in LUMBAR}):
        assert osc.Model.from_osim(osim_path, lock=lock).nv == 20
    m = osc.Model.from_osim(osim_path, lock={"lumbar_extension": -0.2, "knee_angle_l": 0})
    assert m.nv == 21
    s = m.import_summary
    assert s is not None and s.locked == [("knee_angle_l", 0.0), ("lumbar_extension", -0.2)]  # file order
    assert osc.Model.from_osim(osim_path, lock=[]).nv == 23
    assert osc.Model.from_osim(osim_path, lock={}).nv == 23


def test_locked_model_is_the_sub_model(model23: osc.Model, model20: osc.Model) -> None:
    """With the lumbar welded at 0, the 20-dof mass matrix and bias forces are those of the
    23-dof model with the lumbar at 0, restricted to the other dofs."""
    rng = np.random.default_rng(3)
    keep = [model23.coordinate_names.index(c) for c in model20.coordinate_names]
    d23, d20 = model23.create_data(), model20.create_data()
    for _ in range(3):
        q20 = rng.uniform(-0.5, 0.5, 20)
        v20 = rng.normal(size=20)
        q23, v23 = np.zeros(23), np.zeros(23)
        q23[keep], v23[keep] = q20, v20
        m23 = osc.crba(model23, d23, q23)
        np.testing.assert_allclose(osc.crba(model20, d20, q20), m23[np.ix_(keep, keep)], atol=1e-12)
        h23 = osc.nonlinear_effects(model23, d23, q23, v23)
        np.testing.assert_allclose(osc.nonlinear_effects(model20, d20, q20, v20), h23[keep], atol=1e-10)


def test_dynamics_functions_on_osim_model(model23: osc.Model) -> None:
    d = model23.create_data()
    q = random_configuration(model23, np.random.default_rng(1))
    v, a = np.zeros(23), np.zeros(23)
    m = osc.crba(model23, d, q)
    assert m.shape == (23, 23) and np.allclose(m, m.T)
    np.testing.assert_allclose(osc.rnea(model23, d, q, v, a), osc.gravity_torques(model23, d, q), atol=1e-10)
    assert osc.frame_jacobian(model23, d, q, "calcn_r").shape == (6, 23)


def test_urdf_model_names_and_no_summary(gait20: osc.Model) -> None:
    names = gait20.coordinate_names
    assert len(names) == gait20.nv
    assert names[:6] == [f"root_joint_{s}" for s in ("vx", "vy", "vz", "wx", "wy", "wz")]
    assert names[gait20.idx_v("knee_r")] == "knee_r"
    assert gait20.coordinates == []
    assert gait20.import_summary is None


# --- osc_gait.io: storage files and tables ----------------------------------------------------


def test_read_storage(motion: io.Table, model23: osc.Model) -> None:
    assert len(motion) == 211
    assert motion.labels == COORDINATES_23 == model23.coordinate_names
    assert motion.in_degrees
    assert motion.name == "Coordinates"
    assert motion.description == ["Units are S.I. units (second, meters, Newtons, ...)", "Angles are in degrees."]
    t = motion.time
    assert t.dtype == np.float64 and t.shape == (211,)
    assert (t[0], t[-1]) == (0.5, 4.0)
    x = motion.to_numpy()
    assert x.dtype == np.float64 and x.shape == (211, 23) and x.flags.c_contiguous
    for j, label in enumerate(motion.labels):
        np.testing.assert_array_equal(motion.column(label), x[:, j])
    # Fresh arrays: writing into them leaves the table alone.
    x[:] = 0.0
    t[:] = 0.0
    assert motion.to_numpy()[0, 0] != 0.0 and motion.time[0] == 0.5
    assert repr(motion) == "Table(name='Coordinates', rows=211, columns=23, time_range=(0.5, 4.0), in_degrees=True)"


def test_storage_round_trip(motion: io.Table, tmp_path: Path) -> None:
    path = tmp_path / "copy.mot"
    io.write_storage(path, motion)
    back = io.read_storage(path)
    assert back.labels == motion.labels and back.name == motion.name and back.in_degrees
    assert back.description == motion.description and back.header == motion.header
    np.testing.assert_array_equal(back.time, motion.time)
    np.testing.assert_array_equal(back.to_numpy(), motion.to_numpy())
    io.write_storage(str(tmp_path / "again.mot"), back)  # str paths too
    assert (tmp_path / "again.mot").read_text() == path.read_text()


def test_table_constructor_and_round_trip(tmp_path: Path) -> None:
    rng = np.random.default_rng(5)
    time = np.cumsum(rng.uniform(0.001, 0.01, 50))
    data = rng.normal(size=(50, 3)) * np.array([1e-300, 1.0, 1e300])
    data[4, 1] = np.nan
    data[7, 2] = -np.inf
    t = io.Table(time, ["x", "y", "z"], data, name="random", in_degrees=True)
    assert (len(t), t.labels, t.name, t.in_degrees) == (50, ["x", "y", "z"], "random", True)
    np.testing.assert_array_equal(t.to_numpy(), data)
    np.testing.assert_array_equal(t.column("y"), data[:, 1])
    io.write_storage(tmp_path / "r.sto", t)
    back = io.read_storage(tmp_path / "r.sto")
    np.testing.assert_array_equal(back.time, time)  # bit for bit, NaN and inf included
    np.testing.assert_array_equal(back.to_numpy(), data)
    assert back.name == "random" and back.in_degrees


def test_table_input_conversion() -> None:
    # Lists, integers, Fortran order and views are all read.
    t = io.Table([0, 1, 2], ("a",), [[1], [2], [3]])
    np.testing.assert_array_equal(t.to_numpy(), [[1.0], [2.0], [3.0]])
    assert t.name == "" and not t.in_degrees
    f = np.asfortranarray(np.arange(6.0).reshape(3, 2))
    np.testing.assert_array_equal(io.Table(np.arange(3.0), ["a", "b"], f).to_numpy(), f)
    big = np.arange(12.0).reshape(3, 4)
    np.testing.assert_array_equal(io.Table(np.arange(3.0), ["a", "b"], big[:, ::2]).to_numpy(), big[:, ::2])
    empty = io.Table(np.zeros(0), ["a"], np.zeros((0, 1)))
    assert len(empty) == 0 and empty.to_numpy().shape == (0, 1)
    assert "time_range=None" in repr(empty)


def test_to_pandas(motion: io.Table) -> None:
    pd = pytest.importorskip("pandas", reason="pandas is not installed (it is optional)")
    df = motion.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == motion.labels and df.shape == (211, 23)
    assert df.index.name == "time"
    np.testing.assert_array_equal(df.index.to_numpy(), motion.time)
    np.testing.assert_array_equal(df.to_numpy(), motion.to_numpy())
    assert df.attrs["name"] == "Coordinates" and df.attrs["in_degrees"] is True


def test_to_pandas_without_pandas(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "pandas", None)  # `import pandas` now fails
    with pytest.raises(ImportError, match=r"to_pandas\(\) needs pandas, which is not installed \(pip install pandas\)"):
        small_table().to_pandas()


def test_read_external_loads(grf: io.ExternalLoads, grf_path: Path) -> None:
    assert grf.name == "Ex2"
    assert grf.path == str(grf_path)
    assert Path(grf.data_path) == grf_path.parent / "subject01_walk1_grf.mot"
    f1, f2 = grf.forces
    assert (f1.name, f1.applied_to_body, f2.name, f2.applied_to_body) == (
        "ExternalForce_1", "calcn_r", "ExternalForce_2", "calcn_l"
    )  # fmt: skip
    assert f1.enabled and f1.force_expressed_in_body == "ground" and f1.point_expressed_in_body == "ground"
    assert (f1.force_identifier, f1.point_identifier, f1.torque_identifier) == (
        "ground_force_v", "ground_force_p", "ground_torque_"
    )  # fmt: skip
    assert f2.force_identifier == "1_ground_force_v"
    data = grf.data
    assert len(data) == 1501 and len(data.labels) == 18 and data.labels[0] == "ground_force_vx"
    assert "ExternalForce_1" in repr(grf) and "calcn_r" in repr(f1)


# --- inverse dynamics against OpenSim ---------------------------------------------------------


def compare_with_reference(ours: io.Table, reference: io.Table) -> float:
    """Max |ours − OpenSim| over every reference column (matched by label) and row (by time)."""
    assert set(reference.labels) <= set(ours.labels)
    np.testing.assert_allclose(ours.time, reference.time, atol=1e-6)  # OpenSim prints 8 decimals
    return max(float(np.max(np.abs(ours.column(label) - reference.column(label)))) for label in reference.labels)


def test_inverse_dynamics_23_dof(
    model23: osc.Model, motion: io.Table, grf: io.ExternalLoads, gait2392: Path
) -> None:
    tau = osc.inverse_dynamics(model23, motion, grf, lowpass_hz=6.0, time_range=(0.5, 2.0))
    assert tau.name == "Inverse Dynamics Generalized Forces" and not tau.in_degrees
    assert tau.labels == [c + ("_force" if c in TRANSLATIONS else "_moment") for c in COORDINATES_23]
    reference = io.read_storage(gait2392 / "reference" / "id" / "opensim_id_subject01_simbody_0.5-2.0s.sto")
    assert len(tau) == len(reference) == 91
    assert compare_with_reference(tau, reference) < ID_TOLERANCE


def test_inverse_dynamics_20_dof(
    model20: osc.Model, motion_path: Path, grf_path: Path, gait2392: Path
) -> None:
    # Paths for the motion and the loads (the data file is found next to the XML).
    tau = osc.inverse_dynamics(model20, motion_path, grf_path, time_range=(0.5, 2.0))
    assert tau.labels == [c + ("_force" if c in TRANSLATIONS else "_moment") for c in model20.coordinate_names]
    reference = io.read_storage(gait2392 / "reference" / "id" / "opensim_id_subject01_simbody_20dof_0.5-2.0s.sto")
    assert len(tau) == len(reference) == 91
    assert compare_with_reference(tau, reference) < ID_TOLERANCE


def test_inverse_dynamics_argument_forms(
    model23: osc.Model, motion: io.Table, motion_path: Path, grf: io.ExternalLoads, grf_path: Path
) -> None:
    """Table or path, loaded loads or path, default arguments: the same numbers."""
    a = osc.inverse_dynamics(model23, motion, grf, time_range=(0.5, 2.0))
    b = osc.inverse_dynamics(model23, str(motion_path), str(grf_path), 6.0, [0.5, 2.0])
    np.testing.assert_array_equal(a.to_numpy(), b.to_numpy())
    np.testing.assert_array_equal(a.time, b.time)
    # A table built in Python with the same values (in degrees) gives the same result.
    copy = io.Table(motion.time, motion.labels, motion.to_numpy(), in_degrees=True)
    c = osc.inverse_dynamics(model23, copy, grf, time_range=(0.5, 2.0))
    np.testing.assert_array_equal(c.to_numpy(), a.to_numpy())


def test_inverse_dynamics_filtering_and_range(model23: osc.Model, motion: io.Table) -> None:
    whole = osc.inverse_dynamics(model23, motion)  # no loads, whole motion, 6 Hz
    assert len(whole) == len(motion)
    # The filter's padded time grid is OpenSim's, a few 1e-7 s off the motion's samples.
    np.testing.assert_allclose(whole.time, motion.time, atol=1e-5)
    raw = osc.inverse_dynamics(model23, motion, lowpass_hz=None)
    negative = osc.inverse_dynamics(model23, motion, lowpass_hz=-1.0)  # OpenSim's "no filtering"
    np.testing.assert_array_equal(raw.to_numpy(), negative.to_numpy())
    assert not np.allclose(raw.to_numpy(), whole.to_numpy())
    part = osc.inverse_dynamics(model23, motion, time_range=(1.0, 1.5))
    assert part.time[0] == pytest.approx(1.0, abs=1e-5) and part.time[-1] == pytest.approx(1.5, abs=1e-5)


def test_inverse_dynamics_from_threads(model20: osc.Model, motion: io.Table, grf: io.ExternalLoads) -> None:
    """The model and the tables are shared read-only by concurrent calls (the GIL is released)."""
    expected = osc.inverse_dynamics(model20, motion, grf, time_range=(0.5, 2.0)).to_numpy()
    results: list[Any] = [None] * 4

    def work(k: int) -> None:
        results[k] = osc.inverse_dynamics(model20, motion, grf, time_range=(0.5, 2.0)).to_numpy()

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, expected)


# --- bad inputs -------------------------------------------------------------------------------


def test_from_osim_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "nowhere" / "model.osim"
    with pytest.raises(osc.ModelFileNotFoundError) as info:
        osc.Model.from_osim(path)
    e = info.value
    assert isinstance(e, FileNotFoundError) and isinstance(e, osc.ModelFileError)
    assert str(path) in str(e) and "cannot read the file" in str(e)
    assert e.errno == errno.ENOENT and e.filename == str(path)


@pytest.mark.parametrize(
    "text, message",
    [
        ("<OpenSimDocument><Model name='m'>", "is not closed"),
        ("<html/>", "not an OpenSim model file"),
        (
            "<OpenSimDocument><Model name='m'><BodySet><objects><Body name='b'><mass>-1</mass></Body>"
            "</objects></BodySet></Model></OpenSimDocument>",
            "mass -1 is negative",
        ),
    ],
    ids=["truncated", "not osim", "negative mass"],
)
def test_malformed_osim(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.osim"
    path.write_text(text)
    with pytest.raises(osc.ModelFileError) as info:
        osc.Model.from_osim(path)
    assert not isinstance(info.value, FileNotFoundError)
    assert str(path) in str(info.value) and message in str(info.value), str(info.value)
    with pytest.raises(osc.ModelFileError, match="^<string>"):
        osc.Model.from_osim_string(text)


def test_unknown_lock_name(osim_path: Path) -> None:
    for lock in (["lumbar_extension", "lumbar_ext"], {"lumbar_ext": 0.0}):
        with pytest.raises(osc.InputError) as info:
            osc.Model.from_osim(osim_path, lock=lock)
        message = str(info.value)
        assert "unknown coordinate 'lumbar_ext' to lock" in message, message
        assert "pelvis_tilt, pelvis_list" in message  # the model's coordinates are listed
        assert isinstance(info.value, ValueError)


@pytest.mark.parametrize(
    "lock, message",
    [
        ("lumbar_extension", "lock: expected a dict {coordinate: value} or a list of coordinate names, got a str (write [name] for one coordinate)"),
        (42, "lock: expected a dict {coordinate: value} or a list of coordinate names, got int"),
        ([1], "lock: coordinate names must be str, got 1"),
        ({"lumbar_extension": "zero"}, "lock['lumbar_extension']: expected a number or None, got 'zero'"),
        ({"lumbar_extension": float("nan")}, "lock['lumbar_extension']: not finite (NaN)"),
    ],
    ids=["str", "int", "int name", "str value", "nan"],
)
def test_bad_lock(osim_path: Path, lock: Any, message: str) -> None:
    with pytest.raises(osc.InputError) as info:
        osc.Model.from_osim(osim_path, lock=lock)
    assert str(info.value) == message


def test_read_storage_errors(tmp_path: Path) -> None:
    missing = tmp_path / "missing.mot"
    with pytest.raises(osc.ModelFileNotFoundError) as info:
        io.read_storage(missing)
    assert info.value.filename == str(missing) and str(missing) in str(info.value)
    bad = tmp_path / "bad.mot"
    bad.write_text("name\nendheader\ntime\ta\tb\n0\t1\t2\n0.1\t1\n")
    with pytest.raises(osc.ModelFileError) as info2:
        io.read_storage(bad)
    assert f"{bad}:5: 2 values for 3 columns" in str(info2.value), str(info2.value)
    with pytest.raises(osc.ModelFileError, match="cannot write the file"):
        io.write_storage(tmp_path / "no" / "such" / "dir.sto", small_table())


def test_table_errors() -> None:
    t3 = np.array([0.0, 1.0, 2.0])
    cases: list[tuple[Any, Any, Any, str]] = [
        (t3, ["a"], np.zeros((3, 2)), "data: expected shape (3, 1) (len(time) rows, len(labels) columns), got (3, 2)"),
        (t3, ["a"], np.zeros(3), "data: expected a 2-D array, got shape (3,)"),
        (t3, ["a"], np.zeros((3, 1), dtype=complex), "data: expected real numbers (a float64 array), got an array of dtype complex128"),
        (t3.reshape(3, 1), ["a"], np.zeros((3, 1)), "time: expected a 1-D array, got shape (3, 1)"),
        ([0.0, 2.0, 1.0], ["a"], np.zeros((3, 1)), "time is not strictly increasing at row 2: 1 follows 2"),
        ([0.0, np.nan, 1.0], ["a"], np.zeros((3, 1)), "time at row 1 is NaN, not a finite number"),
        (t3, ["a", "a"], np.zeros((3, 2)), "column label 'a' appears twice (columns 1 and 2)"),
        (t3, ["time"], np.zeros((3, 1)), "column label \"time\" (column 1)"),
        (t3, ["a b"], np.zeros((3, 1)), "column label \"a b\" (column 1)"),
        (t3, "ab", np.zeros((3, 2)), "labels: expected a list of column names, got a str"),
        (t3, ["a", 2], np.zeros((3, 2)), "labels[1]: expected a str, got int"),
        (t3, 5, np.zeros((3, 1)), "labels: expected a list of column names, got int"),
    ]  # fmt: skip
    for time, labels, data, message in cases:
        with pytest.raises(osc.InputError) as info:
            io.Table(time, labels, data)
        assert str(info.value).startswith(message), (message, str(info.value))
    with pytest.raises(osc.InputError, match="name"):
        io.Table(t3, ["a"], np.zeros((3, 1)), name="two\nlines")


def test_unknown_column(motion: io.Table) -> None:
    with pytest.raises(osc.UnknownNameError) as info:
        motion.column("knee_angle")
    assert isinstance(info.value, KeyError)
    assert str(info.value) == (
        "table 'Coordinates' has no column 'knee_angle' (did you mean 'knee_angle_r', 'knee_angle_l'?)"
    )


def test_read_external_loads_errors(tmp_path: Path, grf_path: Path) -> None:
    with pytest.raises(osc.ModelFileNotFoundError):
        io.read_external_loads(tmp_path / "missing.xml")
    # The data file is resolved next to the XML: a copy elsewhere does not find it.
    moved = tmp_path / "grf.xml"
    moved.write_text(grf_path.read_text())
    with pytest.raises(osc.ModelFileNotFoundError) as info:
        io.read_external_loads(moved)
    assert info.value.filename == str(tmp_path / "subject01_walk1_grf.mot"), str(info.value)
    # An identifier that locates no columns.
    bad = tmp_path / "bad_ids.xml"
    data = grf_path.parent / "subject01_walk1_grf.mot"
    bad.write_text(
        grf_path.read_text()
        .replace("<force_identifier> ground_force_v", "<force_identifier> ground_force_q")
        .replace("<datafile> subject01_walk1_grf.mot", f"<datafile> {data}")
    )
    with pytest.raises(osc.ModelFileError) as info2:
        io.read_external_loads(bad)
    message = str(info2.value)
    assert "ExternalForce 'ExternalForce_1': force identifier 'ground_force_q' locates no three columns" in message


def test_motion_without_a_coordinate_column(model23: osc.Model, motion: io.Table) -> None:
    keep = [j for j, label in enumerate(motion.labels) if label != "knee_angle_r"]
    labels = [motion.labels[j] for j in keep]
    partial = io.Table(motion.time, labels, motion.to_numpy()[:, keep], name="partial", in_degrees=True)
    with pytest.raises(osc.InputError) as info:
        osc.inverse_dynamics(model23, partial)
    assert str(info.value) == (
        "partial: the motion has no column for the model's coordinate 'knee_angle_r' (model 'subject01')"
    )


def test_inverse_dynamics_on_urdf_model(gait20: osc.Model, motion: io.Table) -> None:
    with pytest.raises(osc.InputError) as info:
        osc.inverse_dynamics(gait20, motion)
    assert "inverse_dynamics needs a model imported from an .osim file (Model.from_osim)" in str(info.value)
    assert "'gait20'" in str(info.value)


def test_loads_on_an_unknown_body(model23: osc.Model, motion: io.Table, grf_path: Path, tmp_path: Path) -> None:
    data = grf_path.parent / "subject01_walk1_grf.mot"
    xml = tmp_path / "grf.xml"
    xml.write_text(
        grf_path.read_text()
        .replace("<applied_to_body> calcn_r", "<applied_to_body> calcn_x")
        .replace("<datafile> subject01_walk1_grf.mot", f"<datafile> {data}")
    )
    with pytest.raises(osc.InputError) as info:
        osc.inverse_dynamics(model23, motion, xml, time_range=(0.5, 2.0))
    assert str(info.value) == (
        "external force 'ExternalForce_1' acts on 'calcn_x', which model 'subject01' does not have"
    )


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"lowpass_hz": 0.0}, "lowpass_hz: expected a positive cutoff [Hz], or None or a negative value for no filtering, got 0"),
        ({"lowpass_hz": float("nan")}, "lowpass_hz: expected a positive cutoff [Hz]"),
        ({"lowpass_hz": 100.0}, "processing coordinates: cutoff frequency 100 Hz is not below the Nyquist frequency"),
        ({"time_range": (2.0, 1.0)}, "time_range: (2, 1) must be finite with t_start <= t_end"),
        ({"time_range": (0.0, float("inf"))}, "time_range: (0, inf) must be finite"),
        ({"time_range": (1.0, 2.0, 3.0)}, "time_range: expected (t_start, t_end) in s or None, got (1.0, 2.0, 3.0)"),
        ({"time_range": "0.5-2.0"}, "time_range: expected (t_start, t_end) in s or None, got '0.5-2.0'"),
        ({"time_range": (10.0, 11.0)}, "processing time range: [10, 11] s is outside the motion's time range [0.5, 4] s"),
        ({"external_loads": 3}, "external_loads: expected None, an osc_gait.io.ExternalLoads or the path of an ExternalLoads .xml file, got int"),
    ],
    ids=["zero cutoff", "nan cutoff", "above nyquist", "reversed", "inf", "three", "str", "outside", "loads type"],
)
def test_bad_inverse_dynamics_arguments(
    model23: osc.Model, motion: io.Table, kwargs: dict[str, Any], message: str
) -> None:
    with pytest.raises(osc.InputError) as info:
        osc.inverse_dynamics(model23, motion, **kwargs)
    assert str(info.value).startswith(message), str(info.value)


def test_bad_motion(model23: osc.Model, tmp_path: Path) -> None:
    expected = r"^motion: expected an osc_gait.io.Table or the path of a storage file \(.mot/.sto\), got int"
    with pytest.raises(osc.InputError, match=expected):
        osc.inverse_dynamics(model23, 42)  # type: ignore[arg-type]
    with pytest.raises(osc.ModelFileNotFoundError):
        osc.inverse_dynamics(model23, tmp_path / "missing.mot")
    short = io.Table([0.0, 0.1], COORDINATES_23, np.zeros((2, 23)))
    with pytest.raises(osc.InputError, match="sample"):
        osc.inverse_dynamics(model23, short)


def test_garbage_never_crashes(model23: osc.Model, motion: io.Table, osim_path: Path) -> None:
    """Odd objects in every argument raise an OscError or a TypeError, nothing else."""
    garbage: list[Any] = [
        None, 0, -1, 1.5, float("nan"), "x", b"bytes", {"a": 1}, {1, 2}, object(), [], [[]], [None], [1, "a"],
        (1.0,), (1.0, 2.0, 3.0), np.zeros((2, 2)), np.array(1.0), np.zeros(3, dtype=complex), iter([1.0, 2.0]),
        memoryview(b"xy"), motion, model23,
    ]  # fmt: skip
    for g in garbage:
        calls: list[Callable[[], Any]] = [
            lambda: io.Table(g, ["a"], np.zeros((1, 1))),
            lambda: io.Table([0.0], g, np.zeros((1, 1))),
            lambda: io.Table([0.0], ["a"], g),
            lambda: io.Table([0.0], ["a"], np.zeros((1, 1)), name=g),
            lambda: osc.Model.from_osim(osim_path, lock=g),
            lambda: osc.inverse_dynamics(model23, g),
            lambda: osc.inverse_dynamics(model23, motion, external_loads=g),
            lambda: osc.inverse_dynamics(model23, motion, lowpass_hz=g),
            lambda: osc.inverse_dynamics(model23, motion, time_range=g),
            lambda: motion.column(g),
        ]
        for call in calls:  # called at once, with this g
            try:
                call()
            except (osc.OscError, TypeError):
                pass
    assert len(osc.inverse_dynamics(model23, motion, time_range=(0.5, 0.6))) > 0
