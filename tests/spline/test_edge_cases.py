"""Inputs found by fuzzing: each gets a clear ValueError or the right answer."""

import numpy as np
import pytest
from cases import smooth_path
from scipy.spatial.transform import Rotation

from quatspline import QuaternionBSpline, angle_between


@pytest.fixture(scope="module")
def data():
    return smooth_path(8, seed=2)


def test_inputs_are_copied(data):
    t, r = data
    times, quat = t.copy(), r.as_quat()
    s = QuaternionBSpline(times, quat)
    before = (s(3.0, 2), s(t[-1]).as_quat())
    times[:] = times * 2.0  # the caller changes its arrays afterwards
    quat[:] = 1.0
    assert np.array_equal(s(3.0, 2), before[0])
    assert np.array_equal(s(t[-1]).as_quat(), before[1])
    with pytest.raises(ValueError, match="outside the data range"):
        s(t[-1] * 1.5)
    with pytest.raises(ValueError, match="read-only"):
        s.times[0] = -1.0


def test_extrapolate_must_be_a_bool(data):
    t, r = data
    for bad in ("False", 0, None, "yes"):
        with pytest.raises(ValueError, match="extrapolate must be True or False"):
            QuaternionBSpline(t, r, extrapolate=bad)
    assert QuaternionBSpline(t, r, extrapolate=np.bool_(True)).extrapolate is True


def test_complex_input_is_refused(data):
    t, r = data
    with pytest.raises(ValueError, match="times must be real"):
        QuaternionBSpline(t + 0j, r)
    with pytest.raises(ValueError, match="rotations must be real"):
        QuaternionBSpline(t, r.as_quat() + 1e-3j)
    with pytest.raises(ValueError, match="start_rate must be real"):
        QuaternionBSpline(t, r, boundary="clamped", start_rate=[1j, 0, 0], end_rate=[0, 0, 0])
    s = QuaternionBSpline(t, r)
    with pytest.raises(ValueError, match="query times must be real"):
        s(np.array([1.0 + 0j] * 20))
    with pytest.raises(ValueError, match="query times must be real"):
        s(1.0 + 0j)


def test_integral_float_orders_accepted_others_refused(data):
    t, r = data
    s = QuaternionBSpline(t, r)
    assert np.array_equal(s(2.5, 2.0), s(2.5, 2))
    assert np.array_equal(s(2.5, np.int64(1)), s(2.5, 1))
    for bad in (2.5, True, "1", None, 4.0):
        with pytest.raises(ValueError, match="order must be 0, 1, 2 or 3"):
            s(2.5, bad)


def test_rotation_with_nan_is_refused(data):
    t, r = data
    v = r.as_rotvec()
    v[3] = np.nan
    bad = Rotation.from_rotvec(v)  # scipy accepts it
    with pytest.raises(ValueError, match=r"NaN or inf \(rotation 3\)"):
        QuaternionBSpline(t, bad)


def test_quaternion_norm_overflow_is_safe(data):
    t, r = data
    q = r.as_quat()
    s = QuaternionBSpline(t, q * 1e300)  # |q|^2 overflows
    assert np.max(angle_between(s(t), r)) < 1e-13
    tiny = QuaternionBSpline(t, q * 1e-300)  # |q|^2 underflows
    assert np.max(angle_between(tiny(t), r)) < 1e-13


def test_subnormal_and_overflowing_spacings_are_refused(data):
    _, r = data
    t = np.arange(8.0) * 1e-310
    with pytest.raises(ValueError, match="subnormal spacing"):
        QuaternionBSpline(t, r)
    t = np.arange(8.0) * 2e307
    with pytest.raises(ValueError, match="overflow"):
        QuaternionBSpline(t, r)
    t = np.array([-1.7e308, -1e308, 0.0, 1e308, 1.2e308, 1.3e308, 1.4e308, 1.5e308])
    with pytest.raises(ValueError, match="overflow"):
        QuaternionBSpline(t, r)


@pytest.mark.parametrize("boundary", ["paper", "natural", "not-a-knot"])
@pytest.mark.parametrize("scale", [1e-100, 1e100, 1e150, 1e250])
def test_time_scale_and_shift_do_not_change_the_fit(data, boundary, scale):
    t, r = data
    ref = QuaternionBSpline(t, r, boundary=boundary)
    for tt in (t * scale, t * scale + 7.0 * scale, t + 1e6):
        s = QuaternionBSpline(tt, r, boundary=boundary)
        assert s.residual <= 1e-13
        assert np.max(angle_between(s.control_points, ref.control_points)) < 1e-9


def test_far_extrapolation_is_finite_or_refused(data):
    t, r = data
    s = QuaternionBSpline(t, r, extrapolate=True)
    near = np.array([t[0] - 3.0, t[-1] + 3.0])
    # Beyond the ends the end segments continue: the same values as their polynomials.
    ref = np.empty((2, 4))
    s._evaluate_generic(near, 0, "body", ref, seg=np.array([0, t.size - 2]))
    assert np.max(angle_between(s(near), Rotation.from_quat(ref))) < 1e-13
    assert np.max(angle_between(s(near[1]), Rotation.from_quat(ref[1]))) < 1e-13
    for far in (1e5, -1e5, 1e30):
        v = s(np.array([far, far]), 1)
        assert np.all(np.isfinite(v))
        assert np.all(np.isfinite(s(far).as_quat()))
    for far in (1e120, -1e300):
        with pytest.raises(ValueError, match="too far beyond the data range"):
            s(far)
        with pytest.raises(ValueError, match="too far beyond the data range"):
            s(np.full(20, far), 1)


def test_scalar_first_arrays(data):
    t, r = data
    xyzw = r.as_quat()
    wxyz = xyzw[:, [3, 0, 1, 2]]
    a = QuaternionBSpline(t, xyzw)
    b = QuaternionBSpline(t, wxyz, scalar_first=True)
    tq = np.linspace(t[0], t[-1], 50)
    assert np.array_equal(a(tq).as_quat(), b(tq).as_quat())
    wrong = QuaternionBSpline(t, wxyz)  # the convention mixed up: another curve
    assert np.max(angle_between(wrong(t), r)) > 0.1
    with pytest.raises(ValueError, match="scalar_first must be True or False"):
        QuaternionBSpline(t, wxyz, scalar_first="yes")
    with pytest.raises(ValueError, match=r"\(n, 4\) scalar-first quaternion array"):
        QuaternionBSpline(t, wxyz[:, :3], scalar_first=True)


def test_converged_fit_never_reports_nan(data):
    t, r = data
    for tt in (t * 1e-300, t * 1e-200):
        try:
            s = QuaternionBSpline(tt, r)
        except ValueError as err:
            assert "subnormal" in str(err)
        else:
            assert np.isfinite(s.residual) and s.residual <= 1e-13 and s.converged
