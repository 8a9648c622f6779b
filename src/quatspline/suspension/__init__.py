"""Exact double-wishbone ground truth: upright orientation versus vertical wheel travel.

Independent of the spline code. Geometry files live in ``configs/suspension/``.

Modules: :mod:`.geometry` (YAML loading, validation, units),
:mod:`.closed_form` (the chain driven by the lower-arm angle, exact
derivatives), :mod:`.travel_map` (reachable range, travel -> angle),
:mod:`.kinematics` (:class:`DoubleWishbone`, the public API),
:mod:`.sampling` (reference data products) and :mod:`.newton_check`
(independent Newton formulation, for validation).

>>> from quatspline.suspension import load_geometry, DoubleWishbone
>>> m = DoubleWishbone(load_geometry("configs/suspension/hmmwv_front.yaml"))  # doctest: +SKIP
>>> p = m.pose([-80.0, 0.0, 80.0])  # doctest: +SKIP
"""

from quatspline.suspension.closed_form import EXTENDED
from quatspline.suspension.geometry import HARDPOINTS, Geometry, load_geometry
from quatspline.suspension.kinematics import DoubleWishbone, Pose, State
from quatspline.suspension.sampling import (
    constant_angle_travel,
    datapoints_table,
    truth_table,
    uniform_travel,
)

__all__ = [
    "EXTENDED",
    "HARDPOINTS",
    "DoubleWishbone",
    "Geometry",
    "Pose",
    "State",
    "constant_angle_travel",
    "datapoints_table",
    "load_geometry",
    "truth_table",
    "uniform_travel",
]
