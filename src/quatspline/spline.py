r"""The interpolating non-uniform cubic B-spline quaternion curve.

Kim, Kim and Shin's cumulative B-spline quaternion curve (Houdek et al., eq. 8)

.. math:: Q(t) = q_{-1} \prod_{i=0}^{n} \left(q_{i-1}^{-1} q_i\right)^{\tilde B_i(t)}

on a non-uniform knot vector, with control points solved so that
:math:`Q(T_i) = Q_i` at the data times and one end condition at each end.
"""

from __future__ import annotations

import bisect
import functools
import math
import warnings

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from scipy.spatial.transform import Rotation

from quatspline import (
    _fasteval,
    _fastfit,
    _freelink,
    _kernel,
    _quat,
    _rotation,
    _sweep,
    _validate,
    spline_file,
)
from quatspline._fasteval import SegmentTable
from quatspline.basis import (
    KNOT_EXTENSIONS,
    cumulative_basis,
    extend_knots,
    interpolation_weights,
)
from quatspline.boundary import BOUNDARIES, EndCondition
from quatspline.errors import ConvergenceError, CurveWarning
from quatspline.solvers import SolveResult, fixed_point, newton

__all__ = ["QuaternionBSpline", "SOLVERS", "BOUNDARIES"]

SOLVERS = ("fixed-point", "newton")
_DEFAULT_MAX_ITER = {"fixed-point": None, "newton": 50}  # None: adaptive sweep budget
_FRAMES = ("body", "space")
_CHUNK = 4096  # query points per block of the reference kernel
_SMALL_BATCH = 8  # up to this many query times: the Python-float path, point by point
_TOO_FAR = "query time too far beyond the data range: the extrapolated end polynomials overflow"
#: Max angle (rad) between an accepted curve and its data (or 10 tol if larger).
CURVE_TOL = 1e-12
# Data steps (rad) above which the shortest-arc Newton is not tried: its links
# would reach pi almost at once (random rotations); free links go straight on.
_SHORTEST_ARC_STEPS = 0.5 * np.pi


def _solve_newton(data, a, b, start, end, tol, max_iter, guess=None):
    """Shortest-arc banded Newton; where it gives up, free-link Newton (links beyond pi).

    ``guess``: the initial controls (default: :func:`quatspline._freelink.initial_state`).
    Returns the solve result and the links (None: shortest arcs of the controls).
    """
    steps = _fastfit.relative_angles(data[:-1], data[1:])
    if steps.size and float(np.max(steps)) > _SHORTEST_ARC_STEPS:
        first = ConvergenceError("skipped: data steps above 90 degrees", iterations=0)
    else:
        try:
            if guess is None:
                guess = _freelink.initial_state(data)[0]
            return newton(guess, data, a, b, start, end, tol, max_iter), None
        except ConvergenceError as err:
            first = err

    def ends(lam):
        # End conditions of the data scaled by lam along their geodesics.
        if lam == 1.0:
            return start, end
        if start.kind == "paper":
            q0, _ = _freelink.initial_state(_freelink.geodesic_scaled(data, lam))
            targets = (q0[0], q0[-1])
        elif start.kind == "clamped":
            targets = (lam * start.target, lam * end.target)
        else:
            return start, end
        return tuple(
            EndCondition(c.kind, c.side, c.coeffs, c.h, tgt)
            for c, tgt in zip((start, end), targets, strict=True)
        )

    via = None
    if start.kind in ("not-a-knot", "clamped"):
        via = tuple(EndCondition("natural", c.side, c.coeffs, c.h) for c in (start, end))
    fl = _freelink.solve(data, a, b, ends, tol, max_iter, via=via)
    # One history: the first stage's from its initial guess, then each further step.
    history = list(first.history) + list(fl.history[1:] if first.history else fl.history)
    iterations = (first.iterations or 0) + fl.iterations
    if not fl.converged:
        raise ConvergenceError(
            f"no interpolating curve found (boundary {start.kind!r}): shortest-arc Newton: "
            f"{first}; free-link Newton: {fl.reason}. Try another boundary, more data points "
            "between large rotation steps (steps near 180 degrees are ambiguous), or a larger "
            "max_iter",
            iterations=iterations,
            residual=history[-1] if history else None,
            history=history,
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
            stacklevel=3,
        )
    return SolveResult(fl.controls, iterations, history), fl.links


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
        with free links (:mod:`quatspline._freelink`: line search, then path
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
        (:func:`quatspline.basis.extend_knots`); "repeat" repeats the end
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
        _validate.choice(boundary, BOUNDARIES, "boundary")
        _validate.choice(solver, SOLVERS, "solver")
        _validate.choice(knot_extension, KNOT_EXTENSIONS, "knot_extension")
        min_points = 4 if boundary == "not-a-knot" or knot_extension == "mirror" else 2
        t = _validate.times_array(times, min_points)
        data = _validate.quaternions(
            rotations, t.size, _validate.flag(scalar_first, "scalar_first")
        )
        extrapolate = _validate.flag(extrapolate, "extrapolate")
        if solver == "fixed-point" and boundary != "paper":
            raise ValueError(
                f"solver='fixed-point' (the paper's eq. 14) supports only boundary='paper', "
                f"not {boundary!r}; use solver='newton' for it"
            )
        if boundary == "clamped":
            if start_rate is None or end_rate is None:
                raise ValueError("boundary='clamped' needs both start_rate and end_rate")
            start_rate = _validate.rate(start_rate, "start_rate")
            end_rate = _validate.rate(end_rate, "end_rate")
        elif start_rate is not None or end_rate is not None:
            raise ValueError(
                f"start_rate and end_rate apply only to boundary='clamped', not {boundary!r}"
            )
        self.tol = _validate.positive_float(tol, "tol")
        self.max_iter = (
            _DEFAULT_MAX_ITER[solver]
            if max_iter is None
            else _validate.positive_int(max_iter, "max_iter")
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
        a, b = interpolation_weights(self._coeffs)

        # Paper eq. (17), (19): reflect the first and last data steps.
        q_start, q_end = (np.array(q) for q in _sweep.paper_end_controls(data))
        start, end = (
            EndCondition(boundary, side, self._coeffs, self._h, target)
            for side, target in (
                ("start", q_start if boundary == "paper" else start_rate),
                ("end", q_end if boundary == "paper" else end_rate),
            )
        )
        if solver == "fixed-point":
            result = fixed_point(data, a, b, q_start, q_end, self.tol, self.max_iter)
            links = None
        else:
            # Initial guess q_c = Q_c with the paper's end controls (what scipy assumes).
            guess = np.concatenate([q_start[None], data, q_end[None]])
            result, links = _solve_newton(
                data, a, b, start, end, self.tol, self.max_iter, guess=guess
            )
        self.iterations = result.iterations
        self.residual_history = result.history
        self.converged = result.converged
        self._set_state(result.controls, links)
        # Max angle between s(T_i) (the fast evaluation path) and Q_i.
        curve = np.empty((t.size, 4))
        self._fast.evaluate(t, 0, curve)
        self.residual = float(np.max(_fastfit.relative_angles(curve, data)))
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

    def _set_state(self, controls: np.ndarray, links: np.ndarray | None, exact=False) -> None:
        # Controls q_{-1}..q_n and links w_0..w_n; links None: shortest arcs of the
        # controls. ``exact``: take both as given (a loaded file), no normalising.
        q = np.array(controls, dtype=float)
        if not exact:
            q /= np.sqrt(np.sum(q * q, axis=1))[:, None]
        if links is None:
            q = _quat.continuous_signs(q)
            links = _fastfit.link_vectors(q)
        links = np.array(links, dtype=float)
        self._controls, self._links = q, links
        self._fast = SegmentTable.from_controls(self.times, self._coeffs, q, links)
        for name in ("_rows", "_seg_prev", "_seg_links", "_seg_theta2"):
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
        return sliding_window_view(_quat.dot3(self._links, self._links), 3)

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
            _validate.choice(doc["boundary"], BOUNDARIES, "boundary")
            _validate.choice(doc["solver"], SOLVERS, "solver")
            _validate.choice(doc["knot_extension"], KNOT_EXTENSIONS, "knot_extension")
            t = _validate.times_array(doc["times"], 2)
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
        order = _validate.order(order)
        if frame != "body":
            _validate.choice(frame, _FRAMES, "frame")
        fast = order == 0 or (order == 1 and frame == "body")
        if fast:
            # One or a few query times: Python floats, point by point.
            if type(t) is float or type(t) is int:
                return self._point(float(t), order)
            arr = np.asarray(t)
            if arr.dtype.kind in "fiu":
                if arr.ndim == 0:
                    return self._point(float(arr), order)
                if arr.ndim == 1 and 0 < arr.size <= _SMALL_BATCH:
                    out = np.array([self._point_values(x, order) for x in arr.tolist()])
                    return _rotation.from_unit_quat(out) if order == 0 else out
        tq = _validate.query_times(t, self.times[0], self.times[-1], self.extrapolate)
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
            return _rotation.from_unit_quat(out[0] if scalar else out)
        return out[0] if scalar else out

    def _point_values(self, x: float, order: int) -> list:
        """Quaternion or body rate at one time (Python floats; checks the range)."""
        times = self._times_list
        if not times[0] <= x <= times[-1]:
            if not self.extrapolate or not math.isfinite(x):
                _validate.query_times(x, self.times[0], self.times[-1], self.extrapolate)
        seg = min(max(bisect.bisect_right(times, x) - 1, 0), len(times) - 2)
        try:
            out = _fasteval.evaluate_point(self._rows[seg], x, order)
        except (ValueError, OverflowError):  # math.sin(inf): the polynomials overflowed
            raise ValueError(_TOO_FAR) from None
        if not all(map(math.isfinite, out)):
            raise ValueError(_TOO_FAR)
        return out

    def _point(self, x: float, order: int):
        out = self._point_values(x, order)
        if order == 0:
            return _rotation.from_unit_quat(out)
        return np.array(out)

    @functools.cached_property
    def _rows(self) -> list:
        return _fasteval.point_rows(self._fast)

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
            beta = _kernel.basis_derivatives(self._coeffs[s], u, h, max(order, 0))
            quat, derivs = _kernel.evaluate(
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
                derivs = _kernel.to_space_frame(quat, derivs)
            out[sl] = derivs[order - 1]
