"""The method registry: one call for the paper's curve and the peers."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quatspline import QuaternionBSpline
from quatspline.study.studies.methods import METHODS, fit_method
from quatspline.study.studies.peers import PEER_BOUNDARIES, PEERS


@pytest.fixture(scope="module")
def data():
    t = np.array([0.0, 0.5, 1.2, 1.6, 2.5, 3.0, 3.4])
    r = Rotation.from_rotvec(np.stack([0.3 * np.sin(t), 0.2 * t, 0.1 * np.cos(t)], axis=1))
    return t, r


@pytest.mark.parametrize("boundary", [None, "paper", "natural", "not-a-knot"])
def test_quatspline_matches_direct(data, boundary):
    t, r = data
    f = fit_method("quatspline", t, r, boundary=boundary)
    expected = "paper" if boundary is None else boundary
    assert f.name == "quatspline" and f.boundary == expected
    assert isinstance(f.impl, QuaternionBSpline)
    tq = np.linspace(t[0], t[-1], 57)
    direct = QuaternionBSpline(t, r, boundary=expected, solver="newton")(tq)
    np.testing.assert_array_equal(f(tq).as_quat(), direct.as_quat())


def test_quatspline_clamped_and_fixed_point(data):
    t, r = data
    f = fit_method("quatspline", t, r, "clamped", start_rate=[0, 0.2, 0.1], end_rate=[0, 0.2, 0])
    assert f.boundary == "clamped"
    np.testing.assert_allclose(f.impl(t[0], order=1), [0, 0.2, 0.1], atol=1e-12)
    g = fit_method("quatspline", t, r, solver="fixed-point")
    assert g.impl.solver == "fixed-point"
    with pytest.raises(ValueError, match="clamped"):
        fit_method("quatspline", t, r, "clamped")


@pytest.mark.parametrize("name", PEERS)
def test_peers_through_registry(data, name):
    t, r = data
    f = fit_method(name, t, r)
    assert f.name == name and f.boundary == PEER_BOUNDARIES[name]
    assert len(f(np.linspace(t[0], t[-1], 5))) == 5
    assert fit_method(name, t, r, boundary=PEER_BOUNDARIES[name]).name == name


def test_errors(data):
    t, r = data
    assert METHODS[0] == "quatspline" and set(PEERS) <= set(METHODS)
    with pytest.raises(ValueError, match="quatspline.*squad"):
        fit_method("hermite", t, r)
    with pytest.raises(ValueError, match="fixed end condition"):
        fit_method("squad", t, r, boundary="natural")
    with pytest.raises(ValueError, match="only to 'quatspline'"):
        fit_method("scipy-slerp", t, r, start_rate=[0, 0, 0])
