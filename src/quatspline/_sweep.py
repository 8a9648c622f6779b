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

    ``q_i* = q_{i-1} (q_{i-1}^-1 Q_i (q_i^-1 q_{i+1})^{-b_i})^{1/a_i}``.
    """
    for i in range(len(data)):
        c = i + 1
        step_next = _log(_mul(_conj(q[c]), q[c + 1]))
        x = _mul(_mul(_conj(q[c - 1]), data[i]), _exp(step_next, -b[i]))
        q[c] = _mul(q[c - 1], _exp(_log(x), 1.0 / a[i]))


def paper_end_controls(data):
    """End controls of the paper's eq. (17), (19) from data quaternions (n, 4).

    ``q_{-1} = Q_0 (Q_0^-1 Q_1)^-1`` and ``q_n = Q_{n-1} (Q_{n-2}^-1 Q_{n-1})``
    (shortest arcs), as tuples.
    """
    first, second, second_last, last = (tuple(data[k].tolist()) for k in (0, 1, -2, -1))
    q_start = _mul(first, _exp(_log(_mul(_conj(first), second)), -1.0))
    q_end = _mul(last, _exp(_log(_mul(_conj(second_last), last)), 1.0))
    return q_start, q_end
