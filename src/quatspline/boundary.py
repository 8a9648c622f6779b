r"""End conditions of the quaternion B-spline as residual equations.

Each boundary condition adds one 3-vector equation at each end, so that the
``n`` interpolation conditions and the two end equations determine the
``n + 2`` control points ``q_{-1}, ..., q_n``. Residuals are made
dimensionless (rad) by the end segment length ``h``:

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

    def residual(self, window: np.ndarray) -> np.ndarray:
        """Residual (rad) from a window (..., width, 4) of control points."""
        if self.kind == "paper":
            return _quat.log(_quat.mul(_quat.conj(self.target), window[..., 0, :]))
        links = _quat.log(_quat.mul(_quat.conj(window[..., :-1, :]), window[..., 1:, :]))
        theta2 = _quat.dot3(links, links)
        values = []
        for rel, u, order in _POINTS[self.kind]:
            seg = self._segment(rel)
            if self.side == "end":
                u = 1.0 - u
            # Window offset of the segment's first control point q_{seg-1}.
            if self.side == "start":
                off = rel
            else:
                off = self.width - 4 - rel
            beta = _kernel.basis_derivatives(
                self.coeffs[seg][None], np.array([u]), self.h[seg : seg + 1], order
            )
            batch = window.shape[:-2]
            q_prev = window[..., off, :].reshape(-1, 4)
            lk = links[..., off : off + 3, :].reshape(-1, 3, 3)
            t2 = theta2[..., off : off + 3].reshape(-1, 3)
            b = np.broadcast_to(beta, (beta.shape[0], lk.shape[0], 3))
            _, derivs = _kernel.evaluate(q_prev, lk, t2, b, order=order, rotation=False)
            values.append(derivs[order - 1].reshape(*batch, 3))
        h = self.h[self._segment(0)]
        if self.kind == "natural":
            return values[0] * h**2
        if self.kind == "clamped":
            return (values[0] - self.target) * h
        # not-a-knot: jerk at the inner knot from both sides (left minus right).
        left, right = (values[0], values[1]) if self.side == "start" else (values[1], values[0])
        return (left - right) * h**3
