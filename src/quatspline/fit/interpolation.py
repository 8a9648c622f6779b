r"""The interpolation conditions (paper eq. 11): residual and Jacobian, reference form.

Unknowns are the ``n + 2`` control quaternions ``q_{-1}, ..., q_n``
(scalar-last, array positions ``0 .. n + 1``); the conditions are

.. math:: r_i = \log\big(Q_i^{-1}\, q_{i-1} (q_{i-1}^{-1} q_i)^{a_i}
          (q_i^{-1} q_{i+1})^{b_i}\big) = 0, \qquad i = 0..n-1,

with ``a_i = B~_i(T_i)``, ``b_i = B~_{i+1}(T_i)``
(:func:`quatspline.basis.cumulative.interpolation_weights`). The Jacobian is
taken for the right perturbation ``q_c <- q_c exp(x_c)``. These functions are
the reference; :mod:`quatspline.fit.interpolation_fast` computes the same
residuals and blocks column-wise for Newton, and the tests compare both.
"""

from __future__ import annotations

import numpy as np

from quatspline.rotations import quaternion
from quatspline.rotations.so3_functions import LinkFunctions

__all__ = ["MAX_LINK_ANGLE", "interpolation_residual", "interpolation_blocks", "link_vectors"]

# A link (relative rotation between neighbouring control points) this close to
# pi rad has an ill-defined shortest arc: the curve would jump.
MAX_LINK_ANGLE = np.pi - 1e-6


def link_vectors(controls: np.ndarray) -> np.ndarray:
    """Rotation vectors ``Omega_c = log(q_{c-1}^-1 q_c)``, c = 0..n, shape (n + 1, 3)."""
    return quaternion.log(
        quaternion.mul(quaternion.conj(controls[..., :-1, :]), controls[..., 1:, :])
    )


def interpolation_residual(controls, data, a, b):
    """Residuals ``r_i`` (n, 3) in rad of the interpolation conditions."""
    links = link_vectors(controls)
    p = quaternion.mul(
        quaternion.mul(controls[:-2], quaternion.exp(links[:-1], a)),
        quaternion.exp(links[1:], b),
    )
    return quaternion.log(quaternion.mul(quaternion.conj(data), p))


def interpolation_blocks(controls, data, a, b, residual):
    """Jacobian blocks (3, n, 3, 3) of the interpolation rows.

    Block ``[j, i]`` is ``d r_i / d x_{i-1+j}`` for the right perturbation
    ``q_c <- q_c exp(x_c)``. With ``D_c = q_{c-1}^-1 q_c = exp(Omega_c)``,
    ``A = exp(a_i Omega_i)``, ``B = exp(b_i Omega_{i+1})`` the SO(3) chain rule
    gives ``d Omega_c = J_r^-1(Omega_c) (x_c - R(D_c)^T x_{c-1})``,
    ``exp(s (Omega + d)) = exp(s Omega) exp(s J_r(s Omega) d)`` and

    ``d r_i = J_r^-1(r_i) [R(B)^T (R(A)^T - G_1 R(D_i)^T) x_{i-1}
    + (R(B)^T G_1 - G_2 R(D_{i+1})^T) x_i + G_2 x_{i+1}]``,

    ``G_1 = a_i J_r(a_i Omega_i) J_r^-1(Omega_i)``, ``G_2`` likewise with ``b_i``,
    ``Omega_{i+1}``. Every factor but two is a function of a single link, so it
    is formed as a polynomial in that link's cross-product matrix
    (:mod:`quatspline.rotations.so3_functions`); ``J_r^-1(r_i)`` multiplies all three blocks.
    The Jacobian is exact, so the Newton direction is a descent direction of
    the residual norm even far from the solution (needed by the line search).
    """
    links = link_vectors(controls)
    f1 = LinkFunctions(links[:-1])  # Omega_i of row i
    f2 = LinkFunctions(links[1:])  # Omega_{i+1} of row i
    a1, b1, _ = f1.coefficients(1.0)
    a2, b2, _ = f2.coefficients(1.0)
    aa, ba, ca = f1.coefficients(a)
    ab_, bb, cb = f2.coefficients(b)
    one = np.ones_like(a)
    g1 = f1.mul((a, -ba, ca), f1.jr_inv(a1, b1))  # a J_r(a L1) J_r^-1(L1)
    g2 = f2.mul((b, -bb, cb), f2.jr_inv(a2, b2))
    p1 = f1.mul(g1, (one, -a1, b1))  # G1 R(D_i)^T
    p1 = (one - p1[0], -aa - p1[1], ba - p1[2])  # R(A)^T - G1 R(D_i)^T
    h2 = f2.mul(g2, (one, -a2, b2))  # G2 R(D_{i+1})^T
    rb_t = f2.matrix((one, -ab_, bb))
    fr = LinkFunctions(residual)
    jr_inv = fr.matrix(fr.jr_inv(*fr.coefficients(1.0)[:2]))
    blocks = np.empty((3, data.shape[0], 3, 3))
    blocks[0] = jr_inv @ (rb_t @ f1.matrix(p1))
    blocks[1] = jr_inv @ (rb_t @ f1.matrix(g1) - f2.matrix(h2))
    blocks[2] = jr_inv @ f2.matrix(g2)
    return blocks
