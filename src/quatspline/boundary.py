r"""End conditions of the quaternion B-spline as residual equations.

Each boundary condition adds one 3-vector equation at each end, so that the
``n`` interpolation conditions and the two end equations determine the
``n + 2`` control points ``q_{-1}, ..., q_n``. Residuals are made
dimensionless (rad) by the end segment length ``h`` (computed in units of
``h``: no power of ``h`` is formed, so any time scale works):

* ``"paper"``: eq. (17) and (19) of Houdek et al.,
  :math:`q_{-1} = Q_0 (Q_0^{-1} Q_1)^{-1}`, :math:`q_n = Q_{n-1} (Q_{n-2}^{-1} Q_{n-1})`;
  residual :math:`\log(\hat q^{-1} q)`.
* ``"natural"``: zero angular acceleration at :math:`T_0` and :math:`T_{n-1}`;
  residual :math:`h^2 \dot\omega`.
* ``"clamped"``: prescribed body-frame angular velocity at both ends;
  residual :math:`h (\omega - \omega_{given})`.
* ``"not-a-knot"``: continuous angular jerk at :math:`T_1` and :math:`T_{n-2}`;
  residual :math:`h^3 (\ddot\omega_{left} - \ddot\omega_{right})`.

A condition at the start depends on the first ``width`` control points, one at
the end on the last ``width``; the equations are evaluated on such a window of
control points, which may carry batch axes and be complex (for the complex step
Jacobian in :mod:`quatspline.solvers`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from quatspline import _kernel, _quat

__all__ = ["BOUNDARIES", "EndCondition"]

BOUNDARIES = ("paper", "natural", "clamped", "not-a-knot")

# Evaluation points of each condition: (segment, u, derivative order), written
# for the start; at the end, segments count back from the last and u -> 1 - u.
_POINTS = {
    "natural": [(0, 0.0, 2)],
    "clamped": [(0, 0.0, 1)],
    "not-a-knot": [(0, 1.0, 3), (1, 0.0, 3)],
}


def _basis_derivatives_at(coeffs, u, h):
    """:func:`quatspline._kernel.basis_derivatives` at one point, on Python floats.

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
            return _quat.log(_quat.mul(_quat.conj(self.target), window[..., 0, :]))
        links = _quat.log(_quat.mul(_quat.conj(window[..., :-1, :]), window[..., 1:, :]))
        return self.residual_links(links)

    def _derivatives(self, links: np.ndarray):
        """Per evaluation point: basis derivatives and the curve's, in units of ``h``.

        Time is measured in units of the end segment's length ``h``, so the
        values are ``h^k`` times the k-th derivatives, computed without
        forming ``h^k`` (no overflow or underflow at any time scale).
        """
        theta2 = _quat.dot3(links, links)
        batch = links.shape[:-2]
        out = []
        for beta, off, order in self._points:
            lk = links[..., off : off + 3, :].reshape(-1, 3, 3)
            t2 = theta2[..., off : off + 3].reshape(-1, 3)
            b = np.broadcast_to(beta, (beta.shape[0], lk.shape[0], 3))
            q_prev = np.zeros((lk.shape[0], 4), dtype=lk.dtype)  # unused: rates only
            _, derivs = _kernel.evaluate(q_prev, lk, t2, b, order=order, rotation=False)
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
            beta = _basis_derivatives_at(self.coeffs[seg].tolist(), u, self.h[seg] / self._h_ref)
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
        theta = np.sqrt(_quat.dot3(links, links)).tolist()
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
