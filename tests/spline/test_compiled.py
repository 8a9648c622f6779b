"""The optional compiled solves (numba) against the numpy reference paths.

Both paths solve the same equations with the same steps and stopping rules,
so they must give the same curves to rounding and the same step counts
(quadratic convergence: a rounding-level difference can move a last residual
across ``tol`` only when it lands within rounding of it, hence +-1 step).
"""

import subprocess
import sys

import numpy as np
import pytest
from cases import smooth_path
from hypothesis import given
from hypothesis import strategies as st

from quatspline import ConvergenceError, QuaternionBSpline
from quatspline.fit import compiled
from quatspline.fit.interpolation_fast import relative_angles
from quatspline.fit.newton import ROUNDING_FLOOR

pytest.importorskip("numba")

ENV = compiled.ENV
BOUNDARIES = ["paper", "natural", "clamped", "not-a-knot"]
# Controls of the two paths agree to this (rad): both converge to |f| <= 1e-14,
# and the system is well conditioned for smooth data (condition ~10).
SAME_CURVE = 1e-12


def _fit(use_compiled, t, r, **kw):
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv(ENV, "1" if use_compiled else "0")
        return QuaternionBSpline(t, r, **kw)


def _both(t, r, **kw):
    return _fit(True, t, r, **kw), _fit(False, t, r, **kw)


def _clamped_rates(t, r):
    s = QuaternionBSpline(t, r, boundary="natural")
    return {"start_rate": s(t[0], 1), "end_rate": s(t[-1], 1)}


def test_switch(monkeypatch):
    monkeypatch.setenv(ENV, "0")
    assert not compiled.enabled()
    monkeypatch.setenv(ENV, "1")
    assert compiled.enabled()


@given(
    n=st.integers(4, 60),
    seed=st.integers(0, 10**6),
    step=st.floats(0.01, 0.5),
    ratio=st.floats(1.0, 10.0),
    boundary=st.sampled_from(BOUNDARIES),
)
def test_newton_same_curve(n, seed, step, ratio, boundary):
    t, r = smooth_path(n, seed=seed, step=step, ratio=ratio)
    kw = _clamped_rates(t, r) if boundary == "clamped" else {}
    fast, ref = _both(t, r, boundary=boundary, **kw)
    angles = relative_angles(fast._controls, ref._controls)
    assert np.max(angles) <= SAME_CURVE
    # The same steps: equal histories until the shorter one stops; a longer run
    # only takes line-search steps at the rounding floor (ROUNDING_FLOOR tol),
    # where the count is decided by round-off (n=4, seed=51, ratio 8: 2 vs 5).
    k = min(fast.iterations, ref.iterations)
    hist_f, hist_r = fast.residual_history[:k], ref.residual_history[:k]
    # Below the solve tolerance (1e-14) the measures differ by round-off.
    np.testing.assert_allclose(hist_f, hist_r, rtol=1e-6, atol=1e-14)
    longer = fast if fast.iterations > ref.iterations else ref
    assert max(longer.residual_history[k:], default=0.0) <= ROUNDING_FLOOR * 1e-14
    assert fast.residual <= 1e-13 and ref.residual <= 1e-13


@given(n=st.integers(2, 60), seed=st.integers(0, 10**6), step=st.floats(0.01, 0.4))
def test_fixed_point_same_curve(n, seed, step):
    t, r = smooth_path(n, seed=seed, step=step)
    fast, ref = _both(t, r, solver="fixed-point")
    # The sweeps are the same float operations in the same order.
    assert abs(fast.iterations - ref.iterations) <= 1
    assert np.max(relative_angles(fast._controls, ref._controls)) <= SAME_CURVE
    if fast.iterations == ref.iterations:
        # Residual angles are evaluated to ~1e-16 rad absolute on either path.
        np.testing.assert_allclose(fast.residual_history, ref.residual_history, rtol=1e-9,
                                   atol=1e-15)  # fmt: skip


def test_failed_compiled_newton_falls_back(monkeypatch):
    # Large steps on graded knots: the shortest-arc Newton reaches a link near pi
    # (compiled status LINK_NEAR_PI) and raises the numpy path's error from its own
    # steps; the free-link solver takes over. Both paths: the same steps, the same curve.
    t, r = smooth_path(8, seed=5, step=1.0, ratio=20)
    kernels = compiled.kernels()
    statuses = []
    original = kernels.newton

    def spy(*args):
        out = original(*args)
        statuses.append(out[0])
        return out

    monkeypatch.setattr(kernels, "newton", spy)
    fast, ref = _both(t, r, boundary="not-a-knot")
    assert statuses == [kernels.LINK_NEAR_PI]
    assert fast.iterations == ref.iterations
    assert np.max(relative_angles(fast._controls, ref._controls)) <= SAME_CURVE
    np.testing.assert_allclose(fast.links, ref.links, rtol=0, atol=SAME_CURVE)


@pytest.mark.parametrize("seed,step,reason", [(0, 1.6, "diverged"), (5, 1.2, "stalled")])
def test_fixed_point_errors_match(monkeypatch, seed, step, reason):
    t, r = smooth_path(10, seed=seed, step=step, ratio=5)
    errors = []
    for use_compiled in (True, False):
        with pytest.raises(ConvergenceError, match=reason) as info:
            _fit(use_compiled, t, r, solver="fixed-point")
        errors.append(info.value)
    fast, ref = errors
    assert fast.iterations == ref.iterations
    assert str(fast).split(":")[0] == str(ref).split(":")[0]
    np.testing.assert_allclose(fast.history, ref.history, rtol=1e-9)


def test_fixed_point_budget_error_matches(monkeypatch):
    t, r = smooth_path(20, seed=2, step=0.3)
    msgs = []
    for use_compiled in (True, False):
        with pytest.raises(ConvergenceError, match="did not reach") as info:
            _fit(use_compiled, t, r, solver="fixed-point", max_iter=3)
        msgs.append((info.value.iterations, str(info.value).split(";")[0]))
    assert msgs[0] == msgs[1]


def test_import_does_not_load_numba():
    code = (
        "import sys, quatspline, quatspline.suspension\n"
        "assert 'numba' not in sys.modules, 'numba imported by import quatspline'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
