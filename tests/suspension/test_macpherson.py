"""MacPherson strut: constraints over the travel range, design pose, geometry type, factory."""

import copy
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from quatspline.metrics import rotation_angle
from quatspline.suspension import (
    MACPHERSON_HARDPOINTS,
    DoubleWishbone,
    MacPhersonStrut,
    load_geometry,
    model_for,
)
from quatspline.suspension.geometry import geometry_from_mapping

CONFIG_DIR = Path(__file__).resolve().parents[2] / "configs" / "suspension"
TRAVEL = np.linspace(-80.0, 80.0, 321)
E90 = CONFIG_DIR / "bmw_e90_front.yaml"


def _raw():
    return yaml.safe_load(E90.read_text())


def test_e90_numbers_as_published():
    # BMW_E90_MacPhersonStrut::getLocation, metres (spot checks), converted to mm
    g = load_geometry(E90)
    assert g.mechanism == "macpherson" and g.units_published == "m"
    np.testing.assert_allclose(g["strut_top"], [-83.82, 541.02, 468.63], rtol=1e-15)
    np.testing.assert_allclose(g["tie_rod_outer"], [-200.0, 574.803759, -1.27], rtol=1e-15)
    np.testing.assert_allclose(g["lower_arm_rear"], [-43.18, 373.38, -125.73], rtol=1e-15)
    assert set(g.hardpoints) == set(MACPHERSON_HARDPOINTS)


def test_factory_picks_the_class_from_type(all_models):
    assert "bmw_e90_front" in all_models
    for name in all_models:
        cls = MacPhersonStrut if name == "bmw_e90_front" else DoubleWishbone
        assert type(all_models[name]) is cls
    with pytest.raises(ValueError, match="needs type 'double-wishbone'"):
        DoubleWishbone(load_geometry(E90))
    with pytest.raises(ValueError, match="needs type 'macpherson'"):
        MacPhersonStrut(load_geometry(CONFIG_DIR / "hmmwv_front.yaml"))


def _constraint_errors(strut, travel):
    """Largest violation (mm) of the arm circle, the tie-rod length and the strut line."""
    g = strut.geometry
    p = strut.pose(travel)
    pts = p.points
    err = []
    for a, b in [
        ("lower_ball_joint", "lower_arm_front"),
        ("lower_ball_joint", "lower_arm_rear"),
        ("tie_rod_outer", "tie_rod_inner"),
    ]:
        d = np.linalg.norm(pts[a] - pts[b], axis=1)
        err.append(np.abs(d - np.linalg.norm(g[a] - g[b])).max())
    axis = p.rotation.apply(g["strut_top"] - g["strut_lower"])
    axis /= np.linalg.norm(axis, axis=1)[:, None]
    r = pts["strut_top"] - pts["strut_lower"]
    err.append(np.linalg.norm(r - np.einsum("ij,ij->i", r, axis)[:, None] * axis, axis=1).max())
    err.append(np.abs(pts["wheel_center"][:, 2] - g["wheel_center"][2] - travel).max())
    return max(err)


@settings(max_examples=40, deadline=None)
@given(u=st.floats(0.0, 1.0))
def test_strut_constraints_over_the_whole_reachable_range(strut, u):
    lo, hi = strut.travel_limits()
    t = np.array([(lo + 1.0) + u * (hi - lo - 2.0)])
    assert _constraint_errors(strut, t) <= 1e-9  # the bound


def test_strut_constraints_over_the_travel_range(strut):
    assert _constraint_errors(strut, TRAVEL) <= 1e-9
    g = strut.geometry
    p = strut.pose(TRAVEL)
    pts = p.points
    # arm circle: the ball joint keeps its distances to both chassis pivots
    for pivot in ("lower_arm_front", "lower_arm_rear"):
        d = np.linalg.norm(pts["lower_ball_joint"] - pts[pivot], axis=1)
        assert np.abs(d - np.linalg.norm(g["lower_ball_joint"] - g[pivot])).max() <= 1e-9
    # tie-rod length
    d = np.linalg.norm(pts["tie_rod_outer"] - pts["tie_rod_inner"], axis=1)
    assert np.abs(d - np.linalg.norm(g["tie_rod_outer"] - g["tie_rod_inner"])).max() <= 1e-9
    # strut line: the top mount lies on the upright's strut axis (distance from the line)
    axis = p.rotation.apply(g["strut_top"] - g["strut_lower"])
    axis /= np.linalg.norm(axis, axis=1)[:, None]
    r = pts["strut_top"] - pts["strut_lower"]
    off = r - np.einsum("ij,ij->i", r, axis)[:, None] * axis
    # measured ~1e-13 mm (float64 rounding of ~0.5 m coordinates); the bound
    assert np.linalg.norm(off, axis=1).max() <= 1e-9
    # the upright carries its points rigidly with p.rotation
    for k in ("strut_lower", "tie_rod_outer", "wheel_center"):
        rel = p.rotation.apply(g[k] - g["lower_ball_joint"])
        np.testing.assert_allclose(rel, pts[k] - pts["lower_ball_joint"], rtol=0, atol=1e-9)
    # the strut really slides: its length changes with travel
    length = np.linalg.norm(r, axis=1)
    assert np.ptp(length) > 50.0
    # chassis points stay put
    for k in MacPhersonStrut.CHASSIS_POINTS:
        np.testing.assert_array_equal(pts[k], np.broadcast_to(g[k], pts[k].shape))


def test_design_pose_and_range(strut):
    p = strut.pose(0.0)
    assert rotation_angle(p.rotation.as_quat()) <= 1e-16
    for k in MACPHERSON_HARDPOINTS:
        np.testing.assert_allclose(p.points[k], strut.geometry[k], rtol=0, atol=2.3e-13)
    lo, hi = strut.travel_limits()
    assert lo < -80.0 and hi > 80.0
    with pytest.raises(ValueError, match="outside the reachable range"):
        strut.pose(hi + 1.0)


def test_drawing_attributes_name_pose_points(any_model):
    pts = any_model.pose(np.array([-10.0, 10.0])).points
    names = {n for _, line in any_model.LINKAGE for n in line}
    assert names <= set(pts) and set(any_model.CHASSIS_POINTS) <= set(pts)
    assert all(len(line) >= 2 for _, line in any_model.LINKAGE)
    moving = set(pts) - set(any_model.CHASSIS_POINTS)
    for k in moving - {"wheel_center"}:
        assert np.ptp(pts[k][:, 2]) > 0.0, k  # a moving point does move
    if isinstance(any_model, MacPhersonStrut):
        assert {"strut_top", "strut_lower"} <= names


@pytest.mark.parametrize(
    "edit, match",
    [
        (
            lambda d: d["hardpoints"].pop("strut_top"),
            r"missing hardpoint\(s\) \['strut_top'\] for type 'macpherson'",
        ),
        (
            lambda d: d["hardpoints"].update(upper_ball_joint=[0, 0.6, 0.2]),
            r"unknown hardpoint\(s\) \['upper_ball_joint'\] for type 'macpherson'",
        ),
        (lambda d: d.update(type="multilink"), r"unknown type 'multilink'"),
        (lambda d: d.update(type=3), r"unknown type 3"),
        (
            lambda d: d.pop("type"),
            r"missing hardpoint\(s\) \['upper_arm_front', 'upper_arm_rear', 'upper_ball_joint'\] "
            r"for type 'double-wishbone'",
        ),
        (lambda d: d["hardpoints"].update(strut_lower="x"), r"hardpoint 'strut_lower'"),
    ],
)
def test_bad_macpherson_files(edit, match):
    d = copy.deepcopy(_raw())
    edit(d)
    with pytest.raises(ValueError, match=match):
        geometry_from_mapping(d, origin="e90.yaml")


def _with(**points):
    d = copy.deepcopy(_raw())
    d["hardpoints"].update(points)
    return model_for(geometry_from_mapping(d, origin="e90.yaml"))


@pytest.mark.parametrize(
    "points, match",
    [
        ({"strut_lower": [-0.08382, 0.54102, 0.46863]}, "strut_top and strut_lower coincide"),
        ({"tie_rod_outer": [-0.2, 0.2, -0.05]}, "tie_rod_inner and tie_rod_outer coincide"),
        # ball joint on the arm axis: midpoint of LCA_F and LCA_B
        ({"lower_ball_joint": [0.113665, 0.35941, -0.09271]}, "lies on the lower-arm pivot axis"),
        # top mount below the ball joint's foot on the strut axis
        (
            {
                "strut_top": [-0.00508, 0.61976, -0.30127],
                "strut_lower": [-0.00508, 0.61976, -0.50127],
            },
            "strut_top is not above",
        ),
        # tie rod inner point on the line through the ball joint and the top mount
        (
            {
                "tie_rod_inner": [
                    0.02794 + 2 * (-0.11176),
                    0.66294 + 2 * (-0.12192),
                    -0.10414 + 2 * 0.57277,
                ]
            },
            "collinear",
        ),
    ],
)
def test_degenerate_macpherson_geometries(points, match):
    with pytest.raises(ValueError, match=match):
        _with(**points)
