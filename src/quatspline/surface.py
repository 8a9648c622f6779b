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
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from quatspline.basis import segment
from quatspline.fit.interpolation_fast import link_vectors, relative_angles
from quatspline.rotations import jets, quaternion, validation
from quatspline.spline import QuaternionBSpline

__all__ = ["QuaternionSurface"]

OUTER_BOUNDARIES = ("paper", "natural", "clamped", "not-a-knot")
INNER_BOUNDARIES = ("paper", "natural", "not-a-knot")
ORDERS = ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2))
_TAME = np.pi - 1e-6  # largest link accepted (rad): the shortest arc, below pi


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
        # Pass 1: the travel curve of every rack line; its controls c_i(r_b).
        lines = []
        for b in range(r.size):
            kw = {} if rates is None else {"start_rate": rates[0][b], "end_rate": rates[1][b]}
            s = QuaternionBSpline(t, q[:, b], boundary=bt, tol=tol, **kw)
            _check_tame(s, f"travel line {b} (rack {r[b]:g})")
            lines.append(s)
        self._outer = lines[0]  # knots and basis of the travel axis
        controls = np.stack([s._controls for s in lines], axis=1)  # (nt + 2, nr, 4)
        # Pass 2: every control index as a curve in rack (its controls and links).
        inner = []
        for i in range(controls.shape[0]):
            s = QuaternionBSpline(r, controls[i], boundary=br, tol=tol)
            _check_tame(s, f"rack curve of travel control {i - 1}")
            inner.append(s)
        self._inner = inner[0]  # knots and basis of the rack axis
        self._inner_controls = np.stack([s._controls for s in inner])  # (nt + 2, nr + 2, 4)
        self._inner_links = np.stack([s._links for s in inner])  # (nt + 2, nr + 1, 3)
        # Node residual: the surface at the grid nodes against the data.
        tt, rr = np.meshgrid(t, r, indexing="ij")
        at_nodes = self._jets(tt.ravel(), rr.ravel())[0]
        unit = at_nodes / np.linalg.norm(at_nodes, axis=1)[:, None]
        self.residual = float(np.max(relative_angles(unit, q.reshape(-1, 4))))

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
                    f"{name} query {x[bad[0]]!r} at index {int(bad[0])} is outside the grid "
                    f"[{grid[0]:g}, {grid[-1]:g}]"
                )
        q = self._jets(tq, rq)
        if order == (0, 0):
            out = q[0] / np.linalg.norm(q[0], axis=1)[:, None]
            return Rotation.from_quat(out[0] if scalar else out)
        out = _rate(q, order, frame == "body")
        return out[0] if scalar else out

    def _jets(self, tq, rq):
        """Quaternion jets (6, N, 4) of the surface at the query pairs."""
        n = tq.size
        # Rack axis: the four control curves c_{i-1..i+2} of the travel segment, as r-jets.
        jr = self._inner._fast.segments(rq)
        beta_r = _basis(self._inner, rq, jr)  # (3, N, 3): values, d/dr, d2/dr2
        it = self._outer._fast.segments(tq)
        beta_t = _basis(self._outer, tq, it)
        ctrl = []
        for k in range(4):
            ci = it + k  # control array position (q_{i-1+k})
            prev = jets.constant(self._inner_controls[ci, jr])
            q = prev
            for m in range(3):
                gamma = np.zeros((6, n))
                gamma[0], gamma[jets.R], gamma[jets.RR] = beta_r[:, :, m]
                w = jets.constant(self._inner_links[ci, jr + m])
                q = jets.quat_mul(q, jets.quat_exp(jets.mul(w, gamma[..., None])))
            ctrl.append(q)
        # Travel axis: links W(r) of the control curves, scaled by the travel basis.
        q = ctrl[0]
        for m in range(3):
            step = jets.quat_mul(jets.quat_conj(ctrl[m]), ctrl[m + 1])
            step = step * np.sign(step[0][:, 3])[None, :, None]  # the shortest arc: w > 0
            link = jets.quat_log(step)
            b = np.zeros((6, n))
            b[0], b[jets.T], b[jets.TT] = beta_t[:, :, m]
            q = jets.quat_mul(q, jets.quat_exp(jets.mul(link, b[..., None])))
        return q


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


def _basis(curve, x, seg):
    """Cumulative basis values and first two derivatives (3, N, 3) of ``curve`` at ``x``."""
    h = curve._h[seg]
    u = (x - curve.times[seg]) / h
    return segment.basis_derivatives(curve._coeffs[seg], u, h, 2)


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


def _check_tame(curve: QuaternionBSpline, line: str) -> None:
    links = curve._links
    shortest = link_vectors(quaternion.continuous_signs(curve._controls))
    free = not np.allclose(links, shortest, rtol=0.0, atol=1e-12)
    if float(np.max(np.linalg.norm(links, axis=1))) > _TAME or free:
        raise ValueError(
            f"{line}: the fit needs links beyond the shortest arc (a control polygon turning "
            "by more than pi); the surface takes tame data only: use more grid points"
        )
