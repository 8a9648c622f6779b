"""quatspline: non-uniform C2 quaternion B-spline interpolation for vehicle kinematics.

Conventions used throughout the package:

* rotations at the API are :class:`scipy.spatial.transform.Rotation`; raw
  quaternion arrays are scalar-last ``(x, y, z, w)`` like scipy and rerun;
* angular rates are in rad per unit of the spline parameter (rad/mm when the
  parameter is wheel travel in mm), in the body frame unless ``frame="space"``;
* angles between rotations use ``2 * atan2(|v|, |w|)`` of the relative quaternion.
"""

from quatspline.errors import ConvergenceError, CurveWarning
from quatspline.metrics import angle_between, rotation_angle, successive_angles
from quatspline.spline import QuaternionBSpline
from quatspline.surface import QuaternionSurface

__all__ = [
    "ConvergenceError",
    "CurveWarning",
    "QuaternionBSpline",
    "QuaternionSurface",
    "angle_between",
    "rotation_angle",
    "successive_angles",
]
__version__ = "0.1.0"
