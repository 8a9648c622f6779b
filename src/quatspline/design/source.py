"""The orientation source a table is designed for: validated calls and end rates.

A *source* is any callable mapping a 1-D array of travels (mm) to the
orientations there: a :class:`scipy.spatial.transform.Rotation` of the same
length, or an array of scalar-last quaternions ``(x, y, z, w)`` of shape
``(N, 4)``. For a suspension model: ``model.rotation``.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

__all__ = ["Source", "check_range", "check_tolerance"]

# One-sided 5-point derivative weights, f'(0) ~ sum(w_k f(k d)) / d, error O(d^4).
_ONE_SIDED = np.array([-25.0, 48.0, -36.0, 16.0, -3.0]) / 12.0
_RATE_STEP = 1e-3  # difference step as a fraction of the travel range


def check_tolerance(tol) -> float:
    """``tol`` as a positive finite float (rad), else ValueError."""
    try:
        value = float(tol)
    except (TypeError, ValueError):
        raise ValueError(f"tol must be a positive number of rad, got {tol!r}") from None
    if not (np.isfinite(value) and value > 0.0):
        raise ValueError(f"tol must be a positive finite number of rad, got {tol!r}")
    return value


def check_range(travel_range) -> tuple[float, float]:
    """``(t0, t1)`` as finite floats with ``t0 < t1`` (mm), else ValueError."""
    try:
        t0, t1 = (float(x) for x in travel_range)
    except (TypeError, ValueError):
        raise ValueError(f"travel range must be two numbers (mm), got {travel_range!r}") from None
    if not (np.isfinite(t0) and np.isfinite(t1) and t0 < t1):
        raise ValueError(f"travel range must be finite with t0 < t1, got ({t0!r}, {t1!r})")
    return t0, t1


class Source:
    """A validated orientation source on ``[t0, t1]`` (travel in mm).

    Parameters
    ----------
    function : callable
        ``function(travel) -> Rotation`` (or ``(N, 4)`` scalar-last quaternions)
        for a 1-D float array ``travel``.
    travel_range : (float, float)
        ``(t0, t1)`` in mm; the source is called on this closed interval only.
    rate : callable, optional
        ``rate(travel) -> (N, 3)`` body-frame angular velocity in rad/mm
        (``dR/dt = R [w]x``, as :meth:`DoubleWishbone.angular_velocity`). Only the
        clamped end condition uses it; without it the end rates are one-sided
        5-point differences of the source (step 1e-3 of the range, truncation
        O(step^4), far below the errors designed for).

    Raises
    ------
    ValueError
        If the source cannot be evaluated at ``t0`` and ``t1`` (for example a
        range outside a suspension's reach) or returns the wrong shape.
    """

    def __init__(self, function, travel_range, rate=None):
        if not callable(function):
            raise ValueError(
                f"source must be callable (travel array -> Rotation), got {function!r}"
            )
        if rate is not None and not callable(rate):
            raise ValueError(f"rate must be callable (travel array -> (N, 3)), got {rate!r}")
        self.t0, self.t1 = check_range(travel_range)
        self._function, self._rate = function, rate
        self.calls = 0  # travel values evaluated so far
        self.quat(np.array([self.t0, 0.5 * (self.t0 + self.t1), self.t1]))

    def quat(self, travel) -> np.ndarray:
        """Unit scalar-last quaternions ``(N, 4)`` of the source at ``travel`` (mm)."""
        t = np.asarray(travel, dtype=float).reshape(-1)
        try:
            out = self._function(t)
        except Exception as exc:  # noqa: BLE001 - any failure means the range is not reachable
            raise ValueError(
                f"the source cannot be evaluated on the travel range [{self.t0:g}, {self.t1:g}] "
                f"mm: {type(exc).__name__}: {exc}"
            ) from exc
        q = out.as_quat() if isinstance(out, Rotation) else np.asarray(out, dtype=float)
        if q.shape != (t.size, 4):
            raise ValueError(
                f"the source returned shape {q.shape} for {t.size} travel values; expected a "
                f"Rotation of length {t.size} or an array of shape ({t.size}, 4) (x, y, z, w)"
            )
        norm = np.linalg.norm(q, axis=1)
        if not np.all(np.isfinite(q)) or np.any(norm == 0.0):
            raise ValueError("the source returned non-finite or zero quaternions")
        self.calls += t.size
        return q / norm[:, None]

    def rotation(self, travel) -> Rotation:
        """The source as a Rotation at ``travel`` (mm)."""
        return Rotation.from_quat(self.quat(travel))

    def end_rates(self) -> tuple[np.ndarray, np.ndarray]:
        """Body-frame angular velocities (rad/mm) at ``t0`` and ``t1``."""
        if self._rate is not None:
            w = np.asarray(self._rate(np.array([self.t0, self.t1])), dtype=float)
            if w.shape != (2, 3) or not np.all(np.isfinite(w)):
                raise ValueError(
                    f"rate returned shape {w.shape} (or non-finite values) for 2 travel values; "
                    "expected a finite (2, 3) array of body-frame rates in rad/mm"
                )
            return w[0].copy(), w[1].copy()
        d = _RATE_STEP * (self.t1 - self.t0)
        k = np.arange(5)
        rates = []
        for end, sign in ((self.t0, 1.0), (self.t1, -1.0)):
            r = self.rotation(end + sign * d * k)
            phi = (r[0].inv() * r).as_rotvec()  # log(R0^-1 R(s)), derivative w_b at s = 0
            rates.append(sign * (_ONE_SIDED @ phi) / d)
        return rates[0], rates[1]
