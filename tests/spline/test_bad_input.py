import numpy as np
import pytest
from cases import smooth_path
from scipy.spatial.transform import Rotation

from quatspline import ConvergenceError, QuaternionBSpline, angle_between


@pytest.fixture(scope="module")
def data():
    return smooth_path(8, seed=2)


@pytest.mark.parametrize(
    "times,match",
    [
        ([0, 1, 1, 2, 3, 4, 5, 6], r"strictly increasing: times\[1\]=1.0 >= times\[2\]=1.0"),
        ([0, 2, 1, 3, 4, 5, 6, 7], "strictly increasing"),
        ([0, 1, np.nan, 3, 4, 5, 6, 7], "NaN or inf at index 2"),
        ([0, 1, 2, 3, 4, 5, 6, np.inf], "NaN or inf at index 7"),
        (np.zeros((8, 1)), "must be 1-D"),
    ],
)
def test_bad_times(data, times, match):
    with pytest.raises(ValueError, match=match):
        QuaternionBSpline(times, data[1])


def test_too_few_points():
    with pytest.raises(ValueError, match="at least 2 points, got 1"):
        QuaternionBSpline([0.0], Rotation.identity(1))
    t, r = smooth_path(3)
    with pytest.raises(ValueError, match="at least 4 points, got 3"):
        QuaternionBSpline(t, r, boundary="not-a-knot", solver="newton")


def test_length_mismatch(data):
    t, r = data
    with pytest.raises(ValueError, match="differ in length: 7 times, 8 rotations"):
        QuaternionBSpline(t[:-1], r)


def test_quaternion_arrays(data):
    t, r = data
    q = r.as_quat()
    bad = q.copy()
    bad[3] = 0.0
    with pytest.raises(ValueError, match=r"zero-norm quaternion \(index 3\)"):
        QuaternionBSpline(t, bad)
    bad = q.copy()
    bad[5, 1] = np.nan
    with pytest.raises(ValueError, match=r"NaN or inf \(quaternion 5\)"):
        QuaternionBSpline(t, bad)
    with pytest.raises(
        ValueError, match=r"\(n, 4\) scalar-last quaternion array, got shape \(8, 3\)"
    ):
        QuaternionBSpline(t, q[:, :3])
    with pytest.raises(ValueError, match="got a single Rotation"):
        QuaternionBSpline(t, r[0])
    # Non-unit quaternions are normalised, as scipy does.
    a = QuaternionBSpline(t, q * 3.0)
    b = QuaternionBSpline(t, q)
    np.testing.assert_allclose(a.control_points.as_quat(), b.control_points.as_quat(), atol=1e-15)


def test_names_and_combinations(data):
    t, r = data
    with pytest.raises(ValueError, match="unknown boundary 'periodic'"):
        QuaternionBSpline(t, r, boundary="periodic")
    with pytest.raises(ValueError, match="unknown solver 'lbfgs'"):
        QuaternionBSpline(t, r, solver="lbfgs")
    for bc in ("natural", "clamped", "not-a-knot"):
        with pytest.raises(ValueError, match=f"supports only boundary='paper', not '{bc}'"):
            QuaternionBSpline(
                t, r, boundary=bc, solver="fixed-point", start_rate=[0, 0, 0], end_rate=[0, 0, 0]
            )
    with pytest.raises(ValueError, match="needs both start_rate and end_rate"):
        QuaternionBSpline(t, r, boundary="clamped", solver="newton", start_rate=[0, 0, 0])
    with pytest.raises(ValueError, match="apply only to boundary='clamped'"):
        QuaternionBSpline(t, r, solver="newton", end_rate=[0, 0, 0])
    with pytest.raises(ValueError, match="start_rate must be a 3-vector"):
        QuaternionBSpline(
            t, r, boundary="clamped", solver="newton", start_rate=[0, 0], end_rate=[0, 0, 0]
        )
    with pytest.raises(ValueError, match="end_rate contains NaN"):
        QuaternionBSpline(
            t, r, boundary="clamped", solver="newton", start_rate=[0, 0, 0], end_rate=[0, np.nan, 0]
        )
    with pytest.raises(ValueError, match="tol must be a positive finite number"):
        QuaternionBSpline(t, r, tol=-1.0)
    with pytest.raises(ValueError, match="max_iter must be a positive integer"):
        QuaternionBSpline(t, r, max_iter=0)
    with pytest.raises(ValueError, match="unknown knot_extension 'wrap'"):
        QuaternionBSpline(t, r, knot_extension="wrap")


def test_query_outside_range_and_bad_order(data):
    t, r = data
    s = QuaternionBSpline(t, r)
    with pytest.raises(ValueError, match="outside the data range"):
        s(t[-1] + 1e-9)
    with pytest.raises(ValueError, match="outside the data range"):
        s(np.array([t[0] - 1.0, t[1]]), 1)
    with pytest.raises(ValueError, match="NaN or inf"):
        s(np.array([np.nan]))
    with pytest.raises(ValueError, match="order must be 0, 1, 2 or 3, got 4"):
        s(t[1], 4)
    with pytest.raises(ValueError, match="unknown frame 'world'"):
        s(t[1], 1, frame="world")


def test_not_converging_within_max_iter_raises(data):
    t, r = data
    with pytest.raises(ConvergenceError, match="did not reach tol=1e-14 rad in 3 sweeps") as info:
        QuaternionBSpline(t, r, solver="fixed-point", max_iter=3)
    assert info.value.iterations == 3 and info.value.residual > 1e-14
    assert len(info.value.history) == 4
    with pytest.raises(ConvergenceError, match="no interpolating curve found") as info:
        QuaternionBSpline(t, r, solver="newton", max_iter=1)
    assert "Newton did not reach tol=1e-14 rad in 1 steps" in info.value.stages[0]


def test_steps_near_pi_fixed_point_fails_loudly_newton_fits():
    # 170 degrees between neighbours about a wandering axis: the paper's
    # shortest-arc eq. (14) finds no curve and must say so; Newton with free
    # links (beyond pi) fits it, verified by evaluating the curve.
    t = np.arange(8.0)
    steps = [np.array([np.sin(k), 0.3, np.cos(k)]) for k in range(7)]
    steps = [Rotation.from_rotvec(np.radians(170.0) * v / np.linalg.norm(v)) for v in steps]
    rots = [Rotation.identity()]
    for step in steps:
        rots.append(rots[-1] * step)
    r = Rotation.concatenate(rots)
    with pytest.raises(ConvergenceError) as info:
        QuaternionBSpline(t, r, solver="fixed-point")
    assert info.value.residual > 1e-3
    s = QuaternionBSpline(t, r, solver="newton")
    assert np.max(angle_between(s(t), r)) <= 1e-12
    assert np.max(np.linalg.norm(s._links, axis=1)) > np.pi  # needs links beyond pi


def test_steps_near_pi_about_one_axis_are_fine():
    # About a fixed axis the factors commute and 170-degree steps interpolate exactly.
    t = np.arange(8.0)
    r = Rotation.from_rotvec(np.outer(t, [0.0, 0.0, np.radians(170.0)]))
    for solver in ("fixed-point", "newton"):
        assert QuaternionBSpline(t, r, solver=solver).residual < 1e-13
