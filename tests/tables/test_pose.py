import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from quatspline import QuaternionBSpline
from quatspline.metrics import angle_between
from quatspline.pose import PoseSpline
from quatspline.tables import read_table


@pytest.fixture(scope="module")
def table(suite_files):
    return read_table(suite_files[0])


@pytest.mark.parametrize("boundary", ["paper", "natural", "not-a-knot", "clamped"])
def test_pose_interpolates_with_the_matching_end_condition(table, boundary):
    pose = PoseSpline.from_table(table, boundary)
    t, p = table.travel, table.wheel_centre
    rot, pos = pose.pose(t)
    assert angle_between(rot, table.rotation).max() < 1e-13
    np.testing.assert_allclose(pos, p, rtol=0, atol=1e-12)  # mm
    ref = QuaternionBSpline(
        t,
        table.rotation,
        boundary=boundary,
        solver="newton",
        **(
            {"start_rate": table.body_rate[0], "end_rate": table.body_rate[-1]}
            if boundary == "clamped"
            else {}
        ),
    )
    x = np.linspace(t[0], t[-1], 301)
    assert np.array_equal(pose(x).as_quat(), ref(x).as_quat())
    d2 = pose.wheel_centre(t[[0, -1]], 2)
    d1 = pose.wheel_centre(t[[0, -1]], 1)
    if boundary in ("paper", "natural"):
        assert pose.position_bc == "natural"
        np.testing.assert_allclose(d2, 0.0, atol=1e-12)
    elif boundary == "clamped":
        np.testing.assert_allclose(d1, table.wheel_centre_rate[[0, -1]], rtol=0, atol=1e-12)
    else:  # not-a-knot: third derivative continuous at the second knot
        j = pose.wheel_centre(t[1] + np.array([-1e-9, 1e-9]), 3)
        np.testing.assert_allclose(j[0], j[1], rtol=1e-6, atol=1e-12)
        cs = CubicSpline(t, p, bc_type="not-a-knot")
        assert np.array_equal(pose.wheel_centre(x), cs(x))


def test_velocity_is_the_derivative(table):
    pose = PoseSpline.from_table(table, "not-a-knot")
    x = np.linspace(-70.0, 70.0, 7)
    h = 1e-4
    w, v = pose.velocity(x)
    fd = (pose.wheel_centre(x + h) - pose.wheel_centre(x - h)) / (2 * h)
    np.testing.assert_allclose(v, fd, rtol=0, atol=1e-8)  # mm/mm, O(h^2) truncation
    np.testing.assert_array_equal(w, pose.orientation(x, 1))
    ws, _ = pose.velocity(x, frame="space")
    np.testing.assert_allclose(ws, pose(x).apply(w), atol=1e-15)


def test_pose_without_wheel_centre_and_bad_input(table):
    pose = PoseSpline(table.travel, table.rotation)
    assert not pose.has_position and pose.pose(0.0)[1] is None and pose.metadata is None
    with pytest.raises(ValueError, match="no wheel-centre positions"):
        pose.wheel_centre(0.0)
    with pytest.raises(ValueError, match=r"shape \(33, 3\)"):
        PoseSpline(table.travel, table.rotation, table.wheel_centre[:-1])
    with pytest.raises(ValueError, match="needs start_velocity and end_velocity"):
        PoseSpline(
            table.travel,
            table.rotation,
            table.wheel_centre,
            "clamped",
            start_rate=table.body_rate[0],
            end_rate=table.body_rate[-1],
        )
    full = PoseSpline.from_table(table)
    with pytest.raises(ValueError, match="outside the data range"):
        full.wheel_centre(100.0)
