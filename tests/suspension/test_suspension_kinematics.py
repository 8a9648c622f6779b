"""Closed-form double wishbone: design pose, constraints, range, shapes and bad travel."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quatspline.metrics import rotation_angle
from quatspline.suspension import HARDPOINTS, DoubleWishbone, Pose

# rigid links and rigid-upright distances that the model must preserve
LINKS = [
    ("lower_ball_joint", "lower_arm_front"),
    ("lower_ball_joint", "lower_arm_rear"),
    ("upper_ball_joint", "upper_arm_front"),
    ("upper_ball_joint", "upper_arm_rear"),
    ("tie_rod_outer", "tie_rod_inner"),
    ("lower_ball_joint", "upper_ball_joint"),
    ("lower_ball_joint", "tie_rod_outer"),
    ("upper_ball_joint", "tie_rod_outer"),
    ("wheel_center", "lower_ball_joint"),
    ("wheel_center", "upper_ball_joint"),
    ("wheel_center", "tie_rod_outer"),
]
TRAVEL = np.linspace(-80.0, 80.0, 321)


def test_design_pose_reproduced_at_zero_travel(model):
    p = model.pose(0.0)
    # R(0) = F(0) F(0)^T in extended precision, rounded: identity to the last bit
    assert rotation_angle(p.rotation.as_quat()) <= 1e-16
    for k in HARDPOINTS:
        # chain at theta = 0 in extended precision: design points to <= 1 ulp of ~1 m
        np.testing.assert_allclose(p.points[k], model.geometry[k], rtol=0, atol=2.3e-13)
    assert p.lower_arm_angle == 0.0


def test_constraint_residuals_below_1e_9_mm(model, geometries):
    g = model.geometry
    p = model.pose(TRAVEL)
    worst = 0.0
    for a, b in LINKS:
        d = np.linalg.norm(p.points[a] - p.points[b], axis=1)
        worst = max(worst, np.abs(d - np.linalg.norm(g[a] - g[b])).max())
    # the bound; measured ~2e-13 mm (float64 rounding of ~1 m coordinates)
    assert worst <= 1e-9
    # the points the upright carries are rotated rigidly with p.rotation
    rel = p.rotation.apply(g["upper_ball_joint"] - g["lower_ball_joint"])
    np.testing.assert_allclose(
        rel, p.points["upper_ball_joint"] - p.points["lower_ball_joint"], rtol=0, atol=1e-9
    )


def test_all_geometries_assemble_over_80mm(any_model):
    model = any_model
    lo, hi = model.travel_limits()
    assert lo < -80.0 and hi > 80.0
    p = model.pose(TRAVEL)
    # travel is the wheel-centre z displacement: exact to the rounding of ~1 m coordinates
    np.testing.assert_allclose(
        p.wheel_center[:, 2] - model.geometry["wheel_center"][2], TRAVEL, rtol=0, atol=2.3e-13
    )
    assert np.all(np.diff(p.lower_arm_angle) * np.sign(p.lower_arm_angle[-1]) > 0)


def test_travel_limits_are_the_edge_of_assembly(any_model):
    model = any_model
    lo, hi = model.travel_limits()
    tm = model._map
    inside = np.array(tm.theta_limits, dtype=np.longdouble)
    outward = np.sign(inside)
    # regular just inside, irregular just beyond (1e-9 rad either side)
    assert np.all(tm.regularity(inside - 1e-9 * outward) > 0)
    assert np.all(tm.regularity(inside + 1e-9 * outward) <= 0)
    p = model.pose(np.array([lo, hi]))  # the ends themselves are reachable
    # at a reach limit travel ~ sqrt(angle - limit): 1 ulp of angle is ~1e-8 mm of travel
    np.testing.assert_allclose(
        p.wheel_center[:, 2] - model.geometry["wheel_center"][2], [lo, hi], rtol=0, atol=1e-6
    )


def test_vectorised_matches_scalar_and_shapes(hmmwv):
    t = np.array([-61.0, 3.5, 77.25])
    pv = hmmwv.pose(t)
    assert isinstance(pv, Pose) and len(pv.rotation) == 3 and pv.wheel_center.shape == (3, 3)
    assert all(v.shape == (3, 3) for v in pv.points.values())
    for i, ti in enumerate(t):
        ps = hmmwv.pose(ti)
        assert ps.rotation.single and ps.wheel_center.shape == (3,)
        # same arithmetic on one element: identical to the bit
        np.testing.assert_array_equal(ps.wheel_center, pv.wheel_center[i])
        assert rotation_angle((ps.rotation.inv() * pv.rotation[i]).as_quat()) == 0.0
    assert hmmwv.angular_velocity(t).shape == (3, 3)
    assert hmmwv.angular_velocity(1.0).shape == (3,)
    assert hmmwv.camber_deg(t).shape == (3,) and np.ndim(hmmwv.toe_deg(1.0)) == 0
    assert hmmwv.pose([]).wheel_center.shape == (0, 3)


def test_out_of_range_and_non_finite_travel(hmmwv):
    lo, hi = hmmwv.travel_limits()
    with pytest.raises(ValueError, match=r"travel 600\.0 mm is outside the reachable range \[-184"):
        hmmwv.pose(600.0)
    with pytest.raises(ValueError, match=r"outside the reachable range .* 'hmmwv_front'"):
        hmmwv.angular_velocity([0.0, np.nextafter(lo, -np.inf)])
    with pytest.raises(ValueError, match=r"travel must be finite, got nan at index 1"):
        hmmwv.pose([0.0, np.nan])
    with pytest.raises(ValueError, match=r"travel must be finite, got inf"):
        hmmwv.camber_deg(np.inf)
    with pytest.raises(ValueError, match=r"scalar or 1-D"):
        hmmwv.pose(np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"frame must be 'body' or 'space', got 'world'"):
        hmmwv.angular_velocity(0.0, frame="world")


def test_travel_root_find_full_precision(hmmwv):
    # re-evaluating travel from the solved angle returns the query to ~1 ulp of 1 m
    t = np.linspace(-80, 80, 1001)
    th = hmmwv._map.theta(t)
    back = hmmwv._chain.evaluate(th, order=0).travel
    assert np.max(np.abs(back - t)) <= 1e-15


def test_travel_solve_two_evaluations_and_its_gathered_state(any_model):
    # The Hermite start on the table is good to ~1e-11 rad, so one Newton step reaches
    # working precision and the second confirms it: two chain evaluations for any batch.
    # The state gathered from the iterations is the chain's at the returned angles.
    chain, calls = any_model._chain, []
    evaluate = chain.evaluate

    def counting(*args, **kwargs):
        calls.append(1)
        return evaluate(*args, **kwargs)

    t = np.concatenate([np.linspace(-80, 80, 801), [0.0, -80.0, 80.0]])
    chain.evaluate = counting
    try:
        th, state = any_model._map.theta(t, chain=True)
    finally:
        del chain.evaluate
    assert len(calls) == 2
    again = evaluate(th, order=1)
    for name in ("quat", "wheel_center", "matrix", "travel", "d_travel", "omega"):
        np.testing.assert_array_equal(getattr(state, name), getattr(again, name))
    step = (any_model._map.direction * (again.travel - t)) / (again.d_travel)
    assert np.max(np.abs(step.astype(float))) <= 4 * np.finfo(np.longdouble).eps


def test_steered_solve_gathers_the_state_at_its_rack(any_model):
    t = np.linspace(-60, 60, 41)
    rack = np.where(np.arange(t.size) % 3 == 0, 0.0, np.linspace(-30, 30, t.size))
    th, state = any_model._theta(t, rack, state=True)
    r = rack.astype(np.longdouble)
    again = any_model._chain.evaluate(th, order=1, rack=r)
    np.testing.assert_array_equal(state.quat, again.quat)
    np.testing.assert_array_equal(state.wheel_center, again.wheel_center)


@settings(max_examples=25, deadline=None)
@given(
    travel=st.lists(st.floats(-80.0, 80.0), min_size=1, max_size=9),
    rack=st.sampled_from([0.0, -20.0, 7.5]),
)
def test_rotation_is_the_pose_rotation_bit_for_bit(all_models, travel, rack):
    # rotation() gathers only the quaternion of the same travel solve as pose()
    for model in all_models.values():
        np.testing.assert_array_equal(
            model.rotation(travel, rack).as_quat(), model.pose(travel, rack).rotation.as_quat()
        )
        one = model.rotation(travel[0], rack)
        assert one.single
        np.testing.assert_array_equal(one.as_quat(), model.pose(travel[0], rack).rotation.as_quat())
    with pytest.raises(ValueError, match=r"travel 600\.0 mm is outside the reachable range"):
        all_models["hmmwv_front"].rotation(600.0)


@settings(max_examples=40, deadline=None)
@given(
    travel=st.lists(st.floats(-80.0, 80.0), min_size=1, max_size=12),
    rack=st.sampled_from([0.0, -35.0, 12.5]),
)
def test_order0_stops_give_the_exact_solves_bits(all_models, travel, rack):
    # With order-0 fields asked for, the travel solve stops points on an order-0
    # evaluation where the step passes whatever the derivative; with every field it
    # takes the exact test on each point. The same angles and states, bit for bit.
    t = np.asarray(travel)
    r = np.full(t.size, rack)
    for model in all_models.values():
        th_exact, exact = model._theta(t, r, state=True)
        th_fast, fast = model._theta(t, r, state=True, fields=("quat", "matrix", "theta"))
        np.testing.assert_array_equal(th_fast, th_exact)
        for name in ("quat", "matrix", "theta"):
            np.testing.assert_array_equal(getattr(fast, name), getattr(exact, name))
        np.testing.assert_array_equal(model._theta(t, r), th_exact)  # no state at all


def test_order0_stop_needs_a_step_passing_with_margin():
    from quatspline.suspension.travel_map import _EPS, _clearly_done

    x = np.array([0.1, 0.1, 0.1, 0.1, 2.0, 0.1], dtype=np.longdouble)
    last_x = x - np.array([1e-12, 1e-12, 1e-8, 1e-12, 1e-12, 1e-12], dtype=np.longdouble)
    fp = np.full(6, 300.0, dtype=np.longdouble)
    f = 300.0 * _EPS * np.array([3.3, 3.5, 1.0, 0.0, 6.6, np.nan], dtype=np.longdouble)
    # passes; too close to the exact test's 4 eps; last step too long; f == 0;
    # passes at |x| = 2 (the tolerance scales with |x|); not finite.
    assert _clearly_done(f, x, fp, last_x).tolist() == [True, False, False, True, True, False]


def test_gathered_fields_are_the_requested_ones(hmmwv):
    t = np.linspace(-80, 80, 17)
    _, full = hmmwv._map.theta(t, chain=True)
    _, only = hmmwv._map.theta(t, chain=True, fields=("quat", "theta"))
    assert set(vars(only)) == {"quat", "theta"}
    np.testing.assert_array_equal(only.quat, full.quat)
    _, empty = hmmwv._map.theta(np.array([]), chain=True, fields=("quat",))
    assert set(vars(empty)) == {"quat"} and empty.quat.shape == (0, 4)


def _geom_with(g, **points):
    from quatspline.suspension import Geometry

    pts = {k: np.array(v) for k, v in g.hardpoints.items()}
    pts.update({k: np.asarray(v, dtype=float) for k, v in points.items()})
    return Geometry(name="broken", source="test", units_published="mm", hardpoints=pts)


def test_degenerate_geometries_raise(hmmwv):
    g = hmmwv.geometry
    cases = [
        ({"lower_arm_rear": g["lower_arm_front"]}, r"lower_arm_front and lower_arm_rear coincide"),
        ({"upper_arm_rear": g["upper_arm_front"]}, r"upper_arm_front and upper_arm_rear coincide"),
        ({"upper_ball_joint": g["lower_ball_joint"]}, r"lower_ball_joint and upper_ball_joint"),
        (
            {"lower_ball_joint": 0.5 * (g["lower_arm_front"] + g["lower_arm_rear"])},
            r"lower_ball_joint lies on the lower-arm pivot axis",
        ),
        (
            {"upper_ball_joint": 2.0 * g["upper_arm_front"] - g["upper_arm_rear"]},
            r"upper_ball_joint lies on the upper-arm pivot axis",
        ),
        (
            {"tie_rod_outer": 0.5 * (g["lower_ball_joint"] + g["upper_ball_joint"])},
            r"lower_ball_joint, upper_ball_joint and tie_rod_outer are collinear",
        ),
    ]
    for pts, match in cases:
        with pytest.raises(ValueError, match=match):
            DoubleWishbone(_geom_with(g, **pts))


def test_ball_joints_too_far_apart_to_assemble(hmmwv):
    # put the upper ball joint on the upper-arm circle as far from the lower ball joint
    # as the arm reaches: spheres tangent, the mechanism cannot move
    g = hmmwv.geometry
    f, r = g["upper_arm_front"], g["upper_arm_rear"]
    u = (f - r) / np.linalg.norm(f - r)
    centre = f + np.dot(g["upper_ball_joint"] - f, u) * u
    radius = np.linalg.norm(g["upper_ball_joint"] - centre)
    lp = g["lower_ball_joint"] - np.dot(g["lower_ball_joint"] - centre, u) * u
    far = centre + radius * (centre - lp) / np.linalg.norm(centre - lp)
    with pytest.raises(ValueError, match=r"cannot assemble, the upper ball joint is at the reach"):
        DoubleWishbone(_geom_with(g, upper_ball_joint=far))
    # and the same for the tie rod: outer point in the plane of its three sphere centres
    lbj, ubj, tri = g["lower_ball_joint"], g["upper_ball_joint"], g["tie_rod_inner"]
    n = np.cross(ubj - lbj, tri - lbj)
    n /= np.linalg.norm(n)
    tro = g["tie_rod_outer"] - np.dot(g["tie_rod_outer"] - lbj, n) * n
    with pytest.raises(ValueError, match=r"cannot assemble, the tie-rod outer point"):
        DoubleWishbone(_geom_with(g, tie_rod_outer=tro))


def test_branch_is_the_design_assembly_mode(hmmwv):
    # the mirror solutions lie 2|h| away from the design points; the chain stays near them
    c, g = hmmwv._chain, hmmwv.geometry
    for point, centres in [("upper_ball_joint", c._U_CENTRES), ("tie_rod_outer", c._T_CENTRES)]:
        c1, c2, c3 = (g[k] for k in centres)
        n = np.cross(c2 - c1, c3 - c1)
        h = np.dot(g[point] - c1, n) / np.linalg.norm(n)
        assert 2 * abs(h) > 100.0  # mm: the other branch is a different assembly
        p = hmmwv.pose(np.array([-0.5, 0.5]))
        assert np.all(np.linalg.norm(p.points[point] - g[point], axis=1) < 1.0)
    # continuity over the range: 0.5 mm travel steps move the points < 1.5 x 0.5 mm (their
    # speed is ~1 mm/mm); a switch to the mirror branch would jump > 100 mm
    p = hmmwv.pose(TRAVEL)
    for k in ("upper_ball_joint", "tie_rod_outer"):
        assert np.max(np.linalg.norm(np.diff(p.points[k], axis=0), axis=1)) < 1.5 * 0.5


@settings(max_examples=60, deadline=None)
@given(u=st.floats(0.0, 1.0))
def test_whole_reachable_range_property(models, u):
    # anywhere at least 1 mm inside the limits: travel reproduced and links rigid
    for m in models.values():
        lo, hi = m.travel_limits()
        t = (lo + 1.0) + u * (hi - lo - 2.0)
        p = m.pose(np.array([t]))
        g = m.geometry
        # ~1 ulp of ~1 m coordinates, x10 margin for the faster-moving far range
        assert abs(p.wheel_center[0, 2] - g["wheel_center"][2] - t) <= 2.3e-12
        for a, b in LINKS:
            d = np.linalg.norm(p.points[a][0] - p.points[b][0])
            assert abs(d - np.linalg.norm(g[a] - g[b])) <= 1e-9  # the bound


@pytest.mark.parametrize("name", ["hmmwv_front", "bmw_e90_front"])
def test_first_step_on_the_table_slope_lands_on_the_exact_root(name):
    # The travel solve's first Newton step takes the start table's slope where it is
    # within 1e-7 of the exact one (checked per interval when the model is built):
    # everywhere over the study's +-80 mm. With that step turned off (every slope
    # unusable: an order-1 evaluation and the exact slope instead), the same roots to
    # working precision, and the reach limits, where the slope is unusable, still solve.
    from quatspline.suspension import load_model
    from quatspline.suspension.travel_map import _EPS, _SLOPE_RTOL

    path = Path(__file__).resolve().parents[2] / "configs" / "suspension" / f"{name}.yaml"
    fast, exact = load_model(path), load_model(path)
    exact._map._slope_ok[:] = False
    t = np.linspace(-80.0, 80.0, 801)
    _, _, _, slope = fast._map._start(fast._map.direction * t.astype(np.longdouble))
    assert np.all(np.isfinite(slope))
    k = np.searchsorted(fast._map._g_grid, fast._map.direction * t.astype(np.longdouble))
    assert fast._map.slope_error[np.clip(k - 1, 0, None)].max() <= _SLOPE_RTOL
    assert np.max(np.abs(fast._map.theta(t) - exact._map.theta(t))) <= 8 * _EPS
    lo, hi = fast._map.travel_limits
    edge = np.array([lo + 1e-3, 0.0, hi - 1e-3])
    assert np.max(np.abs(fast._map.theta(edge) - exact._map.theta(edge))) <= 8 * _EPS
    np.testing.assert_array_equal(  # a travel solve and the pose agree bit for bit
        fast.rotation(t).as_quat(), fast.pose(t).rotation.as_quat()
    )
