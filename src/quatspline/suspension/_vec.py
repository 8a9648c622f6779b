"""Vectorised 3-D helpers: sphere intersection and its implicit derivatives.

All arrays are stacks of shape ``(n, 3)`` (points, vectors) or ``(n,)``.
"""

from __future__ import annotations

import numpy as np

from quatspline.rotations.quaternion import cross3 as cross  # np.cross's products, no overhead


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot product."""
    return np.einsum("...i,...i->...", a, b)


def norm(a: np.ndarray) -> np.ndarray:
    """Row-wise Euclidean norm."""
    return np.sqrt(dot(a, a))


def trilaterate(p1, p2, p3, r1, r2, r3, sign):
    """Intersection of three spheres, one of its two mirror-image branches.

    Parameters
    ----------
    p1, p2, p3 : ndarray, shape (n, 3) or (3,)
        Sphere centres (not collinear).
    r1, r2, r3 : float
        Radii.
    sign : float
        +1 or -1: the branch on the side ``+(p2-p1) x (p3-p1)`` or the other.

    Returns
    -------
    point : ndarray, shape (n, 3)
    h2 : ndarray, shape (n,)
        Squared height of the point over the plane of the centres; negative
        where the spheres do not meet (the point is then the clipped ``h2=0``
        point, which the caller must reject).
    """
    d12 = p2 - p1
    d = norm(d12)
    ex = d12 / d[..., None]
    d13 = p3 - p1
    i = dot(ex, d13)
    t = d13 - i[..., None] * ex
    j = norm(t)
    ey = t / j[..., None]
    ez = cross(ex, ey)
    x = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d)
    y = (r1 * r1 - r3 * r3 + i * i + j * j - 2.0 * i * x) / (2.0 * j)
    h2 = r1 * r1 - x * x - y * y
    z = sign * np.sqrt(np.maximum(h2, 0.0))
    return p1 + x[..., None] * ex + y[..., None] * ey + z[..., None] * ez, h2


def sphere_point_rates(p, centres, d_centres, dd_centres=None, d_half_r2=None, dd_half_r2=None):
    """First and second derivatives of a point kept at given distances from three centres.

    Differentiates ``|p - c_k|^2 = r_k^2`` (implicit function theorem):
    ``J p' = b1`` and ``J p'' = b2`` with ``J`` the rows ``(p - c_k)``,
    ``b1_k = (p - c_k).c_k' + (r_k^2/2)'`` and
    ``b2_k = (p - c_k).c_k'' - |p' - c_k'|^2 + (r_k^2/2)''``.

    Parameters
    ----------
    p : ndarray, shape (n, 3)
        The point, on all three spheres.
    centres, d_centres, dd_centres : sequence of 3 arrays broadcastable to (n, 3)
        Centres and their first and second derivatives (zeros for fixed centres).
        ``dd_centres=None`` skips the second derivative.
    d_half_r2, dd_half_r2 : sequence of 3 arrays broadcastable to (n,), optional
        First and second derivatives of ``r_k^2 / 2``; ``None``: constant radii.

    Returns
    -------
    dp : ndarray, shape (n, 3)
    ddp : ndarray, shape (n, 3) or None
    """
    rows = [p - c for c in centres]
    d_half_r2 = (0.0, 0.0, 0.0) if d_half_r2 is None else d_half_r2
    dd_half_r2 = (0.0, 0.0, 0.0) if dd_half_r2 is None else dd_half_r2
    # Cramer's rule: J^-1 has columns r2 x r3, r3 x r1, r1 x r2 over det(J). Unlike
    # np.linalg.solve it never raises; a singular (tangent) row gives inf/nan.
    adj = (cross(rows[1], rows[2]), cross(rows[2], rows[0]), cross(rows[0], rows[1]))
    with np.errstate(divide="ignore", invalid="ignore"):
        inv_det = 1.0 / dot(rows[0], adj[0])

        def solve(rhs):
            return (
                sum(rk[..., None] * ak for rk, ak in zip(rhs, adj, strict=True))
                * inv_det[..., None]
            )

        dp = solve([dot(r, dc) + e for r, dc, e in zip(rows, d_centres, d_half_r2, strict=True)])
        if dd_centres is None:
            return dp, None
        ddp = solve(
            [
                dot(r, ddc) - dot(dp - dc, dp - dc) + e
                for r, dc, ddc, e in zip(rows, d_centres, dd_centres, dd_half_r2, strict=True)
            ]
        )
    return dp, ddp


def frame(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Right-handed orthonormal frames (columns e1, e2, e3) from two non-parallel vectors.

    ``e1 = a/|a|``, ``e3 = (a x b)/|a x b|``, ``e2 = e3 x e1``; shape (n, 3, 3).
    """
    e1 = a / norm(a)[..., None]
    c = cross(a, b)
    e3 = c / norm(c)[..., None]
    e2 = cross(e3, e1)
    return np.stack([e1, e2, e3], axis=-1)


def vee_of_skew_part(m: np.ndarray) -> np.ndarray:
    """Vector ``w`` of the skew-symmetric part of ``m``, i.e. ``[w]x = (m - m^T)/2``."""
    return 0.5 * np.stack(
        [m[..., 2, 1] - m[..., 1, 2], m[..., 0, 2] - m[..., 2, 0], m[..., 1, 0] - m[..., 0, 1]],
        axis=-1,
    )


def rigid_rates(a, b, da, db, dda=None, ddb=None):
    """Angular velocity (and acceleration) of a rigid body from two body-fixed vectors.

    With ``A = [a, b, c]`` (columns, ``c = a x b``) and ``A' = [w]x A``, ``w``
    is the vee of the skew part of ``A' A^-1``; likewise
    ``A'' = ([al]x + [w]x^2) A`` gives ``al`` as the vee of the skew part of
    ``A'' A^-1`` (``[w]x^2`` is symmetric). ``A^-1`` has the rows
    ``b x c, c x a, c`` over ``|c|^2``, so any float dtype works (no LAPACK).
    All vectors in the same (space) frame; derivatives with respect to any
    common parameter.

    Returns
    -------
    w : ndarray, shape (n, 3)
    al : ndarray, shape (n, 3) or None
    asym : ndarray, shape (n,)
        ``|sym(A' A^-1)|`` (Frobenius): zero for an exactly rigid motion; a
        self-check of the point rates.
    """
    c = cross(a, b)
    inv_rows = (cross(b, c), cross(c, a), c)
    c2 = dot(c, c)

    def times_inv(cols):
        return (
            sum(np.einsum("...i,...j->...ij", x, r) for x, r in zip(cols, inv_rows, strict=True))
            / (c2[..., None, None])
        )

    dc = cross(da, b) + cross(a, db)
    m1 = times_inv((da, db, dc))
    w = vee_of_skew_part(m1)
    sym = 0.5 * (m1 + np.swapaxes(m1, -1, -2))
    asym = np.sqrt(np.einsum("...ij,...ij->...", sym, sym))
    if dda is None:
        return w, None, asym
    ddc = cross(dda, b) + 2.0 * cross(da, db) + cross(a, ddb)
    return w, vee_of_skew_part(times_inv((dda, ddb, ddc))), asym


def quat_from_matrix(m: np.ndarray) -> np.ndarray:
    """Unit quaternions ``(x, y, z, w)`` of rotation matrices, in the dtype of ``m``.

    Shepperd's method (the largest of ``w, x, y, z`` is computed from the
    diagonal, the others from off-diagonal sums), like scipy but dtype-generic
    so that it can run in extended precision; ``w >= 0`` is not enforced.
    """
    d0, d1, d2 = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    tr = d0 + d1 + d2
    choice = np.argmax(np.stack([d0, d1, d2, tr], axis=-1), axis=-1)
    q = np.empty(m.shape[:-2] + (4,), dtype=m.dtype)
    for k in range(3):
        sel = choice == k
        if not np.any(sel):
            continue
        mm = m[sel]
        i, j, h = k, (k + 1) % 3, (k + 2) % 3
        qi = 1.0 - tr[sel] + 2.0 * mm[:, i, i]
        qk = np.empty((mm.shape[0], 4), dtype=m.dtype)
        qk[:, i] = qi
        qk[:, j] = mm[:, j, i] + mm[:, i, j]
        qk[:, h] = mm[:, h, i] + mm[:, i, h]
        qk[:, 3] = mm[:, h, j] - mm[:, j, h]
        q[sel] = qk
    sel = choice == 3
    if np.any(sel):
        mm = m[sel]
        qk = np.empty((mm.shape[0], 4), dtype=m.dtype)
        qk[:, 0] = mm[:, 2, 1] - mm[:, 1, 2]
        qk[:, 1] = mm[:, 0, 2] - mm[:, 2, 0]
        qk[:, 2] = mm[:, 1, 0] - mm[:, 0, 1]
        qk[:, 3] = 1.0 + tr[sel]
        q[sel] = qk
    return q / norm(q)[..., None]
