r"""The paper's iterative refinement, eq. (14): the sweep and the iteration around it.

``q_i* = q_{i-1} (q_{i-1}^-1 Q_i (q_i^-1 q_{i+1})^{-b_i})^{1/a_i}``, swept in
order ``i = 0..n-1`` (Gauss-Seidel, reusing the updated ``q_{i-1}``) from
``q_i = Q_i``, with the paper's end controls (17) and (19) held fixed
(:func:`quatspline.fit.end_conditions.paper_end_controls`). The sweep is
sequential by nature, so it runs as a plain loop over control points on
Python floats: scalar ``math`` on tuples is about ten times faster here than
numpy calls on length-4 arrays. Quaternions are scalar-last ``(x, y, z, w)``.
:func:`fixed_point_compiled` runs the same sweeps and stopping rules as a
compiled loop (:mod:`quatspline.fit.compiled_kernels`).
"""

from __future__ import annotations

import math

import numpy as np

from quatspline.errors import ConvergenceError
from quatspline.fit import compiled, interpolation_fast
from quatspline.fit.interpolation import MAX_LINK_ANGLE, interpolation_residual
from quatspline.fit.result import SolveResult
from quatspline.rotations.quaternion_floats import SMALL as _SMALL

__all__ = [
    "FIXED_POINT_MAX_SWEEPS",
    "FIXED_POINT_SWEEPS",
    "contraction",
    "fixed_point",
    "fixed_point_compiled",
    "sweep",
]

_STALL_WINDOW = 100  # fixed-point sweeps without 10% progress before giving up
_DIVERGE_AFTER = 10  # sweeps after which a residual above the initial one is divergence


def _check_links(link_t2, iterations, history):
    # link_t2: squared link angles (rad^2).
    worst = float(np.sqrt(np.max(link_t2))) if link_t2.size else 0.0
    if not np.isfinite(worst) or worst > MAX_LINK_ANGLE:
        raise _links_error(worst, iterations, history)


def _links_error(worst, iterations, history):
    return ConvergenceError(
        f"diverged: a step between neighbouring control points reached {worst:.6g} rad "
        "(the shortest arc is undefined near pi); the data are too coarse for this curve",
        iterations=iterations,
        residual=history[-1] if history else None,
        history=history,
    )


def _max_angle(residual):
    return float(np.max(np.sqrt(np.sum(residual**2, axis=-1))))


#: Fixed-point sweeps before the budget is set from the measured contraction.
FIXED_POINT_SWEEPS = 1000
#: Hard limit of an adaptive fixed-point budget.
FIXED_POINT_MAX_SWEEPS = 200_000
_RATE_WINDOW = 50  # sweeps over which the contraction per sweep is measured


def contraction(history, window=_RATE_WINDOW):
    """Measured contraction per sweep over the last ``window`` sweeps (NaN if too short)."""
    if len(history) <= window or not history[-1 - window] > 0:
        return float("nan")
    return float((history[-1] / history[-1 - window]) ** (1.0 / window))


def fixed_point(data, a, b, start, end, tol, max_iter=None):
    """Paper eq. (14) with the paper's end conditions (17) and (19).

    ``q_i* = q_{i-1} (q_{i-1}^-1 Q_i (q_i^-1 q_{i+1})^{-b_i})^{1/a_i}``, swept in
    order ``i = 0..n-1`` and reusing the updated ``q_{i-1}``. ``start`` and
    ``end`` are the fixed end controls ``q_{-1}`` and ``q_n``. Iterations count
    sweeps; the history holds the max residual angle after each sweep
    (index 0: the initial guess ``q_i = Q_i``).

    ``max_iter`` None: an adaptive budget. After :data:`FIXED_POINT_SWEEPS`
    sweeps the contraction per sweep ``rho`` is measured over the last 50; if
    ``rho < 1`` the budget grows to 1.5 times the sweeps ``log(tol / r) /
    log(rho)`` still needed (at most :data:`FIXED_POINT_MAX_SWEEPS`), so the
    iteration converges wherever it contracts at all. An integer is a hard
    limit.
    """
    adaptive = max_iter is None
    budget = FIXED_POINT_SWEEPS if adaptive else max_iter
    q = np.concatenate([start[None], data, end[None]])
    fit = interpolation_fast.Interpolation(data, a, b)
    history = [_max_angle(interpolation_residual(q, data, a, b))]
    q_list = [tuple(r) for r in q.tolist()]
    data_list = [tuple(r) for r in data.tolist()]
    a_list, b_list = a.tolist(), b.tolist()
    sweeps = 0
    while True:
        if history[-1] <= tol:
            return SolveResult(q, sweeps, history)
        if sweeps >= budget:
            rho = contraction(history)
            if not (adaptive and rho < 1.0 and budget < FIXED_POINT_MAX_SWEEPS):
                break
            need = np.log(tol / history[-1]) / np.log(rho)
            budget = int(min(FIXED_POINT_MAX_SWEEPS, sweeps + np.ceil(1.5 * need) + 10))
        sweeps += 1
        sweep(q_list, data_list, a_list, b_list)
        q = np.array(q_list)
        # Links and residuals by the column-wise kernels (as Newton's).
        state = fit.state(q.T)
        rx, ry, rz = state.residual
        res = float(np.sqrt(np.max(rx * rx + ry * ry + rz * rz)))
        history.append(res)
        _check_links(state.link_t2, sweeps, history)
        # No new minimum in a whole window: the iteration does not contract.
        recent, before = history[-_STALL_WINDOW:], history[:-_STALL_WINDOW]
        if sweeps > _STALL_WINDOW and min(recent) >= min(before):
            raise _fixed_point_error("stalled", sweeps, history, tol)
        # A converging sweep (even at contraction 0.99) is below the initial guess's
        # residual after _DIVERGE_AFTER sweeps; one that is not has left it for good.
        grown = sweeps >= _DIVERGE_AFTER and res > history[0]
        if not np.isfinite(res) or grown or (res > 1e3 * history[0] and res > 1e-3):
            raise _fixed_point_error("diverged", sweeps, history, tol)
    raise _fixed_point_error("budget", sweeps, history, tol)


def fixed_point_compiled(data, a, b, start, end, tol, max_iter=None):
    """:func:`fixed_point` as the compiled loop; None where numba is off.

    The same sweeps, budget and stopping rules
    (:mod:`quatspline.fit.compiled_kernels`); a failure raises the same
    :class:`~quatspline.ConvergenceError` as the numpy path, from the
    compiled history.
    """
    kernels = compiled.kernels()
    if kernels is None:
        return None
    adaptive = max_iter is None
    budget = FIXED_POINT_SWEEPS if adaptive else max_iter
    q = np.concatenate([start[None], data, end[None]])
    status, q, sweep, hist, worst = kernels.fixed_point(
        q, np.ascontiguousarray(data), a, b, float(tol), int(budget), adaptive,
        FIXED_POINT_MAX_SWEEPS, _STALL_WINDOW, _DIVERGE_AFTER, _RATE_WINDOW, MAX_LINK_ANGLE,
    )  # fmt: skip
    history = hist.tolist()
    if status == kernels.OK:
        return SolveResult(q, sweep, history)
    reason = {
        kernels.LINK_NEAR_PI: "links",
        kernels.STALLED: "stalled",
        kernels.DIVERGED: "diverged",
    }.get(status, "budget")
    raise _fixed_point_error(reason, sweep, history, tol, worst)


def _fixed_point_error(reason, sweep, history, tol, worst=None):
    """The :class:`ConvergenceError` of a failed fixed point (both paths)."""
    res = history[-1]
    if reason == "links":
        return _links_error(worst, sweep, history)
    if reason == "stalled":
        msg = (
            f"fixed-point iteration (eq. 14) stalled: no progress in {_STALL_WINDOW} "
            f"sweeps, residual {res:.3g} rad after {sweep} sweeps; solver='newton' "
            "solves the same equations"
        )
    elif reason == "diverged":
        msg = (
            f"fixed-point iteration (eq. 14) diverged: residual {res:.3g} rad "
            f"after {sweep} sweeps (initial {history[0]:.3g} rad)"
        )
    else:
        rho = contraction(history)
        hint = f"; measured contraction {rho:.6f} per sweep" if np.isfinite(rho) else ""
        msg = (
            f"fixed-point iteration (eq. 14) did not reach tol={tol:g} rad in {sweep} sweeps; "
            f"residual {res:.3g} rad{hint}; solver='newton' solves the same equations"
        )
    return ConvergenceError(msg, iterations=sweep, residual=res, history=history)


def sweep(q, data, a, b):
    """Update ``q`` (list of n + 2 tuples, ``q[c]`` = ``q_{c-1}``) in place, i = 0..n-1.

    ``q_i* = q_{i-1} (q_{i-1}^-1 Q_i (q_i^-1 q_{i+1})^{-b_i})^{1/a_i}``. The
    quaternion products, logs and exps of :mod:`quatspline.rotations.quaternion_floats` are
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
