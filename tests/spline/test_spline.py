import numpy as np
import pytest
from cases import fd5, smooth_path
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from quatspline import ConvergenceError, QuaternionBSpline, angle_between
from quatspline.basis.segment_table import SegmentTable
from quatspline.fit.newton import banded_system as _banded_system
from quatspline.fit.newton import residual_vector as _residual_vector

NEWTON_CASES = [
    ("paper", {}),
    ("natural", {}),
    ("clamped", {"start_rate": [0.1, -0.2, 0.3], "end_rate": [0.0, 0.05, -0.1]}),
    ("not-a-knot", {}),
]


@pytest.fixture(scope="module")
def path():
    return smooth_path(25, seed=1)


def test_fixed_point_interpolates(path):
    t, r = path
    s = QuaternionBSpline(t, r, solver="fixed-point")
    assert s.solver == "fixed-point" and s.boundary == "paper"
    assert s.residual <= 1e-13
    assert len(s.control_points) == t.size + 2
    assert s.knots.size == t.size + 6
    assert s.residual_history[0] > 1e-3 and s.residual_history[-1] <= s.tol


@pytest.mark.parametrize("boundary,kw", NEWTON_CASES)
def test_newton_converges_quadratically_for_every_boundary(path, boundary, kw):
    t, r = path
    s = QuaternionBSpline(t, r, boundary=boundary, solver="newton", **kw)
    assert s.residual <= 1e-13
    assert s.iterations <= 6
    hist = np.array(s.residual_history)
    # Quadratic: while above rounding, each residual is below C * previous^2
    # (a step that lands on the rounding floor, ~1e-15, says nothing).
    above = (hist[:-1] > 1e-9) & (hist[1:] > 1e-13)
    ratios = hist[1:][above] / hist[:-1][above] ** 2
    assert np.all(ratios < 50.0), ratios


def test_fixed_point_and_newton_agree(path):
    t, r = path
    a = QuaternionBSpline(t, r, solver="fixed-point")
    b = QuaternionBSpline(t, r, solver="newton")
    tq = np.linspace(t[0], t[-1], 301)
    # Both solve the same equations to 1e-14 rad; conditioning is O(1).
    assert np.max(angle_between(a(tq), b(tq))) < 1e-12
    assert np.max(angle_between(a.control_points, b.control_points)) < 1e-12


def _paper_eq15_uniform(data, sweeps):
    """Independent scipy-Rotation implementation of the paper's eq. (15)."""
    r = Rotation.from_quat(data)

    def power(rot, s):
        return Rotation.from_rotvec(rot.as_rotvec() * s)

    q = [r[0] * power(r[0].inv() * r[1], -1.0)]  # eq. (17)
    q += [r[i] for i in range(len(r))]
    q += [r[-1] * (r[-2].inv() * r[-1])]  # eq. (19)
    for _ in range(sweeps):
        for i in range(len(r)):
            c = i + 1
            x = q[c - 1].inv() * r[i] * power(q[c].inv() * q[c + 1], -1 / 6)
            q[c] = q[c - 1] * power(x, 6 / 5)
    return Rotation.concatenate(q)


def test_uniform_times_reduce_to_paper_eq15():
    t, r = smooth_path(12, seed=4, ratio=1.0)
    t = np.arange(12.0)  # uniform knots
    ref = _paper_eq15_uniform(r.as_quat(), sweeps=200)
    s = QuaternionBSpline(t, r, solver="fixed-point")
    assert np.max(angle_between(s.control_points, ref)) < 1e-13
    # And the uniform eq. (12) holds at every data point with 5/6 and 1/6.
    q = s.control_points

    def power(rot, w):
        return Rotation.from_rotvec(rot.as_rotvec() * w)

    for i in range(t.size):
        lhs = q[i] * power(q[i].inv() * q[i + 1], 5 / 6) * power(q[i + 1].inv() * q[i + 2], 1 / 6)
        assert angle_between(lhs, r[i]) < 1e-13


def test_sign_flips_in_data_give_the_same_curve(path):
    t, r = path
    q = r.as_quat()
    flipped = q * np.where(np.arange(t.size) % 3 == 0, -1.0, 1.0)[:, None]
    a = QuaternionBSpline(t, q, solver="newton")
    b = QuaternionBSpline(t, flipped, solver="newton")
    tq = np.linspace(t[0], t[-1], 101)
    assert np.max(angle_between(a(tq), b(tq))) < 1e-14
    np.testing.assert_allclose(a(tq, 1), b(tq, 1), atol=1e-13)


def _one_sided(s, order, frame, knot_index):
    # Evaluate segment k-1 at u = 1 and segment k at u = 0 (the two limits at T_k).
    tk = np.array([s.times[knot_index]] * 2)
    out = np.empty((2, 4 if order == 0 else 3))
    s._evaluate_generic(tk, order, frame, out, seg=np.array([knot_index - 1, knot_index]))
    return out


@pytest.mark.parametrize("frame", ["body", "space"])
def test_c2_continuity_at_every_knot(path, frame):
    t, r = path
    s = QuaternionBSpline(t, r, solver="newton", boundary="natural")
    for k in range(1, t.size - 1):
        for order in (1, 2):
            left, right = _one_sided(s, order, frame, k)
            scale = max(1.0, np.abs(left).max())
            assert np.abs(left - right).max() < 1e-12 * scale, (k, order)
        jl, jr = _one_sided(s, 3, frame, k)
        assert np.abs(jl - jr).max() > 1e-6  # jerk does jump: the test can tell


@pytest.mark.parametrize("frame", ["body", "space"])
def test_derivatives_match_finite_differences(path, frame):
    t, r = path
    s = QuaternionBSpline(t, r, solver="newton", boundary="not-a-knot")
    # Query points inside segments, away from knots (one-sided smoothness).
    tq = 0.5 * (t[1:] + t[:-1])[2:-2:3]
    h = 1e-3 * np.min(np.diff(t))

    if frame == "body":

        def phi(x):  # log(R(t)^-1 R(x)): its slope at x = t is the body rate
            return (s(tq).inv() * s(x)).as_rotvec()
    else:

        def phi(x):
            return (s(x) * s(tq).inv()).as_rotvec()

    rate = fd5(phi, tq, h)
    np.testing.assert_allclose(s(tq, 1, frame), rate, atol=1e-9, rtol=1e-8)
    acc = fd5(lambda x: s(x, 1, frame), tq, h)
    np.testing.assert_allclose(s(tq, 2, frame), acc, atol=1e-8, rtol=1e-7)
    jerk = fd5(lambda x: s(x, 2, frame), tq, h)
    np.testing.assert_allclose(s(tq, 3, frame), jerk, atol=1e-7, rtol=1e-6)


def test_fast_and_reference_kernels_agree(path):
    t, r = path
    s = QuaternionBSpline(t, r, solver="newton")
    tq = np.random.default_rng(0).uniform(t[0], t[-1], 5000)
    for order in (0, 1):
        out = np.empty((tq.size, 4 if order == 0 else 3))
        s._evaluate_generic(tq, order, "body", out)
        fast = s(tq, order)
        if order == 0:
            assert np.max(angle_between(fast, Rotation.from_quat(out))) < 1e-15
        else:
            np.testing.assert_allclose(fast, out, atol=1e-14)


def test_segment_lookup_equals_searchsorted():
    rng = np.random.default_rng(5)
    for ratio in (1.0, 10.0, 1e4, 1e7):
        t = np.concatenate([[0.0], np.cumsum(np.exp(rng.uniform(0, np.log(ratio), 40)))])
        nseg = t.size - 1
        table = SegmentTable(
            t, np.zeros((nseg, 3, 4)), np.tile([0, 0, 0, 1.0], (nseg, 1)), np.zeros((nseg, 3, 3))
        )
        tq = np.concatenate(
            [t, np.nextafter(t, -np.inf), np.nextafter(t, np.inf), rng.uniform(t[0], t[-1], 2000)]
        )
        tq = np.clip(tq, t[0], t[-1])
        expect = np.clip(np.searchsorted(t, tq, side="right") - 1, 0, t.size - 2)
        np.testing.assert_array_equal(table.segments(tq), expect)


def test_natural_boundary_has_zero_end_acceleration(path):
    t, r = path
    s = QuaternionBSpline(t, r, solver="newton", boundary="natural")
    paper = QuaternionBSpline(t, r, solver="newton", boundary="paper")
    ends = np.array([t[0], t[-1]])
    assert np.abs(s(ends, 2)).max() < 1e-12
    assert np.abs(paper(ends, 2)).max() > 1e-4  # eq. (17)/(19) only approximate it


def test_clamped_boundary_matches_given_rates(path):
    t, r = path
    free = QuaternionBSpline(t, r, solver="newton", boundary="natural")
    w0 = free(t[0], 1) + [0.02, -0.01, 0.03]
    w1 = free(t[-1], 1) + [-0.03, 0.0, 0.02]
    s = QuaternionBSpline(t, r, solver="newton", boundary="clamped", start_rate=w0, end_rate=w1)
    np.testing.assert_allclose(s(t[0], 1), w0, atol=1e-13)
    np.testing.assert_allclose(s(t[-1], 1), w1, atol=1e-13)


def test_large_clamped_rates_need_free_links(path):
    t, r = path
    # Ten times the curve's own end rates need a control step beyond pi: the
    # shortest-arc Newton hands over to free links, which fit them.
    w0, w1 = [0.3, -0.1, 0.2], [-0.2, 0.0, 0.4]
    s = QuaternionBSpline(t, r, solver="newton", boundary="clamped", start_rate=w0, end_rate=w1)
    assert s.residual <= 1e-12
    np.testing.assert_allclose(s(t[0], 1), w0, atol=1e-12)
    np.testing.assert_allclose(s(t[-1], 1), w1, atol=1e-12)
    assert len(s.residual_history) == s.iterations + 1


def test_step_limit_raises_convergence_error(path):
    t, r = path
    with pytest.raises(ConvergenceError) as info:
        QuaternionBSpline(
            t,
            r,
            solver="newton",
            boundary="clamped",
            start_rate=[0.3, -0.1, 0.2],
            end_rate=[-0.2, 0.0, 0.4],
            max_iter=2,
        )
    assert info.value.iterations >= 1 and info.value.residual > 1e-12
    assert len(info.value.history) == info.value.iterations + 1
    assert "no interpolating curve found" in str(info.value)


def test_not_a_knot_has_continuous_jerk_at_second_and_penultimate_knots(path):
    t, r = path
    s = QuaternionBSpline(t, r, solver="newton", boundary="not-a-knot")
    for k in (1, t.size - 2):
        jl, jr = _one_sided(s, 3, "body", k)
        assert np.abs(jl - jr).max() < 1e-10 * max(1.0, np.abs(jl).max())
    jl, jr = _one_sided(s, 3, "body", 2)
    assert np.abs(jl - jr).max() > 1e-6


def test_newton_jacobian_matches_complex_step_at_the_solution(path):
    t, r = path
    for boundary, kw in NEWTON_CASES:
        s = QuaternionBSpline(t[:8], r[:8], solver="newton", boundary=boundary, **kw)
        q = s._controls
        from quatspline.basis.cumulative import interpolation_weights
        from quatspline.fit.end_conditions import EndCondition
        from quatspline.rotations import quaternion

        a, b = interpolation_weights(s._coeffs)
        if boundary == "paper":
            st_, en_ = q[0], q[-1]
        elif boundary == "clamped":
            st_, en_ = np.asarray(kw["start_rate"]), np.asarray(kw["end_rate"])
        else:
            st_ = en_ = None
        start = EndCondition(boundary, "start", s._coeffs, s._h, st_)
        end = EndCondition(boundary, "end", s._coeffs, s._h, en_)
        data = r[:8].as_quat()
        f = _residual_vector(q, data, a, b, start, end)
        ab, band = _banded_system(q, data, a, b, start, end, f[3:-3].reshape(-1, 3))
        m = q.shape[0]
        dense = np.zeros((3 * m, 3 * m))
        for i in range(3 * m):
            for j in range(max(0, i - band), min(3 * m, i + band + 1)):
                dense[i, j] = ab[2 * band + i - j, j]
        # Reference: finite differences of the residual vector (central, h = 1e-7).
        ref = np.zeros_like(dense)
        h = 1e-7
        for j in range(3 * m):
            e = np.zeros((m, 3))
            e.flat[j] = h
            fp = _residual_vector(quaternion.mul(q, quaternion.exp(e)), data, a, b, start, end)
            fm = _residual_vector(quaternion.mul(q, quaternion.exp(-e)), data, a, b, start, end)
            ref[:, j] = (fp - fm) / (2 * h)
        np.testing.assert_allclose(dense, ref, atol=1e-7, err_msg=boundary)


def test_extrapolate_continues_end_segments(path):
    t, r = path
    s = QuaternionBSpline(t, r, solver="newton", extrapolate=True)
    h = t[1] - t[0]
    out = s(np.array([t[0] - 0.5 * h, t[-1] + 0.5 * h]))
    assert len(out) == 2
    left = np.empty((1, 4))
    s._evaluate_generic(np.array([t[0] - 0.5 * h]), 0, "body", left, seg=np.array([0]))
    assert angle_between(out[0], Rotation.from_quat(left[0])) < 1e-15


def test_scalar_query_returns_single_rotation_and_vector(path):
    t, r = path
    s = QuaternionBSpline(t, r)
    assert s(t[3]).single
    assert s(t[3], 1).shape == (3,)
    assert s(t[3:5], 2, "space").shape == (2, 3)


@given(
    n=st.integers(4, 30),
    seed=st.integers(0, 10_000),
    step=st.floats(0.01, 0.4),
    ratio=st.floats(1.0, 8.0),
)
def test_property_interpolation_on_random_nonuniform_knots(n, seed, step, ratio):
    t, r = smooth_path(n, seed=seed, step=step, ratio=ratio)
    newton = QuaternionBSpline(t, r, solver="newton")
    assert newton.residual <= 1e-13
    fixed = QuaternionBSpline(t, r, solver="fixed-point")
    assert fixed.residual <= 1e-13
    tq = np.linspace(t[0], t[-1], 97)
    assert np.max(angle_between(newton(tq), fixed(tq))) < 1e-12
    flipped = r.as_quat() * np.where(np.arange(n) % 2, -1.0, 1.0)[:, None]
    again = QuaternionBSpline(t, flipped, solver="newton")
    assert np.max(angle_between(newton(tq), again(tq))) < 1e-13


@given(
    n=st.integers(4, 20),
    seed=st.integers(0, 10_000),
    boundary=st.sampled_from(["natural", "not-a-knot"]),
)
def test_property_newton_boundaries_on_random_data(n, seed, boundary):
    t, r = smooth_path(n, seed=seed, step=0.2, ratio=4.0)
    s = QuaternionBSpline(t, r, solver="newton", boundary=boundary)
    assert s.residual <= 1e-13 and s.iterations <= 6


def test_fixed_point_budget_follows_the_measured_contraction():
    # Alternating spacings with ratio 120: eq. (14) contracts by ~0.975 per sweep
    # and needs more than the first 1000 sweeps; the adaptive budget lets it finish.
    from quatspline.study.studies.robustness import synthetic_path

    t, r = synthetic_path(12, np.radians(1.0), 120.0, 0)
    s = QuaternionBSpline(t, r, solver="fixed-point")
    assert s.iterations > 1000 and s.residual <= 1e-13
    assert len(s.residual_history) == s.iterations + 1
    newton = QuaternionBSpline(t, r)
    tq = np.linspace(t[0], t[-1], 101)
    assert np.max(angle_between(s(tq), newton(tq))) < 1e-11
    with pytest.raises(ConvergenceError, match="measured contraction 0.97") as info:
        QuaternionBSpline(t, r, solver="fixed-point", max_iter=1000)
    assert info.value.iterations == 1000


RANDOM_CASES = [(b, n) for b in ("paper", "natural", "clamped", "not-a-knot") for n in (4, 10)]


@pytest.mark.parametrize("boundary,n", RANDOM_CASES)
def test_random_rotations_fit_with_free_links(boundary, n):
    # scipy fits any rotations; so does the library (links beyond pi where needed).
    kw = (
        {"start_rate": [0.1, 0.0, 0.0], "end_rate": [0.0, 0.1, 0.0]}
        if boundary == "clamped"
        else {}
    )
    for seed in range(3):
        r = Rotation.random(n, random_state=seed)
        t = np.arange(float(n))
        s = QuaternionBSpline(t, r, boundary=boundary, **kw)
        assert np.max(angle_between(s(t), r)) <= 1e-12  # verified by evaluation
        assert s.converged and len(s.residual_history) == s.iterations + 1
        # the end conditions hold as well
        if boundary == "natural":
            assert np.max(np.abs(s(t[[0, -1]], 2))) <= 1e-10
        if boundary == "clamped":
            np.testing.assert_allclose(s(t[0], 1), kw["start_rate"], atol=1e-11)
            np.testing.assert_allclose(s(t[-1], 1), kw["end_rate"], atol=1e-11)


def test_suspension_like_data_keeps_the_shortest_arc_curve(path):
    # Smooth small-step data: the shortest-arc Newton converges in a few steps and
    # its links equal the shortest arcs of its controls (no free links needed).
    t, r = path
    for boundary in ("paper", "natural", "not-a-knot"):
        s = QuaternionBSpline(t, r, boundary=boundary)
        assert s.iterations <= 4
        q = s.control_points
        shortest = (q[:-1].inv() * q[1:]).as_rotvec()
        np.testing.assert_allclose(s.links, shortest, atol=1e-15)
