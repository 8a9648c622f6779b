r"""End conditions of the quaternion B-spline: residuals and Jacobian rows, one place.

Each end condition adds one 3-vector equation at each end, so that the
``n`` interpolation conditions and the two end equations determine the
``n + 2`` control points ``q_{-1}, ..., q_n`` (scalar-last). Residuals are
made dimensionless (rad) by the end segment length ``h`` (computed in units
of ``h``: no power of ``h`` is formed, so any time scale works):

* ``"paper"``: eq. (17) and (19) of Houdek et al.,
  :math:`q_{-1} = Q_0 (Q_0^{-1} Q_1)^{-1}`, :math:`q_n = Q_{n-1} (Q_{n-2}^{-1} Q_{n-1})`
  (:func:`paper_end_controls`); residual :math:`\log(\hat q^{-1} q)`.
* ``"natural"``: zero angular acceleration at :math:`T_0` and :math:`T_{n-1}`;
  residual :math:`h^2 \dot\omega`.
* ``"clamped"``: prescribed body-frame angular velocity at both ends;
  residual :math:`h (\omega - \omega_{given})`.
* ``"not-a-knot"``: continuous angular jerk at :math:`T_1` and :math:`T_{n-2}`;
  residual :math:`h^3 (\ddot\omega_{left} - \ddot\omega_{right})`.

A condition at the start depends on the first ``width`` control points, one at
the end on the last ``width``; :class:`EndCondition` evaluates it on such a
window (batch axes and complex values allowed), or on a window of link
vectors of any length (free links). Jacobian rows for the right perturbation
``q_c <- q_c exp(x_c)``: :func:`jacobian_rows` (one condition, the
reference) and :class:`EndRows` (both ends of a Newton step at once):

* ``"paper"``: ``J_r^{-1}(r)``, analytic (on Python floats in :class:`EndRows`:
  one quaternion per end, numpy calls would cost more than the arithmetic);
* derivative conditions: the complex step. :class:`EndRows` sends both ends,
  every evaluation point and the unperturbed window through one pass of the
  reference kernel (:func:`quatspline.basis.segment.evaluate`), so a Newton
  step pays the numpy call overhead once. Batch element 0 of each end is the
  unperturbed window: its real part is the residual, the others' imaginary
  parts the Jacobian.

The compiled solves (:mod:`quatspline.fit.compiled_kernels`) evaluate the same
conditions from the basis derivatives :func:`basis_derivatives_at` and the
scale :func:`chain_scale` defined here. Adding an end condition means adding
it here (``_POINTS``, :attr:`EndCondition.width`, the residual), there, and
to :data:`BOUNDARIES`.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from quatspline.basis import segment
from quatspline.rotations import quaternion
from quatspline.rotations.quaternion_floats import SMALL as _SMALL
from quatspline.rotations.quaternion_floats import conj, exp, log, mul

__all__ = [
    "BOUNDARIES",
    "EndCondition",
    "EndRows",
    "basis_derivatives_at",
    "chain_scale",
    "jacobian_rows",
    "paper_end_controls",
]

_COMPLEX_STEP = 1e-30

BOUNDARIES = ("paper", "natural", "clamped", "not-a-knot")

# Evaluation points of each condition: (segment, u, derivative order), written
# for the start; at the end, segments count back from the last and u -> 1 - u.
_POINTS = {
    "natural": [(0, 0.0, 2)],
    "clamped": [(0, 0.0, 1)],
    "not-a-knot": [(0, 1.0, 3), (1, 0.0, 3)],
}


def basis_derivatives_at(coeffs, u, h):
    """:func:`quatspline.basis.segment.basis_derivatives` at one point, on Python floats.

    ``coeffs`` (3 lists of 4), local parameter ``u``, segment length ``h``;
    returns ``[k][m]``, k = 0..3.
    """
    inv_h = 1.0 / h
    out = [[], [], [], []]
    for c0, c1, c2, c3 in coeffs:
        out[0].append(c0 + u * (c1 + u * (c2 + u * c3)))
        out[1].append((c1 + u * (2.0 * c2 + u * (3.0 * c3))) * inv_h)
        out[2].append((2.0 * c2 + 6.0 * c3 * u) * inv_h**2)
        out[3].append(6.0 * c3 * inv_h**3)
    return out


def chain_scale(s, order):
    """Rounding scale of a rate of ``order`` (1..3) from ``s[k - 1] = sum_m |beta^(k)_m| |w_m|``.

    ``S_1``, ``S_2 + S_1^2``, ``S_3 + 3 S_1 (S_2 + S_1^2) + S_1^3``: the size of the
    terms the rate recurrence sums (:meth:`EndCondition.scale_links`).
    """
    scale = s[0]
    if order >= 2:
        scale = s[1] + s[0] ** 2
    if order >= 3:
        scale = s[2] + 3.0 * s[0] * (s[1] + s[0] ** 2) + s[0] ** 3
    return scale


@dataclass(frozen=True)
class EndCondition:
    """One end condition, evaluated on a window of control points.

    Parameters
    ----------
    kind : str
        One of :data:`BOUNDARIES`.
    side : {"start", "end"}
        Which end of the curve.
    coeffs, h : ndarray
        Cumulative basis coefficients (nseg, 3, 4) and segment lengths (nseg,).
    target : ndarray, shape (4,) or (3,) or None
        ``"paper"``: the prescribed end control quaternion (scalar-last);
        ``"clamped"``: the prescribed body-frame angular velocity.
    """

    kind: str
    side: str
    coeffs: np.ndarray
    h: np.ndarray
    target: np.ndarray | None = None

    @property
    def width(self) -> int:
        """Number of control points the condition depends on."""
        return {"paper": 1, "natural": 4, "clamped": 4, "not-a-knot": 5}[self.kind]

    @property
    def depends(self) -> np.ndarray:
        """Window positions of the control points the residual depends on.

        Natural and clamped conditions evaluate the end segment at its end knot,
        where the far control point's cumulative basis has zero value, slope
        and curvature: it does not enter.
        """
        if self.kind in ("natural", "clamped"):
            return np.arange(3) if self.side == "start" else np.arange(1, 4)
        return np.arange(self.width)

    def _segment(self, rel: int) -> int:
        nseg = self.h.size
        return rel if self.side == "start" else nseg - 1 - rel

    @property
    def link_width(self) -> int:
        """Number of links ``w_c`` in the window of a derivative condition."""
        return self.width - 1

    def residual(self, window: np.ndarray) -> np.ndarray:
        """Residual (rad) from a window (..., width, 4) of control points (shortest-arc links)."""
        if self.kind == "paper":
            return quaternion.log(quaternion.mul(quaternion.conj(self.target), window[..., 0, :]))
        links = quaternion.log(
            quaternion.mul(quaternion.conj(window[..., :-1, :]), window[..., 1:, :])
        )
        return self.residual_links(links)

    def _derivatives(self, links: np.ndarray):
        """Per evaluation point: basis derivatives and the curve's, in units of ``h``.

        Time is measured in units of the end segment's length ``h``, so the
        values are ``h^k`` times the k-th derivatives, computed without
        forming ``h^k`` (no overflow or underflow at any time scale).
        """
        theta2 = quaternion.dot3(links, links)
        batch = links.shape[:-2]
        out = []
        for beta, off, order in self._points:
            lk = links[..., off : off + 3, :].reshape(-1, 3, 3)
            t2 = theta2[..., off : off + 3].reshape(-1, 3)
            b = np.broadcast_to(beta, (beta.shape[0], lk.shape[0], 3))
            q_prev = np.zeros((lk.shape[0], 4), dtype=lk.dtype)  # unused: rates only
            _, derivs = segment.evaluate(q_prev, lk, t2, b, order=order, rotation=False)
            out.append((beta[:, 0], off, order, derivs[order - 1].reshape(*batch, 3)))
        return out, self._h_ref

    @functools.cached_property
    def _h_ref(self) -> float:
        return float(self.h[self._segment(0)])

    @functools.cached_property
    def _points(self):
        """(basis derivatives, link window offset, order) of each evaluation point."""
        out = []
        for rel, u, order in _POINTS[self.kind]:
            seg = self._segment(rel)
            if self.side == "end":
                u = 1.0 - u
            # Window offset of the segment's first link Omega_seg.
            off = rel if self.side == "start" else self.link_width - 3 - rel
            beta = basis_derivatives_at(self.coeffs[seg].tolist(), u, self.h[seg] / self._h_ref)
            out.append((np.array(beta[: order + 1])[:, None, :], off, order))
        return out

    def residual_links(self, links: np.ndarray) -> np.ndarray:
        """Residual (rad) from a window (..., link_width, 3) of link vectors (any length).

        Natural: ``h^2 omega_dot``; clamped: ``h (omega - omega_given)``;
        not-a-knot: ``h^3 (omega_ddot_left - omega_ddot_right)``, with ``h``
        the end segment's length: scale-free in time.
        """
        values, h_ref = self._derivatives(links)
        if self.kind == "natural":
            return values[0][3]
        if self.kind == "clamped":
            return values[0][3] - self.target * h_ref
        # not-a-knot: jerk at the inner knot from both sides (left minus right).
        v0, v1 = values[0][3], values[1][3]
        return v0 - v1 if self.side == "start" else v1 - v0

    def scale_links(self, links: np.ndarray) -> float:
        """Magnitude of the terms summed in :meth:`residual_links` (its rounding scale).

        ``S_1 = sum_m |beta'_m| |w_m|``, ``S_2 = sum |beta''_m| |w_m| + S_1^2``,
        ``S_3 = sum |beta'''_m| |w_m| + 3 S_1 S_2 + S_1^3`` (units of the end
        spacing), summed over the evaluation points; the solvers compare the
        residual divided by ``max(1, scale)`` with their tolerance.
        """
        links = np.real(links)
        theta = np.sqrt(quaternion.dot3(links, links)).tolist()
        total = self._target_scale
        # Python floats: a window of 3 or 4 links (numpy calls would cost more).
        for abs_beta, off, order in self._abs_points:
            th = theta[off : off + 3]
            s = [sum(bk * x for bk, x in zip(row, th, strict=True)) for row in abs_beta]
            total += chain_scale(s, order)
        return total

    @functools.cached_property
    def _target_scale(self) -> float:
        if self.kind != "clamped":
            return 0.0
        return float(np.sqrt(np.sum(self.target**2))) * self._h_ref

    @functools.cached_property
    def _abs_points(self):
        """``|beta^(k)|`` (k = 1..order, as lists), link offset and order of each point."""
        return [
            (np.abs(beta[1 : order + 1, 0]).tolist(), off, order)
            for beta, off, order in self._points
        ]


@functools.lru_cache(maxsize=16)
def _step_factors_cached(w, deps):
    deps = np.array(deps)
    pert = np.zeros((deps.size, 3, w, 3))
    pert[np.arange(deps.size), :, deps, :] = np.eye(3)[None] * _COMPLEX_STEP
    out = quaternion.exp(1j * pert)
    out.setflags(write=False)
    return out


def _step_factors(w, deps):
    """``exp(i h e)`` (deps, 3, w, 4) perturbing window position ``deps[a]`` along axis ``d``."""
    return _step_factors_cached(w, tuple(int(d) for d in deps))


def jacobian_rows(cond: EndCondition, window):
    """Jacobian (3, len(depends), 3) of an end condition (complex step).

    Only the window positions ``cond.depends`` are perturbed: the others enter
    with basis weights whose value and first two derivatives vanish there.
    """
    w, deps = cond.width, cond.depends
    if cond.kind == "paper":
        # d log(T^-1 q exp(x)) = J_r^-1(r) x: analytic, no complex step needed.
        res = cond.residual(window[None])[0]
        return quaternion.right_jacobian_inv(res)[:, None, :]
    shape = (deps.size, 3, w, 4)
    stepped = quaternion.mul(np.broadcast_to(window.astype(complex), shape), _step_factors(w, deps))
    jac = np.imag(cond.residual(stepped)) / _COMPLEX_STEP  # (deps, 3 dirs, 3 comps)
    return np.transpose(jac, (2, 0, 1))


def _jr_inv_float(v):
    """``J_r^{-1}(v)`` (3, 3) as :func:`quatspline.rotations.quaternion.right_jacobian_inv`."""
    x, y, z = v
    t2 = x * x + y * y + z * z
    if t2 < _SMALL:
        c = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
    else:
        t = math.sqrt(t2)
        c = 1.0 / t2 - (1.0 + math.cos(t)) / (2.0 * t * math.sin(t))
    # I + K / 2 + c K^2 with K = [v]x and K^2 = v v^T - t2 I.
    d = 1.0 - c * t2
    return [
        [d + c * x * x, -0.5 * z + c * x * y, 0.5 * y + c * x * z],
        [0.5 * z + c * x * y, d + c * y * y, -0.5 * x + c * y * z],
        [-0.5 * y + c * x * z, 0.5 * x + c * y * z, d + c * z * z],
    ]


class EndRows:
    """Both end conditions' residuals and Jacobian rows at given control points.

    Parameters
    ----------
    start, end : EndCondition
        The conditions at ``T_0`` and ``T_{n-1}`` (the same kind).
    """

    def __init__(self, start: EndCondition, end: EndCondition):
        if start.kind != end.kind:
            raise ValueError(f"end conditions of different kinds: {start.kind!r}, {end.kind!r}")
        self.start, self.end = start, end
        self.kind = start.kind
        if self.kind == "paper":
            self._targets = [tuple(float(v) for v in c.target) for c in (start, end)]
            return
        w = start.width
        self._width = w
        self._deps = [cond.depends.tolist() for cond in (start, end)]
        self._batch = 1 + 3 * len(self._deps[0])
        # Evaluation points: (offset, basis derivatives) per end; all of one order.
        points = [cond._points for cond in (start, end)]
        self._order = points[0][0][2]
        self._offsets = [[off for _, off, _ in p] for p in points]
        nb = self._batch
        beta = [np.repeat(bt, nb, axis=1) for p in points for bt, _, _ in p]
        self._beta = np.concatenate(beta, axis=1)  # (order + 1, 2 P B, 3)
        self._npoints = len(points[0])
        self._h_ref = np.array([start._h_ref, end._h_ref])
        if self.kind == "clamped":
            self._target_h = np.stack([start.target * start._h_ref, end.target * end._h_ref])

    def _stepped_links(self, real_links, jinv):
        """Links (2 ends, B, w - 1, 3) of the complex-stepped windows, to first order in h.

        Batch element 0: the links; element ``1 + 3 a + d``: control ``deps[a]``
        moved to ``q exp(i h e_d)``. With ``d Omega_j = J_r^-1(Omega_j)
        (x_{j+1} - R(D_j)^T x_j)`` and ``J_r^-1(Omega) R(D)^T = J_r^-1(Omega)^T``,
        control ``p`` moves link ``p - 1`` by ``J_r^-1 e`` and link ``p`` by
        ``-J_r^-1^T e``: exactly what the complex step of the log gives
        (its imaginary part is linear in h = 1e-30).
        """
        # jinv: J_r^-1 of each link (2, w - 1, 3 comp, 3 dir).
        nlinks = real_links.shape[1]
        imag = np.zeros((2, self._batch, nlinks, 3))
        for side in range(2):
            for a, p in enumerate(self._deps[side]):
                rows = slice(1 + 3 * a, 4 + 3 * a)  # directions d = 0, 1, 2
                if p >= 1:
                    imag[side, rows, p - 1] = jinv[side, p - 1].T  # [d, comp]
                if p <= nlinks - 1:
                    imag[side, rows, p] = -jinv[side, p]  # [d, comp] = -J^-1[d, comp]
        return real_links[:, None] + (1j * _COMPLEX_STEP) * imag

    def evaluate(self, controls):
        """``(res_start, res_end, jac_start, jac_end, links_start, links_end)``.

        Residuals (3,); Jacobians (3, len(depends), 3) as
        :func:`quatspline.fit.end_conditions.jacobian_rows`; links: the real link window
        (``link_width``, 3) of each end (None for ``"paper"``), for
        :meth:`EndCondition.scale_links`.
        """
        q = controls
        if self.kind == "paper":
            out = []
            for pos, (tx, ty, tz, tw) in zip((0, -1), self._targets, strict=True):
                r = log(mul(conj((tx, ty, tz, tw)), q[pos].tolist()))
                out.append((np.array(r), np.array(_jr_inv_float(r))[:, None, :]))
            (rs, js), (re, je) = out
            return rs, re, js, je, None, None
        w = self._width
        # The windows' links and their J_r^-1 on Python floats (3 or 4 links per end).
        rows = q[:w].tolist(), q[-w:].tolist()
        link_list = [
            [log(mul(conj(p), r)) for p, r in zip(win[:-1], win[1:], strict=True)] for win in rows
        ]
        real_links = np.array(link_list)
        jinv = np.array([[_jr_inv_float(v) for v in side] for side in link_list])
        links = self._stepped_links(real_links, jinv)
        lk = np.concatenate(
            [links[s, :, off : off + 3] for s in range(2) for off in self._offsets[s]]
        )  # (2 P B, 3, 3)
        t2 = quaternion.dot3(lk, lk)
        q_prev = np.zeros((lk.shape[0], 4), dtype=lk.dtype)  # unused: rates only
        _, derivs = segment.evaluate(q_prev, lk, t2, self._beta, self._order, rotation=False)
        v = derivs[self._order - 1].reshape(2, self._npoints, self._batch, 3)
        if self.kind == "natural":
            res = v[:, 0]
        elif self.kind == "clamped":
            res = v[:, 0] - self._target_h[:, None, :]
        else:  # not-a-knot: jerk left minus right of the inner knot
            res = np.stack([v[0, 0] - v[0, 1], v[1, 1] - v[1, 0]])
        vals = np.real(res[:, 0])
        jac = np.imag(res[:, 1:]) / _COMPLEX_STEP  # (2, 3 deps, 3 comps)
        jac = jac.reshape(2, -1, 3, 3).transpose(0, 3, 1, 2)  # (2, 3 comps, deps, 3 dirs)
        return vals[0], vals[1], jac[0], jac[1], real_links[0], real_links[1]


def paper_end_controls(data):
    """End controls of the paper's eq. (17), (19) from data quaternions (n, 4).

    ``q_{-1} = Q_0 (Q_0^-1 Q_1)^-1`` and ``q_n = Q_{n-1} (Q_{n-2}^-1 Q_{n-1})``
    (shortest arcs), as tuples.
    """
    first, second, second_last, last = (tuple(data[k].tolist()) for k in (0, 1, -2, -1))
    q_start = mul(first, exp(log(mul(conj(first), second)), -1.0))
    q_end = mul(last, exp(log(mul(conj(second_last), last)), 1.0))
    return q_start, q_end
