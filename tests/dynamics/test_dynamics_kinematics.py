"""The kinematics sources' fast paths against the vectorised ones, and their derivatives.

Tolerances: the exact fast path runs the chain in float64, the reference in
extended precision; trilateration at ~1 m coordinates loses ~10 ulp, and
each travel derivative divides by ``ds/dtheta`` once more (second
derivatives by its cube), so values agree to ~1e-15, first derivatives to
~1e-13 and second derivatives to ~1e-11 relative inside 90 % of the range
(measured: up to 1e-10 at the very ends, where ``ds/dtheta -> 0``). The
table's scalar path computes the same formulas as its vectorised kernel in
another order: 1e-14 relative. Central differences with step ``h`` err by
``h^2 f''' / 6`` plus rounding ``eps f / h``: ``h = 1e-3`` mm gives ~1e-9
relative on these smooth functions.
"""

import numpy as np
import pytest
from dynamics_cases import GEOMETRIES, exact, table
from hypothesis import given, settings
from hypothesis import strategies as st

from quatspline.dynamics import ReferenceKinematics


def _rel(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def _same_sign(q, ref):
    q = np.asarray(q)
    return q if q @ np.asarray(ref) >= 0 else -q


@pytest.mark.parametrize("geometry", [*GEOMETRIES, "sedan", "generic"])
def test_exact_fast_path_equals_the_vectorised_state(geometry):
    if geometry in GEOMETRIES:
        fast = exact(geometry)
    else:
        from quatspline.dynamics import ExactKinematics
        from quatspline.suspension import load_model

        fast = ExactKinematics(load_model(f"configs/suspension/{geometry}.yaml"))
    slow = ReferenceKinematics(fast.model)
    lo, hi = fast.travel_limits
    for s in np.linspace(0.9 * lo, 0.9 * hi, 13).tolist():
        a, b = fast(s), slow(s)
        assert abs(a.travel - s) <= 1e-12 * max(1.0, abs(s))
        assert _rel(a.wheel_centre, b.wheel_centre) < 1e-14
        assert _rel(_same_sign(a.quaternion, b.quaternion), b.quaternion) < 1e-14
        assert _rel(a.velocity, b.velocity) < 1e-12
        assert _rel(a.omega, b.omega) < 1e-12
        assert _rel(a.acceleration, b.acceleration) < 1e-10
        assert _rel(a.alpha, b.alpha) < 1e-10


@settings(max_examples=40, deadline=None)
@given(s=st.floats(-99.0, 99.0))
def test_table_fast_path_equals_the_vectorised_queries(s):
    src = table("hmmwv_front")
    jet, pose = src(s), src.pose
    arr = np.array([s] * 9)  # more than the point path's batch: the vectorised kernels
    assert _rel(_same_sign(jet.quaternion, pose(arr).as_quat()[0]), pose(arr).as_quat()[0]) < 1e-14
    assert _rel(jet.omega, pose(arr, 1)[0]) < 1e-14
    # alpha (rad/mm^2) is a sum of terms of size |omega| / h (second basis derivatives ~ 1/h^2
    # times log steps ~ |omega| h, h the knot spacing) that cancel to ~1e-3 of it here: the two
    # operation orders round relative to that size (measured: <= 8.5e-16 of it over 8000
    # random travels; 6e-13 of |alpha| alone at 98.8 mm, where alpha is smallest).
    alpha, omega = pose(arr, 2)[0], np.asarray(jet.omega)
    h = float(np.min(np.diff(pose.times)))
    scale = float(np.max(np.abs(alpha))) + float(np.sqrt(omega @ omega)) / h
    assert np.max(np.abs(np.asarray(jet.alpha) - alpha)) <= 1e-14 * scale
    for k, got in enumerate((jet.wheel_centre, jet.velocity, jet.acceleration)):
        assert _rel(got, pose.wheel_centre(arr, k)[0]) < 1e-14
    # and the spline's scalar order-2 query is that path
    assert np.array_equal(pose(float(s), 2), np.array(jet.alpha))


@pytest.mark.parametrize("which", ["exact", "table"])
@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_second_derivatives_by_central_differences(geometry, which):
    src = exact(geometry) if which == "exact" else table(geometry)
    h = 1e-3
    for s in (-73.3, -12.1, 0.0, 41.7, 88.8):
        lo, mid, hi = src(s - h), src(s), src(s + h)
        fd_acc = (np.array(hi.velocity) - np.array(lo.velocity)) / (2 * h)
        fd_alpha = (np.array(hi.omega) - np.array(lo.omega)) / (2 * h)
        fd_vel = (np.array(hi.wheel_centre) - np.array(lo.wheel_centre)) / (2 * h)
        assert _rel(fd_acc, mid.acceleration) < 1e-6
        assert _rel(fd_alpha, mid.alpha) < 1e-6
        assert _rel(fd_vel, mid.velocity) < 1e-9


def test_outside_the_range_is_an_error():
    with pytest.raises(ValueError, match="outside the reachable range"):
        exact("hmmwv_front")(1e4)
    with pytest.raises(ValueError):
        table("hmmwv_front")(150.0)


@pytest.mark.parametrize("boundary", ["paper", "clamped"])
def test_table_from_the_model(boundary):
    # Clamped: the exact end rates are the curve's (the end condition, to the
    # solver's tolerance 1e-14 and rounding); inside, the 33-point table is
    # close to the exact kinematics (the interpolation error, < 1e-5 rad/mm).
    src = exact("bmw_e90_front")
    from quatspline.dynamics import TableKinematics

    tab = TableKinematics.from_model(src.model, np.linspace(-80.0, 80.0, 33), boundary)
    assert tab.name == f"table:{boundary}-n33" and tab.travel_limits == (-80.0, 80.0)
    if boundary == "clamped":
        for s in (-80.0, 80.0):
            assert _rel(tab(s).omega, src(s).omega) < 1e-12
            assert _rel(tab(s).velocity, src(s).velocity) < 1e-12
    for s in (-61.3, 7.7, 55.5):
        assert np.max(np.abs(np.subtract(tab(s).omega, src(s).omega))) < 1e-5
        assert np.max(np.abs(np.subtract(tab(s).wheel_centre, src(s).wheel_centre))) < 1e-3
