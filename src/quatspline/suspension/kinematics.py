"""Exact double-wishbone kinematics as a function of vertical wheel travel.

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
* Branch: the assembly mode of the design pose (see
  :mod:`quatspline.suspension.closed_form`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from quatspline.suspension.closed_form import ClosedFormChain
from quatspline.suspension.geometry import HARDPOINTS, Geometry
from quatspline.suspension.travel_map import TravelMap

__all__ = ["DoubleWishbone", "Pose", "State"]

_MOVING = ("lower_ball_joint", "upper_ball_joint", "tie_rod_outer", "wheel_center")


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
        All hardpoints (names of :data:`~quatspline.suspension.geometry.HARDPOINTS`)
        in mm, shape (n, 3) or (3,); chassis-fixed ones are repeated.
    lower_arm_angle : ndarray, shape (n,) or ()
        Lower-arm rotation from design in rad (about rear -> front pivot axis).
    """

    travel: np.ndarray
    rotation: Rotation
    wheel_center: np.ndarray
    points: Mapping[str, np.ndarray]
    lower_arm_angle: np.ndarray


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
    camber_deg, toe_deg : ndarray, shape (n,) or ()
        See :meth:`DoubleWishbone.camber_deg` and :meth:`DoubleWishbone.toe_deg`.
    """

    omega_body: np.ndarray = None
    omega_space: np.ndarray = None
    alpha_body: np.ndarray = None
    alpha_space: np.ndarray = None
    wheel_center_velocity: np.ndarray = None
    camber_deg: np.ndarray = None
    toe_deg: np.ndarray = None


def _check_frame(frame: str) -> str:
    if frame not in ("body", "space"):
        raise ValueError(f"frame must be 'body' or 'space', got {frame!r}")
    return frame


class DoubleWishbone:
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

    #: Polylines to draw the linkage: (label, hardpoint names in order), for
    #: drawings that know no model (e.g. :mod:`quatspline.study.recording`).
    LINKAGE: tuple[tuple[str, tuple[str, ...]], ...] = (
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
    #: Chassis-fixed hardpoints (pivots), names of ``pose(...).points``.
    CHASSIS_POINTS: tuple[str, ...] = (
        "upper_arm_front",
        "upper_arm_rear",
        "lower_arm_front",
        "lower_arm_rear",
        "tie_rod_inner",
    )

    def __init__(self, geometry: Geometry):
        self.geometry = geometry
        self._chain = ClosedFormChain(geometry)
        self._map = TravelMap(self._chain)

    def __repr__(self) -> str:
        lo, hi = self.travel_limits()
        return f"DoubleWishbone({self.geometry.name!r}, travel {lo:.3f}..{hi:.3f} mm)"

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
        t = np.asarray(travel, dtype=float)
        if t.ndim > 1:
            raise ValueError(f"travel must be a scalar or 1-D array, got shape {t.shape}")
        flat = np.atleast_1d(t)
        bad = np.flatnonzero(~np.isfinite(flat))
        if bad.size:
            raise ValueError(
                f"travel must be finite, got {float(flat[bad[0]])!r} at index {int(bad[0])}"
            )
        lo, hi = self.travel_limits()
        out = np.flatnonzero((flat < lo) | (flat > hi))
        if out.size:
            raise ValueError(
                f"travel {float(flat[out[0]])!r} mm is outside the reachable range "
                f"[{lo:.6f}, {hi:.6f}] mm of geometry {self.geometry.name!r}"
            )
        return t

    def lower_arm_angle(self, travel) -> np.ndarray:
        """Lower-arm angle in rad (right-handed about rear -> front pivot axis) at ``travel`` mm."""
        t = self._travel(travel)
        th = self._map.theta(np.atleast_1d(t))
        return th.astype(float).reshape(t.shape)

    # ------------------------------------------------------------------ evaluation
    def state(self, travel) -> State:
        """Pose, exact rates, wheel-centre velocity, camber and toe at ``travel`` (mm).

        Vectorised: a scalar gives unbatched fields, a 1-D array batched ones.
        """
        t = self._travel(travel)
        ts = np.atleast_1d(t)
        th = self._map.theta(ts)
        c = self._chain.evaluate(th, order=2)
        # chain rule: theta_s = 1/s', theta_ss = -s''/s'^3
        th_s = 1.0 / c.d_travel
        th_ss = -c.dd_travel * th_s**3
        w_s = c.omega * th_s[:, None]
        a_s = c.alpha * (th_s**2)[:, None] + c.omega * th_ss[:, None]
        mt = np.swapaxes(c.matrix, -1, -2)
        w_b = (mt @ w_s[..., None])[..., 0]
        a_b = (mt @ a_s[..., None])[..., 0]
        camber, toe = self._alignment(c.matrix)
        pose = self._pose_from_chain(ts, c)
        fields = {
            "omega_body": w_b,
            "omega_space": w_s,
            "alpha_body": a_b,
            "alpha_space": a_s,
            "wheel_center_velocity": c.d_wheel_center * th_s[:, None],
            "camber_deg": camber,
            "toe_deg": toe,
        }
        fields = {k: np.asarray(v, dtype=float) for k, v in fields.items()}
        return self._finish(t, State, pose, fields)

    def pose(self, travel) -> Pose:
        """Upright rotation, wheel centre and all hardpoints at ``travel`` (mm), vectorised."""
        t = self._travel(travel)
        ts = np.atleast_1d(t)
        c = self._chain.evaluate(self._map.theta(ts), order=0)
        return self._finish(t, Pose, self._pose_from_chain(ts, c), {})

    def _pose_from_chain(self, ts, c) -> dict:
        pts = {}
        for k in HARDPOINTS:
            if k in _MOVING:
                pts[k] = getattr(c, k).astype(float)
            else:
                pts[k] = np.broadcast_to(self.geometry[k], (ts.size, 3)).copy()
        return {
            "travel": ts.astype(float),
            "rotation": Rotation.from_quat(c.quat.astype(float)),
            "wheel_center": pts["wheel_center"],
            "points": pts,
            "lower_arm_angle": c.theta.astype(float),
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

    def angular_velocity(self, travel, frame: str = "body") -> np.ndarray:
        """Exact upright angular velocity in rad/mm, shape (n, 3) or (3,).

        ``frame="body"``: ``w_b`` with ``dR/ds = R [w_b]x``; ``"space"``: ``R w_b``.
        """
        body = _check_frame(frame) == "body"
        st = self.state(travel)
        return st.omega_body if body else st.omega_space

    def angular_acceleration(self, travel, frame: str = "body") -> np.ndarray:
        """Exact derivative of the angular velocity vector in ``frame``, rad/mm^2."""
        body = _check_frame(frame) == "body"
        st = self.state(travel)
        return st.alpha_body if body else st.alpha_space

    def wheel_center_velocity(self, travel) -> np.ndarray:
        """Exact d(wheel centre)/d(travel), dimensionless, vehicle frame (z component 1)."""
        return self.state(travel).wheel_center_velocity

    # ------------------------------------------------------------------ alignment
    def _alignment(self, matrix: np.ndarray):
        a = matrix @ self.geometry.spin_axis.astype(matrix.dtype)
        camber = np.degrees(np.arctan2(-a[:, 2], np.hypot(a[:, 0], a[:, 1])))
        toe = np.degrees(np.arctan2(a[:, 0], a[:, 1]))
        return camber, toe

    def camber_deg(self, travel) -> np.ndarray:
        """Camber angle in degrees (SAE sign; left wheel).

        The wheel spin axis is the design spin axis of the geometry
        (``Geometry.spin_axis``, outboard; ``+y`` when the source gives no
        spindle-axis point) carried by the upright: ``a = R(travel) a0``.
        Camber is the inclination of the wheel plane from vertical,
        ``atan2(-a_z, hypot(a_x, a_y))``: positive when the top of the wheel
        leans outboard, negative camber = top of wheel inward. The design
        value is the geometry's own static camber (0 for ``a0 = +y``).
        """
        t = self._travel(travel)
        c = self._chain.evaluate(self._map.theta(np.atleast_1d(t)), order=0)
        return self._alignment(c.matrix)[0].astype(float).reshape(t.shape)

    def toe_deg(self, travel) -> np.ndarray:
        """Toe angle in degrees, toe-in positive (left wheel).

        With the spin axis ``a`` of :meth:`camber_deg`, toe is the heading of
        the wheel in the ground plane, ``atan2(a_x, a_y)``: positive when the
        front of the wheel points inboard (towards the vehicle centre line).
        The design value is the geometry's own static toe (0 for ``a0 = +y``).
        """
        t = self._travel(travel)
        c = self._chain.evaluate(self._map.theta(np.atleast_1d(t)), order=0)
        return self._alignment(c.matrix)[1].astype(float).reshape(t.shape)
