r"""Evaluation of the cumulative quaternion B-spline on one segment per point.

On segment :math:`i` the curve is

.. math:: Q(t) = q_{i-1} \prod_{m=1}^{3} \exp(\beta_m(t)\, \Omega_{i-1+m}),
          \qquad \Omega_c = \log(q_{c-1}^{-1} q_c),

with :math:`\beta_m = \tilde B_{i-1+m}` the cumulative basis. Derivatives use
the O(k) recurrence of Sommer et al. (2020) for the body-frame angular
velocity :math:`\omega` (:math:`\dot R = R [\omega]_\times`), its first and
second time derivatives. With :math:`A_m = \exp(\beta_m \Omega_m)`,
:math:`d = \dot\beta_m \Omega_m` and :math:`y_k = A_m^T \omega^{(k)}`:

.. math::
    \omega &\leftarrow y_0 + d \\
    \dot\omega &\leftarrow y_1 + y_0 \times d + \ddot\beta_m \Omega_m \\
    \ddot\omega &\leftarrow y_2 + 2\, y_1 \times d - (d \times y_0) \times d
                 + y_0 \times \ddot\beta_m \Omega_m + \dddot\beta_m \Omega_m

Space-frame values follow from :math:`\omega_s = R\omega`,
:math:`\dot\omega_s = R\dot\omega` and
:math:`\ddot\omega_s = R(\ddot\omega + \omega\times\dot\omega)`.

Works on real or complex arrays (complex step differentiation).
Quaternions are scalar-last.
"""

from __future__ import annotations

import numpy as np

from quatspline.rotations import quaternion

__all__ = ["basis_derivatives", "evaluate", "to_space_frame"]


def basis_derivatives(coeffs, u, h, order):
    """Cumulative basis values and t-derivatives at local parameters ``u``.

    Parameters
    ----------
    coeffs : ndarray, shape (N, 3, 4)
        Polynomial coefficients in u (ascending powers) per point.
    u : ndarray, shape (N,)
        Local parameter on the segment.
    h : ndarray, shape (N,)
        Segment length in units of t.
    order : int
        Highest derivative wanted (0..3).

    Returns
    -------
    ndarray, shape (order + 1, N, 3)
        ``[k]`` is the k-th derivative with respect to t.
    """
    c0, c1, c2, c3 = (coeffs[..., p] for p in range(4))
    uu = u[:, None]
    out = [c0 + uu * (c1 + uu * (c2 + uu * c3))]
    if order >= 1:
        inv_h = (1.0 / h)[:, None]
        out.append((c1 + uu * (2.0 * c2 + uu * (3.0 * c3))) * inv_h)
    if order >= 2:
        out.append((2.0 * c2 + 6.0 * c3 * uu) * inv_h**2)
    if order >= 3:
        out.append(np.broadcast_to(6.0 * c3 * inv_h**3, c3.shape))
    return np.stack(out)


def evaluate(q_prev, links, theta2, beta, order=0, rotation=True):
    """Rotation and body-frame derivatives of the curve, point by point.

    Parameters
    ----------
    q_prev : ndarray, shape (N, 4)
        Control quaternion ``q_{i-1}`` of each point's segment.
    links : ndarray, shape (N, 3, 3)
        Link rotation vectors ``Omega_{i}, Omega_{i+1}, Omega_{i+2}`` (rad).
    theta2 : ndarray, shape (N, 3)
        Their squared norms.
    beta : ndarray, shape (>= order + 1, N, 3)
        Cumulative basis and its t-derivatives (:func:`basis_derivatives`).
    order : int
        0 for the rotation only; k = 1, 2, 3 adds body-frame angular velocity,
        acceleration and jerk.
    rotation : bool
        Whether to compute the rotation (needed for ``order == 0`` and for
        space-frame output).

    Returns
    -------
    quat : ndarray (N, 4) or None
        Scalar-last unit quaternions.
    derivs : list of ndarray (N, 3)
        ``[omega, omega_dot, omega_ddot][:order]``, body frame.
    """
    c, k = quaternion.half_angle_terms(theta2, beta[0])
    factors = np.concatenate([links * k[..., None], c[..., None]], axis=-1)  # (N, 3, 4)
    quat = None
    if rotation or order == 0:
        quat = quaternion.mul(
            quaternion.mul(quaternion.mul(q_prev, factors[:, 0]), factors[:, 1]), factors[:, 2]
        )
    if order == 0:
        return quat, []
    w = w1 = w2 = None
    for m in range(3):
        om = links[:, m]
        d = beta[1, :, m, None] * om
        d1 = beta[2, :, m, None] * om if order >= 2 else None
        if m == 0:  # omega is zero before the first factor
            w = d
            if order >= 2:
                w1 = d1
            if order >= 3:
                w2 = beta[3, :, m, None] * om
            continue
        e = factors[:, m]
        y0 = quaternion.rotate_inv(e, w)
        if order >= 3:
            y1 = quaternion.rotate_inv(e, w1)
            y2 = quaternion.rotate_inv(e, w2)
            w2 = (
                y2
                + 2.0 * quaternion.cross3(y1, d)
                - quaternion.cross3(quaternion.cross3(d, y0), d)
                + quaternion.cross3(y0, d1)
                + beta[3, :, m, None] * om
            )
            w1 = y1 + quaternion.cross3(y0, d) + d1
        elif order >= 2:
            w1 = quaternion.rotate_inv(e, w1) + quaternion.cross3(y0, d) + d1
        w = y0 + d
    return quat, [w, w1, w2][:order]


def to_space_frame(quat, derivs):
    """Convert body-frame ``[omega, omega_dot, omega_ddot]`` to the space frame."""
    out = [quaternion.rotate(quat, derivs[0])]
    if len(derivs) >= 2:
        out.append(quaternion.rotate(quat, derivs[1]))
    if len(derivs) >= 3:
        out.append(quaternion.rotate(quat, derivs[2] + quaternion.cross3(derivs[0], derivs[1])))
    return out


def swing_bounds(coeffs, links) -> np.ndarray:
    """Upper bounds (rad, per segment) of the curve's distance from its data arcs, O(n).

    On segment i the curve is ``q_{i-1} prod_m exp(beta_m(t) w_{i+m})`` with
    nondecreasing cumulative basis ``beta_m``; by the triangle inequality of
    the rotation angle its distance to ``Q_i = s(T_i)`` is at most
    ``sum_m (beta_m(t) - beta_m(T_i)) |w_{i+m}|`` and to ``Q_{i+1}`` the rest
    of ``D_i = sum_m (beta_m(T_{i+1}) - beta_m(T_i)) |w_{i+m}|``, so its
    distance to the shortest arc between them is at most ``D_i / 2``.
    ``coeffs`` (n - 1, 3, 4) as :func:`basis_derivatives`, ``links`` (n + 1, 3);
    returns ``D_i / 2``, shape (n - 1,).
    """
    rise = coeffs[:, :, 1:].sum(axis=2)  # beta_m(T_{i+1}) - beta_m(T_i)
    norms = np.sqrt(quaternion.dot3(links, links))
    return 0.5 * (rise[:, 0] * norms[:-2] + rise[:, 1] * norms[1:-1] + rise[:, 2] * norms[2:])
