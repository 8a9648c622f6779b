"""One Gauss-Seidel sweep of the paper's eq. (14), on Python floats.

The sweep is sequential by nature (``q_i`` uses the updated ``q_{i-1}``), so
it runs as a plain loop over control points; scalar ``math`` on tuples is
about ten times faster here than numpy calls on length-4 arrays. Quaternions
are scalar-last tuples ``(x, y, z, w)``; the functions of
:mod:`quatspline._floatquat`, written out in the loop.
"""

from __future__ import annotations

import math

from quatspline._floatquat import SMALL as _SMALL
from quatspline._floatquat import conj as _conj
from quatspline._floatquat import exp as _exp
from quatspline._floatquat import log as _log
from quatspline._floatquat import mul as _mul


def sweep(q, data, a, b):
    """Update ``q`` (list of n + 2 tuples, ``q[c]`` = ``q_{c-1}``) in place, i = 0..n-1.

    ``q_i* = q_{i-1} (q_{i-1}^-1 Q_i (q_i^-1 q_{i+1})^{-b_i})^{1/a_i}``. The
    quaternion products, logs and exps of :mod:`quatspline._floatquat` are
    written out in the loop (the same operations in the same order: the same
    result, without the function calls).
    """
    sqrt, atan2, cos, sin = math.sqrt, math.atan2, math.cos, math.sin
    px, py, pz, pw = q[0]  # q_{i-1}, the updated one
    for i in range(len(data)):
        c = i + 1
        # step_next = log(conj(q_i) q_{i+1})
        ax, ay, az, aw = q[c]
        bx, by, bz, bw = q[c + 1]
        ax, ay, az = -ax, -ay, -az
        x = aw * bx + ax * bw + ay * bz - az * by
        y = aw * by - ax * bz + ay * bw + az * bx
        z = aw * bz + ax * by - ay * bx + az * bw
        w = aw * bw - ax * bx - ay * by - az * bz
        if w < 0.0:
            x, y, z, w = -x, -y, -z, -w
        s2 = x * x + y * y + z * z
        if s2 < _SMALL * w * w:
            y2 = s2 / (w * w)
            f = (2.0 / w) * (1.0 - y2 / 3.0 + y2 * y2 / 5.0 - y2 * y2 * y2 / 7.0)
        else:
            s = sqrt(s2)
            f = 2.0 * atan2(s, w) / s
        vx, vy, vz = x * f, y * f, z * f
        # e = exp(-b_i step_next)
        scale = -b[i]
        t2 = scale * scale * (vx * vx + vy * vy + vz * vz)
        if t2 < _SMALL:
            ec = 1.0 - t2 / 8.0 + t2 * t2 / 384.0
            k = (0.5 - t2 / 48.0 + t2 * t2 / 3840.0) * scale
        else:
            t = sqrt(t2)
            ec = cos(0.5 * t)
            k = sin(0.5 * t) / t * scale
        ex, ey, ez, ew = vx * k, vy * k, vz * k, ec
        # m = conj(q_{i-1}) Q_i
        ax, ay, az, aw = -px, -py, -pz, pw
        bx, by, bz, bw = data[i]
        mx = aw * bx + ax * bw + ay * bz - az * by
        my = aw * by - ax * bz + ay * bw + az * bx
        mz = aw * bz + ax * by - ay * bx + az * bw
        mw = aw * bw - ax * bx - ay * by - az * bz
        # x = m e
        x = mw * ex + mx * ew + my * ez - mz * ey
        y = mw * ey - mx * ez + my * ew + mz * ex
        z = mw * ez + mx * ey - my * ex + mz * ew
        w = mw * ew - mx * ex - my * ey - mz * ez
        # v = log(x)
        if w < 0.0:
            x, y, z, w = -x, -y, -z, -w
        s2 = x * x + y * y + z * z
        if s2 < _SMALL * w * w:
            y2 = s2 / (w * w)
            f = (2.0 / w) * (1.0 - y2 / 3.0 + y2 * y2 / 5.0 - y2 * y2 * y2 / 7.0)
        else:
            s = sqrt(s2)
            f = 2.0 * atan2(s, w) / s
        vx, vy, vz = x * f, y * f, z * f
        # e = exp(v / a_i)
        scale = 1.0 / a[i]
        t2 = scale * scale * (vx * vx + vy * vy + vz * vz)
        if t2 < _SMALL:
            ec = 1.0 - t2 / 8.0 + t2 * t2 / 384.0
            k = (0.5 - t2 / 48.0 + t2 * t2 / 3840.0) * scale
        else:
            t = sqrt(t2)
            ec = cos(0.5 * t)
            k = sin(0.5 * t) / t * scale
        ex, ey, ez, ew = vx * k, vy * k, vz * k, ec
        # q_i = q_{i-1} e
        new = (
            pw * ex + px * ew + py * ez - pz * ey,
            pw * ey - px * ez + py * ew + pz * ex,
            pw * ez + px * ey - py * ex + pz * ew,
            pw * ew - px * ex - py * ey - pz * ez,
        )
        q[c] = new
        px, py, pz, pw = new


def paper_end_controls(data):
    """End controls of the paper's eq. (17), (19) from data quaternions (n, 4).

    ``q_{-1} = Q_0 (Q_0^-1 Q_1)^-1`` and ``q_n = Q_{n-1} (Q_{n-2}^-1 Q_{n-1})``
    (shortest arcs), as tuples.
    """
    first, second, second_last, last = (tuple(data[k].tolist()) for k in (0, 1, -2, -1))
    q_start = _mul(first, _exp(_log(_mul(_conj(first), second)), -1.0))
    q_end = _mul(last, _exp(_log(_mul(_conj(second_last), last)), 1.0))
    return q_start, q_end
