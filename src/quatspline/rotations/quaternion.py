"""Quaternion and SO(3) kernels on raw arrays.

Layout: quaternions are arrays of shape ``(..., 4)`` in scalar-last order
``(x, y, z, w)``, the same as scipy and rerun; rotation vectors are ``(..., 3)``
in rad. ``exp`` maps a rotation vector ``phi`` to the unit quaternion of the
rotation by ``|phi|`` about ``phi / |phi|``; ``log`` is its inverse on the
shortest arc (``w >= 0``), so ``q`` and ``-q`` have the same log.

Every function is written with operations that extend analytically to complex
arguments (no ``abs``, no ``arctan2`` on complex input, series near zero
angle), so derivatives can be taken by the complex step method. Branch choices
(series or closed form, sign flips) look only at real parts.
"""

from __future__ import annotations

import numpy as np

# Below this squared angle (rad^2) the series are used; their truncation error
# is below 1e-17 relative there.
_SMALL_THETA2 = 1e-6


def dot3(a, b):
    """Dot product over the last axis of two (..., 3) arrays (no conjugation)."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]


def cross3(a, b):
    """Cross product over the last axis of two (..., 3) arrays."""
    ax, ay, az = a[..., 0], a[..., 1], a[..., 2]
    bx, by, bz = b[..., 0], b[..., 1], b[..., 2]
    # Written into one buffer: np.stack costs more than the products for small batches.
    x = ay * bz - az * by
    out = np.empty(x.shape + (3,), dtype=x.dtype)
    out[..., 0] = x
    out[..., 1] = az * bx - ax * bz
    out[..., 2] = ax * by - ay * bx
    return out


def continuous_signs(quat_xyzw):
    """Copy of scalar-last quaternions flipped so that ``q_i . q_{i-1} >= 0``.

    The first quaternion keeps its sign; the rotations are unchanged.
    """
    q = np.array(quat_xyzw, dtype=float)
    flips = np.cumsum(np.sum(q[1:] * q[:-1], axis=1) < 0.0) % 2
    q[1:][flips == 1] *= -1.0
    return q


def mul(p, q):
    """Hamilton product ``p q`` of scalar-last quaternions."""
    px, py, pz, pw = p[..., 0], p[..., 1], p[..., 2], p[..., 3]
    qx, qy, qz, qw = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    # Written into one buffer: np.stack costs more than the products for small batches.
    x = pw * qx + px * qw + py * qz - pz * qy
    out = np.empty(x.shape + (4,), dtype=x.dtype)
    out[..., 0] = x
    out[..., 1] = pw * qy - px * qz + py * qw + pz * qx
    out[..., 2] = pw * qz + px * qy - py * qx + pz * qw
    out[..., 3] = pw * qw - px * qx - py * qy - pz * qz
    return out


def conj(q):
    """Conjugate (the inverse of a unit quaternion)."""
    out = np.empty_like(q)
    np.negative(q[..., :3], out=out[..., :3])
    out[..., 3] = q[..., 3]
    return out


def _safe(x2, small):
    """``x2`` where not small, 1 where small: keeps the unused branch finite."""
    return np.where(small, 1.0, x2)


def half_angle_terms(theta2, scale=1.0):
    """``cos(s*theta/2)`` and ``sin(s*theta/2)/theta`` from ``theta2 = theta**2``.

    Entire functions of ``theta2`` (no branch at ``theta = 0``); ``scale`` is the
    exponent ``s``. Returns ``(c, k)`` so that ``exp(s * phi) = (k * phi, c)``
    for a rotation vector ``phi`` with ``phi . phi = theta2``.
    """
    x2 = np.asarray(scale) ** 2 * theta2
    small = np.real(x2) < _SMALL_THETA2
    if x2.ndim and not small.any():  # the closed form everywhere: the same values, faster
        with np.errstate(invalid="ignore", divide="ignore"):
            x = np.sqrt(x2)
            return np.cos(0.5 * x), np.sin(0.5 * x) / x * scale
    with np.errstate(invalid="ignore", divide="ignore"):
        x = np.sqrt(_safe(x2, small))
        c_big = np.cos(0.5 * x)
        k_big = np.sin(0.5 * x) / x
    # Series: cos(x/2) = 1 - x^2/8 + x^4/384; sin(x/2)/x = 1/2 - x^2/48 + x^4/3840.
    c_small = 1.0 - x2 / 8.0 + x2 * x2 / 384.0
    k_small = 0.5 - x2 / 48.0 + x2 * x2 / 3840.0
    c = np.where(small, c_small, c_big)
    k = np.where(small, k_small, k_big) * scale
    return c, k


def exp(phi, scale=1.0):
    """Unit quaternion of the rotation vector ``scale * phi`` (rad)."""
    phi = np.asarray(phi)
    c, k = half_angle_terms(dot3(phi, phi), scale)
    v = phi * k[..., None]
    out = np.empty(v.shape[:-1] + (4,), dtype=np.result_type(v, c))
    out[..., :3] = v
    out[..., 3] = c
    return out


def log(q):
    """Rotation vector (rad) of unit quaternions, on the shortest arc.

    ``q`` and ``-q`` give the same result; the angle is ``2 atan2(|v|, |w|)``.
    """
    q = np.asarray(q)
    sign = np.where(np.real(q[..., 3]) < 0.0, -1.0, 1.0)
    v = q[..., :3] * sign[..., None]
    w = q[..., 3] * sign
    s2 = dot3(v, v)
    small = np.real(s2) < _SMALL_THETA2 * np.real(w * w)
    if s2.ndim and not small.any() and not np.iscomplexobj(q):  # the closed form everywhere
        s = np.sqrt(s2)
        with np.errstate(invalid="ignore", divide="ignore"):
            return v * (2.0 * np.arctan2(s, w) / s)[..., None]
    with np.errstate(invalid="ignore", divide="ignore"):
        s = np.sqrt(_safe(s2, small))
        if np.iscomplexobj(q):
            f_big = 2.0 * np.arctan(s / w) / s
        else:
            f_big = 2.0 * np.arctan2(s, w) / s
        # atan(y)/y = 1 - y^2/3 + y^4/5 - y^6/7 with y = s/w.
        y2 = s2 / (w * w)
        f_small = (2.0 / w) * (1.0 - y2 / 3.0 + y2 * y2 / 5.0 - y2 * y2 * y2 / 7.0)
    f = np.where(small, f_small, f_big)
    return v * f[..., None]


def rotate(q, v):
    """Rotate vectors ``v`` (..., 3) by unit quaternions ``q``: ``R(q) v``."""
    u = q[..., :3]
    t = 2.0 * cross3(u, v)
    return v + q[..., 3:4] * t + cross3(u, t)


def rotate_inv(q, v):
    """Rotate vectors by the inverse of unit quaternions ``q``: ``R(q)^T v``."""
    u = -q[..., :3]
    t = 2.0 * cross3(u, v)
    return v + q[..., 3:4] * t + cross3(u, t)


def as_matrix(q):
    """Rotation matrices (..., 3, 3) of unit quaternions."""
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    m00 = 1 - 2 * (y * y + z * z)
    out = np.empty(m00.shape + (3, 3), dtype=m00.dtype)
    out[..., 0, 0] = m00
    out[..., 0, 1] = 2 * (x * y - z * w)
    out[..., 0, 2] = 2 * (x * z + y * w)
    out[..., 1, 0] = 2 * (x * y + z * w)
    out[..., 1, 1] = 1 - 2 * (x * x + z * z)
    out[..., 1, 2] = 2 * (y * z - x * w)
    out[..., 2, 0] = 2 * (x * z - y * w)
    out[..., 2, 1] = 2 * (y * z + x * w)
    out[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return out


def skew(v):
    """Cross-product matrices ``[v]x`` (..., 3, 3) of vectors (..., 3)."""
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    out = np.zeros(v.shape[:-1] + (3, 3), dtype=v.dtype)
    out[..., 0, 1], out[..., 0, 2] = -z, y
    out[..., 1, 0], out[..., 1, 2] = z, -x
    out[..., 2, 0], out[..., 2, 1] = -y, x
    return out


def right_jacobian(phi):
    """Right Jacobian ``J_r(phi)`` of SO(3): ``exp(phi + d) ~ exp(phi) exp(J_r d)``."""
    t2 = dot3(phi, phi)
    small = t2 < _SMALL_THETA2
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.sqrt(_safe(t2, small))
        a_big = (1.0 - np.cos(t)) / _safe(t2, small)
        b_big = (t - np.sin(t)) / (_safe(t2, small) * t)
    a = np.where(small, 0.5 - t2 / 24.0 + t2 * t2 / 720.0, a_big)
    b = np.where(small, 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0, b_big)
    k = skew(phi)
    return np.eye(3) - a[..., None, None] * k + b[..., None, None] * (k @ k)


def right_jacobian_inv(phi):
    """Inverse right Jacobian: ``log(R exp(d)) ~ log(R) + J_r^{-1}(log R) d``."""
    t2 = dot3(phi, phi)
    small = t2 < _SMALL_THETA2
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.sqrt(_safe(t2, small))
        c_big = 1.0 / _safe(t2, small) - (1.0 + np.cos(t)) / (2.0 * t * np.sin(t))
    c = np.where(small, 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0, c_big)
    k = skew(phi)
    return np.eye(3) + 0.5 * k + c[..., None, None] * (k @ k)
