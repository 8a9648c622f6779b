"""The free-link solver's last resort: Newton from perturbed starts (not-a-knot)."""

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quatspline import CurveWarning, QuaternionBSpline, angle_between


def _random_spaced(n, seed):
    # Random rotations (steps up to 180 degrees) at random spacings, neighbour ratio <= 3.
    r = Rotation.random(n, random_state=seed)
    rng = np.random.default_rng(1000 + seed)
    t = np.concatenate([[0.0], np.cumsum(np.exp(rng.uniform(0.0, np.log(3.0), n - 1)))])
    return t, r


def test_not_a_knot_found_only_by_multistart_interpolates_and_warns():
    # Continuation from the natural curve runs off to ever larger links at a fold
    # (mu ~ 0.41), and so does continuation in lambda: the only not-a-knot curves
    # through these data turn by more than a full turn between control points.
    t, r = _random_spaced(10, 1)
    with pytest.warns(CurveWarning, match=r"turns by up to .* rad \(.* turns\)"):
        s = QuaternionBSpline(t, r, boundary="not-a-knot")
    assert np.max(angle_between(s(t), r)) <= 1e-12
    assert np.max(np.linalg.norm(s.links, axis=1)) > 2 * np.pi
    # The end conditions hold: jerk continuous across T_1 and T_{n-2}.
    for k in (1, t.size - 2):
        d = 1e-9 * (t[k + 1] - t[k - 1])
        left, right = s(t[k] - d, 3), s(t[k] + d, 3)
        assert np.max(np.abs(left - right)) <= 1e-5 * np.max(np.abs(left))
    # The same data with natural ends: a curve found by continuation, no warning.
    with warnings.catch_warnings():
        warnings.simplefilter("error", CurveWarning)
        QuaternionBSpline(t, r, boundary="natural")
