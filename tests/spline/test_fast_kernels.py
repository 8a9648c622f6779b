"""Column-wise fast kernels (_fastfit) against the reference kernels (_quat, _so3poly)."""

import numpy as np
import pytest
from cases import smooth_path
from scipy.spatial.transform import Rotation

from quatspline import ConvergenceError, QuaternionBSpline, rotation_angle
from quatspline.basis.cumulative import cumulative_basis, extend_knots, interpolation_weights
from quatspline.fit import interpolation_fast
from quatspline.fit.end_conditions import EndCondition
from quatspline.fit.interpolation import interpolation_blocks as _interpolation_blocks
from quatspline.fit.interpolation import (
    interpolation_residual,
    link_vectors,
)
from quatspline.fit.newton import (
    _banded_system_from_state,
    _residual_from_state,
)
from quatspline.fit.newton import banded_system as _banded_system
from quatspline.fit.newton import residual_vector as _residual_vector
from quatspline.rotations import quaternion


@pytest.fixture(autouse=True)
def numpy_path(monkeypatch):
    # These tests are about the numpy kernels: keep the compiled solves out.
    monkeypatch.setenv("QUATSPLINE_COMPILED", "0")


def _problem(n, seed, step, ratio=3.0):
    t, r = smooth_path(n, seed=seed, step=step, ratio=ratio)
    coeffs = cumulative_basis(extend_knots(t))
    a, b = interpolation_weights(coeffs)
    return t, r.as_quat(), coeffs, a, b


def _controls(data, kind, seed):
    """Control points (n + 2, 4) of several kinds, away from the solution."""
    rng = np.random.default_rng(seed)
    m = data.shape[0] + 2
    q = np.concatenate([data[:1], data, data[-1:]])
    if kind == "perturbed":  # residuals of order 0.05 rad
        q = quaternion.mul(q, quaternion.exp(0.05 * rng.normal(size=(m, 3))))
    elif kind == "tiny":  # residuals on the series branches
        q = quaternion.mul(q, quaternion.exp(1e-5 * rng.normal(size=(m, 3))))
    elif kind == "large":  # links up to about 2.5 rad
        q = quaternion.exp(np.cumsum(0.8 * rng.normal(size=(m, 3)), axis=0))
    elif kind == "mixed":  # every other link below the series threshold, one exactly zero
        q = np.repeat(q[::2], 2, axis=0)[:m]
        q[1::2] = quaternion.mul(
            q[1::2], quaternion.exp(1e-5 * rng.normal(size=(q[1::2].shape[0], 3)))
        )
        q[3] = q[2]
    # Random signs: the kernels must not depend on the sign of a quaternion.
    return q * rng.choice([-1.0, 1.0], size=(m, 1))


KINDS = ["perturbed", "tiny", "large", "mixed"]


@pytest.mark.parametrize("kind", KINDS)
def test_state_links_and_residual_match_reference(kind):
    t, data, coeffs, a, b = _problem(30, 2, 0.3)
    q = _controls(data, kind, 1)
    state = interpolation_fast.Interpolation(data, a, b).state(q.T)
    np.testing.assert_allclose(np.array(state.links).T, link_vectors(q), rtol=0, atol=2e-15)
    ref = interpolation_residual(q, data, a, b)
    np.testing.assert_allclose(np.array(state.residual).T, ref, rtol=0, atol=2e-15)
    np.testing.assert_allclose(state.link_t2, quaternion.dot3(*(2 * [link_vectors(q)])), rtol=1e-14)


@pytest.mark.parametrize("kind", KINDS)
def test_jacobian_blocks_match_reference(kind):
    t, data, coeffs, a, b = _problem(30, 3, 0.3)
    q = _controls(data, kind, 2)
    state = interpolation_fast.Interpolation(data, a, b).state(q.T)
    fast = np.array(state.blocks())  # [j, k, c, i]
    ref = _interpolation_blocks(q, data, a, b, interpolation_residual(q, data, a, b))
    np.testing.assert_allclose(np.moveaxis(fast, 3, 1), ref, rtol=0, atol=1e-13)


NEWTON_CASES = [
    ("paper", None, None),
    ("natural", None, None),
    ("clamped", np.array([0.1, -0.2, 0.3]), np.array([0.0, 0.05, -0.1])),
    ("not-a-knot", None, None),
]


def _end_conditions(boundary, w0, w1, q, coeffs, h):
    tgt = (q[0], q[-1]) if boundary == "paper" else (w0, w1)
    return (
        EndCondition(boundary, side, coeffs, h, x)
        for side, x in zip(("start", "end"), tgt, strict=True)
    )


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("boundary,w0,w1", NEWTON_CASES)
def test_end_rows_match_reference(boundary, w0, w1, kind):
    # Both ends in one pass (_endrows) against the reference residual and complex step.
    from quatspline.fit.end_conditions import EndRows
    from quatspline.fit.end_conditions import jacobian_rows as _end_rows

    t, data, coeffs, a, b = _problem(12, 6, 0.25)
    q = _controls(data, kind, 7)
    targets = _controls(data, "perturbed", 8)
    start, end = _end_conditions(boundary, w0, w1, targets, coeffs, np.diff(t))
    rs, re, js, je, ls, le = EndRows(start, end).evaluate(q)
    for cond, res, jac, window in (
        (start, rs, js, q[: start.width]),
        (end, re, je, q[-end.width :]),
    ):
        np.testing.assert_allclose(res, cond.residual(window[None])[0], rtol=0, atol=2e-14)
        ref = _end_rows(cond, window)
        assert jac.shape == ref.shape
        np.testing.assert_allclose(jac, ref, rtol=0, atol=1e-12 * max(1.0, np.max(np.abs(ref))))
    if boundary == "paper":
        assert ls is None and le is None
    else:
        np.testing.assert_allclose(ls, link_vectors(q[: start.width]), rtol=0, atol=2e-15)
        np.testing.assert_allclose(le, link_vectors(q[-end.width :]), rtol=0, atol=2e-15)


@pytest.mark.parametrize("boundary,w0,w1", NEWTON_CASES)
def test_banded_system_and_residual_vector_match_reference(boundary, w0, w1):
    t, data, coeffs, a, b = _problem(12, 4, 0.25)
    h = np.diff(t)
    q = _controls(data, "perturbed", 3)
    start, end = _end_conditions(boundary, w0, w1, q, coeffs, h)
    state = interpolation_fast.Interpolation(data, a, b).state(q.T)
    f = _residual_vector(q, data, a, b, start, end)
    np.testing.assert_allclose(_residual_from_state(state, start, end), f, rtol=0, atol=2e-15)
    ref, band = _banded_system(q, data, a, b, start, end, f[3:-3].reshape(-1, 3))
    fast, band_fast = _banded_system_from_state(state, start, end)
    assert band_fast == band and fast.flags.f_contiguous
    # Rows 0..band-1 are LAPACK's fill-in space (not set on entry).
    np.testing.assert_allclose(fast[band:], ref[band:], rtol=0, atol=1e-13)
    assert np.all(ref[:band] == 0)


def test_fortran_ordered_band_gets_the_same_entries():
    t, data, coeffs, a, b = _problem(20, 5, 0.2)
    state = interpolation_fast.Interpolation(data, a, b).state(_controls(data, "perturbed", 4).T)
    c_order = np.zeros((16, 3 * 22))
    f_order = np.zeros((16, 3 * 22), order="F")
    state.write_blocks(c_order, 5)
    state.write_blocks(f_order, 5)
    np.testing.assert_array_equal(c_order, f_order)


@pytest.mark.parametrize("scale", [1.0, 0.5, 1e-4, 0.0])
def test_step_controls_matches_reference(scale):
    rng = np.random.default_rng(6)
    q = Rotation.random(40, random_state=7).as_quat()
    dx = rng.normal(size=(40, 3))
    dx[:5] *= 1e-6  # series branch
    dx[5] = 0.0
    fast = interpolation_fast.step_controls(np.ascontiguousarray(q.T), dx, scale).T
    np.testing.assert_allclose(
        fast, quaternion.mul(q, quaternion.exp(dx, scale)), rtol=0, atol=1e-15
    )


def test_newton_history_matches_a_reference_newton_step():
    # One Newton step from the initial guess with the reference residual and Jacobian.
    from scipy.linalg import solve_banded

    t, r = smooth_path(40, seed=8, step=0.2)
    with pytest.raises(ConvergenceError) as info:
        QuaternionBSpline(t, r, solver="newton", max_iter=1)
    history = info.value.history
    data = r.as_quat()
    h = np.diff(t)
    coeffs = cumulative_basis(extend_knots(t))
    a, b = interpolation_weights(coeffs)
    d0 = quaternion.log(quaternion.mul(quaternion.conj(data[0]), data[1]))
    d1 = quaternion.log(quaternion.mul(quaternion.conj(data[-2]), data[-1]))
    q0 = np.concatenate(
        [
            quaternion.mul(data[0], quaternion.exp(d0, -1.0))[None],
            data,
            quaternion.mul(data[-1], quaternion.exp(d1))[None],
        ]
    )
    start = EndCondition("paper", "start", coeffs, h, q0[0])
    end = EndCondition("paper", "end", coeffs, h, q0[-1])
    f = _residual_vector(q0, data, a, b, start, end)
    ab, band = _banded_system(q0, data, a, b, start, end, f[3:-3].reshape(-1, 3))
    dx = solve_banded((band, band), ab[band:], -f)
    q1 = quaternion.mul(q0, quaternion.exp(dx.reshape(-1, 3)))
    f1 = _residual_vector(q1, data, a, b, start, end)

    # History: the largest equation residual (3-vector norm, rad; paper ends are angles).
    def measure(v):
        return np.max(np.linalg.norm(v.reshape(-1, 3), axis=1))

    assert history[0] == pytest.approx(measure(f), rel=1e-14)
    assert history[1] == pytest.approx(measure(f1), rel=1e-6)


def test_sin_cos_from_one_tangent():
    from quatspline.basis.segment_table import _sin_cos

    y = np.linspace(-np.pi / 2, np.pi / 2, 100_001)
    s, c = _sin_cos(y)
    assert np.all(np.abs(s - np.sin(y)) <= 2 * np.spacing(np.abs(np.sin(y))) + 1e-300)
    assert np.max(np.abs(c - np.cos(y))) <= 2.3e-16


@pytest.mark.parametrize("kind", KINDS)
def test_fast_evaluation_matches_reference_kernel_on_odd_controls(kind):
    # Any control points (large links, links below the series threshold, a zero
    # link): the segment table and fast kernels against the reference kernel.
    t, r = smooth_path(30, seed=9, step=0.3)
    s = QuaternionBSpline(t, r, solver="newton")
    s._set_state(_controls(r.as_quat(), kind, 5), None)
    tq = np.random.default_rng(1).uniform(t[0], t[-1], 3000)
    for order in (0, 1):
        ref = np.empty((tq.size, 4 if order == 0 else 3))
        s._evaluate_generic(tq, order, "body", ref)
        if order == 0:  # rounding of two formulations, links up to about 2.5 rad
            assert (
                np.max(rotation_angle(quaternion.mul(quaternion.conj(s(tq).as_quat()), ref)))
                < 4e-15
            )
        else:
            np.testing.assert_allclose(s(tq, 1), ref, rtol=0, atol=1e-14)


def test_segment_table_from_controls_equals_the_general_constructor():
    from numpy.lib.stride_tricks import sliding_window_view

    from quatspline.basis.segment_table import SegmentTable

    t, r = smooth_path(20, seed=10)
    s = QuaternionBSpline(t, r, solver="newton")
    q = s._controls
    links = link_vectors(q)
    general = SegmentTable(
        t, s._coeffs, q[: t.size - 1], sliding_window_view(links, 3, axis=0).transpose(0, 2, 1)
    )
    fast = SegmentTable.from_controls(t, s._coeffs, q, links)
    np.testing.assert_array_equal(fast._table, general._table)


@pytest.mark.parametrize("boundary,w0,w1", NEWTON_CASES)
def test_rows_without_left_jr_inv_give_the_same_newton_step(boundary, w0, w1):
    # J_r(r) r = r: scaling block row i by J_r(r_i) leaves the solution unchanged.
    from scipy.linalg.lapack import dgbsv

    t, data, coeffs, a, b = _problem(15, 11, 0.25)
    h = np.diff(t)
    q = _controls(data, "perturbed", 12)
    start, end = _end_conditions(boundary, w0, w1, q, coeffs, h)
    f = _residual_vector(q, data, a, b, start, end)
    ref, band = _banded_system(q, data, a, b, start, end, f[3:-3].reshape(-1, 3))
    dx_ref = dgbsv(band, band, ref, -f)[2]
    state = interpolation_fast.Interpolation(data, a, b).state(q.T)
    scaled, _ = _banded_system_from_state(state, start, end, left_jr_inv=False)
    dx = dgbsv(band, band, scaled, -f)[2]
    assert np.max(np.abs(f[3:-3])) > 1e-2  # far from the solution: J_r(r_i) is not I
    np.testing.assert_allclose(dx, dx_ref, rtol=0, atol=1e-12 * np.max(np.abs(dx_ref)))


ELIMINATED_CASES = [
    (*case, n)
    for case in NEWTON_CASES[1:]
    for n in (2, 3, 4, 5, 6, 15)
    if case[0] != "not-a-knot" or n >= 4  # not-a-knot needs 4 points
]


@pytest.mark.parametrize("boundary,w0,w1,n", ELIMINATED_CASES)
def test_eliminated_end_rows_give_the_same_newton_step(boundary, w0, w1, n):
    # End rows reduced to two block columns: bandwidth 5 instead of 8 (natural,
    # clamped) or 14 (not-a-knot).
    from scipy.linalg.lapack import dgbsv

    from quatspline.fit.end_conditions import EndRows
    from quatspline.fit.newton import eliminated_rows

    t, data, coeffs, a, b = _problem(n, 15, 0.25)
    q = _controls(data, "perturbed", 16)
    start, end = _end_conditions(boundary, w0, w1, q, coeffs, np.diff(t))
    assert eliminated_rows(start)
    f = _residual_vector(q, data, a, b, start, end)
    ref, band = _banded_system(q, data, a, b, start, end, f[3:-3].reshape(-1, 3))
    dx_ref = dgbsv(band, band, ref, -f)[2]
    state = interpolation_fast.Interpolation(data, a, b).state(q.T)
    ends = EndRows(start, end).evaluate(q)
    for left in (True, False):
        ab, band_e, transform = _banded_system_from_state(
            state, start, end, left_jr_inv=left, ends=ends, eliminate=True
        )
        assert band_e == 5 < band
        dx = dgbsv(band_e, band_e, ab, -transform(f))[2]
        np.testing.assert_allclose(dx, dx_ref, rtol=0, atol=1e-12 * np.max(np.abs(dx_ref)))


def test_singular_reducing_block_falls_back_to_free_links(monkeypatch):
    # A singular block in the end-row reduction is a ConvergenceError of the
    # shortest-arc Newton (not a LinAlgError): the free-link Newton takes over.
    from quatspline.fit import newton as solvers

    t, r = smooth_path(12, seed=3, step=0.2)
    ref = QuaternionBSpline(t, r, boundary="natural")

    def singular(*args):
        raise np.linalg.LinAlgError("Singular matrix")

    monkeypatch.setattr(solvers, "_write_eliminated_end_rows", singular)
    with pytest.raises(ConvergenceError, match="singular Jacobian"):
        guess = np.concatenate([ref._data[:1], ref._data, ref._data[-1:]])
        solvers.newton(guess, ref._data, *_weights(t), *_natural_ends(t), 1e-14, 50)
    s = QuaternionBSpline(t, r, boundary="natural")
    assert s.residual < 1e-12
    tq = np.linspace(t[0], t[-1], 40)
    angle = rotation_angle(quaternion.mul(quaternion.conj(s(tq).as_quat()), ref(tq).as_quat()))
    assert np.max(angle) < 1e-10


def _weights(t):
    return interpolation_weights(cumulative_basis(extend_knots(t)))


def _natural_ends(t):
    coeffs = cumulative_basis(extend_knots(t))
    return tuple(EndCondition("natural", side, coeffs, np.diff(t)) for side in ("start", "end"))
