"""Design of a look-up table for a tolerance: strategy, end conditions, size.

:class:`Designer` holds one source on one travel range and caches every
certified candidate, so designs for several tolerances, strategies and end
conditions share their work; :func:`design_table` is the one-call front end.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from quatspline.design import placement
from quatspline.design.certify import Certificate, certify_max_error
from quatspline.design.search import ToleranceNotMet, smallest_n
from quatspline.design.source import Source, check_tolerance
from quatspline.fit.end_conditions import BOUNDARIES
from quatspline.spline import QuaternionBSpline

__all__ = [
    "AUTO_BOUNDARIES",
    "AUTO_STRATEGIES",
    "DEFAULT_MAX_N",
    "STRATEGIES",
    "DesignTable",
    "Designer",
    "design_table",
]

#: Point placements, see :mod:`quatspline.design.placement`.
STRATEGIES = ("uniform", "constant-angle", "end-refined", "equidistributed", "adaptive")
#: Tried by ``strategy="auto"`` in this order (the external anchor ``adaptive`` is
#: not: ``auto`` gives the same answer with or without python-adaptive installed).
AUTO_STRATEGIES = ("equidistributed", "end-refined", "constant-angle", "uniform")
#: Tried by ``boundary="auto"`` in this order (ties keep the earlier).
AUTO_BOUNDARIES = ("clamped", "not-a-knot", "natural", "paper")
#: Largest table the search tries (``max_n``) unless told otherwise.
DEFAULT_MAX_N = 5000
N_MIN = 4  # smallest table (not-a-knot needs 4 points)
EQUIDISTRIBUTION_STEPS = 4  # at most, per table
EQUIDISTRIBUTED_SPREAD = 1.5  # max / min interval error at which the iteration stops
# Error order in n assumed by the search before it measures one: the paper's
# ends converge at second order (end intervals), the others at fourth.
_ORDER_GUESS = {"paper": 2.0, "natural": 2.0}


@dataclass(frozen=True)
class DesignTable:
    """A certified look-up table.

    Attributes
    ----------
    travel : ndarray, shape (n,)
        Strictly increasing table travels (mm), both range ends included.
    rotations : Rotation, length n
        The source at ``travel``.
    spline : QuaternionBSpline
        The table's fitted curve (Newton solver, end conditions ``boundary``).
    max_error : float
        Certified maximum angle (rad) between spline and source on the range
        (:func:`quatspline.design.certify.certify_max_error`); ``<= tol``.
    argmax : float
        Travel (mm) of that maximum.
    strategy, boundary : str
        Placement and end conditions.
    tol : float
        The tolerance designed for (rad).
    history : dict
        Every ``n`` the search certified -> its max error (rad).
    interval_max : ndarray, shape (n - 1,)
        Certified max error per interval (rad).
    """

    travel: np.ndarray
    rotations: Rotation
    spline: QuaternionBSpline
    max_error: float
    argmax: float
    strategy: str
    boundary: str
    tol: float
    history: dict = field(default_factory=dict)
    interval_max: np.ndarray | None = None

    @property
    def n(self) -> int:
        """Number of table points."""
        return int(self.travel.size)


@dataclass(frozen=True)
class _Candidate:
    travel: np.ndarray
    quat: np.ndarray
    spline: QuaternionBSpline
    certificate: Certificate


def _check_choice(value, options, name):
    if value not in options:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}; got {value!r}")
    return value


class Designer:
    """Designs tables of one source on one travel range, caching every candidate.

    Parameters
    ----------
    source : callable
        ``source(travel) -> Rotation`` (or ``(N, 4)`` scalar-last quaternions),
        travel a 1-D array in mm; e.g. ``model.rotation``.
    travel_range : (float, float)
        ``(t0, t1)`` in mm.
    rate : callable, optional
        Exact body-frame angular velocity ``rate(travel) -> (N, 3)`` in rad/mm
        (e.g. ``model.angular_velocity``): end rates of the clamped end
        condition and the Newton steps of the constant-angle points. Without it,
        accurate differences of the source.
    max_n : int
        Largest table considered; a tolerance that needs more raises
        :class:`~quatspline.design.search.ToleranceNotMet` (a ValueError).
    samples : int
        Interior samples per interval of the certification.
    """

    def __init__(self, source, travel_range, rate=None, max_n=DEFAULT_MAX_N, samples=8):
        if isinstance(max_n, bool) or not isinstance(max_n, int | np.integer) or max_n < N_MIN:
            raise ValueError(f"max_n must be an integer >= {N_MIN}, got {max_n!r}")
        self.source = Source(source, travel_range, rate)
        self.rate, self.max_n, self.samples = rate, int(max_n), int(samples)
        self._coordinate = None
        self._end_rates = None
        self._adaptive = None
        self._cache: dict[tuple[str, str, int], _Candidate] = {}

    # ------------------------------------------------------------- pieces
    @property
    def coordinate(self) -> placement.AngleCoordinate:
        """Cumulative angle of the source (computed once)."""
        if self._coordinate is None:
            self._coordinate = placement.AngleCoordinate(self.source)
        return self._coordinate

    def end_rates(self):
        """Body-frame end rates (rad/mm) for the clamped end condition (computed once)."""
        if self._end_rates is None:
            self._end_rates = self.source.end_rates()
        return self._end_rates

    def fit(self, travel, quat, boundary) -> QuaternionBSpline:
        """The table's spline (Newton solver; clamped ends use the source's rates)."""
        kw = {}
        if boundary == "clamped":
            kw["start_rate"], kw["end_rate"] = self.end_rates()
        return QuaternionBSpline(
            travel, Rotation.from_quat(quat), boundary=boundary, solver="newton", **kw
        )

    def _certified(self, travel, boundary) -> _Candidate:
        quat = self.source.quat(travel)
        spline = self.fit(travel, quat, boundary)
        cert = certify_max_error(spline, self.source, samples=self.samples)
        return _Candidate(travel, quat, spline, cert)

    def placement(self, strategy, n, boundary="paper") -> np.ndarray:
        """Travels (mm) of an ``n``-point table (``equidistributed`` depends on ``boundary``)."""
        return self.candidate(strategy, boundary, n).travel

    def candidate(self, strategy, boundary, n) -> _Candidate:
        """The certified ``n``-point table of ``strategy`` with ``boundary`` (cached)."""
        key = (strategy, boundary, int(n))
        if key not in self._cache:
            self._cache[key] = self._build(strategy, boundary, int(n))
        return self._cache[key]

    def _build(self, strategy, boundary, n) -> _Candidate:
        src = self.source
        if strategy == "uniform":
            return self._certified(placement.uniform(src, n), boundary)
        if strategy == "constant-angle":
            travel = placement.constant_angle(src, n, self.coordinate, rate=self.rate)
            return self._certified(travel, boundary)
        if strategy == "end-refined":
            return self._certified(placement.end_refined(src, n, self.coordinate), boundary)
        if strategy == "adaptive":
            if self._adaptive is None:
                self._adaptive = placement.AdaptiveSampler(src)
            return self._certified(self._adaptive(n), boundary)
        return self._equidistributed(boundary, n)

    def _equidistributed(self, boundary, n) -> _Candidate:
        # From the density measured on the nearest equidistributed table already
        # built (else the constant-angle table), move the points by the measured
        # per-interval errors; keep the best certified iterate. Stop early once
        # the interval errors are within a factor EQUIDISTRIBUTED_SPREAD.
        order = _ORDER_GUESS.get(boundary, 4.0)
        near = [m for (s, b, m) in self._cache if s == "equidistributed" and b == boundary]
        if near:
            ref = self._cache[("equidistributed", boundary, min(near, key=lambda m: abs(m - n)))]
            travel = placement.equidistribute(ref.travel, ref.certificate.interval_max, order, n=n)
            best = cand = self._certified(travel, boundary)
        else:
            best = cand = self.candidate("constant-angle", boundary, n)
        for _ in range(EQUIDISTRIBUTION_STEPS):
            err = cand.certificate.interval_max
            if float(err.max()) <= EQUIDISTRIBUTED_SPREAD * float(err.min()):
                break
            travel = placement.equidistribute(cand.travel, err, order)
            if np.any(np.diff(travel) <= 0.0):
                break
            cand = self._certified(travel, boundary)
            if cand.certificate.max_error < best.certificate.max_error:
                best = cand
        return best

    # ------------------------------------------------------------- design
    def design(self, tol, strategy, boundary, max_n=None) -> DesignTable:
        """Smallest certified table of ``strategy`` and ``boundary`` meeting ``tol`` (rad)."""
        tol = check_tolerance(tol)
        _check_choice(strategy, STRATEGIES, "strategy")
        _check_choice(boundary, BOUNDARIES, "boundary")
        cap = self.max_n if max_n is None else int(max_n)

        def evaluate(n):
            c = self.candidate(strategy, boundary, n)
            return c.certificate.max_error, c

        known = {
            n: c.certificate.max_error
            for (s, b, n), c in self._cache.items()
            if s == strategy and b == boundary
        }
        start = _start_from(known, tol) or 17
        n, cand, history = smallest_n(
            evaluate,
            tol,
            N_MIN,
            cap,
            n_start=start,
            order=_ORDER_GUESS.get(boundary, 4.0),
            what=f" (strategy {strategy!r}, boundary {boundary!r})",
        )
        return DesignTable(
            travel=cand.travel,
            rotations=Rotation.from_quat(cand.quat),
            spline=cand.spline,
            max_error=cand.certificate.max_error,
            argmax=cand.certificate.argmax,
            strategy=strategy,
            boundary=boundary,
            tol=tol,
            history=dict(sorted(history.items())),
            interval_max=cand.certificate.interval_max,
        )

    def best(self, tol, strategies=AUTO_STRATEGIES, boundaries=AUTO_BOUNDARIES) -> DesignTable:
        """Fewest points over ``strategies`` x ``boundaries`` (ties keep the earlier).

        After the first design, each further combination is first certified at
        one point fewer than the best so far and skipped if that fails.
        """
        tol = check_tolerance(tol)
        best, failures = None, []
        for boundary in boundaries:
            for strategy in strategies:
                cap = self.max_n if best is None else best.n - 1
                if cap < N_MIN:
                    return best
                if best is not None:
                    if self.candidate(strategy, boundary, cap).certificate.max_error > tol:
                        continue
                try:
                    table = self.design(tol, strategy, boundary, max_n=cap)
                except ToleranceNotMet as exc:
                    failures.append(exc)
                    continue
                best = table
        if best is None:
            worst = min(failures, key=lambda e: e.best_error)
            raise ToleranceNotMet(
                f"tol {tol:.3g} rad needs more than max_n = {self.max_n} points with every "
                f"strategy and boundary tried; best achieved: {worst.best_error:.3g} rad at "
                f"n = {worst.best_n}",
                tol,
                self.max_n,
                worst.best_error,
                worst.best_n,
            )
        return best


def _start_from(known: dict, tol: float):
    """A first candidate from earlier certified tables of the same design, if any."""
    if not known:
        return None
    passing = [n for n, e in known.items() if e <= tol]
    failing = [n for n, e in known.items() if e > tol]
    if failing and passing:
        return max(failing) + 1 if max(failing) + 1 < min(passing) else min(passing)
    return min(passing) if passing else max(failing)


def design_table(
    source,
    travel_range,
    tol,
    strategy="auto",
    boundary="auto",
    rate=None,
    max_n=DEFAULT_MAX_N,
) -> DesignTable:
    """The smallest look-up table whose spline meets ``tol`` everywhere on the range.

    Parameters
    ----------
    source : callable
        ``source(travel) -> Rotation`` for a 1-D travel array (mm), e.g.
        ``model.rotation``; scalar-last ``(N, 4)``
        quaternion arrays are accepted too.
    travel_range : (float, float)
        ``(t0, t1)`` in mm; both are table points.
    tol : float
        Maximum angle error (rad) of the table's spline against the source.
    strategy : {"auto", "uniform", "constant-angle", "end-refined", "equidistributed", "adaptive"}
        Point placement; ``"auto"`` tries :data:`AUTO_STRATEGIES`.
    boundary : {"auto", "paper", "natural", "clamped", "not-a-knot"}
        End conditions of the spline; ``"auto"`` tries :data:`AUTO_BOUNDARIES`.
    rate : callable, optional
        Exact body-frame angular velocity (rad/mm), e.g. ``model.angular_velocity``.
    max_n : int
        Largest table allowed.

    Returns
    -------
    DesignTable
        ``max_error <= tol``, certified (see :mod:`quatspline.design.certify`).

    Raises
    ------
    ValueError
        For ``tol <= 0`` or NaN, an unknown strategy or boundary, a range the
        source cannot evaluate, a source returning the wrong shape;
        :class:`~quatspline.design.search.ToleranceNotMet` (a ValueError) if
        ``tol`` needs more than ``max_n`` points, with the best error achieved.
    """
    tol = check_tolerance(tol)
    if strategy != "auto":
        _check_choice(strategy, STRATEGIES, "strategy")
    if boundary != "auto":
        _check_choice(boundary, BOUNDARIES, "boundary")
    designer = Designer(source, travel_range, rate=rate, max_n=max_n)
    strategies = AUTO_STRATEGIES if strategy == "auto" else (strategy,)
    boundaries = AUTO_BOUNDARIES if boundary == "auto" else (boundary,)
    if len(strategies) == 1 and len(boundaries) == 1:
        return designer.design(tol, strategy, boundary)
    return designer.best(tol, strategies, boundaries)
