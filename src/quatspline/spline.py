r"""The interpolating non-uniform cubic B-spline quaternion curve.

Kim, Kim and Shin's cumulative B-spline quaternion curve (Houdek et al., eq. 8)

.. math:: Q(t) = q_{-1} \prod_{i=0}^{n} \left(q_{i-1}^{-1} q_i\right)^{\tilde B_i(t)}

on a non-uniform knot vector, with control points solved so that
:math:`Q(T_i) = Q_i` at the data times and one end condition at each end
(:func:`quatspline.fit.solve.solve`). Its length: one class, the documented
API (its docstring is the user's reference), with its two evaluation paths.
"""

from __future__ import annotations

import bisect
import functools
import math
import warnings

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from scipy.spatial.transform import Rotation

from quatspline import spline_file
from quatspline.basis import segment
from quatspline.basis.cumulative import KNOT_EXTENSIONS, cumulative_basis, extend_knots
from quatspline.basis.segment_table import (
    SegmentTable,
    evaluate_point,
    evaluate_point_jet,
    point_rows,
)
from quatspline.errors import ConvergenceError, CurveWarning
from quatspline.fit.end_conditions import BOUNDARIES
from quatspline.fit.interpolation_fast import link_vectors, relative_angles
from quatspline.fit.solve import solve
from quatspline.metrics import SWING_SAMPLES, arc_distance_point, curve_swing, refine_swing
from quatspline.rotations import quaternion, validation
from quatspline.rotations.scipy_rotations import from_unit_quat

__all__ = ["QuaternionBSpline", "SOLVERS", "BOUNDARIES"]

SOLVERS = ("fixed-point", "newton")
_DEFAULT_MAX_ITER = {"fixed-point": None, "newton": 50}  # None: adaptive sweep budget
_FRAMES = ("body", "space")
_CHUNK = 4096  # query points per block of the reference kernel
_SMALL_BATCH = 8  # up to this many query times: the Python-float path, point by point
_TOO_FAR = "query time too far beyond the data range: the extrapolated end polynomials overflow"
#: Max angle (rad) between an accepted curve and its data (or 10 tol if larger).
CURVE_TOL = 1e-12
#: A curve that swings more than this (rad), or half its largest data step, warns.
SWING_WARNING = np.radians(10.0)


class QuaternionBSpline:
    r"""Interpolate rotations with a C2 cumulative cubic B-spline on non-uniform knots.

    The curve is Kim-Kim-Shin's cumulative B-spline quaternion curve as used by
    Houdek, Verlinden and Hajžman for vehicle kinematics:

    .. math:: Q(t) = q_{i-1} \prod_{m=1}^{3} \exp\big(\tilde B_{i-1+m}(t)\, w_{i-1+m}\big),
              \qquad T_i \le t \le T_{i+1},

    with control points :math:`q_{-1}, \dots, q_n` (``n + 2`` of them for ``n``
    data points), links :math:`w_c` with :math:`q_c = q_{c-1} \exp(w_c)` and
    :math:`\tilde B_j` the cumulative order-4 B-spline of control point ``j``
    (support :math:`[T_{j-2}, T_{j+2}]`). The knot vector is the data times,
    extended by three knots at each end (``knot_extension``). The data steps
    are taken on the shortest arc, as scipy's RotationSpline does, so data
    given as ``q`` or ``-q`` yield the same curve. In the paper (and the
    ``"fixed-point"`` solver) every link is the shortest arc
    :math:`\log(q_{c-1}^{-1} q_c)`, ``|w_c| <= pi``; the formula holds for any
    link vector, and where the curve needs links beyond pi (large data steps,
    large knot-spacing ratios, random rotations) the Newton solver keeps them
    as free vectors (:attr:`links`). For uniform times the interpolation
    conditions reduce to the paper's eq. (12), weights 5/6 and 1/6.

    Parameters
    ----------
    times : array_like, shape (n,)
        Strictly increasing data times (any unit; travel in mm in this
        project), copied. Spacings must be normal floats; scaling or shifting
        the times does not change whether a fit succeeds.
    rotations : scipy.spatial.transform.Rotation or array_like, shape (n, 4)
        Data rotations; arrays are quaternions, scalar-last ``(x, y, z, w)``
        unless ``scalar_first``, and are normalised, like scipy.
    boundary : {"paper", "natural", "clamped", "not-a-knot"}
        End conditions. ``"paper"``: eq. (17) and (19),
        ``q_{-1} = Q_0 (Q_0^-1 Q_1)^-1``, ``q_n = Q_{n-1} (Q_{n-2}^-1 Q_{n-1})``;
        ``"natural"``: zero angular acceleration at both ends (the condition
        the paper's eq. 16 aims at); ``"clamped"``: angular velocities
        ``start_rate``, ``end_rate`` at the ends; ``"not-a-knot"``: angular
        jerk continuous at ``T_1`` and ``T_{n-2}`` (n >= 4).
    solver : {"newton", "fixed-point"}
        ``"newton"`` (default, every boundary): Newton's method on the Lie
        algebra with a banded solve per step and shortest-arc links; where it
        gives up (a link nears pi, or no step decreases the residual), Newton
        with free links (:mod:`quatspline.fit.free_links`: line search, then path
        following from geodesically scaled data, and for not-a-knot and
        clamped ends from the natural solution). ``"fixed-point"``: the
        paper's eq. (14), Gauss-Seidel sweeps from ``q_i = Q_i``
        (``boundary="paper"`` only), with a sweep budget from the measured
        contraction.
    start_rate, end_rate : array_like, shape (3,), optional
        Body-frame angular velocities (rad per unit of t) at ``T_0`` and
        ``T_{n-1}``, required with ``boundary="clamped"`` and only then.
    tol : float
        Convergence tolerance: the solve stops when the interpolation angles
        (rad) and the end-condition residuals (in units of the end spacing,
        relative to the size of their terms: scale-free) are all below it.
        A curve that interpolates to ``tol`` is not refused when its end
        residual stalls at the rounding floor (below 100 tol).
    max_iter : int, optional
        Newton steps (default 50, per stage) or fixed-point sweeps (default:
        adaptive, 1000 and then as many as the measured contraction needs).
    extrapolate : bool
        Evaluate beyond ``[T_0, T_{n-1}]`` by continuing the end segments'
        polynomials. If False (default), such query times raise ValueError;
        so do query times so far out that the polynomials overflow.
    knot_extension : {"repeat", "mirror"}
        How the three knots beyond each end are placed
        (:func:`quatspline.basis.cumulative.extend_knots`); "repeat" repeats the end
        spacing.
    scalar_first : bool
        For array ``rotations`` only, as scipy's ``Rotation.from_quat``:
        True reads ``(w, x, y, z)``. To check a table's convention, look at
        a near-identity data rotation (e.g. the design position): its
        ``|w| ~ 1`` sits in the last column for scalar-last data and in the
        first for scalar-first.

    Attributes
    ----------
    times : ndarray (n,)
        Read-only copy of the data times.
    knots : ndarray (n + 6,)
        ``T_{-3}, ..., T_{n+2}``.
    control_points : Rotation, length n + 2
        ``q_{-1}, ..., q_n``.
    links : ndarray (n + 1, 3)
        ``w_0, ..., w_n`` (rad); may exceed pi.
    iterations : int
        Fixed-point sweeps or Newton steps taken (over all stages).
    residual_history : list of float
        Convergence measure after each iteration, index 0 the initial guess
        (rad; fixed point: the max interpolation angle).
    residual : float
        Max angle (rad) between the evaluated curve ``s(T_i)`` and ``Q_i``.
    max_swing : float
        How far the curve wanders between its data (rad): the largest angle,
        over all intervals, between a point of the curve and the nearest point
        of the shortest arc joining that interval's two data rotations
        (:func:`quatspline.metrics.curve_swing`; 15 samples per interval, the
        peaks refined by bounded maximisation: within 0.1 % of the true
        maximum on random curves, a lower bound). A tame fit of smooth data
        swings by a small fraction of its data steps; a fit that swings by
        more than max(10 degrees, half the largest data step) comes with a
        :class:`~quatspline.CurveWarning` naming the interval.
    converged : bool
        True: a solver that does not reach ``tol``, or a curve that misses the
        data by more than ``max(10 tol, 1e-12)`` rad when evaluated, raises
        :class:`~quatspline.ConvergenceError` (with its iterations, residual,
        history and what to try) instead of returning a curve.
    metadata : dict
        Free-form information stored by :meth:`save` and restored by
        :meth:`load` (empty for a new fit).

    Notes
    -----
    Angular rates follow scipy's :class:`~scipy.spatial.transform.RotationSpline`:
    ``s(t, 1)`` is the angular velocity in the **body** frame by default,
    :math:`\dot R = R [\omega]_\times`; ``frame="space"`` gives
    :math:`R\omega`. Order 2 is the time derivative of that vector in the same
    frame (angular acceleration), order 3 the second derivative (jerk).
    A single query time, or up to 8, takes a path on Python floats (the
    same formulas; a simulation's per-step look-up).

    Examples
    --------
    >>> import numpy as np
    >>> from scipy.spatial.transform import Rotation
    >>> from quatspline import QuaternionBSpline
    >>> t = np.array([0.0, 1.0, 3.0, 4.0])
    >>> angles = [[0, 0, 0], [10, 0, 5], [30, 10, 0], [45, 5, 5]]
    >>> r = Rotation.from_euler("xyz", angles, degrees=True)
    >>> s = QuaternionBSpline(t, r)
    >>> bool(s.residual < 1e-13)
    True
    """

    def __init__(
        self,
        times,
        rotations,
        boundary: str = "paper",
        solver: str = "newton",
        start_rate=None,
        end_rate=None,
        tol: float = 1e-14,
        max_iter: int | None = None,
        extrapolate: bool = False,
        knot_extension: str = "repeat",
        scalar_first: bool = False,
    ):
        validation.choice(boundary, BOUNDARIES, "boundary")
        validation.choice(solver, SOLVERS, "solver")
        validation.choice(knot_extension, KNOT_EXTENSIONS, "knot_extension")
        min_points = 4 if boundary == "not-a-knot" or knot_extension == "mirror" else 2
        t = validation.times_array(times, min_points)
        data = validation.quaternions(
            rotations, t.size, validation.flag(scalar_first, "scalar_first")
        )
        extrapolate = validation.flag(extrapolate, "extrapolate")
        if solver == "fixed-point" and boundary != "paper":
            raise ValueError(
                f"solver='fixed-point' (the paper's eq. 14) supports only boundary='paper', "
                f"not {boundary!r}; use solver='newton' for it"
            )
        if boundary == "clamped":
            if start_rate is None or end_rate is None:
                raise ValueError("boundary='clamped' needs both start_rate and end_rate")
            start_rate = validation.rate(start_rate, "start_rate")
            end_rate = validation.rate(end_rate, "end_rate")
        elif start_rate is not None or end_rate is not None:
            raise ValueError(
                f"start_rate and end_rate apply only to boundary='clamped', not {boundary!r}"
            )
        self.tol = validation.positive_float(tol, "tol")
        self.max_iter = (
            _DEFAULT_MAX_ITER[solver]
            if max_iter is None
            else validation.positive_int(max_iter, "max_iter")
        )
        self.boundary, self.solver, self.extrapolate = boundary, solver, extrapolate
        self.knot_extension = knot_extension
        self.start_rate, self.end_rate = start_rate, end_rate
        t.setflags(write=False)
        data.setflags(write=False)
        self.times, self._data = t, data
        self.metadata: dict = {}
        self.knots = extend_knots(t, knot_extension)
        self.knots.setflags(write=False)
        self._coeffs = cumulative_basis(self.knots)
        self._h = np.diff(t)
        result = solve(
            data,
            self._coeffs,
            self._h,
            boundary,
            solver,
            (start_rate, end_rate),
            self.tol,
            self.max_iter,
        )
        self.iterations = result.iterations
        self.residual_history = result.history
        self.converged = result.converged
        self._set_state(result.controls, result.links)
        # Max angle between s(T_i) (the fast evaluation path) and Q_i.
        curve = np.empty((t.size, 4))
        self._fast.evaluate(t, 0, curve)
        self.residual = float(np.max(relative_angles(curve, data)))
        if not self.residual <= max(10.0 * self.tol, CURVE_TOL):
            raise ConvergenceError(
                f"the solved curve misses the data by {self.residual:.3g} rad at the data "
                f"times (solver {solver!r}, boundary {boundary!r}); the equations were solved "
                "but the evaluated curve does not interpolate: the data are too coarse for a "
                "stable curve",
                iterations=self.iterations,
                residual=self.residual,
                history=self.residual_history,
            )
        # Only intervals whose bound exceeds the limit can swing past it: sample those.
        bounds = segment.swing_bounds(self._coeffs, self._links)
        limit = SWING_WARNING
        if float(np.max(bounds)) > limit:  # else no need for the data steps
            limit = max(limit, 0.5 * float(np.max(relative_angles(data[:-1], data[1:]))))
        suspects = np.flatnonzero(bounds > limit)
        swing, interval = self._swing_of(suspects.tolist(), limit) if suspects.size else (0.0, 0)
        if swing > limit:
            warnings.warn(
                f"the fitted curve swings {swing:.3g} rad ({np.degrees(swing):.0f} degrees) away "
                f"from the shortest arc between data points {interval} and {interval + 1} "
                f"(times {t[interval]:.6g}, {t[interval + 1]:.6g}); more than "
                f"{np.degrees(limit):.0f} degrees, max(10 degrees, half the largest data step). "
                "It interpolates, but oscillates between the data: consider more or merged "
                "points, a smoother placement (neighbouring spacings of similar size), or "
                "boundary='natural'",
                CurveWarning,
                stacklevel=2,
            )

    def _set_state(self, controls: np.ndarray, links: np.ndarray | None, exact=False) -> None:
        # Controls q_{-1}..q_n and links w_0..w_n; links None: shortest arcs of the
        # controls. ``exact``: take both as given (a loaded file), no normalising.
        q = np.array(controls, dtype=float)
        if not exact:
            q /= np.sqrt(np.sum(q * q, axis=1))[:, None]
        if links is None:
            q = quaternion.continuous_signs(q)
            links = link_vectors(q)
        links = np.array(links, dtype=float)
        self._controls, self._links = q, links
        self._fast = SegmentTable.from_controls(self.times, self._coeffs, q, links)
        for name in ("_rows", "_seg_prev", "_seg_links", "_seg_theta2", "_swing"):
            self.__dict__.pop(name, None)  # derived from the controls when first used

    # Read-only views for the reference kernel: segment i uses q_{i-1} (array
    # position i) and links i, i+1, i+2.
    @functools.cached_property
    def _seg_prev(self) -> np.ndarray:
        return self._controls[: self._h.size]

    @functools.cached_property
    def _seg_links(self) -> np.ndarray:
        return sliding_window_view(self._links, 3, axis=0).transpose(0, 2, 1)

    @functools.cached_property
    def _seg_theta2(self) -> np.ndarray:
        return sliding_window_view(quaternion.dot3(self._links, self._links), 3)

    def save(self, path, metadata: dict | None = None) -> None:
        """Write the spline to a JSON file (format: :mod:`quatspline.spline_file`).

        ``metadata`` (JSON values) is stored verbatim under ``"metadata"`` and
        comes back as :attr:`metadata` after :meth:`load`; None keeps the
        spline's own :attr:`metadata`.
        """
        spline_file.write(self, path, metadata)

    @classmethod
    def load(cls, path) -> QuaternionBSpline:
        """Read a spline written by :meth:`save`; it evaluates bit-identically, unsolved.

        Raises ValueError for a corrupt file or one written by a newer format
        version.
        """
        doc = spline_file.read(path)
        self = cls.__new__(cls)
        try:
            validation.choice(doc["boundary"], BOUNDARIES, "boundary")
            validation.choice(doc["solver"], SOLVERS, "solver")
            validation.choice(doc["knot_extension"], KNOT_EXTENSIONS, "knot_extension")
            t = validation.times_array(doc["times"], 2)
        except ValueError as err:
            raise ValueError(f"{path}: spline file: {err}") from None
        knots = extend_knots(t, doc["knot_extension"])
        if not np.array_equal(knots, doc["knots"]):
            raise ValueError(f"{path}: spline file knots do not follow from its times")
        self.boundary, self.solver = doc["boundary"], doc["solver"]
        self.extrapolate, self.knot_extension = doc["extrapolate"], doc["knot_extension"]
        self.start_rate, self.end_rate = doc["start_rate"], doc["end_rate"]
        self.tol, self.max_iter = doc["tol"], doc["max_iter"]
        data = doc["quaternions"]
        t.setflags(write=False)
        data.setflags(write=False)
        knots.setflags(write=False)
        self.times, self._data, self.knots = t, data, knots
        self._coeffs = cumulative_basis(knots)
        self._h = np.diff(t)
        self.iterations, self.residual = doc["iterations"], doc["residual"]
        self.residual_history, self.converged = doc["residual_history"], doc["converged"]
        self.metadata = doc["metadata"]
        self._set_state(doc["controls"], doc["links"], exact=True)
        return self

    def _quaternions_at(self, tq) -> np.ndarray:
        """Unit quaternions (m, 4) at times inside the range, the fast path, no checks."""
        out = np.empty((tq.size, 4))
        self._fast.evaluate(tq, 0, out)
        return out

    def _swing_of(self, intervals, limit=0.0) -> tuple[float, int]:
        """:func:`~quatspline.metrics.curve_swing` on a few intervals, on Python floats.

        Only peaks near or above ``limit`` (rad) are refined: where the samples stay
        below 0.8 of it, their maximum is returned.
        """
        # Only these segments' rows as floats (the whole table would cost O(n)).
        rows = point_rows(self._fast, intervals)
        ends = self._data[intervals].tolist(), self._data[np.add(intervals, 1)].tolist()
        starts, stops = self.times[intervals].tolist(), self.times[np.add(intervals, 1)].tolist()
        rows_of = list(zip(rows, *ends, starts, stops, strict=True))

        def distance(which, uu):
            out = np.empty(np.shape(uu))
            pairs = zip(np.asarray(which).tolist(), np.asarray(uu).tolist(), strict=True)
            for a, (i, u_row) in enumerate(pairs):
                g, p, r, t0, t1 = rows_of[i]
                for b, u in enumerate(u_row):
                    out[a, b] = arc_distance_point(evaluate_point(g, t0 + (t1 - t0) * u, 0), p, r)
            return out

        fractions = [k / SWING_SAMPLES for k in range(1, SWING_SAMPLES)]
        sampled = distance(np.arange(len(intervals)), [fractions] * len(intervals))
        swing, row = refine_swing(sampled, distance, floor=limit)
        return swing, intervals[row]

    @functools.cached_property
    def _swing(self) -> tuple[float, int]:
        return curve_swing(self.times, self._data, self._quaternions_at)

    @property
    def max_swing(self) -> float:
        """Largest angle (rad) between the curve and its data arcs (see the class docstring)."""
        return self._swing[0]

    @property
    def links(self) -> np.ndarray:
        """Link vectors ``w_0, ..., w_n`` (n + 1, 3), rad: ``q_c = q_{c-1} exp(w_c)``.

        Free links (Newton's fallback) may be longer than pi; then the
        control points alone do not define the curve.
        """
        return self._links.copy()

    @property
    def control_points(self) -> Rotation:
        """Control rotations ``q_{-1}, ..., q_n`` (n + 2 of them)."""
        return Rotation.from_quat(self._controls)

    def __len__(self) -> int:
        return self.times.size

    def __call__(self, t, order: int = 0, frame: str = "body"):
        """Evaluate the curve or its angular derivatives.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Query times, inside ``[T_0, T_{n-1}]`` unless ``extrapolate``.
        order : {0, 1, 2, 3}
            0: rotations; 1: angular velocity (rad per unit t); 2: angular
            acceleration; 3: angular jerk.
        frame : {"body", "space"}
            Frame of the angular derivatives (ignored for ``order=0``); body,
            as scipy's RotationSpline, by default.

        Returns
        -------
        Rotation or ndarray
            A Rotation (single for scalar ``t``) for ``order=0``, else an
            array of shape (N, 3) or (3,).
        """
        order = validation.order(order)
        if frame != "body":
            validation.choice(frame, _FRAMES, "frame")
        fast = order == 0 or (order == 1 and frame == "body")
        if fast or (order == 2 and frame == "body"):
            # One or a few query times: Python floats, point by point (order 2 too).
            if type(t) is float or type(t) is int:
                return self._point(float(t), order)
            arr = np.asarray(t)
            if arr.dtype.kind in "fiu":
                if arr.ndim == 0:
                    return self._point(float(arr), order)
                if arr.ndim == 1 and 0 < arr.size <= _SMALL_BATCH:
                    out = np.array([self._point_values(x, order) for x in arr.tolist()])
                    return from_unit_quat(out) if order == 0 else out
        tq = validation.query_times(t, self.times[0], self.times[-1], self.extrapolate)
        scalar = tq.ndim == 0
        tq = np.atleast_1d(tq)
        out = np.empty((tq.size, 4 if order == 0 else 3))
        # Far extrapolation may overflow the end polynomials: refused below.
        with np.errstate(over="ignore", invalid="ignore"):
            if fast:
                self._fast.evaluate(tq, order, out)
            else:
                self._evaluate_generic(tq, order, frame, out)
        if self.extrapolate and not np.all(np.isfinite(out)):
            raise ValueError(_TOO_FAR)
        if order == 0:
            return from_unit_quat(out[0] if scalar else out)
        return out[0] if scalar else out

    def point_jet(self, x: float) -> tuple:
        """Quaternion, body rate and its derivative at one time ``x``: three lists of floats.

        The scalar fast path of orders 0, 1 and 2 at once
        (:func:`~quatspline.basis.segment_table.evaluate_point_jet`); checks
        the range like :meth:`__call__`. Quaternion scalar-last, rates body
        frame per unit of t and its square.
        """
        seg = self._point_segment(x)
        try:
            out = evaluate_point_jet(self._rows[seg], x)
        except (ValueError, OverflowError):  # math.sin(inf): the polynomials overflowed
            raise ValueError(_TOO_FAR) from None
        if not all(math.isfinite(v) for part in out for v in part):
            raise ValueError(_TOO_FAR)
        return out

    def _point_segment(self, x: float) -> int:
        times = self._times_list
        if not times[0] <= x <= times[-1]:
            if not self.extrapolate or not math.isfinite(x):
                validation.query_times(x, self.times[0], self.times[-1], self.extrapolate)
        return min(max(bisect.bisect_right(times, x) - 1, 0), len(times) - 2)

    def _point_values(self, x: float, order: int) -> list:
        """Quaternion, body rate or its derivative at one time (Python floats; checks the range)."""
        seg = self._point_segment(x)
        try:
            out = evaluate_point(self._rows[seg], x, order)
        except (ValueError, OverflowError):  # math.sin(inf): the polynomials overflowed
            raise ValueError(_TOO_FAR) from None
        if not all(map(math.isfinite, out)):
            raise ValueError(_TOO_FAR)
        return out

    def _point(self, x: float, order: int):
        out = self._point_values(x, order)
        if order == 0:
            return from_unit_quat(out)
        return np.array(out)

    @functools.cached_property
    def _rows(self) -> list:
        return point_rows(self._fast)

    @functools.cached_property
    def _times_list(self) -> list:
        return self.times.tolist()

    def _evaluate_generic(self, tq, order, frame, out, seg=None):
        # Reference kernel (all orders, both frames), block by block. ``seg``
        # forces the segment of each point (u may then lie outside [0, 1]).
        seg = self._fast.segments(tq) if seg is None else np.asarray(seg)
        for lo in range(0, tq.size, _CHUNK):
            sl = slice(lo, lo + _CHUNK)
            s = seg[sl]
            h = self._h[s]
            u = (tq[sl] - self.times[s]) / h
            beta = segment.basis_derivatives(self._coeffs[s], u, h, max(order, 0))
            quat, derivs = segment.evaluate(
                self._seg_prev[s],
                self._seg_links[s],
                self._seg_theta2[s],
                beta,
                order,
                rotation=order == 0 or frame == "space",
            )
            if order == 0:
                out[sl] = quat
                continue
            if frame == "space":
                derivs = segment.to_space_frame(quat, derivs)
            out[sl] = derivs[order - 1]
