"""Shared data for the spline tests: smooth rotation paths on non-uniform knots."""

import numpy as np
from scipy.spatial.transform import Rotation


def smooth_path(n, seed=0, step=0.15, ratio=3.0):
    """n rotations along a smooth random path at non-uniform times.

    ``step`` is the typical angle (rad) between neighbours; ``ratio`` the
    largest ratio of neighbouring knot spacings.
    """
    rng = np.random.default_rng(seed)
    spacing = np.exp(rng.uniform(0.0, np.log(ratio), n - 1))
    times = np.concatenate([[0.0], np.cumsum(spacing)])
    # Rotation vector path: a smooth curve in R^3 (sum of low-frequency sines).
    phase = rng.uniform(0, 2 * np.pi, (3, 3))
    freq = rng.uniform(0.2, 1.0, (3, 3))
    x = times / times[-1] * (n - 1) * step
    rotvec = sum(np.sin(freq[:, k, None] * x + phase[:, k, None]) for k in range(3)).T
    rotvec = rotvec + np.outer(x, [0.3, -0.2, 1.0])
    return times, Rotation.from_rotvec(rotvec)


def fd5(f, t, h):
    """Five-point central difference of a vector function of a scalar."""
    return (8.0 * (f(t + h) - f(t - h)) - (f(t + 2 * h) - f(t - 2 * h))) / (12.0 * h)
