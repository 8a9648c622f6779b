"""Peer interpolators: interpolation, sign invariance, shapes, agreement with direct calls."""

import numpy as np
import pytest
import quaternion
from scipy.spatial.transform import Rotation, RotationSpline, Slerp

from quatspline import angle_between
from quatspline.study.studies.peers import (
    PEER_BOUNDARIES,
    PEERS,
    Interpolant,
    _from_wxyz,
    _to_wxyz,
    continuous_signs,
    fit_peer,
)

# Every peer reproduces a data point by construction (segment start = data
# rotation, or an exact rotvec/quaternion round trip), so only rounding
# remains (~1e-16 rad measured); 1e-12 rad leaves four orders of margin.
DATA_TOL = 1e-12


def smooth_path(t):
    """A smooth, non-commuting path: rotation vector with a wandering axis."""
    v = np.stack([0.4 * np.sin(t), 0.3 * np.cos(1.3 * t), 0.2 * t], axis=1)
    return Rotation.from_rotvec(v)


@pytest.fixture(scope="module")
def data():
    t = np.cumsum(np.r_[0.0, np.linspace(0.2, 0.6, 13)])  # non-uniform
    return t, smooth_path(t)


@pytest.mark.parametrize("name", PEERS)
def test_interpolates_data(name, data):
    t, r = data
    f = fit_peer(name, t, r)
    assert isinstance(f, Interpolant)
    assert f.name == name and f.boundary == PEER_BOUNDARIES[name]
    assert np.max(angle_between(f(t), r)) <= DATA_TOL


@pytest.mark.parametrize("name", PEERS)
def test_sign_flips_in_input(name, data):
    t, r = data
    q = r.as_quat()
    flipped = q * np.where(np.arange(len(q)) % 3 == 1, -1.0, 1.0)[:, None]
    assert np.any(np.sum(flipped[1:] * flipped[:-1], axis=1) < 0)  # really discontinuous
    tq = np.linspace(t[0], t[-1], 301)
    a = fit_peer(name, t, q)(tq)
    b = fit_peer(name, t, flipped)(tq)
    # same rotations in, same curve out (up to rounding of the sign handling)
    assert np.max(angle_between(a, b)) <= DATA_TOL
    assert np.max(angle_between(fit_peer(name, t, flipped)(t), r)) <= DATA_TOL


@pytest.mark.parametrize("name", PEERS)
def test_shapes_and_range(name, data):
    t, r = data
    f = fit_peer(name, t, r)
    out = f(np.linspace(t[0], t[-1], 37))
    assert isinstance(out, Rotation) and len(out) == 37
    assert f(0.5 * (t[0] + t[1])).single
    with pytest.raises(ValueError, match="outside the data range"):
        f([t[-1] + 1e-9])


@pytest.mark.parametrize("name", PEERS)
def test_close_to_a_smooth_path(name, data):
    # sanity of each peer's accuracy on coarse data (steps up to 0.28 rad):
    # every peer stays within 15 % of the largest step (worst measured: Slerp's
    # chord error, 10 %; the cubic peers 1-7 %)
    t, r = data
    tq = np.linspace(t[0], t[-1], 401)
    bound = 0.15 * np.max(angle_between(r[:-1], r[1:]))
    assert np.max(angle_between(fit_peer(name, t, r)(tq), smooth_path(tq))) < bound


def test_rotationspline_and_slerp_agree_with_scipy(data):
    t, r = data
    tq = np.linspace(t[0], t[-1], 201)
    np.testing.assert_array_equal(
        fit_peer("scipy-rotationspline", t, r)(tq).as_quat(), RotationSpline(t, r)(tq).as_quat()
    )
    np.testing.assert_array_equal(
        fit_peer("scipy-slerp", t, r)(tq).as_quat(), Slerp(t, r)(tq).as_quat()
    )


def test_squad_agrees_with_numpy_quaternion(data):
    t, r = data
    tq = np.linspace(t[0], t[-1], 201)
    q = continuous_signs(r.as_quat())
    wxyz = np.c_[q[:, 3], q[:, :3]]  # written out independently of _to_wxyz
    direct = quaternion.as_float_array(quaternion.squad(quaternion.from_float_array(wxyz), t, tq))
    ours = fit_peer("squad", t, r)(tq)
    assert np.max(angle_between(ours, Rotation.from_quat(np.c_[direct[:, 1:], direct[:, 0]]))) == 0


def test_scalar_order_conversion():
    # numpy-quaternion is scalar-first: 90 deg about z must rotate x to y in both libraries
    xyzw = np.array([0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)])
    q = quaternion.from_float_array(_to_wxyz(xyzw))
    np.testing.assert_allclose(quaternion.rotate_vectors(q, [1.0, 0, 0]), [0, 1, 0], atol=1e-15)
    np.testing.assert_array_equal(_from_wxyz(_to_wxyz(xyzw)), xyzw)


def test_continuous_signs():
    q = smooth_path(np.linspace(0, 3, 20)).as_quat()
    q[5:9] *= -1
    c = continuous_signs(q)
    assert np.all(np.sum(c[1:] * c[:-1], axis=1) >= 0)
    assert np.max(angle_between(Rotation.from_quat(c), Rotation.from_quat(q))) == 0


@pytest.mark.parametrize("name", ["rotvec-cubic-natural", "rotvec-cubic-not-a-knot"])
def test_rotvec_unwrapped_beyond_pi(name):
    # uniform rotation about z by up to 1.6 pi from the first point: the rotation
    # vector relative to the first point is linear in t once unwrapped, which a
    # cubic spline reproduces exactly (rounding only, ~1e-15 rad)
    t = np.linspace(0.0, 1.0, 9)
    truth = lambda s: Rotation.from_rotvec(np.outer(1.6 * np.pi * s, [0, 0, 1]))  # noqa: E731
    tq = np.linspace(0, 1, 301)
    assert np.max(angle_between(fit_peer(name, t, truth(t))(tq), truth(tq))) < 1e-12


def test_unknown_peer_lists_names(data):
    t, r = data
    with pytest.raises(ValueError, match="scipy-rotationspline.*rotvec-cubic-not-a-knot"):
        fit_peer("bezier", t, r)


def test_bad_data(data):
    t, r = data
    with pytest.raises(ValueError, match="differ in length"):
        fit_peer("squad", t[:-1], r)
    with pytest.raises(ValueError, match="strictly increasing"):
        fit_peer("squad", t[::-1], r)
