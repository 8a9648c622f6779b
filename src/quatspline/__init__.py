"""quatspline: non-uniform C2 quaternion B-spline interpolation for vehicle kinematics.

Conventions used throughout the package:

* rotations at the API are :class:`scipy.spatial.transform.Rotation`; raw
  quaternion arrays are scalar-last ``(x, y, z, w)`` like scipy and rerun;
* angular rates are in rad per unit of the spline parameter (rad/mm when the
  parameter is wheel travel in mm), in the body frame unless ``frame="space"``;
* angles between rotations use ``2 * atan2(|v|, |w|)`` of the relative quaternion.
"""

from quatspline.errors import ConvergenceError, CurveWarning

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


def __getattr__(name):
    # The curves and metrics load on first use, so that ``import quatspline.study.steps``
    # (every pipeline job) does not pay for scipy unless its step needs it. The imports
    # are written out: the study's source graph (quatspline.study.sources) reads them.
    if name == "QuaternionBSpline":
        from quatspline.spline import QuaternionBSpline as value
    elif name == "QuaternionSurface":
        from quatspline.surface import QuaternionSurface as value
    elif name in ("angle_between", "rotation_angle", "successive_angles"):
        from quatspline import metrics

        value = getattr(metrics, name)
    else:
        raise AttributeError(f"module 'quatspline' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
