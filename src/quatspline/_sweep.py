"""One Gauss-Seidel sweep of the paper's eq. (14), on Python floats.

The sweep is sequential by nature (``q_i`` uses the updated ``q_{i-1}``), so
it runs as a plain loop over control points; scalar ``math`` on tuples is
about ten times faster here than numpy calls on length-4 arrays. Quaternions
are scalar-last tuples ``(x, y, z, w)``; ``log``/``exp`` follow
:mod:`quatspline._quat` (shortest arc, series below 1e-6 rad^2).
"""

from __future__ import annotations

import math

_SMALL = 1e-6


def _mul(p, q):
    px, py, pz, pw = p
    qx, qy, qz, qw = q
    return (
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
        pw * qw - px * qx - py * qy - pz * qz,
    )


def _conj(q):
    return (-q[0], -q[1], -q[2], q[3])


def _log(q):
    x, y, z, w = q
    if w < 0.0:
        x, y, z, w = -x, -y, -z, -w
    s2 = x * x + y * y + z * z
    if s2 < _SMALL * w * w:
        y2 = s2 / (w * w)
        f = (2.0 / w) * (1.0 - y2 / 3.0 + y2 * y2 / 5.0 - y2 * y2 * y2 / 7.0)
    else:
        s = math.sqrt(s2)
        f = 2.0 * math.atan2(s, w) / s
    return (x * f, y * f, z * f)


def _exp(v, scale):
    t2 = scale * scale * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    if t2 < _SMALL:
        c = 1.0 - t2 / 8.0 + t2 * t2 / 384.0
        k = (0.5 - t2 / 48.0 + t2 * t2 / 3840.0) * scale
    else:
        t = math.sqrt(t2)
        c = math.cos(0.5 * t)
        k = math.sin(0.5 * t) / t * scale
    return (v[0] * k, v[1] * k, v[2] * k, c)


def sweep(q, data, a, b):
    """Update ``q`` (list of n + 2 tuples, ``q[c]`` = ``q_{c-1}``) in place, i = 0..n-1.

    ``q_i* = q_{i-1} (q_{i-1}^-1 Q_i (q_i^-1 q_{i+1})^{-b_i})^{1/a_i}``. The
    quaternion products, logs and exps of :func:`_mul`, :func:`_log` and
    :func:`_exp` are written out in the loop (the same operations in the same
    order: the same result, without the function calls).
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
