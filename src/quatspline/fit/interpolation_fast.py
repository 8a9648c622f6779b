r"""Column-wise kernels for the Newton solve of the interpolation conditions.

The same residuals and Jacobian blocks as the reference implementation in
:mod:`quatspline.fit` (:func:`~quatspline.fit.interpolation.interpolation_residual`
and ``_interpolation_blocks``, built from :mod:`quatspline.rotations.quaternion` and
:mod:`quatspline.rotations.so3_functions`, and checked against this module in the tests),
arranged for speed:

* quaternions and vectors as separate 1-D arrays per component (no
  ``np.stack`` on ``(n, 4)`` arrays), Hamilton products expanded with in-place
  sums, scratch arrays reused over the steps of a solve;
* one pass (:class:`State`) computes the links
  :math:`\Omega_c = \log(q_{c-1}^{-1} q_c)`, the half-angle terms of
  :math:`\exp(a_i \Omega_i)` and :math:`\exp(b_i \Omega_{i+1})` and the
  residuals :math:`r_i`; the Jacobian at the same control points reuses all of
  it, so a Newton step evaluates trigonometric functions only in the residual
  (two tangents: :func:`quatspline.basis.segment_table._sin_cos`);
* the unit-scale functions of a link come from its quaternion without more
  trigonometry: for :math:`D = (v, w)`, :math:`w \ge 0`, and
  :math:`\Omega = f v`, :math:`\sin\theta/\theta = 2w/f`,
  :math:`(1 - \cos\theta)/\theta^2 = 2/f^2` and the :math:`K^2` coefficient of
  :math:`J_r^{-1}` is :math:`(2 - w f)/(2\theta^2)`;
* the middle block of each row from the other two: moving every control point
  by the same right perturbation ``x`` moves ``r_i`` by ``J_r^-1(r_i) x``, so
  the three blocks of a row add up to ``J_r^-1(r_i)``;
* optionally without that common left factor ``J_r^-1(r_i)`` of a row, which
  does not change the Newton step (:meth:`State.blocks`).

Quaternions are scalar-last ``(x, y, z, w)``; rotation vectors in rad; the
perturbation of a control point is on the right, ``q_c <- q_c exp(x_c)``.
Real arrays only (the complex-step end rows use the reference kernels).
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import as_strided

from quatspline.basis.segment_table import _sin_cos

__all__ = ["Interpolation", "State", "link_vectors", "relative_angles", "step_controls"]

# Same series thresholds as quatspline.rotations.quaternion and quatspline.rotations.so3_functions.
_SMALL = 1e-6


def _mul(ax, ay, az, aw, bx, by, bz, bw):
    """Hamilton product of scalar-last quaternions given by components, as rows (4, n)."""
    out = np.empty((4, np.broadcast(ax, bx).size))
    tmp = np.empty(out.shape[1])
    mul = np.multiply
    x, y, z, w = out
    # Few temporaries (in-place sums): noticeably faster on arrays of 10^4.
    mul(aw, bx, out=x)
    x += mul(ax, bw, out=tmp)
    x += mul(ay, bz, out=tmp)
    x -= mul(az, by, out=tmp)
    mul(aw, by, out=y)
    y -= mul(ax, bz, out=tmp)
    y += mul(ay, bw, out=tmp)
    y += mul(az, bx, out=tmp)
    mul(aw, bz, out=z)
    z += mul(ax, by, out=tmp)
    z -= mul(ay, bx, out=tmp)
    z += mul(az, bw, out=tmp)
    mul(aw, bw, out=w)
    w -= mul(ax, bx, out=tmp)
    w -= mul(ay, by, out=tmp)
    w -= mul(az, bz, out=tmp)
    return out


def _series_points(small):
    """Points on a series branch: None, all of them (a slice, no copies) or an index array."""
    if not small.any():
        return None
    return slice(None) if small.all() else np.flatnonzero(small)


def _log(x, y, z, w):
    """Shortest-arc log of quaternions by components.

    Returns the rotation vector ``(vx, vy, vz)``, its squared norm ``t2``,
    ``f = theta / |v|`` (> 0) and ``|w|``; ``q`` and ``-q`` give the same.
    """
    s2 = x * x + y * y + z * z
    aw = np.abs(w)
    s = np.sqrt(s2)
    f = 2.0 * np.arctan2(s, aw) / s
    small = s2 < _SMALL * (aw * aw)
    i = _series_points(small)
    if i is not None:
        y2 = s2[i] / (aw[i] * aw[i])
        f[i] = (2.0 / aw[i]) * (1.0 - y2 / 3.0 + y2 * y2 / 5.0 - y2 * y2 * y2 / 7.0)
    fs = np.where(w < 0.0, -f, f)
    vx, vy, vz = x * fs, y * fs, z * fs
    return vx, vy, vz, vx * vx + vy * vy + vz * vz, f, aw


def _half_angle(theta, s):
    """``sin(s theta / 2)``, ``cos(s theta / 2)`` and ``k = sin(s theta / 2) / theta``.

    ``exp(s L) = (k L, cos(s theta / 2))`` for ``|L| = theta``; also returns
    ``x = s theta`` and the mask of points on the series branch.
    """
    x = s * theta
    hs, hc = _sin_cos(0.5 * x)
    k = hs / theta
    x2 = x * x
    small = x2 < _SMALL
    i = _series_points(small)
    if i is not None:
        y2 = x2[i]
        si = s[i] if np.ndim(s) else s
        hc[i] = 1.0 - y2 / 8.0 + y2 * y2 / 384.0
        k[i] = si * (0.5 - y2 / 48.0 + y2 * y2 / 3840.0)
        hs[i] = k[i] * theta[i]
    return hs, hc, k, x, small


def _jr_inv_c2(t2, f, aw):
    """``K^2`` coefficient of ``J_r^{-1}(L)``, ``1/theta^2 - (1 + cos)/(2 theta sin)``."""
    c = (2.0 - aw * f) / (2.0 * t2)
    small = t2 < _SMALL
    i = _series_points(small)
    if i is not None:
        t = t2[i]
        c[i] = 1 / 12 + t / 720.0 + t * t / 30240.0
    return c


def link_vectors(controls):
    """Links ``Omega_c = log(q_{c-1}^-1 q_c)`` (n + 1, 3) of controls (n + 2, 4), in rad."""
    qx, qy, qz, qw = (controls[:, k] for k in range(4))
    d = _mul(-qx[:-1], -qy[:-1], -qz[:-1], qw[:-1], qx[1:], qy[1:], qz[1:], qw[1:])
    out = np.empty((qx.size - 1, 3))
    with np.errstate(invalid="ignore", divide="ignore"):
        out[:, 0], out[:, 1], out[:, 2] = _log(*d)[:3]
    return out


def relative_angles(p, q):
    """Angles (rad) of ``p_k^-1 q_k`` for unit quaternions ``p``, ``q`` (N, 4).

    ``2 atan2(|v|, |w|)`` of the relative quaternion ``(v, w)``, as
    :func:`quatspline.metrics.rotation_angle`.
    """
    d = _mul(-p[:, 0], -p[:, 1], -p[:, 2], p[:, 3], q[:, 0], q[:, 1], q[:, 2], q[:, 3])
    return 2.0 * np.arctan2(np.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), np.abs(d[3]))


def step_controls(qc, dx, step):
    """Columns (4, m) of ``q_c exp(step * x_c)`` for controls ``qc`` (4, m), steps ``dx`` (m, 3)."""
    ex, ey, ez = dx[:, 0], dx[:, 1], dx[:, 2]
    theta = np.sqrt(ex * ex + ey * ey + ez * ez)
    with np.errstate(invalid="ignore", divide="ignore"):
        _, c, k, _, _ = _half_angle(theta, step)
    return _mul(qc[0], qc[1], qc[2], qc[3], k * ex, k * ey, k * ez, c)


class State:
    """Links, half-angle terms and residuals of the interpolation rows at given controls.

    Attributes
    ----------
    qc : ndarray (4, n + 2)
        Control quaternions ``q_{-1} .. q_n`` by component (scalar-last).
    links : tuple of ndarray (n + 1,)
        Components of ``Omega_c = log(q_{c-1}^{-1} q_c)``, c = 0..n (rad).
    link_t2 : ndarray (n + 1,)
        ``|Omega_c|^2`` (rad^2).
    residual : tuple of ndarray (n,)
        Components of ``r_i`` (rad).
    """

    def __init__(self, qc, conj_data, a, b, workspace=None):
        self.qc = qc
        self._workspace = {} if workspace is None else workspace
        qx, qy, qz, qw = qc
        # D_c = conj(q_{c-1}) q_c.
        px, py, pz, pw = -qx[:-1], -qy[:-1], -qz[:-1], qw[:-1]
        d = _mul(px, py, pz, pw, qx[1:], qy[1:], qz[1:], qw[1:])
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            lx, ly, lz, t2, f, aw = _log(*d)
            self.links, self.link_t2 = (lx, ly, lz), t2
            self._link_f, self._link_aw = f, aw
            theta = np.sqrt(t2)
            self._ha = _half_angle(theta[:-1], a)  # exp(a_i Omega_i)
            self._hb = _half_angle(theta[1:], b)  # exp(b_i Omega_{i+1})
            theta1, theta2 = theta[:-1], theta[1:]
            self._theta = (theta1, theta2)
            ka, ca = self._ha[2], self._ha[1]
            kb, cb = self._hb[2], self._hb[1]
            p = _mul(
                qx[:-2], qy[:-2], qz[:-2], qw[:-2], ka * lx[:-1], ka * ly[:-1], ka * lz[:-1], ca
            )
            p = _mul(*p, kb * lx[1:], kb * ly[1:], kb * lz[1:], cb)
            rq = _mul(*conj_data, *p)
            rx, ry, rz, rt2, rf, raw = _log(*rq)
        self.residual = (rx, ry, rz)
        self._res = (rt2, rf, raw)
        self._a, self._b = a, b

    def workspace(self, name, shape, zeros=False):
        """Scratch array ``name`` of ``shape``, shared by the states of one solve.

        Reused from step to step (no fresh pages). Its content is what the last
        user left, or zeros (``zeros=True``) or undefined when first made.
        """
        buf = self._workspace.get(name)
        if buf is None or buf.shape != shape:
            buf = self._workspace[name] = np.zeros(shape) if zeros else np.empty(shape)
        return buf

    def links_ok(self, max_angle):
        """Whether all links are finite and shorter than ``max_angle`` (rad)."""
        t2 = self.link_t2
        return bool(np.all(np.isfinite(self.links[0] + self.links[1] + self.links[2]))) and bool(
            np.max(t2) < max_angle**2
        )

    def residual_flat(self, out):
        """Write ``r_0, ..., r_{n-1}`` interleaved (3 n,) into ``out``."""
        for k in range(3):
            out[k::3] = self.residual[k]

    def write_blocks(self, ab, band, left_jr_inv=True):
        """Write the Jacobian blocks of the interpolation rows into band storage.

        Block row ``i + 1`` (condition ``r_i``), block column ``i + j``
        (control ``q_{i-1+j}``), ``j = 0, 1, 2``: entry ``(k, c)`` goes to
        ``ab[2 * band + 3 * (1 - j) + k - c, 3 * (i + j) + c]`` (LAPACK
        ``gbsv`` layout; ``ab`` may be C- or Fortran-ordered). The blocks are
        those documented in ``quatspline.fit.interpolation.interpolation_blocks``;
        ``left_jr_inv`` as in :meth:`blocks`. Returns the blocks (:meth:`blocks`).
        """
        n = self._a.size
        if ab.shape[0] < 3 * band + 1 or band < 5 or ab.shape[1] != 3 * (n + 2):
            raise ValueError(f"band storage of shape {ab.shape} cannot hold bandwidth {band}")
        blocks = self.blocks(out=self.workspace("blocks", (3, 3, 3, n)), left_jr_inv=left_jr_inv)
        s0, s1 = ab.strides
        for j in range(3):
            # [k, c, i] -> ab[2 band + 3 (1 - j) + k - c, 3 (i + j) + c]; inside ab since
            # 2 band + 3 (1 - j) - 2 >= 0 (band >= 5) and 3 (n - 1 + j) + 2 < 3 (n + 2).
            corner = ab[2 * band + 3 * (1 - j) :, 3 * j :]
            as_strided(corner, shape=(3, 3, n), strides=(s0, s1 - s0, 3 * s1))[...] = blocks[j]
        return blocks

    def blocks(self, out=None, left_jr_inv=True):
        """Jacobian blocks ``[j][k, c, i] = d r_i[k] / d x_{i-1+j}[c]`` (rad per rad).

        Returns an array (3, 3, 3, n), written into ``out`` if given. With
        ``left_jr_inv=False`` the common left factor ``J_r^-1(r_i)`` of block
        row ``i`` is left out: the rows are then ``J_r(r_i)`` times the
        Jacobian's, and since ``J_r(r) r = r`` (``[r]x r = 0``) the Newton
        equations ``J_r^-1(r_i) X_i dx = -r_i`` and ``X_i dx = -r_i`` have the
        same solution ``dx``.
        """
        a, b = self._a, self._b
        n = a.size
        lx, ly, lz = self.links
        t2 = self.link_t2
        f, aw = self._link_f, self._link_aw
        if out is None:
            out = np.empty((3, 3, 3, n))
        with np.errstate(invalid="ignore", divide="ignore"):
            lo, hi = slice(None, -1), slice(1, None)
            # Unit-scale functions of the links: A_1, B_1 and the J_r^-1 coefficient.
            a1 = 2.0 * aw[lo] / f[lo]
            b1 = 2.0 / (f[lo] * f[lo])
            cj = _jr_inv_c2(t2, f, aw)
            link = (lx, ly, lz, t2, lx * lx, ly * ly, lz * lz, lx * ly, lx * lz, ly * lz)
            l1 = tuple(v[lo] for v in link)
            l2 = tuple(v[hi] for v in link)
            t1, t2_ = l1[3], l2[3]
            # Scaled functions: A_s = 2 k cos, B_s = 2 k^2, C_s = (x - sin x) / theta^3.
            aa, ba, ca_ = _scaled(self._ha, self._theta[0], t1, a)
            ab_, bb, cb = _scaled(self._hb, self._theta[1], t2_, b)
            # g1 = a J_r(a L1) J_r^-1(L1) = (a, -B_a, C_a) (1, 1/2, cj1).
            g1 = _times_jr_inv(t1, a, -ba, ca_, cj[lo])
            g2 = _times_jr_inv(t2_, b, -bb, cb, cj[hi])
            # p1 = R(A)^T - G1 R(D_i)^T with R(D)^T = (1, -A_1, B_1).
            w = _times_rot_t(t1, *g1, a1, b1)
            p1 = (1.0 - w[0], -aa - w[1], ba - w[2])
        m = self.workspace("dense", (2, 3, 3, n))
        x = self.workspace("product", (3, 3, 3, n)) if left_jr_inv else out
        rb_t = _dense(l2, 1.0, -ab_, bb, out=m[0])
        _matmul(rb_t, _dense(l1, *p1, out=m[1]), out=x[0])  # R(B)^T (R(A)^T - G1 R(D_i)^T)
        _dense(l2, *g2, out=x[2])  # G2
        # The middle block from the row sum (moving all controls by the same
        # right perturbation moves r_i by J_r^-1(r_i) x): X0 + X1 + X2 = I.
        np.negative(x[0], out=x[1])
        x[1] -= x[2]
        for k in range(3):
            x[1, k, k] += 1.0
        if left_jr_inv:  # J_r^-1(r_i) multiplies all three blocks
            rx, ry, rz = self.residual
            rt2, rf, raw = self._res
            lr = (rx, ry, rz, rt2, rx * rx, ry * ry, rz * rz, rx * ry, rx * rz, ry * rz)
            with np.errstate(invalid="ignore", divide="ignore"):
                jr = _dense(lr, 1.0, 0.5, _jr_inv_c2(rt2, rf, raw), out=m[0])
            for j in range(3):
                _matmul(jr, x[j], out=out[j])
        return out


def _scaled(half, theta, t2, s):
    """``(A_s, B_s, C_s)`` of :mod:`quatspline.rotations.so3_functions` from half-angle terms."""
    hs, hc, k, x, small = half
    a = 2.0 * k * hc
    b = 2.0 * k * k
    c = (x - 2.0 * hs * hc) / (theta * t2)
    i = _series_points(small)
    if i is not None:
        y2 = x[i] * x[i]
        si = s[i]
        c[i] = si**3 * (1 / 6 - y2 / 120.0 + y2 * y2 / 5040.0)
    return a, b, c


def _times_jr_inv(t2, x0, x1, x2, cj):
    """``(x0, x1, x2) (1, 1/2, cj)`` in the algebra ``K^3 = -theta^2 K``."""
    return (
        x0,
        0.5 * x0 + x1 - t2 * (x1 * cj + 0.5 * x2),
        x0 * cj + 0.5 * x1 + x2 - t2 * x2 * cj,
    )


def _times_rot_t(t2, x0, x1, x2, a1, b1):
    """``(x0, x1, x2) (1, -A_1, B_1)`` in the algebra ``K^3 = -theta^2 K``."""
    return (
        x0,
        x1 - x0 * a1 - t2 * (x1 * b1 - x2 * a1),
        x0 * b1 - x1 * a1 + x2 - t2 * x2 * b1,
    )


def _dense(lk, c0, c1, c2, out=None):
    """Matrices (3, 3, n) of ``c0 I + c1 K + c2 K^2`` with ``K^2 = L L^T - theta^2 I``.

    ``lk`` holds ``x, y, z, theta^2, xx, yy, zz, xy, xz, yz`` of the link ``L``;
    ``K = [L]x`` has ``K[0, 1] = -z``, ``K[0, 2] = y``, ``K[1, 2] = -x``.
    """
    x, y, z, t2, xx, yy, zz, xy, xz, yz = lk
    m = np.empty((3, 3, t2.size)) if out is None else out
    d = c0 - c2 * t2
    for k, sq in enumerate((xx, yy, zz)):
        np.multiply(c2, sq, out=m[k, k])
        m[k, k] += d
    for i, j, prod, upper in ((0, 1, xy, -z), (0, 2, xz, y), (1, 2, yz, -x)):
        sym, skew = c2 * prod, c1 * upper
        np.add(sym, skew, out=m[i, j])
        np.subtract(sym, skew, out=m[j, i])
    return m


def _matmul(p, q, out):
    """Products of batches of 3x3 matrices stored as (3, 3, n)."""
    return np.einsum("ikn,kjn->ijn", p, q, out=out)


class Interpolation:
    """Fast residuals and Jacobians of the interpolation conditions for fixed data.

    Parameters
    ----------
    data : ndarray (n, 4)
        Data quaternions ``Q_i`` (scalar-last, unit).
    a, b : ndarray (n,)
        Interpolation weights ``a_i = B~_i(T_i)``, ``b_i = B~_{i+1}(T_i)``.
    """

    def __init__(self, data, a, b):
        d = np.ascontiguousarray(np.asarray(data, dtype=float).T)
        self._conj_data = (-d[0], -d[1], -d[2], d[3])
        self.a, self.b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        self._workspace = {}

    def state(self, qc):
        """:class:`State` at control quaternions given by component, ``qc`` (4, n + 2)."""
        qc = np.ascontiguousarray(qc, dtype=float)
        return State(qc, self._conj_data, self.a, self.b, self._workspace)
