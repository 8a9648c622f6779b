"""Angle metrics between rotations, accurate down to machine precision.

The angle of a rotation with unit quaternion ``(v, w)`` (vector part ``v``,
scalar part ``w``) is ``2 * atan2(|v|, |w|)``. Unlike ``2 * arccos(|w|)`` or
``arccos`` of a dot product, it keeps full relative precision for angles far
below 1e-8 rad, which is where the interpolation errors of this project live.
All angles are in radians.

The swing of a curve through data rotations (:func:`arc_distance`,
:func:`curve_swing`) says how far it wanders from the data between them: the
largest angle between a point of the curve on an interval and the shortest arc
joining that interval's two data rotations, the arc taken as a set.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = [
    "SWING_SAMPLES",
    "angle_between",
    "arc_distance",
    "arc_distance_point",
    "curve_swing",
    "refine_peaks",
    "refine_swing",
    "rotation_angle",
    "successive_angles",
]

#: Samples per data interval of :func:`curve_swing` (the interval's ends excluded).
SWING_SAMPLES = 16
_SWING_REFINE = 0.8  # sampled peaks at least this fraction of the largest are refined
_SWING_XTOL = 1e-6  # stop when every bracket is below this fraction of its interval
_ZOOM = 8  # points per bracket and round of refine_peaks


def rotation_angle(quat_xyzw: np.ndarray) -> np.ndarray:
    """Rotation angle in [0, pi] of scalar-last quaternions of any norm.

    Parameters
    ----------
    quat_xyzw : array_like, shape (..., 4)
        Quaternions in scalar-last order (x, y, z, w), like scipy.

    Returns
    -------
    ndarray, shape (...)
        ``2 * atan2(|v|, |w|)`` in rad; ``q`` and ``-q`` give the same angle.
    """
    q = np.asarray(quat_xyzw, dtype=float)
    return 2.0 * np.arctan2(np.linalg.norm(q[..., :3], axis=-1), np.abs(q[..., 3]))


def angle_between(a: Rotation, b: Rotation) -> np.ndarray:
    """Angle in rad of the relative rotation ``a^-1 b`` (elementwise or broadcast).

    Parameters
    ----------
    a, b : scipy.spatial.transform.Rotation
        Rotations of equal length, or one of them single.

    Returns
    -------
    ndarray
        Angles in [0, pi]; a 0-d array when both inputs are single rotations.
    """
    return rotation_angle((a.inv() * b).as_quat())


def successive_angles(rotations: Rotation) -> np.ndarray:
    """Angles in rad between neighbouring rotations, ``angle(R_i, R_{i+1})``.

    Parameters
    ----------
    rotations : Rotation
        At least two rotations, in order.

    Returns
    -------
    ndarray, shape (len(rotations) - 1,)
        The angles in [0, pi].
    """
    return angle_between(rotations[:-1], rotations[1:])


def arc_distance(quat_xyzw, start_xyzw, end_xyzw) -> np.ndarray:
    """Angle in rad from rotations to the shortest arc between two rotations, as a set.

    On unit quaternions the arc is the great-circle segment from ``p`` to
    ``±r`` (the sign that makes it the shorter one); the nearest point of a
    query ``q`` is its normalised projection onto the plane of ``p`` and ``r``,
    clamped to the segment (``q`` and ``-q`` alike). The angle is
    ``2 * atan2(|v|, |w|)`` of the relative quaternion to that point.

    Parameters
    ----------
    quat_xyzw : array_like, shape (..., 4)
        Query rotations, unit quaternions, scalar-last.
    start_xyzw, end_xyzw : array_like, shape (..., 4)
        The arc's ends, broadcast against the queries.

    Returns
    -------
    ndarray, shape (...)
        Angles in [0, pi].
    """
    q = np.asarray(quat_xyzw, dtype=float)
    p = np.asarray(start_xyzw, dtype=float)
    r = np.asarray(end_xyzw, dtype=float)
    c = np.sum(p * r, axis=-1, keepdims=True)
    r = np.where(c < 0.0, -r, r)
    c = np.abs(c)
    e2 = r - c * p  # the arc's plane: p and the unit e2 orthogonal to it
    s = np.sqrt(np.sum(e2 * e2, axis=-1, keepdims=True))
    e2 = np.divide(e2, s, out=np.zeros_like(e2), where=s > 0.0)
    theta = np.arctan2(s, c)[..., 0]  # the arc's length on the unit sphere (<= pi/2)
    a = np.sum(q * p, axis=-1)
    b = np.sum(q * e2, axis=-1)
    # |q . x(phi)| = |a cos(phi) + b sin(phi)| is largest at an end, or where
    # phi = atan2(b, a) mod pi lies on the segment [0, theta].
    phi0 = np.mod(np.arctan2(b, a), np.pi)
    ends = np.where(np.abs(a) >= np.abs(a * np.cos(theta) + b * np.sin(theta)), 0.0, theta)
    phi = np.where(phi0 <= theta, phi0, ends)
    x = np.cos(phi)[..., None] * p + np.sin(phi)[..., None] * e2
    rel_w = np.sum(x * q, axis=-1)
    rel_v = x[..., 3:] * q[..., :3] - q[..., 3:] * x[..., :3] - np.cross(x[..., :3], q[..., :3])
    return 2.0 * np.arctan2(np.linalg.norm(rel_v, axis=-1), np.abs(rel_w))


def arc_distance_point(q, p, r) -> float:
    """:func:`arc_distance` of one rotation, on Python floats (sequences of 4, scalar-last).

    The same steps as the array version, for a handful of points where numpy
    calls would cost more than the arithmetic (a fit's swing check).

    Parameters
    ----------
    q : sequence of float
        The rotation, a unit quaternion ``(x, y, z, w)``.
    p, r : sequence of float
        The arc's ends, unit quaternions ``(x, y, z, w)``.

    Returns
    -------
    float
        The angle (rad) from ``q`` to the shortest arc from ``p`` to ``r``.
    """
    c = p[0] * r[0] + p[1] * r[1] + p[2] * r[2] + p[3] * r[3]
    if c < 0.0:
        r, c = [-x for x in r], -c
    e2 = [r[k] - c * p[k] for k in range(4)]
    s = math.sqrt(e2[0] ** 2 + e2[1] ** 2 + e2[2] ** 2 + e2[3] ** 2)
    e2 = [x / s for x in e2] if s > 0.0 else [0.0, 0.0, 0.0, 0.0]
    theta = math.atan2(s, c)
    a = q[0] * p[0] + q[1] * p[1] + q[2] * p[2] + q[3] * p[3]
    b = q[0] * e2[0] + q[1] * e2[1] + q[2] * e2[2] + q[3] * e2[3]
    phi = math.atan2(b, a) % math.pi
    if phi > theta:
        far = abs(a * math.cos(theta) + b * math.sin(theta))
        phi = 0.0 if abs(a) >= far else theta
    cp, sp = math.cos(phi), math.sin(phi)
    x = [cp * p[k] + sp * e2[k] for k in range(4)]
    w = x[0] * q[0] + x[1] * q[1] + x[2] * q[2] + x[3] * q[3]
    vx = x[3] * q[0] - q[3] * x[0] - (x[1] * q[2] - x[2] * q[1])
    vy = x[3] * q[1] - q[3] * x[1] - (x[2] * q[0] - x[0] * q[2])
    vz = x[3] * q[2] - q[3] * x[2] - (x[0] * q[1] - x[1] * q[0])
    return 2.0 * math.atan2(math.sqrt(vx * vx + vy * vy + vz * vz), abs(w))


def curve_swing(times, data_xyzw, curve, samples: int = SWING_SAMPLES) -> tuple[float, int]:
    """Largest :func:`arc_distance` of a curve from its data arcs, and its interval.

    The curve is sampled at ``samples - 1`` evenly spaced interior points of
    every data interval ``[T_i, T_{i+1}]`` (at the data it is 0); every local
    maximum of the samples at least 0.8 of the largest is then refined by
    bounded maximisation on the bracket of its two neighbouring samples
    (:func:`refine_swing`). The result is the distance at a point of the
    curve, so a lower bound of the true maximum; a peak the samples resolve is
    located to 1e-6 / 9 of its interval. The swing often peaks at a kink
    (where the nearest arc point reaches an end of the arc), which it then
    misses by its slope times that. Tested within 0.1 % of a 32 times denser
    sampling on random curves; the samples alone can miss a kink by several %.

    Parameters
    ----------
    times : array_like, shape (n,)
        Data times, increasing.
    data_xyzw : array_like, shape (n, 4)
        Data rotations, unit quaternions, scalar-last.
    curve : callable
        ``curve(t)`` for an array of times, shape (m,), returns unit
        quaternions (m, 4), scalar-last.
    samples : int
        Subintervals per data interval.

    Returns
    -------
    swing : float
        Rad.
    interval : int
        ``i`` of the interval ``[T_i, T_{i+1}]`` where it is largest.
    """
    t = np.asarray(times, dtype=float)
    data = np.asarray(data_xyzw, dtype=float)
    u = np.arange(1, samples) / samples
    tq = (t[:-1, None] + u[None, :] * np.diff(t)[:, None]).ravel()
    q = np.asarray(curve(tq), dtype=float).reshape(t.size - 1, samples - 1, 4)
    dist = arc_distance(q, data[:-1, None, :], data[1:, None, :])
    h = np.diff(t)

    def distance(rows, uu):
        tt = (t[rows, None] + uu * h[rows, None]).ravel()
        qq = np.asarray(curve(tt), dtype=float).reshape(*uu.shape, 4)
        return arc_distance(qq, data[rows, None, :], data[rows + 1, None, :])

    value, row = refine_swing(dist, distance)
    return value, row


def refine_swing(sampled, distance, floor: float = 0.0) -> tuple[float, int]:
    """Largest swing of a curve from its per-interval samples, the peaks refined.

    Every local maximum of ``[0, sampled[i], 0]`` (the swing vanishes at the
    data) whose value is at least 0.8 of the largest sample is refined by
    :func:`refine_peaks` until every bracket is below 1e-6 of its interval (8
    rounds from 16 samples).
    :func:`quatspline.design.certify.certify_max_error` locates a table's error
    the same way, to 1e-3: its errors are smooth humps, a swing's maximum is
    often a kink, whose value converges only linearly with the bracket.

    Parameters
    ----------
    sampled : ndarray, shape (m, s)
        Swing (rad) at the interior points ``u = j / (s + 1)``, ``j = 1..s``, of
        each of ``m`` intervals.
    distance : callable
        ``distance(rows, u) -> (k, z)`` swing (rad) of intervals ``rows`` (k,)
        at interval fractions ``u`` (k, z) in [0, 1].
    floor : float
        Peaks below 0.8 of this (rad) are not refined either: a check whether
        the swing exceeds a limit refines only near or above it.

    Returns
    -------
    swing : float
        Rad.
    interval : int
        Row of ``sampled`` where it is largest.
    """
    top = float(sampled.max()) if sampled.size else 0.0
    best_row = int(np.argmax(sampled.max(axis=1))) if sampled.size else 0
    if not top > 0.0:
        return top, best_row
    low = _SWING_REFINE * max(top, float(floor))
    rows, found, _, _ = refine_peaks(sampled, distance, low, _SWING_XTOL)
    if rows.size == 0:  # all below the floor: the samples' maximum
        return top, best_row
    k = int(np.argmax(found))
    return float(found[k]), int(rows[k])


def refine_peaks(sampled, evaluate, threshold: float, xtol: float):
    """Bounded maximisation of the sampled local maxima of functions that vanish at both ends.

    Each row of ``sampled`` holds a function of ``u`` in [0, 1] at ``u = j / (s + 1)``,
    ``j = 1..s``; it is 0 at ``u = 0`` and 1. Every local maximum of ``[0, row, 0]`` that
    is positive and at least ``threshold`` is refined on the bracket ``[u_{j-1},
    u_{j+1}]`` of its neighbours: 8 evenly spaced points per bracket and round (all
    brackets in one call of ``evaluate``), the bracket shrunk to one spacing either side
    of the best point so far, until every bracket is below ``xtol``. The bracket holds
    the maximum wherever the samples resolve the peak (unimodal between the neighbours
    of its best sample).

    Parameters
    ----------
    sampled : ndarray, shape (m, s)
        The samples.
    evaluate : callable
        ``evaluate(rows, u) -> (k, z)``: the functions of ``rows`` (k,) at ``u`` (k, z).
    threshold : float
        Smallest sampled peak refined.
    xtol : float
        Bracket width (fraction of [0, 1]) at which the refinement stops.

    Returns
    -------
    rows : ndarray of int, shape (p,)
        Row of each refined peak (a row may hold several).
    found, found_u : ndarray, shape (p,)
        The largest value found for each peak and its ``u``.
    evaluations : int
        Points evaluated.
    """
    count = sampled.shape[1]
    padded = np.pad(sampled, ((0, 0), (1, 1)))
    core = padded[:, 1:-1]
    peak = (core >= padded[:, :-2]) & (core >= padded[:, 2:]) & (core >= threshold)
    rows, cols = np.nonzero(peak & (core > 0.0))
    ue = np.arange(count + 2) / (count + 1)
    lo, hi = ue[cols], ue[cols + 2]
    found, found_u = core[rows, cols], ue[cols + 1]
    zoom = np.arange(1, _ZOOM + 1) / (_ZOOM + 1)
    evaluations = 0
    while rows.size and float(np.max(hi - lo)) > xtol:
        uu = lo[:, None] + (hi - lo)[:, None] * zoom[None, :]
        e = np.asarray(evaluate(rows, uu), dtype=float).reshape(uu.shape)
        evaluations += e.size
        j = np.argmax(e, axis=1)
        k = np.arange(j.size)
        better = e[k, j] > found
        found = np.where(better, e[k, j], found)
        found_u = np.where(better, uu[k, j], found_u)
        step = (hi - lo) / (_ZOOM + 1)  # new bracket: one zoom spacing either side
        lo, hi = np.maximum(found_u - step, lo), np.minimum(found_u + step, hi)
    return rows, found, found_u, evaluations
