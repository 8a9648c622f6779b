"""Input checks shared by the public API: each failure is a ValueError naming the problem."""

from __future__ import annotations

import numbers

import numpy as np
from scipy.spatial.transform import Rotation


def _real_array(value, what: str) -> np.ndarray:
    """A float array copy of ``value``; complex input is refused, not truncated."""
    arr = np.asarray(value)
    if np.iscomplexobj(arr):
        raise ValueError(f"{what} must be real, got complex values")
    if arr.dtype == object or arr.dtype.kind in "USV":
        try:
            arr = np.array(arr, dtype=float)
        except (TypeError, ValueError) as err:
            raise ValueError(f"{what} must be real numbers: {err}") from None
    return np.array(arr, dtype=float, copy=True)


def times_array(times, min_points: int, what: str = "times") -> np.ndarray:
    """Strictly increasing, finite 1-D float array (a copy) of at least ``min_points``.

    Spacings must be normal floats (not subnormal), and the knot extension by
    three end spacings beyond each end must stay finite.
    """
    t = _real_array(times, what)
    if t.ndim != 1:
        raise ValueError(f"{what} must be 1-D, got shape {t.shape}")
    if t.size < min_points:
        raise ValueError(f"{what} needs at least {min_points} points, got {t.size}")
    if not np.all(np.isfinite(t)):
        raise ValueError(
            f"{what} contain NaN or inf at index {int(np.flatnonzero(~np.isfinite(t))[0])}"
        )
    with np.errstate(over="ignore", invalid="ignore"):
        h = np.diff(t)
    bad = np.flatnonzero(~(h > 0))
    if bad.size:
        k = int(bad[0])
        raise ValueError(
            f"{what} must be strictly increasing: "
            f"{what}[{k}]={float(t[k])!r} >= {what}[{k + 1}]={float(t[k + 1])!r}"
        )
    if not np.all(np.isfinite(h)):
        raise ValueError(f"{what} span more than the largest float: spacings overflow")
    tiny = np.finfo(float).tiny
    if np.any(h < tiny):
        k = int(np.flatnonzero(h < tiny)[0])
        raise ValueError(
            f"{what}[{k + 1}] - {what}[{k}] = {float(h[k])!r} is a subnormal spacing "
            f"(below {tiny:.3g}): the basis would lose its precision; rescale the times"
        )
    with np.errstate(over="ignore"):
        ends = (t[0] - 3.0 * h[0], t[-1] + 3.0 * h[-1], 4.0 * h[0], 4.0 * h[-1])
    if not np.all(np.isfinite(ends)):
        raise ValueError(
            f"{what}: the knots three end spacings beyond the data overflow; rescale the times"
        )
    return t


def quaternions(rotations, n: int, scalar_first: bool = False) -> np.ndarray:
    """Scalar-last unit quaternions (n, 4), a copy, from a Rotation or an (n, 4) array.

    Arrays are scalar-last ``(x, y, z, w)``, or ``(w, x, y, z)`` with
    ``scalar_first=True``; they are normalised with an overflow-safe norm.
    """
    if isinstance(rotations, Rotation):
        if rotations.single:
            raise ValueError("rotations must hold one rotation per time, got a single Rotation")
        q = np.array(rotations.as_quat(), dtype=float)
        if not np.all(np.isfinite(q)):
            row = int(np.flatnonzero(~np.all(np.isfinite(q), axis=1))[0])
            raise ValueError(f"rotations contain NaN or inf (rotation {row})")
    else:
        q = _real_array(rotations, "rotations")
        if q.ndim != 2 or q.shape[1] != 4:
            raise ValueError(
                f"rotations must be a scipy Rotation or an (n, 4) "
                f"{'scalar-first' if scalar_first else 'scalar-last'} quaternion array, "
                f"got shape {q.shape}"
            )
        if scalar_first:
            q = q[:, [1, 2, 3, 0]]
        if not np.all(np.isfinite(q)):
            row = int(np.flatnonzero(~np.all(np.isfinite(q), axis=1))[0])
            raise ValueError(f"rotations contain NaN or inf (quaternion {row})")
        # Overflow-safe norm: scale by the largest component first.
        big = np.max(np.abs(q), axis=1)
        if np.any(big == 0):
            raise ValueError(
                f"rotations contain a zero-norm quaternion (index {int(np.argmin(big))})"
            )
        q = q / big[:, None]
        q /= np.sqrt(np.sum(q * q, axis=1))[:, None]
    if q.shape[0] != n:
        raise ValueError(f"times and rotations differ in length: {n} times, {q.shape[0]} rotations")
    return q


def flag(value, name: str) -> bool:
    """A bool (Python or numpy); strings such as ``"False"`` are refused."""
    if isinstance(value, bool | np.bool_):
        return bool(value)
    raise ValueError(f"{name} must be True or False, got {value!r}")


def order(value) -> int:
    """Derivative order 0..3; integral floats (``2.0``) are accepted."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
        raise ValueError(f"order must be 0, 1, 2 or 3, got {value!r}")
    if value not in (0, 1, 2, 3):
        raise ValueError(f"order must be 0, 1, 2 or 3, got {value!r}")
    return int(value)


def rate(value, name: str) -> np.ndarray:
    """A finite angular velocity vector of shape (3,)."""
    v = _real_array(value, name)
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
    if isinstance(t, float | int) and not isinstance(t, bool):
        q = np.array(float(t))
    else:
        q = np.asarray(t)
        if np.iscomplexobj(q):
            raise ValueError("query times must be real, got complex values")
        q = np.asarray(q, dtype=float)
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
