r"""Peer interpolators: what a user would use instead of the paper's curve.

Each peer is fitted to the same data points (travel in mm, rotations) as the
paper's spline and returned as an :class:`Interpolant`, a callable
``f(travel) -> Rotation`` with a ``name`` and a ``boundary`` label, so studies
can compare all methods with the same truth and the same :math:`\theta_e`.

Peers (:data:`PEERS`):

``"scipy-rotationspline"``
    :class:`scipy.spatial.transform.RotationSpline`: C2, non-uniform times,
    cubic rotation vectors per segment; end angular rates are the first and
    last chord rates (boundary label ``"chord-rate"``).
``"scipy-slerp"``
    :class:`scipy.spatial.transform.Slerp`: piecewise geodesic, C0
    (``"none"``).
``"squad"``
    :func:`quaternion.squad` of numpy-quaternion (a well-kept library, not a
    hand-written copy): C1, non-uniform tangents; at the ends the library
    sets the inner quadrangle points to the end data points
    (``"endpoint-controls"``).
``"quat-cubic"``
    Component-wise :class:`scipy.interpolate.CubicSpline` (not-a-knot) of the
    quaternion after making signs continuous (``q_i . q_{i-1} >= 0``),
    renormalised after evaluation (``"not-a-knot"``).
``"rotvec-cubic-natural"``, ``"rotvec-cubic-not-a-knot"``
    :class:`~scipy.interpolate.CubicSpline` of the rotation vector
    ``v_i = log(Q_0^{-1} Q_i)`` (body frame, relative to the first data
    point), unwrapped to be continuous, with ``bc_type`` ``"natural"`` or
    ``"not-a-knot"``; ``R(t) = Q_0 exp(v(t))``.

Conventions: rotations at the API are :class:`~scipy.spatial.transform.Rotation`;
raw quaternion arrays are scalar-last ``(x, y, z, w)``. numpy-quaternion is
scalar-FIRST ``(w, x, y, z)``; the SQUAD peer converts explicitly in
:func:`_to_wxyz` and :func:`_from_wxyz` and nowhere else. Travel in mm,
angles in rad. Queries outside the data range raise ValueError (no peer
extrapolates). Evaluation is vectorised over query points.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline, Slerp

from quatspline.rotations import validation
from quatspline.rotations.quaternion import continuous_signs

__all__ = ["PEERS", "PEER_BOUNDARIES", "Interpolant", "fit_peer", "continuous_signs"]

PEERS = (
    "scipy-rotationspline",
    "scipy-slerp",
    "squad",
    "quat-cubic",
    "rotvec-cubic-natural",
    "rotvec-cubic-not-a-knot",
)

#: End-condition label of each peer (what holds at the ends, see the module docstring).
PEER_BOUNDARIES = {
    "scipy-rotationspline": "chord-rate",
    "scipy-slerp": "none",
    "squad": "endpoint-controls",
    "quat-cubic": "not-a-knot",
    "rotvec-cubic-natural": "natural",
    "rotvec-cubic-not-a-knot": "not-a-knot",
}


class Interpolant:
    """A fitted interpolator: callable ``f(travel) -> Rotation``.

    Parameters
    ----------
    name : str
        Method name (a peer name or ``"quatspline"``).
    boundary : str
        End-condition label.
    travel : ndarray, shape (n,)
        Data travels (mm); queries must lie in ``[travel[0], travel[-1]]``.
    evaluate : callable
        ``evaluate(t)`` for a 1-D float array ``t`` inside the range, returning
        a Rotation of ``len(t)``.
    impl : object, optional
        The underlying fitted object (e.g. the QuaternionBSpline), for
        diagnostics.
    """

    def __init__(
        self,
        name: str,
        boundary: str,
        travel: np.ndarray,
        evaluate: Callable[[np.ndarray], Rotation],
        impl=None,
    ):
        self.name = name
        self.boundary = boundary
        self.travel = np.asarray(travel, dtype=float)
        self.impl = impl
        self._evaluate = evaluate

    def __repr__(self) -> str:
        return f"Interpolant({self.name!r}, boundary={self.boundary!r}, n={self.travel.size})"

    def __call__(self, travel) -> Rotation:
        """Rotations at ``travel`` (mm): a Rotation of ``len(travel)``, single for a scalar."""
        t = validation.query_times(travel, self.travel[0], self.travel[-1], extrapolate=False)
        scalar = t.ndim == 0
        rot = self._evaluate(np.atleast_1d(t))
        return rot[0] if scalar else rot


def _to_wxyz(quat_xyzw: np.ndarray) -> np.ndarray:
    """Scalar-last (x, y, z, w) -> scalar-first (w, x, y, z), for numpy-quaternion."""
    return np.asarray(quat_xyzw)[..., [3, 0, 1, 2]]


def _from_wxyz(quat_wxyz: np.ndarray) -> np.ndarray:
    """Scalar-first (w, x, y, z) from numpy-quaternion -> scalar-last (x, y, z, w)."""
    return np.asarray(quat_wxyz)[..., [1, 2, 3, 0]]


def _unwrapped_rotvecs(rel: Rotation) -> np.ndarray:
    """Rotation vectors of ``rel`` made continuous along the sequence.

    ``v`` and ``v + 2 pi k v/|v|`` are the same rotation; each vector is
    replaced by the equivalent one (k in -2..2) closest to its predecessor,
    so a path crossing pi rad does not jump. A loop over data points only.
    """
    v = rel.as_rotvec()
    angle = np.linalg.norm(v, axis=1)
    axis = np.divide(v, angle[:, None], out=np.zeros_like(v), where=angle[:, None] > 0)
    shifts = 2.0 * np.pi * np.arange(-2, 3)
    out = v.copy()
    for i in range(1, len(v)):
        if angle[i] == 0.0:
            continue
        cand = v[i] + shifts[:, None] * axis[i]
        out[i] = cand[np.argmin(np.linalg.norm(cand - out[i - 1], axis=1))]
    return out


def _squad(t: np.ndarray, q: np.ndarray):
    import quaternion  # numpy-quaternion; optional dependency of the study

    r_in = quaternion.from_float_array(_to_wxyz(continuous_signs(q)))

    def evaluate(tq):
        r_out = quaternion.squad(r_in, t, tq)
        return Rotation.from_quat(_from_wxyz(quaternion.as_float_array(r_out)))

    return evaluate, None


def _quat_cubic(t: np.ndarray, q: np.ndarray):
    spline = CubicSpline(t, continuous_signs(q), axis=0, bc_type="not-a-knot")

    def evaluate(tq):
        # Rotation.from_quat renormalises each interpolated quaternion.
        return Rotation.from_quat(spline(tq))

    return evaluate, spline


def _rotvec_cubic(t: np.ndarray, q: np.ndarray, bc_type: str):
    data = Rotation.from_quat(q)
    first = data[0]
    v = _unwrapped_rotvecs(first.inv() * data)
    spline = CubicSpline(t, v, axis=0, bc_type=bc_type)

    def evaluate(tq):
        return first * Rotation.from_rotvec(spline(tq))

    return evaluate, spline


def fit_peer(name: str, travel, rotations) -> Interpolant:
    """Fit the peer interpolator ``name`` to data points.

    Parameters
    ----------
    name : str
        One of :data:`PEERS`.
    travel : array_like, shape (n,)
        Strictly increasing data travels (mm), n >= 2 (n >= 4 for the
        not-a-knot peers to be genuinely cubic).
    rotations : Rotation or array_like, shape (n, 4)
        Data rotations; arrays are scalar-last quaternions. Signs are free:
        ``q`` and ``-q`` give the same interpolant.

    Returns
    -------
    Interpolant
        ``f(travel) -> Rotation`` with ``f.name == name`` and
        ``f.boundary == PEER_BOUNDARIES[name]``.

    Raises
    ------
    ValueError
        For an unknown ``name`` (the message lists the valid names) or bad data.
    """
    validation.choice(name, PEERS, "peer")
    t = validation.times_array(travel, 2, "travel")
    q = validation.quaternions(rotations, t.size)
    # scipy peers get the caller's Rotation itself, so they equal direct calls bit for bit
    rot = rotations if isinstance(rotations, Rotation) else Rotation.from_quat(q)
    if name == "scipy-rotationspline":
        impl = RotationSpline(t, rot)
        evaluate = impl
    elif name == "scipy-slerp":
        impl = Slerp(t, rot)
        evaluate = impl
    elif name == "squad":
        evaluate, impl = _squad(t, q)
    elif name == "quat-cubic":
        evaluate, impl = _quat_cubic(t, q)
    else:
        evaluate, impl = _rotvec_cubic(t, q, name.removeprefix("rotvec-cubic-"))
    return Interpolant(name, PEER_BOUNDARIES[name], t, evaluate, impl)
