"""The certified max error: exact on a constructed error, never beaten by a denser check."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quatspline.design import Source, certify_max_error, error_along


class _PerturbedSpline:
    """A stand-in spline: the source times exp(e(t) axis), e(t) known and zero at the knots."""

    def __init__(self, source, times, amplitude, skew):
        self.times, self.residual = times, 0.0
        self._source, self._amp, self._skew = source, amplitude, skew

    def error(self, t):
        i = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, self.times.size - 2)
        u = (t - self.times[i]) / (self.times[i + 1] - self.times[i])
        return self._amp[i] * (u * (1 - u)) ** 2 * (1 + self._skew[i] * u) * 16

    def __call__(self, t):
        t = np.asarray(t, float)
        axis = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
        return self._source.rotation(t) * Rotation.from_rotvec(np.outer(self.error(t), axis))


def test_located_maximum_equals_the_constructed_one():
    src = Source(lambda t: Rotation.from_rotvec(np.outer(t, [0.01, 0.002, -0.003])), (-1.0, 2.0))
    rng = np.random.default_rng(0)
    times = np.sort(np.concatenate([[-1.0, 2.0], rng.uniform(-1, 2, 15)]))
    amp = rng.uniform(0.2, 1.0, times.size - 1) * 1e-7
    skew = rng.uniform(-0.9, 3.0, times.size - 1)
    spline = _PerturbedSpline(src, times, amp, skew)
    cert = certify_max_error(spline, src)
    fine = np.linspace(-1.0, 2.0, 3_000_001)
    exact = spline.error(fine).max()
    # The zoom stops at 1e-3 of an interval: the located value misses by O(1e-8) relative.
    assert cert.max_error == pytest.approx(exact, rel=1e-7)
    assert cert.max_error <= exact * (1 + 1e-12)
    assert spline.error(np.array([cert.argmax]))[0] == pytest.approx(cert.max_error, rel=1e-12)


def test_grid_maximum_is_not_enough():
    # A fixed grid of 8 samples per interval misses the peak by about 2.5 %; the
    # certification finds it: the test fails if the refinement step is dropped.
    src = Source(lambda t: Rotation.from_rotvec(np.outer(t, [0.0, 0.0, 0.01])), (0.0, 1.0))
    times = np.linspace(0.0, 1.0, 5)
    spline = _PerturbedSpline(src, times, np.full(4, 1e-8), np.zeros(4))
    cert = certify_max_error(spline, src)
    grid = np.linspace(0, 1, 4 * 9 + 1)
    assert spline.error(grid).max() < 0.99 * cert.max_error
    assert cert.max_error == pytest.approx(1e-8, rel=1e-7)


@pytest.mark.parametrize(
    "strategy, boundary, n",
    [
        ("constant-angle", "paper", 33),
        ("constant-angle", "not-a-knot", 49),
        ("uniform", "natural", 20),
        ("equidistributed", "clamped", 12),
        ("end-refined", "paper", 37),
    ],
)
def test_ten_times_denser_check_never_exceeds_the_certified_value(designer, strategy, boundary, n):
    cand = designer.candidate(strategy, boundary, n)
    t = cand.spline.times
    u = np.arange(1, 81) / 81  # 80 interior samples per interval: 10x the certification's 8
    dense = (t[:-1, None] + np.diff(t)[:, None] * u).ravel()
    check = error_along(cand.spline, designer.source, dense).max()
    assert check <= 1.01 * cand.certificate.max_error
    # and it is a real maximum, not an overestimate
    assert check >= 0.99 * cand.certificate.max_error


def test_interval_maxima_cover_the_dense_check(designer):
    cand = designer.candidate("constant-angle", "paper", 33)
    t = cand.spline.times
    u = np.arange(1, 81) / 81
    dense = error_along(cand.spline, designer.source, (t[:-1, None] + np.diff(t)[:, None] * u))
    per_interval = dense.reshape(t.size - 1, 80).max(axis=1)
    top = per_interval >= 0.8 * per_interval.max()  # the refined intervals
    assert np.all(per_interval[top] <= 1.01 * cand.certificate.interval_max[top])


def test_paper_numbers_of_the_issue(designer):
    # Measured on main with the exact truth (issue #10): whole-range max angle error.
    for (b, n), want in {
        ("paper", 33): 2.0e-5,
        ("paper", 98): 2.1e-6,
        ("not-a-knot", 33): 1.1e-7,
        ("clamped", 33): 1.3e-8,
        ("clamped", 98): 2.0e-10,
    }.items():
        got = designer.candidate("constant-angle", b, n).certificate.max_error
        assert got == pytest.approx(want, rel=0.06), (b, n)


def test_bad_certification_options(designer):
    cand = designer.candidate("uniform", "paper", 9)
    with pytest.raises(ValueError, match="samples"):
        certify_max_error(cand.spline, designer.source, samples=2)
    with pytest.raises(ValueError, match="refine_fraction"):
        certify_max_error(cand.spline, designer.source, refine_fraction=0.0)
