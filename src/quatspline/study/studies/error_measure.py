r"""The paper's error measure.

:math:`\theta_e = \angle(R_{exact}, R_{interp}) / \bar\theta`, with
:math:`\bar\theta` the mean angle between successive data points (the nearly
constant :math:`\theta` of the paper's Fig. 2). Angles via ``2 atan2(|v|, |w|)``.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from quatspline.metrics import angle_between, successive_angles

__all__ = ["mean_spacing_angle", "theta_e", "interior_mask"]


def mean_spacing_angle(data_rotations: Rotation) -> float:
    """Mean angle (rad) between successive data rotations."""
    return float(np.mean(successive_angles(data_rotations)))


def theta_e(exact: Rotation, interpolated: Rotation, data_rotations: Rotation) -> np.ndarray:
    """Relative interpolation error at each sample (dimensionless)."""
    return angle_between(exact, interpolated) / mean_spacing_angle(data_rotations)


def interior_mask(travel, data_travel, first: int = 3, last_from_end: int = 4) -> np.ndarray:
    """Samples between data point ``first`` and data point ``n - last_from_end``.

    With the defaults (3, 4) this excludes the first and last k = 4 data
    intervals' points of the paper ("outside the first and last k data points").
    """
    data_travel = np.asarray(data_travel)
    lo, hi = data_travel[first], data_travel[data_travel.size - last_from_end]
    travel = np.asarray(travel)
    return (travel >= lo) & (travel <= hi)
