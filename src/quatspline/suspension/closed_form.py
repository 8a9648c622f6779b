"""Closed-form double-wishbone chain driven by the lower-arm angle.

Every step is explicit, so the chain is exact to rounding:

1. lower ball joint ``L``: rotation of its design position by the lower-arm
   angle ``theta`` (rad, right-handed about the unit axis from
   ``lower_arm_rear`` to ``lower_arm_front``) -- a point on a circle;
2. upper ball joint ``U``: intersection of the spheres about
   ``upper_arm_front``, ``upper_arm_rear`` (upper-arm radii) and ``L``
   (ball-joint distance);
3. tie-rod outer point ``T``: intersection of the spheres about ``L``, ``U``
   (rigid upright) and ``tie_rod_inner`` (tie-rod length; rack fixed);
4. upright rotation ``R = F(theta) F(0)^T`` with ``F`` the orthonormal frame
   of ``a = U - L``, ``b = T - L`` (``e1 = a/|a|``, ``e3 = a x b/|a x b|``);
   wheel centre ``W = L + R (W0 - L0)``.

Branch choice (fixed, documented): each three-sphere intersection has two
mirror-image solutions about the plane of its three centres ``(c1, c2, c3)``;
we keep the one on the same side as at the design pose, i.e. the sign of
``(P - c1) . ((c2 - c1) x (c3 - c1))`` is that of the design hardpoint. With
the centre orders of steps 2 and 3 this is the assembly mode of the given
design; it is never switched along the motion.

Derivatives with respect to ``theta`` come from the implicit function theorem
on the sphere constraints (:func:`._vec.sphere_point_rates`) and from the
rigid-body relation ``A' = [w]x A`` (:func:`._vec.rigid_rates`), never from
finite differences. Vectors are in mm, in the vehicle frame (x forward,
y left, z up); angular rates here are per rad of ``theta`` in the space frame.

Precision: the chain is evaluated in :data:`WORKING_DTYPE` (``np.longdouble``,
the 64-bit-mantissa x87 format on x86-64 Linux) from the float64 hardpoints,
and rounded to float64 only at the public API. The double-precision chain
alone loses ~10 ulp in orientation (coordinates ~1 m, trilateration), which
would dominate 1e-12 relative spacing of 1e-3 rad angles; in extended
precision the results are correctly rounded up to ~1 ulp. Where
``longdouble`` is just ``double`` the code still runs, at double accuracy
(:data:`EXTENDED` is then False).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from quatspline.suspension import _vec
from quatspline.suspension.geometry import Geometry

__all__ = ["EXTENDED", "WORKING_DTYPE", "ClosedFormChain"]

#: Floating type of the chain evaluation.
WORKING_DTYPE = np.longdouble
#: True where ``WORKING_DTYPE`` is more precise than float64.
EXTENDED = bool(np.finfo(WORKING_DTYPE).eps < np.finfo(np.float64).eps)

#: Relative distance below which two points or an offset count as zero.
_DEGENERATE = 1e-9
#: Minimum |sine| of the design assembly angle (height over the plane of the
#: sphere centres, divided by the first radius) for a movable mechanism.
_TANGENT = 1e-6


def lower_arm_circle(gx: dict):
    """The lower ball joint's circle about the lower-arm pivot axis (rear -> front).

    From working-precision hardpoints ``gx`` (mm): the unit axis ``u``, the
    radius vector ``r_perp`` of the design pose perpendicular to ``u``,
    ``q = u x r_perp`` and the design-pose ball joint ``l0``; the ball joint at
    lower-arm angle theta is ``l0 + (cos theta - 1) r_perp + sin theta q``.
    """
    ux = gx["lower_arm_front"] - gx["lower_arm_rear"]
    u = ux / np.sqrt(np.dot(ux, ux))
    rx = gx["lower_ball_joint"] - gx["lower_arm_front"]
    r_perp = rx - np.dot(rx, u) * u
    return u, r_perp, _vec.cross(u, r_perp), gx["lower_ball_joint"]


def check_nondegenerate(geometry: Geometry, pairs, arms) -> float:
    """Raise ValueError naming coincident points or a ball joint on its arm's pivot axis.

    ``pairs``: hardpoint names that must differ; ``arms``: ``"lower"``/``"upper"``,
    whose ``{arm}_ball_joint`` must lie off the ``{arm}_arm_front``-``rear`` axis.
    Returns the length (same units as the hardpoints) below which distances count as
    zero: :data:`_DEGENERATE` times the geometry's size.
    """
    g, name = geometry.hardpoints, geometry.name
    pts = np.stack(list(g.values()))
    scale = max(float(np.linalg.norm(pts, axis=1).max()), float(np.ptp(pts, axis=0).max()))
    tol = _DEGENERATE * scale
    for a, b in pairs:
        if np.linalg.norm(g[a] - g[b]) <= tol:
            raise ValueError(f"geometry {name!r}: degenerate, {a} and {b} coincide")
    for arm in arms:
        axis = g[f"{arm}_arm_front"] - g[f"{arm}_arm_rear"]
        axis = axis / np.linalg.norm(axis)
        r = g[f"{arm}_ball_joint"] - g[f"{arm}_arm_front"]
        if np.linalg.norm(r - np.dot(r, axis) * axis) <= tol:
            raise ValueError(
                f"geometry {name!r}: degenerate, {arm}_ball_joint lies on the {arm}-arm "
                "pivot axis"
            )
    return tol


def _signed_height(p, c1, c2, c3) -> float:
    n = _vec.cross(c2 - c1, c3 - c1)
    return float(np.dot(p - c1, n) / np.linalg.norm(n))


def _rack_column(rack) -> np.ndarray:
    """Rack travel (mm) as a working-precision column (n, 1)."""
    return np.asarray(rack, dtype=WORKING_DTYPE).reshape(-1, 1)


class ClosedFormChain:
    """Exact positions and theta-derivatives of the double-wishbone chain.

    Parameters
    ----------
    geometry : Geometry
        Hardpoints in mm.

    Raises
    ------
    ValueError
        For a degenerate geometry: coincident pivots, a ball joint on its arm
        axis, collinear sphere centres, or a design pose at the reach limit
        (ball joints as far apart as the arms allow: tangent spheres).
    """

    _U_CENTRES = ("upper_arm_front", "upper_arm_rear", "lower_ball_joint")
    _T_CENTRES = ("lower_ball_joint", "upper_ball_joint", "tie_rod_inner")

    def __init__(self, geometry: Geometry):
        g = geometry.hardpoints
        self.geometry = geometry
        name = geometry.name
        tol = check_nondegenerate(
            geometry,
            pairs=[
                ("lower_arm_front", "lower_arm_rear"),
                ("upper_arm_front", "upper_arm_rear"),
                ("lower_ball_joint", "upper_ball_joint"),
                ("tie_rod_inner", "tie_rod_outer"),
            ],
            arms=["lower", "upper"],
        )
        a0 = g["upper_ball_joint"] - g["lower_ball_joint"]
        b0 = g["tie_rod_outer"] - g["lower_ball_joint"]
        if np.linalg.norm(_vec.cross(a0, b0)) <= _TANGENT * np.linalg.norm(a0) * np.linalg.norm(b0):
            raise ValueError(
                f"geometry {name!r}: degenerate, lower_ball_joint, upper_ball_joint and "
                "tie_rod_outer are collinear (upright orientation undefined)"
            )
        self.sign_u = self._branch(
            "upper_ball_joint",
            self._U_CENTRES,
            g,
            tol,
            "the upper ball joint is at the reach limit of the upper arm (ball joints too far "
            "apart to move: tangent spheres at the design pose)",
        )
        self.sign_t = self._branch(
            "tie_rod_outer",
            self._T_CENTRES,
            g,
            tol,
            "the tie-rod outer point is at the reach limit of the tie rod (tangent spheres at "
            "the design pose)",
        )
        # Working-precision copies of everything evaluate() uses.
        x = WORKING_DTYPE
        gx = {k: np.asarray(v, dtype=x) for k, v in g.items()}
        self.u, self.r_perp, self.q, self.l0 = lower_arm_circle(gx)
        self.uca = (gx["upper_arm_front"], gx["upper_arm_rear"])
        self.tri = gx["tie_rod_inner"]
        self.rack_axis = np.asarray(geometry.rack_axis, dtype=x)
        self.w0 = gx["wheel_center"] - self.l0

        def distx(a, b):
            return np.sqrt(np.dot(gx[a] - gx[b], gx[a] - gx[b]))

        self.r_u = tuple(distx("upper_ball_joint", k) for k in self._U_CENTRES)
        self.r_t = tuple(distx("tie_rod_outer", k) for k in self._T_CENTRES)

        # Reference frame and wheel centre from the chain itself at theta = 0, so
        # that R(0) = F(0) F(0)^T and travel(0) = 0 hold to rounding (twice: the
        # wheel centre needs the reference frame).
        self.frame0 = np.eye(3, dtype=x)
        self.wheel0 = np.zeros(3, dtype=x)
        self.frame0 = self.evaluate(np.zeros(1, dtype=x), order=0).frame[0]
        self.wheel0 = self.evaluate(np.zeros(1, dtype=x), order=0).wheel_center[0].copy()

    def _branch(self, point, centres, g, tol, tangent_msg) -> float:
        c1, c2, c3 = (g[c] for c in centres)
        n = np.linalg.norm(_vec.cross(c2 - c1, c3 - c1))
        if n <= tol * max(np.linalg.norm(c2 - c1), np.linalg.norm(c3 - c1)):
            raise ValueError(
                f"geometry {self.geometry.name!r}: degenerate, sphere centres "
                f"{', '.join(centres)} for {point} are collinear"
            )
        h = _signed_height(g[point], c1, c2, c3)
        if abs(h) <= _TANGENT * np.linalg.norm(g[point] - c1):
            raise ValueError(f"geometry {self.geometry.name!r}: cannot assemble, {tangent_msg}")
        return float(np.sign(h))

    def evaluate(
        self, theta: np.ndarray, order: int = 2, rack=None, direction=(1.0, 0.0)
    ) -> SimpleNamespace:
        """Chain state at lower-arm angles ``theta`` (rad, shape (n,)) and rack travels.

        Parameters
        ----------
        theta : ndarray, shape (n,)
            Lower-arm angles in rad.
        order : {0, 1, 2}
            Highest derivative to compute.
        rack : ndarray, shape (n,), optional
            Rack travel in mm: ``tie_rod_inner`` moved by ``rack * rack_axis``
            (None: the design rack position, exactly as without it).
        direction : (float, float)
            The derivatives are along the straight line ``(theta, rack) +
            lambda (d_theta, d_rack)`` in ``lambda``: the default ``(1, 0)``
            gives the theta-derivatives at fixed rack, ``(0, 1)`` the
            rack-derivatives (per mm) at fixed theta; mixed second
            derivatives follow by polarisation (three directions).

        Returns
        -------
        SimpleNamespace
            Arrays of :data:`WORKING_DTYPE`:
            ``lower_ball_joint, upper_ball_joint, tie_rod_outer, wheel_center``
            (n, 3) mm; ``frame`` and ``matrix`` (n, 3, 3) (upright frame and
            rotation from the design pose), ``quat`` (n, 4) its scalar-last
            quaternion; ``h2_u, h2_t`` normalised squared
            assembly heights (< 0: cannot assemble); ``sin_ab`` (n,);
            ``travel`` (n,) mm. For ``order >= 1``: ``d_*`` point derivatives
            (mm/rad), ``omega`` (n, 3) space-frame rate (rad/rad), ``asym``
            rigidity self-check, ``d_travel``. For ``order == 2``: ``dd_*``,
            ``alpha`` and ``dd_travel``.
        """
        th = np.asarray(theta, dtype=WORKING_DTYPE)[:, None]
        s, c1 = np.sin(th), -2.0 * np.sin(0.5 * th) ** 2  # c1 = cos(th) - 1, no cancellation
        lbj = self.l0 + c1 * self.r_perp + s * self.q
        tri = self.tri if rack is None else self.tri + _rack_column(rack) * self.rack_axis
        ubj, h2u = _vec.trilaterate(self.uca[0], self.uca[1], lbj, *self.r_u, self.sign_u)
        tro, h2t = _vec.trilaterate(lbj, ubj, tri, *self.r_t, self.sign_t)
        a, b = ubj - lbj, tro - lbj
        frame = _vec.frame(a, b)
        mat = frame @ self.frame0.T
        lw = mat @ self.w0
        wc = lbj + lw
        out = SimpleNamespace(
            theta=th[:, 0],
            lower_ball_joint=lbj,
            upper_ball_joint=ubj,
            tie_rod_outer=tro,
            wheel_center=wc,
            frame=frame,
            matrix=mat,
            quat=_vec.quat_from_matrix(mat),
            h2_u=h2u / self.r_u[0] ** 2,
            h2_t=h2t / self.r_t[0] ** 2,
            sin_ab=_vec.norm(_vec.cross(a, b)) / (_vec.norm(a) * _vec.norm(b)),
            travel=wc[:, 2] - self.wheel0[2],
        )
        if order < 1:
            return out
        d_theta, d_rack = direction
        cth = np.cos(th)
        dl = (-s * self.r_perp + cth * self.q) * d_theta
        ddl = -(cth * self.r_perp + s * self.q) * (d_theta * d_theta) if order >= 2 else None
        zero = np.zeros(3, dtype=WORKING_DTYPE)
        dtri = zero if d_rack == 0.0 else self.rack_axis * WORKING_DTYPE(d_rack)
        du, ddu = _vec.sphere_point_rates(
            ubj, (*self.uca, lbj), (zero, zero, dl), None if ddl is None else (zero, zero, ddl)
        )
        dt, ddt = _vec.sphere_point_rates(
            tro, (lbj, ubj, tri), (dl, du, dtri), None if ddl is None else (ddl, ddu, zero)
        )
        da, db = du - dl, dt - dl
        dda = None if ddl is None else ddu - ddl
        ddb = None if ddl is None else ddt - ddl
        with np.errstate(invalid="ignore", over="ignore"):
            w, al, asym = _vec.rigid_rates(a, b, da, db, dda, ddb)
            dwc = dl + _vec.cross(w, lw)
        out.d_lower_ball_joint, out.d_upper_ball_joint, out.d_tie_rod_outer = dl, du, dt
        out.d_wheel_center, out.omega, out.asym, out.d_travel = dwc, w, asym, dwc[:, 2]
        if order < 2:
            return out
        with np.errstate(invalid="ignore", over="ignore"):
            ddwc = ddl + _vec.cross(al, lw) + _vec.cross(w, _vec.cross(w, lw))
        out.dd_lower_ball_joint, out.dd_upper_ball_joint, out.dd_tie_rod_outer = ddl, ddu, ddt
        out.dd_wheel_center, out.alpha, out.dd_travel = ddwc, al, ddwc[:, 2]
        return out
