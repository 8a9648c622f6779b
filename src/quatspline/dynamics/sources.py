"""Kinematics sources: what the corner's dynamics asks at one travel, behind one interface.

A source has ``name``, ``travel_limits`` (mm, closed) and is called with one
travel ``s`` (mm, a Python float) to give a
:data:`~quatspline.suspension.point_chain.PointJet`: the wheel centre ``c``
(mm) with ``c'`` (mm/mm) and ``c''`` (1/mm), the upright's scalar-last
quaternion ``q`` (rotation from the design pose), its body-frame angular
velocity per mm ``w`` (``dR/ds = R [w]x``, rad/mm) and ``w'`` (rad/mm^2).

* :class:`ExactKinematics`: the closed form at one point on Python floats
  (:class:`~quatspline.suspension.point_chain.PointKinematics`), the reference
  of the study;
* :class:`ReferenceKinematics`: the vectorised closed form
  (:meth:`SuspensionCorner.state`, extended precision), slow; for tests;
* :class:`TableKinematics`: a fitted table,
  :class:`~quatspline.pose.PoseSpline` (orientation and wheel centre), by its
  scalar fast path :meth:`~quatspline.pose.PoseSpline.point_jet`.
"""

from __future__ import annotations

import numpy as np

from quatspline.suspension.point_chain import PointJet, PointKinematics

__all__ = ["ExactKinematics", "PointJet", "ReferenceKinematics", "TableKinematics"]


def _tuple(a) -> tuple:
    return tuple(float(x) for x in a)


class ExactKinematics(PointKinematics):
    """The exact kinematics of a suspension model, one travel at a time (fast).

    Parameters
    ----------
    model : SuspensionCorner
        E.g. ``quatspline.suspension.load_model("configs/suspension/hmmwv_front.yaml")``.
    """

    name = "exact"


class ReferenceKinematics:
    """The exact kinematics by the vectorised model (:meth:`SuspensionCorner.state`).

    The same numbers as :class:`ExactKinematics` to ~1e-13 relative (tested),
    at ~10 ms per call: for checks, not runs.

    Parameters
    ----------
    model : SuspensionCorner
        An exact model (:func:`quatspline.suspension.load_model`).
    """

    name = "exact-reference"

    def __init__(self, model):
        self.model = model
        self.travel_limits = tuple(float(x) for x in model.travel_limits())

    def __call__(self, travel: float) -> PointJet:
        """The jet at ``travel`` (mm)."""
        st = self.model.state(travel)
        return PointJet(
            float(st.travel),
            _tuple(st.wheel_center),
            _tuple(st.wheel_center_velocity),
            _tuple(st.wheel_center_acceleration),
            _tuple(st.rotation.as_quat()),
            _tuple(st.omega_body),
            _tuple(st.alpha_body),
        )


class TableKinematics:
    """A table's kinematics: a :class:`~quatspline.pose.PoseSpline` with wheel-centre positions.

    Parameters
    ----------
    pose : PoseSpline
        Fitted or loaded (``PoseSpline.load(path)``); must carry positions.
    name : str
        Label of the table (e.g. ``"paper-n33"``); the source's :attr:`name`
        is ``"table:" + name``.

    Notes
    -----
    ``travel_limits`` is the table's data range; a query outside it is a
    ``ValueError`` (the pose spline's), and the integrator names the time.
    """

    def __init__(self, pose, name: str = "table"):
        if not pose.has_position:
            raise ValueError(f"table {name!r}: the pose spline has no wheel-centre positions")
        self.pose = pose
        self.name = f"table:{name}"
        t = pose.times
        self.travel_limits = (float(t[0]), float(t[-1]))

    @classmethod
    def from_model(cls, model, travel, boundary: str = "paper", name: str | None = None):
        """A table of ``model``'s exact poses at ``travel`` (mm, increasing), fitted.

        ``boundary`` as :class:`~quatspline.pose.PoseSpline`; ``clamped`` takes
        the exact body rates and wheel-centre velocities at the ends. Name
        default ``"{boundary}-n{len(travel)}"``.
        """
        from quatspline.pose import PoseSpline

        t = np.asarray(travel, dtype=float)
        st = model.state(t)
        extra = {}
        if boundary == "clamped":
            extra = dict(
                start_rate=st.omega_body[0], end_rate=st.omega_body[-1],
                start_velocity=st.wheel_center_velocity[0],
                end_velocity=st.wheel_center_velocity[-1],
            )  # fmt: skip
        pose = PoseSpline(t, st.rotation, st.wheel_center, boundary=boundary, **extra)
        return cls(pose, name or f"{boundary}-n{t.size}")

    def __call__(self, travel: float) -> PointJet:
        """The jet at ``travel`` (mm)."""
        q, w, a, c, v, acc = self.pose.point_jet(travel)
        return PointJet(travel, tuple(c), tuple(v), tuple(acc), tuple(q), tuple(w), tuple(a))
