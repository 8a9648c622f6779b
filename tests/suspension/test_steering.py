"""The steered corner: rack travel in the exact truth, and its partial derivatives.

Every partial of :meth:`SuspensionCorner.state` against central differences of
the evaluated truth in both variables, on all four geometries (double wishbone
and MacPherson), the non-commuting mixed derivatives against their identity,
and the un-steered results unchanged.
"""

import numpy as np
import pytest
from conftest import CONFIG_DIR
from scipy.spatial.transform import Rotation

from quatspline.suspension.models import load_model

GEOMETRIES = ["hmmwv_front", "sedan", "generic", "bmw_e90_front"]
POINTS = [(0.0, 0.0), (-45.0, 30.0), (60.0, -50.0), (20.0, 55.0)]
H = 1e-3  # mm: central-difference step
# Central differences: truncation h^2 |f'''| / 6 (third derivatives here <= 1e-6 per mm^3
# for the rates, 1e-4 for points: < 1e-11), rounding eps |f| / h: 2e-13 for rotations
# (relative rotation vectors), 2e-10 for wheel-centre coordinates (|c| ~ 1000 mm) and
# 2e-13 for differences of the exact first derivatives (|w| < 0.02 rad/mm, |c'| ~ 1).
RATE_TOL = 1e-12  # rad/mm
POINT_TOL = 1e-9  # mm/mm
SECOND_TOL = 1e-11  # rad/mm^2, 1/mm


@pytest.fixture(scope="module", params=GEOMETRIES)
def model(request):
    return load_model(CONFIG_DIR / f"{request.param}.yaml")


def _rates_space(model, t, r):
    """Space-frame rates from central differences of the rotation in t and in r."""
    def rot(tt, rr):
        return model.pose(tt, rr).rotation

    w_t = (rot(t + H, r) * rot(t - H, r).inv()).as_rotvec() / (2 * H)
    w_r = (rot(t, r + H) * rot(t, r - H).inv()).as_rotvec() / (2 * H)
    return w_t, w_r


@pytest.mark.parametrize("t, r", POINTS)
def test_first_partials_match_central_differences(model, t, r):
    st = model.state(t, r)
    w_t, w_r = _rates_space(model, t, r)
    np.testing.assert_allclose(st.omega_space, w_t, rtol=0, atol=RATE_TOL)
    np.testing.assert_allclose(st.omega_rack_space, w_r, rtol=0, atol=RATE_TOL)
    mt = st.rotation.as_matrix().T
    np.testing.assert_allclose(st.omega_body, mt @ st.omega_space, rtol=0, atol=1e-15)
    np.testing.assert_allclose(st.omega_rack_body, mt @ st.omega_rack_space, rtol=0, atol=1e-15)
    c_t = (model.pose(t + H, r).wheel_center - model.pose(t - H, r).wheel_center) / (2 * H)
    c_r = (model.pose(t, r + H).wheel_center - model.pose(t, r - H).wheel_center) / (2 * H)
    np.testing.assert_allclose(st.wheel_center_velocity, c_t, rtol=0, atol=POINT_TOL)
    np.testing.assert_allclose(st.wheel_center_rack_velocity, c_r, rtol=0, atol=POINT_TOL)
    # travel keeps its meaning at any rack: the wheel centre's height over design
    assert st.wheel_center_velocity[2] == pytest.approx(1.0, abs=1e-12)
    assert abs(st.wheel_center_rack_velocity[2]) <= 1e-12


@pytest.mark.parametrize("frame", ["space", "body"])
@pytest.mark.parametrize("t, r", POINTS)
def test_second_partials_match_differences_of_the_first(model, t, r, frame):
    st = model.state(t, r)

    def fields(tt, rr):
        s = model.state(tt, rr)
        return (
            getattr(s, f"omega_{frame}"),
            getattr(s, f"omega_rack_{frame}"),
            s.wheel_center_velocity,
            s.wheel_center_rack_velocity,
        )

    tp, tm = fields(t + H, r), fields(t - H, r)
    rp, rm = fields(t, r + H), fields(t, r - H)
    d_t = [(a - b) / (2 * H) for a, b in zip(tp, tm, strict=True)]
    d_r = [(a - b) / (2 * H) for a, b in zip(rp, rm, strict=True)]
    np.testing.assert_allclose(getattr(st, f"alpha_{frame}"), d_t[0], atol=SECOND_TOL, rtol=0)
    np.testing.assert_allclose(
        getattr(st, f"alpha_travel_rack_{frame}"), d_r[0], atol=SECOND_TOL, rtol=0
    )
    np.testing.assert_allclose(getattr(st, f"alpha_rack_{frame}"), d_r[1], atol=SECOND_TOL, rtol=0)
    np.testing.assert_allclose(st.wheel_center_acceleration, d_t[2], atol=SECOND_TOL, rtol=0)
    np.testing.assert_allclose(st.wheel_center_travel_rack, d_r[2], atol=SECOND_TOL, rtol=0)
    np.testing.assert_allclose(st.wheel_center_travel_rack, d_t[3], atol=SECOND_TOL, rtol=0)
    np.testing.assert_allclose(st.wheel_center_rack_acceleration, d_r[3], atol=SECOND_TOL, rtol=0)
    # The mixed derivatives of the rates do not commute: d w_t/dr - d w_r/dt equals
    # w_t x w_r in the body frame and -w_t x w_r in the space frame.
    w_t, w_r = getattr(st, f"omega_{frame}"), getattr(st, f"omega_rack_{frame}")
    sign = 1.0 if frame == "body" else -1.0
    np.testing.assert_allclose(
        getattr(st, f"alpha_travel_rack_{frame}") - d_t[1],
        sign * np.cross(w_t, w_r),
        atol=SECOND_TOL,
        rtol=0,
    )
    assert np.linalg.norm(np.cross(w_t, w_r)) > 100 * SECOND_TOL  # the identity is not 0 = 0


def test_zero_rack_is_the_unsteered_corner(model):
    t = np.linspace(-70.0, 70.0, 57)
    a, b = model.state(t), model.state(t, rack=0.0)
    for name in ("omega_body", "alpha_space", "wheel_center", "wheel_center_velocity", "toe_deg"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert np.array_equal(a.rotation.as_quat(), model.pose(t, 0.0).rotation.as_quat())
    assert np.all(b.steer_deg == model._toe0 - b.toe_deg)


def test_rack_moves_the_tie_rod_inner_point_along_the_rack_axis(model):
    p = model.pose(10.0, 25.0)
    expected = model.geometry["tie_rod_inner"] + 25.0 * model.geometry.rack_axis
    np.testing.assert_array_equal(p.points["tie_rod_inner"], expected)
    assert p.rack == 25.0
    # the tie rod keeps its length
    d0 = np.linalg.norm(model.geometry["tie_rod_outer"] - model.geometry["tie_rod_inner"])
    d = np.linalg.norm(p.points["tie_rod_outer"] - p.points["tie_rod_inner"])
    assert d == pytest.approx(d0, abs=1e-9)


def test_broadcasting_and_scalars(model):
    st = model.state(np.array([-10.0, 0.0, 10.0]), 30.0)
    assert st.omega_rack_body.shape == (3, 3) and st.steer_deg.shape == (3,)
    one = model.state(10.0, 30.0)
    assert one.omega_rack_body.shape == (3,)
    np.testing.assert_array_equal(one.omega_rack_body, st.omega_rack_body[2])
    assert model.steer_deg(0.0, 0.0) == pytest.approx(0.0, abs=1e-12)


def test_bmw_scale_of_the_issue():
    # On bmw_e90_front, 60 mm of rack turns the upright by about 16.5 degrees at zero travel.
    m = load_model(CONFIG_DIR / "bmw_e90_front.yaml")
    angle = np.degrees(m.pose(0.0, 60.0).rotation.magnitude())
    assert 16.0 < angle < 17.0


def test_reachable(model):
    assert model.reachable((-80.0, 80.0), (-60.0, 60.0))
    reach = model.reachable((-80.0, 80.0), (-400.0, 400.0))
    assert not reach and reach.where is not None
    assert model.geometry.name in reach.reason
    with pytest.raises(ValueError, match="travel is not reachable|is not reachable"):
        model.pose(reach.where[0], reach.where[1])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"travel": 0.0, "rack": np.nan}, "rack must be finite"),
        ({"travel": [0.0, 1.0], "rack": [1.0, 2.0, 3.0]}, "do not broadcast"),
        ({"travel": 0.0, "rack": [[1.0]]}, "rack must be a scalar or 1-D"),
    ],
)
def test_bad_rack(model, kwargs, match):
    with pytest.raises(ValueError, match=match):
        model.state(**kwargs)


def test_rack_rotation_is_relative_to_the_design_pose(model):
    # The upright is rigid: R(t, r) carries its design vectors to the steered ones.
    g = model.geometry
    p = model.pose(-20.0, 40.0)
    assert isinstance(p.rotation, Rotation) and p.rotation.magnitude() > np.radians(5.0)
    for name in ("tie_rod_outer", "wheel_center"):
        moved = p.rotation.apply(g[name] - g["lower_ball_joint"])
        np.testing.assert_allclose(
            moved, p.points[name] - p.points["lower_ball_joint"], rtol=0, atol=1e-9
        )


def test_steered_pose_against_the_independent_newton_solve(model):
    # quatspline.suspension.newton_check shares no code with the chain: the full
    # constraint set solved for the upright pose, the tie rod's inner point moved.
    from quatspline.suspension.newton_check import newton_pose

    tt, rr = np.meshgrid([-75.0, -20.0, 0.0, 35.0, 75.0], [-60.0, -15.0, 30.0, 60.0])
    t, r = tt.ravel(), rr.ravel()
    rot, wc, w_s, _ = newton_pose(model.geometry, t, rack=r)
    exact = model.state(t, r)
    angle = (exact.rotation.inv() * rot).magnitude()
    assert angle.max() <= 1e-12  # both to rounding (~1e-15 rad, ~1e-13 mm)
    np.testing.assert_allclose(wc, exact.wheel_center, rtol=0, atol=1e-9)
    np.testing.assert_allclose(w_s, exact.omega_space, rtol=0, atol=1e-12)
