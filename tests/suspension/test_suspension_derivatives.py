"""Exact rates against high-order finite differences, conventions, and the Newton formulation."""

import numpy as np
from scipy.spatial.transform import RotationSpline

from quatspline.metrics import angle_between
from quatspline.suspension.newton_check import newton_pose

# 8th-order central stencils, step H mm (truncation ~ (H/300 mm)^8: negligible)
H = 1.0
K = np.arange(-4, 5)
D1 = np.array([1 / 280, -4 / 105, 1 / 5, -4 / 5, 0, 4 / 5, -1 / 5, 4 / 105, -1 / 280])
D2 = np.array([-1 / 560, 8 / 315, -1 / 5, 8 / 5, -205 / 72, 8 / 5, -1 / 5, 8 / 315, -1 / 560])
T = np.array([-75.0, -37.3, -0.4, 0.0, 12.5, 51.0, 75.0])


def _rel(err, ref):
    return np.max(np.abs(err)) / np.max(np.abs(ref))


def test_rates_against_finite_differences(any_model):
    model = any_model
    st = model.state(T)
    # R(t + tau) = R(t) exp([phi(tau)]x): phi'(0) = w_body, phi''(0) = dw_body/ds exactly
    phi = np.stack([(st.rotation.inv() * model.pose(T + k * H).rotation).as_rotvec() for k in K])
    w_fd = np.tensordot(D1, phi, 1) / H
    a_fd = np.tensordot(D2, phi, 1) / H**2
    # FD of rotations: rounding ~1e-16 rad / 1 mm on rates ~1e-3 rad/mm; measured <1e-14
    assert _rel(w_fd - st.omega_body, st.omega_body) <= 1e-12
    # second difference amplifies rounding by 1/H^2 (~3e-16/1e-5); measured ~4e-12
    assert _rel(a_fd - st.alpha_body, st.alpha_body) <= 1e-9
    # acceleration vs first differences of the exact rates, both frames; measured ~1e-13
    for frame, ref in [("body", st.alpha_body), ("space", st.alpha_space)]:
        w = np.stack([model.angular_velocity(T + k * H, frame=frame) for k in K])
        assert _rel(np.tensordot(D1, w, 1) / H - ref, ref) <= 1e-10
    wc = np.stack([model.pose(T + k * H).wheel_center for k in K])
    v_fd = np.tensordot(D1, wc, 1) / H
    # positions ~1e3 mm carry ~1e-13 mm rounding, / H: measured ~2e-13
    np.testing.assert_allclose(v_fd, st.wheel_center_velocity, rtol=0, atol=1e-11)
    # d(wheel centre z)/d(travel) = 1 by definition of travel
    np.testing.assert_allclose(st.wheel_center_velocity[:, 2], 1.0, rtol=0, atol=1e-14)


def test_frame_relations(any_model):
    model = any_model
    st = model.state(T)
    # w_s = R w_b and dw_s/ds = R dw_b/ds (w x w = 0); float64 rounding only
    np.testing.assert_allclose(st.rotation.apply(st.omega_body), st.omega_space, atol=1e-18)
    np.testing.assert_allclose(st.rotation.apply(st.alpha_body), st.alpha_space, atol=1e-20)
    np.testing.assert_array_equal(model.angular_velocity(T, frame="space"), st.omega_space)
    np.testing.assert_array_equal(model.angular_acceleration(T), st.alpha_body)
    np.testing.assert_array_equal(model.wheel_center_velocity(T), st.wheel_center_velocity)


def test_rigidity_self_check(any_model):
    model = any_model
    # the IFT point rates make A' A^-1 skew to rounding: sym part / |w| ~ eps
    c = model._chain.evaluate(model._map.theta(T), order=1)
    assert np.max(c.asym / np.linalg.norm(c.omega.astype(float), axis=1)) <= 1e-14


def test_same_convention_as_scipy_rotation_spline(hmmwv):
    # scipy RotationSpline rates are body-frame (dR/ds = R [w]x); a dense spline agrees
    # to its own interpolation error (~1e-8 relative at 0.08 mm spacing), far below any
    # sign or frame mistake (O(1))
    grid = np.linspace(-80.0, 80.0, 2001)
    rs = RotationSpline(grid, hmmwv.pose(grid).rotation)
    st = hmmwv.state(T)
    assert _rel(rs(T, 1) - st.omega_body, st.omega_body) <= 1e-9
    assert _rel(rs(T, 2) - st.alpha_body, st.alpha_body) <= 1e-6
    assert _rel(rs(T, 1) - st.omega_space, st.omega_body) > 1e-2  # the frames do differ


def test_independent_newton_formulation_agrees(any_model):
    model = any_model
    travel = np.linspace(-80.0, 80.0, 161)
    st = model.state(travel)
    rot, wc, w_s, v = newton_pose(model.geometry, travel)
    # the bound; measured ~1e-15 rad (float64 Newton on ~1 m coordinates)
    assert np.max(angle_between(rot, st.rotation)) <= 1e-12
    # positions: rounding of ~1e3 mm coordinates, measured ~2e-13 mm
    np.testing.assert_allclose(wc, st.wheel_center, rtol=0, atol=1e-10)
    # rates from the 6x6 implicit-function solve; measured ~4e-18 rad/mm
    np.testing.assert_allclose(w_s, st.omega_space, rtol=0, atol=1e-15)
    np.testing.assert_allclose(v, st.wheel_center_velocity, rtol=0, atol=1e-12)
