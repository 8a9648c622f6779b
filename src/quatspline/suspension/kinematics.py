"""Exact suspension kinematics as a function of vertical wheel travel and rack travel.

:class:`SuspensionCorner` is the travel-driven public API shared by the
mechanisms; :class:`DoubleWishbone` is the double wishbone, and
:class:`~quatspline.suspension.macpherson.MacPhersonStrut` the strut.

Conventions
-----------
* Vehicle frame: x forward, y left, z up; lengths in mm; left front corner.
* ``travel`` (mm): vertical displacement of the wheel centre from its design
  position, positive = bump (wheel moves up).
* Orientation: :class:`scipy.spatial.transform.Rotation` of the upright
  relative to its design pose, ``R(travel)`` maps design-pose vectors to
  current ones (vehicle frame); ``R(0)`` is the identity. Raw quaternions are
  scalar-last ``(x, y, z, w)``.
* Angular velocity (rad/mm), same as scipy ``RotationSpline`` and
  ``QuaternionBSpline(frame=...)``: body frame ``w_b`` with
  ``dR/ds = R [w_b]x``; space frame ``w_s = R w_b``. Angular acceleration
  (rad/mm^2) is the travel derivative of the rate vector in the stated frame
  (``dw_s/ds = R dw_b/ds``).
* Rack travel ``rack`` (mm): ``tie_rod_inner`` moved by ``rack * rack_axis``
  (``Geometry.rack_axis``, default +y); every method takes it (default 0,
  the un-steered corner) and the partial derivatives in both variables are
  exact (:mod:`quatspline.suspension.steering`).
* Branch: the assembly mode of the design pose (see
  :mod:`quatspline.suspension.closed_form`).

Its length: the two-input corner's API (range, pose, state, rates,
alignment) in one class that both mechanisms share.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from quatspline.suspension import steering
from quatspline.suspension.closed_form import ClosedFormChain
from quatspline.suspension.geometry import HARDPOINTS_BY_TYPE, Geometry
from quatspline.suspension.travel_map import TravelMap

__all__ = ["DoubleWishbone", "Pose", "Reach", "State", "SuspensionCorner"]


@dataclass(frozen=True)
class Pose:
    """Upright pose at given travel values.

    Attributes
    ----------
    travel : ndarray, shape (n,) or ()
        Vertical wheel travel in mm (positive = bump).
    rotation : Rotation
        Upright orientation relative to the design pose.
    wheel_center : ndarray, shape (n, 3) or (3,)
        Wheel centre in mm, vehicle frame.
    points : Mapping[str, ndarray]
        All hardpoints of the mechanism (names of
        :data:`~quatspline.suspension.geometry.HARDPOINTS_BY_TYPE`) in mm,
        shape (n, 3) or (3,); chassis-fixed ones are repeated.
    lower_arm_angle : ndarray, shape (n,) or ()
        Lower-arm rotation from design in rad (about rear -> front pivot axis).
    rack : ndarray, shape (n,) or ()
        Rack travel in mm (``tie_rod_inner`` moved by ``rack * rack_axis``).
    """

    travel: np.ndarray
    rotation: Rotation
    wheel_center: np.ndarray
    points: Mapping[str, np.ndarray]
    lower_arm_angle: np.ndarray
    rack: np.ndarray = None


@dataclass(frozen=True)
class State(Pose):
    """Pose plus exact travel derivatives and alignment angles.

    Attributes
    ----------
    omega_body, omega_space : ndarray, shape (n, 3) or (3,)
        Angular velocity in rad/mm (body: ``dR/ds = R [w]x``; space ``R w``).
    alpha_body, alpha_space : ndarray, shape (n, 3) or (3,)
        Derivative of the rate vector in that frame, rad/mm^2.
    wheel_center_velocity : ndarray, shape (n, 3) or (3,)
        d(wheel centre)/d(travel), dimensionless (its z component is 1).
    camber_deg, toe_deg, steer_deg : ndarray, shape (n,) or ()
        See :meth:`DoubleWishbone.camber_deg`, :meth:`DoubleWishbone.toe_deg`
        and :meth:`DoubleWishbone.steer_deg`.
    omega_rack_body, omega_rack_space : ndarray, shape (n, 3) or (3,)
        Angular velocity per mm of rack at fixed travel, rad/mm.
    alpha_travel_rack_body, alpha_travel_rack_space : ndarray
        Derivative along the rack of the travel rate ``omega_*`` (rad/mm^2).
        The other mixed derivative differs by the frame's commutator
        (:mod:`quatspline.suspension.steering`): body
        ``d w_t/dr - d w_r/dt = w_t x w_r``, space ``-w_t x w_r``.
    alpha_rack_body, alpha_rack_space : ndarray
        Derivative along the rack of ``omega_rack_*`` (rad/mm^2).
    wheel_center_acceleration, wheel_center_travel_rack, wheel_center_rack_acceleration : ndarray
        Second partials of the wheel centre, d2/dt2, d2/dt dr, d2/dr2 (1/mm).
    wheel_center_rack_velocity : ndarray
        d(wheel centre)/d(rack) at fixed travel, dimensionless (z component 0).
    """

    omega_body: np.ndarray = None
    omega_space: np.ndarray = None
    alpha_body: np.ndarray = None
    alpha_space: np.ndarray = None
    wheel_center_velocity: np.ndarray = None
    camber_deg: np.ndarray = None
    toe_deg: np.ndarray = None
    steer_deg: np.ndarray = None
    omega_rack_body: np.ndarray = None
    omega_rack_space: np.ndarray = None
    alpha_travel_rack_body: np.ndarray = None
    alpha_travel_rack_space: np.ndarray = None
    alpha_rack_body: np.ndarray = None
    alpha_rack_space: np.ndarray = None
    wheel_center_acceleration: np.ndarray = None
    wheel_center_travel_rack: np.ndarray = None
    wheel_center_rack_acceleration: np.ndarray = None
    wheel_center_rack_velocity: np.ndarray = None


def _check_frame(frame: str) -> str:
    if frame not in ("body", "space"):
        raise ValueError(f"frame must be 'body' or 'space', got {frame!r}")
    return frame


class SuspensionCorner:
    """Travel-driven exact kinematics of a one-degree-of-freedom corner (base class).

    A subclass sets :attr:`MECHANISM` (the geometry ``type:``), the closed-form
    chain class driven by the lower-arm angle (:attr:`_CHAIN`), the names of
    the points that move with the upright (:attr:`_MOVING`) and the drawing
    description :attr:`LINKAGE` / :attr:`CHASSIS_POINTS`.

    Parameters
    ----------
    geometry : Geometry
        The corner's hardpoints (mm, vehicle frame), e.g. from
        :func:`~quatspline.suspension.load_geometry`.
    """

    #: Geometry ``type:`` this class models.
    MECHANISM: str = ""
    #: How to draw the mechanism: (label, hardpoint names of a polyline), in order.
    LINKAGE: tuple[tuple[str, tuple[str, ...]], ...] = ()
    #: Names of the chassis-fixed points.
    CHASSIS_POINTS: tuple[str, ...] = ()
    _CHAIN = None
    _MOVING: tuple[str, ...] = ()

    def __init__(self, geometry: Geometry):
        if geometry.mechanism != self.MECHANISM:
            raise ValueError(
                f"geometry {geometry.name!r} has type {geometry.mechanism!r}; "
                f"{type(self).__name__} needs type {self.MECHANISM!r} (use "
                "quatspline.suspension.model_for)"
            )
        self.geometry = geometry
        self._chain = self._CHAIN(geometry)
        self._map = TravelMap(self._chain)

    def __repr__(self) -> str:
        lo, hi = self.travel_limits()
        return f"{type(self).__name__}({self.geometry.name!r}, travel {lo:.3f}..{hi:.3f} mm)"

    # ------------------------------------------------------------------ range
    def travel_limits(self) -> tuple[float, float]:
        """Reachable travel range ``(min, max)`` in mm (closed interval).

        The largest interval around the design pose on which the mechanism
        assembles and travel is strictly monotone in the lower-arm angle; an
        end is a reach limit (tangent spheres) or a dead centre
        (``d travel / d angle = 0``). Rates may be unbounded exactly at an end.
        Purely geometric: bump stops, spring/damper length and part
        interference are not modelled, so the range is wider than a real
        vehicle's.
        """
        return self._map.travel_limits

    def _travel(self, travel) -> np.ndarray:
        t = _finite_1d(travel, "travel")
        flat = np.atleast_1d(t)
        lo, hi = self.travel_limits()
        out = np.flatnonzero((flat < lo) | (flat > hi))
        if out.size:
            raise ValueError(
                f"travel {float(flat[out[0]])!r} mm is outside the reachable range "
                f"[{lo:.6f}, {hi:.6f}] mm of geometry {self.geometry.name!r}"
            )
        return t

    def _inputs(self, travel, rack):
        """Validated travel and rack broadcast together; flat (n,) copies and the shape."""
        t, r = self._travel(travel), _finite_1d(rack, "rack")
        try:
            t, r = np.broadcast_arrays(t, r)
        except ValueError:
            raise ValueError(
                f"travel (shape {t.shape}) and rack (shape {r.shape}) do not broadcast"
            ) from None
        return t, np.atleast_1d(t).astype(float), np.atleast_1d(r).astype(float)

    def _theta(self, ts, rs, state=False, fields=None):
        return steering.solve_theta(self._chain, self._map, ts, rs, state=state, fields=fields)

    def lower_arm_angle(self, travel, rack=0.0) -> np.ndarray:
        """Lower-arm angle in rad (right-handed about rear -> front pivot axis) at ``travel`` mm."""
        t, ts, rs = self._inputs(travel, rack)
        return self._theta(ts, rs).astype(float).reshape(t.shape)

    # ------------------------------------------------------------------ evaluation
    def state(self, travel, rack=0.0) -> State:
        """Pose, exact rates, their derivatives, wheel-centre partials and alignment.

        At ``travel`` and ``rack`` (mm, broadcast together): a scalar pair gives
        unbatched fields, arrays batched ones. Every derivative comes from the
        closed form (:mod:`quatspline.suspension.steering`); ``rack = 0`` gives
        the un-steered values.
        """
        t, ts, rs = self._inputs(travel, rack)
        th = self._theta(ts, rs)
        c = steering.partials(self._chain, th, rs)
        mt = np.swapaxes(c.matrix, -1, -2)
        w_b = (mt @ c.w_t[..., None])[..., 0]
        a_b = (mt @ c.a_tt[..., None])[..., 0]
        _, wr_b, _, atr_b, arr_b = steering.to_body(c.matrix, c.w_t, c.w_r, c.a_tt, c.a_tr, c.a_rr)
        camber, toe = self._alignment(c.matrix)
        pose = self._pose_from_chain(ts, c, rs)
        fields = {
            "omega_body": w_b,
            "omega_space": c.w_t,
            "alpha_body": a_b,
            "alpha_space": c.a_tt,
            "wheel_center_velocity": c.c_t,
            "camber_deg": camber,
            "toe_deg": toe,
            "steer_deg": self._toe0 - toe,
            "omega_rack_body": wr_b,
            "omega_rack_space": c.w_r,
            "alpha_travel_rack_body": atr_b,
            "alpha_travel_rack_space": c.a_tr,
            "alpha_rack_body": arr_b,
            "alpha_rack_space": c.a_rr,
            "wheel_center_acceleration": c.c_tt,
            "wheel_center_travel_rack": c.c_tr,
            "wheel_center_rack_acceleration": c.c_rr,
            "wheel_center_rack_velocity": c.c_r,
        }
        fields = {k: np.asarray(v, dtype=float) for k, v in fields.items()}
        return self._finish(t, State, pose, fields)

    def pose(self, travel, rack=0.0) -> Pose:
        """Upright rotation, wheel centre and all hardpoints at ``travel`` and ``rack`` (mm)."""
        t, ts, rs = self._inputs(travel, rack)
        # Only what a pose holds: the travel solve can then stop on order-0 evaluations.
        _, c = self._theta(ts, rs, state=True, fields=(*self._MOVING, "quat", "theta"))
        return self._finish(t, Pose, self._pose_from_chain(ts, c, rs), {})

    def rotation(self, travel, rack=0.0) -> Rotation:
        """Upright orientation at ``travel`` and ``rack`` (mm): ``pose(travel, rack).rotation``.

        The same numbers as :meth:`pose`, without its wheel centre and
        hardpoints: the orientation source of a table design or a truth check.
        A scalar pair gives a single rotation.
        """
        t, ts, rs = self._inputs(travel, rack)
        _, c = self._theta(ts, rs, state=True, fields=("quat",))
        r = Rotation.from_quat(c.quat.astype(float))
        return r[0] if t.ndim == 0 else r

    def _pose_from_chain(self, ts, c, rs) -> dict:
        pts = {}
        for k in HARDPOINTS_BY_TYPE[self.MECHANISM]:
            if k in self._MOVING:
                pts[k] = getattr(c, k).astype(float)
            else:
                pts[k] = np.broadcast_to(self.geometry[k], (ts.size, 3)).copy()
        if np.any(rs):  # the rack moves the tie rod's inner point
            pts["tie_rod_inner"] = pts["tie_rod_inner"] + rs[:, None] * self.geometry.rack_axis
        return {
            "travel": ts.astype(float),
            "rotation": Rotation.from_quat(c.quat.astype(float)),
            "wheel_center": pts["wheel_center"],
            "points": pts,
            "lower_arm_angle": c.theta.astype(float),
            "rack": rs,
        }

    @staticmethod
    def _finish(t, cls, pose: dict, fields: dict):
        if t.ndim == 0:
            pose = {
                k: (v[0] if k != "points" else {n: p[0] for n, p in v.items()})
                for k, v in pose.items()
            }
            fields = {k: v[0] for k, v in fields.items()}
        return cls(**pose, **fields)

    def angular_velocity(self, travel, frame: str = "body", rack=0.0) -> np.ndarray:
        """Exact upright angular velocity per mm of travel (rack fixed), shape (n, 3) or (3,).

        ``frame="body"``: ``w_b`` with ``dR/ds = R [w_b]x``; ``"space"``: ``R w_b``.
        """
        body = _check_frame(frame) == "body"
        t, ts, rs = self._inputs(travel, rack)
        # The order-1 chain state of the travel solve holds every term of the rate; the
        # same operations as :meth:`state` (the same bits) without its second partials.
        _, c = self._theta(ts, rs, state=True)
        w = c.omega * (1.0 / c.d_wheel_center[:, 2])[:, None]  # space frame, rad/mm
        if body:
            w = (np.swapaxes(c.matrix, -1, -2) @ w[..., None])[..., 0]
        w = np.asarray(w, dtype=float)
        return w[0] if t.ndim == 0 else w

    def rack_angular_velocity(self, travel, rack=0.0, frame: str = "body") -> np.ndarray:
        """Exact upright angular velocity per mm of rack (travel fixed), rad/mm."""
        body = _check_frame(frame) == "body"
        st = self.state(travel, rack)
        return st.omega_rack_body if body else st.omega_rack_space

    def angular_acceleration(self, travel, frame: str = "body", rack=0.0) -> np.ndarray:
        """Exact travel derivative of the travel rate vector in ``frame``, rad/mm^2."""
        body = _check_frame(frame) == "body"
        st = self.state(travel, rack)
        return st.alpha_body if body else st.alpha_space

    def wheel_center_velocity(self, travel, rack=0.0) -> np.ndarray:
        """Exact d(wheel centre)/d(travel), dimensionless, vehicle frame (z component 1)."""
        return self.state(travel, rack).wheel_center_velocity

    # ------------------------------------------------------------------ range
    def reachable(self, travel_range, rack_range, samples: int = 41) -> Reach:
        """Whether the rectangle ``travel_range x rack_range`` (mm) is reachable.

        Samples a ``samples x samples`` grid including the four corners and the
        edges: at each point the linkage must assemble with travel monotone in
        the lower-arm angle (the conditions of :meth:`travel_limits`, at that
        rack). A sampled check: a defect between samples closer than the grid
        spacing is not seen. Returns a :class:`Reach`; ``where`` names the
        first failing point, corners first.
        """
        (t0, t1), (r0, r1) = (_pair(travel_range, "travel_range"), _pair(rack_range, "rack_range"))
        lo, hi = self.travel_limits()
        corners = [(t0, r0), (t0, r1), (t1, r0), (t1, r1)]
        tt, rr = np.meshgrid(np.linspace(t0, t1, samples), np.linspace(r0, r1, samples))
        if lo <= t0 and t1 <= hi:
            try:  # the whole sample grid at once; point by point only to locate a failure
                self._theta(tt.ravel(), rr.ravel())
                return Reach(True, None, "")
            except ValueError:
                pass
        for t, r in corners + list(zip(tt.ravel(), rr.ravel(), strict=True)):
            if not lo <= t <= hi:
                return Reach(False, (t, r), f"travel {t:g} mm is outside [{lo:.6g}, {hi:.6g}] mm")
            try:
                self._theta(np.array([t]), np.array([r]))
            except ValueError as err:
                return Reach(False, (float(t), float(r)), str(err))
        return Reach(True, None, "")

    # ------------------------------------------------------------------ alignment
    def _alignment(self, matrix: np.ndarray):
        a = matrix @ self.geometry.spin_axis.astype(matrix.dtype)
        camber = np.degrees(np.arctan2(-a[:, 2], np.hypot(a[:, 0], a[:, 1])))
        toe = np.degrees(np.arctan2(a[:, 0], a[:, 1]))
        return camber, toe

    @property
    def _toe0(self) -> float:
        return float(np.degrees(np.arctan2(self.geometry.spin_axis[0], self.geometry.spin_axis[1])))

    def _angles(self, travel, rack):
        t, ts, rs = self._inputs(travel, rack)
        _, c = self._theta(ts, rs, state=True, fields=("matrix",))
        camber, toe = self._alignment(c.matrix)
        return t.shape, camber.astype(float), toe.astype(float)

    def alignment_deg(self, rotation) -> tuple[np.ndarray, np.ndarray]:
        """Camber and toe (degrees) of the upright at given rotations (e.g. interpolated ones).

        The formulas of :meth:`camber_deg` and :meth:`toe_deg` applied to
        ``rotation`` (a scipy Rotation from the design pose) instead of the
        exact pose; arrays of the rotation's length.
        """
        camber, toe = self._alignment(np.atleast_3d(rotation.as_matrix().reshape(-1, 3, 3)))
        return camber.astype(float), toe.astype(float)

    def camber_deg(self, travel, rack=0.0) -> np.ndarray:
        """Camber angle in degrees (SAE sign; left wheel).

        The wheel spin axis is the design spin axis of the geometry
        (``Geometry.spin_axis``, outboard; ``+y`` when the source gives no
        spindle-axis point) carried by the upright: ``a = R(travel, rack) a0``.
        Camber is the inclination of the wheel plane from vertical,
        ``atan2(-a_z, hypot(a_x, a_y))``: positive when the top of the wheel
        leans outboard, negative camber = top of wheel inward. The design
        value is the geometry's own static camber (0 for ``a0 = +y``).
        """
        shape, camber, _ = self._angles(travel, rack)
        return camber.reshape(shape)

    def toe_deg(self, travel, rack=0.0) -> np.ndarray:
        """Toe angle in degrees, toe-in positive (left wheel).

        With the spin axis ``a`` of :meth:`camber_deg`, toe is the heading of
        the wheel in the ground plane, ``atan2(a_x, a_y)``: positive when the
        front of the wheel points inboard (towards the vehicle centre line).
        The design value is the geometry's own static toe (0 for ``a0 = +y``).
        """
        shape, _, toe = self._angles(travel, rack)
        return toe.reshape(shape)

    def steer_deg(self, travel, rack=0.0) -> np.ndarray:
        """Steer angle in degrees: the wheel's heading change about the vehicle's z axis.

        Measured in the ground plane, not about the kingpin: the design toe
        minus :meth:`toe_deg`, so positive when the front of the wheel turns
        to the left (+z, counter-clockwise seen from above), for the left wheel
        toe-out. Zero at the design pose.
        """
        shape, _, toe = self._angles(travel, rack)
        return (self._toe0 - toe).reshape(shape)


@dataclass(frozen=True)
class Reach:
    """Result of :meth:`SuspensionCorner.reachable`.

    Attributes
    ----------
    ok : bool
        The whole rectangle is reachable (at the samples).
    where : (float, float) or None
        ``(travel, rack)`` in mm of the first point that is not.
    reason : str
        Why it is not (empty when ``ok``).
    """

    ok: bool
    where: tuple | None
    reason: str

    def __bool__(self) -> bool:
        return self.ok


def _finite_1d(value, name) -> np.ndarray:
    """``value`` as a finite float scalar or 1-D array (mm), else ValueError naming ``name``."""
    x = np.asarray(value, dtype=float)
    if x.ndim > 1:
        raise ValueError(f"{name} must be a scalar or 1-D array, got shape {x.shape}")
    flat = np.atleast_1d(x)
    bad = np.flatnonzero(~np.isfinite(flat))
    if bad.size:
        raise ValueError(
            f"{name} must be finite, got {float(flat[bad[0]])!r} at index {int(bad[0])}"
        )
    return x


def _pair(value, name) -> tuple[float, float]:
    try:
        a, b = (float(x) for x in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be two numbers (mm), got {value!r}") from None
    if not (np.isfinite(a) and np.isfinite(b) and a < b):
        raise ValueError(f"{name} must be finite with {name}[0] < {name}[1], got {value!r}")
    return a, b


class DoubleWishbone(SuspensionCorner):
    """Exact kinematics of a double-wishbone corner versus vertical wheel travel.

    Wishbones rotate about their inner-pivot axes, spherical joints at the ball
    joints, a fixed-length tie rod with the steering rack held fixed, rigid
    upright carrying the ball joints, the tie-rod outer point and the wheel
    centre. Driven by the lower-arm angle every step is closed form
    (:mod:`~quatspline.suspension.closed_form`); travel -> angle is a
    bracketed Newton solve to full double precision
    (:mod:`~quatspline.suspension.travel_map`).

    Parameters
    ----------
    geometry : Geometry
        From :func:`~quatspline.suspension.geometry.load_geometry`.

    Raises
    ------
    ValueError
        For a degenerate geometry (coincident pivots, ball joint on its arm
        axis, design pose at a reach limit / dead centre).
    """

    MECHANISM = "double-wishbone"
    LINKAGE = (
        ("upper wishbone", ("upper_arm_front", "upper_ball_joint", "upper_arm_rear")),
        ("lower wishbone", ("lower_arm_front", "lower_ball_joint", "lower_arm_rear")),
        ("tie rod", ("tie_rod_inner", "tie_rod_outer")),
        (
            "upright",
            (
                "lower_ball_joint",
                "upper_ball_joint",
                "tie_rod_outer",
                "lower_ball_joint",
                "wheel_center",
                "upper_ball_joint",
            ),
        ),
    )
    CHASSIS_POINTS = (
        "upper_arm_front",
        "upper_arm_rear",
        "lower_arm_front",
        "lower_arm_rear",
        "tie_rod_inner",
    )
    _CHAIN = ClosedFormChain
    _MOVING = ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "wheel_center")
