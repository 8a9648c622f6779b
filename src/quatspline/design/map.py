r"""Design of a two-input map for a tolerance: tensor grid, placement per axis, ends.

:func:`design_map` finds a small travel x rack grid whose
:class:`~quatspline.QuaternionSurface` stays within ``tol`` of a source ``R(t, r)``
on the whole rectangle. Travel ``t`` and rack ``r`` in mm, angles in rad,
quaternions scalar-last ``(x, y, z, w)``; the error is the angle
``2 atan2(|v|, |w|)`` of the relative quaternion. The travel points are a 1-D
placement (:mod:`.placement`; equidistributed and adaptive ones via
:class:`~quatspline.design.table.Designer`) on the line ``r = 0``, the rack
points one on ``t = 0`` (0 clipped into the range): a tensor grid.

**Certification** (:func:`certify_map`), cell by cell as for curves: (1)
``samples`` interior points per cell and axis plus the grid lines (the error
vanishes at the nodes only), one call of surface and source (the same call
gives the grid's nodes), give each cell's sampled maximum; (2) the
``max_refined`` highest 8-neighbour local maxima at or above
``refine_fraction`` of the sampled maximum are refined on their
bracket (one sample spacing either side, clipped to the rectangle): a 13 x 13
lattice with its edges, shrunk to one lattice spacing around its best point,
until below 2e-2 of a cell on both axes (2 rounds, one call each); (3)
the certified maximum is the largest refined or sampled value or the node
residual. With 2 samples per axis a hump ``16 u^2 (1 - u)^2`` in each
direction is sampled at >= 60 % of its maximum, so a cell below
``refine_fraction = 0.5`` of the sampled maximum cannot hold the global one.

**Search** (:meth:`MapDesigner.design`), per placement pair: the model
``e = A (nt - 1)^-p + B (nr - 1)^-p`` (``p = 4``; 2 for paper and natural ends)
is fitted (non-negative least squares, relative residuals) to the certified
grids, from three 9-point probes; its cheapest grid for 0.8 ``tol`` is
certified, grown by the measured error ratio until one passes. Then the
frontier is walked: for ``nt`` from that grid outwards, the smallest ``nr``
beating the best node count (prediction alternating with bisection, each grid
certified), a direction stopping after ``patience`` successive ``nt`` that
cannot beat it. A grid is taken as failing without certification when a
certified failing grid has at least as many points on both axes. "Smallest" is
so exact on the scanned ``nt`` window if pass/fail is monotone in each axis
(nearly: moved points); the window's ends are a heuristic.

Its length: one search read together, the validated two-input source, the
cell-by-cell certificate and the frontier search with its error model, plus
the result types; split, each part would only serve the other.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import maximum_filter
from scipy.optimize import nnls
from scipy.spatial.transform import Rotation

from quatspline.design import placement as _place
from quatspline.design.placement import _relative
from quatspline.design.search import ToleranceNotMet
from quatspline.design.source import _ONE_SIDED, _RATE_STEP, check_range, check_tolerance
from quatspline.design.table import STRATEGIES, Designer
from quatspline.metrics import rotation_angle
from quatspline.surface import INNER_BOUNDARIES, OUTER_BOUNDARIES, QuaternionSurface

__all__ = ["AUTO_MAP_PLACEMENTS", "DEFAULT_MAP_MAX_N", "DesignMap", "MapCandidate",
           "MapCertificate", "MapDesigner", "certify_map", "design_map"]  # fmt: skip

#: Tried by ``placement="auto"`` (travel, rack), in this order (ties keep the earlier).
AUTO_MAP_PLACEMENTS = (
    ("constant-angle", "constant-angle"),
    ("uniform", "constant-angle"),
    ("constant-angle", "uniform"),
    ("uniform", "uniform"),
)
DEFAULT_MAP_MAX_N = 400  # points per axis
N_MIN = 4
_PROBE = 9
_LATTICE = 13  # points per axis and round of the bounded maximisation (edges included)
_XTOL = 2e-2  # stop when every bracket is below this fraction of its cell
_ORDER = {"paper": 2.0, "natural": 2.0}


class _Source2:
    """A validated source ``R(t, r)`` on a rectangle (mm); counts the points evaluated."""

    def __init__(self, function, travel_range, rack_range):
        if not callable(function):
            raise ValueError(f"source must be callable ((t, r) -> Rotation), got {function!r}")
        self._function = function
        self.t0, self.t1 = check_range(travel_range)
        try:
            self.r0, self.r1 = check_range(rack_range)
        except ValueError as exc:
            raise ValueError(str(exc).replace("travel range", "rack range")) from None
        self.quat(np.repeat([self.t0, self.t1], 2), np.tile([self.r0, self.r1], 2))  # corners

    def quat(self, t, r) -> np.ndarray:
        """Unit scalar-last quaternions ``(N, 4)`` at the pairs ``(t, r)`` (1-D, same length)."""
        t, r = np.broadcast_arrays(np.ravel(t).astype(float), np.ravel(r).astype(float))
        try:
            out = self._function(t, r)
        except Exception as exc:  # noqa: BLE001 - any failure means the range is not reachable
            raise ValueError(
                f"the source cannot be evaluated on the rectangle [{self.t0:g}, {self.t1:g}] x "
                f"[{self.r0:g}, {self.r1:g}] mm: {type(exc).__name__}: {exc}"
            ) from exc
        q = out.as_quat() if isinstance(out, Rotation) else np.asarray(out, dtype=float)
        if q.shape == (4,) and t.size == 1:
            q = q[None, :]
        if q.shape != (t.size, 4):
            raise ValueError(
                f"the source returned shape {q.shape} for {t.size} (travel, rack) pairs; expected "
                f"a Rotation of length {t.size} or an array of shape ({t.size}, 4) (x, y, z, w)"
            )
        norm = np.linalg.norm(q, axis=1)
        if not np.all(np.isfinite(q)) or np.any(norm == 0.0):
            raise ValueError("the source returned non-finite or zero quaternions")
        return q / norm[:, None]


@dataclass(frozen=True)
class MapCertificate:
    """The located maximum error of a map.

    Attributes
    ----------
    max_error : float
        The max angle error (rad).
    where : tuple of float
        Its ``(travel, rack)`` (mm).
    cell_max : ndarray, shape (nt - 1, nr - 1)
        Max error per cell (rad), refined where refined, else sampled.
    evaluations : int
        Pairs at which surface and source were compared.
    """

    max_error: float
    where: tuple
    cell_max: np.ndarray
    evaluations: int


@dataclass(frozen=True)
class MapCandidate:
    """One certified grid of the search: ``nt x nr`` points, its placements and max error.

    Attributes
    ----------
    nt, nr : int
        Travel and rack points.
    travel_placement, rack_placement : str
        Placement per axis.
    max_error : float
        Certified max angle error (rad).
    passed : bool
        Whether it met the tolerance.
    """

    nt: int
    nr: int
    travel_placement: str
    rack_placement: str
    max_error: float
    passed: bool


@dataclass(frozen=True)
class DesignMap:
    """A certified map design.

    Attributes
    ----------
    nt, nr : int
        Points on the travel and the rack axis.
    travel, rack : ndarray
        The grids (mm), range ends included.
    travel_placement, rack_placement : str
        Their placements (:data:`quatspline.design.table.STRATEGIES`).
    boundary : (str, str)
        End conditions (travel, rack) of :attr:`surface`.
    max_error : float
        Certified maximum error (rad) on the rectangle, ``<= tol``, at
        ``where`` = ``(travel, rack)`` (mm).
    surface : QuaternionSurface
        The fitted map.
    tol : float
        The tolerance designed for (rad).
    candidates : tuple of MapCandidate
        Every grid certified, in order.
    cell_max : ndarray, shape (nt - 1, nr - 1)
        Certified maximum error per cell (rad).
    """

    nt: int
    nr: int
    travel: np.ndarray
    rack: np.ndarray
    travel_placement: str
    rack_placement: str
    boundary: tuple
    max_error: float
    where: tuple
    surface: QuaternionSurface
    tol: float
    candidates: tuple
    cell_max: np.ndarray

    @property
    def nodes(self) -> int:
        """Grid nodes ``nt * nr``."""
        return self.nt * self.nr


def _subdivide(x: np.ndarray, samples: int) -> np.ndarray:
    """Grid points and ``samples`` equally spaced interior points per interval."""
    u = np.arange(samples + 1) / (samples + 1)
    inner = x[:-1, None] + np.diff(x)[:, None] * u[None, :]
    return np.clip(np.append(inner.ravel(), x[-1]), x[0], x[-1])


def _errors(surface, source, t, r) -> np.ndarray:
    return rotation_angle(_relative(surface(t, r).as_quat(), source.quat(t, r)))


def _cell_max(err: np.ndarray, k: int) -> np.ndarray:
    """Max of every ``(k + 1) x (k + 1)`` block with stride ``k`` (shared edges in both)."""
    win = np.lib.stride_tricks.sliding_window_view
    rows = win(err, k + 1, axis=0)[::k].max(axis=-1)
    return win(rows, k + 1, axis=1)[:, ::k].max(axis=-1)


def certify_map(surface, source, samples=2, refine_fraction=0.5, max_refined=12,
                _sampled=None) -> MapCertificate:  # fmt: skip
    """Certified maximum error of ``surface`` against ``source`` over the grid's rectangle.

    Parameters
    ----------
    surface : QuaternionSurface
        The fitted map (its ``travel`` and ``rack`` are the grid).
    source : callable or _Source2
        ``source(travel, rack) -> Rotation`` (1-D arrays of pairs, mm), or the
        validated source of :class:`MapDesigner`.
    samples : int
        Interior samples per cell and axis (>= 2).
    refine_fraction : float
        Local sampled maxima at or above this fraction of the global one are
        refined (0 < fraction <= 1), the ``max_refined`` highest of them.
    max_refined : int
        At most this many local maxima are refined (>= 1).

    Returns
    -------
    MapCertificate

    Raises
    ------
    ValueError
        For bad options, or a source as :func:`design_map` rejects.
    """
    if not isinstance(samples, int | np.integer) or samples < 2:
        raise ValueError(f"samples must be an integer >= 2, got {samples!r}")
    if not 0.0 < refine_fraction <= 1.0:
        raise ValueError(f"refine_fraction must be in (0, 1], got {refine_fraction!r}")
    if not isinstance(max_refined, int | np.integer) or max_refined < 1:
        raise ValueError(f"max_refined must be an integer >= 1, got {max_refined!r}")
    t, r = surface.travel, surface.rack
    if not isinstance(source, _Source2):
        source = _Source2(source, (t[0], t[-1]), (r[0], r[-1]))
    axes = (_subdivide(t, samples), _subdivide(r, samples))
    tt, rr = np.meshgrid(*axes, indexing="ij")
    q = source.quat(tt.ravel(), rr.ravel()) if _sampled is None else _sampled
    err = rotation_angle(_relative(surface(tt.ravel(), rr.ravel()).as_quat(), q))
    err = err.reshape(tt.shape)
    evaluations, cell = err.size, _cell_max(err, samples + 1)
    a, b = np.unravel_index(int(np.argmax(err)), err.shape)
    best, where = float(err[a, b]), (float(axes[0][a]), float(axes[1][b]))
    peak = maximum_filter(err, size=3, mode="constant", cval=-np.inf) == err
    ia, ib = np.nonzero(peak & (err >= refine_fraction * best) & (err > 0.0))
    keep = np.argsort(-err[ia, ib], kind="stable")[:max_refined]
    idx = np.column_stack([ia[keep], ib[keep]])  # (K, 2) sample indices of the peaks
    if idx.size:
        k = np.arange(idx.shape[0])
        x = np.column_stack([axes[d][idx[:, d]] for d in (0, 1)])
        lo = np.column_stack([axes[d][np.maximum(idx[:, d] - 1, 0)] for d in (0, 1)])
        hi = np.column_stack([axes[d][np.minimum(idx[:, d] + 1, axes[d].size - 1)] for d in (0, 1)])
        width = np.column_stack([np.diff(g)[_cells(g, x[:, d])] for d, g in enumerate((t, r))])
        found = err[idx[:, 0], idx[:, 1]]
        lin = np.linspace(0.0, 1.0, _LATTICE)
        lattice = np.stack(np.meshgrid(lin, lin, indexing="ij"), axis=-1).reshape(-1, 2)
        while np.max((hi - lo) / width) > _XTOL:
            q = lo[:, None, :] + (hi - lo)[:, None, :] * lattice[None]  # (K, 49, 2)
            e = _errors(surface, source, q[..., 0].ravel(), q[..., 1].ravel()).reshape(k.size, -1)
            evaluations += e.size
            j = np.argmax(e, axis=1)
            better = e[k, j] > found
            found, x = np.where(better, e[k, j], found), np.where(better[:, None], q[k, j], x)
            step = (hi - lo) / (_LATTICE - 1)
            lo, hi = np.maximum(x - step, lo), np.minimum(x + step, hi)
        np.maximum.at(cell, (_cells(t, x[:, 0]), _cells(r, x[:, 1])), found)
        m = int(np.argmax(found))
        if found[m] > best:
            best, where = float(found[m]), (float(x[m, 0]), float(x[m, 1]))
    if surface.residual > best:
        best, where = float(surface.residual), (float(t[0]), float(r[0]))
    return MapCertificate(best, where, cell, evaluations)


def _cells(grid, x):
    """Index of the grid interval holding each ``x``."""
    return np.clip(np.searchsorted(grid, x, side="right") - 1, 0, grid.size - 2)


class MapDesigner:
    """Designs maps of one source on one rectangle, caching every certified grid.

    :attr:`tried` lists every :class:`MapCandidate` certified by :meth:`design`.

    Parameters
    ----------
    source : callable
        ``source(travel, rack) -> Rotation`` (mm, broadcast).
    travel_range, rack_range : tuple of float
        The rectangle (mm).
    boundary : tuple of str, optional
        Travel and rack end conditions, as :func:`design_map`; a clamped travel end
        takes the source's travel rates by one-sided 5-point differences.
    max_n : int, optional
        Most points per axis.
    samples : int, optional
        Certification samples per cell and axis.

    Raises
    ------
    ValueError
        For bad parameters.
    """

    def __init__(self, source, travel_range, rack_range, boundary=("not-a-knot", "not-a-knot"),
                 max_n=DEFAULT_MAP_MAX_N, samples=2):  # fmt: skip
        if isinstance(max_n, bool) or not isinstance(max_n, int | np.integer) or max_n < N_MIN:
            raise ValueError(f"max_n must be an integer >= {N_MIN}, got {max_n!r}")
        if isinstance(boundary, str) or len(boundary) != 2:
            raise ValueError(f"boundary must be a pair (travel, rack), got {boundary!r}")
        bt = _check(boundary[0], OUTER_BOUNDARIES, "travel boundary")
        br = _check(boundary[1], INNER_BOUNDARIES, "rack boundary")
        self.source = s = _Source2(source, travel_range, rack_range)
        self.boundary, self.max_n, self.samples = (bt, br), int(max_n), int(samples)
        r_line, t_line = min(max(0.0, s.r0), s.r1), min(max(0.0, s.t0), s.t1)
        self._lines = (
            Designer(lambda t: s.quat(t, np.full(t.shape, r_line)), (s.t0, s.t1), max_n=self.max_n),
            Designer(lambda r: s.quat(np.full(r.shape, t_line), r), (s.r0, s.r1), max_n=self.max_n),
        )
        self._cache, self._points, self.tried = {}, {}, []

    def placement(self, axis: int, strategy: str, n: int) -> np.ndarray:
        """``n`` points (mm) of ``strategy`` on axis 0 (travel, line r = 0) or 1 (rack, t = 0)."""
        key, line = (axis, strategy, int(n)), self._lines[axis]
        if key not in self._points:
            if strategy == "uniform":
                x = _place.uniform(line.source, n)
            elif strategy == "constant-angle":
                x = _place.constant_angle(line.source, n, line.coordinate)
            elif strategy == "end-refined":
                x = _place.end_refined(line.source, n, line.coordinate)
            else:  # equidistributed, adaptive: from the line's certified 1-D tables
                x = line.placement(strategy, int(n), self.boundary[axis])
            self._points[key] = x
        return self._points[key]

    def _rates(self, rack: np.ndarray):
        s, bt = self.source, self.boundary[0]
        if bt != "clamped":
            return {}
        d, k = _RATE_STEP * (s.t1 - s.t0), np.arange(5.0)
        t = np.concatenate([s.t0 + d * k, s.t1 - d * k])
        q = s.quat(np.repeat(t, rack.size), np.tile(rack, t.size)).reshape(2, 5, rack.size, 4)
        out = []
        for end, sign in ((0, 1.0), (1, -1.0)):
            rel = Rotation.from_quat(_relative(q[end, :1], q[end]).reshape(-1, 4))
            phi = rel.as_rotvec().reshape(5, rack.size, 3)
            out.append(sign * np.tensordot(_ONE_SIDED, phi, axes=1) / d)
        return {"start_rates": out[0], "end_rates": out[1]}

    def grid(self, travel_placement: str, rack_placement: str, nt: int, nr: int):
        """``(travel, rack, surface, certificate)`` of the ``nt x nr`` grid (cached)."""
        key = (travel_placement, rack_placement, int(nt), int(nr))
        if key not in self._cache:
            t = self.placement(0, travel_placement, nt)
            r = self.placement(1, rack_placement, nr)
            k = self.samples + 1  # the nodes are every k-th sample of the certification
            ts, rs = _subdivide(t, self.samples), _subdivide(r, self.samples)
            tt, rr = np.meshgrid(ts, rs, indexing="ij")
            q = self.source.quat(tt.ravel(), rr.ravel())
            nodes = q.reshape(ts.size, rs.size, 4)[::k, ::k]
            surface = QuaternionSurface(t, r, nodes, boundary=self.boundary, **self._rates(r))
            cert = certify_map(surface, self.source, samples=self.samples, _sampled=q)
            self._cache[key] = (t, r, surface, cert)
        return self._cache[key]

    def design(self, tol, travel_placement, rack_placement, max_nodes=None, patience=2):
        """Smallest certified grid of the placements meeting ``tol`` (see the module docstring).

        Returns the best ``(nt, nr)`` found with fewer than ``max_nodes``
        nodes, or None if there is none (only with ``max_nodes``).
        """
        tol = check_tolerance(tol)
        _check(travel_placement, STRATEGIES, "travel placement")
        _check(rack_placement, STRATEGIES, "rack placement")
        p = (_ORDER.get(self.boundary[0], 4.0), _ORDER.get(self.boundary[1], 4.0))
        known: dict = {}

        def err(nt, nr):
            if (nt, nr) not in known:
                e = self.grid(travel_placement, rack_placement, nt, nr)[3].max_error
                known[nt, nr] = e
                self.tried.append(
                    MapCandidate(nt, nr, travel_placement, rack_placement, e, e <= tol)
                )
            return known[nt, nr]

        def fails(nt, nr):  # known to fail: a certified failure at least as large on both axes
            return any(a >= nt and b >= nr and e > tol for (a, b), e in known.items())

        for nt, nr in ((_PROBE, _PROBE), (2 * _PROBE - 1, _PROBE), (_PROBE, 2 * _PROBE - 1)):
            err(nt, nr)
        limit = math.inf if max_nodes is None else int(max_nodes)
        passing = [g for g, e in known.items() if e <= tol and g[0] * g[1] < limit]
        best = min(passing, key=lambda g: g[0] * g[1], default=None)
        g = _model_best(_fit(known, p), tol, p, self.max_n)
        for _ in range(8):  # the model's cheapest grid, grown after a failure, until one passes
            if best is not None or g is None or g[0] * g[1] >= limit:
                break
            if not fails(*g) and err(*g) <= tol:
                best = g
                break
            e = min(e for (a, b), e in known.items() if a >= g[0] and b >= g[1] and e > tol)
            f = 1.05 * (e / tol) ** (1.0 / min(p))
            g = tuple(min(self.max_n, max(n + 1, math.ceil(n * f))) for n in g)
        if best is None and max_nodes is None:
            big = min(self.max_n, 2 * max(a for a, _ in known), 2 * max(b for _, b in known))
            if err(big, big) > tol:
                e = min(known.values())
                raise ToleranceNotMet(
                    f"tol {tol:.3g} rad not met by any grid tried up to {big} x {big} points "
                    f"(max_n = {self.max_n}); best achieved: {e:.3g} rad",
                    tol, self.max_n, e, big,
                )  # fmt: skip
            best = (big, big)
        if best is not None:
            start, limit = best[0], best[0] * best[1]
        else:
            start = _PROBE if g is None else g[0]
        for step in (0, 1, -1):  # the frontier: ``start``, then outwards
            nt, misses = start + step, 0
            while N_MIN <= nt <= self.max_n and misses < patience:
                cap = min(((limit if best is None else best[0] * best[1]) - 1) // nt, self.max_n)
                nr = _smallest_nr(err, fails, known, tol, p, nt, cap) if cap >= N_MIN else None
                best, misses = (best, misses + 1) if nr is None else ((nt, nr), 0)
                if step == 0 or (cap < N_MIN and step == 1):
                    break
                nt += step
        return best


def _smallest_nr(err, fails, known, tol, p, nt, cap):
    """Smallest certified passing ``nr <= cap`` at ``nt``, or None."""
    lo = max([b for (a, b), e in known.items() if a >= nt and e > tol] + [N_MIN - 1])
    passing = [b for (a, b), e in known.items() if a == nt and e <= tol and b <= cap]
    hi = min(passing, default=None)
    if hi is None:
        if cap <= lo or fails(nt, cap) or err(nt, cap) > tol:
            return None
        hi = cap
    bisect = False
    while hi - lo > 1:
        model = _model_nr(_fit(known, p), tol, p, nt)
        n = (lo + hi) // 2 if bisect or model is None else min(max(model, lo + 1), hi - 1)
        bisect = not bisect
        if err(nt, n) <= tol:
            hi = n
        else:
            lo = n
    return hi


def _fit(known, p):
    """``(A, B)`` of ``e = A (nt - 1)^-p_t + B (nr - 1)^-p_r`` (nnls, relative residuals)."""
    g = np.array(list(known), dtype=float)
    e = np.array(list(known.values()))
    ok = e > 0
    if not ok.any():
        return 0.0, 0.0
    m = np.column_stack([(g[ok, 0] - 1.0) ** -p[0], (g[ok, 1] - 1.0) ** -p[1]]) / e[ok, None]
    return tuple(nnls(m, np.ones(int(ok.sum())))[0])


def _model_nr(ab, tol, p, nt):
    """Smallest ``nr`` the model passes at ``nt``, or None if no ``nr`` does."""
    a, b = ab
    rest = tol - a * (nt - 1.0) ** -p[0]
    if rest <= 0.0:
        return None
    return max(N_MIN, math.ceil(1.0 + (b / rest) ** (1.0 / p[1]))) if b > 0 else N_MIN


def _model_best(ab, tol, p, max_n):
    """The model's cheapest grid for ``0.8 tol`` (a margin), or None."""
    best = None
    for nt in range(N_MIN, max_n + 1):
        nr = _model_nr(ab, 0.8 * tol, p, nt)
        if nr is not None and nr <= max_n and (best is None or nt * nr < best[0] * best[1]):
            best = (nt, nr)
    return best


def _check(value, options, name):
    if value not in options:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}; got {value!r}")
    return value
def design_map(source, travel_range, rack_range, tol, placement="auto",
               boundary=("not-a-knot", "not-a-knot"), max_n=DEFAULT_MAP_MAX_N,
               samples=2) -> DesignMap:  # fmt: skip
    """The smallest tensor grid whose surface meets ``tol`` on the whole rectangle.

    Parameters
    ----------
    source : callable
        ``source(travel, rack) -> Rotation`` for two 1-D arrays of equal
        length (mm), e.g. ``model.rotation``; arrays of
        scalar-last quaternions ``(N, 4)`` are accepted too. It is called once
        per grid or sample set, never per point.
    travel_range, rack_range : (float, float)
        The rectangle ``[t0, t1] x [r0, r1]`` (mm); its edges are grid lines.
    tol : float
        Maximum angle error (rad) of the surface against the source.
    placement : "auto" or (str, str)
        Travel and rack placements (each one of
        :data:`quatspline.design.table.STRATEGIES`); ``"auto"`` tries
        :data:`AUTO_MAP_PLACEMENTS`, each later pair only below the best
        node count so far.
    boundary : (str, str)
        End conditions (travel, rack) of the surface, as
        :class:`~quatspline.QuaternionSurface`.
    max_n : int
        Largest number of points per axis.
    samples : int
        Interior samples per cell and axis of the certification.

    Returns
    -------
    DesignMap
        ``max_error <= tol``, certified by :func:`certify_map`; the fewest
        nodes ``nt * nr`` found by the search of the module docstring.

    Raises
    ------
    ValueError
        For ``tol`` not positive and finite, a range not finite and
        increasing, an unknown placement or boundary, a source that fails on
        the rectangle or returns the wrong shape or non-finite rotations;
        :class:`~quatspline.design.search.ToleranceNotMet` (a ValueError) if
        no grid within ``max_n`` points per axis meets ``tol``.
    """
    tol = check_tolerance(tol)
    if placement == "auto":
        pairs = AUTO_MAP_PLACEMENTS
    elif isinstance(placement, str) or len(placement) != 2:
        raise ValueError(f"placement must be 'auto' or a pair (travel, rack), got {placement!r}")
    else:
        _check(placement[0], STRATEGIES, "travel placement")
        _check(placement[1], STRATEGIES, "rack placement")
        pairs = (tuple(placement),)
    designer = MapDesigner(source, travel_range, rack_range, boundary, max_n, samples)
    best, failure = None, None
    for tp, rp in pairs:
        cap = None if best is None else best[1][0] * best[1][1]
        try:
            g = designer.design(tol, tp, rp, max_nodes=cap)
        except ToleranceNotMet as exc:
            failure = exc
            continue
        if g is not None and (best is None or g[0] * g[1] < cap):
            best = ((tp, rp), g)
    if best is None:
        raise failure
    (tp, rp), (nt, nr) = best
    t, r, surface, cert = designer.grid(tp, rp, nt, nr)
    return DesignMap(nt, nr, t, r, tp, rp, designer.boundary, cert.max_error, cert.where,
                     surface, tol, tuple(designer.tried), cert.cell_max)  # fmt: skip
