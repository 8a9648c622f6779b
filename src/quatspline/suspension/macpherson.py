"""Closed-form MacPherson-strut chain driven by the lower-arm angle.

The mechanism (left front corner, vehicle frame x forward, y left, z up, mm):

* the lower arm turns about the chassis axis ``lower_arm_rear -> lower_arm_front``
  and carries the lower ball joint ``L`` (a point on a circle);
* the strut axis is a line fixed in the upright, through ``strut_lower`` with
  the design direction ``d0 = (strut_top - strut_lower) / |...|``, and it
  always passes through the chassis top mount ``C = strut_top`` (a sliding,
  freely turning strut: two constraints);
* the tie rod keeps the tie-rod outer point ``T`` at a fixed distance from
  ``tie_rod_inner`` (steering rack fixed).

Every step is explicit:

1. ``L(theta)``: rotation of its design position by the lower-arm angle
   ``theta`` (rad, right-handed about the rear -> front axis);
2. the foot ``F`` of the perpendicular from ``L`` on the strut axis is fixed
   in the upright at distance ``h = |F - L|``; with ``C`` on the axis,
   ``t = |C - F| = sqrt(|C - L|^2 - h^2)`` (strut length from the foot to the
   top mount) and the upright point that coincides with ``C`` has the
   design-pose coordinates ``C_b(t) = F0 + t d0``;
3. ``T``: intersection of the spheres about ``L`` (radius ``|T0 - L0|``),
   ``C`` (radius ``|T0 - C_b(t)|``, a function of ``t``) and ``tie_rod_inner``
   (tie-rod length), the branch of the design pose (sign of
   ``(T - L) . ((C - L) x (tie_rod_inner - L))``), never switched;
4. upright rotation ``R = F(C - L, T - L) F(C_b(t) - L0, T0 - L0)^T`` with
   ``F`` the orthonormal frame of :func:`._vec.frame`; moving points
   ``P = L + R (P0 - L0)``.

Rates with respect to ``theta`` come from the implicit function theorem on the
sphere constraints (with the ``t``-dependent radius) and from the rigid-body
relation, corrected for the sliding of ``C`` along the axis
(``(C - L)' = w x (C - L) + t' R d0``), never from finite differences. As in
:mod:`.closed_form` the chain runs in :data:`~.closed_form.WORKING_DTYPE`.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from quatspline.suspension import _vec
from quatspline.suspension.closed_form import (
    _TANGENT,
    WORKING_DTYPE,
    _rack_column,
    check_nondegenerate,
    lower_arm_circle,
)
from quatspline.suspension.geometry import Geometry
from quatspline.suspension.kinematics import SuspensionCorner

__all__ = ["MacPhersonChain", "MacPhersonStrut"]


class MacPhersonChain:
    """Exact positions and theta-derivatives of the MacPherson-strut chain.

    Parameters
    ----------
    geometry : Geometry
        Hardpoints in mm, ``mechanism == "macpherson"``.

    Raises
    ------
    ValueError
        For a degenerate geometry: coincident points, the ball joint on the arm
        axis, the top mount not above the lower ball joint's foot on the strut
        axis, collinear sphere centres or a tie rod at its reach limit.

    Notes
    -----
    :meth:`evaluate` returns the fields of
    :meth:`.closed_form.ClosedFormChain.evaluate` that
    :class:`~.travel_map.TravelMap` and the model use, with ``h2_u`` the
    normalised ``t^2`` (strut assembly) and ``h2_t`` that of the tie-rod
    sphere intersection, plus ``strut_lower`` and ``strut_length`` ``t``.
    """

    def __init__(self, geometry: Geometry):
        if geometry.mechanism != "macpherson":
            raise ValueError(
                f"geometry {geometry.name!r}: type {geometry.mechanism!r} is not 'macpherson'"
            )
        g = geometry.hardpoints
        self.geometry = geometry
        name = geometry.name
        tol = check_nondegenerate(
            geometry,
            pairs=[
                ("lower_arm_front", "lower_arm_rear"),
                ("strut_top", "strut_lower"),
                ("tie_rod_inner", "tie_rod_outer"),
                ("lower_ball_joint", "strut_top"),
                ("lower_ball_joint", "tie_rod_outer"),
            ],
            arms=["lower"],
        )

        x = WORKING_DTYPE
        gx = {k: np.asarray(v, dtype=x) for k, v in g.items()}
        self.u, self.r_perp, self.q, self.l0 = lower_arm_circle(gx)
        self.top = gx["strut_top"]
        self.tri = gx["tie_rod_inner"]
        self.rack_axis = np.asarray(geometry.rack_axis, dtype=x)
        dx = gx["strut_top"] - gx["strut_lower"]
        self.d0 = dx / np.sqrt(np.dot(dx, dx))
        foot = gx["strut_lower"] + np.dot(self.l0 - gx["strut_lower"], self.d0) * self.d0
        self.f0 = foot - self.l0  # body vector L -> foot, perpendicular to d0
        self.h2 = np.dot(self.f0, self.f0)
        t0 = np.dot(self.top - foot, self.d0)
        if not t0 > tol:
            raise ValueError(
                f"geometry {name!r}: degenerate, strut_top is not above the foot of the "
                "lower ball joint on the strut axis (strut_lower -> strut_top)"
            )
        self.p = gx["tie_rod_outer"] - self.l0  # body vector L -> T
        self.g = gx["tie_rod_outer"] - foot  # body vector foot -> T
        self.gd = np.dot(self.g, self.d0)
        self.r_lt = np.sqrt(np.dot(self.p, self.p))
        self.r_t = np.sqrt(np.dot(gx["tie_rod_outer"] - self.tri, gx["tie_rod_outer"] - self.tri))
        self.w0 = gx["wheel_center"] - self.l0
        self.s0 = gx["strut_lower"] - self.l0
        self.scale2 = np.dot(self.top - self.l0, self.top - self.l0)

        c1, c2, c3 = (g[k] for k in ("lower_ball_joint", "strut_top", "tie_rod_inner"))
        n = _vec.cross(c2 - c1, c3 - c1)
        if np.linalg.norm(n) <= tol * max(np.linalg.norm(c2 - c1), np.linalg.norm(c3 - c1)):
            raise ValueError(
                f"geometry {name!r}: degenerate, lower_ball_joint, strut_top and tie_rod_inner "
                "are collinear (tie-rod outer point undefined)"
            )
        height = float(np.dot(g["tie_rod_outer"] - c1, n) / np.linalg.norm(n))
        if abs(height) <= _TANGENT * np.linalg.norm(g["tie_rod_outer"] - c1):
            raise ValueError(
                f"geometry {name!r}: cannot assemble, the tie-rod outer point is at the reach "
                "limit of the tie rod (tangent spheres at the design pose)"
            )
        self.sign_t = float(np.sign(height))
        a0 = g["strut_top"] - g["lower_ball_joint"]
        b0 = g["tie_rod_outer"] - g["lower_ball_joint"]
        if np.linalg.norm(_vec.cross(a0, b0)) <= _TANGENT * np.linalg.norm(a0) * np.linalg.norm(b0):
            raise ValueError(
                f"geometry {name!r}: degenerate, lower_ball_joint, strut_top and tie_rod_outer "
                "are collinear (upright orientation undefined)"
            )
        self.wheel0 = np.zeros(3, dtype=x)
        self.wheel0 = self.evaluate(np.zeros(1, dtype=x), order=0).wheel_center[0].copy()

    def evaluate(
        self, theta: np.ndarray, order: int = 2, rack=None, direction=(1.0, 0.0)
    ) -> SimpleNamespace:
        """Chain state at lower-arm angles ``theta`` (rad, shape (n,)); see the class notes.

        ``rack`` and ``direction`` as in
        :meth:`~quatspline.suspension.closed_form.ClosedFormChain.evaluate`.

        Arrays of :data:`WORKING_DTYPE`: points ``lower_ball_joint, tie_rod_outer,
        strut_lower, wheel_center`` (n, 3) mm, ``matrix`` (n, 3, 3), ``quat``
        (n, 4) scalar-last, ``strut_length`` (n,) mm, ``travel`` (n,) mm,
        ``h2_u, h2_t, sin_ab`` (n,); for ``order >= 1`` the ``d_*`` point
        derivatives (mm/rad), ``omega`` (space frame, rad/rad), ``asym`` and
        ``d_travel``; for ``order == 2`` ``dd_*``, ``alpha`` and ``dd_travel``.
        """
        x = WORKING_DTYPE
        th = np.asarray(theta, dtype=x)[:, None]
        s, c1 = np.sin(th), -2.0 * np.sin(0.5 * th) ** 2  # c1 = cos(th) - 1, no cancellation
        lbj = self.l0 + c1 * self.r_perp + s * self.q
        e = self.top - lbj
        t2 = _vec.dot(e, e) - self.h2
        t = np.sqrt(np.maximum(t2, 0.0))
        r_tc = np.sqrt(_vec.dot(self.g, self.g) - 2.0 * t * self.gd + t * t)
        tri = self.tri if rack is None else self.tri + _rack_column(rack) * self.rack_axis
        tro, h2t = _vec.trilaterate(lbj, self.top, tri, self.r_lt, r_tc, self.r_t, self.sign_t)
        a, b = e, tro - lbj
        a_b = self.f0 + t[:, None] * self.d0
        body = _vec.frame(a_b, np.broadcast_to(self.p, a_b.shape))
        mat = _vec.frame(a, b) @ np.swapaxes(body, -1, -2)
        lw = mat @ self.w0
        wc = lbj + lw
        out = SimpleNamespace(
            theta=th[:, 0],
            lower_ball_joint=lbj,
            tie_rod_outer=tro,
            strut_lower=lbj + mat @ self.s0,
            wheel_center=wc,
            matrix=mat,
            quat=_vec.quat_from_matrix(mat),
            strut_length=t,
            h2_u=t2 / self.scale2,
            h2_t=h2t / self.r_lt**2,
            sin_ab=_vec.norm(_vec.cross(a, b)) / (_vec.norm(a) * _vec.norm(b)),
            travel=wc[:, 2] - self.wheel0[2],
        )
        if order < 1:
            return out
        d_theta, d_rack = direction
        cth = np.cos(th)
        dl = (-s * self.r_perp + cth * self.q) * d_theta
        ddl = -(cth * self.r_perp + s * self.q) * (d_theta * d_theta)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            dt_ = -_vec.dot(e, dl) / t
            ddt_ = (_vec.dot(dl, dl) - _vec.dot(e, ddl) - dt_ * dt_) / t
            k = t - self.gd
            zero = np.zeros(3, dtype=x)
            dtri = zero if d_rack == 0.0 else self.rack_axis * x(d_rack)
            dtro, ddtro = _vec.sphere_point_rates(
                tro,
                (lbj, self.top, tri),
                (dl, zero, dtri),
                (ddl, zero, zero) if order >= 2 else None,
                d_half_r2=(0.0, dt_ * k, 0.0),
                dd_half_r2=(0.0, ddt_ * k + dt_ * dt_, 0.0),
            )
            ds = mat @ self.d0  # strut direction, space frame
            da = -dl - dt_[:, None] * ds  # rate of the upright vector that is at C - L now
            db = dtro - dl
            w, _, asym = _vec.rigid_rates(a, b, da, db)
            dwc = dl + _vec.cross(w, lw)
        out.d_lower_ball_joint, out.d_tie_rod_outer = dl, dtro
        out.d_strut_lower = dl + _vec.cross(w, mat @ self.s0)
        out.d_wheel_center, out.omega, out.asym, out.d_travel = dwc, w, asym, dwc[:, 2]
        out.d_strut_length = dt_
        if order < 2:
            return out
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            dda = -ddl - 2.0 * dt_[:, None] * _vec.cross(w, ds) - ddt_[:, None] * ds
            ddb = ddtro - ddl
            _, al, _ = _vec.rigid_rates(a, b, da, db, dda, ddb)
            ddwc = ddl + _vec.cross(al, lw) + _vec.cross(w, _vec.cross(w, lw))
        out.dd_lower_ball_joint, out.dd_tie_rod_outer = ddl, ddtro
        out.dd_wheel_center, out.alpha, out.dd_travel = ddwc, al, ddwc[:, 2]
        out.dd_strut_length = ddt_
        return out


class MacPhersonStrut(SuspensionCorner):
    """Exact kinematics of a MacPherson-strut corner versus vertical wheel travel.

    Lower arm on a revolute joint to the chassis with a ball joint to the
    upright, strut axis fixed in the upright and passing through the chassis
    top mount ``strut_top`` (sliding and free to turn there), fixed-length tie
    rod with the steering rack held fixed, rigid upright. Driven by the
    lower-arm angle every step is closed form (:class:`MacPhersonChain`);
    travel -> angle is the bracketed Newton solve of
    :mod:`~quatspline.suspension.travel_map`. Same public API and conventions
    as :class:`~quatspline.suspension.kinematics.DoubleWishbone`;
    ``pose.points`` holds :data:`~quatspline.suspension.geometry.MACPHERSON_HARDPOINTS`
    (``strut_lower`` moves with the upright, ``strut_top`` is chassis-fixed).

    Parameters
    ----------
    geometry : Geometry
        ``type: macpherson``, from :func:`~quatspline.suspension.geometry.load_geometry`.

    Raises
    ------
    ValueError
        For a geometry of another type or a degenerate one (see
        :class:`MacPhersonChain`, and a dead centre at the design pose).
    """

    MECHANISM = "macpherson"
    LINKAGE = (
        ("lower arm", ("lower_arm_front", "lower_ball_joint", "lower_arm_rear")),
        ("strut", ("strut_top", "strut_lower")),
        ("tie rod", ("tie_rod_inner", "tie_rod_outer")),
        (
            "upright",
            (
                "lower_ball_joint",
                "strut_lower",
                "tie_rod_outer",
                "lower_ball_joint",
                "wheel_center",
                "strut_lower",
            ),
        ),
    )
    CHASSIS_POINTS = ("lower_arm_front", "lower_arm_rear", "strut_top", "tie_rod_inner")
    _CHAIN = MacPhersonChain
    _MOVING = ("lower_ball_joint", "strut_lower", "tie_rod_outer", "wheel_center")
