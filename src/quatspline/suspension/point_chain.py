r"""The exact kinematics at one travel, fast: the closed-form chains on Python floats.

:class:`PointKinematics` answers one travel (mm) of an un-steered corner
(rack 0) with the wheel centre, the upright orientation and their first and
second travel derivatives, for a dynamics integrator that asks ~10^5 times
per run. It is the same mathematics as the vectorised chains
(:class:`~.closed_form.ClosedFormChain`, :class:`~.macpherson.MacPhersonChain`,
which stay the reference and are checked against this module in the tests),
written out for one point in float64 with ``math`` functions:

1. travel -> lower-arm angle: the cubic Hermite start of
   :class:`~.travel_map.TravelMap` on a table of 4097 angles over the range
   (``s`` and ``ds/dtheta`` from the reference chain; error ~1e-14 rad away
   from the ends), then the chain's jet at that angle ``theta_1`` (order 2
   in theta);
2. theta -> travel derivatives (rack fixed): ``theta_s = 1 / s_theta``,
   ``theta_ss = -s_thetatheta theta_s^3``; ``c' = c_theta theta_s``,
   ``c'' = c_thetatheta theta_s^2 + c_theta theta_ss``, and likewise the
   space-frame rate ``w = w_theta theta_s`` and its derivative
   ``a = a_theta theta_s^2 + w_theta theta_ss``; body frame ``R^T w``,
   ``R^T a`` (``d(R^T w)/ds = R^T (a - w x w) = R^T a``);
3. the jet at ``s_1 = s(theta_1)`` is carried to the asked travel ``s`` by a
   first-order Taylor step, ``|s - s_1| ~ 1e-10 mm`` (a Newton step in
   travel): values and first derivatives exact to ``O((s - s_1)^2)``, second
   derivatives to ``O(s - s_1)``, both at float64 rounding of the
   quantities. Where the start is worse (``|s - s_1| > 1e-9 mm``, near the
   ends of the range) Newton steps with fresh jets run instead.

The chain in float64 loses ~10 ulp against the extended-precision reference
(trilateration at ~1 m coordinates): agreement ~1e-13 relative, tested.
Units: mm, rad; rates per mm (body frame ``dR/ds = R [w]x``), quaternions
scalar-last.
"""

from __future__ import annotations

import bisect
import math
from collections import namedtuple

import numpy as np

from quatspline.suspension.travel_map import hermite_inverse

__all__ = ["PointJet", "PointKinematics"]

#: One travel's kinematics: ``travel`` (mm), ``wheel_centre`` (mm),
#: ``velocity`` (d wheel centre / ds), ``acceleration`` (1/mm), ``quaternion``
#: (x, y, z, w), ``omega`` (body, rad/mm), ``alpha`` (d omega / ds, rad/mm^2);
#: vectors as tuples of floats.
PointJet = namedtuple(
    "PointJet", "travel wheel_centre velocity acceleration quaternion omega alpha"
)

_TAYLOR_LIMIT = 1e-9  # mm: beyond this a Newton step with a fresh jet
_GRID = 4097  # points of the travel table for the start (the error falls as h^4)


def _v(a) -> tuple:
    return tuple(float(x) for x in np.asarray(a, dtype=float))


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _mul(k, a):
    return (k * a[0], k * a[1], k * a[2])


def _lin(ka, a, kb, b):
    return (ka * a[0] + kb * b[0], ka * a[1] + kb * b[1], ka * a[2] + kb * b[2])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _unit(a):
    return _mul(1.0 / math.sqrt(_dot(a, a)), a)


def _trilaterate(p1, p2, p3, r1, r2, r3, sign):
    d12 = _sub(p2, p1)
    d = math.sqrt(_dot(d12, d12))
    ex = _mul(1.0 / d, d12)
    d13 = _sub(p3, p1)
    i = _dot(ex, d13)
    t = _lin(1.0, d13, -i, ex)
    j = math.sqrt(_dot(t, t))
    ey = _mul(1.0 / j, t)
    ez = _cross(ex, ey)
    x = (r1 * r1 - r2 * r2 + d * d) / (2.0 * d)
    y = (r1 * r1 - r3 * r3 + i * i + j * j - 2.0 * i * x) / (2.0 * j)
    z = sign * math.sqrt(max(r1 * r1 - x * x - y * y, 0.0))
    return tuple(p1[k] + x * ex[k] + y * ey[k] + z * ez[k] for k in range(3))


def _sphere_rates(p, centres, d_c, dd_c, e1=(0.0, 0.0, 0.0), e2=(0.0, 0.0, 0.0)):
    """``J p' = b1``, ``J p'' = b2`` of :func:`._vec.sphere_point_rates` by Cramer's rule."""
    r0, r1, r2 = (_sub(p, c) for c in centres)
    adj = (_cross(r1, r2), _cross(r2, r0), _cross(r0, r1))
    inv = 1.0 / _dot(r0, adj[0])
    rows = (r0, r1, r2)

    def solve(b):
        return tuple(
            inv * (b[0] * adj[0][k] + b[1] * adj[1][k] + b[2] * adj[2][k]) for k in range(3)
        )

    dp = solve([_dot(rows[k], d_c[k]) + e1[k] for k in range(3)])
    b2 = []
    for k in range(3):
        dd = _sub(dp, d_c[k])
        b2.append(_dot(rows[k], dd_c[k]) - _dot(dd, dd) + e2[k])
    return dp, solve(b2)


def _frame(a, b):
    """Columns ``e1 = a/|a|``, ``e2 = e3 x e1``, ``e3 = a x b / |a x b|``."""
    e1 = _unit(a)
    e3 = _unit(_cross(a, b))
    return (e1, _cross(e3, e1), e3)


def _rigid(a, b, da, db, dda, ddb):
    """Angular velocity and acceleration from two body-fixed vectors (:func:`._vec.rigid_rates`).

    ``w = (1/2) sum_k r_k x x_k / |c|^2`` with ``x = (a', b', c')`` and the
    rows ``r = (b x c, c x a, c)`` of ``|c|^2 A^-1``, ``c = a x b``; the
    acceleration likewise from ``(a'', b'', c'')``.
    """
    c = _cross(a, b)
    rows = (_cross(b, c), _cross(c, a), c)
    half = 0.5 / _dot(c, c)
    dc = _add(_cross(da, b), _cross(a, db))
    ddc = _add(_add(_cross(dda, b), _mul(2.0, _cross(da, db))), _cross(a, ddb))

    def vee(cols):
        out = (0.0, 0.0, 0.0)
        for r, x in zip(rows, cols, strict=True):
            out = _add(out, _cross(r, x))
        return _mul(half, out)

    return vee((da, db, dc)), vee((dda, ddb, ddc))


def _apply(cols, rows, v):
    """``F G^T v`` for frames given by columns ``cols`` (F) and ``rows`` (G)."""
    k0, k1, k2 = _dot(rows[0], v), _dot(rows[1], v), _dot(rows[2], v)
    return tuple(cols[0][i] * k0 + cols[1][i] * k1 + cols[2][i] * k2 for i in range(3))


def _matrix(cols, rows):
    return [[sum(cols[k][i] * rows[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def _quat(m):
    """Scalar-last unit quaternion of a rotation matrix (Shepperd), ``w >= 0``."""
    tr = m[0][0] + m[1][1] + m[2][2]
    d = (m[0][0], m[1][1], m[2][2], tr)
    k = d.index(max(d))
    if k == 3:
        q = [m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1], 1.0 + tr]
    else:
        i, j, h = k, (k + 1) % 3, (k + 2) % 3
        q = [0.0] * 4
        q[i] = 1.0 - tr + 2.0 * m[i][i]
        q[j] = m[j][i] + m[i][j]
        q[h] = m[h][i] + m[i][h]
        q[3] = m[h][j] - m[j][h]
    n = math.sqrt(sum(x * x for x in q))
    if q[3] < 0.0:
        n = -n
    return tuple(x / n for x in q)


class PointKinematics:
    """Exact one-travel kinematics of a :class:`~.kinematics.SuspensionCorner` (rack 0).

    Parameters
    ----------
    model : DoubleWishbone or MacPhersonStrut
        The exact model; its chain's constants and travel table are copied
        to float64.

    Examples
    --------
    >>> from quatspline.suspension import load_model
    >>> fast = PointKinematics(load_model("configs/suspension/hmmwv_front.yaml"))
    >>> jet = fast(25.0)
    >>> round(jet.travel, 9), round(jet.velocity[2], 12)
    (25.0, 1.0)
    """

    def __init__(self, model):
        self.model = model
        ch, tm = model._chain, model._map
        self._strut = model.MECHANISM == "macpherson"
        self.travel_limits = tuple(float(x) for x in model.travel_limits())
        self._u, self._rp, self._q, self._l0 = (_v(x) for x in (ch.u, ch.r_perp, ch.q, ch.l0))
        self._tri, self._w0, self._z0 = _v(ch.tri), _v(ch.w0), float(ch.wheel0[2])
        if self._strut:
            self._top, self._d0, self._f0 = _v(ch.top), _v(ch.d0), _v(ch.f0)
            self._h2, self._p, self._g = float(ch.h2), _v(ch.p), _v(ch.g)
            self._gd, self._r_lt, self._r_t = float(ch.gd), float(ch.r_lt), float(ch.r_t)
            self._sign_t = ch.sign_t
        else:
            self._uca = tuple(_v(x) for x in ch.uca)
            self._r_u = tuple(float(x) for x in ch.r_u)
            self._r_tt = tuple(float(x) for x in ch.r_t)
            self._sign_u, self._sign_t = ch.sign_u, ch.sign_t
            f0 = np.asarray(ch.frame0, dtype=float)
            self._f0rows = (_v(f0[:, 0]), _v(f0[:, 1]), _v(f0[:, 2]))
        self._dir = float(tm.direction)
        grid = np.linspace(*tm.theta_limits, _GRID, dtype=tm.theta_limits[0].dtype)
        on_grid = ch.evaluate(grid, order=1)
        self._grid = [float(x) for x in grid]
        self._gg = [float(x) for x in self._dir * on_grid.travel]
        self._dg = [float(x) for x in self._dir * on_grid.d_travel]

    # ---------------------------------------------------------------- travel -> angle
    def theta_start(self, travel: float) -> float:
        """Lower-arm angle (rad) at ``travel`` (mm): the cubic Hermite start on the table."""
        gg, grid, dg = self._gg, self._grid, self._dg
        target = min(max(self._dir * travel, gg[0]), gg[-1])
        k = min(max(bisect.bisect_left(gg, target), 1), len(grid) - 1)
        a, b = grid[k - 1], grid[k]
        h = gg[k] - gg[k - 1]
        u = (target - gg[k - 1]) / h
        th = hermite_inverse(u, h, a, b, dg[k - 1], dg[k])
        return th if (math.isfinite(th) and a <= th <= b) else a + u * (b - a)

    def __call__(self, travel: float) -> PointJet:
        """The :data:`PointJet` at ``travel`` (mm, inside :attr:`travel_limits`)."""
        lo, hi = self.travel_limits
        if not lo <= travel <= hi:
            raise ValueError(
                f"travel {travel!r} mm is outside the reachable range [{lo:.6f}, {hi:.6f}] mm"
            )
        th = self.theta_start(travel)
        for _ in range(8):
            jet, s_th = self._travel_jet(th)
            ds = travel - jet.travel
            if abs(ds) <= _TAYLOR_LIMIT:
                return _shift(jet, ds)
            th += ds / s_th
        raise ValueError(f"travel {travel!r} mm: the angle solve did not converge")

    # ---------------------------------------------------------------- the chains
    def theta_jet(self, theta: float) -> tuple:
        """The chain at lower-arm angle ``theta`` (rad), derivatives per rad.

        Returns ``(travel, s_theta, s_thetatheta, c, c_theta, c_thetatheta,
        matrix, w_theta, a_theta)`` with the space-frame rate and its
        derivative, matrix as rows.
        """
        return self._strut_jet(theta) if self._strut else self._wishbone_jet(theta)

    def _circle(self, th):
        s, c1, cth = math.sin(th), -2.0 * math.sin(0.5 * th) ** 2, math.cos(th)
        rp, q = self._rp, self._q
        lbj = tuple(self._l0[k] + c1 * rp[k] + s * q[k] for k in range(3))
        dl = _lin(-s, rp, cth, q)
        ddl = _lin(-cth, rp, -s, q)
        return lbj, dl, ddl

    def _finish(self, lbj, dl, ddl, cols, rows, w, al):
        lw = _apply(cols, rows, self._w0)
        wc = _add(lbj, lw)
        dwc = _add(dl, _cross(w, lw))
        ddwc = _add(_add(ddl, _cross(al, lw)), _cross(w, _cross(w, lw)))
        mat = _matrix(cols, rows)
        return (wc[2] - self._z0, dwc[2], ddwc[2], wc, dwc, ddwc, mat, w, al)

    def _wishbone_jet(self, th):
        lbj, dl, ddl = self._circle(th)
        zero = (0.0, 0.0, 0.0)
        (f, r), (rl, ru, rt) = self._uca, self._r_u
        ubj = _trilaterate(f, r, lbj, rl, ru, rt, self._sign_u)
        tro = _trilaterate(lbj, ubj, self._tri, *self._r_tt, self._sign_t)
        du, ddu = _sphere_rates(ubj, (f, r, lbj), (zero, zero, dl), (zero, zero, ddl))
        dt, ddt = _sphere_rates(tro, (lbj, ubj, self._tri), (dl, du, zero), (ddl, ddu, zero))
        a, b = _sub(ubj, lbj), _sub(tro, lbj)
        w, al = _rigid(a, b, _sub(du, dl), _sub(dt, dl), _sub(ddu, ddl), _sub(ddt, ddl))
        return self._finish(lbj, dl, ddl, _frame(a, b), self._f0rows, w, al)

    def _strut_jet(self, th):
        lbj, dl, ddl = self._circle(th)
        zero = (0.0, 0.0, 0.0)
        e = _sub(self._top, lbj)
        t = math.sqrt(max(_dot(e, e) - self._h2, 0.0))
        r_tc = math.sqrt(_dot(self._g, self._g) - 2.0 * t * self._gd + t * t)
        tro = _trilaterate(lbj, self._top, self._tri, self._r_lt, r_tc, self._r_t, self._sign_t)
        b = _sub(tro, lbj)
        body = _frame(_lin(1.0, self._f0, t, self._d0), self._p)
        cols = _frame(e, b)
        dt_ = -_dot(e, dl) / t
        ddt_ = (_dot(dl, dl) - _dot(e, ddl) - dt_ * dt_) / t
        k = t - self._gd
        dtro, ddtro = _sphere_rates(
            tro,
            (lbj, self._top, self._tri),
            (dl, zero, zero),
            (ddl, zero, zero),
            (0.0, dt_ * k, 0.0),
            (0.0, ddt_ * k + dt_ * dt_, 0.0),
        )
        ds = _apply(cols, body, self._d0)
        da = _lin(-1.0, dl, -dt_, ds)
        db = _sub(dtro, dl)
        w, _ = _rigid(e, b, da, db, zero, zero)
        dda = _sub(_lin(-1.0, ddl, -2.0 * dt_, _cross(w, ds)), _mul(ddt_, ds))
        _, al = _rigid(e, b, da, db, dda, _sub(ddtro, ddl))
        return self._finish(lbj, dl, ddl, cols, body, w, al)

    def _travel_jet(self, th):
        s, s1, s2, c, c1, c2, mat, w, al = self.theta_jet(th)
        ts = 1.0 / s1
        tss = -s2 * ts**3
        vel = _mul(ts, c1)
        acc = _lin(ts * ts, c2, tss, c1)
        w_s = _mul(ts, w)
        a_s = _lin(ts * ts, al, tss, w)

        def body(v):
            return tuple(mat[0][i] * v[0] + mat[1][i] * v[1] + mat[2][i] * v[2] for i in range(3))

        return PointJet(s, c, vel, acc, _quat(mat), body(w_s), body(a_s)), s1


def _shift(jet: PointJet, ds: float) -> PointJet:
    """The jet carried by ``ds`` (mm) to first order (values and first derivatives)."""
    if ds == 0.0:
        return jet
    x, y, z, w = jet.quaternion
    hx, hy, hz = (0.5 * ds * v for v in jet.omega)  # q exp(ds w / 2), body frame
    q = (
        x + w * hx + y * hz - z * hy,
        y + w * hy + z * hx - x * hz,
        z + w * hz + x * hy - y * hx,
        w - x * hx - y * hy - z * hz,
    )
    n = math.sqrt(sum(v * v for v in q))
    return PointJet(
        jet.travel + ds,
        _lin(1.0, jet.wheel_centre, ds, jet.velocity),
        _lin(1.0, jet.velocity, ds, jet.acceleration),
        jet.acceleration,
        tuple(v / n for v in q),
        _lin(1.0, jet.omega, ds, jet.alpha),
        jet.alpha,
    )
