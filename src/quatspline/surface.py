r"""C2 interpolating quaternion surface on a non-uniform rectangular grid (two inputs).

:class:`QuaternionSurface` interpolates rotations ``R(t_a, r_b)`` given on a
tensor grid, wheel travel ``t`` (outer variable, mm) times rack travel ``r``
(inner variable, mm), as a *curve of curves*: the outer curve in ``t`` is
Kim-Kim-Shin's cumulative cubic B-spline (:class:`~quatspline.QuaternionBSpline`)
on the travel knots, and each of its control rotations ``c_i(r)`` is itself
such a curve in ``r`` on the rack knots::

    q(t, r) = c_{i-1}(r) exp(B~_i(t) W_i(r)) exp(B~_{i+1}(t) W_{i+1}(r))
              exp(B~_{i+2}(t) W_{i+2}(r)),     t in segment i,
    W_c(r) = log(c_{c-1}(r)^-1 c_c(r))

Fitting is two passes of 1-D fits on shared knots: for every rack line
``r_b`` the travel fit through ``R(., r_b)`` gives the controls ``c_i(r_b)``;
for every control index ``i`` the rack fit through ``c_i(r_0..r_{nr-1})``
gives the control curve ``c_i(r)``. At a rack node the control curves
reproduce the line's controls, so the surface interpolates every node; it is
C2 in ``t`` (a KKS curve for any controls) and in ``r`` (C2 control curves
and smooth maps of them). With the same data on every rack line it is the 1-D
curve. The rack end conditions act on the control curves, not on the surface's
rack derivatives at the edges.

Derivatives are exact to rounding: the formula is evaluated on second-order
jets in ``(t, r)`` (:mod:`quatspline.rotations.jets`). ``order=(1, 0)`` is
``w_t``, the angular velocity per unit of ``t`` at fixed ``r``; ``(0, 1)`` is
``w_r``; ``(2, 0)`` is ``d w_t/dt``, ``(1, 1)`` is ``d w_t/dr`` and
``(0, 2)`` is ``d w_r/dr``, each the derivative of the rate vector in the
requested frame: body (default, ``dR/dx = R [w_x]x``, as scipy and the curve)
or space (``dR/dx = [w_x]x R``). The mixed ones do not commute:
``d w_t/dr - d w_r/dt = w_t x w_r`` in the body frame, ``-w_t x w_r`` in space.

Tame data only: every link between neighbouring controls is the shortest arc
below pi, on every line of both passes (kinematic maps are far from it); data
that would need the curve's free links raise ValueError naming the line.
Quaternions scalar-last ``(x, y, z, w)``; angles in rad.

Its length: one class, read together: its two fitting passes, the evaluation
on jets (the same formula on Python floats for one query) and its file.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from quatspline.basis import segment
from quatspline.basis.cumulative import cumulative_basis, extend_knots
from quatspline.basis.surface_table import SurfaceTable
from quatspline.fit.interpolation_fast import link_vectors, relative_angles
from quatspline.fit.solve import solve_many
from quatspline.rotations import jets, quaternion, validation
from quatspline.rotations.scipy_rotations import from_unit_quat

__all__ = ["QuaternionSurface"]

OUTER_BOUNDARIES = ("paper", "natural", "clamped", "not-a-knot")
INNER_BOUNDARIES = ("paper", "natural", "not-a-knot")
ORDERS = ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2))
_TAME = np.pi - 1e-6  # largest link accepted (rad): the shortest arc, below pi
_NEWTON_STEPS = 50  # per 1-D fit, as the curve's default
SURFACE_FORMAT, SURFACE_VERSION = "quatspline.QuaternionSurface", 1


class QuaternionSurface:
    """C2 quaternion surface through rotations on a travel x rack grid.

    Parameters
    ----------
    travel : array_like, shape (nt,)
        Strictly increasing outer grid (mm; non-uniform allowed).
    rack : array_like, shape (nr,)
        Strictly increasing inner grid (mm).
    rotations : Rotation of length nt * nr, or array_like, shape (nt, nr, 4)
        Travel-major order (``rotations[a * nr + b]`` at ``(travel[a],
        rack[b])``); arrays are scalar-last quaternions and are normalised.
    boundary : (str, str)
        End conditions in travel (any of the curve's: ``"paper"``,
        ``"natural"``, ``"clamped"``, ``"not-a-knot"``) and in rack
        (``"paper"``, ``"natural"``, ``"not-a-knot"``; they act on the
        control curves).
    start_rates, end_rates : array_like, shape (nr, 3), optional
        Body-frame angular velocities per unit of travel at ``travel[0]``
        and ``travel[-1]`` on each rack line, for a clamped travel boundary.
    tol : float
        Solver tolerance of every 1-D fit (rad).

    Attributes
    ----------
    travel, rack : ndarray
        The grids.
    boundary : (str, str)
        The end conditions.
    residual : float
        Largest angle (rad) between the surface and the data at the grid nodes.

    Raises
    ------
    ValueError
        For a ragged or unsorted grid, NaN, a rotation array of the wrong
        shape, too few points on an axis for its end condition, a boundary
        not allowed on its axis, or data needing links beyond pi (naming the
        axis and the line).
    """

    def __init__(self, travel, rack, rotations, boundary=("not-a-knot", "not-a-knot"),
                 start_rates=None, end_rates=None, tol: float = 1e-14):  # fmt: skip
        bt, br = _boundary(boundary)
        t = _grid(travel, "travel", 4 if bt == "not-a-knot" else 2)
        r = _grid(rack, "rack", 4 if br == "not-a-knot" else 2)
        q = _rotations(rotations, t.size, r.size)
        rates = _rates(bt, start_rates, end_rates, r.size)
        self.travel, self.rack, self.boundary = t, r, (bt, br)
        self.tol, self.metadata = float(tol), {}
        self._data, self._rates = q, rates
        self._t, self._r = _Axis(t), _Axis(r)
        # Pass 1: the travel curve of every rack line; its controls c_i(r_b).
        lines = _fit(self._t, _along(q.transpose(1, 0, 2)), bt, rates, tol, "travel line")
        # Pass 2: every control index as a curve in rack.
        curves = _fit(self._r, _along(lines.transpose(1, 0, 2)), br, None, tol, "rack curve")
        self._inner_controls = curves  # (nt + 2, nr + 2, 4)
        self._inner_links = np.stack([link_vectors(c) for c in curves])  # (nt + 2, nr + 1, 3)
        # Node residual: the surface at the grid nodes against the data.
        tt, rr = np.meshgrid(t, r, indexing="ij")
        at_nodes = np.empty((t.size * r.size, 4))
        self._table.evaluate(tt.ravel(), rr.ravel(), at_nodes)
        self.residual = float(np.max(relative_angles(at_nodes, q.reshape(-1, 4))))

    # ---------------------------------------------------------------- files
    def save(self, path, metadata: dict | None = None) -> None:
        """Write the surface as JSON (format ``quatspline.QuaternionSurface``, version 1).

        Keys: ``format``, ``version``, ``travel``, ``rack``, ``quaternions``
        (nt, nr, 4) scalar-last, ``boundary`` [travel, rack], ``start_rates``
        and ``end_rates`` ((nr, 3) or null), ``tol``, ``state`` (``controls``
        (nt + 2, nr + 2, 4): the rack curves' controls, ``links``
        (nt + 2, nr + 1, 3) rad), ``residual`` and ``metadata``. Every float
        is written with its shortest round-trip repr: :meth:`load` evaluates
        bit-identically, without fitting again.
        """
        meta = dict(self.metadata if metadata is None else metadata)
        rates = None if self._rates is None else [a.tolist() for a in self._rates]
        doc = {
            "format": SURFACE_FORMAT,
            "version": SURFACE_VERSION,
            "travel": self.travel.tolist(),
            "rack": self.rack.tolist(),
            "quaternions": self._data.tolist(),
            "boundary": list(self.boundary),
            "start_rates": None if rates is None else rates[0],
            "end_rates": None if rates is None else rates[1],
            "tol": self.tol,
            "state": {
                "controls": self._inner_controls.tolist(),
                "links": self._inner_links.tolist(),
            },
            "residual": self.residual,
            "metadata": meta,
        }
        try:
            text = json.dumps(doc, allow_nan=False)
        except (TypeError, ValueError) as err:
            raise ValueError(f"metadata must hold JSON values only: {err}") from None
        Path(path).write_text(text + "\n", encoding="utf-8")

    @classmethod
    def load(cls, path) -> QuaternionSurface:
        """Read a surface written by :meth:`save`; it evaluates bit-identically, unfitted.

        Raises ValueError naming the file and the key for a corrupt file or a
        newer format version.
        """
        try:
            doc = json.loads(Path(path).read_text(encoding="utf-8"))
        except json.JSONDecodeError as err:
            raise ValueError(f"{path}: not a JSON file ({err})") from None
        try:
            if not isinstance(doc, dict) or doc.get("format") != SURFACE_FORMAT:
                raise ValueError(f"format is not {SURFACE_FORMAT!r}")
            if not isinstance(doc.get("version"), int) or doc["version"] > SURFACE_VERSION:
                raise ValueError(
                    f"version {doc.get('version')!r}: this quatspline reads up to "
                    f"{SURFACE_VERSION}"
                )
            bt, br = _boundary(tuple(doc["boundary"]))
            t = _grid(doc["travel"], "travel", 2)
            r = _grid(doc["rack"], "rack", 2)
            q = _rotations(doc["quaternions"], t.size, r.size)
            rates = None
            if doc["start_rates"] is not None:
                rates = _rates(bt, doc["start_rates"], doc["end_rates"], r.size)
            controls = np.asarray(doc["state"]["controls"], dtype=float)
            links = np.asarray(doc["state"]["links"], dtype=float)
            if controls.shape != (t.size + 2, r.size + 2, 4):
                raise ValueError(f"state.controls has shape {controls.shape}")
            if links.shape != (t.size + 2, r.size + 1, 3):
                raise ValueError(f"state.links has shape {links.shape}")
            if not (np.all(np.isfinite(controls)) and np.all(np.isfinite(links))):
                raise ValueError("state holds non-finite values")
        except (KeyError, TypeError) as err:
            raise ValueError(f"{path}: surface file misses or mistypes {err}") from None
        except ValueError as err:
            raise ValueError(f"{path}: surface file: {err}") from None
        self = cls.__new__(cls)
        self.travel, self.rack, self.boundary = t, r, (bt, br)
        self.tol, self.metadata = float(doc["tol"]), dict(doc["metadata"])
        self._data, self._rates = q, rates
        self._t, self._r = _Axis(t), _Axis(r)
        self._inner_controls, self._inner_links = controls, links
        self.residual = float(doc["residual"])
        return self

    # ---------------------------------------------------------------- evaluation
    def __call__(self, t, r, order=(0, 0), frame: str = "body"):
        """Rotations or angular derivatives at query pairs ``(t, r)`` (broadcast).

        Parameters
        ----------
        t, r : float or array_like
            Inside ``[travel[0], travel[-1]] x [rack[0], rack[-1]]``.
        order : (int, int)
            ``(0, 0)`` rotations; ``(1, 0)``, ``(0, 1)`` the rates; ``(2, 0)``,
            ``(1, 1)``, ``(0, 2)`` their derivatives (see the module docstring).
        frame : {"body", "space"}
            Frame of the angular derivatives.

        Returns
        -------
        Rotation or ndarray
            A Rotation (single for scalar queries) for ``(0, 0)``, else an
            array of shape (N, 3) or (3,).
        """
        if order == (0, 0) and type(t) is float and type(r) is float:
            return from_unit_quat(self._point(t, r))  # a simulation's per-step look-up
        order = tuple(int(k) for k in np.atleast_1d(order))
        if order not in ORDERS:
            raise ValueError(f"order must be one of {list(ORDERS)}, got {order!r}")
        validation.choice(frame, ("body", "space"), "frame")
        tq, rq = np.broadcast_arrays(np.asarray(t, dtype=float), np.asarray(r, dtype=float))
        scalar = tq.ndim == 0
        tq, rq = np.atleast_1d(tq).ravel(), np.atleast_1d(rq).ravel()
        for name, x, grid in (("travel", tq, self.travel), ("rack", rq, self.rack)):
            bad = np.flatnonzero(~((x >= grid[0]) & (x <= grid[-1])))
            if bad.size:
                raise ValueError(
                    f"{name} query {float(x[bad[0]])!r} at index {int(bad[0])} is outside the grid "
                    f"[{grid[0]:g}, {grid[-1]:g}]"
                )
        if order == (0, 0):
            out = np.empty((tq.size, 4))
            self._table.evaluate(tq, rq, out)
            return from_unit_quat(out[0] if scalar else out)
        q = self._jets(tq, rq)
        out = _rate(q, order, frame == "body")
        return out[0] if scalar else out

    def _jets(self, tq, rq, size=6):
        """Quaternion jets (size, N, 4) of the surface at the query pairs (size 1: values)."""
        n = tq.size
        # Rack axis: the four control curves c_{i-1..i+2} of the travel segment, as r-jets.
        jr = self._r.segments(rq)
        beta_r = self._r.basis(rq, jr, 0 if size == 1 else 2)  # values, d/dr, d2/dr2
        it = self._t.segments(tq)
        beta_t = self._t.basis(tq, it, 0 if size == 1 else 2)
        ctrl = []
        for k in range(4):
            ci = it + k  # control array position (q_{i-1+k})
            q = jets.constant(self._inner_controls[ci, jr], size)
            for m in range(3):
                gamma = np.zeros((size, n))
                gamma[[0, jets.R, jets.RR][:size]] = beta_r[:, :, m]
                w = jets.constant(self._inner_links[ci, jr + m], size)
                q = jets.quat_mul(q, jets.quat_exp(jets.mul(w, gamma[..., None])))
            ctrl.append(q)
        # Travel axis: links W(r) of the control curves, scaled by the travel basis.
        q = ctrl[0]
        for m in range(3):
            step = jets.quat_mul(jets.quat_conj(ctrl[m]), ctrl[m + 1])
            step = step * np.sign(step[0][:, 3])[None, :, None]  # the shortest arc: w > 0
            link = jets.quat_log(step)
            b = np.zeros((size, n))
            b[[0, jets.T, jets.TT][:size]] = beta_t[:, :, m]
            q = jets.quat_mul(q, jets.quat_exp(jets.mul(link, b[..., None])))
        return q


    def _point(self, t: float, r: float):
        """The surface at one pair, on Python floats (the formula of :meth:`_jets`)."""
        for name, x, axis in (("travel", t, self._t), ("rack", r, self._r)):
            if not axis.lo <= x <= axis.hi:
                raise ValueError(
                    f"{name} query {x!r} at index 0 is outside the grid [{axis.lo:g}, {axis.hi:g}]"
                )
        return self._table.point(t, r)

    @functools.cached_property
    def _table(self):
        return SurfaceTable(
            self.travel, self.rack, self._t.coeffs, self._r.coeffs,
            self._inner_controls, self._inner_links,
        )  # fmt: skip


class _Axis:
    """Knots, cumulative basis and segment lookup of one grid axis."""

    def __init__(self, times):
        self.times = times
        self.coeffs = cumulative_basis(extend_knots(times))
        self.h = np.diff(times)
        self.lo, self.hi = float(times[0]), float(times[-1])

    def segments(self, x):
        seg = np.searchsorted(self.times, x, side="right") - 1
        return np.clip(seg, 0, self.times.size - 2)

    def basis(self, x, seg, order):
        """Cumulative basis values and derivatives (order + 1, N, 3) at ``x``."""
        h = self.h[seg]
        return segment.basis_derivatives(self.coeffs[seg], (x - self.times[seg]) / h, h, order)


def _along(q):
    """Quaternions (m, n, 4) with signs continuous along axis 1 (the shortest-arc steps)."""
    flips = np.cumsum(np.sum(q[:, 1:] * q[:, :-1], axis=2) < 0.0, axis=1) % 2
    out = q.copy()
    out[:, 1:][flips == 1] *= -1.0
    return out


def _fit(axis, data, boundary, rates, tol, what):
    """Controls (m, n + 2, 4) of ``m`` curves on one axis (one batch of 1-D fits)."""
    sols = solve_many(data, axis.coeffs, axis.h, boundary, rates, tol, _NEWTON_STEPS)
    out = []
    for k, sol in enumerate(sols):
        c = sol.controls / np.linalg.norm(sol.controls, axis=1)[:, None]
        c = quaternion.continuous_signs(c)
        if sol.links is not None or np.max(np.linalg.norm(link_vectors(c), axis=1)) > _TAME:
            raise ValueError(
                f"{what} {k}: the fit needs links beyond the shortest arc (a control polygon "
                "turning by more than pi); the surface takes tame data only: use more grid "
                "points"
            )
        out.append(c)
    return np.stack(out)


def _rate(q, order, body):
    """Angular derivative of ``order`` from a unit-quaternion jet (6, N, 4).

    Body: ``w_x = 2 vec(conj(q) q_x)`` and its derivative in ``y``,
    ``2 vec(conj(q)_y q_x + conj(q) q_xy)``; space: ``2 vec(q_x conj(q))`` and
    ``2 vec(q_xy conj(q) + q_x conj(q)_y)``.
    """
    conj = jets.quat_conj(q)

    def vec2(a, b):  # 2 vec(a b), per query
        return 2.0 * _hamilton(a, b)[:, :3]

    if order in ((1, 0), (0, 1)):
        x = jets.T if order == (1, 0) else jets.R
        return vec2(conj[0], q[x]) if body else vec2(q[x], conj[0])
    # (rate variable x, derivative variable y, mixed component xy)
    x, y, xy = {
        (2, 0): (jets.T, jets.T, jets.TT),
        (1, 1): (jets.T, jets.R, jets.TR),
        (0, 2): (jets.R, jets.R, jets.RR),
    }[order]
    if body:
        return vec2(conj[y], q[x]) + vec2(conj[0], q[xy])
    return vec2(q[xy], conj[0]) + vec2(q[x], conj[y])


def _hamilton(p, q):
    px, py, pz, pw = p.T
    qx, qy, qz, qw = q.T
    return np.stack(
        [
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
            pw * qw - px * qx - py * qy - pz * qz,
        ],
        axis=1,
    )


def _boundary(boundary):
    if isinstance(boundary, str) or len(boundary) != 2:
        raise ValueError(f"boundary must be a pair (travel, rack), got {boundary!r}")
    bt, br = boundary
    validation.choice(bt, OUTER_BOUNDARIES, "travel boundary")
    validation.choice(br, INNER_BOUNDARIES, "rack boundary")
    return bt, br


def _grid(values, name, min_points):
    x = np.asarray(values, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"{name} grid must be 1-D, got shape {x.shape}")
    if x.size < min_points:
        raise ValueError(f"{name} grid needs at least {min_points} points, got {x.size}")
    bad = np.flatnonzero(~np.isfinite(x))
    if bad.size:
        raise ValueError(f"{name} grid has a non-finite value at index {int(bad[0])}")
    steps = np.flatnonzero(np.diff(x) <= 0.0)
    if steps.size:
        raise ValueError(f"{name} grid must be strictly increasing: index {int(steps[0]) + 1}")
    return x


def _rotations(rotations, nt, nr):
    if isinstance(rotations, Rotation):
        if rotations.single or len(rotations) != nt * nr:
            raise ValueError(
                f"rotations must be a Rotation of length nt * nr = {nt * nr} (travel-major)"
            )
        q = rotations.as_quat().reshape(nt, nr, 4)
    else:
        q = np.asarray(rotations, dtype=float)
        if q.shape != (nt, nr, 4):
            raise ValueError(
                f"rotations must have shape (nt, nr, 4) = ({nt}, {nr}, 4), got {q.shape}"
            )
    bad = np.argwhere(~np.all(np.isfinite(q), axis=2))
    if bad.size:
        a, b = (int(v) for v in bad[0])
        raise ValueError(f"rotation at travel index {a}, rack index {b} is not finite")
    norm = np.linalg.norm(q, axis=2)
    if np.any(norm == 0.0):
        a, b = (int(v) for v in np.argwhere(norm == 0.0)[0])
        raise ValueError(f"rotation at travel index {a}, rack index {b} is zero")
    return q / norm[..., None]


def _rates(bt, start, end, nr):
    if bt != "clamped":
        if start is not None or end is not None:
            raise ValueError("start_rates and end_rates apply only to a clamped travel boundary")
        return None
    if start is None or end is None:
        raise ValueError("a clamped travel boundary needs start_rates and end_rates, (nr, 3)")
    out = []
    for name, v in (("start_rates", start), ("end_rates", end)):
        a = np.asarray(v, dtype=float)
        if a.shape != (nr, 3) or not np.all(np.isfinite(a)):
            raise ValueError(f"{name} must be finite with shape (nr, 3) = ({nr}, 3)")
        out.append(a)
    return out

