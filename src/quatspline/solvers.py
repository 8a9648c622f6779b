r"""Solvers for the control points of the interpolating quaternion B-spline.

Unknowns are the ``n + 2`` control quaternions ``q_{-1}, ..., q_n``
(scalar-last, array positions ``0 .. n + 1``). Equations: the interpolation
conditions (paper eq. 11)

.. math:: r_i = \log\big(Q_i^{-1}\, q_{i-1} (q_{i-1}^{-1} q_i)^{a_i}
          (q_i^{-1} q_{i+1})^{b_i}\big) = 0, \qquad i = 0..n-1,

with ``a_i = B~_i(T_i)``, ``b_i = B~_{i+1}(T_i)``, and one end condition at each
end (:mod:`quatspline.boundary`).

* :func:`fixed_point`: the paper's iterative refinement, eq. (14), sweeping
  ``i = 0..n-1`` in order (Gauss-Seidel) from ``q_i = Q_i``.
* :func:`newton`: Newton's method on the Lie algebra, ``q_c <- q_c exp(x_c)``.
  The Jacobian is block banded (block rows of the interpolation conditions
  touch three neighbouring control points); its interpolation rows are
  analytic (right Jacobians of SO(3)), its end rows come from the complex step
  on a window of control points, so it is exact to rounding and convergence is
  quadratic. Each step is one banded solve, O(n). The functions here
  (:func:`interpolation_residual`, :func:`_interpolation_blocks`,
  :func:`_banded_system`) are the reference; :func:`newton` runs the same
  equations through the column-wise kernels of :mod:`quatspline._fastfit`
  and gets both end conditions' residuals and rows in one pass
  (:mod:`quatspline._endrows`); derivative end rows are reduced to two block
  columns first, so the band is 5 wide (:func:`eliminated_rows`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg.lapack import dgbsv

from quatspline import _compiled, _endrows, _fastfit, _quat, _sweep
from quatspline._so3poly import LinkFunctions
from quatspline.boundary import EndCondition
from quatspline.errors import ConvergenceError

__all__ = ["SolveResult", "fixed_point", "newton", "interpolation_residual", "link_vectors"]

# A link (relative rotation between neighbouring control points) this close to
# pi rad has an ill-defined shortest arc: the curve would jump.
MAX_LINK_ANGLE = np.pi - 1e-6
_COMPLEX_STEP = 1e-30
_STALL_WINDOW = 100  # fixed-point sweeps without 10% progress before giving up
_DIVERGE_AFTER = 10  # sweeps after which a residual above the initial one is divergence


@dataclass
class SolveResult:
    """Control points and diagnostics of a solve."""

    controls: np.ndarray
    iterations: int
    history: list = field(default_factory=list)
    converged: bool = True


def link_vectors(controls: np.ndarray) -> np.ndarray:
    """Rotation vectors ``Omega_c = log(q_{c-1}^-1 q_c)``, c = 0..n, shape (n + 1, 3)."""
    return _quat.log(_quat.mul(_quat.conj(controls[..., :-1, :]), controls[..., 1:, :]))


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


def interpolation_residual(controls, data, a, b):
    """Residuals ``r_i`` (n, 3) in rad of the interpolation conditions."""
    links = link_vectors(controls)
    p = _quat.mul(
        _quat.mul(controls[:-2], _quat.exp(links[:-1], a)),
        _quat.exp(links[1:], b),
    )
    return _quat.log(_quat.mul(_quat.conj(data), p))


def _norm(f):
    # Not np.linalg.norm: its BLAS dot may start threads, slow on a busy machine.
    return float(np.sqrt(np.sum(f * f)))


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
    kernels = _compiled.kernels()
    if kernels is not None:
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
    fit = _fastfit.Interpolation(data, a, b)
    history = [_max_angle(interpolation_residual(q, data, a, b))]
    q_list = [tuple(r) for r in q.tolist()]
    data_list = [tuple(r) for r in data.tolist()]
    a_list, b_list = a.tolist(), b.tolist()
    sweep = 0
    while True:
        if history[-1] <= tol:
            return SolveResult(q, sweep, history)
        if sweep >= budget:
            rho = contraction(history)
            if not (adaptive and rho < 1.0 and budget < FIXED_POINT_MAX_SWEEPS):
                break
            need = np.log(tol / history[-1]) / np.log(rho)
            budget = int(min(FIXED_POINT_MAX_SWEEPS, sweep + np.ceil(1.5 * need) + 10))
        sweep += 1
        _sweep.sweep(q_list, data_list, a_list, b_list)
        q = np.array(q_list)
        # Links and residuals by the column-wise kernels (as Newton's).
        state = fit.state(q.T)
        rx, ry, rz = state.residual
        res = float(np.sqrt(np.max(rx * rx + ry * ry + rz * rz)))
        history.append(res)
        _check_links(state.link_t2, sweep, history)
        # No new minimum in a whole window: the iteration does not contract.
        if sweep > _STALL_WINDOW and min(history[-_STALL_WINDOW:]) >= min(history[:-_STALL_WINDOW]):
            raise _fixed_point_error("stalled", sweep, history, tol)
        # A converging sweep (even at contraction 0.99) is below the initial guess's
        # residual after _DIVERGE_AFTER sweeps; one that is not has left it for good.
        grown = sweep >= _DIVERGE_AFTER and res > history[0]
        if not np.isfinite(res) or grown or (res > 1e3 * history[0] and res > 1e-3):
            raise _fixed_point_error("diverged", sweep, history, tol)
    raise _fixed_point_error("budget", sweep, history, tol)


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


def _interpolation_blocks(controls, data, a, b, residual):
    """Jacobian blocks (3, n, 3, 3) of the interpolation rows.

    Block ``[j, i]`` is ``d r_i / d x_{i-1+j}`` for the right perturbation
    ``q_c <- q_c exp(x_c)``. With ``D_c = q_{c-1}^-1 q_c = exp(Omega_c)``,
    ``A = exp(a_i Omega_i)``, ``B = exp(b_i Omega_{i+1})`` the SO(3) chain rule
    gives ``d Omega_c = J_r^-1(Omega_c) (x_c - R(D_c)^T x_{c-1})``,
    ``exp(s (Omega + d)) = exp(s Omega) exp(s J_r(s Omega) d)`` and

    ``d r_i = J_r^-1(r_i) [R(B)^T (R(A)^T - G_1 R(D_i)^T) x_{i-1}
    + (R(B)^T G_1 - G_2 R(D_{i+1})^T) x_i + G_2 x_{i+1}]``,

    ``G_1 = a_i J_r(a_i Omega_i) J_r^-1(Omega_i)``, ``G_2`` likewise with ``b_i``,
    ``Omega_{i+1}``. Every factor but two is a function of a single link, so it
    is formed as a polynomial in that link's cross-product matrix
    (:mod:`quatspline._so3poly`); ``J_r^-1(r_i)`` multiplies all three blocks.
    The Jacobian is exact, so the Newton direction is a descent direction of
    the residual norm even far from the solution (needed by the line search).
    """
    links = link_vectors(controls)
    f1 = LinkFunctions(links[:-1])  # Omega_i of row i
    f2 = LinkFunctions(links[1:])  # Omega_{i+1} of row i
    a1, b1, _ = f1.coefficients(1.0)
    a2, b2, _ = f2.coefficients(1.0)
    aa, ba, ca = f1.coefficients(a)
    ab_, bb, cb = f2.coefficients(b)
    one = np.ones_like(a)
    g1 = f1.mul((a, -ba, ca), f1.jr_inv(a1, b1))  # a J_r(a L1) J_r^-1(L1)
    g2 = f2.mul((b, -bb, cb), f2.jr_inv(a2, b2))
    p1 = f1.mul(g1, (one, -a1, b1))  # G1 R(D_i)^T
    p1 = (one - p1[0], -aa - p1[1], ba - p1[2])  # R(A)^T - G1 R(D_i)^T
    h2 = f2.mul(g2, (one, -a2, b2))  # G2 R(D_{i+1})^T
    rb_t = f2.matrix((one, -ab_, bb))
    fr = LinkFunctions(residual)
    jr_inv = fr.matrix(fr.jr_inv(*fr.coefficients(1.0)[:2]))
    blocks = np.empty((3, data.shape[0], 3, 3))
    blocks[0] = jr_inv @ (rb_t @ f1.matrix(p1))
    blocks[1] = jr_inv @ (rb_t @ f1.matrix(g1) - f2.matrix(h2))
    blocks[2] = jr_inv @ f2.matrix(g2)
    return blocks


@functools.lru_cache(maxsize=16)
def _step_factors_cached(w, deps):
    deps = np.array(deps)
    pert = np.zeros((deps.size, 3, w, 3))
    pert[np.arange(deps.size), :, deps, :] = np.eye(3)[None] * _COMPLEX_STEP
    out = _quat.exp(1j * pert)
    out.setflags(write=False)
    return out


def _step_factors(w, deps):
    """``exp(i h e)`` (deps, 3, w, 4) perturbing window position ``deps[a]`` along axis ``d``."""
    return _step_factors_cached(w, tuple(int(d) for d in deps))


def _end_rows(cond: EndCondition, window):
    """Jacobian (3, len(depends), 3) of an end condition (complex step).

    Only the window positions ``cond.depends`` are perturbed: the others enter
    with basis weights whose value and first two derivatives vanish there.
    """
    w, deps = cond.width, cond.depends
    if cond.kind == "paper":
        # d log(T^-1 q exp(x)) = J_r^-1(r) x: analytic, no complex step needed.
        res = cond.residual(window[None])[0]
        return _quat.right_jacobian_inv(res)[:, None, :]
    shape = (deps.size, 3, w, 4)
    stepped = _quat.mul(np.broadcast_to(window.astype(complex), shape), _step_factors(w, deps))
    jac = np.imag(cond.residual(stepped)) / _COMPLEX_STEP  # (deps, 3 dirs, 3 comps)
    return np.transpose(jac, (2, 0, 1))


def _residual_vector(controls, data, a, b, start, end):
    """Residual vector (3 n + 6,) in rad: start condition, ``r_0 .. r_{n-1}``, end condition.

    Reference implementation; :func:`newton` uses :func:`_residual_from_state`.
    """
    r = interpolation_residual(controls, data, a, b)
    rs = start.residual(controls[None, : start.width])[0]
    re = end.residual(controls[None, -end.width :])[0]
    return np.concatenate([rs, r.ravel(), re])


def _residual_from_state(state, start, end, ends=None):
    """:func:`_residual_vector` at the controls of a :class:`quatspline._fastfit.State`.

    ``ends``: the end rows at these controls (:meth:`quatspline._endrows.EndRows.evaluate`),
    or None to evaluate the end residuals here.
    """
    f = np.empty(3 * state.residual[0].size + 6)
    if ends is None:
        q = state.qc.T
        f[:3] = start.residual(q[None, : start.width])[0]
        f[-3:] = end.residual(q[None, -end.width :])[0]
    else:
        f[:3], f[-3:] = ends[0], ends[1]
    state.residual_flat(f[3:-3])
    return f


def _bandwidth(start, end, m):
    end_cols = m - end.width + end.depends
    return 3 * max(1, int(start.depends.max()), int(m - 1 - end_cols.min())) + 2


def _write_end_rows(ab, band, controls, start, end, ends=None):
    m = controls.shape[0]
    if ends is None:
        js = _end_rows(start, controls[: start.width])
        je = _end_rows(end, controls[-end.width :])
    else:
        js, je = ends[2], ends[3]
    for rows, cols, jac in ((0, start.depends, js), (m - 1, m - end.width + end.depends, je)):
        r = 3 * rows + np.arange(3)[:, None, None]
        c = 3 * cols[None, :, None] + np.arange(3)[None, None, :]
        ab[2 * band + r - c, np.broadcast_to(c, jac.shape)] = jac


def _banded_system(controls, data, a, b, start, end, residual):
    """Jacobian at ``controls`` in LAPACK ``gbsv`` band storage, and its bandwidth.

    Reference assembly from :func:`_interpolation_blocks`; :func:`newton` uses
    :func:`_banded_system_from_state`, whose column-wise kernels
    (:mod:`quatspline._fastfit`) write the same entries.

    Block row 0 is the start condition, rows 1..n the interpolation conditions,
    row n + 1 the end condition; block column c + 1 is control point ``q_c``.
    Entry ``(r, c)`` is stored at ``ab[2 * band + r - c, c]``. ``residual``
    holds the interpolation residuals ``r_i`` (n, 3) at ``controls``.
    """
    n = data.shape[0]
    m = n + 2
    blocks = _interpolation_blocks(controls, data, a, b, residual)
    band = _bandwidth(start, end, m)
    ab = np.zeros((3 * band + 1, 3 * m))
    # Interpolation row i+1, column i+j: entry (k, l) lies on one diagonal for all i.
    for j in range(3):
        for k in range(3):
            for c in range(3):
                col = 3 * j + c
                ab[2 * band + 3 * (1 - j) + k - c, col : col + 3 * n : 3] = blocks[j, :, k, c]
    _write_end_rows(ab, band, controls, start, end)
    return ab, band


_K3 = np.arange(3)


def _put_block(ab, band, row, col, block):
    r = 3 * row + _K3[:, None]
    c = 3 * col + _K3[None, :]
    ab[2 * band + r - c, c] = block


def eliminated_rows(start: EndCondition) -> bool:
    """Whether Newton reduces the end rows to two block columns (bandwidth 5).

    Natural and clamped conditions depend on three control points,
    not-a-knot on five: in the first and last block rows they need
    bandwidth 8 and 14. The start row minus ``S_c X^{-1}`` times row
    ``r_{c-2}`` (``S_c``, ``X``: their blocks of control ``c``; ``X =
    b J_r(b Omega) J_r^-1(Omega)``, invertible) no longer depends on control
    ``c``; this is repeated down to column 1, and likewise at the end with
    ``r_c`` (block ``R(B)^T (R(A)^T - G_1 R(D)^T)``, invertible). Row
    operations: the same Newton step, with the right-hand side transformed
    alike (:func:`_banded_system_from_state`).
    """
    return start.kind in ("natural", "clamped", "not-a-knot")


def _banded_system_from_state(state, start, end, left_jr_inv=True, ends=None, eliminate=False):
    """:func:`_banded_system` at the controls of a :class:`quatspline._fastfit.State`.

    Returns a Fortran-ordered band (``gbsv`` works on it in place) whose rows
    ``0 .. band - 1``, the fill-in space of the LU factorisation, are not set.
    With ``left_jr_inv=False`` block row ``i + 1`` is multiplied by
    ``J_r(r_i)``, which leaves the Newton step unchanged
    (:meth:`quatspline._fastfit.State.blocks`). ``ends`` as in
    :func:`_residual_from_state`. ``eliminate``: the end rows of
    :func:`eliminated_rows`; then also returns the map of the residual vector
    to the right-hand side's (negated).
    """
    m = state.qc.shape[1]
    band = 5 if eliminate else _bandwidth(start, end, m)
    shape = (3 * band + 1, 3 * m)
    # Assembled in C order (the blocks go along diagonals, i.e. rows), solved
    # in Fortran order; both buffers are reused over the steps of a solve.
    # Every step writes the same entries, so the others stay zero.
    ab = state.workspace("band", shape, zeros=True)
    blocks = state.write_blocks(ab, band, left_jr_inv)
    if eliminate:
        transform = _write_eliminated_end_rows(ab, band, state, start, end, ends, blocks)
    else:
        _write_end_rows(ab, band, state.qc.T, start, end, ends)
    ab_f = state.workspace("band_f", shape[::-1]).T
    ab_f[band:] = ab[band:]  # rows 0..band-1: gbsv's fill-in space, need not be set
    if eliminate:
        return ab_f, band, transform
    return ab_f, band


def _write_eliminated_end_rows(ab, band, state, start, end, ends, blocks):
    """End rows of :func:`eliminated_rows` into band storage; returns the rhs map."""
    m = state.qc.shape[1]
    if ends is None:
        q = state.qc.T
        js, je = _end_rows(start, q[: start.width]), _end_rows(end, q[-end.width :])
    else:
        js, je = ends[2], ends[3]
    # Start row on columns 0..k-1: its last column c goes with r_{c-2} (columns
    # c-2..c), whose block on column c is invertible; repeat down to column 1.
    srow = [js[:, k, :] for k in range(js.shape[1])]
    used_s = []
    for c in range(len(srow) - 1, 1, -1):
        i = c - 2
        mm = np.linalg.solve(blocks[2, :, :, i].T, srow[c].T).T
        srow[c - 2] = srow[c - 2] - mm @ blocks[0, :, :, i]
        srow[c - 1] = srow[c - 1] - mm @ blocks[1, :, :, i]
        used_s.append((mm, i))
    _put_block(ab, band, 0, 0, srow[0])
    _put_block(ab, band, 0, 1, srow[1])
    # End row on columns m-k..m-1: its first column c goes with r_c (columns
    # c..c+2), whose block on column c is invertible; repeat up to column m-3.
    erow = [je[:, k, :] for k in range(je.shape[1])]
    used_e = []
    for idx in range(len(erow) - 2):
        i = m - len(erow) + idx
        mm = np.linalg.solve(blocks[0, :, :, i].T, erow[idx].T).T
        erow[idx + 1] = erow[idx + 1] - mm @ blocks[1, :, :, i]
        erow[idx + 2] = erow[idx + 2] - mm @ blocks[2, :, :, i]
        used_e.append((mm, i))
    _put_block(ab, band, m - 1, m - 2, erow[-2])
    _put_block(ab, band, m - 1, m - 1, erow[-1])

    def transform(f):
        # The same row operations on the residual vector (r_i at f[3 + 3 i]).
        g = f.copy()
        for mm, i in used_s:
            g[:3] -= mm @ f[3 + 3 * i : 6 + 3 * i]
        for mm, i in used_e:
            g[-3:] -= mm @ f[3 + 3 * i : 6 + 3 * i]
        return g

    return transform


def _end_measure(cond: EndCondition, res, links_of_window):
    """Scale-free size of an end residual: rad for ``paper``, else relative to its terms."""
    size = _norm(res)
    if cond.kind == "paper":
        return size
    return size / max(1.0, cond.scale_links(links_of_window()))


def _state_links(state, lo, hi):
    return np.stack([c[lo:hi] for c in state.links], axis=1)


def _measure(state, f, start, end, ends=None):
    """(max over all equations, max interpolation angle) of the residual vector ``f``.

    ``ends``: the end rows at the state's controls (their link windows), or None.
    """
    r = f[3:-3]
    interp = float(np.sqrt(np.max(r[0::3] ** 2 + r[1::3] ** 2 + r[2::3] ** 2))) if r.size else 0.0
    m = state.link_t2.size
    if ends is None or ends[4] is None:
        ws = lambda: _state_links(state, 0, start.link_width)  # noqa: E731
        we = lambda: _state_links(state, m - end.link_width, m)  # noqa: E731
    else:
        ws, we = (lambda: ends[4]), (lambda: ends[5])
    es = _end_measure(start, f[:3], ws)
    ee = _end_measure(end, f[-3:], we)
    return max(interp, es, ee), interp


#: Where no step decreases the residual any more (its rounding floor), a curve
#: that interpolates to ``tol`` is accepted if its end conditions hold to this
#: many times ``tol`` (scale-free measure).
ROUNDING_FLOOR = 100.0


def newton(controls, data, a, b, start: EndCondition, end: EndCondition, tol, max_iter):
    """Newton's method on the Lie algebra with a banded solve per step (shortest-arc links).

    ``controls`` (n + 2, 4) is the initial guess (modified copy returned). The
    history holds the convergence measure after each step, index 0 being the
    initial guess: the max over the interpolation angles (rad) and the
    scale-free end residuals (:meth:`quatspline.boundary.EndCondition.scale_links`).
    A step that does not decrease the residual norm is halved (up to 30
    times); if none does, the curve is accepted when it interpolates to ``tol``
    and its end conditions hold to ``ROUNDING_FLOOR * tol`` (the rounding
    floor), else :class:`ConvergenceError` is raised.
    """
    kernels = _compiled.kernels()
    if kernels is not None:
        m = data.shape[0] + 2
        status, q, it, hist = kernels.newton(
            np.ascontiguousarray(controls, dtype=float), np.ascontiguousarray(data), a, b,
            _compiled.newton_arguments(start, end), _bandwidth(start, end, m), float(tol),
            int(max_iter), MAX_LINK_ANGLE, ROUNDING_FLOOR,
        )  # fmt: skip
        if status == kernels.OK:
            return SolveResult(q, int(it), hist.tolist())
        # Failed: the numpy path below gives the documented error (or hands over).
    fit = _fastfit.Interpolation(data, a, b)
    end_rows = _endrows.EndRows(start, end)
    state = fit.state(np.asarray(controls, dtype=float).T)
    # End residuals and Jacobian rows together: one kernel pass per trial point.
    ends = end_rows.evaluate(state.qc.T)
    f = _residual_from_state(state, start, end, ends)
    meas, interp = _measure(state, f, start, end, ends)
    history = [meas]
    eliminate = eliminated_rows(start)
    for it in range(1, max_iter + 1):
        if history[-1] <= tol:
            return SolveResult(state.qc.T.copy(), it - 1, history)
        # Interpolation rows without their left factor J_r^-1(r_i): same step.
        if eliminate:
            try:
                ab, band, transform = _banded_system_from_state(
                    state, start, end, left_jr_inv=False, ends=ends, eliminate=True
                )
            except np.linalg.LinAlgError:
                raise ConvergenceError(
                    "Newton step failed: singular Jacobian (a block used to reduce the "
                    "end rows is singular)",
                    iterations=it - 1,
                    residual=history[-1],
                    history=history,
                ) from None
            rhs = transform(f)
        else:
            ab, band = _banded_system_from_state(state, start, end, left_jr_inv=False, ends=ends)
            rhs = f
        _, _, dx, info = dgbsv(band, band, ab, -rhs, overwrite_ab=True)
        if info != 0 or not np.all(np.isfinite(dx)):
            why = (
                f"singular Jacobian (LAPACK gbsv info={info})"
                if info != 0
                else "the Newton step is not finite (the Jacobian is numerically singular)"
            )
            raise ConvergenceError(
                f"Newton step failed: {why}",
                iterations=it - 1,
                residual=history[-1],
                history=history,
            )
        dx = dx.reshape(-1, 3)
        norm0 = _norm(f)
        step = 1.0
        for _ in range(30):
            trial = fit.state(_fastfit.step_controls(state.qc, dx, step))
            if not trial.links_ok(MAX_LINK_ANGLE):
                raise ConvergenceError(
                    f"a step between neighbouring control points neared pi after {it - 1} "
                    "Newton steps: the curve needs links beyond the shortest arc",
                    iterations=it - 1,
                    residual=history[-1],
                    history=history,
                )
            ends_trial = end_rows.evaluate(trial.qc.T)
            f_trial = _residual_from_state(trial, start, end, ends_trial)
            if _norm(f_trial) < norm0:
                break
            step *= 0.5
        else:
            if interp <= tol and history[-1] <= ROUNDING_FLOOR * tol:
                return SolveResult(state.qc.T.copy(), it - 1, history)
            worst = float(np.sqrt(np.max(state.link_t2)))
            raise ConvergenceError(
                f"Newton stagnated at residual {history[-1]:.3g} rad after {it - 1} steps "
                f"(tol={tol:g}): no step along the Newton direction decreases it; largest "
                f"step between control points {worst:.4g} rad (pi is the limit of shortest arcs)",
                iterations=it - 1,
                residual=history[-1],
                history=history,
            )
        state, f, ends = trial, f_trial, ends_trial
        meas, interp = _measure(state, f, start, end, ends)
        history.append(meas)
    q = state.qc.T.copy()
    if history[-1] <= tol:
        return SolveResult(q, max_iter, history)
    raise ConvergenceError(
        f"Newton did not reach tol={tol:g} rad in {max_iter} steps; residual {history[-1]:.3g} rad",
        iterations=max_iter,
        residual=history[-1],
        history=history,
    )
