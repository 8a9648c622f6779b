r"""Compiled (numba) damped Newton of the lifted free-link system.

The same equations, step and stopping rules as
:func:`quatspline.fit.free_links._newton` (read them there), written as loops
on floats: the residual, the block-banded Jacobian and one banded LU solve per
step. The continuation, the homotopy in the end conditions and the multistart
of :mod:`quatspline.fit.free_links` stay in Python and call this Newton for
each corrector, so a refusal (hundreds of correctors) costs milliseconds per
stage instead of seconds. Imported only through :mod:`quatspline.fit.compiled`.

Layout as :class:`quatspline.fit.free_links._System`: unknowns ``x_{-1}``,
then ``(w_c, x_c)`` for ``c = 0..n`` (size ``6 n + 9``); rows: start (3),
``e_c`` at ``3 + 6 c``, ``r_i`` at ``6 + 6 i``, end at ``6 n + 6``. Controls
``q`` (n + 2, 4) scalar-last, array row ``c`` holding ``q_{c-1}``; links ``w``
(n + 1, 3) in rad. An end condition is the tuple of
:func:`quatspline.fit.compiled.newton_arguments`; a blend
(:class:`quatspline.fit.free_links.Blend`) is two such tuples and ``mu``.
"""

from __future__ import annotations

import math

import numpy as np

from quatspline.fit.compiled_kernels import (
    _H,
    KIND_PAPER,
    _conj,
    _dense,
    _end_scale,
    _end_value,
    _exp,
    _gbsv,
    _jit,
    _log,
    _max_nan,
    _mul,
    _quat,
    _scaled,
    _vec,
)

# Statuses; the Python side turns each into the numpy path's reason.
OK, NOT_FINITE, SINGULAR, STEP_NOT_FINITE, NO_DECREASE, MAX_ITER = 0, 1, 2, 3, 4, 5
_ARMIJO = 1e-4
_MAX_HALVINGS = 20


@_jit
def _rot_t(q, out):
    """``R(q)^T`` (3, 3) of a unit quaternion tuple."""
    x, y, z, w = q
    out[0, 0] = 1 - 2 * (y * y + z * z)
    out[1, 0] = 2 * (x * y - z * w)
    out[2, 0] = 2 * (x * z + y * w)
    out[0, 1] = 2 * (x * y + z * w)
    out[1, 1] = 1 - 2 * (x * x + z * z)
    out[2, 1] = 2 * (y * z - x * w)
    out[0, 2] = 2 * (x * z - y * w)
    out[1, 2] = 2 * (y * z + x * w)
    out[2, 2] = 1 - 2 * (x * x + y * y)


@_jit
def _jr(v, s, out):
    """Right Jacobian ``J_r(s v)`` (3, 3)."""
    ux, uy, uz = s * v[0], s * v[1], s * v[2]
    t2 = ux * ux + uy * uy + uz * uz
    _, bb, cc = _scaled(t2, 1.0)
    _dense(ux, uy, uz, t2, 1.0, -bb, cc, out)


@_jit
def _row(r, start_at, end_at, size):
    """Position of row ``r`` of :class:`~quatspline.fit.free_links._System` in the band.

    The start condition's rows (0..2) move to ``start_at`` and the end
    condition's (the last three) to ``end_at``, beside the links they
    constrain; the rows between shift by three. The same equations in another
    order: a bandwidth of ``3 k + 2`` instead of ``6 k - 1`` for ``k`` links.
    """
    if r < 3:
        return start_at + r
    if r < start_at + 3:
        return r - 3
    if r >= size - 3:
        return end_at + r - (size - 3)
    if r >= end_at:
        return r + 3
    return r


@_jit
def _put(ab, kv, row, col, blk, scale):
    """``scale * blk`` (3, 3) at scalar (``row``, ``col``): ``A(r, c) = ab[kv + r - c, c]``."""
    for k in range(3):
        for c in range(3):
            ab[kv + row + k - col - c, col + c] = scale * blk[k, c]


@_jit
def _window(side, width, nlinks):
    """First link and count of an end condition's window."""
    k = width - 1
    return (0, k) if side == 0 else (nlinks - k, k)


@_jit
def _end_part(lk, side, ends):
    """Complex residual (3-tuple) of one derivative condition on its window ``lk``."""
    kind, _, beta, offs, npts, order, target_h, _, _, _, _ = ends
    return _end_value(lk, side, kind, beta[side], offs[side], npts, order, target_h[side])


@_jit
def _blend_value(side, first, second, mu, k, lk):
    """Blended residual (complex 3-tuple) from ``lk``: the window ``w[lo:lo + k]`` (perturbed)."""
    k1 = first[10] - 1
    o1 = 0 if side == 0 else k - k1
    v = _end_part(lk[o1 : o1 + k1], side, first)
    if mu == 0.0:
        return v
    k2 = second[10] - 1
    o2 = 0 if side == 0 else k - k2
    u = _end_part(lk[o2 : o2 + k2], side, second)
    c = 1.0 - mu
    return (c * v[0] + mu * u[0], c * v[1] + mu * u[1], c * v[2] + mu * u[2])


@_jit
def _scale_of(w, side, cond, lo, k):
    """:meth:`~quatspline.fit.end_conditions.EndCondition.scale_links` of one condition."""
    kc = cond[10] - 1
    o = lo if side == 0 else lo + k - kc
    return _end_scale(w[o : o + kc], cond[2][side], cond[3][side], cond[4], cond[5], cond[7][side])


@_jit
def _blend_scale(w, side, first, second, mu, lo, k):
    total = (1.0 - mu) * _scale_of(w, side, first, lo, k)
    if mu != 0.0:
        total += mu * _scale_of(w, side, second, lo, k)
    return total


@_jit
def _derivative_end(w, side, first, second, mu, f, ab, kv, row, want_jac):
    """A derivative end condition's residual into ``f[row:row + 3]`` (and its Jacobian rows).

    The Jacobian by the complex step in each link of the window; pass ``-1``
    is the residual itself. Returns the scale-free measure.
    """
    width = max(first[10], second[10]) if mu != 0.0 else first[10]
    lo, k = _window(side, width, w.shape[0])
    lk = np.empty((k, 3), dtype=np.complex128)
    for j in range(k):
        for d in range(3):
            lk[j, d] = w[lo + j, d]
    meas = 0.0
    for p in range(-1, 3 * k if want_jac else 0):
        if p >= 0:
            lk[p // 3, p % 3] += 1j * _H
        v = _blend_value(side, first, second, mu, k, lk)
        if p < 0:
            f[row], f[row + 1], f[row + 2] = v[0].real, v[1].real, v[2].real
            scale = max(1.0, _blend_scale(w, side, first, second, mu, lo, k))
            norm = math.sqrt(v[0].real ** 2 + v[1].real ** 2 + v[2].real ** 2)
            meas = norm / scale
            continue
        lk[p // 3, p % 3] = w[lo + p // 3, p % 3]
        col = 3 + 6 * lo + 6 * (p // 3) + p % 3
        for kk in range(3):
            ab[kv + row + kk - col, col] = v[kk].imag / _H
    return meas


@_jit
def _evaluate(q, w, data, a, b, first, second, mu, f, ab, kv, rows, want_jac):
    """Residual vector ``f`` (and the Jacobian into ``ab``), rows placed by :func:`_row`.

    Returns the convergence measure and the largest interpolation angle (rad).
    """
    n = data.shape[0]
    size = f.size
    start_at, end_at = rows
    worst = 0.0
    blk = np.empty((3, 3))
    tmp = np.empty((3, 3))
    jr = np.empty((3, 3))
    eye = np.eye(3)
    interp = 0.0
    for c in range(n + 1):
        d = _mul(_conj(_quat(q, c)), _quat(q, c + 1))
        m = _mul(_exp(_vec(w, c), -1.0), d)
        e = _log(m)
        row = _row(3 + 6 * c, start_at, end_at, size)
        f[row], f[row + 1], f[row + 2] = e
        worst = _max_nan(worst, e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
        if want_jac:
            _rot_t(d, blk)
            _put(ab, kv, row, 6 * c, blk, -1.0)  # x_{c-1}
            _put(ab, kv, row, 6 + 6 * c, eye, 1.0)  # x_c
            _rot_t(m, tmp)
            _jr(_vec(w, c), 1.0, jr)
            blk[:] = tmp @ jr
            _put(ab, kv, row, 3 + 6 * c, blk, -1.0)  # w_c
    for i in range(n):
        ea = _exp(_vec(w, i), a[i])
        eb = _exp(_vec(w, i + 1), b[i])
        p = _mul(_mul(_quat(q, i), ea), eb)
        r = _log(_mul(_conj(_quat(data, i)), p))
        row = _row(6 + 6 * i, start_at, end_at, size)
        f[row], f[row + 1], f[row + 2] = r
        interp = _max_nan(interp, r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
        if want_jac:
            _rot_t(_mul(ea, eb), blk)
            _put(ab, kv, row, 6 * i, blk, 1.0)  # x_{i-1}
            _rot_t(eb, tmp)
            _jr(_vec(w, i), a[i], jr)
            blk[:] = tmp @ jr
            _put(ab, kv, row, 3 + 6 * i, blk, a[i])  # w_i
            _jr(_vec(w, i + 1), b[i], jr)
            _put(ab, kv, row, 9 + 6 * i, jr, b[i])  # w_{i+1}
    interp = math.sqrt(interp)
    meas = _max_nan(math.sqrt(worst), interp)
    for side in range(2):
        row = _row(0 if side == 0 else size - 3, start_at, end_at, size)
        if first[0] == KIND_PAPER:
            qc = 0 if side == 0 else n + 1
            r = _log(_mul(_conj(_quat(first[1], side)), _quat(q, qc)))
            f[row], f[row + 1], f[row + 2] = r
            meas = _max_nan(meas, math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]))
            if want_jac:
                _put(ab, kv, row, 6 * qc, eye, 1.0)
            continue
        meas = _max_nan(meas, _derivative_end(w, side, first, second, mu, f, ab, kv, row, want_jac))
    return meas, interp


@_jit
def _finite(f):
    for v in f:
        if not math.isfinite(v):
            return False
    return True


@_jit
def _dot(f):
    s = 0.0
    for v in f:
        s += v * v
    return s


@_jit
def _link_peak(w):
    worst = 0.0
    for c in range(w.shape[0]):
        worst = max(worst, w[c, 0] ** 2 + w[c, 1] ** 2 + w[c, 2] ** 2)
    return math.sqrt(worst)


@_jit
def newton(q0, w0, data, a, b, first, second, mu, layout, tol, max_iter, peak, rounding_floor):
    """Damped Newton from ``(q0, w0)``: ``(status, q, w, history, peak)``.

    ``layout``: (lower, upper) bandwidth of the Jacobian and the rows of the
    start and end conditions (:func:`_row`). ``history`` holds the
    measure at the start and after each accepted step; ``peak`` is the running
    maximum of ``|w_c|`` over the accepted iterates. Where no step decreases
    the residual, the iterate is accepted if it interpolates to ``tol`` and
    every equation holds to ``rounding_floor * tol``.
    """
    n = data.shape[0]
    size = 6 * n + 9
    kl, ku, start_at, end_at = layout
    rows = (start_at, end_at)
    kv = kl + ku
    q, w = q0.copy(), w0.copy()
    f = np.empty(size)
    ft = np.empty(size)
    ab = np.zeros((2 * kl + ku + 1, size))
    piv = np.empty(size, dtype=np.int64)
    dz = np.empty(size)
    history = np.empty(max_iter + 1)
    qt, wt = np.empty_like(q), np.empty_like(w)
    meas, interp = _evaluate(q, w, data, a, b, first, second, mu, f, ab, kv, rows, False)
    history[0] = meas
    count = 1
    for _ in range(max_iter):
        if meas <= tol:
            return OK, q, w, history[:count], peak
        if not _finite(f):
            return NOT_FINITE, q, w, history[:count], peak
        ab[:] = 0.0
        _evaluate(q, w, data, a, b, first, second, mu, f, ab, kv, rows, True)
        for j in range(size):
            dz[j] = -f[j]
        if not _gbsv(ab, kl, ku, dz, piv):
            return SINGULAR, q, w, history[:count], peak
        if not _finite(dz):
            return STEP_NOT_FINITE, q, w, history[:count], peak
        f2 = _dot(f)
        alpha = 1.0
        accepted = False
        for _ in range(_MAX_HALVINGS):
            for c in range(n + 2):
                j = 6 * c  # x_{c-1}
                e = _exp((dz[j], dz[j + 1], dz[j + 2]), alpha)
                qt[c, 0], qt[c, 1], qt[c, 2], qt[c, 3] = _mul(_quat(q, c), e)
            for c in range(n + 1):
                for d in range(3):
                    wt[c, d] = w[c, d] + alpha * dz[3 + 6 * c + d]
            mt, it = _evaluate(qt, wt, data, a, b, first, second, mu, ft, ab, kv, rows, False)
            if _finite(ft) and _dot(ft) <= (1.0 - 2.0 * _ARMIJO * alpha) * f2:
                accepted = True
                break
            alpha *= 0.5
        if not accepted:
            if interp <= tol and meas <= rounding_floor * tol:
                return OK, q, w, history[:count], peak
            return NO_DECREASE, q, w, history[:count], peak
        for c in range(n + 2):
            s = math.sqrt(qt[c, 0] ** 2 + qt[c, 1] ** 2 + qt[c, 2] ** 2 + qt[c, 3] ** 2)
            for d in range(4):
                q[c, d] = qt[c, d] / s
        w[:] = wt
        f, ft = ft, f
        peak = max(peak, _link_peak(w))
        meas, interp = mt, it  # from the trial's residuals, as the numpy path
        history[count] = meas
        count += 1
    status = OK if meas <= tol else MAX_ITER
    return status, q, w, history[:count], peak
