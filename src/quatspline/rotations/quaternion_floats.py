"""Quaternion functions on Python floats: one quaternion at a time, as tuples.

For the sequential and tiny computations where numpy calls would cost more
than the arithmetic (the fixed-point sweep, the end rows of a Newton step); the
compiled kernels (:mod:`quatspline.fit.compiled_kernels`) compile these same
functions. Quaternions are scalar-last tuples ``(x, y, z, w)``; ``log`` and
``exp`` follow :mod:`quatspline.rotations.quaternion` (shortest arc, series below 1e-6 rad^2).
"""

from __future__ import annotations

import math

__all__ = ["SMALL", "conj", "exp", "log", "mul"]

SMALL = 1e-6  # squared angle (rad^2) below which the series are used


def mul(p, q):
    """Hamilton product ``p q``."""
    px, py, pz, pw = p
    qx, qy, qz, qw = q
    return (
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
        pw * qw - px * qx - py * qy - pz * qz,
    )


def conj(q):
    """Conjugate (the inverse of a unit quaternion)."""
    return (-q[0], -q[1], -q[2], q[3])


def log(q):
    """Rotation vector (rad) of a unit quaternion, on the shortest arc (``q``, ``-q`` alike)."""
    x, y, z, w = q
    if w < 0.0:
        x, y, z, w = -x, -y, -z, -w
    s2 = x * x + y * y + z * z
    if s2 < SMALL * w * w:
        y2 = s2 / (w * w)
        f = (2.0 / w) * (1.0 - y2 / 3.0 + y2 * y2 / 5.0 - y2 * y2 * y2 / 7.0)
    else:
        s = math.sqrt(s2)
        f = 2.0 * math.atan2(s, w) / s
    return (x * f, y * f, z * f)


def exp(v, scale):
    """Unit quaternion of the rotation vector ``scale * v`` (rad)."""
    t2 = scale * scale * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    if t2 < SMALL:
        c = 1.0 - t2 / 8.0 + t2 * t2 / 384.0
        k = (0.5 - t2 / 48.0 + t2 * t2 / 3840.0) * scale
    else:
        t = math.sqrt(t2)
        c = math.cos(0.5 * t)
        k = math.sin(0.5 * t) / t * scale
    return (v[0] * k, v[1] * k, v[2] * k, c)
