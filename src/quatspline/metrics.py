"""Angle metrics between rotations, accurate down to machine precision.

The angle of a rotation with unit quaternion ``(v, w)`` (vector part ``v``,
scalar part ``w``) is ``2 * atan2(|v|, |w|)``. Unlike ``2 * arccos(|w|)`` or
``arccos`` of a dot product, it keeps full relative precision for angles far
below 1e-8 rad, which is where the interpolation errors of this project live.
All angles are in radians.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = ["angle_between", "rotation_angle", "successive_angles"]


def rotation_angle(quat_xyzw: np.ndarray) -> np.ndarray:
    """Rotation angle in [0, pi] of scalar-last quaternions of any norm.

    Parameters
    ----------
    quat_xyzw : array_like, shape (..., 4)
        Quaternions in scalar-last order (x, y, z, w), like scipy.

    Returns
    -------
    ndarray, shape (...)
        ``2 * atan2(|v|, |w|)`` in rad; ``q`` and ``-q`` give the same angle.
    """
    q = np.asarray(quat_xyzw, dtype=float)
    return 2.0 * np.arctan2(np.linalg.norm(q[..., :3], axis=-1), np.abs(q[..., 3]))


def angle_between(a: Rotation, b: Rotation) -> np.ndarray:
    """Angle in rad of the relative rotation ``a^-1 b`` (elementwise or broadcast).

    Parameters
    ----------
    a, b : scipy.spatial.transform.Rotation
        Rotations of equal length, or one of them single.

    Returns
    -------
    ndarray
        Angles in [0, pi]; a 0-d array when both inputs are single rotations.
    """
    return rotation_angle((a.inv() * b).as_quat())


def successive_angles(rotations: Rotation) -> np.ndarray:
    """Angles in rad between neighbouring rotations, ``angle(R_i, R_{i+1})``.

    Returns an array of length ``len(rotations) - 1``.
    """
    return angle_between(rotations[:-1], rotations[1:])
