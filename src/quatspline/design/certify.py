r"""Certified maximum angle error of a fitted table against its source.

The error :math:`e(t) = \angle(s(t), R(t))` (``2 atan2(|v|, |w|)`` of the
relative quaternion, rad) between the spline ``s`` and the source ``R`` is
smooth and vanishes at the table points, so on each interval between two
points it is a hump (or a few). The maximum over ``[t_0, t_{n-1}]`` is located
interval by interval:

1. **Dense sampling.** ``samples`` equally spaced interior points in every
   interval (``u = j / (samples + 1)``), one vectorised call of spline and
   source.
2. **Bounded maximisation in the worst intervals.** Every local maximum of the
   sampled sequence (padded with the zero error at the two table points) whose
   value is at least ``refine_fraction`` of the global sampled maximum is
   refined on its bracket ``[u_{j-1}, u_{j+1}]``
   (:func:`quatspline.metrics.refine_peaks`): 8 equally spaced points in
   every bracket (all brackets in one vectorised call), the bracket shrunk to
   one spacing either side of the best point found, repeated until every
   bracket is below ``1e-3`` of its interval (4 rounds). The bracket holds the
   hump's maximum whenever the samples resolve the hump (it is unimodal
   between the neighbours of its best sample). Near a smooth maximum the best
   point of the last round is within ``1e-3 / 18`` of the interval width of
   the maximiser; for a hump ``E 16 u^2 (1 - u)^2`` that misses ``E`` by about
   ``1e-8 E``.
3. The certified maximum is the largest of the refined values, the sampled
   values and the spline's residual at the table points.

An interval is left unrefined only if its sampled maximum is below
``refine_fraction`` (default 0.8) of the global one; with 8 samples per
interval the sampled maximum of a hump ``16 u^2 (1 - u)^2`` is 97.5 % of its
true maximum, so such an interval cannot hold the global maximum. The
refinement costs a fixed 5 source calls per certification, whatever ``n``
(a suspension model's call has a fixed overhead of milliseconds). The test suite
checks that a check 10x denser never exceeds the certified value by more than
1 %.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from quatspline.metrics import refine_peaks, rotation_angle
from quatspline.rotations.quaternion import cross3

__all__ = ["Certificate", "certify_max_error", "error_along"]

_XTOL = 1e-3  # stop when every bracket is below this fraction of its interval


@dataclass(frozen=True)
class Certificate:
    """The located maximum error of a table.

    Attributes
    ----------
    max_error : float
        Certified maximum angle (rad) between spline and source on the range.
    argmax : float
        Travel (mm) where it occurs.
    interval_max : ndarray, shape (n - 1,)
        Maximum error (rad) per interval: refined where refined, else sampled.
    evaluations : int
        Travel values at which spline and source were compared.
    """

    max_error: float
    argmax: float
    interval_max: np.ndarray
    evaluations: int


def _errors(spline, source, travel: np.ndarray) -> np.ndarray:
    """Angle error (rad) at arbitrary travels inside the table's range."""
    q_spline = spline(travel).as_quat()
    q_source = source.quat(travel)
    # relative quaternion conj(a) * b, scalar-last; only its angle is needed
    a, b = q_spline, q_source
    w = np.sum(a * b, axis=1)
    v = a[:, 3:4] * b[:, :3] - b[:, 3:4] * a[:, :3] - cross3(a[:, :3], b[:, :3])
    return rotation_angle(np.column_stack([v, w]))


def error_along(spline, source, travel) -> np.ndarray:
    """Angle error (rad) between ``spline`` and ``source`` at ``travel`` (mm).

    Parameters
    ----------
    spline : callable
        The interpolant, ``spline(travel) -> Rotation`` (e.g. a
        :class:`~quatspline.QuaternionBSpline`).
    source : callable
        The exact ``source(travel) -> Rotation``.
    travel : array_like, shape (m,)
        Travels (mm).

    Returns
    -------
    ndarray, shape (m,)
        ``2 atan2(|v|, |w|)`` of the relative rotation at each travel (rad).
    """
    return _errors(spline, source, np.asarray(travel, dtype=float).reshape(-1))


def certify_max_error(
    spline, source, samples: int = 8, refine_fraction: float = 0.8
) -> Certificate:
    """Certified maximum error of ``spline`` against ``source`` over the table's range.

    Parameters
    ----------
    spline : QuaternionBSpline
        The fitted table (its ``times`` are the table points).
    source : quatspline.design.source.Source
        The validated source.
    samples : int
        Interior samples per interval (>= 3).
    refine_fraction : float
        Local sampled maxima at or above this fraction of the global sampled
        maximum are refined by bounded maximisation (0 < fraction <= 1).
    """
    if samples < 3:
        raise ValueError(f"samples must be >= 3, got {samples!r}")
    if not 0.0 < refine_fraction <= 1.0:
        raise ValueError(f"refine_fraction must be in (0, 1], got {refine_fraction!r}")
    t = spline.times
    h = np.diff(t)
    m = h.size
    u = np.arange(1, samples + 1) / (samples + 1)
    grid = t[:-1, None] + h[:, None] * u[None, :]
    sampled = _errors(spline, source, grid.ravel()).reshape(m, samples)
    evaluations = sampled.size

    top = float(sampled.max())
    interval_max = sampled.max(axis=1)
    best, best_t = top, float(grid.ravel()[int(np.argmax(sampled))])

    def errors_at(rows, uu):
        return _errors(spline, source, (t[rows, None] + h[rows, None] * uu).ravel())

    rows, found, found_u, refined = refine_peaks(sampled, errors_at, refine_fraction * top, _XTOL)
    evaluations += refined
    if rows.size:
        np.maximum.at(interval_max, rows, found)
        k = int(np.argmax(found))
        if found[k] > best:
            best, best_t = float(found[k]), float(t[rows[k]] + h[rows[k]] * found_u[k])
    residual = float(spline.residual)
    if residual > best:
        best = residual
        best_t = float(t[0])
    return Certificate(best, best_t, interval_max, evaluations)
