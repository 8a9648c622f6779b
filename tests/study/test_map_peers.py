"""Map peers: node reproduction, convergence order, sign continuity, range, the BMW map."""

import numpy as np
import pytest
from scipy.interpolate import RectBivariateSpline
from scipy.spatial.transform import Rotation

from quatspline import angle_between
from quatspline.study.studies.map_peers import (
    MAP_PEER_BOUNDARIES,
    MAP_PEERS,
    BicubicQuat,
    grid_signs,
    time_per_query,
)
from quatspline.suspension import load_model

NAMES = list(MAP_PEERS)
NODE_TOL = 1e-9  # rad; measured ~2e-16 on both maps below
BMW = "/work/main/configs/suspension/bmw_e90_front.yaml"

# Max error (rad) of each peer against the BMW E90 steered truth on a dense
# 321 x 241 grid over travel +-80 mm x rack +-60 mm, fitted on the 33 x 17
# uniform grid (measured; QuaternionSurface not-a-knot gives 3.480e-06 there).
# The nested RotationSpline is close to bilinear: scipy's chord-rate end
# conditions make it O(h^2) near the edges (its worst point is at the corner
# travel 78 mm, rack -57 mm; 1.3e-05 inside |travel| <= 60, |rack| <= 45).
BMW_MAX_ERROR = {
    "bilinear-slerp": 2.9083e-04,
    "bicubic-quat": 3.3513e-06,
    "bicubic-rotvec": 3.4812e-06,
    "nested-rotationspline": 2.0493e-04,
}


def field(t, r):
    """A smooth, non-commuting rotation field on travel x rack (mm)."""
    x, y = np.asarray(t) / 80.0, np.asarray(r) / 60.0
    v = np.stack(
        [
            0.3 * np.sin(1.5 * x) + 0.1 * x * y,
            0.2 * np.cos(x + 0.7 * y),
            0.5 * y + 0.1 * np.sin(2.0 * x * y),
        ],
        axis=-1,
    )
    return Rotation.from_rotvec(v.reshape(-1, 3))


def stretched(n, lo, hi):
    """A non-uniform grid of n points on [lo, hi] (steps vary by a factor ~1.5)."""
    s = np.linspace(0.0, 1.0, n)
    s = s + 0.08 * np.sin(np.pi * s) * np.cos(1.3 * s)
    return lo + (hi - lo) * (s - s[0]) / (s[-1] - s[0])


def grid_data(nt, nr):
    t, r = stretched(nt, -80.0, 80.0), stretched(nr, -60.0, 60.0)
    tt, rr = np.meshgrid(t, r, indexing="ij")
    return t, r, field(tt.ravel(), rr.ravel())


def cell_centres(t, r):
    tt, rr = np.meshgrid(0.5 * (t[1:] + t[:-1]), 0.5 * (r[1:] + r[:-1]), indexing="ij")
    return tt.ravel(), rr.ravel()


@pytest.fixture(scope="module")
def smooth():
    return grid_data(17, 9)


@pytest.fixture(scope="module")
def bmw():
    model = load_model(BMW)
    t, r = np.linspace(-80.0, 80.0, 33), np.linspace(-60.0, 60.0, 17)
    tt, rr = np.meshgrid(t, r, indexing="ij")
    rot = model.state(tt.ravel(), rr.ravel()).rotation
    td, rd = np.meshgrid(np.linspace(-80.0, 80.0, 321), np.linspace(-60.0, 60.0, 241),
                         indexing="ij")  # fmt: skip
    td, rd = td.ravel(), rd.ravel()
    return t, r, rot, td, rd, model.state(td, rd).rotation


def test_registry():
    assert NAMES == ["bilinear-slerp", "bicubic-quat", "bicubic-rotvec", "nested-rotationspline"]
    assert MAP_PEER_BOUNDARIES == dict.fromkeys(NAMES, "-")
    for name, cls in MAP_PEERS.items():
        assert cls.name == name and cls.boundary == "-"


@pytest.mark.parametrize("name", NAMES)
def test_reproduces_nodes(name, smooth):
    t, r, rot = smooth
    tt, rr = np.meshgrid(t, r, indexing="ij")
    m = MAP_PEERS[name](t, r, rot)
    assert np.max(angle_between(m(tt.ravel(), rr.ravel()), rot)) <= NODE_TOL
    # the same from quaternion arrays (nt, nr, 4)
    m = MAP_PEERS[name](t, r, rot.as_quat().reshape(t.size, r.size, 4))
    assert np.max(angle_between(m(tt.ravel(), rr.ravel()), rot)) <= NODE_TOL


@pytest.mark.parametrize("name", NAMES)
def test_shapes(name, smooth):
    t, r, rot = smooth
    m = MAP_PEERS[name](t, r, rot)
    assert m(0.3, -1.2).single
    out = m(np.linspace(-80.0, 80.0, 7), 5.0)  # broadcast
    assert isinstance(out, Rotation) and len(out) == 7
    single = m(12.5, 7.0)
    assert angle_between(single, m([12.5], [7.0])[0]) <= 1e-15


# Measured ratios of the max error at the cell centres, 17 x 9 -> 33 x 17 (steps
# halved, same stretching): bilinear 3.68 (order 1.9), bicubic-quat 13.0 and
# bicubic-rotvec 12.7 (order 3.7; 14.8 at the next halving), nested 3.71 (order
# 1.9, from scipy's chord-rate end rates; inside |t| <= 40, |r| <= 30 it is 11.5).
@pytest.mark.parametrize(
    ("name", "lo", "hi"),
    [
        ("bilinear-slerp", 2.0**1.6, 2.0**2.4),
        ("bicubic-quat", 2.0**3.0, 2.0**4.5),
        ("bicubic-rotvec", 2.0**3.0, 2.0**4.5),
        ("nested-rotationspline", 2.0**1.6, 2.0**2.4),
    ],
)
def test_convergence_order(name, lo, hi):
    errors, inner = [], []
    for nt, nr in ((17, 9), (33, 17)):
        t, r, rot = grid_data(nt, nr)
        tq, rq = cell_centres(t, r)
        e = angle_between(MAP_PEERS[name](t, r, rot)(tq, rq), field(tq, rq))
        errors.append(np.max(e))
        inner.append(np.max(e[(np.abs(tq) <= 40.0) & (np.abs(rq) <= 30.0)]))
    assert lo < errors[0] / errors[1] < hi
    if name == "nested-rotationspline":  # cubic away from the edges
        assert inner[0] / inner[1] > 2.0**3.0


def checkerboard_flipped(rot, nt, nr):
    q = rot.as_quat().reshape(nt, nr, 4)
    a, b = np.meshgrid(np.arange(nt), np.arange(nr), indexing="ij")
    return q * np.where((a + b) % 2 == 1, -1.0, 1.0)[..., None]


def test_bicubic_quat_alternating_signs(smooth):
    t, r, rot = smooth
    flipped = checkerboard_flipped(rot, t.size, r.size)
    # really discontinuous along both axes
    assert np.all(np.sum(flipped[1:] * flipped[:-1], axis=2) < 0.0)
    assert np.all(np.sum(flipped[:, 1:] * flipped[:, :-1], axis=2) < 0.0)
    fixed = grid_signs(flipped)
    assert np.all(np.sum(fixed[1:] * fixed[:-1], axis=2) > 0.0)
    assert np.all(np.sum(fixed[:, 1:] * fixed[:, :-1], axis=2) > 0.0)
    tq, rq = cell_centres(t, r)
    a = BicubicQuat(t, r, rot)(tq, rq)
    b = BicubicQuat(t, r, flipped)(tq, rq)
    assert np.max(angle_between(a, b)) <= 1e-14
    assert np.max(angle_between(b, field(tq, rq))) < 1e-3
    # without the sign pass the same spline is useless: the test is not vacuous
    naive = Rotation.from_quat(np.stack([
        RectBivariateSpline(t, r, flipped[:, :, k], kx=3, ky=3, s=0).ev(tq, rq)
        for k in range(4)
    ], axis=1))  # fmt: skip
    assert np.max(angle_between(naive, field(tq, rq))) > 0.5


@pytest.mark.parametrize("name", NAMES)
def test_sign_invariance(name, smooth):
    t, r, rot = smooth
    flipped = checkerboard_flipped(rot, t.size, r.size)
    tq, rq = cell_centres(t, r)
    a = MAP_PEERS[name](t, r, rot)(tq, rq)
    b = MAP_PEERS[name](t, r, flipped)(tq, rq)
    assert np.max(angle_between(a, b)) <= 1e-12


def test_bicubic_quat_rejects_a_winding_grid():
    # a rotation about z by the polar angle around the grid centre: once round
    # a cell the quaternion turns by pi, so no sign choice is continuous
    t = r = np.arange(4.0)
    tt, rr = np.meshgrid(t, r, indexing="ij")
    angle = np.arctan2(rr - 1.5, tt - 1.5).ravel()
    rot = Rotation.from_rotvec(angle[:, None] * np.array([0.0, 0.0, 1.0]))
    with pytest.raises(ValueError, match="no continuous quaternion signs"):
        BicubicQuat(t, r, rot)


@pytest.mark.parametrize("name", NAMES)
def test_outside_raises(name, smooth):
    t, r, rot = smooth
    m = MAP_PEERS[name](t, r, rot)
    with pytest.raises(ValueError, match="travel query"):
        m([0.0, 80.0 + 1e-9], [0.0, 0.0])
    with pytest.raises(ValueError, match="rack query"):
        m([0.0, 0.0], [0.0, -60.0 - 1e-9])
    with pytest.raises(ValueError, match="travel query"):
        m(np.nan, 0.0)
    m([-80.0, 80.0], [-60.0, 60.0])  # the corners themselves are inside


@pytest.mark.parametrize("name", NAMES)
def test_bad_grids(name, smooth):
    t, r, rot = smooth
    with pytest.raises(ValueError, match="travel-major"):
        MAP_PEERS[name](t, r, rot[:-1])
    with pytest.raises(ValueError, match="strictly increasing"):
        MAP_PEERS[name](t[::-1], r, rot)


@pytest.mark.parametrize("name", NAMES)
def test_bmw_steered_map(name, bmw):
    t, r, rot, td, rd, truth = bmw
    m = MAP_PEERS[name](t, r, rot)
    tt, rr = np.meshgrid(t, r, indexing="ij")
    assert np.max(angle_between(m(tt.ravel(), rr.ravel()), rot)) <= NODE_TOL
    err = float(np.max(angle_between(m(td, rd), truth)))
    assert err <= 2.0 * BMW_MAX_ERROR[name]


def test_bmw_signs_continuous(bmw):
    t, r, rot = bmw[:3]
    q = grid_signs(rot.as_quat().reshape(t.size, r.size, 4), int(np.argmin(np.abs(r))))
    assert np.min(np.sum(q[1:] * q[:-1], axis=2)) > 0.99
    assert np.min(np.sum(q[:, 1:] * q[:, :-1], axis=2)) > 0.99


def test_time_per_query(smooth):
    t, r, rot = smooth
    m = MAP_PEERS["bilinear-slerp"](t, r, rot)
    tq, rq = cell_centres(t, r)
    us = time_per_query(m, tq, rq, repeats=2)
    assert isinstance(us, float) and 0.0 < us < 1e5
