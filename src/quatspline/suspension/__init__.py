"""Exact suspension ground truth: upright orientation versus vertical wheel travel.

Independent of the spline code. Geometry files live in ``configs/suspension/``.

Modules: :mod:`.geometry` (YAML loading, validation, units),
:mod:`.closed_form` (the chain driven by the lower-arm angle, exact
derivatives), :mod:`.travel_map` (reachable range, travel -> angle),
:mod:`.kinematics` (:class:`DoubleWishbone`, the public API),
:mod:`.macpherson` (:class:`MacPhersonStrut`, the second mechanism),
:mod:`.models` (:func:`model_for`, :func:`load_model`: the class from ``type:``),
:mod:`.sampling` (reference data products) and :mod:`.newton_check`
(independent Newton formulation, for validation).

>>> from quatspline.suspension import load_geometry, DoubleWishbone
>>> m = DoubleWishbone(load_geometry("configs/suspension/hmmwv_front.yaml"))  # doctest: +SKIP
>>> p = m.pose([-80.0, 0.0, 80.0])  # doctest: +SKIP
"""

from quatspline.suspension.closed_form import EXTENDED
from quatspline.suspension.geometry import (
    HARDPOINTS,
    HARDPOINTS_BY_TYPE,
    MACPHERSON_HARDPOINTS,
    MECHANISM_TYPES,
    Geometry,
    load_geometry,
)
from quatspline.suspension.kinematics import DoubleWishbone, Pose, State, SuspensionCorner
from quatspline.suspension.macpherson import MacPhersonStrut
from quatspline.suspension.models import MODEL_CLASSES, load_model, model_for
from quatspline.suspension.sampling import (
    constant_angle_travel,
    datapoints_table,
    truth_table,
    uniform_travel,
)

__all__ = [
    "EXTENDED",
    "HARDPOINTS",
    "HARDPOINTS_BY_TYPE",
    "MACPHERSON_HARDPOINTS",
    "MECHANISM_TYPES",
    "MODEL_CLASSES",
    "DoubleWishbone",
    "Geometry",
    "MacPhersonStrut",
    "Pose",
    "State",
    "SuspensionCorner",
    "constant_angle_travel",
    "datapoints_table",
    "load_geometry",
    "load_model",
    "model_for",
    "truth_table",
    "uniform_travel",
]
