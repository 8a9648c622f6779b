r"""Functions of one rotation vector as polynomials in its cross-product matrix.

For a rotation vector :math:`L` with :math:`\theta = |L|` and :math:`K = [L]_\times`,
every analytic function of :math:`K` reduces (by :math:`K^3 = -\theta^2 K`) to
:math:`c_0 I + c_1 K + c_2 K^2`, stored as the triple ``(c0, c1, c2)`` of
arrays. Products of such polynomials of the same ``L`` stay in this form, so
chains like :math:`J_r(aL) J_r^{-1}(L) \exp(-K)` cost a few scalar operations
per point instead of 3x3 matrix products. Used for the Newton Jacobian.

With :math:`A_s = \sin(s\theta)/\theta`, :math:`B_s = (1 - \cos s\theta)/\theta^2`,
:math:`C_s = (s\theta - \sin s\theta)/\theta^3`:

* :math:`R(\exp(sL)) = I + A_s K + B_s K^2`;
* :math:`s J_r(sL) = s I - B_s K + C_s K^2`;
* :math:`J_r^{-1}(L) = I + K/2 + (1/\theta^2 - (1 + \cos\theta)/(2\theta\sin\theta)) K^2`.
"""

from __future__ import annotations

import numpy as np

_SMALL = 1e-6  # (s theta)^2 below which series are used (truncation < 1e-18)


class LinkFunctions:
    """Polynomial coefficients of SO(3) functions of a batch of rotation vectors.

    Parameters
    ----------
    links : ndarray (n, 3)
        Rotation vectors ``L`` (rad); their norms must stay below pi.
    """

    def __init__(self, links):
        self.links = links
        self.t2 = np.einsum("ij,ij->i", links, links)
        self.outer = links[:, :, None] * links[:, None, :]

    def coefficients(self, s):
        """``(A_s, B_s, C_s)`` for scale ``s`` (scalar or (n,))."""
        x2 = s * s * self.t2
        small = x2 < _SMALL
        t2 = np.where(small, 1.0, self.t2) if small.any() else self.t2
        t = np.sqrt(t2)
        st = s * t
        sin, cos = np.sin(st), np.cos(st)
        a = sin / t
        b = (1.0 - cos) / t2
        c = (st - sin) / (t2 * t)
        if small.any():
            a = np.where(small, s * (1.0 - x2 / 6.0 + x2 * x2 / 120.0), a)
            b = np.where(small, s * s * (0.5 - x2 / 24.0 + x2 * x2 / 720.0), b)
            c = np.where(small, s**3 * (1 / 6 - x2 / 120.0 + x2 * x2 / 5040.0), c)
        return a, b, c

    def jr_inv(self, a1, b1):
        """``J_r^{-1}(L)`` from ``A_1, B_1`` (the unit-scale coefficients)."""
        t2 = self.t2
        small = t2 < _SMALL
        # (1 + cos t) / (2 t sin t) = (2 - t^2 B_1) / (2 t^2 A_1).
        with np.errstate(invalid="ignore", divide="ignore"):
            c = (2.0 * a1 - 2.0 + t2 * b1) / (2.0 * t2 * a1)
        if small.any():
            c = np.where(small, 1 / 12 + t2 / 720.0 + t2 * t2 / 30240.0, c)
        one = np.ones_like(t2)
        return one, 0.5 * one, c

    def mul(self, x, y):
        """Product of two polynomials of the same ``K`` (``K^3 = -theta^2 K``)."""
        t2 = self.t2
        z0 = x[0] * y[0]
        z1 = x[0] * y[1] + x[1] * y[0] - t2 * (x[1] * y[2] + x[2] * y[1])
        z2 = x[0] * y[2] + x[1] * y[1] + x[2] * y[0] - t2 * x[2] * y[2]
        return z0, z1, z2

    def matrix(self, p):
        """Dense matrices (n, 3, 3) of ``c0 I + c1 K + c2 K^2``, ``K^2 = L L^T - theta^2 I``."""
        c0, c1, c2 = p
        x, y, z = self.links[:, 0], self.links[:, 1], self.links[:, 2]
        m = c2[:, None, None] * self.outer
        diag = c0 - c2 * self.t2
        for k in range(3):
            m[:, k, k] += diag
        m[:, 0, 1] -= c1 * z
        m[:, 1, 0] += c1 * z
        m[:, 0, 2] += c1 * y
        m[:, 2, 0] -= c1 * y
        m[:, 1, 2] -= c1 * x
        m[:, 2, 1] += c1 * x
        return m
