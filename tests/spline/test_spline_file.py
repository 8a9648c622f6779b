import json

import numpy as np
import pytest
from cases import smooth_path
from scipy.spatial.transform import Rotation

from quatspline import QuaternionBSpline

CASES = [
    ("paper", "newton", {}),
    ("paper", "fixed-point", {}),
    ("natural", "newton", {}),
    ("clamped", "newton", {"start_rate": [0.1, -0.2, 0.3], "end_rate": [0.0, 0.05, -0.1]}),
    ("not-a-knot", "newton", {}),
]


def _queries(s):
    t = s.times
    rng = np.random.default_rng(3)
    return np.sort(rng.uniform(t[0], t[-1], 200))


@pytest.mark.parametrize("boundary,solver,kw", CASES)
def test_loaded_spline_evaluates_bit_identically(tmp_path, boundary, solver, kw):
    t, r = smooth_path(20, seed=5)
    s = QuaternionBSpline(t, r, boundary=boundary, solver=solver, **kw)
    path = tmp_path / "s.json"
    s.save(path)
    back = QuaternionBSpline.load(path)
    tq = _queries(s)
    for order in range(4):
        for frame in ("body", "space"):
            a, b = s(tq, order, frame), back(tq, order, frame)
            if order == 0:
                a, b = a.as_quat(), b.as_quat()
            assert np.array_equal(a, b), (order, frame)
            for x in (float(tq[7]), tq[:3]):  # scalar and small-batch paths
                a, b = s(x, order, frame), back(x, order, frame)
                if order == 0:
                    a, b = a.as_quat(), b.as_quat()
                assert np.array_equal(a, b), (order, frame, x)
    assert np.array_equal(back.knots, s.knots) and np.array_equal(back.times, s.times)
    assert back.boundary == boundary and back.solver == solver
    assert back.iterations == s.iterations and back.residual == s.residual
    assert back.residual_history == s.residual_history and back.converged
    assert np.array_equal(back.control_points.as_quat(), s.control_points.as_quat())


def test_links_beyond_pi_survive_a_round_trip(tmp_path):
    r = Rotation.random(10, random_state=4)
    t = np.arange(10.0)
    s = QuaternionBSpline(t, r, boundary="natural")
    assert np.max(np.linalg.norm(s._links, axis=1)) > np.pi  # the controls alone do not suffice
    s.save(tmp_path / "s.json")
    back = QuaternionBSpline.load(tmp_path / "s.json")
    tq = np.linspace(0, 9, 301)
    assert np.array_equal(s(tq).as_quat(), back(tq).as_quat())
    assert np.array_equal(s(tq, 1), back(tq, 1))


def test_metadata_stored_verbatim(tmp_path):
    t, r = smooth_path(8, seed=1)
    s = QuaternionBSpline(t, r)
    meta = {"wheel_centre": {"fit": "cubic", "coeffs": [1.5, -2.0, 0.1]}, "note": "ü"}
    s.save(tmp_path / "s.json", metadata=meta)
    back = QuaternionBSpline.load(tmp_path / "s.json")
    assert back.metadata == meta
    doc = json.loads((tmp_path / "s.json").read_text())
    assert doc["metadata"] == meta and doc["version"] == 1
    with pytest.raises(ValueError, match="metadata cannot be stored as JSON"):
        s.save(tmp_path / "bad.json", metadata={"x": object()})
    with pytest.raises(ValueError, match="metadata must be a dict"):
        s.save(tmp_path / "bad.json", metadata=[1, 2])


def _saved(tmp_path):
    t, r = smooth_path(8, seed=1)
    path = tmp_path / "s.json"
    QuaternionBSpline(t, r).save(path)
    return path, json.loads(path.read_text())


def _write(path, doc):
    path.write_text(json.dumps(doc))
    return path


@pytest.mark.parametrize(
    "edit,match",
    [
        (lambda d: d.update(version=2), "format version 2 is newer"),
        (lambda d: d.update(version="1"), "invalid format version"),
        (lambda d: d.pop("format"), "not a quatspline spline file"),
        (lambda d: d["state"].pop("links"), "missing 'state.links'"),
        (lambda d: d["state"]["links"].pop(), r"'links' has shape \(8, 3\), expected \(9, 3\)"),
        (lambda d: d["knots"].__setitem__(0, -99.0), "knots do not follow from its times"),
        (lambda d: d["quaternions"][0].__setitem__(0, 5.0), "not unit quaternions"),
        (lambda d: d.update(boundary="periodic"), "unknown boundary 'periodic'"),
        (lambda d: d.update(times=d["times"][::-1]), "strictly increasing"),
        (lambda d: d.update(extrapolate="no"), "'extrapolate' must be true or false"),
        (lambda d: d["state"]["controls"][0].__setitem__(0, "x"), "must be an array of numbers"),
    ],
)
def test_corrupt_files_raise_clear_value_errors(tmp_path, edit, match):
    path, doc = _saved(tmp_path)
    edit(doc)
    with pytest.raises(ValueError, match=match):
        QuaternionBSpline.load(_write(path, doc))


def test_not_json_raises_value_error(tmp_path):
    path = tmp_path / "s.json"
    path.write_text('{"format": "quatspline.Quat')
    with pytest.raises(ValueError, match="invalid JSON"):
        QuaternionBSpline.load(path)
    path.write_bytes(b"\xff\xfe\x00")
    with pytest.raises(ValueError, match="not a quatspline spline file"):
        QuaternionBSpline.load(path)
