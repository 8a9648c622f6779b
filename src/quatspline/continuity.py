"""Jumps of a spline's angular derivatives across its interior knots.

For a C2 curve the angular velocity (order 1) and acceleration (order 2) are
continuous at every knot; the jerk (order 3) generally jumps. The two one-sided
limits at knot ``T_k`` are the end of segment ``k - 1`` and the start of
segment ``k``, evaluated with the reference kernel.
"""

from __future__ import annotations

import numpy as np

from quatspline.spline import QuaternionBSpline

__all__ = ["knot_jumps"]


def knot_jumps(spline: QuaternionBSpline, order: int, frame: str = "body") -> np.ndarray:
    """Norm of the jump of the order-``order`` angular derivative at ``T_1 .. T_{n-2}``.

    Units: rad per unit of t to the power ``order`` (rad/mm^order for travel).
    Returns an empty array for n = 2.
    """
    if order not in (1, 2, 3):
        raise ValueError(f"order must be 1, 2 or 3, got {order!r}")
    k = np.arange(1, spline.times.size - 1)
    if k.size == 0:
        return np.zeros(0)
    t = np.repeat(spline.times[k], 2)
    seg = np.stack([k - 1, k], axis=1).ravel()
    out = np.empty((t.size, 3))
    spline._evaluate_generic(t, order, frame, out, seg=seg)
    return np.linalg.norm(out[0::2] - out[1::2], axis=1)
