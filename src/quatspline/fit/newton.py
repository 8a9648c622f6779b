r"""Newton's method on the Lie algebra for the control points, one banded solve per step.

Unknowns are the ``n + 2`` control quaternions ``q_{-1}, ..., q_n``
(scalar-last), updated by the right perturbation ``q_c <- q_c exp(x_c)``;
equations are the interpolation conditions
(:mod:`quatspline.fit.interpolation`) and one end condition at each end
(:mod:`quatspline.fit.end_conditions`). The Jacobian is block banded (block
rows of the interpolation conditions touch three neighbouring control
points); its interpolation rows are analytic (right Jacobians of SO(3)), its
end rows analytic (``paper``) or from the complex step, so it is exact to
rounding and convergence is quadratic. Each step is one banded solve, O(n).
:func:`banded_system` and :func:`residual_vector` assemble the system from
the reference functions; :func:`newton` runs the same equations through the
column-wise kernels of :mod:`quatspline.fit.interpolation_fast` and gets both
end conditions' residuals and rows in one pass
(:class:`quatspline.fit.end_conditions.EndRows`); derivative end rows are
reduced to two block columns first, so the band is 5 wide
(:func:`eliminated_rows`). With numba, the compiled loop of
:mod:`quatspline.fit.compiled_kernels` takes the same steps.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg.lapack import dgbsv

from quatspline.errors import ConvergenceError
from quatspline.fit import compiled, interpolation_fast
from quatspline.fit.end_conditions import EndCondition, EndRows, jacobian_rows
from quatspline.fit.interpolation import (
    MAX_LINK_ANGLE,
    interpolation_blocks,
    interpolation_residual,
)
from quatspline.fit.result import SolveResult

__all__ = [
    "ROUNDING_FLOOR",
    "banded_system",
    "eliminated_rows",
    "newton",
    "newton_compiled",
    "residual_vector",
]


def _norm(f):
    # Not np.linalg.norm: its BLAS dot may start threads, slow on a busy machine.
    return float(np.sqrt(np.sum(f * f)))


def residual_vector(controls, data, a, b, start, end):
    """Residual vector (3 n + 6,) in rad: start condition, ``r_0 .. r_{n-1}``, end condition.

    Reference implementation; :func:`newton` uses :func:`_residual_from_state`.
    """
    r = interpolation_residual(controls, data, a, b)
    rs = start.residual(controls[None, : start.width])[0]
    re = end.residual(controls[None, -end.width :])[0]
    return np.concatenate([rs, r.ravel(), re])


def _residual_from_state(state, start, end, ends=None):
    """:func:`residual_vector` at the controls of a :class:`quatspline.interpolation_fast.State`.

    ``ends``: the end rows at these controls
    (:meth:`quatspline.fit.end_conditions.EndRows.evaluate`),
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
        js = jacobian_rows(start, controls[: start.width])
        je = jacobian_rows(end, controls[-end.width :])
    else:
        js, je = ends[2], ends[3]
    for rows, cols, jac in ((0, start.depends, js), (m - 1, m - end.width + end.depends, je)):
        r = 3 * rows + np.arange(3)[:, None, None]
        c = 3 * cols[None, :, None] + np.arange(3)[None, None, :]
        ab[2 * band + r - c, np.broadcast_to(c, jac.shape)] = jac


def banded_system(controls, data, a, b, start, end, residual):
    """Jacobian at ``controls`` in LAPACK ``gbsv`` band storage, and its bandwidth.

    Reference assembly from :func:`~quatspline.fit.interpolation.interpolation_blocks`;
    :func:`newton` uses
    :func:`_banded_system_from_state`, whose column-wise kernels
    (:mod:`quatspline.fit.interpolation_fast`) write the same entries.

    Block row 0 is the start condition, rows 1..n the interpolation conditions,
    row n + 1 the end condition; block column c + 1 is control point ``q_c``.
    Entry ``(r, c)`` is stored at ``ab[2 * band + r - c, c]``. ``residual``
    holds the interpolation residuals ``r_i`` (n, 3) at ``controls``.
    """
    n = data.shape[0]
    m = n + 2
    blocks = interpolation_blocks(controls, data, a, b, residual)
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
    """:func:`banded_system` at the controls of a :class:`quatspline.interpolation_fast.State`.

    Returns a Fortran-ordered band (``gbsv`` works on it in place) whose rows
    ``0 .. band - 1``, the fill-in space of the LU factorisation, are not set.
    With ``left_jr_inv=False`` block row ``i + 1`` is multiplied by
    ``J_r(r_i)``, which leaves the Newton step unchanged
    (:meth:`quatspline.interpolation_fast.State.blocks`). ``ends`` as in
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
        js, je = jacobian_rows(start, q[: start.width]), jacobian_rows(end, q[-end.width :])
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


def newton_compiled(controls, data, a, b, start: EndCondition, end: EndCondition, tol, max_iter,
                    ends=None):  # fmt: skip
    """:func:`newton` as the compiled loop; None where numba is off or the loop fails.

    The same steps and stopping rules (:mod:`quatspline.fit.compiled_kernels`).
    A failed compiled solve returns None: :func:`newton` then gives the
    documented error, or the free links take over. ``ends``: the conditions'
    :func:`~quatspline.fit.compiled.newton_arguments`, when the caller shares
    them between curves.
    """
    kernels = compiled.kernels()
    if kernels is None:
        return None
    m = data.shape[0] + 2
    if ends is None:
        ends = compiled.newton_arguments(start, end)
    status, q, it, hist = kernels.newton(
        np.ascontiguousarray(controls, dtype=float), np.ascontiguousarray(data), a, b,
        ends, _bandwidth(start, end, m), float(tol),
        int(max_iter), MAX_LINK_ANGLE, ROUNDING_FLOOR,
    )  # fmt: skip
    if status == kernels.LINK_NEAR_PI:  # the same steps as the numpy path: its error
        raise link_near_pi(int(it), hist.tolist())
    return SolveResult(q, int(it), hist.tolist()) if status == kernels.OK else None


def link_near_pi(steps, history):
    """The :class:`ConvergenceError` of a step whose links reach :data:`MAX_LINK_ANGLE`."""
    return ConvergenceError(
        f"a step between neighbouring control points neared pi after {steps} "
        "Newton steps: the curve needs links beyond the shortest arc",
        iterations=steps,
        residual=history[-1],
        history=history,
    )


def newton(controls, data, a, b, start: EndCondition, end: EndCondition, tol, max_iter):
    """Newton's method on the Lie algebra with a banded solve per step (shortest-arc links).

    ``controls`` (n + 2, 4) is the initial guess (modified copy returned). The
    history holds the convergence measure after each step, index 0 being the
    initial guess: the max over the interpolation angles (rad) and the
    scale-free end residuals (:meth:`quatspline.fit.end_conditions.EndCondition.scale_links`).
    A step that does not decrease the residual norm is halved (up to 30
    times); if none does, the curve is accepted when it interpolates to ``tol``
    and its end conditions hold to ``ROUNDING_FLOOR * tol`` (the rounding
    floor), else :class:`ConvergenceError` is raised. The numpy path, the
    reference of :func:`newton_compiled`.
    """
    fit = interpolation_fast.Interpolation(data, a, b)
    end_rows = EndRows(start, end)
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
            trial = fit.state(interpolation_fast.step_controls(state.qc, dx, step))
            if not trial.links_ok(MAX_LINK_ANGLE):
                raise link_near_pi(it - 1, history)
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
