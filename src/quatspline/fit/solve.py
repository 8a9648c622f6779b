r"""The one entry point of a fit: control points for data, knots and end conditions.

:func:`solve` chooses the path, in this order, and each path calls downwards:

1. ``solver="fixed-point"``: the paper's eq. (14) (:mod:`quatspline.fit.fixed_point`),
   compiled where numba is there, else on Python floats; no fallback (it is
   the paper's method, measured as it is).
2. ``solver="newton"``: shortest-arc Newton (:mod:`quatspline.fit.newton`),
   compiled first, then the numpy path (which also gives the documented error);
   skipped when a data step exceeds 90 degrees (its links would reach pi at once).
3. Where that gives up: free links (:mod:`quatspline.fit.free_links`): Newton
   from the data steps, path following in the data scale ``lambda``, then for
   not-a-knot and clamped ends from the natural curve (Newton, a homotopy in
   the end conditions, and last Newton from perturbed starts, ``multistart``).

Quaternions are scalar-last ``(x, y, z, w)``; rates in rad per unit of time.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from quatspline.basis.cumulative import interpolation_weights
from quatspline.errors import ConvergenceError, CurveWarning
from quatspline.fit import compiled, free_links
from quatspline.fit.end_conditions import EndCondition, paper_end_controls
from quatspline.fit.fixed_point import fixed_point, fixed_point_compiled
from quatspline.fit.interpolation_fast import relative_angles
from quatspline.fit.newton import newton, newton_compiled

__all__ = ["Solution", "solve", "solve_many"]

# Data steps (rad) above which the shortest-arc Newton is not tried: its links
# would reach pi almost at once (random rotations); free links go straight on.
# Just above 90 degrees, so that steps of exactly 90 degrees (to rounding) take
# the same path on every machine.
SHORTEST_ARC_STEPS = 0.5 * np.pi * (1.0 + 1e-9)


@dataclass
class Solution:
    """Control points ``q_{-1} .. q_n`` (n + 2, 4), links and the convergence record.

    ``links`` (n + 1, 3) are the free links where the curve needs them, None
    where every link is the shortest arc of its two control points.
    """

    controls: np.ndarray
    links: np.ndarray | None
    iterations: int
    history: list
    converged: bool = True


def solve(data, coeffs, h, boundary, solver, rates, tol, max_iter) -> Solution:
    """Solve the interpolation conditions and end conditions for the control points.

    Parameters
    ----------
    data : ndarray, shape (n, 4)
        Unit data quaternions (scalar-last), on the shortest arc of each data step.
    coeffs, h : ndarray
        Cumulative basis coefficients (n - 1, 3, 4)
        (:func:`quatspline.basis.cumulative.cumulative_basis`) and spacings (n - 1,).
    boundary : {"paper", "natural", "clamped", "not-a-knot"}
        End conditions (:mod:`quatspline.fit.end_conditions`).
    solver : {"newton", "fixed-point"}
        See the module docstring.
    rates : tuple of (ndarray or None)
        ``(start_rate, end_rate)``: body-frame angular velocities for
        ``"clamped"``, else ``(None, None)``.
    tol : float
        Convergence tolerance (rad, scale-free end residuals).
    max_iter : int or None
        Newton steps per stage, or fixed-point sweeps (None: adaptive budget).

    Returns
    -------
    Solution

    Raises
    ------
    ConvergenceError
        Where no path reaches ``tol``; the message says what was tried.
    """
    a, b = interpolation_weights(coeffs)
    q_start, q_end = (np.array(q) for q in paper_end_controls(data))
    if solver == "fixed-point":
        result = fixed_point_compiled(data, a, b, q_start, q_end, tol, max_iter)
        if result is None:
            result = fixed_point(data, a, b, q_start, q_end, tol, max_iter)
        return Solution(result.controls, None, result.iterations, result.history)

    targets = (q_start, q_end) if boundary == "paper" else rates
    start, end = (
        EndCondition(boundary, side, coeffs, h, target)
        for side, target in zip(("start", "end"), targets, strict=True)
    )
    steps = relative_angles(data[:-1], data[1:])
    if steps.size and float(np.max(steps)) > SHORTEST_ARC_STEPS:
        first = ConvergenceError("skipped: data steps above 90 degrees", iterations=0)
    else:
        # Initial guess q_c = Q_c with the paper's end controls (what scipy assumes).
        guess = np.concatenate([q_start[None], data, q_end[None]])
        try:
            # Compiled first; where it fails other than at a link near pi (raised
            # as the numpy path would), the numpy path reruns and raises its error.
            result = newton_compiled(guess, data, a, b, start, end, tol, max_iter)
            if result is None:
                result = newton(guess, data, a, b, start, end, tol, max_iter)
            return Solution(result.controls, None, result.iterations, result.history)
        except ConvergenceError as err:
            first = err
    return _free_links(data, a, b, start, end, tol, max_iter, first)


def solve_many(data, coeffs, h, boundary, rates, tol, max_iter) -> list[Solution]:
    """:func:`solve` (Newton) for many curves on the same knots, in one call.

    ``data`` (m, n, 4): unit quaternions of each curve, each on the shortest
    arc of its steps; ``rates`` None, or ``(start (m, 3), end (m, 3))`` for
    ``"clamped"``. The knots' basis ``coeffs`` and spacings ``h`` are shared,
    and so are, for natural and not-a-knot ends, the end conditions: each
    curve is then one call of the compiled Newton where numba is there. Any
    curve that loop does not solve (and every paper or clamped curve) takes
    :func:`solve`'s whole path, with the same results. Raises the first
    curve's :class:`ConvergenceError`, its message prefixed with the curve's
    index.
    """
    m, n = data.shape[:2]
    shared = ends = None
    if boundary in ("natural", "not-a-knot") and compiled.enabled():
        a, b = interpolation_weights(coeffs)
        shared = tuple(EndCondition(boundary, side, coeffs, h) for side in ("start", "end"))
        ends = compiled.newton_arguments(*shared)
        flat = data.reshape(-1, 4)
        steps = relative_angles(flat[:-1], flat[1:]).reshape(-1)
        steps = np.append(steps, 0.0).reshape(m, n)[:, :-1]  # the steps within each curve
        tame = np.max(steps, axis=1, initial=0.0) <= SHORTEST_ARC_STEPS
    out = []
    for k in range(m):
        if shared is not None and tame[k]:
            q_start, q_end = paper_end_controls(data[k])
            guess = np.concatenate([np.array(q_start)[None], data[k], np.array(q_end)[None]])
            try:
                result = newton_compiled(guess, data[k], a, b, *shared, tol, max_iter, ends)
            except ConvergenceError:
                result = None  # solve() below gives its error or its free links
            if result is not None:
                out.append(Solution(result.controls, None, result.iterations, result.history))
                continue
        pair = (None, None) if rates is None else (rates[0][k], rates[1][k])
        try:
            out.append(solve(data[k], coeffs, h, boundary, "newton", pair, tol, max_iter))
        except ConvergenceError as err:
            err.args = (f"curve {k}: {err.args[0]}", *err.args[1:])
            raise
    return out


def _scaled_ends(data, start: EndCondition, end: EndCondition):
    """``ends(lam)``: the end conditions of the data scaled by ``lam`` along their geodesics."""

    def ends(lam):
        if lam == 1.0:
            return start, end
        if start.kind == "paper":
            q0, _ = free_links.initial_state(free_links.geodesic_scaled(data, lam))
            targets = (q0[0], q0[-1])
        elif start.kind == "clamped":
            targets = (lam * start.target, lam * end.target)
        else:
            return start, end
        return tuple(
            EndCondition(c.kind, c.side, c.coeffs, c.h, tgt)
            for c, tgt in zip((start, end), targets, strict=True)
        )

    return ends


def _free_links(data, a, b, start, end, tol, max_iter, first: ConvergenceError) -> Solution:
    """Free-link Newton and its fallbacks, after the shortest-arc Newton gave up (``first``)."""
    via = None
    if start.kind in ("not-a-knot", "clamped"):
        via = tuple(EndCondition("natural", c.side, c.coeffs, c.h) for c in (start, end))
    fl = free_links.solve(data, a, b, _scaled_ends(data, start, end), tol, max_iter, via=via)
    # One history: the first stage's from its initial guess, then each further step.
    history = list(first.history) + list(fl.history[1:] if first.history else fl.history)
    iterations = (first.iterations or 0) + fl.iterations
    if not fl.converged:
        h = start.h
        other = "" if start.kind == "natural" else ", or natural ends"
        tried = "shortest-arc Newton, free-link Newton, path following in the data scale"
        if via is not None:
            tried += f", and from the {via[0].kind} curve"
        raise ConvergenceError(
            f"no interpolating curve found with {start.kind!r} ends (tried {tried}); knot "
            f"spacing ratio {float(h.max() / h.min()):.3g} (largest over smallest spacing), "
            f"links reached {fl.peak:.3g} rad before stopping. Use fewer or merged points or a "
            f"smoother placement (neighbouring spacings of similar size){other}; data steps "
            "near 180 degrees are ambiguous. err.stages says why each stage stopped",
            iterations=iterations,
            residual=history[-1] if history else None,
            history=history,
            stages=[f"shortest-arc Newton: {first}"] + fl.stages,
        )
    if fl.multistart:
        worst = float(np.sqrt(np.max(np.sum(fl.links**2, axis=1))))
        warnings.warn(
            f"the only {start.kind!r} curve found through these data (by Newton from "
            f"perturbed starts, after continuation failed) turns by up to {worst:.3g} rad "
            f"({worst / (2 * np.pi):.1f} turns) between neighbouring control points; it "
            "interpolates and meets the end conditions, but spins between the data. Consider "
            "boundary='natural' or more data points between large rotation steps",
            CurveWarning,
            stacklevel=4,
        )
    return Solution(fl.controls, fl.links, iterations, history)
