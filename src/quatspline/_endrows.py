r"""Residuals and Jacobians of both end conditions of a Newton step, at once.

:class:`EndRows` gives, for control points ``q_{-1} .. q_n`` (scalar-last,
``(n + 2, 4)``), the start and end residuals of
:class:`quatspline.boundary.EndCondition` and their Jacobian rows for the
right perturbation ``q_c <- q_c exp(x_c)``:

* ``"paper"``: ``r = log(T^{-1} q)``, Jacobian ``J_r^{-1}(r)`` (analytic), on
  Python floats (one quaternion per end: numpy calls would cost more than
  the arithmetic);
* derivative conditions (natural, clamped, not-a-knot): the complex step,
  as in :func:`quatspline.solvers._end_rows`, but both ends, every
  evaluation point and the unperturbed window go through one pass of the
  reference kernel (:func:`quatspline._kernel.evaluate`), so a Newton step
  pays the numpy call overhead once, not once per end, point and use.
  Batch element 0 of each end is the unperturbed window: its real part is
  the residual (the complex-step value, equal to the real evaluation to
  rounding), the others' imaginary parts the Jacobian.

Rotation vectors in rad; end residuals in units of the end spacing
(:mod:`quatspline.boundary`).
"""

from __future__ import annotations

import math

import numpy as np

from quatspline import _kernel, _quat
from quatspline._floatquat import SMALL as _SMALL
from quatspline._floatquat import conj, log, mul
from quatspline.boundary import EndCondition

__all__ = ["EndRows"]

_COMPLEX_STEP = 1e-30


def _jr_inv_float(v):
    """``J_r^{-1}(v)`` (3, 3) as :func:`quatspline._quat.right_jacobian_inv`."""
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
        :func:`quatspline.solvers._end_rows`; links: the real link window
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
        t2 = _quat.dot3(lk, lk)
        q_prev = np.zeros((lk.shape[0], 4), dtype=lk.dtype)  # unused: rates only
        _, derivs = _kernel.evaluate(q_prev, lk, t2, self._beta, self._order, rotation=False)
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
