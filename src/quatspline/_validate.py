"""Input checks shared by the public API: each failure is a ValueError naming the problem."""

from __future__ import annotations

import numbers

import numpy as np
from scipy.spatial.transform import Rotation


def times_array(times, min_points: int, what: str = "times") -> np.ndarray:
    """Strictly increasing, finite 1-D float array of at least ``min_points``."""
    t = np.asarray(times, dtype=float)
    if t.ndim != 1:
        raise ValueError(f"{what} must be 1-D, got shape {t.shape}")
    if t.size < min_points:
        raise ValueError(f"{what} needs at least {min_points} points, got {t.size}")
    if not np.all(np.isfinite(t)):
        raise ValueError(
            f"{what} contain NaN or inf at index {int(np.flatnonzero(~np.isfinite(t))[0])}"
        )
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        k = int(bad[0])
        raise ValueError(
            f"{what} must be strictly increasing: "
            f"{what}[{k}]={float(t[k])!r} >= {what}[{k + 1}]={float(t[k + 1])!r}"
        )
    return t


def quaternions(rotations, n: int) -> np.ndarray:
    """Scalar-last unit quaternions (n, 4) from a Rotation or an (n, 4) array."""
    if isinstance(rotations, Rotation):
        if rotations.single:
            raise ValueError("rotations must hold one rotation per time, got a single Rotation")
        q = rotations.as_quat()
    else:
        q = np.asarray(rotations, dtype=float)
        if q.ndim != 2 or q.shape[1] != 4:
            raise ValueError(
                f"rotations must be a scipy Rotation or an (n, 4) scalar-last quaternion array, "
                f"got shape {q.shape}"
            )
        if not np.all(np.isfinite(q)):
            row = int(np.flatnonzero(~np.all(np.isfinite(q), axis=1))[0])
            raise ValueError(f"rotations contain NaN or inf (quaternion {row})")
        norm = np.linalg.norm(q, axis=1)
        if np.any(norm == 0):
            raise ValueError(
                f"rotations contain a zero-norm quaternion (index {int(np.argmin(norm))})"
            )
        q = q / norm[:, None]
    if q.shape[0] != n:
        raise ValueError(f"times and rotations differ in length: {n} times, {q.shape[0]} rotations")
    return q


def rate(value, name: str) -> np.ndarray:
    """A finite angular velocity vector of shape (3,)."""
    v = np.asarray(value, dtype=float)
    if v.shape != (3,):
        raise ValueError(f"{name} must be a 3-vector (rad per unit time), got shape {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} contains NaN or inf")
    return v


def choice(value, options, name: str) -> str:
    """One of ``options``."""
    if value not in options:
        raise ValueError(
            f"unknown {name} {value!r}; expected one of {', '.join(map(repr, options))}"
        )
    return value


def positive_float(value, name: str) -> float:
    """A finite float > 0."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a positive number, got {value!r}")
    v = float(value)
    if not (np.isfinite(v) and v > 0):
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return v


def positive_int(value, name: str) -> int:
    """An int >= 1."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 1:
        raise ValueError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


def query_times(t, lo: float, hi: float, extrapolate: bool) -> np.ndarray:
    """Finite query times, inside [lo, hi] unless extrapolating."""
    q = np.asarray(t, dtype=float)
    if q.ndim > 1:
        raise ValueError(f"query times must be a scalar or 1-D, got shape {q.shape}")
    if not np.all(np.isfinite(q)):
        raise ValueError("query times contain NaN or inf")
    if not extrapolate and q.size:
        qmin, qmax = float(np.min(q)), float(np.max(q))
        if qmin < lo or qmax > hi:
            bad = qmin if qmin < lo else qmax
            lo, hi = float(lo), float(hi)
            raise ValueError(
                f"query time {bad!r} is outside the data range [{lo!r}, {hi!r}]; "
                "pass extrapolate=True to evaluate the end segments beyond it"
            )
    return q
