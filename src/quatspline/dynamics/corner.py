r"""The corner's equation of motion: one coordinate, the wheel travel.

Coordinate and units: the travel ``s`` in mm at the kinematics' interface;
inside the equation ``x = s / 1000`` in m, velocities in m/s, forces in N,
masses in kg (conversions: lengths mm -> m by 1e-3; a rate per mm ``w``
becomes per m by 1e3, a derivative per mm^2 by 1e6).

Kinematics at ``s`` (from a source, :mod:`.sources`): wheel centre ``c``,
orientation ``R`` (from the design pose), body rate ``w`` (``dR/ds = R[w]x``)
and ``w' = dw/ds``. A point fixed in the upright with design-pose offset
``r`` from the wheel centre is at ``p = c + R r`` with

.. math:: p' = c' + R (w \times r), \qquad
          p'' = c'' + R (w \times (w \times r) + w' \times r).

The upright and wheel are one rigid body (mass ``m``, centre of mass ``g``
fixed in the upright, inertia ``I`` about it in the upright frame); arms and
links are massless. Kinetic energy ``T = M(x) xdot^2 / 2`` with

.. math:: M = m |g'|^2 + w^T I w, \qquad
          M' = dM/dx = 2 m\, g' \cdot g'' + 2\, w^T I w'

(``g' = dg/dx`` dimensionless, ``w`` per m; ``I`` symmetric). Lagrange's
equation for ``L = T - V``:

.. math:: M(x)\, \ddot x + \tfrac12 M'(x)\, \dot x^2 = Q,

.. math:: Q = -m g_0\, g_z' + (F_s + F_d)\, \ell' + F_t,

with gravity ``g_0`` along -z; the coil-over of length ``l = |p_s - a|``
between the chassis point ``a`` and the upright point ``p_s``, ``l' = (p_s - a)
. p_s' / l``, spring force ``F_s = k (l_free - l)`` (compression positive,
pushing the ends apart) and damper force ``F_d = -c l' xdot``; the tyre a
linear unilateral spring between the wheel-centre height and the road
``r(t)``: ``F_t = k_t max(0, d_0 + r - x)`` (the wheel centre's height above
design is the travel itself, so its generalised-force factor is 1).

Static set-up: at ``x = 0`` on a flat road the tyre carries
``F_t0 = static_tyre_load`` (``d_0 = F_t0 / k_t``) and the spring's free
length makes ``x = 0`` an equilibrium, ``F_s0 = (m g_0 g_z' - F_t0) / l'``,
``l_free = l(0) + F_s0 / k``. Give the free length of the exact kinematics to
every source (:attr:`CornerDynamics.free_length`) so that runs differ only by
the kinematics.

Energy (no damping, flat road): ``E = T + m g_0 (g_z - g_z(0)) + k (l -
l_free)^2 / 2 + k_t max(0, d_0 - x)^2 / 2`` is conserved.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

__all__ = ["CornerDynamics", "Terms"]

#: The equation's terms at one state: ``mass`` M (kg), ``dmass`` M' (kg/m),
#: ``force`` Q (N), ``acceleration`` (m/s^2), ``spring``, ``damper``, ``tyre``
#: forces (N), ``length`` l (m), ``dlength`` l', ``com_height`` g_z (m), and
#: the kinematics ``jet``.
Terms = namedtuple(
    "Terms",
    "mass dmass force acceleration spring damper tyre length dlength com_height jet",
)


def _rotate(q, v):
    """``R v`` for the scalar-last unit quaternion ``q``."""
    x, y, z, w = q
    tx = 2.0 * (y * v[2] - z * v[1])
    ty = 2.0 * (z * v[0] - x * v[2])
    tz = 2.0 * (x * v[1] - y * v[0])
    return (
        v[0] + w * tx + y * tz - z * ty,
        v[1] + w * ty + z * tx - x * tz,
        v[2] + w * tz + x * ty - y * tx,
    )


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


class CornerDynamics:
    """Lagrange's equation of the corner with one kinematics source.

    Parameters
    ----------
    parameters : CornerParameters
    source : ExactKinematics, TableKinematics or ReferenceKinematics
        Any object of the :mod:`.sources` interface.
    free_length : float, optional
        Spring free length (m). None: from this source's equilibrium at the
        design pose (see the module docstring); pass the exact source's to a
        table's model.
    road : callable, optional
        Default road height ``r(t)`` (m) for :meth:`acceleration`.

    Raises
    ------
    ValueError
        ``spring.chassis_point_mm`` for a zero-length coil-over,
        ``spring.upright_point`` for a point not on the upright, and a static
        set-up without a compressed spring (``tyre.static_load_N`` too small for
        the spring to push).
    """

    def __init__(self, parameters, source, free_length: float | None = None):
        p = self.parameters = parameters
        self.source = source
        self.name = source.name
        model = source.model if hasattr(source, "model") else parameters.model()
        wc0 = np.asarray(model.geometry["wheel_center"], dtype=float)
        com = wc0 if p.centre_of_mass is None else p.centre_of_mass
        self._r_com = tuple(float(v) for v in com - wc0)  # mm, design-pose offset
        self._com_at_centre = not any(self._r_com)
        self._r_spring = tuple(float(v) for v in p.upright_point(model) - wc0)
        self._chassis = tuple(float(v) for v in p.spring_chassis)
        self._inertia = [[float(v) for v in row] for row in p.inertia]
        self._m, self._g0 = p.mass, p.gravity
        self._k, self._c, self._kt = p.spring_rate, p.damping, p.tyre_rate
        self.tyre_preload = p.static_tyre_load / p.tyre_rate  # d_0, m
        self.free_length = 0.0
        t0 = self.terms(0.0, 0.0, 0.0)
        self.com_height0 = t0.com_height
        if free_length is None:
            f_s0 = self._m * self._g0 * self._com_velocity_z(t0.jet) - p.static_tyre_load
            f_s0 /= t0.dlength
            if not f_s0 > 0.0:
                raise ValueError(
                    "tyre.static_load_N: the static set-up needs a pushing spring, got "
                    f"{f_s0:g} N along the coil-over"
                )
            free_length = t0.length + f_s0 / self._k
        self.free_length = float(free_length)

    # ---------------------------------------------------------------- kinematics
    def _upright_point(self, jet, r):
        """Position (mm) and travel derivative of the upright point with offset ``r`` (mm)."""
        q, w = jet.quaternion, jet.omega
        rr = _rotate(q, r)
        dr = _rotate(q, _cross(w, r))
        c, v = jet.wheel_centre, jet.velocity
        return (
            (c[0] + rr[0], c[1] + rr[1], c[2] + rr[2]),
            (v[0] + dr[0], v[1] + dr[1], v[2] + dr[2]),
        )

    def _com(self, jet):
        """Centre of mass (mm), ``g'`` and ``g''`` (1/mm)."""
        if self._com_at_centre:
            return jet.wheel_centre, jet.velocity, jet.acceleration
        q, w, a, r = jet.quaternion, jet.omega, jet.alpha, self._r_com
        wr = _cross(w, r)
        extra = _rotate(q, tuple(x + y for x, y in zip(_cross(w, wr), _cross(a, r), strict=True)))
        pos, vel = self._upright_point(jet, r)
        acc = tuple(x + y for x, y in zip(jet.acceleration, extra, strict=True))
        return pos, vel, acc

    def _com_velocity_z(self, jet) -> float:
        return self._com(jet)[1][2]

    def terms(self, t: float, x: float, v: float, road: float = 0.0) -> Terms:
        """Every term of the equation at time ``t`` (s), ``x`` (m), ``v`` (m/s), road (m).

        Raises
        ------
        ValueError
            Where the travel leaves the source's range, naming the time.
        """
        s = 1e3 * x
        lo, hi = self.source.travel_limits
        if not lo <= s <= hi:
            raise ValueError(
                f"{self.name}: travel {s:.6g} mm at t = {t:.6g} s leaves the kinematics range "
                f"[{lo:.6g}, {hi:.6g}] mm"
            )
        jet = self.source(s)
        g, gv, ga = self._com(jet)
        com_z = 1e-3 * g[2]
        w, a, inertia = jet.omega, jet.alpha, self._inertia
        iw = [inertia[i][0] * w[0] + inertia[i][1] * w[1] + inertia[i][2] * w[2] for i in range(3)]
        wiw = iw[0] * w[0] + iw[1] * w[1] + iw[2] * w[2]
        aiw = iw[0] * a[0] + iw[1] * a[1] + iw[2] * a[2]
        m = self._m
        mass = m * (gv[0] ** 2 + gv[1] ** 2 + gv[2] ** 2) + 1e6 * wiw
        # dM/ds per mm, then per m (x 1e3): g'' and w' per mm, w per mm (x 1e6 for I)
        dmass = 1e3 * (2.0 * m * (gv[0] * ga[0] + gv[1] * ga[1] + gv[2] * ga[2]) + 2e6 * aiw)
        ps, dps = self._upright_point(jet, self._r_spring)
        d = tuple(ps[i] - self._chassis[i] for i in range(3))
        length_mm = math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
        dlength = (d[0] * dps[0] + d[1] * dps[1] + d[2] * dps[2]) / length_mm
        length = 1e-3 * length_mm
        spring = self._k * (self.free_length - length)
        damper = -self._c * dlength * v
        tyre = self._kt * max(0.0, self.tyre_preload + road - x)
        force = -m * self._g0 * gv[2] + (spring + damper) * dlength + tyre
        acc = (force - 0.5 * dmass * v * v) / mass
        return Terms(mass, dmass, force, acc, spring, damper, tyre, length, dlength, com_z, jet)

    def acceleration(self, t: float, x: float, v: float, road: float = 0.0) -> float:
        """``xddot`` (m/s^2) at ``x`` (m), ``v`` (m/s) and road height ``road`` (m)."""
        return self.terms(t, x, v, road).acceleration

    def energy(self, x: float, v: float) -> float:
        """Total energy (J) on a flat road: kinetic + gravity + spring + tyre (module docstring)."""
        tm = self.terms(0.0, x, v)
        kinetic = 0.5 * tm.mass * v * v
        gravity = self._m * self._g0 * (tm.com_height - self.com_height0)
        spring = 0.5 * self._k * (tm.length - self.free_length) ** 2
        tyre = 0.5 * self._kt * max(0.0, self.tyre_preload - x) ** 2
        return kinetic + gravity + spring + tyre
