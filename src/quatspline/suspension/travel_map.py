"""Wheel travel <-> lower-arm angle: reachable range and the exact inverse.

Travel ``s(theta)`` is the vertical (z) displacement in mm of the wheel centre
from its design position as a function of the lower-arm angle. The usable
range is the largest interval around ``theta = 0`` on which the chain
assembles (both sphere intersections exist, the upright frame is defined) and
``s`` is strictly monotone; its ends are located by bisection to the last bit.
``s`` is inverted by a vectorised, bracket-safeguarded Newton iteration.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from quatspline.errors import ConvergenceError
from quatspline.suspension.closed_form import WORKING_DTYPE, ClosedFormChain

__all__ = ["ChainGather", "TravelMap", "hermite_inverse"]

_X = WORKING_DTYPE
_EPS = np.finfo(_X).eps
_SCAN_STEP = np.deg2rad(0.25)
_TABLE_SIZE = 1025
# The table's slope takes the first Newton step where it is this close to exact
# (relative): the step then lands below working precision (TravelMap._table_step).
_SLOPE_RTOL = 1e-7


def hermite_inverse(u, h, a, b, da, db):
    """The angle at fraction ``u`` of a table interval, from its ends (arrays or floats).

    The interval runs from angle ``a`` to ``b`` (rad) and travel ``g_a`` to ``g_a + h``
    (mm); ``theta(g)`` there is the cubic Hermite with values ``a, b`` and slopes
    ``1 / g'`` (``da``, ``db``: ``dg/dtheta`` at the ends).
    """
    return (
        (1.0 + 2.0 * u) * (1.0 - u) ** 2 * a
        + u * (1.0 - u) ** 2 * h / da
        + u * u * (3.0 - 2.0 * u) * b
        - u * u * (1.0 - u) * h / db
    )


def hermite_slope(u, h, a, b, da, db):
    """``d theta / d g`` of :func:`hermite_inverse` at fraction ``u`` (rad/mm)."""
    return (
        6.0 * u * (1.0 - u) * (b - a) / h
        + (1.0 - u) * (1.0 - 3.0 * u) / da
        - u * (2.0 - 3.0 * u) / db
    )


class TravelMap:
    """Monotone map between lower-arm angle (rad) and wheel travel (mm).

    Parameters
    ----------
    chain : ClosedFormChain

    Attributes
    ----------
    slope_error : ndarray, shape (1024,)
        Relative error of the start table's slope per interval
        (:meth:`_slope_error`); the first Newton step takes that slope where it
        is at most 1e-7.

    Raises
    ------
    ValueError
        If the design pose is a dead centre (``ds/dtheta = 0``).
    """

    def __init__(self, chain: ClosedFormChain):
        self.chain = chain
        d0 = chain.evaluate(np.zeros(1, dtype=_X), order=1).d_travel[0]
        if not np.isfinite(d0) or abs(d0) <= 1e-9 * np.sqrt(np.dot(chain.r_perp, chain.r_perp)):
            raise ValueError(
                f"geometry {chain.geometry.name!r}: degenerate, the wheel centre does not move "
                f"vertically at the design pose (ds/dtheta = {float(d0):g} mm/rad)"
            )
        self.direction = _X(np.sign(d0))  # +1: theta > 0 is bump
        self.ds0 = d0
        lo = self._edge(-1.0)
        hi = self._edge(+1.0)
        self.theta_limits = (lo, hi)
        ends = chain.evaluate(np.array([lo, hi], dtype=_X), order=0).travel
        self.travel_limits = (float(ends.min()), float(ends.max()))
        half = _TABLE_SIZE // 2 + 1  # the table contains theta = 0 exactly
        grid = np.concatenate(
            [np.linspace(lo, _X(0), half, dtype=_X), np.linspace(_X(0), hi, half, dtype=_X)[1:]]
        )
        self._theta_grid = grid
        on_grid = chain.evaluate(grid, order=1)
        self._g_grid = self.direction * on_grid.travel
        self._dg_grid = self.direction * on_grid.d_travel  # > 0 where monotone
        if np.any(np.diff(self._g_grid) <= 0.0):
            raise ValueError(
                f"geometry {chain.geometry.name!r}: travel is not monotone in the lower-arm angle"
            )
        self._slope_ok = np.ones(grid.size - 1, dtype=bool)  # while the check measures them
        self.slope_error = self._slope_error(grid)
        self._slope_ok = self.slope_error <= _SLOPE_RTOL

    def _slope_error(self, grid) -> np.ndarray:
        """Relative error of :meth:`_start`'s slope ``d theta/d g`` per table interval.

        The largest over three points of each interval (where a cubic Hermite's
        derivative error peaks) against the exact ``ds/dtheta``; ``inf`` where
        not finite. It bounds the error of the first Newton step of
        :meth:`theta`, which takes that slope where it is below ``_SLOPE_RTOL``
        (inside the usual travel range; not near the reach limits, where
        ``ds/dtheta`` falls to zero).
        """
        u = np.array([0.21, 0.5, 0.79], dtype=_X)
        probe = grid[:-1, None] + (grid[1:] - grid[:-1])[:, None] * u
        state = self.chain.evaluate(probe.ravel(), order=1)
        _, _, _, slope = self._start(self.direction * state.travel)
        with np.errstate(invalid="ignore", divide="ignore"):
            err = np.abs(slope * (self.direction * state.d_travel) - 1.0).reshape(probe.shape)
        return np.where(np.isfinite(err), err, np.inf).max(axis=1)

    def regularity(self, theta: np.ndarray) -> np.ndarray:
        """Positive where the chain assembles and travel is monotone (same sign as at 0)."""
        c = self.chain.evaluate(np.atleast_1d(theta).astype(_X), order=0)
        g = np.minimum(np.minimum(c.h2_u, c.h2_t), c.sin_ab)
        ok = g > 0.0
        if np.any(ok):
            d = self.chain.evaluate(c.theta[ok], order=1).d_travel
            with np.errstate(invalid="ignore"):
                g[ok] = np.minimum(g[ok], np.nan_to_num(d / self.ds0, nan=-1.0))
        return g

    def _edge(self, side: float):
        """Last regular theta going from 0 towards ``side * pi``, to full precision."""
        steps = (side * np.arange(1, int(np.ceil(np.pi / _SCAN_STEP)) + 1) * _SCAN_STEP).astype(_X)
        bad = np.flatnonzero(self.regularity(steps) <= 0.0)
        if bad.size == 0:  # pragma: no cover - s(theta) is periodic, so it must turn
            raise ValueError(
                f"geometry {self.chain.geometry.name!r}: no travel limit within half a turn"
            )
        k = int(bad[0])
        inside = _X(0) if k == 0 else steps[k - 1]
        outside = steps[k]
        for _ in range(200):
            mid = 0.5 * (inside + outside)
            if mid in (inside, outside):
                break
            if self.regularity(np.array([mid], dtype=_X))[0] > 0.0:
                inside = mid
            else:
                outside = mid
        return inside

    def _start(self, target: np.ndarray):
        """Bracket ``[a, b]`` of the table, the cubic Hermite start in it and its slope.

        The slope is ``d theta/d g`` of the Hermite there (rad/mm; NaN where the
        start falls back to the secant or the interval's slope is not within
        ``_SLOPE_RTOL``, :meth:`_slope_error`).
        """
        grid, gg, dg = self._theta_grid, self._g_grid, self._dg_grid
        k = np.clip(np.searchsorted(gg, target), 1, grid.size - 1)
        a, b = grid[k - 1].copy(), grid[k].copy()
        h = gg[k] - gg[k - 1]
        u = (target - gg[k - 1]) / h
        th = hermite_inverse(u, h, a, b, dg[k - 1], dg[k])
        hermite = np.isfinite(th) & (th >= a) & (th <= b)
        th = np.where(hermite, th, a + u * (b - a))
        usable = hermite & self._slope_ok[k - 1]
        slope = np.where(usable, hermite_slope(u, h, a, b, dg[k - 1], dg[k]), np.nan)
        return a, b, th, slope

    def theta(self, travel: np.ndarray, max_iter: int = 200, chain: bool = False, fields=None):
        """Lower-arm angle (rad, working precision) at travels (mm) inside :attr:`travel_limits`.

        Newton steps on ``s(theta) - travel`` from a cubic Hermite start on the
        1025-point table (both ``s`` and ``ds/dtheta`` known there, so the
        start is good to ~1e-12 rad), falling back to bisection whenever a
        step leaves the current bracket. The first step takes the table's slope
        (:meth:`_table_step`: it lands within ~1e-20 rad of the root, as an
        exact step does), the later ones the exact ``ds/dtheta``; with only
        order-0 fields asked for, the usual solve costs two order-0
        evaluations. A point is done when the next step is below ``4 eps
        max(1, |theta|)``; the angle returned is the iterate the chain was last
        evaluated at, which that step shows to be within working precision of
        the root.

        ``chain=True`` returns ``(theta, state)``: the chain's order-1 state at
        those angles (:meth:`ClosedFormChain.evaluate` fields), gathered from
        the Newton iterations, so a caller needs no further evaluation;
        ``fields`` (names) keeps only those fields of it (None: all).

        Raises
        ------
        ConvergenceError
            If some point has not converged after ``max_iter`` iterations.
        """
        # the float64 limits may round just outside the working-precision range
        target = np.clip(self.direction * np.asarray(travel, dtype=_X), *self._g_grid[[0, -1]])
        a, b, th, slope = self._start(target)
        if chain and th.size == 0:
            return th, ChainGather.select(self.chain.evaluate(th, order=1), fields)
        gather = ChainGather(th.size, fields) if chain else None
        active = np.arange(th.size)
        # Where the last step was tiny, an order-0 pass finds the points that are done
        # whatever the exact derivative (_clearly_done): no order-1 evaluation for them.
        last_fp = np.full(th.size, np.nan, dtype=_X)
        last_x = np.full(th.size, np.nan, dtype=_X)
        may_skip = not chain or fields is not None
        if th.size and np.all(np.isfinite(slope)):
            self._table_step(th, a, b, slope, target, last_fp, last_x)
        for _ in range(max_iter):
            if active.size == 0:
                return (th, gather.state()) if chain else th
            x = th[active]
            if may_skip and np.any(np.isfinite(last_fp[active])):
                c0 = self.chain.evaluate(x, order=0)
                f0 = self.direction * c0.travel - target[active]
                active, may_skip = order0_stops(c0, f0, x, active, last_fp, last_x, gather)
                if active.size == 0:
                    continue
                x = th[active]
            c = self.chain.evaluate(x, order=1)
            f = self.direction * c.travel - target[active]
            fp = self.direction * c.d_travel
            last_fp[active], last_x[active] = fp, x
            a[active] = np.where(f < 0.0, x, a[active])
            b[active] = np.where(f > 0.0, x, b[active])
            with np.errstate(divide="ignore", invalid="ignore"):
                new = x - f / fp
            inside = np.isfinite(new) & (new > a[active]) & (new < b[active])
            new = np.where(inside, new, 0.5 * (a[active] + b[active]))
            done = (np.abs(new - x) <= 4.0 * _EPS * np.maximum(1.0, np.abs(x))) | (f == 0.0)
            th[active] = np.where(done, x, new)
            if gather is not None:
                gather.put(active, done, c)
            active = active[~done]
        if active.size == 0:
            return (th, gather.state()) if chain else th
        resid = self.direction * self.chain.evaluate(th[active], order=0).travel - target[active]
        raise ConvergenceError(
            f"travel -> lower-arm angle did not converge for {active.size} point(s)",
            iterations=max_iter,
            residual=float(np.max(np.abs(resid))),
        )

    def _table_step(self, th, a, b, slope, target, last_fp, last_x):
        """The first Newton step of :meth:`theta`: an order-0 evaluation and the table's slope.

        The start is within ~1e-12 rad of the root and the slope within a relative
        ``_SLOPE_RTOL`` of the exact ``1/g'`` (:meth:`_slope_error`; about 1e-9
        over the usual +-80 mm), so the step lands within ``1e-12 * _SLOPE_RTOL``
        rad of it, below working precision as an exact Newton step does; the
        order-1 evaluation that step would take is saved. No point stops here, so
        every caller, whatever fields it asks for, goes on from the same iterates
        (the same bits); the slope stands in for ``g'`` in the next stopping test
        (:func:`_clearly_done`, whose margin covers a relative 1e-6). Taken only
        where every point's slope is usable. Updates ``th``, the brackets and
        ``last_fp``/``last_x`` in place.
        """
        f = self.direction * self.chain.evaluate(th, order=0).travel - target
        a[:] = np.where(f < 0.0, th, a)
        b[:] = np.where(f > 0.0, th, b)
        new = th - f * slope
        inside = (np.isfinite(new) & (new > a) & (new < b)) | (f == 0.0)
        last_fp[:], last_x[:] = 1.0 / slope, th
        th[:] = np.where(inside, new, 0.5 * (a + b))


def order0_stops(state0, f0, x, active, last_fp, last_x, gather, ok=True):
    """Stop the points of ``active`` that are done on their order-0 state (:func:`_clearly_done`).

    ``state0`` is the chain's order-0 state at ``x = theta[active]``, ``f0`` the
    residual there, ``last_fp``/``last_x`` (per point, all points) the derivative
    and iterate of each point's last order-1 evaluation, ``ok`` an extra
    condition (e.g. the point assembles). The stopped points' states go to
    ``gather``. Returns (the points left, whether later iterations may stop
    points this way: False where ``gather`` keeps an order-1 field).
    """
    if gather is not None and not gather.fields_in(state0):
        return active, False
    clear = ok & _clearly_done(f0, x, last_fp[active], last_x[active])
    if np.any(clear):
        if gather is not None:
            gather.put(active, clear, state0)
        active = active[~clear]
    return active, True


def _clearly_done(f, x, last_fp, last_x) -> np.ndarray:
    """Points whose Newton step ``-f / fp`` passes the stopping test whatever ``fp`` is.

    :meth:`TravelMap.theta` stops a point at ``x`` when ``|fl(x - f/fp) - x| <=
    4 eps max(1, |x|)``; the rounding of the subtraction adds at most
    ``eps |x| / 2``, so ``|f / fp| <= 3.5 eps max(1, |x|)`` passes it.
    ``last_fp`` is ``fp`` at the last iterate ``last_x``; within 1e-9 rad of it
    the exact ``fp`` differs by a relative ``1e-9 |fpp / fp|``, below 1e-6
    except within 1e-3 rad of a fold of the travel map (where Newton is
    ill-posed anyway). So ``|f / last_fp| <= 3.4 eps max(1, |x|)`` passes the
    exact test: the point stops at ``x`` as it would have, and its state is
    the order-0 evaluation at ``x``, the same numbers. The others (and
    ``f == 0``, done in any case) are left to the exact test.
    """
    scale = np.maximum(1.0, np.abs(x))
    with np.errstate(invalid="ignore", over="ignore"):
        near = np.abs(x - last_x) <= 1e-9 * scale
        small = np.abs(f) <= (3.4 * _EPS * scale) * np.abs(last_fp)
    return (f == 0.0) | (near & small & np.isfinite(f))


class ChainGather:
    """The chain states of points that converge in different Newton iterations.

    Parameters
    ----------
    n : int
        Number of points.
    fields : sequence of str, optional
        The state fields to keep (None: every per-point field).
    """

    def __init__(self, n: int, fields=None):
        self.n, self._fields = n, {}
        self._keep = None if fields is None else frozenset(fields)

    @staticmethod
    def select(state, fields) -> SimpleNamespace:
        """``state`` with only ``fields`` (None: unchanged)."""
        if fields is None:
            return state
        return SimpleNamespace(**{k: v for k, v in vars(state).items() if k in fields})

    def fields_in(self, state) -> bool:
        """Whether ``state`` has every field kept (not so where all are kept)."""
        return self._keep is not None and self._keep <= set(vars(state))

    def put(self, active: np.ndarray, done: np.ndarray, state) -> None:
        """Keep the rows of ``state`` (evaluated at points ``active``) where ``done``."""
        rows = active[done]
        for name, value in vars(state).items():
            if self._keep is not None and name not in self._keep:
                continue
            if isinstance(value, np.ndarray) and value.shape[:1] == active.shape:
                if name not in self._fields:
                    self._fields[name] = np.empty((self.n, *value.shape[1:]), dtype=value.dtype)
                self._fields[name][rows] = value[done]

    def state(self) -> SimpleNamespace:
        """The kept rows, one per point in order, as a chain-state namespace."""
        return SimpleNamespace(**self._fields)
