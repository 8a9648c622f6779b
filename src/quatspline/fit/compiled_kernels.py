r"""Compiled (numba) solves of the interpolation conditions: Newton and eq. (14).

The same equations, steps and stopping rules as :func:`quatspline.fit.newton.newton`
and :func:`quatspline.fit.fixed_point.fixed_point`, written as loops on floats and
compiled with numba, so a fit at table sizes (n = 33..100) costs microseconds
per Newton step instead of the ~150 numpy calls of the vectorised kernels.
Imported only through :mod:`quatspline.fit.compiled` (numba is optional).

Layout: control points ``q`` (n + 2, 4), array position ``c`` holding
``q_{c-1}``; data ``Q`` (n, 4); all quaternions scalar-last ``(x, y, z, w)``.
Links ``Omega_c = log(q_{c-1}^{-1} q_c)`` (n + 1, 3), rotation vectors in rad;
the perturbation of a control point is on the right, ``q_c <- q_c exp(x_c)``.

Newton (shortest-arc links), per step:

* residual vector ``f``: start condition, ``r_0 .. r_{n-1}``, end condition
  (:mod:`quatspline.fit.end_conditions`);
* interpolation rows without their common left factor ``J_r^-1(r_i)`` (the
  same step, see :meth:`quatspline.fit.interpolation_fast.State.blocks`):
  ``X_0 = R(B)^T (R(A)^T - G_1 R(D_i)^T)``, ``X_2 = G_2``,
  ``X_1 = I - X_0 - X_2`` with ``A = exp(a_i Omega_i)``,
  ``B = exp(b_i Omega_{i+1})``, ``D_i = exp(Omega_i)``,
  ``G_1 = a_i J_r(a_i Omega_i) J_r^-1(Omega_i)``, ``G_2`` likewise;
* end rows: ``J_r^-1(r)`` for ``"paper"``; the complex step through the
  angular-rate recurrence of :mod:`quatspline.basis.segment` for the derivative
  conditions, with the link perturbations of
  :meth:`quatspline.fit.end_conditions.EndRows._stepped_links`;
* one banded LU solve with partial pivoting (LAPACK ``gbtf2``/``gbtrs``,
  written out), bandwidth ``3 max(1, end-row reach) + 2``;
* the step halved until ``|f|`` decreases (up to 30 times).

Status codes returned: :data:`OK` and the failures below; on a failure the
caller reruns the reference (numpy) path, which raises the documented error.
Its length: both compiled solves and the float kernels they share, written to
be read side by side with the numpy path, function by function.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from quatspline.fit import end_conditions
from quatspline.rotations import quaternion_floats

OK, LINK_NEAR_PI, SINGULAR, STAGNATED, MAX_ITER = 0, 1, 2, 3, 4
# Fixed-point failures (besides LINK_NEAR_PI and MAX_ITER, the budget).
STALLED, DIVERGED = 5, 6

_SMALL = quaternion_floats.SMALL  # series thresholds (as the array kernels)
_H = 1e-30  # complex step
KIND_PAPER, KIND_NATURAL, KIND_CLAMPED, KIND_NOT_A_KNOT = 0, 1, 2, 3

_jit = njit(cache=True, nogil=True, error_model="numpy")


# One quaternion at a time (scalar-last tuples): the Python-float functions of
# quatspline.rotations.quaternion_floats, compiled.
_mul = _jit(quaternion_floats.mul)
_conj = _jit(quaternion_floats.conj)
_log = _jit(quaternion_floats.log)
_exp = _jit(quaternion_floats.exp)
_chain_scale = _jit(end_conditions.chain_scale)


@_jit
def _quat(a, i):
    """Row ``i`` of a (m, 4) array as a quaternion tuple."""
    return (a[i, 0], a[i, 1], a[i, 2], a[i, 3])


@_jit
def _vec(a, i):
    """Row ``i`` of a (m, 3) array as a vector tuple."""
    return (a[i, 0], a[i, 1], a[i, 2])


@_jit
def _max_nan(worst, v):
    """``max(worst, v)`` that keeps a NaN (as ``np.max``)."""
    if worst != worst:
        return worst
    if v != v or v > worst:
        return v
    return worst


@_jit
def _state(q, data, a, b, links, res):
    """Links (n + 1, 3) and interpolation residuals ``r_i`` (n, 3) at controls ``q``."""
    m = q.shape[0]
    for c in range(m - 1):
        d = _mul(_conj(_quat(q, c)), _quat(q, c + 1))
        links[c, 0], links[c, 1], links[c, 2] = _log(d)
    worst = 0.0
    for i in range(data.shape[0]):
        p = _mul(_quat(q, i), _exp(_vec(links, i), a[i]))
        p = _mul(p, _exp(_vec(links, i + 1), b[i]))
        res[i, 0], res[i, 1], res[i, 2] = _log(_mul(_conj(_quat(data, i)), p))
        worst = _max_nan(worst, res[i, 0] ** 2 + res[i, 1] ** 2 + res[i, 2] ** 2)
    return math.sqrt(worst)


@_jit
def _links_ok(links, max_angle):
    lim = max_angle * max_angle
    for c in range(links.shape[0]):
        t2 = links[c, 0] ** 2 + links[c, 1] ** 2 + links[c, 2] ** 2
        if not t2 < lim:  # also NaN and inf
            return False
    return True


@_jit
def _scaled(t2, s):
    """``A_s = sin(s theta)/theta``, ``B_s = (1 - cos s theta)/theta^2``, ``C_s`` (theta^-3)."""
    x2 = s * s * t2
    if x2 < _SMALL:
        return (
            s * (1.0 - x2 / 6.0 + x2 * x2 / 120.0),
            s * s * (0.5 - x2 / 24.0 + x2 * x2 / 720.0),
            s * s * s * (1.0 / 6.0 - x2 / 120.0 + x2 * x2 / 5040.0),
        )
    t = math.sqrt(t2)
    st = s * t
    sn = math.sin(st)
    return sn / t, (1.0 - math.cos(st)) / t2, (st - sn) / (t2 * t)


@_jit
def _cj(t2):
    """``K^2`` coefficient of ``J_r^-1``: ``1/theta^2 - (1 + cos)/(2 theta sin)``."""
    if t2 < _SMALL:
        return 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    t = math.sqrt(t2)
    return 1.0 / t2 - (1.0 + math.cos(t)) / (2.0 * t * math.sin(t))


@_jit
def _pmul(t2, x0, x1, x2, y0, y1, y2):
    """Product of ``x0 I + x1 K + x2 K^2`` and ``y(K)`` (``K^3 = -theta^2 K``)."""
    return (
        x0 * y0,
        x0 * y1 + x1 * y0 - t2 * (x1 * y2 + x2 * y1),
        x0 * y2 + x1 * y1 + x2 * y0 - t2 * x2 * y2,
    )


@_jit
def _dense(lx, ly, lz, t2, c0, c1, c2, out):
    """``out`` (3, 3) = ``c0 I + c1 K + c2 K^2``, ``K = [L]x``, ``K^2 = L L^T - theta^2 I``."""
    d = c0 - c2 * t2
    out[0, 0] = d + c2 * lx * lx
    out[1, 1] = d + c2 * ly * ly
    out[2, 2] = d + c2 * lz * lz
    out[0, 1] = c2 * lx * ly - c1 * lz
    out[1, 0] = c2 * lx * ly + c1 * lz
    out[0, 2] = c2 * lx * lz + c1 * ly
    out[2, 0] = c2 * lx * lz - c1 * ly
    out[1, 2] = c2 * ly * lz - c1 * lx
    out[2, 1] = c2 * ly * lz + c1 * lx


@_jit
def _jr_inv(v, out):
    t2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
    _dense(v[0], v[1], v[2], t2, 1.0, 0.5, _cj(t2), out)


@_jit
def _put(ab, kv, row, col, blk):
    """Block ``blk`` (3, 3) at block (``row``, ``col``): ``A(r, c) = ab[kv + r - c, c]``."""
    for k in range(3):
        for c in range(3):
            rr, cc = 3 * row + k, 3 * col + c
            ab[kv + rr - cc, cc] = blk[k, c]


@_jit
def _interpolation_rows(q, links, a, b, ab, kv):
    """Write the blocks of rows ``r_i`` (block row i + 1, columns i, i + 1, i + 2)."""
    rb = np.empty((3, 3))
    p1 = np.empty((3, 3))
    x0 = np.empty((3, 3))
    x2 = np.empty((3, 3))
    x1 = np.empty((3, 3))
    for i in range(a.size):
        l1x, l1y, l1z = links[i, 0], links[i, 1], links[i, 2]
        l2x, l2y, l2z = links[i + 1, 0], links[i + 1, 1], links[i + 1, 2]
        t1 = l1x * l1x + l1y * l1y + l1z * l1z
        t2 = l2x * l2x + l2y * l2y + l2z * l2z
        aa, ba, ca = _scaled(t1, a[i])
        a1, b1, _ = _scaled(t1, 1.0)
        ab_, bb, cb = _scaled(t2, b[i])
        g1 = _pmul(t1, a[i], -ba, ca, 1.0, 0.5, _cj(t1))
        w = _pmul(t1, g1[0], g1[1], g1[2], 1.0, -a1, b1)
        _dense(l1x, l1y, l1z, t1, 1.0 - w[0], -aa - w[1], ba - w[2], p1)
        _dense(l2x, l2y, l2z, t2, 1.0, -ab_, bb, rb)
        g2 = _pmul(t2, b[i], -bb, cb, 1.0, 0.5, _cj(t2))
        _dense(l2x, l2y, l2z, t2, g2[0], g2[1], g2[2], x2)
        for r in range(3):
            for c in range(3):
                x0[r, c] = rb[r, 0] * p1[0, c] + rb[r, 1] * p1[1, c] + rb[r, 2] * p1[2, c]
        for r in range(3):
            for c in range(3):
                x1[r, c] = (1.0 if r == c else 0.0) - x0[r, c] - x2[r, c]
        _put(ab, kv, i + 1, i, x0)
        _put(ab, kv, i + 1, i + 1, x1)
        _put(ab, kv, i + 1, i + 2, x2)


@_jit
def _add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@_jit
def _scale(s, a):
    return (s * a[0], s * a[1], s * a[2])


@_jit
def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@_jit
def _rotate_inv(u, c, v):
    """``R(e)^T v`` for ``e = (-u, c)``: ``v + 2 c t + 2 u x t`` with ``t = u x v``."""
    t = _cross(u, v)
    return _add(v, _scale(2.0, _add(_scale(c, t), _cross(u, t))))


@_jit
def _rate(lk, off, beta, order):
    """Body-frame ``omega^(order - 1)`` (complex 3-tuple) on the links ``lk[off:off + 3]``.

    ``beta`` (4, 3): cumulative basis values and t-derivatives (units of the end
    spacing); the recurrence of :func:`quatspline.basis.segment.evaluate`:
    ``w <- y0 + d``, ``w1 <- y1 + y0 x d + d1``,
    ``w2 <- y2 + 2 y1 x d - (d x y0) x d + y0 x d1 + d2`` with ``y_k = A^T w_k``.
    """
    w = w1 = w2 = (0j, 0j, 0j)
    for m in range(3):
        om = (lk[off + m, 0], lk[off + m, 1], lk[off + m, 2])
        d, d1, d2 = _scale(beta[1, m], om), _scale(beta[2, m], om), _scale(beta[3, m], om)
        if m == 0:  # omega and its derivatives are zero before the first factor
            w, w1, w2 = d, d1, d2
            continue
        # A = exp(beta_0 Omega): complex half-angle terms, branch on the real part.
        x2 = beta[0, m] * beta[0, m] * (om[0] * om[0] + om[1] * om[1] + om[2] * om[2])
        if x2.real < _SMALL:
            c = 1.0 - x2 / 8.0 + x2 * x2 / 384.0
            k = (0.5 - x2 / 48.0 + x2 * x2 / 3840.0) * beta[0, m]
        else:
            x = np.sqrt(x2)
            c = np.cos(0.5 * x)
            k = np.sin(0.5 * x) / x * beta[0, m]
        u = _scale(-k, om)
        y0 = _rotate_inv(u, c, w)
        if order >= 2:
            y1 = _rotate_inv(u, c, w1)
            if order >= 3:
                y2 = _rotate_inv(u, c, w2)
                w2 = _add(
                    _add(y2, _scale(2.0, _cross(y1, d))),
                    _add(_scale(-1.0, _cross(_cross(d, y0), d)), _add(_cross(y0, d1), d2)),
                )
            w1 = _add(_add(y1, _cross(y0, d)), d1)
        w = _add(y0, d)
    if order == 1:
        return w
    if order == 2:
        return w1
    return w2


@_jit
def _end_value(lk, side, kind, beta, offs, npts, order, target_h):
    """Complex end residual (3-tuple) from a window of (complex) links."""
    v0 = _rate(lk, offs[0], beta[0], order)
    if kind == KIND_NATURAL:
        return v0
    if kind == KIND_CLAMPED:
        return v0[0] - target_h[0], v0[1] - target_h[1], v0[2] - target_h[2]
    v1 = _rate(lk, offs[1], beta[1], order)
    if side == 0:
        return v0[0] - v1[0], v0[1] - v1[1], v0[2] - v1[2]
    return v1[0] - v0[0], v1[1] - v0[1], v1[2] - v0[2]


@_jit
def _end_scale(window, beta, offs, npts, order, target_scale):
    """:meth:`quatspline.fit.end_conditions.EndCondition.scale_links` of a real link window."""
    total = target_scale
    for p in range(npts):
        s = np.zeros(3)
        for k in range(order):
            for mm in range(3):
                o = offs[p] + mm
                th = math.sqrt(window[o, 0] ** 2 + window[o, 1] ** 2 + window[o, 2] ** 2)
                s[k] += abs(beta[p, k + 1, mm]) * th
        total += _chain_scale(s, order)
    return total


@_jit
def _derivative_end(
    links, lo, hi, side, kind, beta, offs, npts, order, target_h, deps, ndeps, jac, want_jac
):
    """Residual (3,) of a derivative end condition on links ``lo:hi``; Jacobian into ``jac``.

    ``jac[k, a, d]``: d residual_k / d x_{deps[a], d} (complex step).
    """
    nl = hi - lo
    lk = np.empty((nl, 3), dtype=np.complex128)
    for j in range(nl):
        for k in range(3):
            lk[j, k] = links[lo + j, k]
    v = _end_value(lk, side, kind, beta, offs, npts, order, target_h)
    out = np.empty(3)
    out[0], out[1], out[2] = v[0].real, v[1].real, v[2].real
    if not want_jac:
        return out
    jinv = np.empty((nl, 3, 3))
    for j in range(nl):
        _jr_inv(links[lo + j], jinv[j])
    for ai in range(ndeps):
        p = deps[ai]
        for d in range(3):
            for j in range(nl):
                for k in range(3):
                    lk[j, k] = links[lo + j, k]
            if p >= 1:
                for k in range(3):
                    lk[p - 1, k] += 1j * _H * jinv[p - 1, k, d]
            if p <= nl - 1:
                for k in range(3):
                    lk[p, k] -= 1j * _H * jinv[p, d, k]
            v = _end_value(lk, side, kind, beta, offs, npts, order, target_h)
            for k in range(3):
                jac[k, ai, d] = v[k].imag / _H
    return out


@_jit
def _ends(q, links, ends, f, ab, kv, want_jac):
    """End residuals into ``f[:3]``, ``f[-3:]``; their rows into ``ab``; the end measures.

    ``ends``: the tuple of :func:`quatspline.fit.compiled.newton_arguments`.
    """
    kind, targets, beta, offs, npts, order, target_h, target_scale, deps, ndeps, width = ends
    m = q.shape[0]
    meas = np.empty(2)
    blk = np.empty((3, 3))
    r = np.empty(3)
    jac = np.empty((3, max(ndeps, 1), 3))
    for side in range(2):
        base = 0 if side == 0 else f.size - 3
        row = 0 if side == 0 else m - 1
        if kind == KIND_PAPER:
            r[0], r[1], r[2] = _log(_mul(_conj(_quat(targets, side)), _quat(q, row)))
            meas[side] = math.sqrt(r[0] ** 2 + r[1] ** 2 + r[2] ** 2)
            if want_jac:
                _jr_inv(r, blk)
                _put(ab, kv, row, row, blk)
        else:
            lo = 0 if side == 0 else m - width
            hi = lo + width - 1
            r[:] = _derivative_end(
                links, lo, hi, side, kind, beta[side], offs[side], npts, order,
                target_h[side], deps[side], ndeps, jac, want_jac,
            )  # fmt: skip
            scale = _end_scale(
                links[lo:hi], beta[side], offs[side], npts, order, target_scale[side]
            )
            meas[side] = math.sqrt(r[0] ** 2 + r[1] ** 2 + r[2] ** 2) / max(1.0, scale)
            if want_jac:
                for ai in range(ndeps):
                    blk[:] = jac[:, ai, :]
                    _put(ab, kv, row, lo + deps[side, ai], blk)
        f[base : base + 3] = r
    return meas


@_jit
def _gbsv(ab, kl, ku, rhs, piv):
    """Solve the band system in place (partial pivoting; LAPACK gbtf2 + gbtrs). False: singular.

    ``A(i, j) = ab[kl + ku + i - j, j]``; rows ``0 .. kl - 1`` of ``ab`` are the
    fill-in space and must be zero.
    """
    n = ab.shape[1]
    kv = kl + ku
    ju = 0
    for j in range(n):
        km = min(kl, n - 1 - j)
        p = 0
        best = abs(ab[kv, j])
        for i in range(1, km + 1):
            v = abs(ab[kv + i, j])
            if v > best:
                best, p = v, i
        piv[j] = j + p
        if not best > 0.0:  # zero or NaN pivot
            return False
        ju = max(ju, min(j + ku + p, n - 1))
        if p != 0:
            for c in range(j, ju + 1):
                r1, r2 = kv + j - c, kv + j + p - c
                ab[r1, c], ab[r2, c] = ab[r2, c], ab[r1, c]
        inv = 1.0 / ab[kv, j]
        for i in range(1, km + 1):
            ab[kv + i, j] *= inv
        for c in range(j + 1, ju + 1):
            ajc = ab[kv + j - c, c]
            if ajc != 0.0:
                for i in range(1, km + 1):
                    ab[kv + j + i - c, c] -= ab[kv + i, j] * ajc
    for j in range(n - 1):
        km = min(kl, n - 1 - j)
        p = piv[j]
        if p != j:
            rhs[j], rhs[p] = rhs[p], rhs[j]
        for i in range(1, km + 1):
            rhs[j + i] -= ab[kv + i, j] * rhs[j]
    for c in range(n - 1, -1, -1):
        rhs[c] /= ab[kv, c]
        for i in range(max(0, c - kv), c):
            rhs[i] -= ab[kv + i - c, c] * rhs[c]
    return True


@_jit
def _norm(f):
    s = 0.0
    for v in f:
        s += v * v
    return math.sqrt(s)


@_jit
def _evaluate(q, data, a, b, ends, links, res, f, ab, kv, want_jac):
    """Residual vector ``f`` at ``q`` (and the Jacobian into ``ab``); returns (measure, interp)."""
    interp = _state(q, data, a, b, links, res)
    for i in range(res.shape[0]):
        for k in range(3):
            f[3 + 3 * i + k] = res[i, k]
    meas = _ends(q, links, ends, f, ab, kv, want_jac)
    return _max_nan(_max_nan(interp, meas[0]), meas[1]), interp


@_jit
def newton(q0, data, a, b, ends, band, tol, max_iter, max_link, rounding_floor):
    """Shortest-arc Newton from ``q0``; returns ``(status, q, iterations, history)``.

    ``ends``: the end conditions (:func:`quatspline.fit.compiled.newton_arguments`).

    As :func:`quatspline.fit.newton.newton`: the history holds the convergence
    measure (max of the interpolation angles and the scale-free end residuals)
    after each step, index 0 being ``q0``.
    """
    n = data.shape[0]
    m = n + 2
    q = q0.copy()
    links = np.empty((m - 1, 3))
    res = np.empty((n, 3))
    f = np.empty(3 * m)
    kv = 2 * band
    ab = np.zeros((3 * band + 1, 3 * m))
    piv = np.empty(3 * m, dtype=np.int64)
    history = np.empty(max_iter + 1)
    trial = np.empty_like(q)
    t_links = np.empty_like(links)
    t_res = np.empty_like(res)
    t_f = np.empty_like(f)
    dx = np.empty(3 * m)
    meas, interp = _evaluate(q, data, a, b, ends, links, res, f, ab, kv, False)
    history[0] = meas
    for it in range(1, max_iter + 1):
        if history[it - 1] <= tol:
            return OK, q, it - 1, history[:it]
        ab[:] = 0.0
        _interpolation_rows(q, links, a, b, ab, kv)
        _ends(q, links, ends, f, ab, kv, True)
        for j in range(3 * m):
            dx[j] = -f[j]
        if not _gbsv(ab, band, band, dx, piv):
            return SINGULAR, q, it - 1, history[:it]
        for j in range(3 * m):
            if not math.isfinite(dx[j]):
                return SINGULAR, q, it - 1, history[:it]
        norm0 = _norm(f)
        step = 1.0
        accepted = False
        for _ in range(30):
            for c in range(m):
                e = _exp((dx[3 * c], dx[3 * c + 1], dx[3 * c + 2]), step)
                trial[c, 0], trial[c, 1], trial[c, 2], trial[c, 3] = _mul(_quat(q, c), e)
            t_meas, t_interp = _evaluate(
                trial, data, a, b, ends, t_links, t_res, t_f, ab, kv, False
            )
            if not _links_ok(t_links, max_link):
                return LINK_NEAR_PI, q, it - 1, history[:it]
            if _norm(t_f) < norm0:
                accepted = True
                break
            step *= 0.5
        if not accepted:
            if interp <= tol and history[it - 1] <= rounding_floor * tol:
                return OK, q, it - 1, history[:it]
            return STAGNATED, q, it - 1, history[:it]
        q, trial = trial, q
        links, t_links = t_links, links
        res, t_res = t_res, res
        f, t_f = t_f, f
        meas, interp = t_meas, t_interp
        history[it] = meas
    if history[max_iter] <= tol:
        return OK, q, max_iter, history
    return MAX_ITER, q, max_iter, history


@_jit
def _sweep(q, data, a, b):
    """One Gauss-Seidel sweep of eq. (14), as :func:`quatspline.fit.fixed_point.sweep`."""
    prev = _quat(q, 0)  # q_{i-1}, the updated one
    for i in range(data.shape[0]):
        c = i + 1
        e = _exp(_log(_mul(_conj(_quat(q, c)), _quat(q, c + 1))), -b[i])
        x = _mul(_mul(_conj(prev), _quat(data, i)), e)
        prev = _mul(prev, _exp(_log(x), 1.0 / a[i]))
        q[c, 0], q[c, 1], q[c, 2], q[c, 3] = prev


@_jit
def fixed_point(
    q0,
    data,
    a,
    b,
    tol,
    budget,
    adaptive,
    max_sweeps,
    stall_window,
    diverge_after,
    rate_window,
    max_link,
):
    # ``budget``: sweeps before the adaptive rule (or the hard limit if not
    # ``adaptive``); ``max_sweeps``: the adaptive rule's limit.
    """Eq. (14) sweeps with the rules of :func:`quatspline.fit.fixed_point.fixed_point`.

    Returns ``(status, q, sweeps, history, worst_link)``; ``history[0]`` is the
    residual of ``q0``.
    """
    n = data.shape[0]
    q = q0.copy()
    links = np.empty((n + 1, 3))
    res = np.empty((n, 3))
    cap = max(budget, max_sweeps) + 2
    history = np.empty(cap)
    prefix_min = np.empty(cap)  # min(history[: k + 1])
    history[0] = _state(q, data, a, b, links, res)
    prefix_min[0] = history[0]
    sweep = 0
    while True:
        if history[sweep] <= tol:
            return OK, q, sweep, history[: sweep + 1], 0.0
        if sweep >= budget:
            rho = np.nan
            if sweep > rate_window and history[sweep - rate_window] > 0.0:
                rho = (history[sweep] / history[sweep - rate_window]) ** (1.0 / rate_window)
            if not (adaptive and rho < 1.0 and budget < max_sweeps):
                return MAX_ITER, q, sweep, history[: sweep + 1], 0.0
            need = math.log(tol / history[sweep]) / math.log(rho)
            budget = int(min(max_sweeps, sweep + math.ceil(1.5 * need) + 10))
        sweep += 1
        _sweep(q, data, a, b)
        r = _state(q, data, a, b, links, res)
        history[sweep] = r
        prefix_min[sweep] = min(prefix_min[sweep - 1], r)
        worst = 0.0
        for c in range(n + 1):
            worst = _max_nan(worst, links[c, 0] ** 2 + links[c, 1] ** 2 + links[c, 2] ** 2)
        worst = math.sqrt(worst)
        if not math.isfinite(worst) or worst > max_link:
            return LINK_NEAR_PI, q, sweep, history[: sweep + 1], worst
        if sweep > stall_window:
            recent = history[sweep - stall_window + 1]
            for k in range(sweep - stall_window + 2, sweep + 1):
                recent = min(recent, history[k])
            if recent >= prefix_min[sweep - stall_window]:
                return STALLED, q, sweep, history[: sweep + 1], worst
        grown = sweep >= diverge_after and r > history[0]
        if not math.isfinite(r) or grown or (r > 1e3 * history[0] and r > 1e-3):
            return DIVERGED, q, sweep, history[: sweep + 1], worst
