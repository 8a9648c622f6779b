r"""Second-order jets in two variables: exact first and second partial derivatives.

A jet of a quantity ``f(t, r)`` is the array ``[f, f_t, f_r, f_tt, f_tr, f_rr]``
along a leading axis of length 6 (length 1: the values alone, the same code),
carried through products and functions by the chain rule, so a formula
evaluated on jets gives its partial derivatives to rounding (no differences).
Here the quantities are scalars (``(6, N)``), rotation vectors
(``(6, N, 3)``) and scalar-last quaternions (``(6, N, 4)``).

* products (:func:`mul`, :func:`quat_mul`) by Leibniz's rule;
* a function ``phi(f)`` of a scalar jet from ``phi, phi', phi''`` at ``f``
  (:func:`compose`);
* ``exp`` of a rotation vector (:func:`quat_exp`) through
  ``S(x) = sin(sqrt(x)/2)/sqrt(x)`` and ``C(x) = cos(sqrt(x)/2)`` of
  ``x = |u|^2``, both entire in ``x`` and summed as power series (exact to
  rounding for ``|u| <= 2 pi``, no branch at ``u = 0``);
* ``log`` of a unit quaternion with ``w > 0`` (:func:`quat_log`) as
  ``v G(|v|^2)``, ``G(y) = 2 asin(sqrt(y))/sqrt(y)``, a power series for
  ``y <= 1/4`` and the closed form above.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["compose", "constant", "mul", "quat_conj", "quat_exp", "quat_log", "quat_mul"]

T, R, TT, TR, RR = 1, 2, 3, 4, 5
_TERMS = 28  # power-series terms: |u| <= 2 pi, x <= 40, last term < 1e-20 of the sum
_S = np.array([(-1) ** k / (2 ** (2 * k + 1) * math.factorial(2 * k + 1)) for k in range(_TERMS)])
_C = np.array([(-1) ** k / (2 ** (2 * k) * math.factorial(2 * k)) for k in range(_TERMS)])
_X_MAX = 4.0 * math.pi**2
# asin(z)/z = sum (2k)! / (4^k k!^2 (2k + 1)) z^(2k); times 2, in y = z^2.
_G = np.array(
    [2.0 * math.comb(2 * k, k) / (4**k * (2 * k + 1)) for k in range(40)]
)
_Y_SERIES = 0.25


def constant(value, size: int = 6):
    """Jet of a quantity that depends on neither variable (``size`` 1: values only)."""
    value = np.asarray(value, dtype=float)
    out = np.zeros((size, *value.shape))
    out[0] = value
    return out


def mul(a, b):
    """Product of jets (broadcast over the trailing axes), Leibniz's rule.

    Jets of length 1 (values only, no derivatives) multiply as values.
    """
    if a.shape[0] == 1:
        return a * b
    return np.stack(
        [
            a[0] * b[0],
            a[T] * b[0] + a[0] * b[T],
            a[R] * b[0] + a[0] * b[R],
            a[TT] * b[0] + 2.0 * a[T] * b[T] + a[0] * b[TT],
            a[TR] * b[0] + a[T] * b[R] + a[R] * b[T] + a[0] * b[TR],
            a[RR] * b[0] + 2.0 * a[R] * b[R] + a[0] * b[RR],
        ]
    )


def compose(f, phi0, phi1, phi2):
    """Jet of ``phi(f)`` from ``phi``, ``phi'`` and ``phi''`` at ``f[0]``."""
    if f.shape[0] == 1:
        return phi0[None]
    return np.stack(
        [
            phi0,
            phi1 * f[T],
            phi1 * f[R],
            phi2 * f[T] * f[T] + phi1 * f[TT],
            phi2 * f[T] * f[R] + phi1 * f[TR],
            phi2 * f[R] * f[R] + phi1 * f[RR],
        ]
    )


def _series(coeffs, x):
    """Power series and its first two derivatives at ``x`` (Horner)."""
    v = d1 = d2 = np.zeros_like(x)
    for k in range(coeffs.size - 1, -1, -1):
        d2 = d2 * x + 2.0 * d1
        d1 = d1 * x + v
        v = v * x + coeffs[k]
    return v, d1, d2


def _dot(a, b):
    """Jet of the dot product of two vector jets (..., 3)."""
    return sum(mul(a[..., k], b[..., k]) for k in range(a.shape[-1]))


def quat_mul(p, q):
    """Hamilton product of quaternion jets, scalar-last ``(x, y, z, w)``."""
    px, py, pz, pw = (p[..., k] for k in range(4))
    qx, qy, qz, qw = (q[..., k] for k in range(4))
    x = mul(pw, qx) + mul(px, qw) + mul(py, qz) - mul(pz, qy)
    y = mul(pw, qy) - mul(px, qz) + mul(py, qw) + mul(pz, qx)
    z = mul(pw, qz) + mul(px, qy) - mul(py, qx) + mul(pz, qw)
    w = mul(pw, qw) - mul(px, qx) - mul(py, qy) - mul(pz, qz)
    return np.stack([x, y, z, w], axis=-1)


def quat_conj(q):
    """Conjugate of a quaternion jet."""
    out = -q
    out[..., 3] = q[..., 3]
    return out


def quat_exp(u):
    """Unit-quaternion jet of the rotation-vector jet ``u`` (rad): ``(u S(x), C(x))``."""
    x = _dot(u, u)
    if np.any(x[0] > _X_MAX):
        raise ValueError("rotation vector beyond 2 pi in a jet exp (not a tame curve)")
    s = compose(x, *_series(_S, x[0]))
    c = compose(x, *_series(_C, x[0]))
    return np.concatenate([mul(u, s[..., None]), c[..., None]], axis=-1)


def _g_closed(y):
    z = np.sqrt(y)
    one = 1.0 - y
    m = z / np.sqrt(one) - np.arcsin(z)
    g = 2.0 * np.arcsin(z) / z
    g1 = m / (z * y)
    g2 = 1.0 / (2.0 * y * one**1.5) - 1.5 * m / (y * y * z)
    return g, g1, g2


def quat_log(q):
    """Rotation-vector jet (rad) of a unit-quaternion jet with ``w > 0`` (angle below pi)."""
    v = q[..., :3]
    y = _dot(v, v)
    y0 = y[0]
    if np.any(q[0][..., 3] <= 0.0):
        raise ValueError("quaternion with w <= 0 in a jet log (an angle of pi or more)")
    small = y0 <= _Y_SERIES
    g = np.empty((3, *y0.shape))
    g[:, small] = np.stack(_series(_G, y0[small]))
    if np.any(~small):
        g[:, ~small] = np.stack(_g_closed(y0[~small]))
    return mul(v, compose(y, *g)[..., None])
