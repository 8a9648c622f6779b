"""Exact double-wishbone ground truth: upright orientation versus vertical wheel travel.

Independent of the spline code. Geometry files live in ``configs/suspension/``.

>>> from quatspline.suspension import load_geometry, DoubleWishbone
>>> m = DoubleWishbone(load_geometry("configs/suspension/hmmwv_front.yaml"))  # doctest: +SKIP
>>> p = m.pose([-80.0, 0.0, 80.0])  # doctest: +SKIP
"""

from quatspline.suspension.geometry import HARDPOINTS, Geometry, load_geometry
from quatspline.suspension.kinematics import DoubleWishbone, Pose, State

__all__ = ["HARDPOINTS", "DoubleWishbone", "Geometry", "Pose", "State", "load_geometry"]
