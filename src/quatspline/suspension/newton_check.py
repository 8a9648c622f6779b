"""Independent formulation: Newton solve of the full constraint set on the upright pose.

Shares no code path with the closed-form chain (no arm angle, no sphere
intersection, no branch signs). Unknowns are the upright pose, 6 dof: the
wheel-centre position ``c`` (mm) and the rotation ``R`` from the design pose;
the body points are ``P = c + R (P0 - W0)``. The six equations are

* ``|L - lower_arm_front|^2``, ``|L - lower_arm_rear|^2`` (lower arm rigid),
* ``|U - upper_arm_front|^2``, ``|U - upper_arm_rear|^2`` (upper arm rigid),
* ``|T - tie_rod_inner|^2`` (tie-rod length; the inner point moved by
  ``rack * rack_axis`` for a rack travel),

each equal to its design value, and ``c_z = W0_z + travel``. For a MacPherson
strut the upper-arm rows are replaced by the strut line: ``(R n_k) . (C - S) = 0``
for two unit vectors ``n_1, n_2`` across the design strut axis (``C`` the top
mount, ``S`` the upright's ``strut_lower``), i.e. the top mount lies on the
strut axis carried by the upright. Newton updates
are ``c += dc``, ``R = exp([d]x) R`` (space-frame increment ``d``). The
assembly mode is selected by continuation from the design pose. The exact
rates follow from the same Jacobian: ``J [dc/ds; w_s] = e_6``.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from quatspline.errors import ConvergenceError
from quatspline.suspension.geometry import Geometry

__all__ = ["newton_pose"]

_PAIRS = {
    "double-wishbone": (
        ("lower_ball_joint", "lower_arm_front"),
        ("lower_ball_joint", "lower_arm_rear"),
        ("upper_ball_joint", "upper_arm_front"),
        ("upper_ball_joint", "upper_arm_rear"),
        ("tie_rod_outer", "tie_rod_inner"),
    ),
    "macpherson": (
        ("lower_ball_joint", "lower_arm_front"),
        ("lower_ball_joint", "lower_arm_rear"),
        ("tie_rod_outer", "tie_rod_inner"),
    ),
}


def _across(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors perpendicular to ``axis`` and to each other."""
    a = axis / np.linalg.norm(axis)
    n1 = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
    n1 /= np.linalg.norm(n1)
    return n1, np.cross(a, n1)


def _residual_and_jacobian(geometry: Geometry, c, mat, travel, rack):
    g = geometry.hardpoints
    w0 = g["wheel_center"]
    n = c.shape[0]
    res = np.empty((n, 6))
    jac = np.zeros((n, 6, 6))
    row = -1
    for row, (moving, fixed) in enumerate(_PAIRS[geometry.mechanism]):
        arm = mat @ (g[moving] - w0)  # P - c, (n, 3)
        ground = g[fixed]
        if fixed == "tie_rod_inner":  # the rack moves it
            ground = ground + rack[:, None] * geometry.rack_axis
        d = c + arm - ground
        r0 = g[moving] - g[fixed]
        res[:, row] = np.einsum("ij,ij->i", d, d) - np.dot(r0, r0)
        jac[:, row, :3] = 2.0 * d
        jac[:, row, 3:] = 2.0 * np.cross(arm, d)
    if geometry.mechanism == "macpherson":
        top = g["strut_top"]
        s = c + mat @ (g["strut_lower"] - w0)
        for k, nk in enumerate(_across(g["strut_top"] - g["strut_lower"]), start=row + 1):
            m = mat @ nk  # across the strut axis, carried by the upright
            res[:, k] = np.einsum("ij,ij->i", m, top - s)
            jac[:, k, :3] = -m
            jac[:, k, 3:] = np.cross(m, top - c)
    res[:, 5] = c[:, 2] - (w0[2] + travel)
    jac[:, 5, 2] = 1.0
    return res, jac


def newton_pose(
    geometry: Geometry, travel, steps: int | None = None, max_iter: int = 30, rack=None
):
    """Upright pose and space-frame rate from a general Newton solve.

    Parameters
    ----------
    geometry : Geometry
        Hardpoints in mm (design pose).
    travel : array_like, shape (n,)
        Vertical wheel travel in mm.
    rack : array_like, shape (n,), optional
        Rack travel in mm: ``tie_rod_inner`` moved by ``rack * rack_axis``
        (continued from the design pose together with the travel).
    steps : int, optional
        Continuation steps from the design pose (default: one per 20 mm).
    max_iter : int
        Newton iterations per continuation step.

    Returns
    -------
    rotation : Rotation
        Upright rotation from the design pose.
    wheel_center : ndarray, shape (n, 3)
        mm, vehicle frame.
    omega_space : ndarray, shape (n, 3)
        Space-frame angular velocity in rad/mm.
    wheel_center_velocity : ndarray, shape (n, 3)

    Raises
    ------
    ConvergenceError
        If a continuation step does not converge.
    """
    t = np.atleast_1d(np.asarray(travel, dtype=float))
    r = np.zeros_like(t) if rack is None else np.broadcast_to(np.asarray(rack, float), t.shape)
    g = geometry.hardpoints
    n = t.size
    c = np.tile(g["wheel_center"], (n, 1))
    rot = Rotation.identity(n)
    if steps is None:
        steps = max(1, int(np.ceil(max(np.max(np.abs(t)), np.max(np.abs(r))) / 20.0)))
    # Steps fall to the rounding floor (~1e-13 mm, ~1e-16 rad) quadratically; once
    # below these bounds one more step polishes to that floor.
    tol_mm, tol_rad = 1e-9, 1e-12
    for lam in np.arange(1, steps + 1) / steps:
        tl, rl = lam * t, lam * r
        polished = False
        for _ in range(max_iter):
            res, jac = _residual_and_jacobian(geometry, c, rot.as_matrix(), tl, rl)
            step = -np.linalg.solve(jac, res[..., None])[..., 0]
            c = c + step[:, :3]
            rot = Rotation.from_rotvec(step[:, 3:]) * rot
            if polished:
                break
            polished = (
                np.max(np.abs(step[:, :3])) <= tol_mm and np.max(np.abs(step[:, 3:])) <= tol_rad
            )
        else:
            raise ConvergenceError(
                f"Newton pose solve did not converge at continuation {lam:.3f}",
                iterations=max_iter,
                residual=float(np.max(np.abs(res))),
            )
    _, jac = _residual_and_jacobian(geometry, c, rot.as_matrix(), t, r)
    rhs = np.zeros((n, 6, 1))
    rhs[:, 5, 0] = 1.0
    rates = np.linalg.solve(jac, rhs)[..., 0]
    return rot, c, rates[:, 3:], rates[:, :3]
