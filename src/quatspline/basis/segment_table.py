r"""Fast evaluation of rotations and body-frame angular velocity.

The same curve as :mod:`quatspline.basis.segment` (which stays the differentiable
reference, checked against this module in the tests), arranged for speed:

* per segment, a table of everything a query needs: the segment start and
  inverse length, the half-angle polynomials
  :math:`\varphi_m(u) = \tfrac{1}{2} |\Omega_m| \tilde B_{i-1+m}(u)`,
  the control quaternion :math:`q_{i-1}`, the unit link axes
  :math:`n_m = \Omega_m / |\Omega_m|`, and :math:`n_1 \cdot n_2`,
  :math:`n_1 \times n_2`; one gather per block of queries fetches it;
* columns as separate 1-D arrays (no stacking), products of quaternions about
  fixed axes expanded by hand, and work in blocks that stay in cache;
* segment lookup through a uniform grid of bins over the knots, with a
  vectorised correction step, instead of a binary search.

Quaternions are scalar-last. Body frame: :math:`\dot R = R[\omega]_\times`.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["SegmentLookup", "SegmentTable", "evaluate_point", "evaluate_point_jet", "point_rows"]

_BLOCK = 4096  # measured best on a 2-core x86_64 box (cache-resident temporaries)
_MAX_BINS = 1 << 20


class SegmentTable:
    """Per-segment constants of a fitted curve, and its fast evaluation.

    Parameters
    ----------
    times : ndarray (n,)
        Data times (the interior knots).
    coeffs : ndarray (n - 1, 3, 4)
        Cumulative basis coefficients in u per segment.
    q_prev : ndarray (n - 1, 4)
        Control quaternion ``q_{i-1}`` of each segment, scalar-last.
    links : ndarray (n - 1, 3, 3)
        Link rotation vectors ``Omega_i, Omega_{i+1}, Omega_{i+2}`` per segment.
    """

    def __init__(self, times, coeffs, q_prev, links):
        theta, axes = [], []
        for m in range(3):
            th, ax = _norm_and_axis(links[:, m, 0], links[:, m, 1], links[:, m, 2])
            theta.append(th)
            axes.append(ax)
        self._fill(times, coeffs, q_prev, theta, axes)

    @classmethod
    def from_controls(cls, times, coeffs, controls, links):
        """Table from all control quaternions (n + 1, 4) and their links (n + 1, 3).

        The same table as ``SegmentTable(times, coeffs, controls[:n - 1],
        links[i:i + 3] per segment i)``, with each link's norm and axis computed once.
        """
        nseg = times.size - 1
        theta, axis = _norm_and_axis(links[:, 0], links[:, 1], links[:, 2])
        out = object.__new__(cls)
        out._fill(
            times,
            coeffs,
            controls[:nseg],
            [theta[m : m + nseg] for m in range(3)],
            [[v[m : m + nseg] for v in axis] for m in range(3)],
        )
        return out

    def _fill(self, times, coeffs, q_prev, theta, axes):
        # Built column by column in transposed form (contiguous rows), then
        # transposed once into the row-per-segment layout that queries gather.
        h = np.diff(times)
        cols = np.empty((31, h.size))
        cols[0] = times[:-1]
        np.divide(1.0, h, out=cols[1])
        for m in range(3):
            half = 0.5 * theta[m]
            for p in range(4):
                np.multiply(half, coeffs[:, m, p], out=cols[2 + 4 * m + p])
            for k in range(3):
                cols[18 + 3 * m + k] = axes[m][k]
        cols[14:18] = q_prev.T
        (ax, ay, az), (bx, by, bz) = axes[0], axes[1]
        cols[27] = ax * bx + ay * by + az * bz
        cols[28] = ay * bz - az * by
        cols[29] = az * bx - ax * bz
        cols[30] = ax * by - ay * bx
        self._table = np.ascontiguousarray(cols.T)
        self._times = times
        self.segments = SegmentLookup(times).segments

    def evaluate(self, t, order, out):
        """Write quaternions (order 0, (N, 4)) or body rates (order 1, (N, 3)) into ``out``."""
        for lo in range(0, t.size, _BLOCK):
            tb = t[lo : lo + _BLOCK]
            g = self._table[self.segments(tb)]
            u = (tb - g[:, 0]) * g[:, 1]
            phi = [
                g[:, 2 + 4 * m]
                + u * (g[:, 3 + 4 * m] + u * (g[:, 4 + 4 * m] + u * g[:, 5 + 4 * m]))
                for m in range(3)
            ]
            if order == 0:
                _rotation(g, phi, out[lo : lo + _BLOCK])
            else:
                dphi = [
                    (g[:, 3 + 4 * m] + u * (2.0 * g[:, 4 + 4 * m] + u * (3.0 * g[:, 5 + 4 * m])))
                    * g[:, 1]
                    for m in range(3)
                ]
                _body_rate(g, phi, dphi, out[lo : lo + _BLOCK])


class SegmentLookup:
    """Segment index of query times on sorted knots, by a uniform grid of bins.

    Parameters
    ----------
    times : ndarray (n,)
        Strictly increasing knots.
    """

    def __init__(self, times):
        self._times = times
        self._setup_bins(times)

    def _setup_bins(self, times):
        # Bins narrower than half the smallest spacing hold at most one interior
        # knot. floor((t - T_0) * scale) is monotonic in t, so comparing bins
        # first and values only within a bin reproduces searchsorted exactly.
        span = times[-1] - times[0]
        nbins = int(np.ceil(2.0 * span / np.min(np.diff(times)))) + 1
        self._bin_scale = None
        if nbins > _MAX_BINS:
            return  # extreme spacing ratios: binary search instead
        scale = nbins / span
        kb = self._bin_of(times[1:-1], scale, nbins)
        counts = np.bincount(kb, minlength=nbins)
        if kb.size and np.max(counts) > 1:
            return
        self._bin_scale, self._nbins = scale, nbins
        self._bin_seg = np.cumsum(counts) - counts  # interior knots in lower bins
        self._bin_knot = np.full(nbins, np.inf)
        self._bin_knot[kb] = times[1:-1]

    def _bin_of(self, t, scale, nbins):
        # Clip as floats first: far extrapolation must not overflow the integer cast.
        x = np.clip((t - self._times[0]) * scale, 0.0, nbins - 1.0)
        return x.astype(np.intp)

    def segments(self, t):
        """Segment index of each query time.

        Equals ``searchsorted(times, t, "right") - 1`` clipped to the end segments.
        """
        if self._bin_scale is None:
            seg = np.searchsorted(self._times, t, side="right") - 1
            return np.clip(seg, 0, self._times.size - 2, out=seg)
        b = self._bin_of(t, self._bin_scale, self._nbins)
        return self._bin_seg[b] + (t >= self._bin_knot[b])


def _norm_and_axis(x, y, z):
    """Norms and unit axes of rotation vectors given by components (any axis if zero)."""
    theta = np.sqrt(x * x + y * y + z * z)
    zero = theta == 0
    safe = np.where(zero, 1.0, theta)
    axis = [x / safe, y / safe, z / safe]
    if zero.any():
        axis = [np.where(zero, e, v) for e, v in zip((1.0, 0.0, 0.0), axis, strict=True)]
    return theta, axis


def _rotation(g, phi, out):
    _rotation_from_sin_cos(g, [(np.sin(p), np.cos(p)) for p in phi], out)


def _rotation_from_sin_cos(g, sin_cos, out):
    """The segment's quaternions from ``sin`` and ``cos`` of its three half-angles."""
    (s1, c1), (s2, c2), (s3, c3) = sin_cos
    n1x, n1y, n1z, n2x, n2y, n2z, n3x, n3y, n3z = (g[:, k] for k in range(18, 27))
    d12, m12x, m12y, m12z = (g[:, k] for k in range(27, 31))
    # e1 e2 with pure axes: w = c1 c2 - s1 s2 n1.n2, v = c2 s1 n1 + c1 s2 n2 + s1 s2 n1 x n2.
    ss, cs, sc = s1 * s2, c1 * s2, s1 * c2
    w = c1 * c2 - ss * d12
    vx = sc * n1x + cs * n2x + ss * m12x
    vy = sc * n1y + cs * n2y + ss * m12y
    vz = sc * n1z + cs * n2z + ss * m12z
    # (v, w) e3: w' = w c3 - s3 v.n3, v' = c3 v + s3 (w n3 + v x n3).
    w, vx, vy, vz = (
        w * c3 - s3 * (vx * n3x + vy * n3y + vz * n3z),
        c3 * vx + s3 * (w * n3x + vy * n3z - vz * n3y),
        c3 * vy + s3 * (w * n3y + vz * n3x - vx * n3z),
        c3 * vz + s3 * (w * n3z + vx * n3y - vy * n3x),
    )
    px, py, pz, pw = g[:, 14], g[:, 15], g[:, 16], g[:, 17]
    out[:, 0] = pw * vx + px * w + py * vz - pz * vy
    out[:, 1] = pw * vy - px * vz + py * w + pz * vx
    out[:, 2] = pw * vz + px * vy - py * vx + pz * w
    out[:, 3] = pw * w - px * vx - py * vy - pz * vz


def _rotate_back(s, c, nx, ny, nz, vx, vy, vz):
    """Rotate v by the inverse of (s n, c), i.e. by angle -2 phi about n."""
    # t = 2 (u x v) with u = -s n; v' = v + c t + u x t.
    k = -2.0 * s
    tx, ty, tz = k * (ny * vz - nz * vy), k * (nz * vx - nx * vz), k * (nx * vy - ny * vx)
    return (
        vx + c * tx - s * (ny * tz - nz * ty),
        vy + c * ty - s * (nz * tx - nx * tz),
        vz + c * tz - s * (nx * ty - ny * tx),
    )


def _body_rate(g, phi, dphi, out):
    # omega = A3^T (A2^T d1 + d2) + d3, d_m = 2 phi_m' n_m, A_m = exp(2 phi_m n_m).
    n1x, n1y, n1z, n2x, n2y, n2z, n3x, n3y, n3z = (g[:, k] for k in range(18, 27))
    d12, m12x, m12y, m12z = (g[:, k] for k in range(27, 31))
    k1, k2, k3 = 2.0 * dphi[0], 2.0 * dphi[1], 2.0 * dphi[2]
    s2, c2 = _sin_cos_any(phi[1])
    s3, c3 = _sin_cos_any(phi[2])
    # A2^T (k1 n1) by Rodrigues (angle -2 phi_2 about n2; n2 . n1 = d12,
    # n2 x n1 = -m12): k1 ((1 - 2 s^2) n1 + 2 s c m12 + 2 s^2 d12 n2), plus d2.
    e = 2.0 * k1 * s2
    p, q = e * c2, e * s2
    a, b = k1 - q, q * d12 + k2
    wx, wy, wz = _rotate_back(
        s3,
        c3,
        n3x,
        n3y,
        n3z,
        a * n1x + p * m12x + b * n2x,
        a * n1y + p * m12y + b * n2y,
        a * n1z + p * m12z + b * n2z,
    )
    out[:, 0] = wx + k3 * n3x
    out[:, 1] = wy + k3 * n3y
    out[:, 2] = wz + k3 * n3z


def _sin_cos_any(y):
    """``sin y``, ``cos y``: :func:`_sin_cos` where ``|y| <= pi / 2`` holds throughout.

    Half-angles beyond pi / 2 occur with links longer than pi (free links) and
    in extrapolation; there numpy's sin and cos are used.
    """
    if y.size and float(np.max(np.abs(y))) <= 0.5 * np.pi:
        return _sin_cos(y)
    return np.sin(y), np.cos(y)


def _sin_cos(y):
    """``sin y`` and ``cos y`` for ``|y| <= pi / 2`` from one tangent of ``y / 2``.

    ``sin y = 2 t / (1 + t^2)``, ``cos y = (1 - t^2) / (1 + t^2)``: within 2 ulp
    of ``np.sin`` and 2.3e-16 of ``np.cos`` there, at about a quarter of the
    cost of ``np.sin`` and ``np.cos``.
    """
    t = np.tan(0.5 * y)
    t2 = t * t
    inv = 1.0 / (1.0 + t2)
    t *= 2.0 * inv
    np.subtract(1.0, t2, out=t2)
    t2 *= inv
    return t, t2


def point_rows(table, segments=None):
    """The segment table (or its ``segments``) as row lists of floats (:func:`evaluate_point`)."""
    return (table._table if segments is None else table._table[segments]).tolist()


def evaluate_point(g, t, order):
    """One query on Python floats: quaternion (order 0), body rate (1) or its derivative (2).

    ``g`` is the segment's table row (:func:`point_rows`); the same formulas
    as :func:`_rotation` and :func:`_body_rate` with ``math`` functions
    (about ten times faster than numpy calls for a single point); order 2
    is :func:`evaluate_point_jet`'s.
    """
    if order == 2:
        return evaluate_point_jet(g, t)[2]
    u = (t - g[0]) * g[1]
    p1 = g[2] + u * (g[3] + u * (g[4] + u * g[5]))
    p2 = g[6] + u * (g[7] + u * (g[8] + u * g[9]))
    p3 = g[10] + u * (g[11] + u * (g[12] + u * g[13]))
    n1x, n1y, n1z, n2x, n2y, n2z, n3x, n3y, n3z, d12, m12x, m12y, m12z = g[18:31]
    s2, c2 = math.sin(p2), math.cos(p2)
    s3, c3 = math.sin(p3), math.cos(p3)
    if order == 0:
        s1, c1 = math.sin(p1), math.cos(p1)
        ss, cs, sc = s1 * s2, c1 * s2, s1 * c2
        w = c1 * c2 - ss * d12
        vx = sc * n1x + cs * n2x + ss * m12x
        vy = sc * n1y + cs * n2y + ss * m12y
        vz = sc * n1z + cs * n2z + ss * m12z
        w, vx, vy, vz = (
            w * c3 - s3 * (vx * n3x + vy * n3y + vz * n3z),
            c3 * vx + s3 * (w * n3x + vy * n3z - vz * n3y),
            c3 * vy + s3 * (w * n3y + vz * n3x - vx * n3z),
            c3 * vz + s3 * (w * n3z + vx * n3y - vy * n3x),
        )
        px, py, pz, pw = g[14:18]
        return [
            pw * vx + px * w + py * vz - pz * vy,
            pw * vy - px * vz + py * w + pz * vx,
            pw * vz + px * vy - py * vx + pz * w,
            pw * w - px * vx - py * vy - pz * vz,
        ]
    inv_h = g[1]
    k1 = 2.0 * (g[3] + u * (2.0 * g[4] + u * (3.0 * g[5]))) * inv_h
    k2 = 2.0 * (g[7] + u * (2.0 * g[8] + u * (3.0 * g[9]))) * inv_h
    k3 = 2.0 * (g[11] + u * (2.0 * g[12] + u * (3.0 * g[13]))) * inv_h
    e = 2.0 * k1 * s2
    p, q = e * c2, e * s2
    a, b = k1 - q, q * d12 + k2
    vx = a * n1x + p * m12x + b * n2x
    vy = a * n1y + p * m12y + b * n2y
    vz = a * n1z + p * m12z + b * n2z
    k = -2.0 * s3
    tx, ty, tz = k * (n3y * vz - n3z * vy), k * (n3z * vx - n3x * vz), k * (n3x * vy - n3y * vx)
    return [
        vx + c3 * tx - s3 * (n3y * tz - n3z * ty) + k3 * n3x,
        vy + c3 * ty - s3 * (n3z * tx - n3x * tz) + k3 * n3y,
        vz + c3 * tz - s3 * (n3x * ty - n3y * tx) + k3 * n3z,
    ]


def _back(s, c, n, v):
    """``v`` rotated by angle ``-2 phi`` about the unit axis ``n`` (``s, c = sin, cos phi``)."""
    nx, ny, nz = n
    vx, vy, vz = v
    k = -2.0 * s
    tx, ty, tz = k * (ny * vz - nz * vy), k * (nz * vx - nx * vz), k * (nx * vy - ny * vx)
    return [
        vx + c * tx - s * (ny * tz - nz * ty),
        vy + c * ty - s * (nz * tx - nx * tz),
        vz + c * tz - s * (nx * ty - ny * tx),
    ]


def evaluate_point_jet(g, t):
    r"""Quaternion, body rate and its derivative at one time, as three lists of floats.

    The recurrence of :func:`quatspline.basis.segment.evaluate` on one point
    of a segment table row ``g`` (:func:`point_rows`): with the factors
    :math:`A_m = \exp(2\varphi_m n_m)`, :math:`d_m = 2\dot\varphi_m n_m`,
    :math:`d'_m = 2\ddot\varphi_m n_m` and :math:`y_k = A_m^T \omega^{(k)}`,

    .. math:: \omega \leftarrow y_0 + d_m, \qquad
              \dot\omega \leftarrow y_1 + y_0 \times d_m + d'_m

    from :math:`\omega = d_1`, :math:`\dot\omega = d'_1`. Body frame
    (:math:`\dot R = R[\omega]_\times`), per unit of ``t`` and per unit squared.
    """
    u = (t - g[0]) * g[1]
    inv_h = g[1]
    q = evaluate_point(g, t, 0)
    axes = (g[18:21], g[21:24], g[24:27])
    w = w1 = None
    for m in range(3):
        c0, c1, c2, c3 = g[2 + 4 * m : 6 + 4 * m]
        n = axes[m]
        k = 2.0 * (c1 + u * (2.0 * c2 + u * (3.0 * c3))) * inv_h
        j = 2.0 * (2.0 * c2 + 6.0 * c3 * u) * inv_h * inv_h
        d = [k * n[0], k * n[1], k * n[2]]
        if m == 0:
            w, w1 = d, [j * n[0], j * n[1], j * n[2]]
            continue
        p = c0 + u * (c1 + u * (c2 + u * c3))
        s, c = math.sin(p), math.cos(p)
        y0, y1 = _back(s, c, n, w), _back(s, c, n, w1)
        w1 = [
            y1[0] + y0[1] * d[2] - y0[2] * d[1] + j * n[0],
            y1[1] + y0[2] * d[0] - y0[0] * d[2] + j * n[1],
            y1[2] + y0[0] * d[1] - y0[1] * d[0] + j * n[2],
        ]
        w = [y0[0] + d[0], y0[1] + d[1], y0[2] + d[2]]
    return q, w, w1
