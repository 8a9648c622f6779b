"""Wheel travel <-> lower-arm angle: reachable range and the exact inverse.

Travel ``s(theta)`` is the vertical (z) displacement in mm of the wheel centre
from its design position as a function of the lower-arm angle. The usable
range is the largest interval around ``theta = 0`` on which the chain
assembles (both sphere intersections exist, the upright frame is defined) and
``s`` is strictly monotone; its ends are located by bisection to the last bit.
``s`` is inverted by a vectorised, bracket-safeguarded Newton iteration.
"""

from __future__ import annotations

import numpy as np

from quatspline.errors import ConvergenceError
from quatspline.suspension.closed_form import WORKING_DTYPE, ClosedFormChain

__all__ = ["TravelMap"]

_X = WORKING_DTYPE
_EPS = np.finfo(_X).eps
_SCAN_STEP = np.deg2rad(0.25)
_TABLE_SIZE = 257


class TravelMap:
    """Monotone map between lower-arm angle (rad) and wheel travel (mm).

    Parameters
    ----------
    chain : ClosedFormChain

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
        self._g_grid = self.direction * chain.evaluate(grid, order=0).travel
        if np.any(np.diff(self._g_grid) <= 0.0):
            raise ValueError(
                f"geometry {chain.geometry.name!r}: travel is not monotone in the lower-arm angle"
            )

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

    def theta(self, travel: np.ndarray, max_iter: int = 200) -> np.ndarray:
        """Lower-arm angle (rad, working precision) at travels (mm) inside :attr:`travel_limits`.

        Newton steps on ``s(theta) - travel`` with the exact ``ds/dtheta``,
        falling back to bisection whenever a step leaves the current bracket;
        stops when a step is below ``4 eps max(1, |theta|)``.

        Raises
        ------
        ConvergenceError
            If some point has not converged after ``max_iter`` iterations.
        """
        grid, gg = self._theta_grid, self._g_grid
        # the float64 limits may round just outside the working-precision range
        target = np.clip(self.direction * np.asarray(travel, dtype=_X), gg[0], gg[-1])
        k = np.clip(np.searchsorted(gg, target), 1, grid.size - 1)
        a, b = grid[k - 1].copy(), grid[k].copy()
        fa, fb = gg[k - 1] - target, gg[k] - target
        th = np.where(fb == 0.0, b, a - fa * (b - a) / (fb - fa))
        th = np.where(fa == 0.0, a, th)
        active = np.flatnonzero((fa != 0.0) & (fb != 0.0))
        for _ in range(max_iter):
            if active.size == 0:
                return th
            c = self.chain.evaluate(th[active], order=1)
            f = self.direction * c.travel - target[active]
            fp = self.direction * c.d_travel
            x = th[active]
            a[active] = np.where(f < 0.0, x, a[active])
            b[active] = np.where(f > 0.0, x, b[active])
            with np.errstate(divide="ignore", invalid="ignore"):
                new = x - f / fp
            inside = np.isfinite(new) & (new > a[active]) & (new < b[active])
            new = np.where(inside, new, 0.5 * (a[active] + b[active]))
            new = np.where(f == 0.0, x, new)
            done = (np.abs(new - x) <= 4.0 * _EPS * np.maximum(1.0, np.abs(x))) | (f == 0.0)
            th[active] = new
            active = active[~done]
        resid = self.direction * self.chain.evaluate(th[active], order=0).travel - target[active]
        raise ConvergenceError(
            f"travel -> lower-arm angle did not converge for {active.size} point(s)",
            iterations=max_iter,
            residual=float(np.max(np.abs(resid))),
        )
