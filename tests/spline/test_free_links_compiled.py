"""The compiled free-link Newton against the numpy reference (:mod:`quatspline.fit.free_links`).

The same lifted system and steps: its Jacobian must equal the sparse one to
rounding for every end condition and for blends; whole fits that need free
links (random rotations, a multistart curve) must give the same curves, and
refusals the same stages.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quatspline import ConvergenceError, QuaternionBSpline
from quatspline.basis.cumulative import cumulative_basis, extend_knots, interpolation_weights
from quatspline.fit import compiled, free_links
from quatspline.fit.end_conditions import EndCondition
from quatspline.fit.interpolation_fast import relative_angles
from quatspline.study.studies.robustness import synthetic_path

pytest.importorskip("numba")
ENV = compiled.ENV
# Both paths converge to the same root to 1e-14; these systems are condition ~1e3.
SAME_CURVE = 1e-10


def _system(n, seed, kinds, mu=None):
    rng = np.random.default_rng(seed)
    t = np.concatenate([[0.0], np.cumsum(rng.uniform(0.3, 3.0, n - 1))])
    data = Rotation.random(n, random_state=seed).as_quat()
    coeffs, h = cumulative_basis(extend_knots(t)), np.diff(t)
    a, b = interpolation_weights(coeffs)
    rates = rng.normal(size=(2, 3))

    def pair(kind):
        targets = (data[0], data[-1]) if kind == "paper" else rates
        return [
            EndCondition(kind, side, coeffs, h, tg if kind in ("paper", "clamped") else None)
            for side, tg in zip(("start", "end"), targets, strict=True)
        ]

    ends = pair(kinds[0])
    if mu is not None:
        second = pair(kinds[1])
        ends = [free_links.Blend(f, s, mu) for f, s in zip(ends, second, strict=True)]
    # A state away from any solution: the data's links, perturbed.
    q, w = free_links.initial_state(data)
    q = q * np.sign(q[:, 3:])
    w = w + 0.3 * rng.normal(size=w.shape)
    return free_links._System(data, a, b, *ends), q, w


@pytest.mark.parametrize(
    ("kinds", "mu"),
    [
        (("paper",), None),
        (("natural",), None),
        (("clamped",), None),
        (("not-a-knot",), None),
        (("natural", "not-a-knot"), 0.37),
        (("natural", "clamped"), 0.81),
    ],
)
@pytest.mark.parametrize("n", [4, 9])
def test_jacobian_and_residual_equal_the_sparse_ones(kinds, mu, n):
    kernels = compiled.free_link_kernels()
    system, q, w = _system(n, seed=n, kinds=kinds, mu=mu)
    first, second, mix, (kl, ku, start_at, end_at) = system.compiled_arguments
    size = system.size
    ab = np.zeros((2 * kl + ku + 1, size))
    f = np.empty(size)
    rows = (start_at, end_at)
    meas, interp = kernels._evaluate(
        q, w, *system.arrays, first, second, mix, f, ab, kl + ku, rows, True
    )
    # The kernel's rows are the system's, permuted (end conditions beside their links).
    moved = np.array([kernels._row(r, start_at, end_at, size) for r in range(size)])
    assert sorted(moved) == list(range(size))
    parts = system.residuals(system.data, q, w)
    np.testing.assert_allclose(f[moved], system.vector(parts), rtol=0, atol=1e-13)
    ref_meas, ref_interp = system.measure(q, w, parts)
    assert meas == pytest.approx(ref_meas, rel=1e-12) and interp == pytest.approx(ref_interp)
    dense = np.zeros((size, size))
    for j in range(size):
        for i in range(max(0, j - ku), min(size, j + kl + 1)):
            dense[i, j] = ab[kl + ku + i - j, j]
    ref = system.jacobian(system.data, q, w).toarray()
    # Every nonzero of the sparse Jacobian lies inside the band.
    assert np.allclose(dense[moved], ref, rtol=0, atol=1e-12 * max(1.0, np.abs(ref).max()))


def _fit(use_compiled, t, r, monkeypatch, **kw):
    monkeypatch.setenv(ENV, "1" if use_compiled else "0")
    try:
        return QuaternionBSpline(t, r, **kw)
    except ConvergenceError as err:
        return err


@pytest.mark.filterwarnings("ignore::quatspline.CurveWarning")
@pytest.mark.parametrize("boundary", ["paper", "natural", "not-a-knot"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_random_rotations_same_curve(seed, boundary, monkeypatch):
    t = np.arange(10.0)
    r = Rotation.random(10, random_state=seed)
    fast, ref = (_fit(c, t, r, monkeypatch, boundary=boundary) for c in (True, False))
    assert type(fast) is type(ref)
    assert np.max(relative_angles(fast._controls, ref._controls)) <= SAME_CURVE
    np.testing.assert_allclose(fast.links, ref.links, rtol=0, atol=SAME_CURVE)


@pytest.mark.parametrize(("step_deg", "ratio", "seed"), [(15, 100, 0), (45, 100, 0), (170, 10, 1)])
def test_refusals_same_stages(step_deg, ratio, seed, monkeypatch):
    t, r = synthetic_path(12, np.deg2rad(step_deg), ratio, seed)
    fast, ref = (_fit(c, t, r, monkeypatch, boundary="not-a-knot") for c in (True, False))
    assert isinstance(fast, ConvergenceError) and isinstance(ref, ConvergenceError)
    assert fast.stages == ref.stages
    assert fast.iterations == ref.iterations
